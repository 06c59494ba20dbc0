//! Renders measured against a reference: error, time and efficiency.

use crate::error::CliError;
use crate::report::{advance, progress_bar};
use crate::stages;
use pt_core::Scene;
use pt_core::camera::Camera;
use pt_core::glam::Vec2;
use pt_core::image_io::RgbImage;
use pt_core::material::Material;
use pt_core::metrics::{self, Reference};
use pt_core::render::{Render, RenderSettings};
use std::path::Path;

/// Renders `scene` with `stage` and `options` (`--name value` pairs; a progress bar
/// labelled `label` on a terminal) and writes the image to `png` atomically.
pub fn render_png(
    stage: &str,
    options: &str,
    scene: &Scene,
    settings: &RenderSettings,
    label: &str,
    png: &Path,
) -> Result<Render, CliError> {
    let bar = progress_bar(label);
    let render =
        stages::render_with(stage, options, scene, settings, &|f| advance(&bar, f))?.render;
    bar.finish_and_clear();
    RgbImage {
        width: settings.width,
        height: settings.height,
        data: render.film.to_rgb(),
    }
    .write(png, 0.0)?;
    Ok(render)
}

/// Error and cost of one render against a reference.
#[derive(Clone, Copy, Debug)]
pub struct Measurement {
    /// Samples per pixel.
    pub spp: u32,
    /// The estimated MSE against the true image ([`Reference::mse`]).
    pub mse: f64,
    /// Wall-clock seconds of the render.
    pub seconds: f64,
}

impl Measurement {
    /// Measures `render`, made with `spp` samples per pixel and a seed other than the
    /// reference's, against `reference` over the whole image.
    pub fn new(render: &Render, spp: u32, reference: &Reference) -> Self {
        Measurement {
            spp,
            mse: reference.mse(&render.film.to_rgb(), |_| true),
            seconds: render.stats.seconds,
        }
    }

    /// Root mean squared error.
    pub fn rmse(&self) -> f64 {
        self.mse.sqrt()
    }

    /// Efficiency `1 / (MSE x seconds)`: higher is better, independent of the budget for
    /// an unbiased estimator.
    pub fn efficiency(&self) -> f64 {
        metrics::efficiency(self.mse, self.seconds)
    }
}

/// The built-in scene `name` and settings for an image `width` pixels wide (the height keeps
/// the scene's aspect ratio) at `spp` samples per pixel and `seed`, on every core.
pub fn scene_at_width(
    name: &str,
    width: u32,
    spp: u32,
    seed: u64,
) -> Result<(Scene, RenderSettings), CliError> {
    let scene = crate::scenes::load(name)?;
    let d = scene.defaults;
    let height = (u64::from(d.height) * u64::from(width) / u64::from(d.width.max(1))).max(1);
    let settings = RenderSettings {
        seed,
        ..RenderSettings::new(width, u32::try_from(height).unwrap_or(u32::MAX), spp)
    };
    Ok((scene, settings))
}

/// For every pixel of the image `settings` describe, in row-major order, whether the camera
/// ray through its centre first hits a surface whose material satisfies `keep`.
pub fn pixels_seeing(
    scene: &Scene,
    settings: &RenderSettings,
    keep: impl Fn(&Material) -> bool,
) -> Vec<bool> {
    let camera = Camera::new(&scene.camera, settings.width, settings.height);
    (0..settings.height)
        .flat_map(|y| (0..settings.width).map(move |x| (x, y)))
        .map(|(x, y)| {
            let centre = Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
            scene
                .intersect(&camera.ray(centre, Vec2::ZERO))
                .is_some_and(|hit| keep(scene.material(&hit)))
        })
        .collect()
}
