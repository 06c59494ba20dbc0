//! `pt figures recursive-pt` and `pt figures iterative-pt` (lectures 3 and 4) at the quick
//! budget: every figure the lectures link is written, and the tables hold what the lectures
//! quote.

use std::path::Path;
use std::process::Command;

/// Runs `pt figures STAGE --quick --out-dir figs` in `dir` and returns the stage's directory.
fn figures(stage: &str, dir: &Path) -> std::path::PathBuf {
    let out = Command::new(env!("CARGO_BIN_EXE_pt"))
        .args(["figures", stage, "--quick", "--out-dir", "figs"])
        .current_dir(dir)
        .output()
        .expect("pt runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    dir.join("figs").join(stage)
}

fn assert_files(dir: &Path, names: &[String]) {
    for name in names {
        let image = pt_core::image_io::RgbImage::read(&dir.join(name))
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(image.width > 0 && image.height > 0, "{name}");
    }
}

#[test]
fn recursive_pt_figures_are_written() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = figures("recursive-pt", tmp.path());
    let mut names: Vec<String> = ["direct-only", "with-indirect", "reference"]
        .iter()
        .map(|n| format!("{n}.png"))
        .collect();
    for k in [0, 1, 2, 3, 4, 8] {
        names.push(format!("bounce-{k}.png"));
        names.push(format!("cumulative-{k}.png"));
    }
    for spp in [1, 4, 16] {
        names.push(format!("kajiya-{spp}spp.png"));
        names.push(format!("direct-indirect-{spp}spp.png"));
    }
    for what in ["camera-only", "camera-and-specular", "kajiya", "lost"] {
        names.push(format!("cornell-spheres-{what}.png"));
    }
    assert_files(&dir, &names);
    let table = std::fs::read_to_string(dir.join("table.md")).unwrap();
    for needle in [
        "| 5 to 7 |",
        "| Kajiya | 16 |",
        "| direct + indirect | 16 |",
        "camera-only",
        "The camera-only rule loses",
    ] {
        assert!(table.contains(needle), "table.md lacks {needle}:\n{table}");
    }
}

#[test]
fn iterative_pt_figures_are_written() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = figures("iterative-pt", tmp.path());
    let mut names: Vec<String> = ["recursive", "iterative", "difference"]
        .iter()
        .map(|n| format!("{n}.png"))
        .collect();
    for what in ["reference", "mis", "nee", "bsdf"] {
        names.push(format!("glossy-lights-{what}.png"));
    }
    assert_files(&dir, &names);
    let table = std::fs::read_to_string(dir.join("table.md")).unwrap();
    for needle in [
        "| largest absolute difference |",
        "| mis |",
        "| nee |",
        "| bsdf |",
    ] {
        assert!(table.contains(needle), "table.md lacks {needle}:\n{table}");
    }
}

#[test]
fn path_guiding_figures_are_written() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = figures("path-guiding", tmp.path());
    let mut names = Vec::new();
    for scene in ["two-rooms", "cornell-ceiling", "cornell"] {
        for what in [
            "baseline",
            "guided",
            "guided-learned",
            "relmse",
            "iterations",
            "leaves",
            "dtree-0",
            "dtree-1",
            "dtree-2",
        ] {
            names.push(format!("{scene}-{what}.png"));
        }
    }
    assert_files(&dir, &names);
    let table = std::fs::read_to_string(dir.join("table.md")).unwrap();
    for needle in [
        "| path-guiding |",
        "| russian-roulette |",
        "guiding_nodes",
        "guiding_memory_mb",
        "guiding_training_share",
        "relMSE x spp",
    ] {
        assert!(table.contains(needle), "table.md lacks {needle}:\n{table}");
    }
}
