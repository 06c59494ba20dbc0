//! Renders measured against a reference: error, time and efficiency.

use crate::error::CliError;
use crate::report::{advance, progress_bar};
use crate::stages;
use pt_core::Scene;
use pt_core::camera::Camera;
use pt_core::glam::Vec2;
use pt_core::image_io::RgbImage;
use pt_core::material::Material;
use pt_core::metrics;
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

/// A high-spp reference image, with the noise it still has.
pub struct Reference {
    /// Linear RGB, row-major.
    image: Vec<f32>,
    /// Each value's variance of the mean (known from the pixel's samples): the reference's
    /// own expected squared error there.
    noise: Vec<f64>,
}

impl Reference {
    /// The reference made of `render`.
    pub fn new(render: &Render) -> Self {
        Reference {
            image: render.film.to_rgb(),
            noise: render
                .film
                .pixels
                .iter()
                .flat_map(|p| p.variance_of_mean())
                .collect(),
        }
    }

    /// The MSE of `image` against the true image over the pixels that `keep` selects (by
    /// index), estimated as its MSE against the reference less the reference's own noise:
    /// the two are independent renders, so their variances add. 0 if no pixel is kept.
    pub fn mse(&self, image: &[f32], keep: impl Fn(usize) -> bool) -> f64 {
        let (mut sum, mut n) = (0.0, 0usize);
        for (i, ((a, r), noise)) in image.iter().zip(&self.image).zip(&self.noise).enumerate() {
            if keep(i / 3) {
                let d = f64::from(*a) - f64::from(*r);
                sum += d * d - noise;
                n += 1;
            }
        }
        if n == 0 {
            0.0
        } else {
            (sum / n as f64).max(0.0)
        }
    }

    /// The share of pixels of `image` (linear RGB, row-major) with a channel more than
    /// `threshold` away from the reference.
    pub fn share_off(&self, image: &[f32], threshold: f32) -> f64 {
        let off = image
            .chunks(3)
            .zip(self.image.chunks(3))
            .filter(|(a, r)| a.iter().zip(*r).any(|(a, r)| (a - r).abs() > threshold))
            .count();
        off as f64 / (image.len() / 3).max(1) as f64
    }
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_reference_noise_is_taken_off_the_mse() {
        let reference = Reference {
            image: vec![1.0; 6],
            noise: vec![0.25; 6],
        };
        let image = [2.0, 2.0, 2.0, 1.0, 1.0, 1.0];
        assert_eq!(reference.mse(&image, |_| true), 0.25);
        assert_eq!(reference.mse(&image, |p| p == 0), 0.75);
        assert_eq!(reference.mse(&image, |p| p == 1), 0.0, "never below 0");
        assert_eq!(reference.mse(&image, |_| false), 0.0);
        assert_eq!(reference.share_off(&image, 0.5), 0.5);
        assert_eq!(reference.share_off(&image, 1.0), 0.0);
    }
}
