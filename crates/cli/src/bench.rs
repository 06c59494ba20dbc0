//! `pt bench`: stages and their options measured side by side, at equal samples per pixel or
//! at equal time, against one reference: seconds, samples/s, rays/s, MSE, relMSE and
//! efficiency `1 / (MSE x seconds)`.

use crate::error::{CliError, usage};
use crate::frame::FrameArgs;
use crate::plot::{LogLogPlot, Series};
use crate::reference::{self, REFERENCE_SEED, REFERENCE_STAGE};
use crate::render_cmd::ClockArg;
use crate::report::{advance, progress_bar};
use crate::sampling::SamplingArgs;
use crate::stages;
use clap::Args;
use pt_core::Scene;
use pt_core::image_io::write_atomically;
use pt_core::metrics::{self, Reference};
use pt_core::params::depth_name;
use pt_core::render::{Clock, RenderSettings};
use pt_core::technique::Transport;
use serde::Serialize;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::PathBuf;

/// Options of `pt bench`.
#[derive(Args, Debug, Clone)]
pub struct BenchArgs {
    /// Built-in scene name (with parameters) or scene file.
    #[arg(long, default_value = "cornell")]
    pub scene: String,
    /// A stage and its options, e.g. `"russian-roulette --rr fixed:0.25"`; repeat for each
    /// variant, in table order.
    #[arg(long = "variant", required = true)]
    pub variants: Vec<String>,
    /// Samples per pixel of every variant (equal spp).
    #[arg(long, conflicts_with = "time")]
    pub spp: Option<u32>,
    /// Seconds of every variant, rendering progressively until they are up (equal time).
    #[arg(long)]
    pub time: Option<f64>,
    /// The reference image (.exr with `variance.*` channels from `pt reference` knows its
    /// noise; other images are taken as exact). Default: a cached `pt reference` by the
    /// russian-roulette stage at the variants' common depth.
    #[arg(long)]
    pub reference: Option<PathBuf>,
    /// Samples per pixel of the default reference.
    #[arg(long, default_value_t = 4096)]
    pub reference_spp: u32,
    /// Runs per variant (seeds `seed`, `seed + 1`, ...); the table shows medians.
    #[arg(long, default_value_t = 1)]
    pub repeat: u32,
    /// Image size and worker threads.
    #[command(flatten)]
    pub frame: FrameArgs,
    /// Seed of the first run.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Write the rows as JSON to this file.
    #[arg(long)]
    pub json: Option<PathBuf>,
    /// Write a log-log plot of relMSE against seconds to this PNG (each variant also runs at
    /// 1/8, 1/4 and 1/2 of the budget for its points).
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// The clock of --time, of the seconds and so of the efficiencies: wall-clock time, or
    /// the process's CPU time per worker thread (fair while other programs load the machine).
    #[arg(long, value_enum, default_value_t = ClockArg::Wall)]
    pub clock: ClockArg,
    /// The sample generator and adaptive sampling of every variant; a variant may give its
    /// own (`"russian-roulette --sampler independent"`).
    #[command(flatten)]
    pub sampling: SamplingArgs,
}

/// One variant's medians over its runs.
#[derive(Clone, Debug, Serialize)]
pub struct Row {
    /// The variant as given.
    pub variant: String,
    /// Samples per pixel rendered (with adaptive sampling: the most any pixel took).
    pub spp: u32,
    /// Samples per pixel on average over the image.
    pub mean_spp: f64,
    /// Seconds of the render on the bench's clock.
    pub seconds: f64,
    /// Wall-clock seconds of the render.
    pub wall_seconds: f64,
    /// CPU seconds of the process during the render, summed over its threads.
    pub cpu_seconds: f64,
    /// Samples per second.
    pub samples_per_second: f64,
    /// Rays per second.
    pub rays_per_second: f64,
    /// MSE against the reference, less the reference's own noise.
    pub mse: f64,
    /// relMSE `mean((I - R)^2 / (R^2 + 0.01))`, less the reference's own noise.
    pub relmse: f64,
    /// `1 / (MSE x seconds)`.
    pub efficiency: f64,
    /// `1 / (relMSE x seconds)`.
    pub efficiency_relmse: f64,
    /// The technique's own statistics (`RenderStats::details`, e.g. path guiding's node
    /// count, memory and training share), by name; empty for most stages.
    pub details: BTreeMap<&'static str, f64>,
}

/// The bench's JSON.
#[derive(Serialize)]
struct Report<'a> {
    scene: &'a str,
    width: u32,
    height: u32,
    budget: String,
    clock: &'static str,
    repeat: u32,
    reference: String,
    rows: &'a [Row],
}

/// A variant: its text, stage and options.
pub struct Variant {
    /// As given, `"STAGE OPTIONS"`.
    pub text: String,
    /// The stage's name.
    pub stage: &'static str,
    /// Its stage options.
    pub given: Vec<(String, String)>,
    /// Its sampler and adaptive sampling options.
    pub sampling: SamplingArgs,
}

/// The median of `values` (the mean of the middle two for an even count).
///
/// # Panics
/// If `values` is empty.
pub fn median(values: &mut [f64]) -> f64 {
    values.sort_by(f64::total_cmp);
    let n = values.len();
    if n % 2 == 1 {
        values[n / 2]
    } else {
        0.5 * (values[n / 2 - 1] + values[n / 2])
    }
}

/// Runs `pt bench`.
pub fn run(args: &BenchArgs) -> Result<(), CliError> {
    let scene = crate::scenes::load(&args.scene)?;
    let d = scene.defaults;
    let (width, height) = args.frame.size(&d);
    let budget = match (args.spp, args.time) {
        (Some(spp), _) if spp > 0 => Budget::Spp(spp),
        (None, Some(t)) if t.is_finite() && t > 0.0 => Budget::Time(t),
        (None, Some(t)) => {
            return Err(usage(format!(
                "--time {t}: must be a positive number of seconds"
            )));
        }
        _ => return Err(usage("give --spp N (at least 1) or --time SECONDS")),
    };
    if width == 0 || height == 0 || args.repeat == 0 {
        return Err(usage("--width, --height and --repeat must be at least 1"));
    }
    crate::limits::check_image(width, height, 1, args.frame.size_from_scene())?;
    crate::limits::check_threads(args.frame.threads)?;
    let variants = parse_variants_with(&args.variants, &scene, &args.sampling)?;
    let reference = match &args.reference {
        Some(path) => {
            let (r, w, h) = reference::read(path)?;
            if (w, h) != (width, height) {
                return Err(usage(format!(
                    "{}: the reference is {w}x{h}, the bench renders {width}x{height}",
                    path.display()
                )));
            }
            (r, path.display().to_string())
        }
        None => default_reference(
            &variants,
            &scene,
            (width, height, args.reference_spp),
            args.frame.threads,
        )?,
    };
    let plan = Plan {
        budget,
        width,
        height,
        seed: args.seed,
        repeat: args.repeat,
        threads: args.frame.threads,
        points: args.plot.is_some(),
        clock: args.clock.into(),
    };
    let Measured { rows, series, .. } = measure_variants(&scene, &variants, &reference.0, &plan)?;
    print!("{}", table_md(&rows));
    if let Some(path) = &args.json {
        let report = Report {
            scene: &scene.name,
            width,
            height,
            budget: budget.describe(),
            clock: match args.clock {
                ClockArg::Wall => "wall",
                ClockArg::Cpu => "cpu",
            },
            repeat: args.repeat,
            reference: reference.1.clone(),
            rows: &rows,
        };
        write_atomically(path, serde_json::to_string_pretty(&report)?.as_bytes())?;
    }
    if let Some(path) = &args.plot {
        LogLogPlot {
            title: format!("{}: relMSE against seconds", scene.name),
            x_label: "seconds".into(),
            y_label: "relMSE".into(),
            series,
            guide: None,
        }
        .write_png(path)?;
    }
    Ok(())
}

/// The budget of each variant.
#[derive(Clone, Copy, Debug)]
pub enum Budget {
    /// Equal samples per pixel.
    Spp(u32),
    /// Equal seconds, rendering progressively.
    Time(f64),
}

/// How the variants are run.
#[derive(Clone, Copy, Debug)]
pub struct Plan {
    /// Each variant's budget.
    pub budget: Budget,
    /// Image width.
    pub width: u32,
    /// Image height.
    pub height: u32,
    /// Seed of the first run.
    pub seed: u64,
    /// Runs per variant.
    pub repeat: u32,
    /// Worker threads (0: one per core).
    pub threads: usize,
    /// Also run at 1/8, 1/4 and 1/2 of the budget, for a plot of error against time.
    pub points: bool,
    /// The clock of the budget and of the seconds.
    pub clock: Clock,
}

/// What [`measure_variants`] measured.
pub struct Measured {
    /// Per variant, the medians at the full budget.
    pub rows: Vec<Row>,
    /// Per variant, the (seconds, relMSE) medians of each budget, for a plot.
    pub series: Vec<Series>,
    /// Per variant, the image of its first run at the full budget (linear RGB).
    pub images: Vec<Vec<f32>>,
}

/// Runs every variant by `plan` against `reference` (a progress bar on a terminal).
pub fn measure_variants(
    scene: &Scene,
    variants: &[Variant],
    reference: &Reference,
    plan: &Plan,
) -> Result<Measured, CliError> {
    let fractions: &[f64] = if plan.points {
        &[0.125, 0.25, 0.5, 1.0]
    } else {
        &[1.0]
    };
    let total = (variants.len() * fractions.len()) as f64 * f64::from(plan.repeat);
    let bar = progress_bar(&format!("bench {}", scene.name));
    let mut done = 0.0;
    let mut rows = Vec::new();
    let mut series = Vec::new();
    let mut images = Vec::new();
    for v in variants {
        let mut points = Vec::new();
        for &fraction in fractions {
            let mut runs = Vec::new();
            for r in 0..plan.repeat {
                let settings = v.sampling.apply(RenderSettings {
                    threads: plan.threads,
                    clock: plan.clock,
                    ..plan.budget.settings(
                        fraction,
                        plan.width,
                        plan.height,
                        plan.seed + u64::from(r),
                    )
                })?;
                let rendered = stages::render(v.stage, &v.given, scene, &settings, &|f| {
                    advance(&bar, (done + f) / total)
                })?;
                done += 1.0;
                runs.push(measure(&v.text, &rendered.render, reference));
                if fraction == 1.0 && r == 0 {
                    let image = rendered.render.film.to_rgb();
                    let raw = metrics::compare(&image, &reference.image).mse;
                    if reference.mean_noise() > 0.5 * raw {
                        eprintln!(
                            "warning: {}: the reference's own noise ({:.3e}) is more than half the error measured against it ({raw:.3e}); render it with more samples",
                            v.text,
                            reference.mean_noise()
                        );
                    }
                    images.push(image);
                }
            }
            let row = medians(runs);
            points.push((row.seconds, row.relmse));
            if fraction == 1.0 {
                rows.push(row);
            }
        }
        series.push(Series {
            label: v.text.clone(),
            points,
        });
    }
    bar.finish_and_clear();
    Ok(Measured {
        rows,
        series,
        images,
    })
}

impl Budget {
    /// Render settings for `fraction` of the budget.
    pub fn settings(self, fraction: f64, width: u32, height: u32, seed: u64) -> RenderSettings {
        let base = RenderSettings {
            seed,
            ..RenderSettings::new(width, height, 1)
        };
        match self {
            Budget::Spp(n) => RenderSettings {
                spp: ((f64::from(n) * fraction).round() as u32).max(1),
                ..base
            },
            Budget::Time(t) => RenderSettings {
                spp: u32::MAX,
                time_limit: Some(t * fraction),
                ..base
            },
        }
    }

    /// The budget as text (`64 spp`, `10 s`).
    pub fn describe(self) -> String {
        match self {
            Budget::Spp(n) => format!("{n} spp"),
            Budget::Time(t) => format!("{t} s"),
        }
    }
}

/// Splits each `"STAGE OPTIONS"` and checks it builds for the scene.
pub fn parse_variants(texts: &[String], scene: &Scene) -> Result<Vec<Variant>, CliError> {
    parse_variants_with(texts, scene, &SamplingArgs::default())
}

/// [`parse_variants`] with `sampling` for the variants that do not give their own sampling
/// options.
pub fn parse_variants_with(
    texts: &[String],
    scene: &Scene,
    sampling: &SamplingArgs,
) -> Result<Vec<Variant>, CliError> {
    texts
        .iter()
        .map(|text| {
            let text = text.trim();
            let (stage, options) = text.split_once(char::is_whitespace).unwrap_or((text, ""));
            let entry = stages::find(stage)?;
            let mut given = reference::options(stage, options)?;
            let sampling = sampling
                .take_from(&mut given)
                .map_err(|e| usage(format!("--variant \"{text}\": {e}")))?;
            sampling
                .apply(RenderSettings::new(1, 1, 1))
                .map_err(|e| usage(format!("--variant \"{text}\": {e}")))?;
            entry
                .stage
                .technique(&given, scene)
                .map_err(|e| usage(format!("--variant \"{text}\": {e}")))?;
            Ok(Variant {
                text: text.to_string(),
                stage: entry.stage.name,
                given,
                sampling,
            })
        })
        .collect()
}

/// The depth whose path-traced image each variant estimates: its `max-depth` for stages that
/// solve the rendering equation, 1 for direct lighting, none for the others.
fn expected_depth(v: &Variant, scene: &Scene) -> Option<u32> {
    let entry = stages::find(v.stage).ok()?;
    match entry.stage.transport {
        Transport::Direct => Some(1),
        Transport::Full => {
            let (_, params) = entry.stage.technique(&v.given, scene).ok()?;
            Some(params.depth("max-depth"))
        }
        Transport::Specular | Transport::Nothing => None,
    }
}

/// The cached reference at the variants' common depth, rendered by [`REFERENCE_STAGE`] at
/// `spp` samples per pixel on `threads` threads; with a description of it.
pub fn default_reference(
    variants: &[Variant],
    scene: &Scene,
    (width, height, spp): (u32, u32, u32),
    threads: usize,
) -> Result<(Reference, String), CliError> {
    let depths: Vec<Option<u32>> = variants.iter().map(|v| expected_depth(v, scene)).collect();
    let depth = match depths.first() {
        Some(Some(d)) if depths.iter().all(|x| *x == Some(*d)) => *d,
        _ => {
            let listed: Vec<String> = variants
                .iter()
                .zip(&depths)
                .map(|(v, d)| match d {
                    Some(d) => format!("\"{}\" (depth {})", v.text, depth_name(*d)),
                    None => format!("\"{}\" (no path-traced image)", v.text),
                })
                .collect();
            return Err(usage(format!(
                "the variants estimate different images ({}); give them one --max-depth or a --reference FILE",
                listed.join(", ")
            )));
        }
    };
    let options = format!("--rr throughput --max-depth {}", depth_name(depth));
    let settings = RenderSettings {
        seed: REFERENCE_SEED,
        threads,
        ..RenderSettings::new(width, height, spp)
    };
    let given = reference::options(REFERENCE_STAGE, &options)?;
    let cached = reference::cached(scene, &settings, REFERENCE_STAGE, &given)?;
    let what = format!(
        "{REFERENCE_STAGE} {options}, {spp} spp ({})",
        cached.path.display()
    );
    Ok((cached.reference, what))
}

/// One run's row.
fn measure(variant: &str, render: &pt_core::render::Render, reference: &Reference) -> Row {
    let (mse, relmse) = reference.errors(&render.film.to_rgb(), |_| true);
    let seconds = render.stats.seconds;
    Row {
        variant: variant.to_string(),
        spp: render.stats.spp,
        mean_spp: render.stats.samples as f64 / render.film.pixels.len().max(1) as f64,
        seconds,
        wall_seconds: render.stats.wall_seconds,
        cpu_seconds: render.stats.cpu_seconds,
        samples_per_second: render.stats.samples_per_second(),
        rays_per_second: render.stats.rays_per_second(),
        mse,
        relmse,
        efficiency: metrics::efficiency(mse, seconds),
        efficiency_relmse: metrics::efficiency(relmse, seconds),
        details: render.stats.details.iter().copied().collect(),
    }
}

/// The per-column medians of several runs of one variant.
fn medians(runs: Vec<Row>) -> Row {
    let column = |f: fn(&Row) -> f64| median(&mut runs.iter().map(f).collect::<Vec<_>>());
    Row {
        variant: runs[0].variant.clone(),
        spp: column(|r| f64::from(r.spp)).round() as u32,
        mean_spp: column(|r| r.mean_spp),
        seconds: column(|r| r.seconds),
        wall_seconds: column(|r| r.wall_seconds),
        cpu_seconds: column(|r| r.cpu_seconds),
        samples_per_second: column(|r| r.samples_per_second),
        rays_per_second: column(|r| r.rays_per_second),
        mse: column(|r| r.mse),
        relmse: column(|r| r.relmse),
        efficiency: column(|r| r.efficiency),
        efficiency_relmse: column(|r| r.efficiency_relmse),
        details: runs[0]
            .details
            .keys()
            .map(|&k| {
                let mut v: Vec<f64> = runs
                    .iter()
                    .filter_map(|r| r.details.get(k).copied())
                    .collect();
                (k, median(&mut v))
            })
            .collect(),
    }
}

/// The rows as a markdown table, with efficiency ratios against the first row.
pub fn table_md(rows: &[Row]) -> String {
    let mut s = String::from(
        "| variant | spp | seconds | M samples/s | M rays/s | MSE | relMSE | efficiency | efficiency (relMSE) | vs first |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n",
    );
    let first = rows.first().map_or(1.0, |r| r.efficiency);
    for r in rows {
        let _ = writeln!(
            s,
            "| {} | {} | {:.3} | {:.3} | {:.3} | {:.4e} | {:.4e} | {} | {} | {:.2} |",
            r.variant,
            if (r.mean_spp - f64::from(r.spp)).abs() < 0.5 {
                r.spp.to_string()
            } else {
                format!("{} (mean {:.1})", r.spp, r.mean_spp)
            },
            r.seconds,
            r.samples_per_second * 1e-6,
            r.rays_per_second * 1e-6,
            r.mse,
            r.relmse,
            significant(r.efficiency),
            significant(r.efficiency_relmse),
            r.efficiency / first
        );
    }
    for r in rows.iter().filter(|r| !r.details.is_empty()) {
        let details: Vec<String> = r
            .details
            .iter()
            .map(|(k, v)| format!("{k} {}", significant(*v)))
            .collect();
        let _ = write!(s, "\n{}: {}\n", r.variant, details.join(", "));
    }
    s
}

/// `x` with four significant digits, in plain notation between 0.001 and 10^7.
pub fn significant(x: f64) -> String {
    if !x.is_finite() || x == 0.0 {
        return format!("{x}");
    }
    let magnitude = x.abs().log10().floor();
    if !(-3.0..7.0).contains(&magnitude) {
        return format!("{x:.3e}");
    }
    let decimals = (3.0 - magnitude).max(0.0) as usize;
    format!("{x:.decimals$}")
}
