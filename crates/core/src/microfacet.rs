//! The GGX (Trowbridge-Reitz) microfacet distribution with Smith shadowing and
//! visible-normal sampling (Heitz 2018), isotropic, in the local frame (`z` = normal).

use glam::{Vec2, Vec3};
use std::f32::consts::PI;

/// An isotropic GGX distribution of microfacet normals with roughness `alpha`.
#[derive(Clone, Copy, Debug)]
pub struct Ggx {
    /// Roughness: the slope scale; `alpha = 0` would be a perfect mirror.
    pub alpha: f32,
}

impl Ggx {
    /// Density of microfacet normals `D(wm)` (projected-area normalised: the integral of
    /// `D(wm) cos(theta_m)` over the hemisphere is 1); zero below the horizon.
    ///
    /// Written `alpha^2 / (pi (alpha^2 cos^2 + sin^2)^2)`, which equals the textbook
    /// `1 / (pi alpha^2 cos^4 (1 + tan^2 / alpha^2)^2)` but stays in range at the horizon:
    /// there the textbook denominator multiplies a `cos^4` that underflows (through
    /// subnormals, to 0 below `cos(theta_m)` of about 5e-12) by a `tan^4` that does not, so
    /// `D` lost its precision and then became infinite. `sin^2` is `x^2 + y^2` rather than
    /// `1 - cos^2`, which is exact near the normal.
    pub fn d(&self, wm: Vec3) -> f32 {
        if wm.z <= 0.0 {
            return 0.0;
        }
        let a2 = self.alpha * self.alpha;
        let k = a2 * (wm.z * wm.z) + (wm.x * wm.x + wm.y * wm.y);
        a2 / (PI * k * k)
    }

    /// Smith's auxiliary function `Lambda(w)`.
    pub fn lambda(&self, w: Vec3) -> f32 {
        let cos2 = w.z * w.z;
        if cos2 <= 0.0 {
            return f32::INFINITY;
        }
        let tan2 = (1.0 - cos2).max(0.0) / cos2;
        0.5 * ((1.0 + self.alpha * self.alpha * tan2).sqrt() - 1.0)
    }

    /// Masking `G1(w) = 1 / (1 + Lambda(w))`.
    pub fn g1(&self, w: Vec3) -> f32 {
        1.0 / (1.0 + self.lambda(w))
    }

    /// Height-correlated masking-shadowing `G2(wo, wi) = 1 / (1 + Lambda(wo) + Lambda(wi))`.
    pub fn g2(&self, wo: Vec3, wi: Vec3) -> f32 {
        1.0 / (1.0 + self.lambda(wo) + self.lambda(wi))
    }

    /// Density of visible normals seen from `wo`: `D_wo(wm) = G1(wo) max(0, wo.wm) D(wm) / cos(theta_o)`.
    pub fn visible_pdf(&self, wo: Vec3, wm: Vec3) -> f32 {
        if wo.z <= 0.0 {
            return 0.0;
        }
        self.g1(wo) * wo.dot(wm).max(0.0) * self.d(wm) / wo.z
    }

    /// Samples a microfacet normal from [`Ggx::visible_pdf`] for `wo` in the upper hemisphere.
    pub fn sample_visible(&self, wo: Vec3, u: Vec2) -> Vec3 {
        // Stretch the view direction to the hemisphere configuration (alpha = 1).
        let vh = Vec3::new(self.alpha * wo.x, self.alpha * wo.y, wo.z).normalize();
        let len2 = vh.x * vh.x + vh.y * vh.y;
        let t1 = if len2 > 0.0 {
            Vec3::new(-vh.y, vh.x, 0.0) / len2.sqrt()
        } else {
            Vec3::X
        };
        let t2 = vh.cross(t1);
        // A uniform disk point, squashed onto the visible half of the disk.
        let r = u.x.sqrt();
        let phi = 2.0 * PI * u.y;
        let p1 = r * phi.cos();
        let s = 0.5 * (1.0 + vh.z);
        let p2 = (1.0 - s) * (1.0 - p1 * p1).max(0.0).sqrt() + s * r * phi.sin();
        let nh = p1 * t1 + p2 * t2 + (1.0 - p1 * p1 - p2 * p2).max(0.0).sqrt() * vh;
        // Unstretch.
        Vec3::new(self.alpha * nh.x, self.alpha * nh.y, nh.z.max(1e-6)).normalize()
    }
}

/// The half vector `normalize(wo + wi)` of a reflection, or `None` when `wo + wi` vanishes
/// (`wi = -wo`).
///
/// The sum is divided by its largest component before it is normalised: for two directions
/// at the horizon on opposite azimuths it can be as short as 1e-45, and its squared length
/// then underflows to 0, which made `normalize` return NaN.
pub fn half_vector(wo: Vec3, wi: Vec3) -> Option<Vec3> {
    let h = wo + wi;
    let m = h.abs().max_element();
    if m.is_nan() || m <= 0.0 {
        return None;
    }
    Some((h / m).normalize())
}
