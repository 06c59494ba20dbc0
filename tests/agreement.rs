//! Cross-stage agreement: where two stages have the same expected image, their renders agree
//! statistically (per-pixel Z-tests at alpha = 0.01, and image means within 4 standard
//! errors).
//!
//! With alpha = 0.01 a correct pair accepts 99% of pixel channels on average; requiring 97%
//! over >= 3072 channels fails a correct pair with probability below 1e-6 (binomial tail).

use mc_estimator::{DirectLighting, Heuristic, Strategy};
use pt_core::builtin;
use pt_core::light::LightSelect;
use pt_tests::{agreement, render_with};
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
