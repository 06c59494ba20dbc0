//! The figures and tables of `lectures/06-path-guiding.md`: the lecture's comparison of a
//! baseline with guided path tracing at equal time, how the guide learns, and what it
//! learned.
//!
//! For each of [`SCENES`] (`two-rooms`, `cornell-ceiling`, `cornell`):
//!
//! - `<scene>-<variant>.png`: the image of each of [`VARIANTS`] at equal time (training
//!   included), and `<scene>-relmse.png`, relMSE against seconds, log-log;
//! - `<scene>-iterations.png`: relMSE times spp (the variance per sample, which better
//!   guiding lowers) of each training iteration's own image, against its samples per pixel;
//! - `<scene>-leaves.png`: the camera's view coloured by the spatial leaf each first hit
//!   lies in, with the points whose directional distributions are drawn marked;
//! - `<scene>-dtree-<i>.png`: the learned directional distribution at those points, the
//!   quadtree drawn over the `(cos(theta), phi)` square (`cos(theta)` from -1 on the left to
//!   1 on the right, `phi` from 0 at the top), brightness the log of the density;
//! - `table.md`: the equal-time tables (spp, seconds, relMSE, efficiency, and the guide's
//!   node count, memory and training share) and the per-iteration tables.
//!
//! The references of the hard scenes are rendered by path guiding itself (many samples,
//! another seed), those of `cornell` by stage 5: light sampling there finds nothing to
//! speak of, and stage 5 would need hours for a reference whose noise does not swamp the
//! errors. Guiding's unbiasedness is what the stage's tests check (against stage 5).

use crate::bench::{self, Budget, Measured, Plan};
use crate::error::{CliError, usage};
use crate::figures::measure::scene_at_width;
use crate::plot::{LogLogPlot, Series};
use crate::reference::{self, REFERENCE_SEED};
use path_guiding::{PathGuiding, SdTree};
use pt_core::Scene;
use pt_core::camera::Camera;
use pt_core::glam::{Vec2, Vec3};
use pt_core::image_io::{RgbImage, write_atomically};
use pt_core::metrics::Reference;
use pt_core::params::split_flags;
use pt_core::render::{Clock, RenderSettings};
use std::fmt::Write as _;
use std::path::Path;

/// The variants compared, in table order: `pt bench` variants and how the lecture names them.
pub const VARIANTS: [(&str, &str); 3] = [
    (
        "russian-roulette",
        "baseline: stage 5 (MIS, throughput roulette)",
    ),
    (
        "path-guiding",
        "practical path guiding (alpha = 0.75, no filter; roulette by the learned radiance)",
    ),
    (
        "path-guiding --bsdf-fraction learn --spatial-filter stochastic",
        "with a learned alpha per leaf and the stochastic spatial filter",
    ),
];

/// The scenes, with the width of their images.
pub const SCENES: [(&str, u32); 3] = [
    ("two-rooms", 128),
    ("cornell-ceiling", 128),
    ("cornell", 128),
];

/// The image points (fractions of width and height) whose learned distributions are drawn.
const POINTS: [(f32, f32); 3] = [(0.3, 0.85), (0.5, 0.5), (0.8, 0.3)];

/// How much work the figures take.
struct Effort {
    /// Seconds per variant and scene.
    seconds: f64,
    /// Samples per pixel of each scene's reference.
    reference_spp: u32,
    /// Samples per pixel of the training-curve render.
    iterations_spp: u32,
    /// Image width divisor against [`SCENES`] (1: full size).
    shrink: u32,
}

/// About fifteen minutes on two cores (the references are cached after the first run).
const FULL: Effort = Effort {
    seconds: 10.0,
    reference_spp: 16384,
    iterations_spp: 2044,
    shrink: 1,
};

/// A few seconds: for tests and the tour.
const QUICK: Effort = Effort {
    seconds: 0.1,
    reference_spp: 16,
    iterations_spp: 60,
    shrink: 8,
};

/// Writes every figure and `table.md` into `dir`, at the quick budget if `quick`.
pub fn run(dir: &Path, quick: bool) -> Result<(), CliError> {
    let b = if quick { &QUICK } else { &FULL };
    std::fs::create_dir_all(dir)?;
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let mut table = String::from("# path-guiding: guided against unguided at equal time\n\n");
    let _ = writeln!(
        table,
        "Written by `pt figures path-guiding{}` on {threads} threads: every variant for {} s \
         per scene (training included), seed 0, against a reference of {} spp (seed {}) whose \
         own noise is taken off the errors: by path guiding on the hard scenes, by stage 5 on \
         `cornell`. Seconds are CPU seconds per worker thread (`--clock cpu`); one run, so \
         they vary by a few percent.\n",
        if quick { " --quick" } else { "" },
        b.seconds,
        b.reference_spp,
        REFERENCE_SEED,
    );
    for (name, width) in SCENES {
        table.push_str(&scene_figures(dir, b, name, width / b.shrink)?);
    }
    write_atomically(&dir.join("table.md"), table.as_bytes())?;
    print!("{table}");
    println!("wrote the figures and table.md into {}", dir.display());
    Ok(())
}

/// The reference of `scene` at `settings`' size: by path guiding for the hard scenes, by
/// stage 5 for the others; with a description.
fn reference_of(
    scene: &Scene,
    settings: &RenderSettings,
    spp: u32,
) -> Result<(Reference, String), CliError> {
    let stage = if scene.name == "cornell" {
        "russian-roulette"
    } else {
        "path-guiding"
    };
    let settings = RenderSettings {
        seed: REFERENCE_SEED,
        threads: 0,
        ..RenderSettings::new(settings.width, settings.height, spp)
    };
    let cached = reference::cached(scene, &settings, stage, &[])?;
    Ok((
        cached.reference,
        format!("{stage}, {spp} spp ({})", cached.path.display()),
    ))
}

/// Every figure of one scene; returns its section of the table.
fn scene_figures(dir: &Path, b: &Effort, name: &str, width: u32) -> Result<String, CliError> {
    let (scene, settings) = scene_at_width(name, width, 1, 0)?;
    let (reference, against) = reference_of(&scene, &settings, b.reference_spp)?;
    let texts: Vec<String> = VARIANTS.iter().map(|(v, _)| v.to_string()).collect();
    let variants = bench::parse_variants(&texts, &scene)?;
    let plan = Plan {
        budget: Budget::Time(b.seconds),
        width: settings.width,
        height: settings.height,
        seed: 0,
        repeat: 1,
        threads: 0,
        points: true,
        clock: Clock::Cpu,
    };
    let Measured {
        rows,
        mut series,
        images,
    } = bench::measure_variants(&scene, &variants, &reference, &plan)?;
    for (k, data) in images.into_iter().enumerate() {
        RgbImage {
            width: settings.width,
            height: settings.height,
            data,
        }
        .write(&dir.join(format!("{name}-{}.png", variant_file(k))), 0.0)?;
    }
    for (s, (v, _)) in series.iter_mut().zip(VARIANTS) {
        s.label = v.to_string();
    }
    LogLogPlot {
        title: format!("{name}: relMSE against seconds (training included)"),
        x_label: "seconds".into(),
        y_label: "relMSE".into(),
        series,
        guide: None,
    }
    .write_png(&dir.join(format!("{name}-relmse.png")))?;
    let mut s = format!(
        "## `{name}` ({}x{}), against {against}\n\n",
        settings.width, settings.height
    );
    for (k, (v, what)) in VARIANTS.iter().enumerate() {
        let _ = writeln!(s, "- `{v}` (`{name}-{}.png`): {what}", variant_file(k));
    }
    s.push('\n');
    s.push_str(&bench::table_md(&rows));
    s.push('\n');
    s.push_str(&iterations(dir, b, &scene, &settings, &reference)?);
    Ok(s)
}

/// The file name part of variant `k`.
fn variant_file(k: usize) -> &'static str {
    ["baseline", "guided", "guided-learned"][k]
}

/// One guided render by sample budget, measuring every iteration's own image; draws the
/// training curve, the leaves and the learned distributions. Returns its table.
fn iterations(
    dir: &Path,
    b: &Effort,
    scene: &Scene,
    settings: &RenderSettings,
    reference: &Reference,
) -> Result<String, CliError> {
    let name = &scene.name;
    let entry = crate::stages::find("path-guiding")?;
    // Each iteration's own image, not the weighted combination of the default.
    let given = split_flags("--iterations last").map_err(usage)?;
    let (_, params) = entry
        .stage
        .technique(&given, scene)
        .map_err(|e| usage(e.to_string()))?;
    let guiding: PathGuiding =
        path_guiding::path_guiding(&params, scene).map_err(|e| usage(e.to_string()))?;
    let settings = RenderSettings {
        spp: b.iterations_spp,
        ..*settings
    };
    let mut rows = Vec::new();
    let mut last_tree: Option<SdTree> = None;
    guiding.render_iterations(scene, &settings, &|_| {}, |it| {
        let (_, relmse) = reference.errors(&it.film.to_rgb(), |_| true);
        rows.push((
            it.index,
            it.spp,
            it.seconds,
            relmse,
            it.tree.leaves().len(),
            it.tree.node_count(),
        ));
        if it.last {
            last_tree = Some(it.tree.clone());
        }
    });
    let points: Vec<(f64, f64)> = rows
        .iter()
        .map(|&(_, spp, _, relmse, _, _)| (f64::from(spp), relmse * f64::from(spp)))
        .collect();
    LogLogPlot {
        title: format!("{name}: variance per sample of each iteration's image"),
        x_label: "samples per pixel of the iteration (iteration k: 4 x 2^k)".into(),
        y_label: "relMSE x spp".into(),
        series: vec![Series {
            label: "path-guiding".into(),
            points,
        }],
        guide: None,
    }
    .write_png(&dir.join(format!("{name}-iterations.png")))?;
    let mut s = format!(
        "### `{name}`: each iteration's own image (`path-guiding`, {} spp in all)\n\n\
         | iteration | spp | seconds at its end | relMSE | relMSE x spp | spatial leaves | nodes it sampled from and recorded into |\n\
         |---:|---:|---:|---:|---:|---:|---:|\n",
        settings.spp
    );
    for (k, spp, seconds, relmse, leaves, nodes) in &rows {
        let _ = writeln!(
            s,
            "| {k} | {spp} | {seconds:.3} | {relmse:.4e} | {:.4e} | {leaves} | {nodes} |",
            relmse * f64::from(*spp)
        );
    }
    s.push('\n');
    if let Some(tree) = last_tree {
        pictures(dir, scene, &settings, &tree)?;
    }
    Ok(s)
}

/// A colour for spatial leaf `k`: a hash of it, bright enough to see.
fn leaf_colour(k: usize) -> [f32; 3] {
    let h = (k as u32).wrapping_mul(0x9e37_79b9) ^ 0x5bd1_e995;
    let c = |shift: u32| 0.15 + 0.85 * ((h >> shift) & 0xff) as f32 / 255.0;
    [c(0), c(8), c(16)]
}

/// The leaves picture and the directional distributions at [`POINTS`].
fn pictures(
    dir: &Path,
    scene: &Scene,
    settings: &RenderSettings,
    tree: &SdTree,
) -> Result<(), CliError> {
    let (w, h) = (settings.width, settings.height);
    let camera = Camera::new(&scene.camera, w, h);
    // The first hit of the camera ray through (x, y), and the leaf it falls in.
    let first_hit = |x: f32, y: f32| {
        let ray = camera.ray(Vec2::new(x, y), Vec2::ZERO);
        scene.intersect(&ray).map(|hit| {
            let class = tree.class_of(hit.ng, -ray.d);
            (hit, tree.leaf_at(hit.p, class))
        })
    };
    let mut leaves = vec![0.0f32; 3 * (w * h) as usize];
    for y in 0..h {
        for x in 0..w {
            if let Some((hit, leaf)) = first_hit(x as f32 + 0.5, y as f32 + 0.5) {
                let shade = 0.4 + 0.6 * hit.ns.dot(Vec3::new(0.3, 0.8, 0.5).normalize()).abs();
                let c = leaf_colour(leaf);
                let i = 3 * (y * w + x) as usize;
                for ch in 0..3 {
                    // PNG output is sRGB: linear values.
                    leaves[i + ch] = (c[ch] * shade).powf(2.2);
                }
            }
        }
    }
    for (k, &(fx, fy)) in POINTS.iter().enumerate() {
        let (px, py) = ((fx * w as f32) as u32, (fy * h as f32) as u32);
        // A cross at the point on the leaves picture.
        for d in -3i32..=3 {
            for (x, y) in [(px as i32 + d, py as i32), (px as i32, py as i32 + d)] {
                if (0..w as i32).contains(&x) && (0..h as i32).contains(&y) {
                    let i = 3 * (y as u32 * w + x as u32) as usize;
                    leaves[i..i + 3].copy_from_slice(&[1.0, 0.0, 0.0]);
                }
            }
        }
        let Some((_, leaf)) = first_hit(px as f32 + 0.5, py as f32 + 0.5) else {
            continue;
        };
        let q = &tree.leaves()[leaf].sampling;
        dtree_picture(q).write(&dir.join(format!("{}-dtree-{k}.png", scene.name)), 0.0)?;
    }
    RgbImage {
        width: w,
        height: h,
        data: leaves,
    }
    .write(&dir.join(format!("{}-leaves.png", scene.name)), 0.0)?;
    Ok(())
}

/// A quadtree drawn over its square, 256 x 256: `u = (cos(theta) + 1) / 2` to the right,
/// `v = phi / 2 pi` down; brightness `log(density)` over ten e-folds below the largest
/// density; cell edges of cells at least 4 pixels wide in grey.
fn dtree_picture(q: &path_guiding::QuadTree) -> RgbImage {
    const N: u32 = 256;
    let mut data = vec![0.0f32; (3 * N * N) as usize];
    let cells = q.leaf_cells();
    let top = cells.iter().map(|c| c.2).fold(0.0f32, f32::max);
    for (origin, side, density) in cells {
        let t = if density > 0.0 && top > 0.0 {
            ((density / top).ln() / 10.0 + 1.0).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let (x0, y0) = ((origin.x * N as f32) as u32, (origin.y * N as f32) as u32);
        let n = ((side * N as f32) as u32).max(1);
        for y in y0..(y0 + n).min(N) {
            for x in x0..(x0 + n).min(N) {
                let edge = n >= 4 && (x == x0 || y == y0);
                // A warm ramp: black, red, yellow, white.
                let c = if edge {
                    [0.05, 0.05, 0.05]
                } else {
                    [
                        (3.0 * t).min(1.0),
                        (3.0 * t - 1.0).clamp(0.0, 1.0),
                        (3.0 * t - 2.0).clamp(0.0, 1.0),
                    ]
                };
                let i = (3 * (y * N + x)) as usize;
                for ch in 0..3 {
                    data[i + ch] = f32::powf(c[ch], 2.2);
                }
            }
        }
    }
    RgbImage {
        width: N,
        height: N,
        data,
    }
}
