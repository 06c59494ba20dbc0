//! Accuracy of the direct-lighting estimators against closed forms, and the variance
//! ordering theory predicts.
//!
//! Every test uses fixed seeds, so it is deterministic; each states its tolerance in
//! standard errors and the significance that implies for a correct estimator.

use mc_estimator::{Estimate, Heuristic, ShadingPoint, Strategy};
use pt_core::builtin::{self, PLANE_LIGHT_ALBEDO, plane_light_irradiance};
use pt_core::glam::Vec3;
use pt_core::light::LightSelect;
use pt_core::light_sampler::LightSampler;
use pt_core::{Ray, Sampler, Scene};
use std::f64::consts::PI;

/// A strategy with the light selection its light samples use.
type Choice = (Strategy, LightSelect);

/// By power, as `pt render` chooses lights by default.
const POWER: LightSelect = LightSelect::Power;

/// Every strategy that applies to a scene without an environment, with both light
/// selections where it samples lights.
fn strategies() -> Vec<Choice> {
    let mut v = vec![
        (Strategy::Uniform, POWER),
        (Strategy::Cosine, POWER),
        (Strategy::Bsdf, POWER),
    ];
    for select in [LightSelect::Uniform, LightSelect::Power] {
        v.push((Strategy::LightArea, select));
        v.push((Strategy::LightSolidAngle, select));
        for h in [Heuristic::Balance, Heuristic::Power] {
            v.push((Strategy::Mis(h), select));
        }
    }
    v
}

/// The shading point where a ray from `from` towards `to` first hits the scene.
fn shading_point(scene: &Scene, from: Vec3, to: Vec3) -> ShadingPoint {
    let d = (to - from).normalize();
    let hit = scene
        .intersect(&Ray::new(from, d))
        .expect("the probe ray hits");
    ShadingPoint::new(scene, hit, -d)
}

/// `n` one-sample estimates of the mean over channels, from seed `seed`.
fn estimate(
    (strategy, select): Choice,
    scene: &Scene,
    sp: &ShadingPoint,
    n: u64,
    seed: u64,
) -> Estimate {
    let lights = LightSampler::new(scene, select);
    let mut sampler = Sampler::new(seed, 0, 0);
    Estimate::from_samples(n, || {
        strategy
            .estimate(scene, &lights, sp, &mut sampler)
            .average() as f64
    })
}

/// Mean irradiance-derived radiance under the `plane-light` light: each strategy's mean of
/// 200k samples lies within 4 standard errors of `albedo E / pi` (two-sided p = 6e-5 per
/// strategy for a correct estimator; 11 strategies, family-wise < 1e-3).
#[test]
fn plane_light_every_strategy_is_unbiased() {
    let scene = builtin::plane_light();
    let sp = shading_point(&scene, Vec3::new(0.0, 0.5, 0.0), Vec3::ZERO);
    let expected = PLANE_LIGHT_ALBEDO as f64 * plane_light_irradiance() as f64 / PI;
    for s in strategies() {
        let e = estimate(s, &scene, &sp, 200_000, 1);
        assert!(
            e.z_score(expected) < 4.0,
            "{s:?}: {} +- {} vs {expected}",
            e.mean,
            e.standard_error()
        );
    }
}

/// On `furnace` every strategy (the environment one too) estimates 0.8 on the sphere:
/// within 4 standard errors of 100k samples (zero-variance strategies must be exact to 1e-5).
#[test]
fn furnace_every_strategy_gives_the_albedo() {
    let scene = builtin::furnace();
    let mut all = strategies();
    all.push((Strategy::Env, POWER));
    for from in [Vec3::new(0.0, 0.0, 3.0), Vec3::new(2.0, 2.0, 0.5)] {
        let sp = shading_point(&scene, from, Vec3::ZERO);
        for s in &all {
            let e = estimate(*s, &scene, &sp, 100_000, 2);
            let ok = if e.standard_error() < 1e-7 {
                (e.mean - 0.8).abs() < 1e-5
            } else {
                e.z_score(0.8) < 4.0
            };
            assert!(
                ok,
                "{s:?} from {from}: {} +- {}",
                e.mean,
                e.standard_error()
            );
        }
    }
}

/// Theory: on a small light, sampling the light beats cosine sampling, which beats uniform
/// sampling (variance of one sample, 100k samples each; the ratios observed are large, so
/// sampling error of the variances, a few percent here, cannot flip the order).
#[test]
fn plane_light_variance_ordering() {
    let scene = builtin::plane_light();
    let sp = shading_point(&scene, Vec3::new(0.3, 0.5, 0.2), Vec3::new(0.3, 0.0, 0.2));
    let var = |s| estimate(s, &scene, &sp, 100_000, 3).variance();
    let (light, cosine, uniform) = (
        var((Strategy::LightArea, POWER)),
        var((Strategy::Cosine, POWER)),
        var((Strategy::Uniform, POWER)),
    );
    assert!(
        light < cosine && cosine < uniform,
        "{light} {cosine} {uniform}"
    );
    assert!(
        cosine < 0.8 * uniform,
        "cosine should win clearly: {cosine} vs {uniform}"
    );
}

/// Per-plate variance on `glossy-lights`: BSDF sampling beats light sampling on the
/// sharpest plate, light sampling beats BSDF sampling on the roughest, and MIS is within
/// 1.5x of the better of the two on every plate. Variances are summed over points spread
/// along each plate (50k samples per point).
#[test]
fn glossy_plates_variance_ordering() {
    let scene = builtin::glossy_lights();
    let cam = scene.camera.from;
    // The plate centres, as built by builtin::glossy_lights, sharpest (k = 0) first.
    let plate_centre = |k: usize| Vec3::new(0.0, -1.25 - 0.55 * k as f32, 1.0 + 1.1 * k as f32);
    for k in 0..4 {
        let mut v = [0.0f64; 3];
        for x in [-3.0f32, -1.0, 1.0, 3.0] {
            let sp = shading_point(&scene, cam, plate_centre(k) + Vec3::X * x);
            for (i, s) in [
                (Strategy::Bsdf, POWER),
                (Strategy::LightSolidAngle, POWER),
                (Strategy::Mis(Heuristic::Power), POWER),
            ]
            .into_iter()
            .enumerate()
            {
                v[i] += estimate(s, &scene, &sp, 50_000, 4 + k as u64).variance();
            }
        }
        let [bsdf, light, mis] = v;
        if k == 0 {
            assert!(
                bsdf < light,
                "sharpest plate: bsdf {bsdf} should beat light {light}"
            );
        }
        if k == 3 {
            assert!(
                light < bsdf,
                "roughest plate: light {light} should beat bsdf {bsdf}"
            );
        }
        assert!(
            mis <= 1.5 * bsdf.min(light),
            "plate {k}: mis {mis} vs bsdf {bsdf}, light {light}"
        );
    }
}

/// RMSE of the N-sample mean falls as N^-1/2: fitted log-log slope over N = 1, 4, ..., 1024
/// is -0.5 +- 0.1. Each RMSE is measured over 400 independent repetitions, so its relative
/// error is about 1/sqrt(2 x 400) = 3.5%, which moves the slope by far less than 0.1.
#[test]
fn rmse_falls_as_inverse_square_root() {
    let scene = builtin::plane_light();
    let sp = shading_point(&scene, Vec3::new(0.0, 0.5, 0.0), Vec3::ZERO);
    let expected = PLANE_LIGHT_ALBEDO as f64 * plane_light_irradiance() as f64 / PI;
    for s in [(Strategy::Cosine, POWER), (Strategy::LightArea, POWER)] {
        let mut points = Vec::new();
        for (i, n) in [1u64, 4, 16, 64, 256, 1024].into_iter().enumerate() {
            let reps = 400;
            let mse: f64 = (0..reps)
                .map(|r| {
                    let e = estimate(s, &scene, &sp, n, 1000 * i as u64 + r);
                    (e.mean - expected).powi(2)
                })
                .sum::<f64>()
                / reps as f64;
            points.push(((n as f64).ln(), mse.sqrt().ln()));
        }
        let m = points.len() as f64;
        let (sx, sy) = points
            .iter()
            .fold((0.0, 0.0), |(a, b), (x, y)| (a + x, b + y));
        let (mx, my) = (sx / m, sy / m);
        let slope = points.iter().map(|(x, y)| (x - mx) * (y - my)).sum::<f64>()
            / points.iter().map(|(x, _)| (x - mx).powi(2)).sum::<f64>();
        assert!((slope + 0.5).abs() < 0.1, "{s:?}: slope {slope}");
    }
}
