//! `pt reference`: a high-sample reference image, rendered once and cached.
//!
//! The cache key is a hash of the scene's content (every primitive, material, light and the
//! camera, as loaded: a changed scene file or mesh gives another key) and of everything else
//! that changes the expected image or the noise: resolution, samples per pixel, seed, stage
//! and every stage parameter. The cached file is an EXR with the mean (`R`, `G`, `B`), the
//! variance of each mean (`variance.R` ...) and the sample count per pixel, so that error
//! measurements can take the reference's own noise off.

use crate::error::{CliError, usage};
use crate::frame::FrameArgs;
use crate::report::{advance, progress_bar};
use crate::stages;
use clap::Args;
use pt_core::image_io::{Channels, Format, write_atomically};
use pt_core::metrics::Reference;
use pt_core::params::split_flags;
use pt_core::render::RenderSettings;
use pt_core::{SamplerKind, Scene};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The stage that renders references unless told otherwise: unbiased at any depth, with
/// roulette where the depth is unlimited.
pub const REFERENCE_STAGE: &str = "russian-roulette";

/// The seed of references, far from the small seeds of the renders measured against them.
pub const REFERENCE_SEED: u64 = 1_000_003;

/// Options of `pt reference`; the stage's own options come from its table.
#[derive(Args, Debug, Clone)]
pub struct ReferenceArgs {
    /// Built-in scene name (with parameters) or scene file.
    #[arg(long, default_value = "cornell")]
    pub scene: String,
    /// Stage that renders it.
    #[arg(long, default_value = REFERENCE_STAGE)]
    pub stage: String,
    /// Samples per pixel.
    #[arg(long, default_value_t = 4096)]
    pub spp: u32,
    /// Image size and worker threads.
    #[command(flatten)]
    pub frame: FrameArgs,
    /// Seed of the random streams.
    #[arg(long, default_value_t = REFERENCE_SEED)]
    pub seed: u64,
    /// Output EXR (mean, variance of the mean and sample count per pixel).
    #[arg(long)]
    pub out: PathBuf,
}

/// A reference image and where its cached file is.
pub struct Cached {
    /// The mean and the noise of the reference.
    pub reference: Reference,
    /// The film's channels as cached.
    pub channels: Channels,
    /// The cached EXR.
    pub path: PathBuf,
    /// Whether it was rendered now (false: read from the cache).
    pub rendered: bool,
}

/// The directory of cached references: `$PT_REFERENCE_CACHE`, else `target/pt-references`.
pub fn cache_dir() -> PathBuf {
    std::env::var_os("PT_REFERENCE_CACHE")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("target/pt-references"))
}

/// FNV-1a, 64 bits: a stable hash of everything written to it.
struct Fnv(u64);

impl std::fmt::Write for Fnv {
    fn write_str(&mut self, s: &str) -> std::fmt::Result {
        for b in s.bytes() {
            self.0 = (self.0 ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3);
        }
        Ok(())
    }
}

/// A stable hash of `scene`'s content (every primitive, material, light and the camera),
/// in hex: equal for equal scenes on any machine.
pub fn scene_hash(scene: &Scene) -> String {
    let mut h = Fnv(0xcbf2_9ce4_8422_2325);
    let _ = write!(h, "{scene:?}");
    format!("{:016x}", h.0)
}

/// The cache key of a reference: the scene's content, the settings and the stage's
/// resolved parameters.
fn key(scene: &Scene, settings: &RenderSettings, stage: &str, params: &str) -> String {
    let mut h = Fnv(0xcbf2_9ce4_8422_2325);
    let _ = write!(
        h,
        "pt-reference v2|{scene:?}|{}x{}|{}|{}|{stage}|{params}",
        settings.width, settings.height, settings.spp, settings.seed
    );
    format!("{:016x}", h.0)
}

/// The reference of `scene` with `settings` by `stage` with the `given` options: from the
/// cache, or rendered (with a progress bar) and cached.
///
/// A reference samples independently and gives every pixel all its samples, whatever
/// `settings` say of the sampler and adaptive sampling: the variance of the mean its EXR
/// records, and that `pt bench` takes off the errors it measures, is the film's `s^2 / n`,
/// which is the mean's variance for independent samples only (a low-discrepancy sampler's
/// mean is more accurate than that, so its references would make errors look smaller than
/// they are), and stopping pixels early biases the mean (docs/sampling.md).
pub fn cached(
    scene: &Scene,
    settings: &RenderSettings,
    stage: &str,
    given: &[(String, String)],
) -> Result<Cached, CliError> {
    let settings = &RenderSettings {
        sampler: SamplerKind::Independent,
        adaptive: None,
        ..*settings
    };
    let entry = stages::find(stage)?;
    let (mut technique, params) = entry
        .stage
        .technique(given, scene)
        .map_err(|e| usage(e.to_string()))?;
    let dir = cache_dir();
    let path = dir.join(format!(
        "{}-{}.exr",
        scene.name.replace(['/', ':', ','], "_"),
        key(scene, settings, stage, &params.to_string())
    ));
    if let Ok(channels) = Channels::read_exr(&path) {
        return Ok(Cached {
            reference: reference_of(&channels, &path)?,
            channels,
            path,
            rendered: false,
        });
    }
    let label = format!("reference {} {stage} {} spp", scene.name, settings.spp);
    let bar = progress_bar(&label);
    let render = technique.render(scene, settings, &|f| advance(&bar, f));
    bar.finish_and_clear();
    std::fs::create_dir_all(&dir)?;
    let channels = render.film.to_channels();
    channels.write_exr(&path)?;
    let description = format!(
        "scene {}\nstage {stage}\n{params}\n{}x{} {} spp seed {}\nrendered in {:.1} s\n",
        scene.name,
        settings.width,
        settings.height,
        settings.spp,
        settings.seed,
        render.stats.seconds
    );
    write_atomically(&path.with_extension("txt"), description.as_bytes())?;
    Ok(Cached {
        reference: Reference::from_film(&render.film),
        channels,
        path,
        rendered: true,
    })
}

/// The reference an image file holds: an EXR with `variance.*` channels knows its noise;
/// any other image (PNG, PFM, a plain EXR) is taken as exact.
pub fn reference_of(channels: &Channels, path: &Path) -> Result<Reference, CliError> {
    let rgb = channels.rgb().ok_or_else(|| {
        usage(format!(
            "{}: an EXR reference needs R, G and B channels",
            path.display()
        ))
    })?;
    let noise = match (
        channels.get("variance.R"),
        channels.get("variance.G"),
        channels.get("variance.B"),
    ) {
        (Some(r), Some(g), Some(b)) => r
            .iter()
            .zip(g)
            .zip(b)
            .flat_map(|((r, g), b)| [*r, *g, *b].map(f64::from))
            .collect(),
        _ => vec![0.0; rgb.data.len()],
    };
    Ok(Reference {
        image: rgb.data,
        noise,
    })
}

/// Reads a reference from a file: see [`reference_of`]; PNG and PFM files are exact.
pub fn read(path: &Path) -> Result<(Reference, u32, u32), CliError> {
    let format = Format::from_path(path).map_err(|e| usage(e.to_string()))?;
    if format == Format::Exr {
        let channels = Channels::read_exr(path).map_err(|e| usage(e.to_string()))?;
        let r = reference_of(&channels, path)?;
        return Ok((r, channels.width, channels.height));
    }
    let image = pt_core::image_io::RgbImage::read(path).map_err(|e| usage(e.to_string()))?;
    let (w, h) = (image.width, image.height);
    Ok((Reference::exact(image.data), w, h))
}

/// Runs `pt reference`.
pub fn run(args: &ReferenceArgs, given: &[(String, String)]) -> Result<(), CliError> {
    if Format::from_path(&args.out).map_err(|e| usage(e.to_string()))? != Format::Exr {
        return Err(usage(format!(
            "{}: a reference is written as .exr (mean, variance and count per pixel)",
            args.out.display()
        )));
    }
    let scene = crate::scenes::load(&args.scene)?;
    let d = scene.defaults;
    let (width, height) = args.frame.size(&d);
    let settings = RenderSettings {
        seed: args.seed,
        threads: args.frame.threads,
        ..RenderSettings::new(width, height, args.spp)
    };
    let from_scene = args.frame.size_from_scene();
    crate::limits::check_image(settings.width, settings.height, settings.spp, from_scene)?;
    crate::limits::check_threads(settings.threads)?;
    crate::limits::check_writable(&args.out, "--out")?;
    let c = cached(&scene, &settings, &args.stage, given)?;
    if let Some(dir) = args.out.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)?;
    }
    c.channels.write_exr(&args.out)?;
    println!(
        "{} reference of {} ({}x{}, {} spp) -> {} (cache {})",
        if c.rendered { "rendered" } else { "cached" },
        scene.name,
        settings.width,
        settings.height,
        settings.spp,
        args.out.display(),
        c.path.display()
    );
    Ok(())
}

/// The options of a stage written as one string, as (name, value) pairs.
pub fn options(stage: &str, text: &str) -> Result<Vec<(String, String)>, CliError> {
    split_flags(text).map_err(|e| usage(format!("stage '{stage}': {e}")))
}
