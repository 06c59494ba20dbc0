//! Cross-stage agreement: where two stages have the same expected image, their renders agree
//! statistically (per-pixel Z-tests at alpha = 0.01, and image means within 4 standard
//! errors).
//!
//! With alpha = 0.01 a correct pair accepts 99% of pixel channels on average; requiring 97%
//! over >= 3072 channels fails a correct pair with probability below 1e-6 (binomial tail).

use mc_estimator::{DirectLighting, Heuristic, Strategy};
use pt_core::builtin;
use pt_core::light::LightSelect;
use pt_testkit::ztest::{agreement, sidak_critical_z};
use pt_tests::render_with;
use whitted::{GlassMode, Whitted};

/// Whitted's tracer on scenes without mirrors or glass is stage 1's direct lighting: it must
/// agree with the MIS estimator (a different estimator of the same image).
#[test]
fn whitted_agrees_with_direct_lighting_without_specular_surfaces() {
    for scene in [
        builtin::cornell(),
        builtin::plane_light(),
        builtin::many_lights(),
    ] {
        assert!(!scene.features.delta_bsdfs);
        let w = Whitted {
            max_depth: 5,
            light_samples: 1,
            glass: GlassMode::Both,
        };
        let d = DirectLighting {
            strategy: Strategy::Mis(LightSelect::Power, Heuristic::Power),
            samples: 1,
        };
        let a = render_with(&scene, &w, 32, 32, 64, 0);
        let b = render_with(&scene, &d, 32, 32, 64, 0);
        let ag = agreement(&a.film, &b.film);
        assert!(ag.accepted >= 0.97, "{}: {ag:?}", scene.name);
        assert!(ag.mean_z < 4.0, "{}: {ag:?}", scene.name);
    }
}

/// Stages 3 and 4 on `cornell` at equal max depth (5): Kajiya, direct + indirect, iterative
/// NEE-only and iterative MIS against a shared reference (iterative MIS, 8192 spp). Per-pixel
/// Z-test with Sidak correction over the 24x24x3 pixel channels (alpha = 0.01 overall:
/// critical |z| = 4.45); pass when at least 99% of channels accept; image means within 4
/// standard errors.
///
/// Kajiya gets 8192 spp: where the box is lit only indirectly its estimate is dominated by
/// rare paths that happen to hit the small light, and at 2048 spp the sample variance misses
/// them (observed: 19 of 1728 channels rejected, all in such regions; at 32768 spp those
/// pixels match the reference).
#[test]
fn path_tracers_agree_on_cornell() {
    use iterative_pt::{PathTracer, Sampling};
    use pt_core::Integrator;
    use recursive_pt::{DirectIndirect, Kajiya};
    let scene = builtin::cornell();
    let (w, h, d) = (24, 24, 5);
    let reference = render_with(&scene, &PathTracer::new(d, Sampling::Mis), w, h, 8192, 0);
    let critical_z = sidak_critical_z(0.01, (w * h * 3) as usize);
    let candidates: [(Box<dyn Integrator>, u32); 4] = [
        (Box::new(Kajiya { max_depth: d }), 8192),
        (Box::new(DirectIndirect::new(d)), 512),
        (Box::new(PathTracer::new(d, Sampling::NeeOnly)), 512),
        (Box::new(PathTracer::new(d, Sampling::Mis)), 512),
    ];
    for (i, spp) in candidates {
        let r = pt_tests::render_with(&scene, i.as_ref(), w, h, spp, 0);
        let ag = pt_testkit::ztest::agreement_at(&r.film, &reference.film, critical_z);
        assert!(ag.accepted >= 0.99, "{}: {ag:?}", i.name());
        assert!(ag.mean_z < 4.0, "{}: {ag:?}", i.name());
    }
}
