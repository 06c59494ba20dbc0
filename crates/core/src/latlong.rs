//! Radiance tabulated over the sphere of directions in latitude-longitude texels, each of
//! constant radiance, importance sampled proportionally to radiance (averaged over channels)
//! times solid angle with a piecewise-constant 2D distribution. The procedural [`Sky`] and
//! image-based [`EnvironmentMap`]s are both such tables.
//!
//! The table's frame has `+y` up: `u = phi / 2pi` with the azimuth `phi` from `+x` towards
//! `+z`, `v = theta / pi` with the polar angle `theta` from `+y`; texel `(i, j)` (column `i`,
//! row `j`, row 0 at the top) covers `u` in `[i, i + 1) / width`, `v` in `[j, j + 1) / height`.
//!
//! [`Sky`]: crate::sky::Sky
//! [`EnvironmentMap`]: crate::envmap::EnvironmentMap

use crate::color::Rgb;
use crate::distribution::Distribution2D;
use glam::{Vec2, Vec3};
use std::f32::consts::PI;

/// A latitude-longitude table of radiance with its sampling distribution.
#[derive(Clone, Debug)]
pub struct LatLong {
    width: usize,
    height: usize,
    texels: Vec<Rgb>,
    distribution: Distribution2D,
    average: Rgb,
}

impl LatLong {
    /// The table of `texels` (row-major, `width` per row, row 0 at the top).
    ///
    /// # Panics
    /// If `texels.len()` is not a positive multiple of `width`, or a texel is negative or not
    /// finite.
    pub fn new(width: usize, texels: Vec<Rgb>) -> Self {
        assert!(width > 0 && !texels.is_empty() && texels.len().is_multiple_of(width));
        let height = texels.len() / width;
        let mut weights = Vec::with_capacity(texels.len());
        let mut total = Rgb::BLACK;
        let mut solid_angle = 0.0f32;
        for (j, row) in texels.chunks(width).enumerate() {
            let sin_theta = (PI * (j as f32 + 0.5) / height as f32).sin();
            for &c in row {
                weights.push(c.average() * sin_theta);
                total += c * sin_theta;
                solid_angle += sin_theta;
            }
        }
        LatLong {
            width,
            height,
            distribution: Distribution2D::new(&weights, width),
            average: total / solid_angle,
            texels,
        }
    }

    /// Radiance arriving from direction `w` (unit, in the table's frame).
    pub fn le(&self, w: Vec3) -> Rgb {
        let uv = direction_to_uv(w);
        let i = ((uv.x * self.width as f32) as usize).min(self.width - 1);
        let j = ((uv.y * self.height as f32) as usize).min(self.height - 1);
        self.texels[j * self.width + i]
    }

    /// The mean radiance over the sphere of directions.
    pub fn average(&self) -> Rgb {
        self.average
    }

    /// Samples a direction (in the table's frame) proportionally to radiance times solid
    /// angle; returns it with its density in solid angle.
    pub fn sample(&self, u: Vec2) -> Option<(Vec3, f32)> {
        let (uv, pdf_uv) = self.distribution.sample(u);
        let sin_theta = (PI * uv.y).sin();
        if pdf_uv <= 0.0 || sin_theta <= 0.0 {
            return None;
        }
        Some((uv_to_direction(uv), pdf_uv / (2.0 * PI * PI * sin_theta)))
    }

    /// Density in solid angle of [`LatLong::sample`] returning `w`.
    pub fn pdf(&self, w: Vec3) -> f32 {
        let uv = direction_to_uv(w);
        let sin_theta = (PI * uv.y).sin();
        if sin_theta <= 0.0 {
            return 0.0;
        }
        self.distribution.pdf(uv) / (2.0 * PI * PI * sin_theta)
    }
}

/// The direction at table coordinates `uv`.
pub fn uv_to_direction(uv: Vec2) -> Vec3 {
    let phi = 2.0 * PI * uv.x;
    let theta = PI * uv.y;
    let s = theta.sin();
    Vec3::new(s * phi.cos(), theta.cos(), s * phi.sin())
}

/// The table coordinates of the unit direction `w`.
pub fn direction_to_uv(w: Vec3) -> Vec2 {
    // atan2 rather than acos(w.y): acos loses theta near the poles, where w.y rounds to 1.
    let theta = w.x.hypot(w.z).atan2(w.y);
    let phi = w.z.atan2(w.x);
    let phi = if phi < 0.0 { phi + 2.0 * PI } else { phi };
    Vec2::new(phi / (2.0 * PI), theta / PI)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uv_round_trip() {
        for k in 1..100 {
            let uv = Vec2::new((k as f32 * 0.618) % 1.0, (k as f32 * 0.0099) % 1.0);
            let back = direction_to_uv(uv_to_direction(uv));
            assert!((back - uv).abs().max_element() < 1e-4, "{uv} {back}");
        }
    }

    /// A direction is seen in the texel its coordinates fall in: row 0 is straight up, and
    /// the column grows with the azimuth from `+x` towards `+z`.
    #[test]
    fn texels_are_where_the_coordinates_say() {
        let texels: Vec<Rgb> = (0..8).map(|k| Rgb::splat(k as f32)).collect();
        let t = LatLong::new(4, texels);
        assert_eq!(t.le(Vec3::Y), Rgb::splat(0.0));
        assert_eq!(t.le(Vec3::NEG_Y), Rgb::splat(4.0));
        let below = |phi: f32| Vec3::new(phi.cos(), -0.5, phi.sin()).normalize();
        assert_eq!(t.le(below(0.1)), Rgb::splat(4.0));
        assert_eq!(t.le(below(0.5 * PI + 0.1)), Rgb::splat(5.0));
        assert_eq!(t.le(below(1.5 * PI + 0.1)), Rgb::splat(7.0));
    }
}
