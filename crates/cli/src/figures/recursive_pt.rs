//! The figures and tables of `lectures/03-recursive-pt.md`, all of stage 3's
//! [`recursive_pt::DirectIndirect`] and [`recursive_pt::Kajiya`] at max depth 8 unless named:
//!
//! - `direct-only.png` (max depth 1) and `with-indirect.png` (max depth 8) on `cornell`;
//! - `cumulative-<k>.png`: paths of at most k bounces, k = 0, 1, 2, 3, 4, 7, 8, all with the
//!   same seed; `bounce-<k>.png`: the light of paths of exactly k bounces, k = 0, 1, 2, 3, 4
//!   and 8, as `cumulative-k` minus `cumulative-(k-1)` (see [`bounces`] for why that
//!   difference is exact), brightened by the exposure `table.md` gives;
//! - `kajiya-<n>spp.png`, `direct-indirect-<n>spp.png` at 1, 32 and 1024 spp against
//!   `reference.png` (stage 4's MIS, another seed), with RMSE and seconds in `table.md`;
//! - `cornell-spheres-{camera-only,camera-and-specular,kajiya}.png`: the emission rules on a
//!   light seen in a mirror and through glass, and `cornell-spheres-lost.png`, what the
//!   `depth == 0` rule loses (the difference of the two rules, same seed, exposure 0);
//! - `table.md`: every number above.

use super::measure::{Measurement, render_png, scene_at_width};
use crate::error::CliError;
use pt_core::image_io::{RgbImage, write_atomically};
use pt_core::metrics::Reference;
use pt_core::render::{Render, RenderSettings};
use std::fmt::Write as _;
use std::path::Path;

const STAGE: &str = "recursive-pt";
/// Seed of the measured renders; the references use another, so the two are independent.
const SEED: u64 = 0;
const REFERENCE_SEED: u64 = 1;
/// Max depth of every render but the bounce series.
const MAX_DEPTH: u32 = 8;
/// The max depths of the bounce series; bounce k is the difference of k and k - 1.
const CUMULATIVE: [u32; 7] = [0, 1, 2, 3, 4, 7, 8];

/// How much work the figures take.
struct Budget {
    /// Image width (the scenes are square).
    width: u32,
    /// Samples per pixel of the bounce series.
    bounce_spp: u32,
    /// Samples per pixel of the Kajiya against direct + indirect comparison.
    spps: &'static [u32],
    /// Samples per pixel of the reference.
    reference_spp: u32,
    /// Samples per pixel of the emission-rule figure.
    emission_spp: u32,
}

/// About three minutes on two cores.
const FULL: Budget = Budget {
    width: 128,
    bounce_spp: 64,
    spps: &[1, 32, 1024],
    reference_spp: 2048,
    emission_spp: 128,
};

/// A second or two: for tests and the tour.
const QUICK: Budget = Budget {
    width: 32,
    bounce_spp: 4,
    spps: &[1, 4, 16],
    reference_spp: 64,
    emission_spp: 8,
};

/// Writes every figure and `table.md` into `dir`, at the quick budget if `quick`.
pub fn run(dir: &Path, quick: bool) -> Result<(), CliError> {
    let budget = if quick { &QUICK } else { &FULL };
    std::fs::create_dir_all(dir)?;
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let mut table = String::from(
        "# recursive-pt: bounces, Kajiya against direct + indirect, the emission rule\n\n",
    );
    let _ = writeln!(
        table,
        "Written by `pt figures recursive-pt{}` on {threads} threads: images {} pixels wide, \
         seed {SEED}, max depth {MAX_DEPTH} unless said otherwise. One run: seconds depend on \
         the machine and its load.\n",
        if quick { " --quick" } else { "" },
        budget.width,
    );
    table.push_str(&bounces(dir, budget)?);
    table.push_str(&comparison(dir, budget)?);
    table.push_str(&emission(dir, budget)?);
    write_atomically(&dir.join("table.md"), table.as_bytes())?;
    print!("{table}");
    println!("wrote the figures and table.md into {}", dir.display());
    Ok(())
}

/// Writes linear RGB `data` of the size of `settings` to `png`, scaled by `2^exposure`.
pub(super) fn write_png(
    png: &Path,
    settings: &RenderSettings,
    data: Vec<f32>,
    exposure: f32,
) -> Result<(), CliError> {
    RgbImage {
        width: settings.width,
        height: settings.height,
        data,
    }
    .write(png, exposure)?;
    Ok(())
}

/// The mean of linear values.
pub(super) fn mean(data: &[f32]) -> f64 {
    data.iter().map(|&v| f64::from(v)).sum::<f64>() / data.len().max(1) as f64
}

/// Stage 3's direct + indirect with the emission rule `emission` (its option value).
pub(super) fn direct_indirect(max_depth: u32, emission: &str) -> String {
    format!("--integrator direct-indirect --emission {emission} --max-depth {max_depth}")
}

fn kajiya(max_depth: u32) -> String {
    format!("--integrator kajiya --max-depth {max_depth}")
}

/// Stage 4's MIS path tracer, the references' estimator.
pub(super) fn mis(max_depth: u32) -> String {
    format!("--sampling mis --max-depth {max_depth}")
}

/// The bounce series on `cornell`: direct + indirect at every max depth of [`CUMULATIVE`]
/// with one seed, and the light of each bounce count as the difference of consecutive
/// depths.
///
/// The difference is exact, not the difference of two noisy images: the estimator at max
/// depth `k - 1` draws its random numbers in the same order as the one at `k` and stops
/// drawing where it stops the path, so both follow the same paths and the one at `k` only
/// adds the vertices of bounce `k` (`same_seed_renders_differ_by_the_last_bounce` in
/// `crates/recursive-pt` tests this). Each sample's difference is the light of its path's
/// `k`-bounce part, never negative but for f32 rounding.
fn bounces(dir: &Path, budget: &Budget) -> Result<String, CliError> {
    let (scene, settings) = scene_at_width("cornell", budget.width, budget.bounce_spp, SEED)?;
    let mut images: Vec<(u32, Vec<f32>)> = Vec::new();
    for depth in CUMULATIVE {
        let options = direct_indirect(depth, "camera-and-specular");
        let label = format!("cornell direct + indirect, max depth {depth}");
        let png = dir.join(format!("cumulative-{depth}.png"));
        let render = render_png(STAGE, &options, &scene, &settings, &label, &png)?;
        images.push((depth, render.film.to_rgb()));
    }
    let full = mean(&images[images.len() - 1].1);
    let mut s = format!(
        "## Bounce by bounce (`cornell`, direct + indirect, {} spp)\n\n\
         `cumulative-k.png`: paths of at most k bounces (max depth k); `direct-only.png` is \
         max depth 1, `with-indirect.png` max depth {MAX_DEPTH}. `bounce-k.png`: paths of \
         exactly k bounces, max depth k minus max depth k - 1 with the same seed, shown \
         brighter by the exposure below so that each is visible (its share of the light is \
         in the table).\n\n\
         | bounces | image mean | share of max depth {MAX_DEPTH} | exposure of bounce-k.png (stops) | smallest value (below 0 only by rounding) |\n\
         |---|---:|---:|---:|---:|\n",
        settings.spp
    );
    let zero = vec![0.0; images[0].1.len()];
    let mut below: (Option<u32>, &[f32]) = (None, &zero);
    for (depth, image) in &images {
        let bounce: Vec<f32> = image.iter().zip(below.1).map(|(a, b)| a - b).collect();
        let m = mean(&bounce);
        let smallest = bounce.iter().copied().fold(f32::INFINITY, f32::min);
        let first = below.0.map_or(0, |d| d + 1);
        let (name, exposure) = if first == *depth {
            let exposure = if m > 0.0 {
                (full / m).log2().max(0.0) as f32
            } else {
                0.0
            };
            let png = dir.join(format!("bounce-{depth}.png"));
            write_png(&png, &settings, bounce, exposure)?;
            (depth.to_string(), format!("{exposure:+.2}"))
        } else {
            (format!("{first} to {depth}"), "-".to_string())
        };
        let _ = writeln!(
            s,
            "| {name} | {m:.5} | {:.2}% | {exposure} | {smallest:.1e} |",
            100.0 * m / full
        );
        below = (Some(*depth), image);
    }
    for (depth, file) in [(1, "direct-only.png"), (MAX_DEPTH, "with-indirect.png")] {
        if let Some((_, image)) = images.iter().find(|(d, _)| *d == depth) {
            write_png(&dir.join(file), &settings, image.clone(), 0.0)?;
        }
    }
    s.push('\n');
    Ok(s)
}

/// Kajiya against direct + indirect on `cornell` at the budget's spps, against a reference.
fn comparison(dir: &Path, budget: &Budget) -> Result<String, CliError> {
    let (scene, settings) = scene_at_width(
        "cornell",
        budget.width,
        budget.reference_spp,
        REFERENCE_SEED,
    )?;
    let label = format!("cornell reference, mis {} spp", settings.spp);
    let png = dir.join("reference.png");
    let render = render_png(
        "iterative-pt",
        &mis(MAX_DEPTH),
        &scene,
        &settings,
        &label,
        &png,
    )?;
    let reference = Reference::from_film(&render.film);

    let mut rows: Vec<(&str, Measurement)> = Vec::new();
    for (name, file, options) in [
        ("Kajiya", "kajiya", kajiya(MAX_DEPTH)),
        (
            "direct + indirect",
            "direct-indirect",
            direct_indirect(MAX_DEPTH, "camera-and-specular"),
        ),
    ] {
        for &spp in budget.spps {
            let settings = RenderSettings {
                spp,
                seed: SEED,
                ..settings
            };
            let label = format!("cornell {name} {spp} spp");
            let png = dir.join(format!("{file}-{spp}spp.png"));
            let render = render_png(STAGE, &options, &scene, &settings, &label, &png)?;
            rows.push((name, Measurement::new(&render, spp, &reference)));
        }
    }
    let mut s = format!(
        "## Kajiya against direct + indirect (`cornell`)\n\n\
         Reference: stage 4's MIS path tracer at {} spp, seed {REFERENCE_SEED} \
         (`reference.png`); RMSE is against it less its own noise; efficiency is \
         1 / (MSE x seconds).\n\n\
         | integrator | spp | RMSE | seconds | efficiency |\n|---|---:|---:|---:|---:|\n",
        budget.reference_spp
    );
    for (name, m) in &rows {
        let _ = writeln!(
            s,
            "| {name} | {} | {:.4} | {:.2} | {:.3e} |",
            m.spp,
            m.rmse(),
            m.seconds,
            m.efficiency()
        );
    }
    s.push_str("\n| spp | RMSE Kajiya / RMSE direct + indirect | efficiency direct + indirect / Kajiya |\n|---:|---:|---:|\n");
    let (k, d) = rows.split_at(budget.spps.len());
    for (a, b) in k.iter().zip(d) {
        let _ = writeln!(
            s,
            "| {} | {:.2} | {:.1} |",
            a.1.spp,
            a.1.rmse() / b.1.rmse(),
            b.1.efficiency() / a.1.efficiency()
        );
    }
    s.push('\n');
    Ok(s)
}

/// The emission rules on `cornell-spheres`, with Kajiya (which needs no rule) as the check.
fn emission(dir: &Path, budget: &Budget) -> Result<String, CliError> {
    let name = "cornell-spheres";
    let (scene, settings) = scene_at_width(name, budget.width, budget.emission_spp, SEED)?;
    let run = |what: &str, options: String, seed: u64| -> Result<Render, CliError> {
        let settings = RenderSettings { seed, ..settings };
        let label = format!("{name} {what} {} spp", settings.spp);
        let png = dir.join(format!("{name}-{what}.png"));
        render_png(STAGE, &options, &scene, &settings, &label, &png)
    };
    let camera_only = run(
        "camera-only",
        direct_indirect(MAX_DEPTH, "camera-only"),
        SEED,
    )?;
    let specular = run(
        "camera-and-specular",
        direct_indirect(MAX_DEPTH, "camera-and-specular"),
        SEED,
    )?;
    // Another seed: an independent check.
    let kajiya = run("kajiya", kajiya(MAX_DEPTH), REFERENCE_SEED)?;

    let lost: Vec<f32> = specular
        .film
        .to_rgb()
        .iter()
        .zip(camera_only.film.to_rgb())
        .map(|(s, c)| s - c)
        .collect();
    let changed = lost
        .chunks(3)
        .filter(|p| p.iter().any(|&v| v > 1e-4))
        .count();
    let pixels = lost.len() / 3;
    let lost_mean = mean(&lost);
    write_png(&dir.join(format!("{name}-lost.png")), &settings, lost, 0.0)?;

    let (km, kse) = kajiya.film.mean_with_standard_error();
    let mut s = format!(
        "## The emission rule (`{name}`, {} spp)\n\n\
         Direct + indirect with the rule `depth == 0` (camera-only) and with camera rays and \
         specular bounces counting emission (camera-and-specular), same seed; Kajiya (no rule: \
         emission counts at every hit) with seed {REFERENCE_SEED} as the check. \
         `{name}-lost.png` is camera-and-specular minus camera-only.\n\n\
         | estimator | image mean | standard error | difference from Kajiya (standard errors) |\n\
         |---|---:|---:|---:|\n",
        settings.spp
    );
    for (what, r) in [
        ("direct + indirect, camera-only", &camera_only),
        ("direct + indirect, camera-and-specular", &specular),
    ] {
        let (m, se) = r.film.mean_with_standard_error();
        let z = (m - km) / (se * se + kse * kse).sqrt();
        let _ = writeln!(s, "| {what} | {m:.5} | {se:.5} | {z:+.1} |");
    }
    let _ = writeln!(s, "| Kajiya | {km:.5} | {kse:.5} | - |");
    let (sm, _) = specular.film.mean_with_standard_error();
    let _ = writeln!(
        s,
        "\nThe camera-only rule loses {lost_mean:.5} of the image mean ({:.1}% of the light), \
         in {changed} of {pixels} pixels ({:.1}%): the light seen in the mirror and through the \
         glass, and the caustics (light reaching a diffuse surface through the glass or off \
         the mirror).",
        100.0 * lost_mean / sm,
        100.0 * changed as f64 / pixels as f64
    );
    Ok(s)
}
