//! Guided rendering as `pt render --stage path-guiding` runs it: unbiased (closed forms and a
//! per-pixel Z-test against stage 5), the same image for any thread count, and within its
//! memory cap. Every render here trains: its budget spans several iterations, and the
//! spatial threshold is lowered so that the S-tree splits even on small images.
//!
//! Seeds are fixed; each test states its tolerance and the significance it implies.

use path_guiding::STAGE;
use path_guiding::pt_core::builtin;
use path_guiding::pt_core::params::split_flags;
use path_guiding::pt_core::render::{Render, RenderSettings};
use path_guiding::pt_core::{Scene, Technique};
use pt_testkit::ztest::{agreement_at, sidak_critical_z};

fn render_with(
    stage: &path_guiding::pt_core::technique::Stage,
    options: &str,
    scene: &Scene,
    settings: &RenderSettings,
) -> Render {
    let given = split_flags(options).expect("well-formed options");
    let (mut t, _): (Box<dyn Technique>, _) = stage
        .technique(&given, scene)
        .unwrap_or_else(|e| panic!("{options}: {e}"));
    t.render(scene, settings, &|_| {})
}

fn render(options: &str, scene: &Scene, settings: &RenderSettings) -> Render {
    render_with(&STAGE, options, scene, settings)
}

/// A detail of the render's statistics.
fn detail(r: &Render, name: &str) -> f64 {
    r.stats
        .details
        .iter()
        .find(|(n, _)| *n == name)
        .unwrap_or_else(|| panic!("no detail {name}"))
        .1
}

/// The variants the tests render: the paper's guide with the stage's defaults (every
/// iteration's samples in the image, roulette from the ninth bounce), and the learned
/// fraction with the stochastic filter at one sample per pass, its image made of every
/// iteration, in spatial trees keyed by orientation.
const VARIANTS: [&str; 2] = [
    "--spatial-threshold 500",
    "--spatial-threshold 500 --bsdf-fraction learn --spatial-filter stochastic --pass-spp 1 --iterations all --orientations keyed --rr throughput",
];

/// Closed forms after training: `furnace` (a diffuse sphere of albedo 0.8 under a constant
/// sky: 0.8 on it) and `furnace-closed` with albedo 0.9 and no depth cap (`Le / (1 - a)`
/// = 10 everywhere). 8 x 8 pixels at 256 spp (four or more iterations); the image mean lies
/// within 4 standard errors (two-sided p = 6.3e-5 per check), plus 1e-4 relative for f32
/// rounding.
#[test]
fn trained_guiding_keeps_the_known_answers() {
    let cases = [
        (pt_testkit::known::furnace(), 0.8),
        (
            builtin::load("furnace-closed:albedo=0.9").expect("a built-in scene"),
            10.0,
        ),
    ];
    for (scene, expected) in cases {
        for options in VARIANTS {
            let r = render(options, &scene, &RenderSettings::new(8, 8, 256));
            assert!(detail(&r, "guiding_iterations") >= 4.0);
            let (mean, se) = r.film.mean_with_standard_error();
            assert!(
                (mean - expected).abs() <= 4.0 * se + 1e-4 * expected,
                "{} {options}: {mean} +- {se} vs {expected}",
                scene.name
            );
        }
    }
}

/// Guided rendering against stage 5 (the same loop and roulette with BSDF sampling) on
/// `cornell` and `cornell-ceiling`: per-pixel Z-test on 24 x 24 pixels with Šidák's
/// correction (alpha = 0.01 over the 1728 channels), at least 99% of channels accepted,
/// and image means within 4 combined standard errors. The reference renders 2048 spp with
/// another seed; the guided renders 512 (the image from every iteration).
#[test]
fn guiding_agrees_with_stage_5() {
    let critical_z = sidak_critical_z(0.01, 24 * 24 * 3);
    for scene in [builtin::cornell(), builtin::cornell_ceiling()] {
        let reference = render_with(
            &path_guiding::russian_roulette::STAGE,
            "",
            &scene,
            &RenderSettings {
                seed: 1,
                ..RenderSettings::new(24, 24, 2048)
            },
        );
        for options in VARIANTS {
            let r = render(options, &scene, &RenderSettings::new(24, 24, 512));
            assert!(
                detail(&r, "guiding_spatial_leaves") > 1.0,
                "the S-tree split"
            );
            let ag = agreement_at(&r.film, &reference.film, critical_z);
            assert!(ag.accepted >= 0.99, "{} {options}: {ag:?}", scene.name);
            assert!(ag.mean_z < 4.0, "{} {options}: {ag:?}", scene.name);
        }
    }
}

/// One and two threads give bit-identical images, ray counts and trees (node counts) on
/// `cornell-spheres` (mirror, glass, diffuse) after five iterations.
#[test]
fn trained_guiding_is_deterministic_across_thread_counts() {
    let scene = builtin::cornell_spheres();
    for options in VARIANTS {
        let settings = |threads| RenderSettings {
            threads,
            seed: 5,
            ..RenderSettings::new(20, 18, 160)
        };
        let a = render(options, &scene, &settings(1));
        let b = render(options, &scene, &settings(2));
        assert!(detail(&a, "guiding_iterations") >= 4.0);
        assert_eq!(a.film, b.film, "{options}");
        assert_eq!(a.stats.rays, b.stats.rays, "{options}");
        for name in ["guiding_spatial_leaves", "guiding_nodes", "guiding_records"] {
            assert_eq!(detail(&a, name), detail(&b, name), "{options}: {name}");
        }
        let c = render(
            options,
            &scene,
            &RenderSettings {
                seed: 6,
                ..settings(2)
            },
        );
        assert_ne!(a.film, c.film, "another seed, another image");
    }
}

/// `--guiding-memory` holds: with a cap of 20 kB the tree's peak memory stays under it,
/// while without one the same render's tree grows past it.
#[test]
fn the_memory_cap_holds() {
    let scene = builtin::cornell();
    let settings = RenderSettings::new(32, 32, 252);
    let capped = render(
        "--spatial-threshold 200 --guiding-memory 0.02",
        &scene,
        &settings,
    );
    let free = render("--spatial-threshold 200", &scene, &settings);
    assert!(detail(&capped, "guiding_memory_mb") <= 0.02);
    assert!(detail(&free, "guiding_memory_mb") > 0.02);
    assert!(detail(&free, "guiding_nodes") > detail(&capped, "guiding_nodes"));
}
