//! The known-answer scenes: views of built-in scenes whose every pixel has an expected value
//! known in closed form, and those values. `tests/known_answers.rs` runs every stage on them.

use pt_core::builtin::{self, PLANE_LIGHT_ALBEDO, plane_light_irradiance};
use pt_core::camera::CameraDesc;
use pt_core::glam::Vec3;
use pt_core::material::Material;
use pt_core::{Rgb, Scene};

/// `scene` seen through a 2-degree camera at `(0, 0, 4)` aimed at the origin: every pixel
/// sees the middle of the unit sphere of the furnace scenes.
pub fn looking_at_the_sphere(mut scene: Scene) -> Scene {
    scene.camera = CameraDesc {
        from: Vec3::new(0.0, 0.0, 4.0),
        to: Vec3::ZERO,
        up: Vec3::Y,
        fov_deg: 2.0,
        lens_radius: 0.0,
        focus_distance: 4.0,
    };
    scene
}

/// The diffuse sphere of albedo 0.8 in a constant environment of radiance 1, filling the
/// image: every pixel is [`FURNACE_ANSWER`] at any depth of at least one bounce (the convex
/// sphere never sees itself).
pub fn furnace() -> Scene {
    looking_at_the_sphere(builtin::furnace())
}

/// The value of every pixel of [`furnace`].
pub const FURNACE_ANSWER: f64 = 0.8;

/// A mirror sphere of reflectance [`MIRROR_REFLECTANCE`] in a constant environment of
/// radiance 1, filling the image: every pixel is the reflectance from one bounce on, seen only
/// through a specular bounce.
pub fn mirror_furnace() -> Scene {
    looking_at_the_sphere(builtin::furnace_with(Material::Mirror {
        reflectance: Rgb::splat(MIRROR_REFLECTANCE as f32),
    }))
}

/// The reflectance of [`mirror_furnace`]'s sphere, its every pixel.
pub const MIRROR_REFLECTANCE: f64 = 0.9;

/// A glass sphere (eta 1.5) in a constant environment of radiance 1, filling the image: it
/// absorbs nothing, so every pixel is 1 once the paths still inside it after the depth cap
/// are negligible (after 50 bounces they are).
pub fn glass_furnace() -> Scene {
    looking_at_the_sphere(builtin::furnace_with(Material::Dielectric { eta: 1.5 }))
}

/// `plane-light` seen by a camera half a unit above the floor point under the light's
/// centre, looking straight down through a field of view of 0.5 degrees: every pixel is
/// [`plane_light_answer`], up to the change of the irradiance across the 0.0044-wide view
/// (at most 1.7e-5 relative, in the corners; 6e-6 over the image, by numerical integration
/// of the light's cosine-weighted solid angle).
pub fn plane_light_below_the_light() -> Scene {
    let mut scene = builtin::plane_light();
    scene.camera = CameraDesc {
        from: Vec3::new(0.0, 0.5, 0.0),
        to: Vec3::ZERO,
        up: Vec3::Z,
        fov_deg: 0.5,
        lens_radius: 0.0,
        focus_distance: 0.5,
    };
    scene
}

/// The radiance the `plane-light` floor reflects under the light's centre, `albedo E / pi`
/// with the polygon formula's irradiance `E`; nothing else reflects (the lamp is black), so
/// every depth of at least one bounce gives it.
pub fn plane_light_answer() -> f64 {
    PLANE_LIGHT_ALBEDO as f64 * plane_light_irradiance() as f64 / std::f64::consts::PI
}

/// Inside `furnace-closed` (albedo `a`, emitting 1 everywhere), a path tracer that keeps
/// paths of at most `d` bounces sees `sum_{k=0..d} a^k = (1 - a^(d+1)) / (1 - a)` in every
/// pixel (`d + 1` for `a = 1`).
pub fn closed_furnace_answer(a: f64, d: u32) -> f64 {
    if a == 1.0 {
        f64::from(d) + 1.0
    } else {
        (1.0 - a.powf(f64::from(d) + 1.0)) / (1.0 - a)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn answers_have_their_closed_forms() {
        assert!((closed_furnace_answer(0.5, 1) - 1.5).abs() < 1e-12);
        assert!((closed_furnace_answer(0.9, 50) - (1.0 - 0.9f64.powi(51)) / 0.1).abs() < 1e-12);
        assert_eq!(closed_furnace_answer(1.0, 4), 5.0);
        let e = plane_light_answer();
        assert!(e > 0.0 && e < 1.0, "{e}");
    }

    /// The narrow cameras see what their answers assume: the sphere, and the floor under
    /// the light's centre.
    #[test]
    fn cameras_see_what_the_answers_assume() {
        use pt_core::camera::Camera;
        use pt_core::glam::Vec2;
        for scene in [furnace(), mirror_furnace(), glass_furnace()] {
            let camera = Camera::new(&scene.camera, 8, 8);
            for corner in [Vec2::ZERO, Vec2::new(8.0, 8.0)] {
                let hit = scene.intersect(&camera.ray(corner, Vec2::ZERO));
                assert!(hit.is_some_and(|h| h.p.z > 0.99), "{}", scene.name);
            }
        }
        let scene = plane_light_below_the_light();
        let camera = Camera::new(&scene.camera, 8, 8);
        let hit = scene
            .intersect(&camera.ray(Vec2::ZERO, Vec2::ZERO))
            .expect("the floor");
        assert!(
            hit.p.y.abs() < 1e-6 && Vec2::new(hit.p.x, hit.p.z).length() < 0.0035,
            "{}",
            hit.p
        );
    }
}
