//! Cross-stage agreement: where two stages have the same expected image, their renders agree
//! statistically (per-pixel Z-tests at alpha = 0.01, and image means within 4 standard
//! errors). Every render goes through the stages' entries, as `pt render` does. A comparison
//! runs only when both its stages are checked ([`pt_tests::checks`]), so `just check
//! recursive-pt` needs nothing of stage 4.
//!
//! With alpha = 0.01 a correct pair accepts 99% of pixel channels on average; requiring 97%
//! over >= 3072 channels fails a correct pair with probability below 1e-6 (binomial tail).

use pt_core::builtin;
use pt_core::render::RenderSettings;
use pt_testkit::ztest::{agreement, agreement_at, sidak_critical_z};
use pt_tests::render_stage;

/// Whitted's tracer on scenes without mirrors or glass is stage 1's direct lighting: it must
/// agree with the MIS estimator (a different estimator of the same image).
#[test]
fn whitted_agrees_with_direct_lighting_without_specular_surfaces() {
    if !pt_tests::checks("whitted") {
        return;
    }
    for scene in [
        builtin::cornell(),
        builtin::plane_light(),
        builtin::many_lights(),
    ] {
        assert!(!scene.features.delta_bsdfs);
        let settings = RenderSettings::new(32, 32, 64);
        let a = render_stage("whitted", "--max-depth 5", &scene, &settings);
        let b = render_stage("mc-estimator", "--strategy mis", &scene, &settings);
        let ag = agreement(&a.film, &b.film);
        assert!(ag.accepted >= 0.97, "{}: {ag:?}", scene.name);
        assert!(ag.mean_z < 4.0, "{}: {ag:?}", scene.name);
    }
}

/// Stages 3 and 4 on `cornell` at equal max depth (5): Kajiya, direct + indirect, iterative
/// NEE-only and iterative MIS against a shared reference (stage 3's direct + indirect, 8192
/// spp, another seed), each stage only when it is checked. Per-pixel Z-test with Sidak
/// correction over the 24x24x3 pixel channels (alpha = 0.01 overall: critical |z| = 4.53);
/// pass when at least 99% of channels accept; image means within 4 standard errors.
///
/// Kajiya gets 8192 spp: where the box is lit only indirectly its estimate is dominated by
/// rare paths that happen to hit the small light, and at 2048 spp the sample variance misses
/// them (observed: 19 of 1728 channels rejected, all in such regions; at 32768 spp those
/// pixels match the reference).
#[test]
fn path_tracers_agree_on_cornell() {
    if !pt_tests::checks("recursive-pt") {
        return;
    }
    let scene = builtin::cornell();
    let (w, h) = (24, 24);
    let reference_settings = RenderSettings {
        seed: 1,
        ..RenderSettings::new(w, h, 8192)
    };
    let reference = render_stage(
        "recursive-pt",
        "--integrator direct-indirect --max-depth 5",
        &scene,
        &reference_settings,
    );
    let critical_z = sidak_critical_z(0.01, (w * h * 3) as usize);
    let candidates = [
        ("recursive-pt", "--integrator kajiya", 8192),
        ("recursive-pt", "--integrator direct-indirect", 512),
        ("iterative-pt", "--sampling nee", 512),
        ("iterative-pt", "--sampling mis", 512),
    ];
    for (stage, options, spp) in candidates {
        if !pt_tests::checks(stage) {
            continue;
        }
        let options = format!("{options} --max-depth 5");
        let r = render_stage(stage, &options, &scene, &RenderSettings::new(w, h, spp));
        let ag = agreement_at(&r.film, &reference.film, critical_z);
        assert!(ag.accepted >= 0.99, "{stage} {options}: {ag:?}");
        assert!(ag.mean_z < 4.0, "{stage} {options}: {ag:?}");
    }
}
