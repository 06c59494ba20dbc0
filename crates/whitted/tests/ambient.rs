//! Whitted's model is deterministic: with the ambient term (`--ambient constant`, which the
//! `whitted` scene suggests) and point lights, the radiance a ray brings back does not
//! depend on the random numbers, so a render's only noise is anti-aliasing. Sampling the
//! sky as a light (`--ambient sampled`) is what makes it noisy.

use whitted::pt_core::builtin;
use whitted::pt_core::camera::Camera;
use whitted::pt_core::glam::Vec2;
use whitted::pt_core::light::LightSelect;
use whitted::pt_core::light_sampler::LightSampler;
use whitted::pt_core::params::split_flags;
use whitted::pt_core::{Ray, Rgb, Sampler, Scene};
use whitted::{Ambient, GlassMode, STAGE, Whitted};

/// Whitted's tracer on `scene` at depth 10 with the ambient term of the scene's
/// environment, or with the environment sampled as a light.
fn whitted(scene: &Scene, constant: bool) -> Whitted {
    let (ambient, lights) = if constant {
        let la = scene.environment().expect("an environment").average();
        (
            Ambient::Constant(la),
            LightSampler::by_power_without_environment(scene),
        )
    } else {
        (
            Ambient::Sampled,
            LightSampler::new(scene, LightSelect::Power),
        )
    };
    Whitted {
        max_depth: 10,
        light_samples: 1,
        glass: GlassMode::Both,
        ambient,
        lights,
    }
}

/// The rays through the centres of a `w` x `h` image of `scene`.
fn pixel_rays(scene: &Scene, w: u32, h: u32) -> Vec<Ray> {
    let camera = Camera::new(&scene.camera, w, h);
    (0..w * h)
        .map(|p| {
            let film = Vec2::new((p % w) as f32 + 0.5, (p / w) as f32 + 0.5);
            camera.ray(film, Vec2::ZERO)
        })
        .collect()
}

/// On `whitted` (glass, a mirror, a checkerboard, a point light, a sky), each of 48 x 36
/// pixel-centre rays brings back bit-identical radiance from four different random streams
/// with the ambient term; sampling the sky instead changes the radiance of the rays that
/// meet the checkerboard (514 of the 1728 here: the assertion asks for a quarter).
#[test]
fn the_ambient_term_makes_every_ray_deterministic() {
    let scene = builtin::whitted();
    let rays = pixel_rays(&scene, 48, 36);
    for (constant, what) in [(true, "constant"), (false, "sampled")] {
        let tracer = whitted(&scene, constant);
        let mut varying = 0;
        for (k, ray) in rays.iter().enumerate() {
            let li = |i| tracer.trace(ray, &scene, &mut Sampler::new(5, k as u64, i), 0);
            let first: Rgb = li(0);
            varying += usize::from((1..4).any(|i| li(i) != first));
        }
        if constant {
            assert_eq!(
                varying, 0,
                "{what}: {varying} rays depend on the random numbers"
            );
        } else {
            assert!(
                varying * 4 > rays.len(),
                "{what}: only {varying} of {} rays vary",
                rays.len()
            );
        }
    }
}

/// In `furnace` (a diffuse sphere of albedo 0.8 in a sky of radiance 1) the ambient term is
/// exactly the sky's light: every ray that meets the sphere returns 0.8, the others 1, to
/// f32 rounding, whatever the random numbers.
#[test]
fn the_ambient_term_of_a_constant_sky_is_its_light() {
    let scene = builtin::furnace();
    let tracer = whitted(&scene, true);
    let mut on_sphere = 0;
    for (k, ray) in pixel_rays(&scene, 32, 32).iter().enumerate() {
        let expected = if scene.intersect(ray).is_some() {
            on_sphere += 1;
            0.8
        } else {
            1.0
        };
        let li = tracer.trace(ray, &scene, &mut Sampler::new(6, k as u64, 0), 0);
        assert!(
            (li - Rgb::splat(expected)).0.abs().max_element() < 1e-6,
            "ray {k}: {li:?}"
        );
    }
    assert!(
        on_sphere > 100,
        "the sphere fills part of the image: {on_sphere}"
    );
}

/// The `whitted` scene suggests the ambient term, the others leave the stage's default
/// (`sampled`), and a given `--ambient` beats the suggestion.
#[test]
fn the_whitted_scene_suggests_the_ambient_term() {
    let ambient = |scene: &Scene, flags: &str| {
        let given = split_flags(flags).expect("valid flags");
        let (_, params) = STAGE.technique(&given, scene).expect("a valid stage");
        params.text("ambient").to_string()
    };
    let whitted = builtin::whitted();
    assert_eq!(ambient(&whitted, ""), "constant");
    assert_eq!(ambient(&whitted, "--ambient sampled"), "sampled");
    assert_eq!(ambient(&builtin::mirrors(), ""), "sampled");
}
