//! No NaN or infinity is produced, on any built-in scene, by any stage with any of its
//! options (issue 13, item 1).
//!
//! The matrix: every built-in scene, with every value of each of its choice parameters
//! (`furnace:material=...`), times every stage, with each of its listed variants and each
//! value of every parameter that has a finite list of values (every choice, every named
//! form of a text parameter such as `--rr`, and the depths 0 and `unlimited`), one at a
//! time with the others at their defaults. Each combination renders 16 x 16 pixels at 2
//! samples per pixel; the renderer drops a non-finite sample and counts it
//! (`RenderStats::nonfinite_samples`), and that count must be 0 everywhere: the film is
//! finite because nothing non-finite was produced, not because it was masked. A
//! combination the stage refuses (`StageError::Unsuitable`, e.g. the environment strategy
//! on a scene without one) must say so with a message, and is counted apart.

use pt_cli::stages::STAGES;
use pt_core::builtin::{self, BUILTINS};
use pt_core::params::{Kind, Param, split_flags};
use pt_core::render::RenderSettings;
use pt_core::scene::Scene;
use pt_core::technique::{Stage, StageError};

/// Each built-in scene with each value of each of its choice parameters (the defaults
/// once), as its specification (`furnace:material=glass`) and the scene.
fn scenes() -> Vec<(String, Scene)> {
    let mut specs = Vec::new();
    for b in BUILTINS {
        specs.push(b.name.to_string());
        for p in b.params {
            for value in values(p) {
                specs.push(format!("{}:{}={value}", b.name, p.name));
            }
        }
    }
    specs
        .into_iter()
        .map(|spec| {
            let scene = builtin::load(&spec).unwrap_or_else(|e| panic!("{spec}: {e}"));
            (spec, scene)
        })
        .collect()
}

/// The values of `p` other than its default that the matrix tries: every choice, every
/// alternative of a text syntax that the parameter accepts as written (`none`,
/// `throughput`, ... of `--rr`; `fixed:Q` is a template, and the variants give it a `Q`),
/// and the depths 0 and `unlimited`. Counts and numbers take their defaults and the
/// variants' values.
fn values(p: &Param) -> Vec<String> {
    let all: Vec<String> = match p.kind {
        Kind::Choice(names) => names.iter().map(|n| n.to_string()).collect(),
        Kind::Text { syntax, check } => syntax
            .split('|')
            .filter(|v| check(v).is_ok())
            .map(str::to_string)
            .collect(),
        Kind::Depth => vec!["0".into(), "unlimited".into()],
        Kind::Count { .. } | Kind::Number { .. } => Vec::new(),
    };
    all.into_iter().filter(|v| v != p.default).collect()
}

/// The option strings of `stage` the matrix renders: its defaults, its variants, and each
/// of [`values`] of each parameter alone.
fn options(stage: &Stage) -> Vec<String> {
    let mut all = vec![String::new()];
    all.extend(stage.variants.iter().map(|v| v.to_string()));
    for p in stage.params {
        all.extend(values(p).into_iter().map(|v| format!("--{} {v}", p.name)));
    }
    all
}

/// Renders every combination of the matrix, checks the counts, and prints the matrix
/// (scenes down, stages across: non-finite samples / renders, `-` where every option set
/// was refused) for the closing note of issue 13.
#[test]
fn no_stage_produces_a_non_finite_sample_on_any_builtin_scene() {
    let scenes = scenes();
    let settings = RenderSettings {
        threads: 2,
        seed: 13,
        ..RenderSettings::new(16, 16, 2)
    };
    let (mut rendered, mut refused) = (0usize, 0usize);
    let mut table = format!(
        "| scene | {} |\n|---|{}\n",
        STAGES
            .iter()
            .map(|e| e.stage.name)
            .collect::<Vec<_>>()
            .join(" | "),
        "---|".repeat(STAGES.len())
    );
    let mut failures = Vec::new();
    for (spec, scene) in &scenes {
        table.push_str(&format!("| `{spec}` |"));
        for entry in STAGES {
            let stage = &entry.stage;
            // Option sets that resolve to the same parameters render once.
            let mut seen = Vec::new();
            let (mut nonfinite, mut renders) = (0u64, 0usize);
            for options in options(stage) {
                let given = split_flags(&options).expect("the matrix's options are well-formed");
                let mut technique = match stage.technique(&given, scene) {
                    Ok((t, params)) if !seen.contains(&params.to_string()) => {
                        seen.push(params.to_string());
                        t
                    }
                    Ok(_) => continue,
                    Err(StageError::Unsuitable(why)) => {
                        assert!(!why.is_empty(), "{} {options} on {spec}", stage.name);
                        refused += 1;
                        continue;
                    }
                    Err(e) => panic!("{} {options} on {spec}: {e}", stage.name),
                };
                let r = technique.render(scene, &settings, &|_| {});
                let what = format!("{} {options} on {spec}", stage.name);
                assert_eq!(r.stats.samples, 16 * 16 * 2, "{what}");
                assert!(
                    r.film
                        .pixels
                        .iter()
                        .all(|p| p.mean().iter().all(|m| m.is_finite())
                            && p.variance_of_mean().iter().all(|v| v.is_finite())),
                    "{what}: a non-finite pixel reached the film"
                );
                if r.stats.nonfinite_samples > 0 {
                    failures.push(format!("{what}: {}", r.stats.nonfinite_samples));
                }
                nonfinite += r.stats.nonfinite_samples;
                renders += 1;
                rendered += 1;
            }
            if renders == 0 {
                table.push_str(" - |");
            } else {
                table.push_str(&format!(" {nonfinite} / {renders} |"));
            }
        }
        table.push('\n');
    }
    println!("{table}\n{rendered} renders, {refused} refused option sets");
    assert!(
        failures.is_empty(),
        "non-finite samples (combination: count):\n{}",
        failures.join("\n")
    );
    // The matrix is what it claims: every scene, and more than the listed variants.
    let variants: usize = STAGES.iter().map(|e| e.stage.variants.len()).sum();
    assert!(
        rendered > scenes.len() * variants,
        "only {rendered} renders"
    );
}
