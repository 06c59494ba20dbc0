//! Impossible requests to `pt` (issue 13, item 5): each exits with code 2 before any
//! rendering, with a message naming the option or the file and what is wrong, and leaves no
//! file behind.

use std::path::Path;

mod common;
use common::pt;

/// The names of the entries of `dir`.
fn entries(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .expect("readable")
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// Runs `args` in a directory holding `files` (name, contents): exit code 2, stderr names
/// every one of `needles`, and the directory holds only `files` afterwards.
#[track_caller]
fn refused(args: &[&str], files: &[(&str, &[u8])], needles: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    for (name, bytes) in files {
        std::fs::write(dir.path().join(name), bytes).unwrap();
    }
    let before = entries(dir.path());
    let out = pt(args, dir.path());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
    for needle in needles {
        assert!(
            stderr.contains(needle),
            "{args:?} should name {needle:?}: {stderr}"
        );
    }
    assert_eq!(entries(dir.path()), before, "{args:?} left a file behind");
}

const RENDER: &[&str] = &["render", "--stage", "debug"];

fn render(extra: &[&str]) -> Vec<String> {
    RENDER.iter().chain(extra).map(|s| s.to_string()).collect()
}

#[test]
fn impossible_image_sizes_sample_and_thread_counts_are_refused() {
    for (extra, needles) in [
        (
            &["--width", "100000", "--height", "100000", "--out", "a.png"][..],
            &["--width 100000 --height 100000", "at most 16384"][..],
        ),
        (
            &["--width", "16384", "--height", "16384", "--out", "a.png"],
            &["268435456 pixels", "at most 67108864"],
        ),
        (&["--width", "0", "--out", "a.png"], &["--width"]),
        (
            &["--spp", "99999999999", "--out", "a.png"],
            &["--spp", "99999999999"],
        ),
        (&["--spp=-1", "--out", "a.png"], &["--spp", "-1"]),
        (&["--time", "nan", "--out", "a.png"], &["--time"]),
        (
            &["--threads", "1000000", "--out", "a.png"],
            &["--threads 1000000", "at most 1024"],
        ),
    ] {
        let args = render(extra);
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        refused(&args, &[], needles);
    }
}

/// A scene file may suggest 16384 x 16384 (each side within its cap), but `pt render`
/// refuses to render it at that size.
#[test]
fn a_scene_file_suggesting_too_many_pixels_is_refused() {
    let scene = b"[camera]\nfrom = [0, 0, 5]\nto = [0, 0, 0]\nfov = 40\n\n[render]\nwidth = 16384\nheight = 16384\n";
    refused(
        &[
            "render", "--stage", "debug", "--scene", "big.toml", "--out", "a.png",
        ],
        &[("big.toml", scene)],
        &["the scene's image size 16384x16384", "pixels"],
    );
}

#[test]
fn unwritable_outputs_are_refused_before_rendering() {
    let file: &[(&str, &[u8])] = &[("file", b"not a directory")];
    refused(
        &render(&["--out", "file/a.png"])
            .iter()
            .map(String::as_str)
            .collect::<Vec<_>>(),
        file,
        &["--out file/a.png", "not a directory"],
    );
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("out.png")).unwrap();
    let out = pt(
        &[
            "render", "--stage", "debug", "--spp", "1", "--out", "out.png",
        ],
        dir.path(),
    );
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--out out.png: is a directory"));
    refused(
        &render(&["--out", "a.png", "--stats", "file/s.json"])
            .iter()
            .map(String::as_str)
            .collect::<Vec<_>>(),
        file,
        &["--stats file/s.json"],
    );
}

/// Scenes that f32 cannot hold and meshes that claim too many triangles are refused, the
/// latter at its place in the scene file.
#[test]
fn scenes_too_far_and_meshes_too_large_are_refused() {
    refused(
        &render(&["--scene", "cornell:dx=1e5", "--out", "a.png"])
            .iter()
            .map(String::as_str)
            .collect::<Vec<_>>(),
        &[],
        &["cornell", "f32"],
    );
    let ply = b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n\
        property float z\nelement face 100000000\nproperty list uchar int vertex_indices\n\
        end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
    let scene = b"[camera]\nfrom = [0, 0, 5]\nto = [0, 0, 0]\nfov = 40\n\n\
        [materials.white]\ntype = \"diffuse\"\nalbedo = [0.8, 0.8, 0.8]\n\n\
        [[shapes]]\ntype = \"mesh\"\nfile = \"huge.ply\"\nmaterial = \"white\"\n";
    refused(
        &render(&["--scene", "mesh.toml", "--out", "a.png"])
            .iter()
            .map(String::as_str)
            .collect::<Vec<_>>(),
        &[("huge.ply", ply), ("mesh.toml", scene)],
        &["mesh.toml:12:", "huge.ply", "100000000 faces"],
    );
}

/// A reference image of another size than the bench renders is refused, naming both sizes.
#[test]
fn a_reference_of_another_size_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let out = pt(
        &[
            "render", "--stage", "debug", "--spp", "1", "--width", "8", "--height", "8", "--out",
            "ref.png",
        ],
        dir.path(),
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let bytes = std::fs::read(dir.path().join("ref.png")).unwrap();
    refused(
        &[
            "bench",
            "--scene",
            "cornell",
            "--spp",
            "1",
            "--width",
            "9",
            "--height",
            "8",
            "--reference",
            "ref.png",
            "--variant",
            "debug",
        ],
        &[("ref.png", &bytes)],
        &["ref.png", "the reference is 8x8, the bench renders 9x8"],
    );
}
