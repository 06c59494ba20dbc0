//! Energy conservation: a clear glass sphere and a perfect mirror sphere inside a constant
//! environment of radiance 1 absorb nothing, so every pixel must be 1 up to the energy of
//! the paths the depth limit cuts off — which is computed here in closed form and tested.

use whitted::pt_core::glam::Vec3;
use whitted::pt_core::light::LightSelect;
use whitted::pt_core::light_sampler::LightSampler;
use whitted::pt_core::material::Material;
use whitted::pt_core::optics::fresnel_dielectric;
use whitted::pt_core::render::{RenderSettings, render};
use whitted::pt_core::{Estimate, Integrator, Ray, Rgb, Sampler, Scene};
use whitted::{Ambient, GlassMode, Whitted};

const ETA: f32 = 1.5;

fn sphere_in_furnace(material: Material) -> Scene {
    whitted::pt_core::builtin::furnace_with(material)
}

fn whitted(scene: &Scene, max_depth: u32, glass: GlassMode) -> Whitted {
    Whitted {
        max_depth,
        light_samples: 1,
        glass,
        ambient: Ambient::Sampled,
        lights: LightSampler::new(scene, LightSelect::Power),
    }
}

/// The ray parallel to `-z` at distance `b` from the sphere's centre.
fn ray_at(b: f32) -> Ray {
    Ray::new(Vec3::new(b, 0.0, 5.0), Vec3::NEG_Z)
}

/// Radiance through the glass sphere with depth limit `d`, for a ray meeting the surface at
/// `cos_theta`. Light escapes after the first reflection (weight F) or after entering,
/// k internal reflections and leaving (weight (1-F)^2 F^k); the eta^2 radiance factors of
/// entering and leaving cancel, and by symmetry every internal hit has the same F. A hit at
/// depth d (the camera ray's hit has depth 0) returns only its emission, none for glass, so
/// the path that leaves after k internal reflections, whose last hit has depth k + 1, counts
/// when k + 1 < d:
/// `V_d = F + (1 - F)^2 (1 - F^(d-1)) / (1 - F) = 1 - (1 - F) F^(d-1)`, and `V_0 = 0`.
fn glass_expected(cos_theta: f32, d: u32) -> f64 {
    if d == 0 {
        return 0.0;
    }
    let f = fresnel_dielectric(cos_theta, ETA) as f64;
    1.0 - (1.0 - f) * f.powi(d as i32 - 1)
}

/// Point by point, the glass sphere returns exactly `V_d` (to 1e-4, f32 rounding), and the
/// mirror sphere 1 for every depth >= 1 (0 at depth 0: its hit returns only emission).
#[test]
fn deficit_equals_the_energy_of_cut_off_paths() {
    let glass = sphere_in_furnace(Material::Dielectric { eta: ETA });
    let mirror = sphere_in_furnace(Material::Mirror {
        reflectance: Rgb::WHITE,
    });
    for b in [0.0f32, 0.3, 0.6, 0.9, 0.99] {
        let cos_theta = (1.0 - b * b).sqrt();
        for d in 0..=20 {
            let mut s = Sampler::new(0, 0, 0);
            let v = whitted(&glass, d, GlassMode::Both)
                .li(&ray_at(b), &glass, &mut s)
                .average() as f64;
            let expected = glass_expected(cos_theta, d);
            assert!(
                (v - expected).abs() < 1e-4,
                "glass b {b} depth {d}: {v} vs {expected}"
            );
            let m = whitted(&mirror, d, GlassMode::Both)
                .li(&ray_at(b), &mirror, &mut s)
                .average();
            let expected = if d == 0 { 0.0 } else { 1.0 };
            assert!((m - expected).abs() < 1e-5, "mirror b {b} depth {d}: {m}");
        }
    }
}

/// At depth 16 both spheres render 1 within 1% in every pixel (64x64, 4 spp). Pointwise,
/// the worst glass deficit at depth 16 is `max_F (1 - F) F^15 = 2.4%` at `F = 15/16`, but only
/// in a ring about 1e-3 radii wide at the silhouette, far thinner than a pixel.
#[test]
fn depth_16_renders_one_everywhere() {
    let settings = RenderSettings::new(64, 64, 4);
    for material in [
        Material::Dielectric { eta: ETA },
        Material::Mirror {
            reflectance: Rgb::WHITE,
        },
    ] {
        let scene = sphere_in_furnace(material);
        let r = render(
            &scene,
            &whitted(&scene, 16, GlassMode::Both),
            &settings,
            &|_| {},
        );
        for (i, p) in r.film.pixels.iter().enumerate() {
            for m in p.mean() {
                assert!((m - 1.0).abs() < 0.01, "{material:?} pixel {i}: {m}");
            }
        }
    }
}

/// Choosing one glass branch by Fresnel probability has the same expectation as tracing
/// both: 20k samples per ray within 4 standard errors of the deterministic value. Depths
/// stay at most 3 so that every outcome (probability >= (1 - F) F^2 > 1e-3) is actually
/// drawn; rarer outcomes would leave the standard error blind to them.
#[test]
fn stochastic_glass_is_unbiased() {
    let glass = sphere_in_furnace(Material::Dielectric { eta: ETA });
    for (i, b) in [0.2f32, 0.7, 0.95].into_iter().enumerate() {
        for d in [1, 2, 3] {
            let mut s = Sampler::new(1, i as u64, d as u64);
            let exact = whitted(&glass, d, GlassMode::Both)
                .li(&ray_at(b), &glass, &mut s)
                .average() as f64;
            let e = Estimate::from_samples(20_000, || {
                whitted(&glass, d, GlassMode::Stochastic)
                    .li(&ray_at(b), &glass, &mut s)
                    .average() as f64
            });
            assert!(
                e.z_score(exact) < 4.0,
                "b {b} depth {d}: {} +- {} vs {exact}",
                e.mean,
                e.standard_error()
            );
        }
    }
}
