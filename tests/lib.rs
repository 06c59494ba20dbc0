//! Shared helpers of the workspace-level tests.

use pt_core::Integrator;
use pt_core::image_io::{Format, RgbImage};
use pt_core::params::split_flags;
use pt_core::render::{Render, RenderSettings, render};
use pt_core::scene::Scene;
use pt_core::technique::{StageError, Technique};
use std::path::Path;

/// Renders `scene` with the per-sample `integrator` at `width` x `height` with `spp`
/// samples, seed 0, on `threads` threads.
pub fn render_with<I: Integrator + ?Sized>(
    scene: &Scene,
    integrator: &I,
    width: u32,
    height: u32,
    spp: u32,
    threads: usize,
) -> Render {
    let settings = RenderSettings {
        threads,
        ..RenderSettings::new(width, height, spp)
    };
    render(scene, integrator, &settings, &|_| {})
}

/// The technique of stage `stage` (a name `pt stages` lists) with `options`
/// (`--name value` pairs) for `scene`.
///
/// # Panics
/// If the stage does not exist or the options are malformed; a stage that refuses the
/// scene returns its [`StageError`].
pub fn technique(
    stage: &str,
    options: &str,
    scene: &Scene,
) -> Result<Box<dyn Technique>, StageError> {
    let entry = pt_cli::stages::find(stage).unwrap_or_else(|e| panic!("{e}"));
    let given = split_flags(options).unwrap_or_else(|e| panic!("{stage} {options}: {e}"));
    entry.stage.technique(&given, scene).map(|(t, _)| t)
}

/// Renders `scene` with stage `stage` and `options` with `settings`.
///
/// # Panics
/// If the stage does not exist, the options are malformed or the stage refuses the scene.
pub fn render_stage(
    stage: &str,
    options: &str,
    scene: &Scene,
    settings: &RenderSettings,
) -> Render {
    let mut t = technique(stage, options, scene)
        .unwrap_or_else(|e| panic!("{stage} {options} on {}: {e}", scene.name));
    t.render(scene, settings, &|_| {})
}

/// PNG bytes of a render (sRGB, exposure 0), for binary snapshots.
pub fn png_bytes(r: &Render) -> Vec<u8> {
    RgbImage {
        width: r.film.width,
        height: r.film.height,
        data: r.film.to_rgb(),
    }
    .encode(Format::Png, 0.0, Path::new("snapshot.png"))
    .expect("PNG encoding of a finite image succeeds")
}

/// Statistical agreement of two renders with the same expected image.
#[derive(Clone, Copy, Debug)]
pub struct Agreement {
    /// Fraction of pixel channels whose two-sided Z-test accepts at alpha = 0.01.
    pub accepted: f64,
    /// Difference of the image means in combined standard errors.
    pub mean_z: f64,
}

/// Compares two films pixel by pixel (Z-test on the means with both variances, alpha = 0.01
/// two-sided, critical value 2.576) and as a whole (image means).
pub fn agreement(a: &pt_core::film::Film, b: &pt_core::film::Film) -> Agreement {
    agreement_at(a, b, 2.576)
}

/// [`agreement`] with a given critical value of the per-channel two-sided Z-test.
pub fn agreement_at(
    a: &pt_core::film::Film,
    b: &pt_core::film::Film,
    critical_z: f64,
) -> Agreement {
    let mut accepted = 0usize;
    let mut total = 0usize;
    for (pa, pb) in a.pixels.iter().zip(&b.pixels) {
        for c in 0..3 {
            let (ea, eb) = (pa.channels[c], pb.channels[c]);
            let se = (ea.variance_of_mean() + eb.variance_of_mean()).sqrt();
            let d = (ea.mean - eb.mean).abs();
            total += 1;
            if d <= critical_z * se || d < 1e-9 {
                accepted += 1;
            }
        }
    }
    let (ma, sa) = a.mean_with_standard_error();
    let (mb, sb) = b.mean_with_standard_error();
    Agreement {
        accepted: accepted as f64 / total as f64,
        mean_z: (ma - mb).abs() / (sa * sa + sb * sb).sqrt(),
    }
}
