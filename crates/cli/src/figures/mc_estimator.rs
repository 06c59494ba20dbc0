//! The figures and tables of `lectures/01-mc-estimator.md`:
//!
//! - `env-sun-<strategy>-<spp>spp.png`: every environment strategy on `env-sun` at 1, 4,
//!   ..., 1024 spp; the lecture's grid shows `uniform` against `env` (importance sampling);
//! - `many-lights-light-area-{uniform,power}.png`: light selection at equal spp;
//! - `glossy-lights-{bsdf,light-solid-angle,mis}.png`: Veach's plates at equal spp;
//! - `<scene>-reference.png`: the references, MIS at many spp with another seed;
//! - `convergence.png`: RMSE against spp per strategy on `env-sun`, log-log, with `N^-1/2`;
//! - `table.md`: RMSE, seconds and efficiency per scene and strategy, RMSE per spp on
//!   `env-sun` and per plate on `glossy-lights`.

use super::measure::{Measurement, render_png, scene_at_width};
use crate::error::CliError;
use crate::plot::{LogLogPlot, PowerLaw, Series};
use pt_core::Scene;
use pt_core::camera::Camera;
use pt_core::glam::Vec2;
use pt_core::image_io::write_atomically;
use pt_core::material::Material;
use pt_core::metrics::Reference;
use pt_core::render::{Render, RenderSettings};
use std::fmt::Write as _;
use std::path::Path;

const STAGE: &str = "mc-estimator";
/// Seed of the measured renders; the references use another, so the two are independent.
const SEED: u64 = 0;
const REFERENCE_SEED: u64 = 1;

/// How much work the figures take.
struct Budget {
    /// Image width; heights keep each scene's aspect ratio.
    width: u32,
    /// The spp of the convergence series on `env-sun`.
    spps: &'static [u32],
    /// The spp of the equal-spp comparisons.
    equal_spp: u32,
    /// The spp of the references.
    reference_spp: u32,
}

/// A few minutes on two cores.
const FULL: Budget = Budget {
    width: 128,
    spps: &[1, 4, 16, 64, 256, 1024],
    equal_spp: 64,
    reference_spp: 2048,
};

/// A second or two: for tests and the tour.
const QUICK: Budget = Budget {
    width: 48,
    spps: &[1, 4, 16],
    equal_spp: 16,
    reference_spp: 256,
};

/// One estimator in a figure.
struct Variant {
    /// Name in the table and the plot's legend.
    label: &'static str,
    /// File name part.
    file: &'static str,
    /// The estimator, as stage options.
    options: &'static str,
}

/// The estimator of the references, and the default of `pt render`.
const MIS: &str = "--strategy mis";

/// The estimators of the convergence plot on `env-sun`, in legend order.
const ENV_SUN: &[Variant] = &[
    variant("uniform", "--strategy uniform"),
    variant("cosine", "--strategy cosine"),
    variant("bsdf", "--strategy bsdf"),
    variant("env", "--strategy env"),
    variant("mis", MIS),
];

/// Light selection on `many-lights`.
const MANY_LIGHTS: &[Variant] = &[
    Variant {
        label: "light-area, uniform selection",
        file: "light-area-uniform",
        options: "--strategy light-area --light-select uniform",
    },
    Variant {
        label: "light-area, power selection",
        file: "light-area-power",
        options: "--strategy light-area --light-select power",
    },
];

/// BSDF against light sampling against MIS on `glossy-lights`.
const GLOSSY_LIGHTS: &[Variant] = &[
    variant("bsdf", "--strategy bsdf"),
    variant("light-solid-angle", "--strategy light-solid-angle"),
    variant("mis", MIS),
];

/// A variant labelled and filed by the strategy's command-line name.
const fn variant(name: &'static str, options: &'static str) -> Variant {
    Variant {
        label: name,
        file: name,
        options,
    }
}

/// One line of the table.
struct Row {
    scene: &'static str,
    label: &'static str,
    m: Measurement,
}

/// Writes every figure and `table.md` into `dir`, at the quick budget if `quick`.
pub fn run(dir: &Path, quick: bool) -> Result<(), CliError> {
    let budget = if quick { &QUICK } else { &FULL };
    std::fs::create_dir_all(dir)?;

    let series = convergence(dir, budget)?;
    let mut rows: Vec<Row> = ENV_SUN
        .iter()
        .zip(&series)
        .filter_map(|(v, s)| {
            s.last().map(|m| Row {
                scene: "env-sun",
                label: v.label,
                m: *m,
            })
        })
        .collect();
    rows.extend(equal_spp(dir, budget, "many-lights", MANY_LIGHTS)?.rows);
    let glossy = equal_spp(dir, budget, "glossy-lights", GLOSSY_LIGHTS)?;
    let plates = plate_rmse(&glossy);
    rows.extend(glossy.rows);

    let plot = convergence_plot(&series);
    plot.write_png(&dir.join("convergence.png"))?;
    let mut table = table_md(budget, quick, &rows, &series);
    table.push_str(&plates);
    write_atomically(&dir.join("table.md"), table.as_bytes())?;
    print!("{table}");
    println!(
        "wrote the figures, convergence.png and table.md into {}",
        dir.display()
    );
    Ok(())
}

/// Renders the reference of scene `name` into `<name>-reference.png`.
fn reference(dir: &Path, budget: &Budget, name: &str) -> Result<Reference, CliError> {
    let (scene, settings) =
        scene_at_width(name, budget.width, budget.reference_spp, REFERENCE_SEED)?;
    let label = format!("{name} reference, mis {} spp", settings.spp);
    let png = dir.join(format!("{name}-reference.png"));
    let render = render_png(STAGE, MIS, &scene, &settings, &label, &png)?;
    Ok(Reference::from_film(&render.film))
}

/// Renders one variant of scene `name` at `spp` into `<name>-<file><suffix>.png` and
/// measures it against `reference`.
fn measure(
    dir: &Path,
    budget: &Budget,
    name: &str,
    v: &Variant,
    spp: u32,
    suffix: &str,
    reference: &Reference,
) -> Result<(Measurement, Render), CliError> {
    let (scene, settings) = scene_at_width(name, budget.width, spp, SEED)?;
    let label = format!("{name} {} {spp} spp", v.label);
    let png = dir.join(format!("{name}-{}{suffix}.png", v.file));
    let render = render_png(STAGE, v.options, &scene, &settings, &label, &png)?;
    Ok((Measurement::new(&render, spp, reference), render))
}

/// The convergence series on `env-sun`: for each of [`ENV_SUN`], one measurement per spp
/// of the budget.
fn convergence(dir: &Path, budget: &Budget) -> Result<Vec<Vec<Measurement>>, CliError> {
    let reference = reference(dir, budget, "env-sun")?;
    ENV_SUN
        .iter()
        .map(|v| {
            budget
                .spps
                .iter()
                .map(|&spp| {
                    let suffix = format!("-{spp}spp");
                    Ok(measure(dir, budget, "env-sun", v, spp, &suffix, &reference)?.0)
                })
                .collect()
        })
        .collect()
}

/// The variants of one scene rendered at equal spp.
struct Comparison {
    scene: Scene,
    settings: RenderSettings,
    reference: Reference,
    /// One per variant.
    rows: Vec<Row>,
    /// The variants' images, in the order of `rows`.
    images: Vec<Vec<f32>>,
}

/// Renders the variants of scene `name` at the budget's equal spp.
fn equal_spp(
    dir: &Path,
    budget: &Budget,
    name: &'static str,
    variants: &[Variant],
) -> Result<Comparison, CliError> {
    let reference = reference(dir, budget, name)?;
    let (scene, settings) = scene_at_width(name, budget.width, budget.equal_spp, SEED)?;
    let (mut rows, mut images) = (Vec::new(), Vec::new());
    for v in variants {
        let (m, render) = measure(dir, budget, name, v, budget.equal_spp, "", &reference)?;
        rows.push(Row {
            scene: name,
            label: v.label,
            m,
        });
        images.push(render.film.to_rgb());
    }
    Ok(Comparison {
        scene,
        settings,
        reference,
        rows,
        images,
    })
}

/// The GGX roughness of each rough conductor in `scene` (the plates of `glossy-lights`),
/// smoothest first, with the pixels whose centre sees it.
fn plates(scene: &Scene, settings: &RenderSettings) -> Vec<(f32, Vec<bool>)> {
    let camera = Camera::new(&scene.camera, settings.width, settings.height);
    let seen: Vec<Option<u32>> = (0..settings.height)
        .flat_map(|y| (0..settings.width).map(move |x| (x, y)))
        .map(|(x, y)| {
            let centre = Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
            scene
                .intersect(&camera.ray(centre, Vec2::ZERO))
                .map(|h| h.material)
        })
        .collect();
    let mut plates: Vec<(f32, u32)> = scene
        .materials
        .iter()
        .zip(0u32..)
        .filter_map(|(m, id)| match m {
            Material::Conductor { alpha, .. } => Some((*alpha, id)),
            _ => None,
        })
        .collect();
    plates.sort_by(|a, b| a.0.total_cmp(&b.0));
    plates
        .into_iter()
        .map(|(alpha, id)| (alpha, seen.iter().map(|s| *s == Some(id)).collect()))
        .collect()
}

/// The markdown table of RMSE per plate of `glossy-lights` and per strategy.
fn plate_rmse(c: &Comparison) -> String {
    let plates = plates(&c.scene, &c.settings);
    let mut s = format!(
        "\nRMSE per plate of glossy-lights at {} spp (the pixels whose centre sees the plate; \
         GGX roughness alpha, the smoothest plate is the farthest):\n\n| strategy |",
        c.settings.spp
    );
    for (alpha, _) in &plates {
        let _ = write!(s, " alpha {alpha} |");
    }
    s.push_str("\n|---|");
    s.push_str(&"---:|".repeat(plates.len()));
    s.push('\n');
    for (row, image) in c.rows.iter().zip(&c.images) {
        let _ = write!(s, "| {} |", row.label);
        for (_, mask) in &plates {
            let mse = c.reference.mse(image, |p| mask[p]);
            let _ = write!(s, " {:.4} |", mse.sqrt());
        }
        s.push('\n');
    }
    s
}

/// RMSE against spp per strategy, with an `N^-1/2` line through the first strategy's
/// first point.
fn convergence_plot(series: &[Vec<Measurement>]) -> LogLogPlot {
    let guide = series.first().and_then(|s| s.first()).map(|m| PowerLaw {
        label: "N^-1/2".into(),
        exponent: -0.5,
        through: (f64::from(m.spp), m.rmse()),
    });
    LogLogPlot {
        title: "env-sun: RMSE against samples per pixel".into(),
        x_label: "samples per pixel N".into(),
        y_label: "RMSE".into(),
        series: ENV_SUN
            .iter()
            .zip(series)
            .map(|(v, s)| Series {
                label: v.label.into(),
                points: s.iter().map(|m| (f64::from(m.spp), m.rmse())).collect(),
            })
            .collect(),
        guide,
    }
}

/// `table.md`: the measurements per scene and strategy, then the convergence series.
fn table_md(budget: &Budget, quick: bool, rows: &[Row], series: &[Vec<Measurement>]) -> String {
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let mut s = String::from("# mc-estimator: error, time and efficiency\n\n");
    let _ = writeln!(
        s,
        "Written by `pt figures mc-estimator{}` on {threads} threads: images {} pixels wide, \
         seed {SEED}; references: mis (power selection, power heuristic) at {} spp, seed \
         {REFERENCE_SEED}. RMSE is against the reference less the reference's own noise; \
         efficiency is 1 / (MSE x seconds). One run: seconds depend on the machine and its load.\n",
        if quick { " --quick" } else { "" },
        budget.width,
        budget.reference_spp,
    );
    s.push_str("| scene | strategy | spp | RMSE | seconds | efficiency | vs best |\n");
    s.push_str("|---|---|---:|---:|---:|---:|---:|\n");
    for r in rows {
        let best = rows
            .iter()
            .filter(|o| o.scene == r.scene)
            .map(|o| o.m.efficiency())
            .fold(0.0, f64::max);
        let _ = writeln!(
            s,
            "| {} | {} | {} | {:.4} | {:.2} | {:.3e} | {:.3} |",
            r.scene,
            r.label,
            r.m.spp,
            r.m.rmse(),
            r.m.seconds,
            r.m.efficiency(),
            r.m.efficiency() / best
        );
    }
    s.push_str("\nRMSE on env-sun against samples per pixel (the numbers of `convergence.png`):\n\n| spp |");
    for v in ENV_SUN {
        let _ = write!(s, " {} |", v.label);
    }
    s.push_str("\n|---:|");
    s.push_str(&"---:|".repeat(ENV_SUN.len()));
    s.push('\n');
    for (i, spp) in budget.spps.iter().enumerate() {
        let _ = write!(s, "| {spp} |");
        for m in series.iter().filter_map(|ms| ms.get(i)) {
            let _ = write!(s, " {:.4} |", m.rmse());
        }
        s.push('\n');
    }
    s
}
