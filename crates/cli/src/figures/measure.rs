//! Renders measured against a reference: error, time and efficiency.

use crate::error::CliError;
use crate::report::progress_bar;
use crate::stages::{self, StageOptions};
use pt_core::Scene;
use pt_core::image_io::RgbImage;
use pt_core::metrics;
use pt_core::render::{Render, RenderSettings};
use std::path::Path;

/// Renders `scene` with `stage` and `options` (a progress bar labelled `label` on a
/// terminal) and writes the image to `png` atomically.
pub fn render_png(
    stage: &str,
    options: &StageOptions,
    scene: &Scene,
    settings: &RenderSettings,
    label: &str,
    png: &Path,
) -> Result<Render, CliError> {
    let bar = progress_bar(label);
    let progress = |done: usize, total: usize| {
        bar.set_length(total as u64);
        bar.set_position(done as u64);
    };
    let (render, _) = stages::render(stage, options, scene, settings, &progress)?;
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
    }
}
