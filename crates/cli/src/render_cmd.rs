//! `pt render`: one image with one stage.

use crate::error::{CliError, usage};
use crate::frame::FrameArgs;
use crate::limits;
use crate::part;
use crate::report::{Stats, advance, progress_bar};
use crate::sampling::SamplingArgs;
use crate::scenes;
use crate::stages;
use crate::tev;
use clap::Args;
use pt_core::image_io::{Format, RgbImage, write_atomically};
use pt_core::render::{Clock, RenderSettings, TileView};
use std::path::PathBuf;

/// Options of `pt render` that every stage shares; each stage's own options (`--sampling`,
/// `--max-depth`, ...) come from its parameter table ([`crate::options`]).
#[derive(Args, Debug, Clone)]
pub struct RenderArgs {
    /// Stage to render with (see `pt stages`); default: the most advanced stage.
    #[arg(long)]
    pub stage: Option<String>,
    /// Built-in scene name, optionally with parameters (`furnace-closed:albedo=0.9`; see
    /// `pt scenes`), a scene file `FILE.toml`, or a Mitsuba 3 scene `FILE.xml`.
    #[arg(long, default_value = "cornell")]
    pub scene: String,
    /// A `$name` parameter of a Mitsuba .xml scene, `name=value` (repeatable).
    #[arg(long = "param", value_name = "NAME=VALUE")]
    pub param: Vec<String>,
    /// Samples per pixel (default: the scene's; with --time: as many as the time allows).
    #[arg(long)]
    pub spp: Option<u32>,
    /// Render progressively until this many seconds have passed (at least one sample per
    /// pixel; at most --spp if given).
    #[arg(long)]
    pub time: Option<f64>,
    /// Image size and worker threads.
    #[command(flatten)]
    pub frame: FrameArgs,
    /// Seed of the random streams.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Output image: .png (sRGB, tone-mapped by --exposure), .exr or .pfm (linear).
    /// Default: out/<scene>-<stage>.png.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Write render statistics as JSON to this file.
    #[arg(long)]
    pub stats: Option<PathBuf>,
    /// Exposure in stops applied to PNG output.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub exposure: f32,
    /// The clock of --time and of the reported seconds: wall-clock time, or the process's
    /// CPU time per worker thread (fair on a machine other programs load).
    #[arg(long, value_enum, default_value_t = ClockArg::Wall)]
    pub clock: ClockArg,
    /// The sample generator and adaptive sampling.
    #[command(flatten)]
    pub sampling: SamplingArgs,
    /// Render only the samples A..B-1 of every pixel, with the random streams of the full
    /// render of --spp samples, into an EXR part for `pt merge` (default
    /// out/<scene>-<stage>-samples-A-B.exr).
    #[arg(long, value_name = "A..B", value_parser = crate::part::parse_range)]
    pub sample_range: Option<(u32, u32)>,
    /// Stream the image to a running tev viewer as tiles finish, with the variance of each
    /// pixel as a second layer (address default: 127.0.0.1:14158). Without a tev listening
    /// the render goes on, after a warning.
    #[arg(long, value_name = "HOST:PORT", num_args = 0..=1,
          default_missing_value = tev::DEFAULT_ADDRESS)]
    pub tev: Option<String>,
}

/// `--clock` on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum ClockArg {
    /// Wall-clock time.
    Wall,
    /// CPU time of the process divided by the worker threads.
    Cpu,
}

impl From<ClockArg> for Clock {
    fn from(c: ClockArg) -> Clock {
        match c {
            ClockArg::Wall => Clock::Wall,
            ClockArg::Cpu => Clock::Cpu,
        }
    }
}

/// Runs `pt render` with the stage options `given` on the command line.
pub fn run(args: &RenderArgs, given: &[(String, String)]) -> Result<(), CliError> {
    let stage = match &args.stage {
        Some(name) => &stages::find(name)?.stage,
        None => stages::default_stage(),
    };
    let scene = scenes::load_with(&args.scene, &args.param)?;
    let d = scene.defaults;
    let (width, height) = args.frame.size(&d);
    let settings = RenderSettings {
        width,
        height,
        spp: match (args.spp, args.time) {
            (Some(spp), _) => spp,
            (None, Some(_)) => u32::MAX,
            (None, None) => d.spp,
        },
        seed: args.seed,
        threads: args.frame.threads,
        time_limit: args.time,
        clock: args.clock.into(),
        sample_range: args.sample_range,
        ..RenderSettings::new(1, 1, 1)
    };
    let settings = args.sampling.apply(settings)?;
    limits::check_image(
        settings.width,
        settings.height,
        settings.spp,
        args.frame.size_from_scene(),
    )?;
    limits::check_threads(settings.threads)?;
    if let Some(t) = args.time.filter(|t| !(t.is_finite() && *t > 0.0)) {
        return Err(usage(format!(
            "--time {t}: must be a positive number of seconds"
        )));
    }
    let out = args.out.clone().unwrap_or_else(|| {
        PathBuf::from(match args.sample_range {
            Some((a, b)) => format!("out/{}-{}-samples-{a}-{b}.exr", scene.name, stage.name),
            None => format!("out/{}-{}.png", scene.name, stage.name),
        })
    });
    let format = Format::from_path(&out).map_err(|e| usage(e.to_string()))?;
    if let Some((a, b)) = args.sample_range {
        part::check_render_range((a, b), &settings, format)?;
    }
    limits::check_writable(&out, "--out")?;
    if let Some(path) = &args.stats {
        limits::check_writable(path, "--stats")?;
    }
    if let Some(address) = &args.tev {
        tev::check_address(address)?;
    }

    let preview = args.tev.as_deref().map(|address| {
        let name = out.display().to_string();
        tev::Preview::connect(address, &name, settings.width, settings.height)
    });
    let on_tile = |tile: &TileView<'_>| {
        if let Some(p) = &preview {
            p.send(tev::Block::of_tile(tile));
        }
    };
    let bar = progress_bar(&format!("{} {}", stage.name, scene.name));
    let rendered = stages::render_observed(
        stage.name,
        given,
        &scene,
        &settings,
        &|f| advance(&bar, f),
        &on_tile,
    )?;
    bar.finish_and_clear();
    if let Some(p) = preview {
        p.finish(&rendered.render.film);
    }

    if let Some(dir) = out.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)?;
    }
    if let Some(range) = args.sample_range {
        part::Part {
            header: part::Header::new(&scene, stage.name, &rendered.params, &settings, range),
            film: rendered.render.film.clone(),
        }
        .write(&out)?;
    } else {
        let image = RgbImage {
            width: settings.width,
            height: settings.height,
            data: rendered.render.film.to_rgb(),
        };
        image.write(&out, args.exposure)?;
    }
    let stats = Stats::new(
        stage.name,
        &rendered.name,
        &scene.name,
        &settings,
        &rendered.params,
        &rendered.render,
    );
    if let Some(path) = &args.stats {
        write_atomically(path, serde_json::to_string_pretty(&stats)?.as_bytes())?;
    }
    println!("{} -> {}", stats.summary(), out.display());
    Ok(())
}
