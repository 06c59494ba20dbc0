//! The portable seeded random number generator behind every Monte Carlo estimate.

use glam::Vec2;
use rand_core::{RngCore, SeedableRng};
use rand_pcg::Pcg32;

/// Uniform random numbers in `[0, 1)` for one (pixel, sample) pair.
///
/// The stream is a PCG32 generator whose state is a hash of `(seed, pixel, sample)`, so the
/// numbers a sample sees do not depend on which thread renders it or in which order tiles are
/// processed: images are bit-identical for any thread count.
pub struct Sampler {
    rng: Pcg32,
}

/// SplitMix64's finaliser: a bijective 64-bit mixer.
fn mix64(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

impl Sampler {
    /// The stream for sample `sample` of pixel `pixel` (a linear index) under `seed`.
    pub fn new(seed: u64, pixel: u64, sample: u64) -> Self {
        let a = mix64(seed ^ 0x9e37_79b9_7f4a_7c15);
        let b = mix64(a ^ pixel.wrapping_mul(0xd1b5_4a32_d192_ed03));
        let state = mix64(b ^ sample.wrapping_mul(0x8cb9_2ba7_2f3d_8dd7));
        Sampler {
            rng: Pcg32::seed_from_u64(state),
        }
    }

    /// A uniform number in `[0, 1)` with 24 random bits (every value exactly representable).
    #[inline]
    pub fn next_1d(&mut self) -> f32 {
        (self.rng.next_u32() >> 8) as f32 * (1.0 / 16_777_216.0)
    }

    /// A uniform point in `[0, 1)^2`.
    #[inline]
    pub fn next_2d(&mut self) -> Vec2 {
        let x = self.next_1d();
        Vec2::new(x, self.next_1d())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn streams_are_reproducible_and_distinct() {
        let a: Vec<f32> = (0..8)
            .map(|_| 0.0)
            .scan(Sampler::new(1, 2, 3), |s, _| Some(s.next_1d()))
            .collect();
        let b: Vec<f32> = (0..8)
            .map(|_| 0.0)
            .scan(Sampler::new(1, 2, 3), |s, _| Some(s.next_1d()))
            .collect();
        let c: Vec<f32> = (0..8)
            .map(|_| 0.0)
            .scan(Sampler::new(1, 2, 4), |s, _| Some(s.next_1d()))
            .collect();
        assert_eq!(a, b);
        assert_ne!(a, c);
        assert!(a.iter().all(|&x| (0.0..1.0).contains(&x)));
    }

    /// The mean of 10^6 uniforms has standard error 1/sqrt(12 * 10^6) = 2.9e-4; 5 standard
    /// errors (two-sided p ~ 6e-7) bound the test.
    #[test]
    fn uniform_mean() {
        let mut s = Sampler::new(7, 0, 0);
        let n = 1_000_000;
        let mean: f64 = (0..n).map(|_| s.next_1d() as f64).sum::<f64>() / n as f64;
        assert!((mean - 0.5).abs() < 5.0 * (1.0f64 / (12.0 * n as f64)).sqrt());
    }
}
