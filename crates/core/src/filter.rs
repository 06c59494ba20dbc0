//! Pixel reconstruction filters, applied by filter importance sampling: the film position of
//! each camera sample is drawn from the filter around its pixel's centre, and the sample lands
//! in that pixel with weight 1 (as pbrt-v4 does). A pixel's mean then estimates
//! `integral f(p - c) L(p) dp / integral f` for its centre `c`, and the per-pixel Welford
//! statistics stay those of independent, equally weighted samples.
//!
//! Built-in and TOML scenes use the [`Filter::Box`] filter (each sample inside its pixel);
//! Mitsuba scenes choose theirs (Mitsuba's default is its windowed gaussian).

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
    /// filter around the pixel's centre with the uniform numbers `u`. The box filter returns
    /// `u` itself, so box-filtered images keep the film positions they always had.
    #[inline]
    pub fn sample(&self, u: Vec2) -> Vec2 {
        match self {
            Filter::Box => u,
            _ => Vec2::splat(0.5) + Vec2::new(self.sample_1d(u.x), self.sample_1d(u.y)),
        }
    }

    /// Density of [`Filter::sample`]'s offset `d` from the pixel's centre:
    /// `f(d.x) f(d.y) / (integral f)^2`.
    pub fn pdf(&self, d: Vec2) -> f32 {
        let mass = self.half_mass(f64::from(self.radius())) * 2.0;
        (self.eval(f64::from(d.x)) * self.eval(f64::from(d.y)) / (mass * mass)) as f32
    }

    /// The one-dimensional filter `f(x)`.
    fn eval(&self, x: f64) -> f64 {
        let x = x.abs();
        match *self {
            Filter::Box => f64::from(u8::from(x <= 0.5)),
            Filter::Tent { radius } => (1.0 - x / f64::from(radius)).max(0.0),
            Filter::Gaussian { stddev } => {
                let g = |t: f64| (-t * t / (2.0 * f64::from(stddev).powi(2))).exp();
                if x <= f64::from(self.radius()) {
                    (g(x) - g(f64::from(self.radius()))).max(0.0)
                } else {
                    0.0
                }
            }
        }
    }

    /// `integral_0^y f(x) dx` for `0 <= y <= radius`.
    fn half_mass(&self, y: f64) -> f64 {
        match *self {
            Filter::Box => y.min(0.5),
            Filter::Tent { radius } => y - y * y / (2.0 * f64::from(radius)),
            Filter::Gaussian { stddev } => {
                let s = f64::from(stddev);
                let floor = (-f64::from(self.radius()).powi(2) / (2.0 * s * s)).exp();
                s * (std::f64::consts::PI / 2.0).sqrt()
                    * libm::erf(y / (s * std::f64::consts::SQRT_2))
                    - floor * y
            }
        }
    }

    /// Inverts the filter's cumulative distribution at `u` in `[0, 1)`: an offset from the
    /// pixel's centre in `[-radius, radius]`.
    fn sample_1d(&self, u: f32) -> f32 {
        let r = f64::from(self.radius());
        let v = 2.0 * f64::from(u) - 1.0;
        let target = v.abs() * self.half_mass(r);
        let y = match *self {
            Filter::Box => target,
            // `y - y^2 / (2r) = target`, the root in `[0, r]`.
            Filter::Tent { .. } => r - (r * r - 2.0 * r * target).max(0.0).sqrt(),
            Filter::Gaussian { .. } => self.invert_half_mass(target, r),
        };
        (y.copysign(v) as f32).clamp(-self.radius(), self.radius())
    }

    /// The `y` in `[0, r]` with `half_mass(y) = target`: Newton's method on the increasing
    /// `half_mass`, kept inside a shrinking bracket (bisection when a step leaves it).
    fn invert_half_mass(&self, target: f64, r: f64) -> f64 {
        let (mut lo, mut hi) = (0.0, r);
        let mut y = target / self.eval(0.0).max(f64::MIN_POSITIVE);
        for _ in 0..64 {
            if !(lo..=hi).contains(&y) {
                y = 0.5 * (lo + hi);
            }
            let err = self.half_mass(y) - target;
            if err.abs() <= 1e-12 * r {
                break;
            }
            if err > 0.0 {
                hi = y;
            } else {
                lo = y;
            }
            let slope = self.eval(y);
            y = if slope > 0.0 {
                y - err / slope
            } else {
                0.5 * (lo + hi)
            };
        }
        y.clamp(0.0, r)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const FILTERS: [Filter; 3] = [
        Filter::Box,
        Filter::Tent { radius: 1.0 },
        Filter::Gaussian { stddev: 0.5 },
    ];

    /// The box filter leaves the uniform numbers as they are: box-filtered renders keep their
    /// film positions bit for bit.
    #[test]
    fn box_keeps_the_film_position() {
        for u in [Vec2::ZERO, Vec2::new(0.3, 0.999), Vec2::splat(0.5)] {
            assert_eq!(Filter::Box.sample(u), u);
        }
    }

    /// Sampling inverts the cumulative distribution: the fraction of the mass left of a
    /// sampled offset is the uniform number it came from, and offsets stay in the support.
    #[test]
    fn sampling_inverts_the_cumulative_distribution() {
        for f in FILTERS {
            let r = f64::from(f.radius());
            let total = 2.0 * f.half_mass(r);
            for k in 0..=100 {
                let u = (k as f32 / 100.0).min(1.0 - f32::EPSILON);
                let x = f64::from(f.sample_1d(u));
                assert!(x.abs() <= r, "{f:?}: {x}");
                let cdf = (total / 2.0 + f.half_mass(x.abs()).copysign(x)) / total;
                assert!((cdf - f64::from(u)).abs() < 1e-6, "{f:?} u {u}: cdf {cdf}");
            }
        }
    }

    /// The density integrates to 1 over the support (midpoint rule, 400 x 400).
    #[test]
    fn density_integrates_to_one() {
        for f in FILTERS {
            let r = f.radius();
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
