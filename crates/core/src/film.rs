//! The film: per-pixel running mean and variance (Welford) in f64, box filter.

use crate::color::Rgb;

/// Running statistics of the samples of one pixel.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PixelStats {
    /// Number of samples.
    pub n: u32,
    /// Mean per channel.
    pub mean: [f64; 3],
    /// Sum of squared deviations from the mean per channel (Welford's `M2`).
    pub m2: [f64; 3],
}

impl PixelStats {
    /// Adds one sample (Welford's update, stable for any number of samples).
    #[inline]
    pub fn add(&mut self, v: Rgb) {
        self.n += 1;
        let n = self.n as f64;
        for (c, x) in v.to_array().into_iter().enumerate() {
            let x = x as f64;
            let delta = x - self.mean[c];
            self.mean[c] += delta / n;
            self.m2[c] += delta * (x - self.mean[c]);
        }
    }

    /// Unbiased sample variance of one sample, per channel (0 with fewer than 2 samples).
    pub fn sample_variance(&self) -> [f64; 3] {
        if self.n < 2 {
            return [0.0; 3];
        }
        self.m2.map(|m| m / (self.n as f64 - 1.0))
    }

    /// Variance of the pixel mean (`sample variance / n`), per channel.
    pub fn variance_of_mean(&self) -> [f64; 3] {
        let n = self.n.max(1) as f64;
        self.sample_variance().map(|v| v / n)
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
            .flat_map(|p| p.mean.map(|m| m as f32))
            .collect()
    }

    /// The mean over all pixels, per channel.
    pub fn mean_rgb(&self) -> [f64; 3] {
        let mut s = [0.0; 3];
        for p in &self.pixels {
            for (sum, m) in s.iter_mut().zip(p.mean) {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn welford_matches_two_pass() {
        let xs = [1.0f32, 2.0, 4.0, 8.0, 16.0];
        let mut p = PixelStats::default();
        for x in xs {
            p.add(Rgb::splat(x));
        }
        let mean = xs.iter().map(|&x| x as f64).sum::<f64>() / 5.0;
        let var = xs.iter().map(|&x| (x as f64 - mean).powi(2)).sum::<f64>() / 4.0;
        assert!((p.mean[0] - mean).abs() < 1e-12);
        assert!((p.sample_variance()[1] - var).abs() < 1e-9);
    }
}
