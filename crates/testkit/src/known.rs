//! The known-answer scenes: views of built-in scenes whose every pixel has an expected value
//! known in closed form, and those values. `tests/known_answers.rs` runs every stage on them.

use pt_core::builtin::{self, PLANE_LIGHT_ALBEDO, plane_light_irradiance};
use pt_core::camera::CameraDesc;
use pt_core::envmap::EnvironmentMap;
use pt_core::glam::Mat3;
use pt_core::glam::Vec3;
use pt_core::image_io::RgbImage;
use pt_core::light::Environment;
use pt_core::material::Material;
use pt_core::scene::SceneBuilder;
use pt_core::shape::Shape;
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

/// Width and height of [`envmap_floor`]'s environment map.
const ENVMAP_SIZE: (usize, usize) = (32, 16);

/// The radiance of [`envmap_floor`]'s map at pixel `(x, y)`: a gradient, a bright patch above
/// the horizon and a dark band, different in each channel.
fn envmap_pixel(x: usize, y: usize) -> [f32; 3] {
    let (u, v) = (x as f32 / 32.0, y as f32 / 16.0);
    let patch = if (10..13).contains(&x) && (3..5).contains(&y) {
        40.0
    } else {
        0.0
    };
    [
        0.2 + u + patch,
        1.0 - v,
        if y == 6 { 0.0 } else { 0.5 + patch },
    ]
}

/// Albedo of [`envmap_floor`]'s floor.
pub const ENVMAP_FLOOR_ALBEDO: f64 = 0.7;

/// A large one-sided diffuse floor (albedo [`ENVMAP_FLOOR_ALBEDO`]) under a 32 x 16
/// environment map, seen straight down through a narrow camera: every point of the floor
/// sees the map's whole upper half and nothing else, so every pixel is
/// [`envmap_floor_answer`] at any depth of at least one bounce.
pub fn envmap_floor() -> Scene {
    let (w, h) = ENVMAP_SIZE;
    let image = RgbImage {
        width: w as u32,
        height: h as u32,
        data: (0..w * h)
            .flat_map(|k| envmap_pixel(k % w, k / w))
            .collect(),
    };
    let map = EnvironmentMap::new(&image, 1.0, Mat3::IDENTITY).expect("a valid map");
    let camera = CameraDesc {
        from: Vec3::new(0.0, 1.0, 0.0),
        to: Vec3::ZERO,
        up: Vec3::Z,
        fov_deg: 2.0,
        lens_radius: 0.0,
        focus_distance: 1.0,
    };
    let mut b = SceneBuilder::new("envmap-floor", camera);
    let floor = b.material(Material::diffuse(Rgb::splat(ENVMAP_FLOOR_ALBEDO as f32)));
    b.shape(
        Shape::Parallelogram {
            p0: Vec3::new(-50.0, 0.0, -50.0),
            e1: Vec3::new(0.0, 0.0, 100.0),
            e2: Vec3::new(100.0, 0.0, 0.0),
        },
        floor,
        None,
    );
    b.environment(Environment::Map(Box::new(map)));
    b.build()
}

/// The mean over channels of the radiance [`envmap_floor`]'s floor reflects:
/// `albedo E / pi` with the irradiance `E = sum L cos(theta) d omega` over the map's upper
/// half, exact texel by texel (each texel row spans `theta0..theta1` and `dphi = 2 pi / w`:
/// `integral cos sin dtheta dphi = dphi (sin^2 theta1 - sin^2 theta0) / 2`).
pub fn envmap_floor_answer() -> f64 {
    let (w, h) = ENVMAP_SIZE;
    let dphi = 2.0 * std::f64::consts::PI / w as f64;
    let mut e = 0.0;
    for y in 0..h / 2 {
        let theta = |j: usize| std::f64::consts::PI * j as f64 / h as f64;
        let weight = dphi * (theta(y + 1).sin().powi(2) - theta(y).sin().powi(2)) / 2.0;
        for x in 0..w {
            let c = envmap_pixel(x, y);
            e += weight * c.iter().map(|&v| f64::from(v)).sum::<f64>() / 3.0;
        }
    }
    ENVMAP_FLOOR_ALBEDO * e / std::f64::consts::PI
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
