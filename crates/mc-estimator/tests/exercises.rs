//! Direct checks of the functions that lecture 1's implementation exercises write
//! (`square_to_cosine_hemisphere`, `area_to_solid_angle`, `emission_mis_weight`), so that
//! `just check mc-estimator` names the function at fault before the estimator tests show
//! its effect.
//!
//! Fixed seeds make every test deterministic; each statistical tolerance is 5 standard
//! errors of 200k samples (two-sided p < 1e-6 for a correct implementation).

use mc_estimator::estimators::emission_mis_weight;
use mc_estimator::shading::{Seen, trace_emission};
use mc_estimator::{Estimate, Heuristic, ShadingPoint};
use pt_core::builtin;
use pt_core::glam::{Vec2, Vec3};
use pt_core::light::{LightSampling, LightSelect};
use pt_core::light_sampler::LightSampler;
use pt_core::sampling::{area_to_solid_angle, square_to_cosine_hemisphere};
use pt_core::{Ray, Sampler};

const N: u64 = 200_000;

fn assert_close(e: &Estimate, expected: f64, what: &str) {
    assert!(
        e.z_score(expected) < 5.0,
        "{what}: {} +- {} but should be {expected}",
        e.mean,
        e.standard_error()
    );
}

/// Cosine-weighted directions are unit vectors in the upper hemisphere with the moments of
/// `p(w) = cos(theta) / pi`: `E[z] = 2/3`, `E[z^2] = 1/2`, `E[x] = E[y] = 0`,
/// `E[x^2] = E[y^2] = 1/4`.
#[test]
fn cosine_hemisphere_has_the_cosine_density() {
    let mut sampler = Sampler::new(11, 0, 0);
    let samples: Vec<Vec3> = (0..N)
        .map(|_| square_to_cosine_hemisphere(sampler.next_2d()))
        .collect();
    for w in &samples {
        assert!(
            (w.length() - 1.0).abs() < 1e-4 && w.z >= 0.0,
            "{w} is not a unit vector in the upper hemisphere"
        );
    }
    let moment = |f: &dyn Fn(Vec3) -> f32| {
        let mut it = samples.iter();
        Estimate::from_samples(N, || f(*it.next().expect("N samples")) as f64)
    };
    assert_close(&moment(&|w| w.z), 2.0 / 3.0, "E[cos theta]");
    assert_close(&moment(&|w| w.z * w.z), 0.5, "E[cos^2 theta]");
    assert_close(&moment(&|w| w.x), 0.0, "E[x]");
    assert_close(&moment(&|w| w.y), 0.0, "E[y]");
    assert_close(&moment(&|w| w.x * w.x), 0.25, "E[x^2]");
    assert_close(&moment(&|w| w.y * w.y), 0.25, "E[y^2]");
}

/// Points drawn uniformly by area on a square of half side `a` at height `h` above the
/// origin, facing it: the mean of `1 / p_w` is the solid angle the square subtends,
/// `4 asin(a^2 / (a^2 + h^2))`; and a light seen edge-on has density 0.
#[test]
fn area_to_solid_angle_gives_the_subtended_solid_angle() {
    let (a, h) = (0.5f32, 0.8f32);
    let pdf_area = 1.0 / (4.0 * a * a);
    let normal = Vec3::NEG_Z;
    let mut sampler = Sampler::new(12, 0, 0);
    let e = Estimate::from_samples(N, || {
        let u: Vec2 = sampler.next_2d();
        let p = Vec3::new(a * (2.0 * u.x - 1.0), a * (2.0 * u.y - 1.0), h);
        let dist_sq = p.length_squared();
        let pdf = area_to_solid_angle(pdf_area, dist_sq, normal, p / dist_sq.sqrt());
        1.0 / pdf as f64
    });
    let (a, h) = (a as f64, h as f64);
    assert_close(&e, 4.0 * (a * a / (a * a + h * h)).asin(), "solid angle");
    assert_eq!(
        area_to_solid_angle(1.0, 1.0, Vec3::Z, Vec3::X),
        0.0,
        "edge-on"
    );
}

/// The two MIS weights of every direction light sampling draws sum to 1: the light half's
/// `h(p_l, p_b)`, with `p_l` the density the light sample itself reports (selection times
/// the light's own density), plus `emission_mis_weight`'s `h(p_b, p_l)`, which must find
/// `p_l` again from what the direction sees. On `many-lights` (25 rectangles chosen by
/// power, so the selection probability matters), `glossy-lights` (spheres sampled in their
/// cone, seen from the sharpest metal plate) and `furnace` (the environment), for both heuristics; to
/// 1e-4 for f32 rounding. Directions where another surface hides the sampled light are left
/// out (in the furnace, the half that points into the sphere); at least 150 of 400 per
/// scene are checked.
#[test]
fn mis_weights_of_a_light_sample_sum_to_one() {
    let views = [
        (
            builtin::many_lights(),
            Vec3::new(0.0, 3.0, 6.0),
            Vec3::new(1.2, 0.0, 0.3),
        ),
        (
            builtin::glossy_lights(),
            Vec3::new(0.0, 2.0, 15.0),
            Vec3::new(0.5, -1.25, 1.0),
        ),
        (builtin::furnace(), Vec3::new(0.0, 0.0, 4.0), Vec3::ZERO),
    ];
    for (scene, from, to) in views {
        let d = (to - from).normalize();
        let hit = scene
            .intersect(&Ray::new(from, d))
            .expect("the probe ray hits");
        let sp = ShadingPoint::new(&scene, hit, -d);
        let lights = LightSampler::new(&scene, LightSelect::Power);
        let mut sampler = Sampler::new(13, 0, 0);
        let mut checked = 0;
        for _ in 0..400 {
            let light = lights
                .sample(sp.hit.p, sampler.next_1d())
                .expect("lights exist");
            let how = LightSampling::SolidAngle;
            let Some(ls) = scene.sample_light(light.light, sp.hit.p, sampler.next_2d(), how) else {
                continue;
            };
            let seen = trace_emission(&scene, &sp, ls.wi);
            let sees_it = match seen {
                Seen::Surface { hit, .. } => hit.light_index() == Some(light.light),
                Seen::Environment { .. } => scene.environment == Some(light.light),
            };
            if !sees_it {
                continue;
            }
            let (p_l, p_b) = (light.pmf * ls.pdf, sp.bsdf.pdf(sp.wo, ls.wi));
            for h in [Heuristic::Balance, Heuristic::Power] {
                let w_b = emission_mis_weight(&scene, &lights, sp.hit.p, &seen, ls.wi, p_b, h);
                let sum = h.weight(p_l, p_b) + w_b;
                assert!(
                    (sum - 1.0).abs() < 1e-4,
                    "{} {h:?}: w_l + w_b = {sum} (p_l {p_l}, p_b {p_b}, w_b {w_b})",
                    scene.name
                );
            }
            checked += 1;
        }
        assert!(
            checked >= 150,
            "{}: only {checked} directions checked",
            scene.name
        );
    }
}
