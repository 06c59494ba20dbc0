//! Binary PNG snapshots (64x64), rendered through the stages' entries as `pt render` does:
//! every built-in scene under the albedo view, every mc-estimator strategy, Whitted's depth
//! sequence and the path tracers of stages 3 and 4.
//!
//! Review changes with `cargo insta review` (or delete the `.snap` files and re-run with
//! `INSTA_UPDATE=always`), then look at the new PNGs before committing them.

use pt_core::builtin;
use pt_core::render::RenderSettings;
use pt_tests::{png_bytes, render_stage};

#[test]
fn albedo_of_every_builtin_scene() {
    for name in builtin::names() {
        let scene = builtin::load(name).expect("listed scenes exist");
        let r = render_stage(
            "debug",
            "--aov albedo",
            &scene,
            &RenderSettings::new(64, 64, 4),
        );
        insta::assert_binary_snapshot!(&format!("albedo-{name}.png"), png_bytes(&r));
    }
}

/// Every mc-estimator strategy on `plane-light` (64x64, 16 spp): the noise pattern of each
/// estimator is part of the picture.
#[test]
fn mc_estimator_strategies_on_plane_light() {
    let scene = builtin::plane_light();
    for name in mc_estimator::Strategy::NAMES {
        if name == "env" {
            continue; // plane-light has no environment
        }
        let options = format!("--strategy {name}");
        let r = render_stage(
            "mc-estimator",
            &options,
            &scene,
            &RenderSettings::new(64, 64, 16),
        );
        insta::assert_binary_snapshot!(&format!("plane-light-{name}.png"), png_bytes(&r));
    }
}

/// Whitted's depth sequence (64x64, 4 spp): mirrors and glass at depth 1, 2, 3 and 10, and
/// the `whitted` scene at depth 10. Depth counts bounces: depth 1 is direct light, and every
/// further level one more mirror or glass bounce.
#[test]
fn whitted_depth_sequence() {
    let runs = [
        ("mirrors", [1, 2, 3, 10].as_slice()),
        ("glass", &[1, 2, 3, 10]),
        ("whitted", &[10]),
    ];
    for (name, depths) in runs {
        let scene = builtin::load(name).expect("listed scenes exist");
        for &max_depth in depths {
            let options = format!("--max-depth {max_depth}");
            let r = render_stage("whitted", &options, &scene, &RenderSettings::new(64, 64, 4));
            insta::assert_binary_snapshot!(
                &format!("whitted-{name}-d{max_depth}.png"),
                png_bytes(&r)
            );
        }
    }
}

/// Stages 3 and 4 on `cornell` (64x64, 16 spp, max depth 5): Kajiya, direct + indirect, and
/// the path loop with MIS, NEE only and BSDF only.
#[test]
fn path_tracers_on_cornell() {
    let scene = builtin::cornell();
    let runs = [
        ("recursive-pt", "--integrator kajiya", "kajiya-d5"),
        (
            "recursive-pt",
            "--integrator direct-indirect",
            "direct-indirect-d5",
        ),
        ("iterative-pt", "--sampling mis", "path-mis-d5"),
        ("iterative-pt", "--sampling nee", "path-nee-d5"),
        ("iterative-pt", "--sampling bsdf", "path-bsdf-d5"),
    ];
    for (stage, options, file) in runs {
        let options = format!("{options} --max-depth 5");
        let r = render_stage(stage, &options, &scene, &RenderSettings::new(64, 64, 16));
        insta::assert_binary_snapshot!(&format!("cornell-{file}.png"), png_bytes(&r));
    }
}

/// Stage 5's roulette rules on `cornell-spheres` (64x64, 16 spp, max depth 8): the noise
/// each rule trades for speed is part of the picture.
#[test]
fn roulette_rules_on_cornell_spheres() {
    let scene = builtin::cornell_spheres();
    for rule in [
        "none",
        "fixed:0.25",
        "fixed:0.9",
        "throughput",
        "lecture",
        "mitsuba",
    ] {
        let options = format!("--rr {rule} --max-depth 8");
        let r = render_stage(
            "russian-roulette",
            &options,
            &scene,
            &RenderSettings::new(64, 64, 16),
        );
        let file = rule.replace([':', '.'], "-");
        insta::assert_binary_snapshot!(&format!("roulette-{file}.png"), png_bytes(&r));
    }
}

/// Stage 6 on `cornell-ceiling` (64x64, 60 spp: iterations of 4, 8 and 16 spp train the
/// guide, the last 32 make the image alone, throughput roulette from the second bounce), with the
/// paper's guide and with the learned fraction and the stochastic filter: the learned tree decides every guided direction, so any change
/// to learning or sampling shows.
#[test]
fn path_guiding_on_cornell_ceiling() {
    if !pt_tests::checks("path-guiding") {
        return; // the quadtree's sampling is lecture 6's exercise
    }
    let scene = builtin::cornell_ceiling();
    for (name, options) in [
        (
            "paper",
            "--bsdf-fraction 0.5 --iterations last --rr throughput --rr-min-depth 1",
        ),
        (
            "learned",
            "--bsdf-fraction learn --spatial-filter stochastic --iterations last --rr throughput --rr-min-depth 1",
        ),
    ] {
        let r = render_stage(
            "path-guiding",
            options,
            &scene,
            &RenderSettings::new(64, 64, 60),
        );
        insta::assert_binary_snapshot!(&format!("guiding-{name}.png"), png_bytes(&r));
    }
}
