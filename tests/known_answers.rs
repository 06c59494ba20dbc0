//! The shared known-answer suite: every stage, on scenes whose answer is known in closed form.
//! A later stage keeps passing what earlier ones passed.
//!
//! Tolerance: the mean of the samples lies within 4 standard errors of the answer (two-sided
//! p = 6.3e-5 per check for a correct estimator), plus 1e-4 relative for f32 rounding where an
//! estimator has zero variance. Seeds are fixed.

use iterative_pt::{PathTracer, Sampling};
use mc_estimator::{DirectLighting, Heuristic, Strategy};
use pt_core::builtin::{self, PLANE_LIGHT_ALBEDO, plane_light_irradiance};
use pt_core::glam::Vec3;
use pt_core::light::LightSelect;
use pt_core::{Estimate, Integrator, Ray, Sampler, Scene};
use recursive_pt::{DirectIndirect, Kajiya};
use whitted::{GlassMode, Whitted};

/// Every integrator of stages 1 to 4 that estimates the full answer of a scene lit by
/// area lights or a constant environment, with `max_depth` where it applies.
fn integrators(max_depth: u32) -> Vec<Box<dyn Integrator>> {
    let mut v: Vec<Box<dyn Integrator>> = Vec::new();
    for name in Strategy::NAMES {
        if name == "env" {
            continue;
        }
        for select in [LightSelect::Uniform, LightSelect::Power] {
            let strategy =
                Strategy::from_name(name, select, Heuristic::Power).expect("listed names parse");
            v.push(Box::new(DirectLighting {
                strategy,
                samples: 1,
            }));
        }
    }
    v.push(Box::new(Whitted {
        max_depth,
        light_samples: 1,
        glass: GlassMode::Both,
    }));
    v.push(Box::new(Kajiya { max_depth }));
    v.push(Box::new(DirectIndirect::new(max_depth)));
    for sampling in [Sampling::Mis, Sampling::NeeOnly, Sampling::BsdfOnly] {
        v.push(Box::new(PathTracer::new(max_depth, sampling)));
    }
    v
}

fn estimate_li(
    integrator: &dyn Integrator,
    scene: &Scene,
    ray: &Ray,
    n: u64,
    seed: u64,
) -> Estimate {
    let mut k = 0;
    Estimate::from_samples(n, || {
        k += 1;
        let mut s = Sampler::new(seed, 0, k);
        integrator.li(ray, scene, &mut s).average() as f64
    })
}

fn check(e: &Estimate, expected: f64, what: &str) {
    let tolerance = 4.0 * e.standard_error() + 1e-4 * expected.abs();
    assert!(
        (e.mean - expected).abs() <= tolerance,
        "{what}: {} +- {} vs {expected}",
        e.mean,
        e.standard_error()
    );
}

/// `furnace`: a convex diffuse sphere of albedo 0.8 in a constant environment of radiance 1
/// reflects exactly 0.8, whatever the depth (its reflected rays never meet it again).
#[test]
fn furnace_sphere_reflects_its_albedo() {
    let scene = builtin::furnace();
    let ray = Ray::new(
        Vec3::new(0.3, 0.2, 4.0),
        Vec3::new(-0.05, -0.03, -1.0).normalize(),
    );
    for i in integrators(3) {
        check(
            &estimate_li(i.as_ref(), &scene, &ray, 40_000, 1),
            0.8,
            &i.name(),
        );
    }
}

/// `plane-light`: the floor under the light's centre reflects `albedo E / pi` with the
/// polygon-formula irradiance E; nothing else reflects (the lamp is black), so every depth
/// gives the same answer.
#[test]
fn plane_light_matches_the_polygon_formula() {
    let scene = builtin::plane_light();
    let ray = Ray::new(Vec3::new(0.0, 0.5, 0.0), Vec3::NEG_Y);
    let expected =
        PLANE_LIGHT_ALBEDO as f64 * plane_light_irradiance() as f64 / std::f64::consts::PI;
    for i in integrators(4) {
        check(
            &estimate_li(i.as_ref(), &scene, &ray, 100_000, 2),
            expected,
            &i.name(),
        );
    }
}

/// `furnace-closed`: inside a closed sphere of albedo a emitting Le = 1, a path tracer with
/// at most d bounces must give `(1 - a^(d+1)) / (1 - a)`, for d in {1, 2, 5, 50} and a in
/// {0.5, 0.9}: the image mean of a 4x4 render at 256 spp.
#[test]
fn closed_furnace_sums_the_bounces() {
    for a in [0.5f32, 0.9] {
        let scene = builtin::load(&format!("furnace-closed:albedo={a}")).expect("valid parameters");
        for d in [1u32, 2, 5, 50] {
            let expected = (1.0 - (a as f64).powi(d as i32 + 1)) / (1.0 - a as f64);
            let path_tracers: Vec<Box<dyn Integrator>> = vec![
                Box::new(Kajiya { max_depth: d }),
                Box::new(DirectIndirect::new(d)),
                Box::new(PathTracer::new(d, Sampling::Mis)),
                Box::new(PathTracer::new(d, Sampling::NeeOnly)),
                Box::new(PathTracer::new(d, Sampling::BsdfOnly)),
            ];
            for i in path_tracers {
                let r = pt_tests::render_with(&scene, i.as_ref(), 4, 4, 256, 0);
                let (mean, se) = r.film.mean_with_standard_error();
                let tolerance = 4.0 * se + 1e-4 * expected;
                assert!(
                    (mean - expected).abs() <= tolerance,
                    "{} a {a} d {d}: {mean} +- {se} vs {expected}",
                    i.name()
                );
            }
        }
    }
}

/// A convex mirror (reflectance 0.9) or glass sphere (eta 1.5) alone in a constant
/// environment of radiance 1: a ray that hits the mirror sees the environment once
/// reflected, 0.9; one that hits the glass sees it through any number of refractions and
/// internal reflections, all of weight 1, so 1 once the few paths still inside the sphere
/// after 50 bounces are negligible. Both are seen only after specular bounces, where light
/// sampling finds nothing: the emission rule decides, and the `depth == 0` rule
/// (`EmissionRule::CameraOnly`) sees black in the mirror.
#[test]
fn mirror_and_glass_spheres_in_a_furnace_show_the_environment() {
    use pt_core::Rgb;
    use pt_core::material::Material;
    use recursive_pt::EmissionRule;

    let sphere_in_furnace = builtin::furnace_with;
    let ray = Ray::new(
        Vec3::new(0.3, 0.2, 4.0),
        Vec3::new(-0.05, -0.03, -1.0).normalize(),
    );
    let d = 50;
    let camera_only = DirectIndirect {
        emission: EmissionRule::CameraOnly,
        ..DirectIndirect::new(d)
    };
    let path_tracers = || -> Vec<Box<dyn Integrator>> {
        vec![
            Box::new(Kajiya { max_depth: d }),
            Box::new(DirectIndirect::new(d)),
            Box::new(PathTracer::new(d, Sampling::Mis)),
            Box::new(PathTracer::new(d, Sampling::NeeOnly)),
            Box::new(PathTracer::new(d, Sampling::BsdfOnly)),
        ]
    };

    let mirror = sphere_in_furnace(Material::Mirror {
        reflectance: Rgb::splat(0.9),
    });
    let mut integrators = path_tracers();
    integrators.push(Box::new(Whitted {
        max_depth: d,
        light_samples: 1,
        glass: GlassMode::Both,
    }));
    for i in integrators {
        let e = estimate_li(i.as_ref(), &mirror, &ray, 1000, 3);
        check(&e, 0.9, &format!("{} on a mirror", i.name()));
    }
    let e = estimate_li(&camera_only, &mirror, &ray, 1000, 3);
    check(&e, 0.0, &format!("{} on a mirror", camera_only.name()));

    let glass = sphere_in_furnace(Material::Dielectric { eta: 1.5 });
    for i in path_tracers() {
        let e = estimate_li(i.as_ref(), &glass, &ray, 20_000, 4);
        check(&e, 1.0, &format!("{} on glass", i.name()));
    }
}
