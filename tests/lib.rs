//! Shared render helpers of the workspace-level tests (their statistical comparisons are in
//! `pt_testkit`).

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
