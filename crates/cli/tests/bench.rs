//! `pt bench` and `pt reference` as DESIGN.md has them: rows in the order given with the
//! contract's keys, a cached reference keyed by the scene's content and the parameters, and
//! exit code 2 for variants that cannot be compared.

use std::path::Path;
use std::process::{Command, Output};

/// `pt` in `dir`, with references cached in `dir/cache`.
fn pt(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_pt"))
        .args(args)
        .current_dir(dir)
        .env("PT_REFERENCE_CACHE", dir.join("cache"))
        .output()
        .expect("pt runs")
}

fn ok(out: &Output) -> String {
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    String::from_utf8_lossy(&out.stdout).into_owned()
}

#[test]
fn bench_writes_rows_in_order_with_the_contract_keys() {
    let dir = tempfile::tempdir().unwrap();
    let args = [
        "bench",
        "--scene",
        "cornell",
        "--width",
        "16",
        "--height",
        "16",
        "--spp",
        "4",
        "--reference-spp",
        "64",
        "--repeat",
        "3",
        "--variant",
        "russian-roulette --rr throughput --max-depth 5",
        "--variant",
        "iterative-pt --max-depth 5",
        "--json",
        "b.json",
        "--plot",
        "b.png",
    ];
    let table = ok(&pt(&args, dir.path()));
    assert!(
        table.contains("| russian-roulette --rr throughput --max-depth 5 |"),
        "{table}"
    );
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("b.json")).unwrap()).unwrap();
    let rows = json["rows"].as_array().expect("rows");
    assert_eq!(rows.len(), 2);
    assert_eq!(
        rows[0]["variant"],
        "russian-roulette --rr throughput --max-depth 5"
    );
    assert_eq!(rows[1]["variant"], "iterative-pt --max-depth 5");
    for row in rows {
        for key in [
            "variant",
            "spp",
            "seconds",
            "samples_per_second",
            "rays_per_second",
            "mse",
            "relmse",
            "efficiency",
            "efficiency_relmse",
        ] {
            assert!(row.get(key).is_some(), "row lacks {key}: {row}");
        }
        assert_eq!(row["spp"], 4);
        assert!(row["mse"].as_f64().unwrap() > 0.0, "{row}");
    }
    assert!(dir.path().join("b.png").exists());
}

#[test]
fn bench_at_equal_time_renders_until_the_time_is_up() {
    let dir = tempfile::tempdir().unwrap();
    let args = [
        "bench",
        "--scene",
        "furnace-closed",
        "--width",
        "8",
        "--height",
        "8",
        "--time",
        "0.2",
        "--reference-spp",
        "16",
        "--variant",
        "russian-roulette --rr throughput --max-depth 5",
        "--json",
        "b.json",
    ];
    ok(&pt(&args, dir.path()));
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("b.json")).unwrap()).unwrap();
    let row = &json["rows"][0];
    let seconds = row["seconds"].as_f64().unwrap();
    assert!(seconds >= 0.15, "stopped early: {row}");
    assert!(row["spp"].as_u64().unwrap() > 1, "{row}");
}

#[test]
fn variants_of_different_images_need_a_reference() {
    let dir = tempfile::tempdir().unwrap();
    let args = [
        "bench",
        "--spp",
        "1",
        "--variant",
        "russian-roulette --max-depth 5",
        "--variant",
        "iterative-pt --max-depth 7",
    ];
    let out = pt(&args, dir.path());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("depth 5") && stderr.contains("depth 7"),
        "{stderr}"
    );
    for bad in [
        ["bench", "--spp", "1", "--variant", "no-such-stage"],
        ["bench", "--spp", "1", "--variant", "whitted --sampling nee"],
        ["bench", "--spp", "0", "--variant", "iterative-pt"],
    ] {
        let out = pt(&bad, dir.path());
        assert_eq!(out.status.code(), Some(2), "{bad:?}");
    }
}

/// The second identical request reads the cache; another scene parameter, another depth or
/// an edited scene file renders anew.
#[test]
fn references_are_cached_by_content() {
    let dir = tempfile::tempdir().unwrap();
    let reference = |scene: &str, extra: &[&str]| {
        let mut args = vec![
            "reference",
            "--scene",
            scene,
            "--width",
            "8",
            "--height",
            "8",
            "--spp",
            "4",
            "--out",
            "r.exr",
        ];
        args.extend_from_slice(extra);
        ok(&pt(&args, dir.path()))
    };
    assert!(reference("furnace-closed:albedo=0.5", &[]).starts_with("rendered"));
    assert!(reference("furnace-closed:albedo=0.5", &[]).starts_with("cached"));
    assert!(reference("furnace-closed:albedo=0.6", &[]).starts_with("rendered"));
    assert!(reference("furnace-closed:albedo=0.5", &["--max-depth", "3"]).starts_with("rendered"));
    let file = dir.path().join("s.toml");
    let scene = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/cornell.toml"),
    )
    .unwrap();
    std::fs::write(&file, &scene).unwrap();
    let path = file.to_str().unwrap();
    assert!(reference(path, &[]).starts_with("rendered"));
    assert!(reference(path, &[]).starts_with("cached"));
    std::fs::write(&file, scene.replace("0.885809", "0.5")).unwrap();
    assert!(
        reference(path, &[]).starts_with("rendered"),
        "an edited file renders anew"
    );
    let channels = pt_core::image_io::Channels::read_exr(&dir.path().join("r.exr")).unwrap();
    for name in ["R", "G", "B", "variance.R", "count"] {
        assert!(channels.get(name).is_some(), "the reference lacks {name}");
    }
    assert!(channels.get("count").unwrap().iter().all(|&c| c == 4.0));
}
