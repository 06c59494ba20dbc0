//! The figures and tables of `lectures/02-whitted.md`:
//!
//! - `<scene>-d<D>.png`: Whitted's depth sequence, `mirrors` and `glass` at depth 1, 2, 3, 4
//!   and 10, and `whitted` at 10 (classic both-branch glass);
//! - `glass-both-<N>spp.png`, `glass-stochastic-<N>spp.png`, `glass-stochastic-equal-time.png`,
//!   `glass-reference.png`: both-branch against stochastic glass on `glass` at depth 10, at
//!   equal spp and at equal time (its spp, which depends on the measured seconds, is in the
//!   table), and the reference they are measured against;
//! - `table.md`: seconds and rays per pixel of every image, and the comparison's RMSE.

use super::measure::{pixels_seeing, render_png, scene_at_width};
use crate::error::CliError;
use pt_core::image_io::write_atomically;
use pt_core::material::Material;
use pt_core::metrics::Reference;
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
    /// Samples per pixel of the comparison's reference (both-branch).
    reference_spp: u32,
}

/// About a minute on two idle cores.
const FULL: Budget = Budget {
    width: 256,
    spp: 64,
    light_samples: 8,
    compare_spp: 16,
    reference_spp: 256,
};

/// Well under a second: for tests and the tour.
const QUICK: Budget = Budget {
    width: 32,
    spp: 2,
    light_samples: 1,
    compare_spp: 2,
    reference_spp: 8,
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

/// One image's cost.
struct Row {
    /// File name.
    file: String,
    scene: &'static str,
    max_depth: u32,
    glass: GlassMode,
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
            scene,
            max_depth,
            glass: GlassMode::Both,
            spp: budget.spp,
            seed: SEED,
            file: format!("{scene}-d{max_depth}.png"),
        };
        rows.push(image(dir, budget, shot)?);
    }
    let comparison = glass_comparison(dir, budget)?;
    let table = table_md(budget, quick, &rows, &comparison)?;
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
    spp: u32,
    seed: u64,
    /// File name in the figures' directory.
    file: String,
}

/// Renders `shot` into `dir` at the budget's width and light samples.
fn image(dir: &Path, budget: &Budget, shot: Shot) -> Result<Row, CliError> {
    let (scene, settings) = scene_at_width(shot.scene, budget.width, shot.spp, shot.seed)?;
    let options = format!(
        "--max-depth {} --light-samples {} --glass {}",
        shot.max_depth,
        budget.light_samples,
        glass_name(shot.glass)
    );
    let label = format!(
        "{} depth {} {} {} spp",
        shot.scene,
        shot.max_depth,
        glass_name(shot.glass),
        shot.spp
    );
    let png = dir.join(&shot.file);
    let render = render_png(STAGE, &options, &scene, &settings, &label, &png)?;
    Ok(Row {
        file: shot.file,
        scene: shot.scene,
        max_depth: shot.max_depth,
        glass: shot.glass,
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

/// Both-branch against stochastic glass: the renders and what they are measured against.
struct Comparison {
    /// Both-branch and stochastic at equal spp, then stochastic at equal time.
    rows: Vec<Row>,
    reference: Reference,
    /// The pixels whose centre sees glass.
    glass_pixels: Vec<bool>,
}

/// Renders [`COMPARE_SCENE`] at [`COMPARE_DEPTH`] with both-branch glass and with
/// stochastic glass at the same spp, then with stochastic glass at the spp that takes as
/// long as both-branch did (scaled by the two renders' measured seconds, between 1 and 16
/// times the spp), and a both-branch reference at many spp with another seed.
fn glass_comparison(dir: &Path, budget: &Budget) -> Result<Comparison, CliError> {
    let spp = budget.compare_spp;
    let render = |glass: GlassMode, spp: u32, seed: u64, file: String| {
        let shot = Shot {
            scene: COMPARE_SCENE,
            max_depth: COMPARE_DEPTH,
            glass,
            spp,
            seed,
            file,
        };
        image(dir, budget, shot)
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
    Ok(Comparison {
        rows: vec![both, stochastic, equal_time],
        reference: Reference::from_film(&reference.render.film),
        glass_pixels,
    })
}

/// `table.md`: seconds and rays per pixel of every image, then the glass comparison.
fn table_md(
    budget: &Budget,
    quick: bool,
    rows: &[Row],
    c: &Comparison,
) -> Result<String, CliError> {
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let mut s = String::from("# whitted: time and rays per pixel\n\n");
    writeln!(
        s,
        "Written by `pt figures whitted{}` on {threads} threads: images {} pixels wide, \
         {} spp, seed {SEED}, `--light-samples {}`, both-branch glass. Rays per pixel are the \
         rays traced divided by the pixels: closest-hit rays (camera, reflected, transmitted) \
         and any-hit shadow rays. One run: seconds depend on the machine and its load, ray \
         counts do not.\n",
        if quick { " --quick" } else { "" },
        budget.width,
        budget.spp,
        budget.light_samples,
    )?;
    s.push_str("| image | scene | depth | seconds | closest rays/pixel | shadow rays/pixel | rays/pixel |\n");
    s.push_str("|---|---|---:|---:|---:|---:|---:|\n");
    for r in rows {
        writeln!(
            s,
            "| {} | {} | {} | {:.3} | {:.1} | {:.1} | {:.1} |",
            r.file,
            r.scene,
            r.max_depth,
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
        c.glass_pixels.iter().filter(|&&g| g).count(),
        c.glass_pixels.len(),
    )?;
    s.push_str(
        "| image | glass | spp | seconds | rays/pixel | RMSE | RMSE glass pixels | efficiency |\n",
    );
    s.push_str("|---|---|---:|---:|---:|---:|---:|---:|\n");
    for r in &c.rows {
        let image = r.render.film.to_rgb();
        let mse = c.reference.mse(&image, |_| true);
        let glass_mse = c.reference.mse(&image, |p| c.glass_pixels[p]);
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
    Ok(s)
}
