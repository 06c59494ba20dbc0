//! Russian roulette keeps the estimate unbiased: every correct rule against closed forms and
//! against the same loop without roulette; the lecture's literal rule is caught being
//! biased where `max(beta) > 1`.
//!
//! Seeds are fixed; each test states its tolerance and the significance it implies.

use pt_testkit::ztest::{agreement_at, sidak_critical_z};
use russian_roulette::STAGE;
use russian_roulette::pt_core::builtin;
use russian_roulette::pt_core::params::split_flags;
use russian_roulette::pt_core::render::{Render, RenderSettings};
use russian_roulette::pt_core::{Scene, Technique};

fn render(options: &str, scene: &Scene, settings: &RenderSettings) -> Render {
    let given = split_flags(options).expect("well-formed options");
    let (mut t, _): (Box<dyn Technique>, _) = STAGE
        .technique(&given, scene)
        .unwrap_or_else(|e| panic!("{options}: {e}"));
    t.render(scene, settings, &|_| {})
}

/// `furnace-closed` with no depth cap: every pixel is `Le / (1 - a)`. The image mean of
/// 4x4 pixels at 1024 spp lies within 4 standard errors (two-sided p = 6.3e-5 per check).
/// Only rules whose estimator has finite variance are tested where it matters: a fixed q
/// makes the survivors' weight grow as `(a / (1 - q))^k`, whose second moment diverges once
/// `a^2 / (1 - q) >= 1` (a = 0.9 with q = 0.25), so `fixed:0.25` is tested at a = 0.5 only.
#[test]
fn no_depth_cap_gives_le_over_one_minus_albedo() {
    for a in [0.5f64, 0.9, 0.99] {
        let scene = builtin::load(&format!("furnace-closed:albedo={a}")).expect("valid");
        let mut rules = vec!["throughput", "mitsuba", "lecture"];
        if a == 0.5 {
            rules.push("fixed:0.25");
        }
        for rule in rules {
            for sampling in ["mis", "bsdf"] {
                let options = format!("--rr {rule} --sampling {sampling} --max-depth unlimited");
                let r = render(&options, &scene, &RenderSettings::new(4, 4, 1024));
                let (mean, se) = r.film.mean_with_standard_error();
                let expected = 1.0 / (1.0 - a);
                assert!(
                    (mean - expected).abs() <= 4.0 * se,
                    "a {a} {options}: {mean} +- {se} vs {expected}"
                );
            }
        }
    }
}

/// Roulette against the same loop without it, at the same depth cap (10) so both have one
/// expected image: per-pixel Z-test on 24x24 pixels with Sidak correction (alpha = 0.01 over
/// the 1728 channels), at least 99% of channels accepted, and image means within 4 standard
/// errors. The reference renders 2048 spp with another seed, each rule 512.
#[test]
fn roulette_agrees_with_no_roulette() {
    for scene in [builtin::cornell(), builtin::cornell_spheres()] {
        let reference = render(
            "--rr none --max-depth 10",
            &scene,
            &RenderSettings {
                seed: 1,
                ..RenderSettings::new(24, 24, 2048)
            },
        );
        let critical_z = sidak_critical_z(0.01, 24 * 24 * 3);
        for rule in ["throughput", "fixed:0.25", "mitsuba"] {
            let options = format!("--rr {rule} --max-depth 10");
            let r = render(&options, &scene, &RenderSettings::new(24, 24, 512));
            let ag = agreement_at(&r.film, &reference.film, critical_z);
            assert!(ag.accepted >= 0.99, "{} {options}: {ag:?}", scene.name);
            assert!(ag.mean_z < 4.0, "{} {options}: {ag:?}", scene.name);
        }
    }
}

/// A glass sphere in a constant environment of radiance 1 reflects and transmits all of it:
/// every pixel is 1 (up to the paths still inside after 50 bounces). A path inside the
/// glass carries `beta = 1 / 2.25`; the lecture's literal rule `q = 1 - max(beta)` ends
/// most of them there and divides the survivors by `max(beta)`, then, when they leave and
/// `beta` regains its factor 2.25, divides by `1 - q = max(beta) = 2.25` again: the light
/// that was reflected inside the glass comes out too dark. With 64x64 pixels at 64 spp over
/// the whole sphere the throughput rule is within 4 standard errors of 1 and the literal
/// rule more than 10 standard errors below it.
#[test]
fn the_lecture_rule_is_biased_behind_glass() {
    let scene = builtin::load("furnace:material=glass").expect("a built-in scene");
    let settings = RenderSettings::new(64, 64, 64);
    let run = |rule: &str| {
        let options = format!("--rr {rule} --rr-min-depth 0 --max-depth 50");
        render(&options, &scene, &settings)
            .film
            .mean_with_standard_error()
    };
    let (mean, se) = run("throughput");
    // Plus 1e-4 for f32 rounding: the throughput rule plays no roulette here (beta eta_scale
    // is 1 throughout), so its estimate has no variance.
    assert!(
        (mean - 1.0).abs() <= 4.0 * se + 1e-4,
        "throughput: {mean} +- {se}"
    );
    let (mean, se) = run("lecture");
    assert!(
        1.0 - mean > 10.0 * se,
        "lecture: {mean} +- {se} should be below 1"
    );
}
