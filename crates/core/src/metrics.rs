//! Error of an image against a reference: the numbers every run-time-versus-error claim uses.

use crate::film::Film;

/// Offset in the relative MSE denominator that keeps dark reference pixels from dominating
/// (as tev does): `relMSE = mean((I - R)^2 / (R^2 + 0.01))`.
pub const RELMSE_EPSILON: f64 = 0.01;

/// Error of an image `a` against a reference `b`, over all pixels and channels.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct ErrorMetrics {
    /// Mean squared error `mean((a - b)^2)`.
    pub mse: f64,
    /// Root mean squared error.
    pub rmse: f64,
    /// Relative MSE `mean((a - b)^2 / (b^2 + 0.01))`.
    pub relmse: f64,
    /// Mean absolute error `mean(|a - b|)`.
    pub mae: f64,
    /// Mean of `a`.
    pub mean_a: f64,
    /// Mean of `b`.
    pub mean_b: f64,
}

/// Compares two images given as equally long slices of linear values.
///
/// # Panics
/// If the slices differ in length or are empty.
pub fn compare(a: &[f32], b: &[f32]) -> ErrorMetrics {
    assert!(
        !a.is_empty() && a.len() == b.len(),
        "images must have the same size"
    );
    let (mut se, mut rel, mut ae, mut sa, mut sb) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for (&x, &r) in a.iter().zip(b) {
        let (x, r) = (x as f64, r as f64);
        let d = x - r;
        se += d * d;
        rel += d * d / (r * r + RELMSE_EPSILON);
        ae += d.abs();
        sa += x;
        sb += r;
    }
    let n = a.len() as f64;
    ErrorMetrics {
        mse: se / n,
        rmse: (se / n).sqrt(),
        relmse: rel / n,
        mae: ae / n,
        mean_a: sa / n,
        mean_b: sb / n,
    }
}

/// A reference image with its own noise: the variance of each value's mean, which a
/// high-spp render knows from its samples (0 where it is exact or unknown).
#[derive(Clone, Debug, PartialEq)]
pub struct Reference {
    /// Linear values, row-major, three per pixel.
    pub image: Vec<f32>,
    /// The variance of each value of `image`: its own expected squared error.
    pub noise: Vec<f64>,
}

impl Reference {
    /// A reference taken as exact.
    pub fn exact(image: Vec<f32>) -> Self {
        let noise = vec![0.0; image.len()];
        Reference { image, noise }
    }

    /// The reference a rendered film makes: its means, with the variance of each.
    pub fn from_film(film: &Film) -> Self {
        Reference {
            image: film.to_rgb(),
            noise: film.variance_of_mean(),
        }
    }

    /// The MSE and relMSE of `image` against the true image over the pixels that `keep`
    /// selects (by index), estimated as the errors against the reference less the
    /// reference's own noise (the two are independent renders, so their variances add):
    /// `mean((a - r)^2 - v)` and `mean(((a - r)^2 - v) / (r^2 + 0.01))`, never below 0. Both 0
    /// if no pixel is kept.
    ///
    /// # Panics
    /// If `image` and the reference differ in length.
    pub fn errors(&self, image: &[f32], keep: impl Fn(usize) -> bool) -> (f64, f64) {
        assert_eq!(
            image.len(),
            self.image.len(),
            "images must have the same size"
        );
        let (mut se, mut rel, mut n) = (0.0, 0.0, 0usize);
        for (i, ((a, r), noise)) in image.iter().zip(&self.image).zip(&self.noise).enumerate() {
            if keep(i / 3) {
                let (a, r) = (f64::from(*a), f64::from(*r));
                let d = (a - r) * (a - r) - noise;
                se += d;
                rel += d / (r * r + RELMSE_EPSILON);
                n += 1;
            }
        }
        if n == 0 {
            (0.0, 0.0)
        } else {
            ((se / n as f64).max(0.0), (rel / n as f64).max(0.0))
        }
    }

    /// The mean of the reference's own noise (its expected MSE against the true image).
    pub fn mean_noise(&self) -> f64 {
        self.noise.iter().sum::<f64>() / self.noise.len().max(1) as f64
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

    /// The MSE of [`Reference::errors`].
    pub fn mse(&self, image: &[f32], keep: impl Fn(usize) -> bool) -> f64 {
        self.errors(image, keep).0
    }
}

/// Efficiency of an estimator: `1 / (MSE x seconds)`.
pub fn efficiency(mse: f64, seconds: f64) -> f64 {
    1.0 / (mse * seconds)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_values() {
        let m = compare(&[1.0, 3.0], &[1.0, 1.0]);
        assert_eq!(m.mse, 2.0);
        assert_eq!(m.mae, 1.0);
        assert_eq!(m.mean_a, 2.0);
        assert_eq!(m.mean_b, 1.0);
        assert!((m.relmse - 2.0 / 1.01).abs() < 1e-12);
    }

    #[test]
    fn the_reference_noise_is_taken_off_the_errors() {
        let reference = Reference {
            image: vec![1.0; 6],
            noise: vec![0.25; 6],
        };
        let image = [2.0, 2.0, 2.0, 1.0, 1.0, 1.0];
        assert_eq!(reference.mse(&image, |_| true), 0.25);
        assert_eq!(reference.mse(&image, |p| p == 0), 0.75);
        assert_eq!(reference.mse(&image, |p| p == 1), 0.0, "never below 0");
        assert_eq!(reference.mse(&image, |_| false), 0.0);
        let (_, relmse) = reference.errors(&image, |p| p == 0);
        assert!((relmse - 0.75 / 1.01).abs() < 1e-12);
        assert_eq!(reference.share_off(&image, 0.5), 0.5);
        assert_eq!(reference.share_off(&image, 1.0), 0.0);
    }
}
