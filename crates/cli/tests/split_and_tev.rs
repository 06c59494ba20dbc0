//! Renders split over machines (`pt render --sample-range`, `pt merge`) and the live view in
//! tev (`pt render --tev`), through the binary.

use pt_cli::part::Part;
use pt_core::image_io::{Channels, RgbImage};
use std::io::Read;
use std::net::TcpListener;
use std::path::Path;
use std::process::Output;

mod common;
use common::pt;

fn ok(out: &Output) -> String {
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(out.status.success(), "pt failed: {stderr}");
    stderr
}

fn refused(out: &Output, needle: &str) {
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains(needle), "'{needle}' not in: {stderr}");
}

const SCENE: [&str; 10] = [
    "render",
    "--stage",
    "iterative-pt",
    "--scene",
    "cornell",
    "--width",
    "20",
    "--height",
    "12",
    "--threads",
];

fn render_part(dir: &Path, range: &str, out: &str, extra: &[&str]) -> Output {
    let mut args: Vec<&str> = SCENE.to_vec();
    args.extend(["2", "--spp", "6", "--sample-range", range, "--out", out]);
    args.extend(extra);
    pt(&args, dir)
}

/// The distance in f32 units in the last place (both finite, same sign or zero).
fn ulps(a: f32, b: f32) -> u32 {
    (a.to_bits() as i64 - b.to_bits() as i64).unsigned_abs() as u32
}

/// Three parts merge into the full render: the same counts, and every mean and variance
/// within one f32 ulp; a single part covering all samples merges into itself bit for bit.
#[test]
fn parts_merge_into_the_full_render() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let d = dir.path();
    for (range, out) in [
        ("0..2", "a.exr"),
        ("2..3", "b.exr"),
        ("3..6", "c.exr"),
        ("0..6", "full.exr"),
    ] {
        ok(&render_part(d, range, out, &[]));
    }
    let merged = pt(
        &["merge", "c.exr", "a.exr", "b.exr", "--out", "merged.exr"],
        d,
    );
    let stdout = String::from_utf8_lossy(&merged.stdout).into_owned();
    ok(&merged);
    assert!(stdout.contains("samples 0..6 of 0..6"), "{stdout}");
    let (m, f) = (
        Channels::read_exr(&d.join("merged.exr")).expect("merged"),
        Channels::read_exr(&d.join("full.exr")).expect("full"),
    );
    for name in [
        "R",
        "G",
        "B",
        "variance.R",
        "variance.G",
        "variance.B",
        "count",
    ] {
        let (a, b) = (m.get(name).expect(name), f.get(name).expect(name));
        let worst = a.iter().zip(b).map(|(x, y)| ulps(*x, *y)).max();
        assert!(worst <= Some(1), "{name}: {worst:?} ulps apart");
    }
    assert_eq!(m.get("count"), f.get("count"));
    let (pm, pf) = (
        Part::read(&d.join("merged.exr")).expect("a part"),
        Part::read(&d.join("full.exr")).expect("a part"),
    );
    assert_eq!(pm.header, pf.header);
    ok(&pt(&["merge", "full.exr", "--out", "again.exr"], d));
    assert_eq!(Part::read(&d.join("again.exr")).expect("a part"), pf);
    ok(&pt(&["merge", "a.exr", "b.exr", "--out", "half.png"], d));
    assert!(d.join("half.png").exists());
}

/// Parts of different renders, overlapping parts and files that are no parts are refused
/// with a message naming the difference, and nothing is written.
#[test]
fn merge_refuses_parts_that_do_not_belong_together() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let d = dir.path();
    ok(&render_part(d, "0..3", "a.exr", &[]));
    ok(&render_part(d, "3..6", "seed.exr", &["--seed", "7"]));
    ok(&render_part(d, "2..4", "overlap.exr", &[]));
    ok(&render_part(d, "3..6", "depth.exr", &["--max-depth", "2"]));
    let merge = |other: &str| pt(&["merge", "a.exr", other, "--out", "m.exr"], d);
    refused(&merge("seed.exr"), "seed 0 vs 7");
    refused(&merge("overlap.exr"), "overlap");
    refused(&merge("depth.exr"), "stage parameters");
    ok(&pt(
        &[
            "render",
            "--scene",
            "cornell",
            "--width",
            "4",
            "--height",
            "4",
            "--spp",
            "1",
            "--out",
            "plain.exr",
        ],
        d,
    ));
    refused(&merge("plain.exr"), "not a part");
    assert!(!d.join("m.exr").exists());
}

/// `--sample-range` refuses ranges past --spp, --time, and outputs other than EXR.
#[test]
fn bad_sample_ranges_are_refused() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let d = dir.path();
    refused(&render_part(d, "4..9", "x.exr", &[]), "goes past");
    refused(&render_part(d, "5..5", "x.exr", &[]), "empty");
    refused(&render_part(d, "0..2", "x.png", &[]), ".exr");
    refused(&render_part(d, "0..2", "x.exr", &["--time", "1"]), "--time");
    assert_eq!(std::fs::read_dir(d).expect("listed").count(), 0);
}

/// A decoded tev image: size, channel names and values (channel-major).
struct TevImage {
    width: usize,
    height: usize,
    channels: Vec<String>,
    values: Vec<Vec<f32>>,
    updates: usize,
}

fn cstr(b: &[u8], at: &mut usize) -> String {
    let end = *at
        + b[*at..]
            .iter()
            .position(|&c| c == 0)
            .expect("a terminated string");
    let s = String::from_utf8_lossy(&b[*at..end]).into_owned();
    *at = end + 1;
    s
}

fn i32_at(b: &[u8], at: &mut usize) -> i32 {
    *at += 4;
    i32::from_le_bytes(b[*at - 4..*at].try_into().expect("4 bytes"))
}

fn i64_at(b: &[u8], at: &mut usize) -> i64 {
    *at += 8;
    i64::from_le_bytes(b[*at - 8..*at].try_into().expect("8 bytes"))
}

/// Decodes the packets of tev's protocol that `pt` sends (CreateImage, UpdateImage) until
/// the connection closes.
fn decode(bytes: &[u8]) -> TevImage {
    let mut img: Option<TevImage> = None;
    let mut at = 0;
    while at < bytes.len() {
        let len = u32::from_le_bytes(bytes[at..at + 4].try_into().expect("a length")) as usize;
        let p = &bytes[at..at + len];
        at += len;
        let mut i = 5;
        match p[4] {
            4 => {
                i += 1;
                let _name = cstr(p, &mut i);
                let (w, h, n) = (i32_at(p, &mut i), i32_at(p, &mut i), i32_at(p, &mut i));
                let channels: Vec<String> = (0..n).map(|_| cstr(p, &mut i)).collect();
                img = Some(TevImage {
                    width: w as usize,
                    height: h as usize,
                    values: vec![vec![f32::NAN; (w * h) as usize]; n as usize],
                    channels,
                    updates: 0,
                });
            }
            6 => {
                let img = img.as_mut().expect("CreateImage comes first");
                i += 1;
                let _name = cstr(p, &mut i);
                let n = i32_at(p, &mut i) as usize;
                let names: Vec<String> = (0..n).map(|_| cstr(p, &mut i)).collect();
                assert_eq!(names, img.channels);
                let (x, y, w, h) = (
                    i32_at(p, &mut i) as usize,
                    i32_at(p, &mut i) as usize,
                    i32_at(p, &mut i) as usize,
                    i32_at(p, &mut i) as usize,
                );
                let offsets: Vec<i64> = (0..n).map(|_| i64_at(p, &mut i)).collect();
                let strides: Vec<i64> = (0..n).map(|_| i64_at(p, &mut i)).collect();
                let data: Vec<f32> = p[i..]
                    .chunks_exact(4)
                    .map(|c| f32::from_le_bytes(c.try_into().expect("4 bytes")))
                    .collect();
                assert_eq!(data.len(), w * h * n, "one value per pixel and channel");
                for c in 0..n {
                    for k in 0..w * h {
                        let v = data[(offsets[c] + strides[c] * k as i64) as usize];
                        img.values[c][(y + k / w) * img.width + x + k % w] = v;
                    }
                }
                img.updates += 1;
            }
            t => panic!("unexpected packet type {t}"),
        }
    }
    img.expect("an image was created")
}

/// With tev listening, the image arrives tile by tile with its variance layer, and what tev
/// ends with is the image written.
#[test]
fn the_render_streams_to_tev() {
    let listener = TcpListener::bind("127.0.0.1:0").expect("a port");
    let address = listener.local_addr().expect("bound").to_string();
    let server = std::thread::spawn(move || {
        let (mut stream, _) = listener.accept().expect("pt connects");
        let mut bytes = Vec::new();
        stream.read_to_end(&mut bytes).expect("read");
        bytes
    });
    let dir = tempfile::tempdir().expect("a temporary directory");
    let d = dir.path();
    let mut args: Vec<&str> = SCENE.to_vec();
    args.extend(["2", "--spp", "2", "--tev", &address, "--out", "x.exr"]);
    let stderr = ok(&pt(&args, d));
    assert!(!stderr.contains("warning"), "{stderr}");
    let img = decode(&server.join().expect("the listener ends"));
    assert_eq!((img.width, img.height), (20, 12));
    assert_eq!(img.channels, pt_cli::tev::CHANNELS);
    assert!(
        img.updates >= 3,
        "two tiles and the final image: {}",
        img.updates
    );
    let written = RgbImage::read(&d.join("x.exr")).expect("the image");
    for (i, v) in written.data.iter().enumerate() {
        assert_eq!(img.values[i % 3][i / 3], *v, "value {i}");
    }
    assert!(img.values[3..].iter().flatten().all(|v| *v >= 0.0));
    assert!(
        img.values[3..].iter().flatten().any(|v| *v > 0.0),
        "some pixel has noise"
    );
}

/// Without tev the render completes and writes its image after exactly one warning.
#[test]
fn without_tev_the_render_warns_once_and_completes() {
    let port = TcpListener::bind("127.0.0.1:0")
        .and_then(|l| l.local_addr())
        .expect("a free port")
        .port();
    let dir = tempfile::tempdir().expect("a temporary directory");
    let d = dir.path();
    let address = format!("127.0.0.1:{port}");
    let mut args: Vec<&str> = SCENE.to_vec();
    args.extend(["2", "--spp", "1", "--tev", &address, "--out", "x.png"]);
    let stderr = ok(&pt(&args, d));
    assert_eq!(stderr.matches("warning").count(), 1, "{stderr}");
    assert!(stderr.contains("tev"), "{stderr}");
    assert!(d.join("x.png").exists());
    refused(
        &pt(&["render", "--tev", "nowhere", "--out", "y.png"], d),
        "HOST:PORT",
    );
}
