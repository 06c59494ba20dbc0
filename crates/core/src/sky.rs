//! A procedural sky with a sun: a peaked environment, tabulated as a latitude-longitude
//! table ([`LatLong`]) and importance sampled by it.

use crate::color::Rgb;
use crate::latlong::{LatLong, uv_to_direction};
use glam::{Vec2, Vec3};

/// Parameters of the procedural sky (world up is `+y`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SkyParams {
    /// Unit direction towards the sun.
    pub sun_direction: Vec3,
    /// Angular radius of the sun disk, in degrees.
    pub sun_radius_deg: f32,
    /// Radiance of the sun disk.
    pub sun_radiance: Rgb,
    /// Sky radiance straight up.
    pub zenith: Rgb,
    /// Sky radiance at the horizon.
    pub horizon: Rgb,
    /// Radiance from below the horizon.
    pub ground: Rgb,
}

impl Default for SkyParams {
    fn default() -> Self {
        SkyParams {
            sun_direction: Vec3::new(0.5, 0.6, 0.3).normalize(),
            sun_radius_deg: 1.5,
            sun_radiance: Rgb::new(2400.0, 2100.0, 1700.0),
            zenith: Rgb::new(0.15, 0.3, 0.75),
            horizon: Rgb::new(0.7, 0.8, 0.95),
            ground: Rgb::new(0.12, 0.1, 0.08),
        }
    }
}

/// Width of the tabulated map; its height is half of it.
const MAP_WIDTH: usize = 1024;

/// The sky, tabulated: radiance is constant over each texel, and directions are sampled
/// proportionally to radiance times solid angle.
#[derive(Clone, Debug)]
pub struct Sky {
    /// The parameters it was made from.
    pub params: SkyParams,
    table: LatLong,
}

impl Sky {
    /// Tabulates the sky (2x2 supersampled per texel, so the sun disk has soft edges).
    pub fn new(params: SkyParams) -> Self {
        let (w, h) = (MAP_WIDTH, MAP_WIDTH / 2);
        let mut texels = Vec::with_capacity(w * h);
        for j in 0..h {
            for i in 0..w {
                let mut c = Rgb::BLACK;
                for (sx, sy) in [(0.25, 0.25), (0.75, 0.25), (0.25, 0.75), (0.75, 0.75)] {
                    let uv = Vec2::new((i as f32 + sx) / w as f32, (j as f32 + sy) / h as f32);
                    c += procedural(&params, uv_to_direction(uv)) * 0.25;
                }
                texels.push(c);
            }
        }
        Sky {
            params,
            table: LatLong::new(w, texels),
        }
    }

    /// Radiance arriving from direction `w` (unit, pointing away from the scene).
    pub fn le(&self, w: Vec3) -> Rgb {
        self.table.le(w)
    }

    /// The mean radiance over the sphere of directions.
    pub fn average(&self) -> Rgb {
        self.table.average()
    }

    /// Samples a direction proportionally to radiance (averaged over channels); returns it
    /// with its density in solid angle.
    pub fn sample(&self, u: Vec2) -> Option<(Vec3, f32)> {
        self.table.sample(u)
    }

    /// Density in solid angle of [`Sky::sample`] returning `w`.
    pub fn pdf(&self, w: Vec3) -> f32 {
        self.table.pdf(w)
    }
}

/// The analytic sky: a zenith-to-horizon gradient, a dark ground, and the sun disk.
fn procedural(p: &SkyParams, w: Vec3) -> Rgb {
    let sun_cos = p.sun_radius_deg.to_radians().cos();
    let base = if w.y >= 0.0 {
        let t = (1.0 - w.y).powi(4);
        p.zenith * (1.0 - t) + p.horizon * t
    } else {
        p.ground
    };
    if w.dot(p.sun_direction) >= sun_cos {
        base + p.sun_radiance
    } else {
        base
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Within the texel row at the zenith the density in solid angle is `c / sin(theta)`;
    /// `theta` must survive `w.y` rounding to 1 (it did not with `acos(w.y)`).
    #[test]
    fn pdf_is_accurate_next_to_the_poles() {
        let sky = Sky::new(SkyParams::default());
        let at = |theta: f32| {
            let w = Vec3::new(theta.sin(), theta.cos(), 0.0);
            sky.pdf(w) * theta.sin()
        };
        let reference = at(2e-3);
        for theta in [1e-5, 1e-4, 1e-3] {
            assert!(
                (at(theta) - reference).abs() <= 1e-3 * reference,
                "theta {theta}: {} vs {reference}",
                at(theta)
            );
        }
    }

    #[test]
    fn sampled_pdf_matches_pdf_and_favours_the_sun() {
        let sky = Sky::new(SkyParams::default());
        let mut towards_sun = 0;
        for k in 0..1000 {
            let u = Vec2::new((k as f32 * 0.618_034) % 1.0, (k as f32 + 0.5) / 1000.0);
            let (w, pdf) = sky.sample(u).expect("sky has mass everywhere");
            assert!(
                (sky.pdf(w) - pdf).abs() <= 1e-2 * pdf,
                "{} vs {}",
                sky.pdf(w),
                pdf
            );
            if w.dot(sky.params.sun_direction) > 0.99 {
                towards_sun += 1;
            }
        }
        // The sun carries most of the power, so most samples go there.
        assert!(towards_sun > 500, "{towards_sun}");
    }
}
