//! The figures and tables of `lectures/02-whitted.md`:
//!
//! - `<scene>-d<D>.png`: Whitted's depth sequence, `mirrors` and `glass` at depth 1, 2, 3, 4
//!   and 10, and `whitted` at 10 (classic both-branch glass);
//! - `glass-both-<N>spp.png`, `glass-stochastic-<N>spp.png`, `glass-stochastic-equal-time.png`,
//!   `glass-reference.png`: both-branch against stochastic glass on `glass` at depth 10, at
//!   equal spp and at equal time (its spp, which depends on the measured seconds, is in the
//!   table), and the reference they are measured against;
//! - `whitted-constant-1spp.png`, `whitted-sampled-1spp.png`, `whitted-sampled-d10.png`:
//!   the sky's light on `whitted` as Whitted's ambient term (the scene's suggestion) against
//!   the sky sampled as a light, with one shadow ray per light, at 1 spp and (sampled) at
//!   the sequence's spp, measured against a 256-spp reference of each model;
//! - `whitted-640x480.png`: the `whitted` scene at 640 x 480, 1 spp, the scene's depth and
//!   ambient term, timed (the fastest of three renders) for the lecture's timeline of
//!   Whitted's image;
//! - `table.md`: seconds and rays per pixel of every image, the comparisons' RMSE and the
//!   timeline's seconds.

use super::measure::{pixels_seeing, render_png, scene_at_width};
use crate::error::CliError;
use pt_core::image_io::write_atomically;
use pt_core::material::Material;
use pt_core::metrics::Reference;
use pt_core::params::split_flags;
use pt_core::render::{Render, RenderSettings};
use std::fmt::Write as _;
use std::path::Path;
use whitted::GlassMode;

const STAGE: &str = "whitted";
/// Seed of the measured renders; the reference uses another, so the two are independent.
const SEED: u64 = 0;
const REFERENCE_SEED: u64 = 1;

/// How much work the figures take.
struct Budget {
    /// Image width; heights keep each scene's aspect ratio.
    width: u32,
    /// Samples per pixel of the depth sequence.
    spp: u32,
    /// Light samples per diffuse hit (`--light-samples`), for every image.
    light_samples: u32,
    /// Samples per pixel of the both-branch render of the glass comparison.
    compare_spp: u32,
    /// Samples per pixel of the comparison's reference (both-branch), and of the sky
    /// comparison's references.
    reference_spp: u32,
    /// Width of the timeline's render (640 for Whitted's timeline).
    timeline_width: u32,
}

/// About a minute on two idle cores.
const FULL: Budget = Budget {
    width: 256,
    spp: 64,
    light_samples: 8,
    compare_spp: 16,
    reference_spp: 256,
    timeline_width: 640,
};

/// Well under a second: for tests and the tour.
const QUICK: Budget = Budget {
    width: 32,
    spp: 2,
    light_samples: 1,
    compare_spp: 2,
    reference_spp: 8,
    timeline_width: 32,
};

/// The lecture's sequence: scene and maximum depth.
const SEQUENCE: &[(&str, u32)] = &[
    ("mirrors", 1),
    ("mirrors", 2),
    ("mirrors", 3),
    ("mirrors", 4),
    ("mirrors", 10),
    ("glass", 1),
    ("glass", 2),
    ("glass", 3),
    ("glass", 4),
    ("glass", 10),
    ("whitted", 10),
];

/// The scene and depth of the both-branch against stochastic comparison.
const COMPARE_SCENE: &str = "glass";
const COMPARE_DEPTH: u32 = 10;

/// The scene of the sky comparison and of the timeline, at its own depth.
const SKY_SCENE: &str = "whitted";
const SKY_DEPTH: u32 = 10;
/// How far a channel of a sky comparison's image may be from its reference before the
/// pixel counts as off.
const OFF: f32 = 0.05;
/// How often the timeline's render is timed: the fastest run counts.
const TIMELINE_RUNS: usize = 3;

/// One image's cost.
struct Row {
    /// File name.
    file: String,
    scene: &'static str,
    max_depth: u32,
    glass: GlassMode,
    /// `--ambient` as given or as the scene suggested it.
    ambient: String,
    settings: RenderSettings,
    render: Render,
}

impl Row {
    fn pixels(&self) -> f64 {
        f64::from(self.settings.width) * f64::from(self.settings.height)
    }

    /// Closest-hit rays (camera, reflected, transmitted) per pixel.
    fn closest_per_pixel(&self) -> f64 {
        self.render.stats.rays.closest as f64 / self.pixels()
    }

    /// Any-hit (shadow) rays per pixel.
    fn shadow_per_pixel(&self) -> f64 {
        self.render.stats.rays.shadow as f64 / self.pixels()
    }

    /// All rays per pixel.
    fn rays_per_pixel(&self) -> f64 {
        self.render.stats.rays.total() as f64 / self.pixels()
    }
}

/// Writes every figure and `table.md` into `dir`, at the quick budget if `quick`.
pub fn run(dir: &Path, quick: bool) -> Result<(), CliError> {
    let budget = if quick { &QUICK } else { &FULL };
    std::fs::create_dir_all(dir)?;
    let mut rows = Vec::new();
    for &(scene, max_depth) in SEQUENCE {
        let shot = Shot {
            file: format!("{scene}-d{max_depth}.png"),
            ..Shot::new(scene, max_depth, budget)
        };
        rows.push(image(dir, shot)?);
    }
    let glass = glass_comparison(dir, budget)?;
    let sky = sky_comparison(dir, budget)?;
    let timeline = timeline(dir, budget)?;
    let table = table_md(budget, quick, &rows, (&glass.0, &glass.1), &sky, &timeline)?;
    write_atomically(&dir.join("table.md"), table.as_bytes())?;
    print!("{table}");
    println!("wrote the figures and table.md into {}", dir.display());
    Ok(())
}

/// One image to render.
struct Shot {
    scene: &'static str,
    max_depth: u32,
    glass: GlassMode,
    /// `--ambient`, or the scene's suggestion (`None`).
    ambient: Option<&'static str>,
    width: u32,
    spp: u32,
    light_samples: u32,
    seed: u64,
    /// File name in the figures' directory.
    file: String,
}

impl Shot {
    /// `scene` at `max_depth` with both-branch glass, the scene's ambient term, and the
    /// budget's width, spp and light samples, seed [`SEED`], into `<scene>.png`.
    fn new(scene: &'static str, max_depth: u32, budget: &Budget) -> Self {
        Shot {
            scene,
            max_depth,
            glass: GlassMode::Both,
            ambient: None,
            width: budget.width,
            spp: budget.spp,
            light_samples: budget.light_samples,
            seed: SEED,
            file: format!("{scene}.png"),
        }
    }
}

/// Renders `shot` into `dir`.
fn image(dir: &Path, shot: Shot) -> Result<Row, CliError> {
    let (scene, settings) = scene_at_width(shot.scene, shot.width, shot.spp, shot.seed)?;
    let mut options = format!(
        "--max-depth {} --light-samples {} --glass {}",
        shot.max_depth,
        shot.light_samples,
        glass_name(shot.glass)
    );
    if let Some(ambient) = shot.ambient {
        options.push_str(&format!(" --ambient {ambient}"));
    }
    let label = format!("{} ({options}) {} spp", shot.scene, shot.spp);
    let given = split_flags(&options).map_err(CliError::Usage)?;
    let (_, params) = whitted::STAGE
        .technique(&given, &scene)
        .map_err(|e| CliError::Usage(e.to_string()))?;
    let png = dir.join(&shot.file);
    let render = render_png(STAGE, &options, &scene, &settings, &label, &png)?;
    Ok(Row {
        file: shot.file,
        scene: shot.scene,
        max_depth: shot.max_depth,
        glass: shot.glass,
        ambient: params.text("ambient").to_string(),
        settings,
        render,
    })
}

fn glass_name(glass: GlassMode) -> &'static str {
    match glass {
        GlassMode::Both => "both",
        GlassMode::Stochastic => "stochastic",
    }
}

/// Renders measured against references: both-branch against stochastic glass, or the sky
/// as an ambient term against the sky sampled.
struct Comparison {
    /// The renders, each with the index of its reference.
    rows: Vec<(Row, usize)>,
    references: Vec<Reference>,
}

/// Renders [`COMPARE_SCENE`] at [`COMPARE_DEPTH`] (returned with the pixels whose centre sees
/// glass) with both-branch glass and with
/// stochastic glass at the same spp, then with stochastic glass at the spp that takes as
/// long as both-branch did (scaled by the two renders' measured seconds, between 1 and 16
/// times the spp), and a both-branch reference at many spp with another seed.
fn glass_comparison(dir: &Path, budget: &Budget) -> Result<(Comparison, Vec<bool>), CliError> {
    let spp = budget.compare_spp;
    let render = |glass: GlassMode, spp: u32, seed: u64, file: String| {
        let shot = Shot {
            glass,
            spp,
            seed,
            file,
            ..Shot::new(COMPARE_SCENE, COMPARE_DEPTH, budget)
        };
        image(dir, shot)
    };
    let file =
        |glass: GlassMode, spp: u32| format!("{COMPARE_SCENE}-{}-{spp}spp.png", glass_name(glass));
    let both = render(GlassMode::Both, spp, SEED, file(GlassMode::Both, spp))?;
    let stochastic = render(
        GlassMode::Stochastic,
        spp,
        SEED,
        file(GlassMode::Stochastic, spp),
    )?;
    let ratio = both.render.stats.seconds / stochastic.render.stats.seconds.max(1e-9);
    let equal_time_spp = (f64::from(spp) * ratio)
        .round()
        .clamp(1.0, 16.0 * f64::from(spp)) as u32;
    let equal_time = render(
        GlassMode::Stochastic,
        equal_time_spp,
        SEED,
        format!("{COMPARE_SCENE}-stochastic-equal-time.png"),
    )?;
    let reference = render(
        GlassMode::Both,
        budget.reference_spp,
        REFERENCE_SEED,
        format!("{COMPARE_SCENE}-reference.png"),
    )?;
    let (scene, _) = scene_at_width(COMPARE_SCENE, budget.width, spp, SEED)?;
    let glass_pixels = pixels_seeing(&scene, &both.settings, |m| {
        matches!(m, Material::Dielectric { .. })
    });
    let comparison = Comparison {
        rows: vec![(both, 0), (stochastic, 0), (equal_time, 0)],
        references: vec![Reference::from_film(&reference.render.film)],
    };
    Ok((comparison, glass_pixels))
}

/// Whitted's ambient term against the sky sampled as a light, on [`SKY_SCENE`] at
/// [`SKY_DEPTH`] with one light sample: each at 1 spp, the sampled one at the sequence's
/// spp too, each measured against a reference of its own model (the two models differ:
/// the ambient term ignores what hides the sky).
fn sky_comparison(dir: &Path, budget: &Budget) -> Result<Comparison, CliError> {
    let mut rows = Vec::new();
    let mut references = Vec::new();
    for (k, ambient) in ["constant", "sampled"].into_iter().enumerate() {
        let shot = |spp: u32, seed: u64, file: String| Shot {
            ambient: Some(ambient),
            spp,
            light_samples: 1,
            seed,
            file,
            ..Shot::new(SKY_SCENE, SKY_DEPTH, budget)
        };
        let one = format!("{SKY_SCENE}-{ambient}-1spp.png");
        rows.push((image(dir, shot(1, SEED, one))?, k));
        if ambient == "sampled" {
            let file = format!("{SKY_SCENE}-sampled-d{SKY_DEPTH}.png");
            rows.push((image(dir, shot(budget.spp, SEED, file))?, k));
        }
        let file = format!("{SKY_SCENE}-{ambient}-reference.png");
        let reference = image(dir, shot(budget.reference_spp, REFERENCE_SEED, file))?;
        references.push(Reference::from_film(&reference.render.film));
    }
    Ok(Comparison { rows, references })
}

/// The timeline's render: the fastest of [`TIMELINE_RUNS`] renders of [`SKY_SCENE`] at the
/// timeline's width, 1 spp, the scene's depth and ambient term, one light sample.
fn timeline(dir: &Path, budget: &Budget) -> Result<Row, CliError> {
    let (_, settings) = scene_at_width(SKY_SCENE, budget.timeline_width, 1, SEED)?;
    let shot = || Shot {
        width: settings.width,
        spp: 1,
        light_samples: 1,
        file: format!("{SKY_SCENE}-{}x{}.png", settings.width, settings.height),
        ..Shot::new(SKY_SCENE, SKY_DEPTH, budget)
    };
    let mut fastest = image(dir, shot())?;
    for _ in 1..TIMELINE_RUNS {
        let row = image(dir, shot())?;
        if row.render.stats.seconds < fastest.render.stats.seconds {
            fastest = row;
        }
    }
    Ok(fastest)
}

/// `table.md`: seconds and rays per pixel of every image, the glass and the sky
/// comparisons, and the timeline.
fn table_md(
    budget: &Budget,
    quick: bool,
    rows: &[Row],
    (glass, glass_pixels): (&Comparison, &[bool]),
    sky: &Comparison,
    timeline: &Row,
) -> Result<String, CliError> {
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let mut s = String::from("# whitted: time and rays per pixel\n\n");
    writeln!(
        s,
        "Written by `pt figures whitted{}` on {threads} threads: images {} pixels wide, \
         {} spp, seed {SEED}, `--light-samples {}`, both-branch glass, the scene's ambient term \
         (`--ambient`: `whitted` suggests `constant`, the others take the default, `sampled`). \
         Rays per pixel are the rays traced divided by the pixels: closest-hit rays (camera, \
         reflected, transmitted) and any-hit shadow rays. One run: seconds depend on the \
         machine and its load, ray counts do not.\n",
        if quick { " --quick" } else { "" },
        budget.width,
        budget.spp,
        budget.light_samples,
    )?;
    s.push_str("| image | scene | depth | ambient | seconds | closest rays/pixel | shadow rays/pixel | rays/pixel |\n");
    s.push_str("|---|---|---:|---|---:|---:|---:|---:|\n");
    for r in rows {
        writeln!(
            s,
            "| {} | {} | {} | {} | {:.3} | {:.1} | {:.1} | {:.1} |",
            r.file,
            r.scene,
            r.max_depth,
            r.ambient,
            r.render.stats.seconds,
            r.closest_per_pixel(),
            r.shadow_per_pixel(),
            r.rays_per_pixel()
        )?;
    }
    writeln!(
        s,
        "\nBoth-branch against stochastic glass on `{COMPARE_SCENE}` at depth {COMPARE_DEPTH}: \
         at equal spp, and stochastic at the spp that takes as long as both-branch (equal time: \
         that spp is the equal-spp one scaled by the seconds the two took, so it varies from run \
         to run with the load). RMSE against a both-branch reference at {} spp with seed {REFERENCE_SEED}, less \
         the reference's own noise; \"glass pixels\" are those whose centre sees glass ({} of \
         {}); efficiency is 1 / (MSE x seconds).\n",
        budget.reference_spp,
        glass_pixels.iter().filter(|&&g| g).count(),
        glass_pixels.len(),
    )?;
    s.push_str(
        "| image | glass | spp | seconds | rays/pixel | RMSE | RMSE glass pixels | efficiency |\n",
    );
    s.push_str("|---|---|---:|---:|---:|---:|---:|---:|\n");
    for (r, k) in &glass.rows {
        let image = r.render.film.to_rgb();
        let reference = &glass.references[*k];
        let mse = reference.mse(&image, |_| true);
        let glass_mse = reference.mse(&image, |p| glass_pixels[p]);
        writeln!(
            s,
            "| {} | {} | {} | {:.3} | {:.1} | {:.4} | {:.4} | {:.3e} |",
            r.file,
            glass_name(r.glass),
            r.settings.spp,
            r.render.stats.seconds,
            r.rays_per_pixel(),
            mse.sqrt(),
            glass_mse.sqrt(),
            pt_core::metrics::efficiency(mse, r.render.stats.seconds),
        )?;
    }
    writeln!(
        s,
        "\nThe sky's light on `{SKY_SCENE}` at depth {SKY_DEPTH}, `--light-samples 1`: Whitted's \
         ambient term (`--ambient constant`) against the sky sampled as a light (`--ambient \
         sampled`). Each image is measured against a reference of its own model at {} spp with \
         seed {REFERENCE_SEED} (the models differ: the ambient term ignores what hides the sky), \
         less the reference's own noise; \"pixels off\" are those with a channel more than \
         {OFF} from the reference.\n",
        budget.reference_spp,
    )?;
    s.push_str("| image | ambient | spp | seconds | rays/pixel | RMSE | pixels off |\n");
    s.push_str("|---|---|---:|---:|---:|---:|---:|\n");
    for (r, k) in &sky.rows {
        let image = r.render.film.to_rgb();
        let reference = &sky.references[*k];
        writeln!(
            s,
            "| {} | {} | {} | {:.3} | {:.1} | {:.4} | {:.1}% |",
            r.file,
            r.ambient,
            r.settings.spp,
            r.render.stats.seconds,
            r.rays_per_pixel(),
            reference.mse(&image, |_| true).sqrt(),
            100.0 * reference.share_off(&image, OFF),
        )?;
    }
    writeln!(
        s,
        "\nWhitted's image then and now (the lecture's timeline): `{SKY_SCENE}` at {} x {}, \
         {} spp, depth {}, `--ambient {}`, `--light-samples 1`, both-branch glass, on {threads} \
         threads; the fastest of {TIMELINE_RUNS} renders.\n",
        timeline.settings.width,
        timeline.settings.height,
        timeline.settings.spp,
        timeline.max_depth,
        timeline.ambient,
    )?;
    s.push_str("| image | seconds | rays/pixel | rays/s |\n|---|---:|---:|---:|\n");
    writeln!(
        s,
        "| {} | {:.4} | {:.1} | {:.3e} |",
        timeline.file,
        timeline.render.stats.seconds,
        timeline.rays_per_pixel(),
        timeline.render.stats.rays.total() as f64 / timeline.render.stats.seconds.max(1e-9),
    )?;
    Ok(s)
}
