//! Pixel reconstruction filters, applied by filter importance sampling: the film position of
//! each camera sample is drawn from the filter around its pixel's centre, and the sample lands
//! in that pixel with weight 1 (as pbrt-v4 does). A pixel's mean then estimates
//! `integral f(p - c) L(p) dp / integral f` for its centre `c`, and the per-pixel Welford
//! statistics stay those of independent, equally weighted samples.
//!
//! Built-in and TOML scenes use the [`Filter::Box`] filter (each sample inside its pixel);
//! Mitsuba scenes choose theirs (Mitsuba's default is its windowed gaussian).

use crate::sampler::Sampler;
use glam::Vec2;

/// A separable reconstruction filter `f(x) f(y)`, in pixels from the pixel's centre.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Filter {
    /// `f = 1` on `[-1/2, 1/2]`: every sample inside its pixel (uniformly).
    Box,
    /// Mitsuba's `tent`: `f(x) = max(0, 1 - |x| / radius)`.
    Tent {
        /// Half-width of the support, in pixels.
        radius: f32,
    },
    /// Mitsuba's windowed `gaussian`: `f(x) = max(0, g(x) - g(r))` with
    /// `g(x) = exp(-x^2 / (2 stddev^2))` and radius `r = 4 stddev`.
    Gaussian {
        /// Standard deviation, in pixels (Mitsuba's default is 0.5).
        stddev: f32,
    },
}

impl Filter {
    /// Mitsuba's default reconstruction filter: the gaussian of standard deviation 0.5.
    pub const MITSUBA_DEFAULT: Filter = Filter::Gaussian { stddev: 0.5 };

    /// Half-width of the filter's support, in pixels.
    pub fn radius(&self) -> f32 {
        match *self {
            Filter::Box => 0.5,
            Filter::Tent { radius } => radius,
            Filter::Gaussian { stddev } => 4.0 * stddev,
        }
    }

    /// The film position of a sample relative to its pixel's top-left corner, drawn from the
    /// filter around the pixel's centre with numbers from `sampler`. The box filter takes one
    /// `next_2d` and returns it, so box-filtered images keep the film positions they always
    /// had; the tent inverts its cumulative distribution; the gaussian draws a 2D normal
    /// (Box-Muller) and keeps it with probability `f(x) f(y) / (g(x) g(y))`, which removes
    /// the window's floor exactly (about 1.001 proposals per sample).
    #[inline]
    pub fn sample(&self, sampler: &mut Sampler) -> Vec2 {
        match *self {
            Filter::Box => sampler.next_2d(),
            Filter::Tent { radius } => {
                let u = sampler.next_2d();
                Vec2::splat(0.5) + Vec2::new(tent(u.x, radius), tent(u.y, radius))
            }
            Filter::Gaussian { stddev } => Vec2::splat(0.5) + gaussian(stddev, sampler),
        }
    }

    /// Density of [`Filter::sample`]'s offset `d` from the pixel's centre:
    /// `f(d.x) f(d.y) / (integral f)^2`.
    pub fn pdf(&self, d: Vec2) -> f32 {
        let mass = self.half_mass() * 2.0;
        (self.eval(f64::from(d.x)) * self.eval(f64::from(d.y)) / (mass * mass)) as f32
    }

    /// The one-dimensional filter `f(x)`.
    fn eval(&self, x: f64) -> f64 {
        let (x, r) = (x.abs(), f64::from(self.radius()));
        if x > r {
            return 0.0;
        }
        match *self {
            Filter::Box => 1.0,
            Filter::Tent { .. } => 1.0 - x / r,
            Filter::Gaussian { stddev } => {
                let g = |t: f64| (-t * t / (2.0 * f64::from(stddev).powi(2))).exp();
                (g(x) - g(r)).max(0.0)
            }
        }
    }

    /// `integral_0^radius f(x) dx`.
    fn half_mass(&self) -> f64 {
        let r = f64::from(self.radius());
        match *self {
            Filter::Box => r,
            Filter::Tent { .. } => r / 2.0,
            Filter::Gaussian { stddev } => {
                let s = f64::from(stddev);
                let floor = (-r * r / (2.0 * s * s)).exp();
                s * (std::f64::consts::PI / 2.0).sqrt()
                    * libm::erf(r / (s * std::f64::consts::SQRT_2))
                    - floor * r
            }
        }
    }
}

/// The tent's offset for the uniform number `u`: its cumulative distribution inverted,
/// `x = r (1 - sqrt(1 - |2u - 1|))` on the side the sign of `2u - 1` chooses.
fn tent(u: f32, radius: f32) -> f32 {
    let v = 2.0 * u - 1.0;
    (radius * (1.0 - (1.0 - v.abs()).max(0.0).sqrt())).copysign(v)
}

/// Most proposals [`gaussian`] makes (each is kept with probability above 0.99 for
/// Mitsuba's filter, so the bound is never reached in practice).
const MAX_PROPOSALS: usize = 64;

/// An offset from the windowed gaussian of standard deviation `stddev`: a 2D normal
/// proposal `(x, y)`, kept if inside `[-r, r]^2` and with probability
/// `(1 - g(r) / g(x)) (1 - g(r) / g(y))`.
fn gaussian(stddev: f32, sampler: &mut Sampler) -> Vec2 {
    let r = 4.0 * stddev;
    // g(r) / g(x) = exp((x^2 - r^2) / (2 stddev^2)).
    let inv_two_var = 1.0 / (2.0 * stddev * stddev);
    for _ in 0..MAX_PROPOSALS {
        let u = sampler.next_2d();
        let radius = stddev * (-2.0 * (1.0 - u.x).ln()).sqrt();
        let (sin, cos) = (std::f32::consts::TAU * u.y).sin_cos();
        let d = Vec2::new(radius * cos, radius * sin);
        let keep = sampler.next_1d();
        if d.abs().max_element() <= r {
            let floor = |x: f32| ((x * x - r * r) * inv_two_var).exp();
            if keep < (1.0 - floor(d.x)) * (1.0 - floor(d.y)) {
                return d;
            }
        }
    }
    Vec2::ZERO
}

#[cfg(test)]
mod tests {
    use super::*;

    const FILTERS: [Filter; 3] = [
        Filter::Box,
        Filter::Tent { radius: 1.0 },
        Filter::Gaussian { stddev: 0.5 },
    ];

    /// The box filter returns the sampler's next pair: box-filtered renders keep their film
    /// positions bit for bit.
    #[test]
    fn box_keeps_the_film_position() {
        let (mut a, mut b) = (Sampler::new(1, 2, 3), Sampler::new(1, 2, 3));
        for _ in 0..10 {
            assert_eq!(Filter::Box.sample(&mut a), b.next_2d());
        }
    }

    /// The tent's inverted cumulative distribution: the mass left of a sampled offset is the
    /// uniform number it came from.
    #[test]
    fn tent_inverts_its_cumulative_distribution() {
        for k in 0..=100 {
            let u = (k as f32 / 100.0).min(1.0 - f32::EPSILON);
            let x = tent(u, 2.0);
            let cdf = if x < 0.0 {
                (2.0 + x).powi(2) / 8.0
            } else {
                1.0 - (2.0 - x).powi(2) / 8.0
            };
            assert!((cdf - u).abs() < 1e-5, "u {u}: cdf {cdf}");
        }
    }

    /// Offsets stay inside the support, and the density integrates to 1 over it (midpoint
    /// rule, 400 x 400).
    #[test]
    fn density_integrates_to_one_over_the_support() {
        for f in FILTERS {
            let r = f.radius();
            let mut s = Sampler::new(7, 0, 0);
            for _ in 0..10_000 {
                let d = f.sample(&mut s) - Vec2::splat(0.5);
                assert!(d.abs().max_element() <= r, "{f:?}: {d}");
            }
            let n = 400;
            let h = 2.0 * r / n as f32;
            let mut sum = 0.0f64;
            for i in 0..n {
                for j in 0..n {
                    let d = Vec2::new(-r + (i as f32 + 0.5) * h, -r + (j as f32 + 0.5) * h);
                    sum += f64::from(f.pdf(d)) * f64::from(h * h);
                }
            }
            assert!((sum - 1.0).abs() < 1e-3, "{f:?}: {sum}");
        }
    }
}
