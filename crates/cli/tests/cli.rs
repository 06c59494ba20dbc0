//! The `pt` command-line contract of DESIGN.md: listings, render with `--stats`, compare,
//! and exit code 2 with no output file on bad input.

use std::path::Path;

mod common;
use common::pt;

fn files_in(dir: &Path) -> usize {
    std::fs::read_dir(dir).expect("readable").count()
}

#[test]
fn stages_and_scenes_are_listed() {
    let dir = tempfile::tempdir().unwrap();
    let stages = String::from_utf8(pt(&["stages"], dir.path()).stdout).unwrap();
    assert!(stages.contains("debug"));
    let scenes = String::from_utf8(pt(&["scenes"], dir.path()).stdout).unwrap();
    for name in [
        "cornell",
        "furnace",
        "furnace-closed",
        "plane-light",
        "whitted",
        "env-sun",
        "glossy-lights",
    ] {
        assert!(scenes.contains(name), "{name} missing from `pt scenes`");
    }
}

#[test]
fn render_writes_image_and_stats() {
    let dir = tempfile::tempdir().unwrap();
    let out = pt(
        &[
            "render", "--stage", "debug", "--scene", "furnace", "--spp", "2", "--width", "16",
            "--height", "12", "--out", "a.exr", "--stats", "s.json",
        ],
        dir.path(),
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stats: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("s.json")).unwrap()).unwrap();
    for key in [
        "stage",
        "scene",
        "width",
        "height",
        "spp",
        "seed",
        "seconds",
        "samples_per_second",
        "rays_per_second",
        "mean_rgb",
        "nonfinite_samples",
    ] {
        assert!(stats.get(key).is_some(), "stats lack {key}");
    }
    assert_eq!(stats["width"], 16);
    assert_eq!(stats["spp"], 2);
    let image = pt_core::image_io::RgbImage::read(&dir.path().join("a.exr")).unwrap();
    assert_eq!((image.width, image.height), (16, 12));
}

#[test]
fn compare_reports_metrics_as_json() {
    let dir = tempfile::tempdir().unwrap();
    for (name, aov) in [("a.pfm", "albedo"), ("b.pfm", "normals")] {
        let args = [
            "render", "--stage", "debug", "--scene", "furnace", "--spp", "1", "--width", "8",
            "--height", "8", "--aov", aov, "--out", name,
        ];
        assert!(pt(&args, dir.path()).status.success());
    }
    let out = pt(
        &[
            "compare", "a.pfm", "b.pfm", "--json", "m.json", "--diff", "d.png",
        ],
        dir.path(),
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let m: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("m.json")).unwrap()).unwrap();
    for key in ["mse", "relmse", "mae", "mean_a", "mean_b"] {
        assert!(m[key].as_f64().is_some(), "metrics lack {key}");
    }
    assert!(m["mse"].as_f64().unwrap() > 0.0);
    assert!(dir.path().join("d.png").exists());
}

#[test]
fn bad_input_exits_2_names_the_value_and_writes_nothing() {
    let cases: &[(&[&str], &str)] = &[
        (
            &["render", "--scene", "no-such-scene", "--out", "x.png"],
            "no-such-scene",
        ),
        (
            &["render", "--stage", "no-such-stage", "--out", "x.png"],
            "no-such-stage",
        ),
        (
            &[
                "render", "--stage", "debug", "--aov", "colour", "--out", "x.png",
            ],
            "colour",
        ),
        (
            &[
                "render",
                "--stage",
                "whitted",
                "--sampling",
                "nee",
                "--out",
                "x.png",
            ],
            "stage 'whitted' takes no --sampling; it takes --max-depth, --light-samples, --glass, --ambient",
        ),
        (
            &[
                "render",
                "--stage",
                "iterative-pt",
                "--max-depth",
                "unlimited",
                "--out",
                "x.png",
            ],
            "unlimited",
        ),
        (
            &["render", "--max-depth", "-1", "--out", "x.png"],
            "--max-depth -1",
        ),
        (&["render", "--spp", "0", "--out", "x.png"], "--spp"),
        (&["render", "--spp", "1", "--out", "x.bmp"], "x.bmp"),
        (
            &["compare", "missing-a.png", "missing-b.png"],
            "missing-a.png",
        ),
    ];
    for (args, named) in cases {
        let dir = tempfile::tempdir().unwrap();
        let out = pt(args, dir.path());
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(
            stderr.contains(named),
            "{args:?} should name {named}: {stderr}"
        );
        assert_eq!(files_in(dir.path()), 0, "{args:?} left a file behind");
    }
    // The valid choices are listed too.
    let dir = tempfile::tempdir().unwrap();
    let stderr = String::from_utf8(pt(&["render", "--scene", "nope"], dir.path()).stderr).unwrap();
    assert!(stderr.contains("cornell") && stderr.contains("glossy-lights"));
}

#[test]
fn scene_files_render_and_their_errors_are_located() {
    let dir = tempfile::tempdir().unwrap();
    let scenes = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/cornell.toml");
    let scenes = scenes.to_str().unwrap();
    let args = [
        "render", "--scene", scenes, "--spp", "1", "--width", "8", "--height", "8", "--out",
        "a.png",
    ];
    let out = pt(&args, dir.path());
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    std::fs::write(
        dir.path().join("bad.toml"),
        "[camera]\nfrom = [0, 0, 1]\nto = [0, 0, 0]\nfov = \"wide\"\n",
    )
    .unwrap();
    let out = pt(
        &["render", "--scene", "bad.toml", "--out", "b.png"],
        dir.path(),
    );
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("bad.toml:4:7"), "{stderr}");
    assert!(!dir.path().join("b.png").exists());
}

#[test]
fn figures_writes_the_table_and_the_plot_and_refuses_unknown_stages() {
    let dir = tempfile::tempdir().unwrap();
    let out = pt(
        &["figures", "mc-estimator", "--quick", "--out-dir", "figs"],
        dir.path(),
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stage_dir = dir.path().join("figs/mc-estimator");
    let table = std::fs::read_to_string(stage_dir.join("table.md")).unwrap();
    for needle in [
        "| env-sun | env |",
        "many-lights",
        "glossy-lights",
        "efficiency",
    ] {
        assert!(table.contains(needle), "table.md lacks {needle}:\n{table}");
    }
    let plot = pt_core::image_io::RgbImage::read(&stage_dir.join("convergence.png")).unwrap();
    assert!(plot.width > 0 && plot.height > 0);
    assert!(stage_dir.join("env-sun-uniform-1spp.png").exists());

    let dir = tempfile::tempdir().unwrap();
    let out = pt(&["figures", "nope"], dir.path());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("nope") && stderr.contains("mc-estimator"),
        "{stderr}"
    );
    assert_eq!(
        files_in(dir.path()),
        0,
        "`pt figures nope` left a file behind"
    );
}

#[test]
fn whitted_figures_write_the_depth_sequence_and_the_table() {
    let dir = tempfile::tempdir().unwrap();
    let out = pt(
        &["figures", "whitted", "--quick", "--out-dir", "figs"],
        dir.path(),
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stage_dir = dir.path().join("figs/whitted");
    for scene in ["mirrors", "glass"] {
        for depth in [1, 2, 3, 10] {
            let png = stage_dir.join(format!("{scene}-d{depth}.png"));
            let image = pt_core::image_io::RgbImage::read(&png).unwrap();
            assert!(image.width > 0 && image.height > 0, "{}", png.display());
        }
    }
    for file in [
        "whitted-d10.png",
        "glass-reference.png",
        "whitted-constant-1spp.png",
        "whitted-sampled-1spp.png",
        "whitted-sampled-d10.png",
        "whitted-32x24.png",
    ] {
        assert!(stage_dir.join(file).exists(), "{file}");
    }
    let table = std::fs::read_to_string(stage_dir.join("table.md")).unwrap();
    for needle in [
        "| mirrors-d1.png | mirrors | 1 | sampled |",
        "| glass-d10.png | glass | 10 | sampled |",
        "| whitted-d10.png | whitted | 10 | constant |",
        "rays/pixel",
        "| stochastic |",
        "RMSE glass pixels",
        "| whitted-constant-1spp.png | constant | 1 |",
        "| whitted-sampled-1spp.png | sampled | 1 |",
        "the fastest of 3 renders",
        "| whitted-32x24.png |",
    ] {
        assert!(table.contains(needle), "table.md lacks {needle}:\n{table}");
    }
}

/// A Mitsuba scene renders with its `$parameters` from `--param`, its depth suggestion
/// (max_depth 8: 7 bounces) and its ignored properties said on stderr; `--param` for a
/// non-XML scene, an undefined parameter and an unlimited depth for a stage that needs a
/// cap exit with code 2 and write nothing.
#[test]
fn mitsuba_scenes_render_with_their_parameters() {
    let dir = tempfile::tempdir().unwrap();
    let xml = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/cornell.xml");
    let xml = xml.to_str().unwrap();
    let args = [
        "render", "--scene", xml, "--param", "spp=2", "--param", "res=8", "--out", "a.exr",
        "--stats", "s.json",
    ];
    let out = pt(&args, dir.path());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(stderr.contains("warning: `near_clip`"), "{stderr}");
    let stats: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("s.json")).unwrap()).unwrap();
    assert_eq!(
        (stats["width"].clone(), stats["spp"].clone()),
        (8.into(), 2.into())
    );
    assert_eq!(stats["max_depth"], 7);
    let refused = [
        vec![
            "render", "--scene", "cornell", "--param", "spp=2", "--out", "b.png",
        ],
        vec!["render", "--scene", xml, "--param", "spp", "--out", "b.png"],
    ];
    for args in refused {
        let out = pt(&args, dir.path());
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains("--param"), "{stderr}");
    }
    let sensor = "<sensor type=\"perspective\"><float name=\"fov\" value=\"40\"/></sensor>";
    for (name, body, needle) in [
        (
            "undefined.xml",
            format!("{sensor}<shape type=\"sphere\"><float name=\"radius\" value=\"$r\"/></shape>"),
            "undefined.xml:1:",
        ),
        (
            "unlimited.xml",
            format!("{sensor}<integrator type=\"path\"/>"),
            "unlimited",
        ),
    ] {
        std::fs::write(
            dir.path().join(name),
            format!("<scene version=\"3.0.0\">{body}</scene>"),
        )
        .unwrap();
        // Stage 4 refuses the unlimited depth a Mitsuba scene without max_depth suggests.
        let args = [
            "render",
            "--stage",
            "iterative-pt",
            "--scene",
            name,
            "--out",
            "c.png",
        ];
        let out = pt(&args, dir.path());
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{name}: {stderr}");
        assert!(stderr.contains(needle), "{name}: {stderr}");
    }
    assert!(!dir.path().join("b.png").exists() && !dir.path().join("c.png").exists());
}
