//! Scale and translation invariance of the image (issue 13, item 2): a built-in scene moved
//! by its placement parameters (`cornell:scale=1e3,dx=1e4`, see
//! `pt_core::scene::placement`) renders the same expected image as where it was built.
//!
//! Each moved scene is rendered with another seed than the original, so the two films are
//! independent estimates of one image if the move changes nothing. Every pixel channel is
//! Z-tested (difference of the means over their combined standard error) at family-wise
//! level alpha = 0.01 with Šidák's correction over the image's channels, and at least 99%
//! of the channels must accept; the image means must agree within the Šidák critical value
//! over all the cases of the test. A leak of light through the boxes' corners, shadow acne
//! or a lost light would shift many pixels by many standard errors. Seeds are fixed, so the
//! test is deterministic.

use pt_core::builtin;
use pt_core::render::{Render, RenderSettings};
use pt_core::scene::Scene;
use pt_testkit::ztest::{agreement_at, sidak_critical_z};
use pt_tests::render_stage;

/// Renders `scene` with `stage` and `options` at `size` x `size`, `spp` samples, `seed`.
fn render(stage: &str, options: &str, scene: &Scene, size: u32, spp: u32, seed: u64) -> Render {
    let settings = RenderSettings {
        seed,
        threads: 2,
        ..RenderSettings::new(size, size, spp)
    };
    let r = render_stage(stage, options, scene, &settings);
    assert_eq!(r.stats.nonfinite_samples, 0, "{stage} on {}", scene.name);
    r
}

/// Checks that every placement of `name` in `moves` renders the image of the original, and
/// prints each case's acceptance rate and image-mean z.
fn assert_invariant(name: &str, stage: &str, options: &str, moves: &[&str], size: u32, spp: u32) {
    let original = builtin::load(name).expect("a built-in scene");
    let reference = render(stage, options, &original, size, spp, 1);
    let channels = (size * size * 3) as usize;
    let pixel_z = sidak_critical_z(0.01, channels);
    let mean_z = sidak_critical_z(0.01, moves.len());
    for m in moves {
        let spec = format!("{name}:{m}");
        let moved = builtin::load(&spec).unwrap_or_else(|e| panic!("{spec}: {e}"));
        let r = render(stage, options, &moved, size, spp, 2);
        let a = agreement_at(&reference.film, &r.film, pixel_z);
        println!(
            "{spec} ({}, {size}x{size}, {spp} spp): {:.2}% of {channels} channels accepted at |z| <= {pixel_z:.2}, image mean z = {:.2}",
            format!("{stage} {options}").trim_end(),
            100.0 * a.accepted,
            a.mean_z
        );
        assert!(
            a.accepted >= 0.99,
            "{spec}: only {:.2}% of channels agree",
            100.0 * a.accepted
        );
        assert!(
            a.mean_z <= mean_z,
            "{spec}: image means differ by {:.2} standard errors",
            a.mean_z
        );
    }
}

/// `cornell` scaled by 1e-4 to 1e4 (camera included), moved 1e4 along each axis, and both
/// at once, with the default path tracer (32 x 32 pixels, 64 samples: 3072 channels tested
/// at |z| <= 4.65 each).
#[test]
fn cornell_is_invariant_under_scale_and_translation() {
    assert_invariant(
        "cornell",
        "russian-roulette",
        "",
        &[
            "scale=1e-4",
            "scale=1e-3",
            "scale=1e3",
            "scale=1e4",
            "dx=1e4",
            "dy=1e4",
            "dz=-1e4",
            "scale=1e-3,dx=-5,dy=5,dz=5",
            "scale=1e3,dx=1e7",
        ],
        32,
        64,
    );
}

/// `whitted` (a point light, whose intensity the placement scales by `scale^2`, glass, a
/// mirror and the sky) with Whitted's tracer, scaled and moved (24 x 24 pixels, 16 samples).
#[test]
fn whitted_is_invariant_under_scale_and_translation() {
    assert_invariant(
        "whitted",
        "whitted",
        "",
        &["scale=1e-3", "scale=1e3", "dx=1e3,dy=-1e3"],
        24,
        16,
    );
}

/// Where f32 cannot hold the scene, the loader refuses it and says why: 1e5 from the origin
/// is more than 16384 times the size of the cornell box (with its camera); scales outside
/// [1e-6, 1e6] and non-numbers are refused by the parameter table.
#[test]
fn placements_f32_cannot_hold_are_refused() {
    for (spec, needle) in [
        ("cornell:dx=1e5", "f32 holds coordinates to 2^-24"),
        ("cornell:scale=1e-3,dy=1000", "move it closer to the origin"),
        (
            "cornell:scale=1e-7",
            "scale 1e-7: must lie in [0.000001, 1000000]",
        ),
        ("cornell:dz=inf", "dz inf"),
    ] {
        let e = builtin::load(spec).map(|_| ()).unwrap_err().to_string();
        assert!(e.contains(needle), "{spec}: {e}");
    }
    assert!(
        builtin::load("cornell:dx=2e4").is_ok(),
        "2e4 is within the limit"
    );
}
