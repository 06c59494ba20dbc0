//! `pt render`: one image with one stage.

use crate::error::{CliError, usage};
use crate::report::{Stats, progress_bar};
use crate::scenes;
use crate::stages::{
    self, AovArg, EmissionArg, GlassArg, HeuristicArg, LightSelectArg, RecursiveArg, SamplingArg,
    StageOptions,
};
use clap::Args;
use mc_estimator::Strategy;
use pt_core::image_io::{Format, RgbImage, write_atomically};
use pt_core::render::RenderSettings;
use std::path::PathBuf;

/// Options of `pt render`.
#[derive(Args, Debug, Clone)]
pub struct RenderArgs {
    /// Stage to render with (see `pt stages`); default: the most advanced stage.
    #[arg(long)]
    pub stage: Option<String>,
    /// Built-in scene name, optionally with parameters (`furnace-closed:albedo=0.9`; see
    /// `pt scenes`), or a scene file `FILE.toml`.
    #[arg(long, default_value = "cornell")]
    pub scene: String,
    /// Samples per pixel (default: the scene's).
    #[arg(long)]
    pub spp: Option<u32>,
    /// Image width in pixels (default: the scene's).
    #[arg(long)]
    pub width: Option<u32>,
    /// Image height in pixels (default: the scene's).
    #[arg(long)]
    pub height: Option<u32>,
    /// Seed of the random streams.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Maximum number of bounces (default: the scene's).
    #[arg(long)]
    pub max_depth: Option<u32>,
    /// Worker threads (default: one per core).
    #[arg(long, default_value_t = 0)]
    pub threads: usize,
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
    /// Debug stage: which surface property to show.
    #[arg(long, value_enum, default_value_t = AovArg::Albedo)]
    pub aov: AovArg,
    /// mc-estimator: the estimator of reflected direct light.
    #[arg(long, default_value = "mis", value_parser = clap::builder::PossibleValuesParser::new(Strategy::NAMES))]
    pub strategy: String,
    /// mc-estimator: how light-sampling strategies choose a light.
    #[arg(long, value_enum, default_value_t = LightSelectArg::Power)]
    pub light_select: LightSelectArg,
    /// mc-estimator: the MIS heuristic.
    #[arg(long, value_enum, default_value_t = HeuristicArg::Power)]
    pub heuristic: HeuristicArg,
    /// mc-estimator: estimator samples per camera sample.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..))]
    pub estimator_samples: u32,
    /// whitted: light samples per diffuse or glossy hit.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..))]
    pub light_samples: u32,
    /// whitted: trace both glass branches, or one chosen by Fresnel probability.
    #[arg(long, value_enum, default_value_t = GlassArg::Both)]
    pub glass: GlassArg,
    /// recursive-pt: which recursive path tracer.
    #[arg(long, value_enum, default_value_t = RecursiveArg::DirectIndirect)]
    pub integrator: RecursiveArg,
    /// recursive-pt direct-indirect: when indirect rays count emission.
    #[arg(long, value_enum, default_value_t = EmissionArg::CameraAndSpecular)]
    pub emission: EmissionArg,
    /// iterative-pt: the estimators the path loop combines.
    #[arg(long, value_enum, default_value_t = SamplingArg::Mis)]
    pub sampling: SamplingArg,
}

/// Runs `pt render`.
pub fn run(args: &RenderArgs) -> Result<(), CliError> {
    let stage = args
        .stage
        .clone()
        .unwrap_or_else(|| stages::default_stage().to_string());
    stages::validate(&stage)?;
    let scene = scenes::load(&args.scene)?;
    let d = scene.defaults;
    let settings = RenderSettings {
        width: args.width.unwrap_or(d.width),
        height: args.height.unwrap_or(d.height),
        spp: args.spp.unwrap_or(d.spp),
        seed: args.seed,
        threads: args.threads,
    };
    if settings.width == 0 || settings.height == 0 || settings.spp == 0 {
        return Err(usage("--width, --height and --spp must be at least 1"));
    }
    let max_depth = args.max_depth.unwrap_or(d.max_depth);
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("out/{}-{}.png", scene.name, stage)));
    Format::from_path(&out).map_err(|e| usage(e.to_string()))?;
    let strategy = Strategy::from_name(
        &args.strategy,
        args.light_select.into(),
        args.heuristic.into(),
    )
    .expect("clap admits only strategy names");
    let options = StageOptions {
        aov: args.aov.into(),
        strategy,
        estimator_samples: args.estimator_samples,
        max_depth,
        light_samples: args.light_samples,
        glass: args.glass.into(),
        recursive: args.integrator,
        emission: args.emission.into(),
        sampling: args.sampling.into(),
    };

    let bar = progress_bar(&format!("{stage} {}", scene.name));
    let progress = |done: usize, total: usize| {
        bar.set_length(total as u64);
        bar.set_position(done as u64);
    };
    let (render, integrator) = stages::render(&stage, &options, &scene, &settings, &progress)?;
    bar.finish_and_clear();

    if let Some(dir) = out.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)?;
    }
    let image = RgbImage {
        width: settings.width,
        height: settings.height,
        data: render.film.to_rgb(),
    };
    image.write(&out, args.exposure)?;
    let stats = Stats::new(
        &stage,
        &integrator,
        &scene.name,
        &settings,
        max_depth,
        &render,
    );
    if let Some(path) = &args.stats {
        write_atomically(path, serde_json::to_string_pretty(&stats)?.as_bytes())?;
    }
    println!("{} -> {}", stats.summary(), out.display());
    Ok(())
}
