//! The film: per-pixel running mean and variance (Welford) in f64, box filter.

use crate::color::Rgb;
use crate::estimate::Estimate;

/// The samples of one pixel: one running [`Estimate`] per channel.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PixelStats {
    /// Red, green and blue.
    pub channels: [Estimate; 3],
}

impl PixelStats {
    /// Adds one sample.
    #[inline]
    pub fn add(&mut self, v: Rgb) {
        for (e, x) in self.channels.iter_mut().zip(v.to_array()) {
            e.add(x as f64);
        }
    }

    /// Number of samples.
    pub fn count(&self) -> u64 {
        self.channels[0].count
    }

    /// Mean per channel.
    pub fn mean(&self) -> [f64; 3] {
        self.channels.map(|e| e.mean)
    }

    /// Variance of the pixel mean per channel.
    pub fn variance_of_mean(&self) -> [f64; 3] {
        self.channels.map(|e| e.variance_of_mean())
    }
}

/// An image being rendered: one [`PixelStats`] per pixel, row-major, `y` down.
#[derive(Clone, Debug, PartialEq)]
pub struct Film {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Pixel statistics, row-major.
    pub pixels: Vec<PixelStats>,
}

impl Film {
    /// An empty film.
    pub fn new(width: u32, height: u32) -> Self {
        Film {
            width,
            height,
            pixels: vec![PixelStats::default(); width as usize * height as usize],
        }
    }

    /// The pixel means as linear RGB `f32` triples, row-major.
    pub fn to_rgb(&self) -> Vec<f32> {
        self.pixels
            .iter()
            .flat_map(|p| p.mean().map(|m| m as f32))
            .collect()
    }

    /// The mean over all pixels, per channel.
    pub fn mean_rgb(&self) -> [f64; 3] {
        let mut s = [0.0; 3];
        for p in &self.pixels {
            for (sum, m) in s.iter_mut().zip(p.mean()) {
                *sum += m;
            }
        }
        s.map(|v| v / self.pixels.len().max(1) as f64)
    }

    /// The image mean over pixels and channels with its standard error, from the per-pixel
    /// variances (pixels are independent).
    pub fn mean_with_standard_error(&self) -> (f64, f64) {
        let n = (self.pixels.len() * 3).max(1) as f64;
        let mean = self.mean_rgb().iter().sum::<f64>() / 3.0;
        let var: f64 = self
            .pixels
            .iter()
            .map(|p| p.variance_of_mean().iter().sum::<f64>())
            .sum::<f64>()
            / (n * n);
        (mean, var.sqrt())
    }
}
