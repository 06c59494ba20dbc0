//! The film: per-pixel running mean and variance (Welford) in f64, box filter.

use crate::color::Rgb;
use crate::estimate::Estimate;
use crate::image_io::Channels;

/// The samples of one pixel: one running [`Estimate`] per channel.
#[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Zeroable)]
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

    /// The statistics of the samples of `self` and `other` together ([`Estimate::merge`]).
    pub fn merge(&self, other: &PixelStats) -> PixelStats {
        PixelStats {
            channels: [0, 1, 2].map(|c| self.channels[c].merge(&other.channels[c])),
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
    /// An empty film. Its pixels are allocated as zero bytes (an empty [`PixelStats`] is all
    /// zeros), which the allocator takes from fresh pages of the system without writing
    /// them: filling 72 bytes a pixel was 22 MB of writes at 640x480, on the main thread
    /// before any sample.
    pub fn new(width: u32, height: u32) -> Self {
        Film {
            width,
            height,
            pixels: bytemuck::zeroed_vec(width as usize * height as usize),
        }
    }

    /// The pixel means as linear RGB `f32` triples, row-major.
    pub fn to_rgb(&self) -> Vec<f32> {
        self.pixels
            .iter()
            .flat_map(|p| p.mean().map(|m| m as f32))
            .collect()
    }

    /// The variance of every pixel's mean, per channel, row-major (the film's own estimate of
    /// its squared error).
    pub fn variance_of_mean(&self) -> Vec<f64> {
        self.pixels
            .iter()
            .flat_map(|p| p.variance_of_mean())
            .collect()
    }

    /// The film as EXR channels: the mean as `R`, `G`, `B`, the variance of each mean as
    /// `variance.R`, `variance.G`, `variance.B`, and the sample count as `count`.
    pub fn to_channels(&self) -> Channels {
        let mut channels = Vec::new();
        for (c, name) in ["R", "G", "B"].iter().enumerate() {
            channels.push((
                name.to_string(),
                self.pixels.iter().map(|p| p.mean()[c] as f32).collect(),
            ));
            channels.push((
                format!("variance.{name}"),
                self.pixels
                    .iter()
                    .map(|p| p.variance_of_mean()[c] as f32)
                    .collect(),
            ));
        }
        channels.push((
            "count".to_string(),
            self.pixels.iter().map(|p| p.count() as f32).collect(),
        ));
        Channels {
            width: self.width,
            height: self.height,
            channels,
        }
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

    /// The image mean over pixels and channels with its standard error.
    ///
    /// Pixels are independent, but a pixel's three channels come from the same samples and
    /// may be correlated (in a grey scene perfectly). The film keeps no covariances, so the
    /// standard error of a pixel's channel average is bounded by the average of its channels'
    /// standard errors (exact for perfectly correlated channels, an overestimate otherwise):
    /// tests built on it are conservative, never too strict.
    pub fn mean_with_standard_error(&self) -> (f64, f64) {
        let n = self.pixels.len().max(1) as f64;
        let mean = self.mean_rgb().iter().sum::<f64>() / 3.0;
        let var: f64 = self
            .pixels
            .iter()
            .map(|p| {
                let se = p.variance_of_mean().map(f64::sqrt).iter().sum::<f64>() / 3.0;
                se * se
            })
            .sum::<f64>()
            / (n * n);
        (mean, var.sqrt())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A new film's zero bytes are empty pixels.
    #[test]
    fn a_new_film_is_empty() {
        let film = Film::new(3, 2);
        assert_eq!(film.pixels, vec![PixelStats::default(); 6]);
    }

    /// Grey samples make the three channels one variable: the image mean's standard error is
    /// then that of one channel, not smaller by sqrt(3).
    #[test]
    fn correlated_channels_do_not_shrink_the_standard_error() {
        let mut film = Film::new(2, 1);
        for (i, p) in film.pixels.iter_mut().enumerate() {
            for k in 0..100 {
                p.add(Rgb::splat(((k + i) % 2) as f32));
            }
        }
        let (mean, se) = film.mean_with_standard_error();
        assert!((mean - 0.5).abs() < 1e-12);
        let one_channel = film.pixels[0].variance_of_mean()[0];
        let expected = (2.0 * one_channel).sqrt() / 2.0;
        assert!((se - expected).abs() < 1e-12, "{se} vs {expected}");
    }
}
