//! The figures and tables of `lectures/04-iterative-pt.md`, at max depth 8:
//!
//! - `recursive.png` (stage 3's direct + indirect) and `iterative.png` (stage 4's loop, NEE
//!   only) on `cornell` at equal spp and seed, and `difference.png`, their absolute
//!   difference scaled so that the largest is white (the scale is in `table.md`);
//! - `glossy-lights-{mis,nee,bsdf}.png`: the loop's three samplings at equal spp against
//!   `glossy-lights-reference.png` (MIS, another seed);
//! - `table.md`: the metrics of the difference; RMSE, seconds and efficiency per sampling.

use super::measure::{Measurement, pixels_seeing, render_png, scene_at_width};
use super::recursive_pt::{direct_indirect, mean, mis, write_png};
use crate::error::CliError;
use pt_core::image_io::write_atomically;
use pt_core::material::Material;
use pt_core::metrics;
use pt_core::metrics::Reference;
use pt_core::render::RenderSettings;
use std::fmt::Write as _;
use std::path::Path;

const STAGE: &str = "iterative-pt";
/// Seed of the measured renders; the reference uses another, so the two are independent.
const SEED: u64 = 0;
const REFERENCE_SEED: u64 = 1;
/// Max depth of every render.
const MAX_DEPTH: u32 = 8;

/// How much work the figures take.
struct Budget {
    /// Image width; heights keep each scene's aspect ratio.
    width: u32,
    /// Samples per pixel of the recursive against iterative comparison.
    equal_spp: u32,
    /// Samples per pixel of the three samplings on `glossy-lights`.
    sampling_spp: u32,
    /// Samples per pixel of the `glossy-lights` reference.
    reference_spp: u32,
}

/// About a minute on two cores.
const FULL: Budget = Budget {
    width: 128,
    equal_spp: 64,
    sampling_spp: 256,
    reference_spp: 4096,
};

/// A second or two: for tests and the tour.
const QUICK: Budget = Budget {
    width: 32,
    equal_spp: 4,
    sampling_spp: 4,
    reference_spp: 32,
};

/// The loop's samplings (`--sampling` values), in table order.
const SAMPLINGS: [&str; 3] = ["mis", "nee", "bsdf"];

/// Writes every figure and `table.md` into `dir`, at the quick budget if `quick`.
pub fn run(dir: &Path, quick: bool) -> Result<(), CliError> {
    let budget = if quick { &QUICK } else { &FULL };
    std::fs::create_dir_all(dir)?;
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let mut table = String::from(
        "# iterative-pt: the loop against the recursion, MIS against NEE and BSDF\n\n",
    );
    let _ = writeln!(
        table,
        "Written by `pt figures iterative-pt{}` on {threads} threads: images {} pixels wide, \
         seed {SEED}, max depth {MAX_DEPTH}. One run: seconds depend on the machine and its \
         load.\n",
        if quick { " --quick" } else { "" },
        budget.width,
    );
    table.push_str(&recursive_against_iterative(dir, budget)?);
    table.push_str(&samplings(dir, budget)?);
    write_atomically(&dir.join("table.md"), table.as_bytes())?;
    print!("{table}");
    println!("wrote the figures and table.md into {}", dir.display());
    Ok(())
}

/// Stage 3's direct + indirect and stage 4's NEE-only loop on `cornell`, same spp and seed.
fn recursive_against_iterative(dir: &Path, budget: &Budget) -> Result<String, CliError> {
    let (scene, settings) = scene_at_width("cornell", budget.width, budget.equal_spp, SEED)?;
    let recursive = direct_indirect(MAX_DEPTH, "camera-and-specular");
    let iterative = format!("--sampling nee --max-depth {MAX_DEPTH}");
    let label = format!("cornell recursive {} spp", settings.spp);
    let png = dir.join("recursive.png");
    let a = render_png("recursive-pt", &recursive, &scene, &settings, &label, &png)?;
    let label = format!("cornell iterative {} spp", settings.spp);
    let png = dir.join("iterative.png");
    let b = render_png(STAGE, &iterative, &scene, &settings, &label, &png)?;

    let (ia, ib) = (a.film.to_rgb(), b.film.to_rgb());
    let m = metrics::compare(&ib, &ia);
    let diff: Vec<f32> = ia.iter().zip(&ib).map(|(x, y)| (x - y).abs()).collect();
    let largest = diff.iter().copied().fold(0.0f32, f32::max);
    let exposure = if largest > 0.0 { -largest.log2() } else { 0.0 };
    write_png(&dir.join("difference.png"), &settings, diff, exposure)?;
    let (ma, sa) = a.film.mean_with_standard_error();
    let mut s = format!(
        "## The recursion and the loop (`cornell`, {} spp, same seed)\n\n\
         `recursive.png`: stage 3's direct + indirect; `iterative.png`: stage 4's loop with NEE \
         only. Both draw the same random numbers in the same order for the same decisions, so \
         they trace the same paths: the images differ only by f32 rounding (the recursion \
         adds the vertices' light from the last vertex back, the loop from the first on).\n\n\
         | | recursive | iterative |\n|---|---:|---:|\n\
         | seconds | {:.2} | {:.2} |\n| image mean | {:.6} | {:.6} |\n\n",
        settings.spp, a.stats.seconds, b.stats.seconds, m.mean_b, m.mean_a
    );
    let _ = writeln!(
        s,
        "| metric of iterative against recursive | value |\n|---|---:|\n\
         | MSE | {:.3e} |\n| RMSE | {:.3e} |\n| mean absolute difference | {:.3e} |\n\
         | largest absolute difference | {largest:.3e} |\n\
         | image mean's standard error (the noise, for scale) | {sa:.3e} |\n\
         | largest difference relative to the image mean | {:.1e} |\n\n\
         `difference.png` is |iterative - recursive| at exposure {exposure:+.1} stops: the \
         largest difference is white.\n",
        m.mse,
        m.rmse,
        m.mae,
        f64::from(largest) / ma
    );
    Ok(s)
}

/// MIS, NEE only and BSDF only on `glossy-lights` at equal spp against a reference.
fn samplings(dir: &Path, budget: &Budget) -> Result<String, CliError> {
    let name = "glossy-lights";
    let (scene, settings) =
        scene_at_width(name, budget.width, budget.reference_spp, REFERENCE_SEED)?;
    let label = format!("{name} reference, mis {} spp", settings.spp);
    let png = dir.join(format!("{name}-reference.png"));
    let render = render_png(STAGE, &mis(MAX_DEPTH), &scene, &settings, &label, &png)?;
    let reference = Reference::from_film(&render.film);
    let on_plate = pixels_seeing(&scene, &settings, |m| {
        matches!(m, Material::Conductor { .. })
    });

    let settings = RenderSettings {
        spp: budget.sampling_spp,
        seed: SEED,
        ..settings
    };
    let mut rows = Vec::new();
    for sampling in SAMPLINGS {
        let options = format!("--sampling {sampling} --max-depth {MAX_DEPTH}");
        let label = format!("{name} {sampling} {} spp", settings.spp);
        let png = dir.join(format!("{name}-{sampling}.png"));
        let render = render_png(STAGE, &options, &scene, &settings, &label, &png)?;
        let image = render.film.to_rgb();
        rows.push(Row {
            sampling,
            m: Measurement::new(&render, settings.spp, &reference),
            plates_mse: reference.mse(&image, |p| on_plate[p]),
            rest_mse: reference.mse(&image, |p| !on_plate[p]),
            mean: mean(&image),
        });
    }
    let best = rows.iter().map(|r| r.m.efficiency()).fold(0.0, f64::max);
    let best_plates = rows.iter().map(Row::plates_efficiency).fold(0.0, f64::max);
    let mut s = format!(
        "## MIS, NEE only, BSDF only (`{name}`, {} spp)\n\n\
         Reference: MIS at {} spp, seed {REFERENCE_SEED}; RMSE is against it less its own \
         noise, over the whole image, over the pixels whose centre sees a plate, and over the \
         others (lights, backdrop); efficiency is 1 / (MSE x seconds), over the whole image \
         and over the plates, and \"vs best\" divides it by the best sampling's.\n\n\
         | sampling | seconds | RMSE | efficiency | vs best | RMSE on the plates | efficiency on the plates | vs best | RMSE elsewhere | image mean |\n\
         |---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n",
        settings.spp, budget.reference_spp
    );
    for r in &rows {
        let _ = writeln!(
            s,
            "| {} | {:.2} | {:.4} | {:.3e} | {:.3} | {:.4} | {:.3e} | {:.3} | {:.4} | {:.4} |",
            r.sampling,
            r.m.seconds,
            r.m.rmse(),
            r.m.efficiency(),
            r.m.efficiency() / best,
            r.plates_mse.sqrt(),
            r.plates_efficiency(),
            r.plates_efficiency() / best_plates,
            r.rest_mse.sqrt(),
            r.mean,
        );
    }
    Ok(s)
}

/// One sampling measured on `glossy-lights`.
struct Row {
    /// Its name.
    sampling: &'static str,
    /// Over the whole image.
    m: Measurement,
    /// The MSE over the pixels whose centre sees a plate.
    plates_mse: f64,
    /// The MSE over the other pixels.
    rest_mse: f64,
    /// The image mean.
    mean: f64,
}

impl Row {
    /// `1 / (MSE x seconds)` over the plates.
    fn plates_efficiency(&self) -> f64 {
        metrics::efficiency(self.plates_mse, self.m.seconds)
    }
}
