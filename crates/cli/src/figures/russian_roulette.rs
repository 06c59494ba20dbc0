//! The figures and tables of `lectures/05-russian-roulette.md`: the lecture's comparison of
//! termination rules, at equal time, on three scenes.
//!
//! For each of `cornell`, `cornell-spheres` and `furnace-closed:albedo=0.9`, every rule of
//! [`RULES`] at the same depth cap ([`MAX_DEPTH`], so that all estimate one image, the one
//! `--rr none` computes exactly) for the same time:
//!
//! - `<scene>-<rule>.png`: the image of each rule;
//! - `<scene>-relmse.png`: relMSE against seconds, log-log, at 1/8, 1/4, 1/2 and all of the
//!   time;
//! - `table.md`: spp, seconds, samples/s, rays/s, MSE, relMSE, efficiency `1 / (MSE x s)`
//!   and its ratio against no roulette, per scene; against a cached reference of the
//!   throughput rule at many spp with another seed, whose own noise is taken off.

use crate::bench::{self, Budget, Measured, Plan};
use crate::error::CliError;
use pt_core::image_io::{RgbImage, write_atomically};
use pt_core::metrics::Reference;
use pt_core::render::Clock;
use std::fmt::Write as _;
use std::path::Path;

/// Depth cap of every rule, so that all of them estimate the same image.
pub const MAX_DEPTH: u32 = 20;

/// The rules compared, in table order: `--rr` values and how the lecture names them.
pub const RULES: [(&str, &str); 6] = [
    ("none", "no Russian roulette"),
    ("fixed:0.25", "fixed q = 0.25 (the lecture's code)"),
    ("fixed:0.9", "terminate 90%"),
    (
        "throughput",
        "terminate by path contribution, q = max(0, 1 - max(beta eta_scale))",
    ),
    ("lecture", "the lecture's q = 1 - max(beta), literally"),
    ("mitsuba", "Mitsuba 3's rule"),
];

/// The value of every pixel of a scene, where it is known in closed form.
type Exact = Option<fn() -> f64>;

/// The scenes, with the width of their images and their exact value where known.
const SCENES: [(&str, u32, Exact); 3] = [
    ("cornell", 128, None),
    ("cornell-spheres", 128, None),
    ("furnace-closed:albedo=0.9", 32, Some(closed_furnace)),
];

/// Every pixel of `furnace-closed:albedo=0.9` with at most [`MAX_DEPTH`] bounces:
/// `sum_{k=0..D} a^k = (1 - a^(D+1)) / (1 - a)`.
fn closed_furnace() -> f64 {
    let a = 0.9f64;
    (1.0 - a.powi(MAX_DEPTH as i32 + 1)) / (1.0 - a)
}

/// How much work the bench takes.
pub struct Effort {
    /// Seconds per rule and scene.
    pub seconds: f64,
    /// Samples per pixel of each scene's reference.
    pub reference_spp: u32,
    /// Image width divisor against [`SCENES`] (1: full size).
    pub shrink: u32,
}

/// About ten minutes on two cores (the references are cached after the first run).
pub const FULL: Effort = Effort {
    seconds: 4.0,
    reference_spp: 4096,
    shrink: 1,
};

/// A few seconds: for tests (`--quick`). Its references are too noisy to tell the rules
/// apart, so most errors come out as 0 once the references' noise is taken off.
pub const QUICK: Effort = Effort {
    seconds: 0.05,
    reference_spp: 16,
    shrink: 4,
};

/// The tour's gallery: small images for a tenth of a second per rule, against references
/// good enough to rank the rules (a few seconds once, then cached).
pub const TOUR: Effort = Effort {
    seconds: 0.1,
    reference_spp: 4096,
    shrink: 4,
};

/// Stage 5's bench on one scene of [`SCENES`]: every rule of [`RULES`] for the same time.
pub struct SceneBench {
    /// The scene as the command line names it (`furnace-closed:albedo=0.9`).
    pub name: &'static str,
    /// Image width.
    pub width: u32,
    /// Image height.
    pub height: u32,
    /// Seconds per rule, on the bench's clock (CPU seconds per worker thread).
    pub seconds: f64,
    /// What the errors are measured against: the closed form or the cached reference.
    pub against: String,
    /// The rules' rows (in [`RULES`] order), their error curves and their images.
    pub measured: Measured,
}

/// The bench of the lecture's table: every rule on every scene of [`SCENES`] for the same
/// time, at the budget `b`, on `threads` worker threads (0: one per core); with `points`,
/// also at 1/8, 1/4 and 1/2 of the time, for the plots.
pub fn bench(b: &Effort, threads: usize, points: bool) -> Result<Vec<SceneBench>, CliError> {
    SCENES
        .iter()
        .map(|&(name, width, exact)| {
            bench_scene(
                b,
                name,
                width / b.shrink,
                exact.map(|f| f()),
                threads,
                points,
            )
        })
        .collect()
}

/// Writes every figure and `table.md` into `dir`, at the quick budget if `quick`.
pub fn run(dir: &Path, quick: bool) -> Result<(), CliError> {
    let budget = if quick { &QUICK } else { &FULL };
    std::fs::create_dir_all(dir)?;
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let mut table = String::from("# russian-roulette: termination rules at equal time\n\n");
    let _ = writeln!(
        table,
        "Written by `pt figures russian-roulette{}` on {threads} threads: every rule at \
         `--max-depth {MAX_DEPTH}` for {} s per scene, seed 0, against the closed form where \
         it is known, else against a reference of the throughput rule at {} spp (seed {}) whose \
         own noise is taken off the errors. Seconds \
         are CPU seconds per worker thread (`--clock cpu`), which other programs on the \
         machine do not inflate; one run, so they still vary by a few percent.\n",
        if quick { " --quick" } else { "" },
        budget.seconds,
        budget.reference_spp,
        crate::reference::REFERENCE_SEED,
    );
    for scene in bench(budget, 0, true)? {
        table.push_str(&scene_figures(dir, scene)?);
    }
    write_atomically(&dir.join("table.md"), table.as_bytes())?;
    print!("{table}");
    println!("wrote the figures and table.md into {}", dir.display());
    Ok(())
}

/// Every rule on one scene, `width` pixels wide: against the `exact` value of every pixel
/// where it is known, else against a cached reference.
fn bench_scene(
    b: &Effort,
    name: &'static str,
    width: u32,
    exact: Option<f64>,
    threads: usize,
    points: bool,
) -> Result<SceneBench, CliError> {
    let scene = crate::scenes::load(name)?;
    let d = scene.defaults;
    let height = (u64::from(d.height) * u64::from(width) / u64::from(d.width.max(1))).max(1);
    let height = u32::try_from(height).unwrap_or(u32::MAX);
    let texts: Vec<String> = RULES
        .iter()
        .map(|(rule, _)| format!("russian-roulette --rr {rule} --max-depth {MAX_DEPTH}"))
        .collect();
    let variants = bench::parse_variants(&texts, &scene)?;
    let (reference, against) = match exact {
        Some(value) => (
            Reference::exact(vec![value as f32; 3 * (width * height) as usize]),
            format!("its closed form, {value:.6} in every pixel"),
        ),
        None => {
            bench::default_reference(&variants, &scene, (width, height, b.reference_spp), threads)?
        }
    };
    let plan = Plan {
        budget: Budget::Time(b.seconds),
        width,
        height,
        seed: 0,
        repeat: 1,
        threads,
        points,
        clock: Clock::Cpu,
    };
    Ok(SceneBench {
        name,
        width,
        height,
        seconds: b.seconds,
        against,
        measured: bench::measure_variants(&scene, &variants, &reference, &plan)?,
    })
}

/// One scene's images, plot and table section.
fn scene_figures(dir: &Path, bench: SceneBench) -> Result<String, CliError> {
    let SceneBench {
        name,
        width,
        height,
        against,
        measured: Measured {
            rows,
            mut series,
            images,
        },
        ..
    } = bench;
    let file = name.split(':').next().unwrap_or(name);
    for ((rule, _), data) in RULES.iter().zip(images) {
        let rule = rule.replace(':', "-");
        RgbImage {
            width,
            height,
            data,
        }
        .write(&dir.join(format!("{file}-{rule}.png")), 0.0)?;
    }
    for (s, (rule, _)) in series.iter_mut().zip(RULES) {
        s.label = rule.to_string();
    }
    crate::plot::LogLogPlot {
        title: format!("{name}: relMSE against seconds, by roulette rule"),
        x_label: "seconds".into(),
        y_label: "relMSE".into(),
        series,
        guide: None,
    }
    .write_png(&dir.join(format!("{file}-relmse.png")))?;
    let mut s = format!("## `{name}` ({width}x{height}), against {against}\n\n");
    s.push_str(&bench::table_md(&rows));
    s.push('\n');
    Ok(s)
}
