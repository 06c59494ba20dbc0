//! Warps from the unit square to shapes and directions, each with its density.
//!
//! Every warp `square_to_X(u)` has a matching `square_to_X_pdf(...)` giving the density of the
//! result in the warp's own measure (solid angle for directions, area for points).

use glam::{Vec2, Vec3};
use std::f32::consts::{FRAC_1_PI, PI};

/// A sampled value with the density it was drawn from.
#[derive(Clone, Copy, Debug)]
pub struct Sample<T> {
    /// The sampled value.
    pub value: T,
    /// The probability density of `value` (in the measure stated by the sampling routine).
    pub pdf: f32,
}

/// A uniform point on the unit disk (Shirley-Chiu concentric map, low distortion).
pub fn square_to_uniform_disk(u: Vec2) -> Vec2 {
    let o = 2.0 * u - Vec2::ONE;
    if o.x == 0.0 && o.y == 0.0 {
        return Vec2::ZERO;
    }
    let (r, theta) = if o.x.abs() > o.y.abs() {
        (o.x, PI / 4.0 * (o.y / o.x))
    } else {
        (o.y, PI / 2.0 - PI / 4.0 * (o.x / o.y))
    };
    r * Vec2::new(theta.cos(), theta.sin())
}

/// Density of [`square_to_uniform_disk`] with respect to area: `1 / pi` inside the disk.
pub fn square_to_uniform_disk_pdf(p: Vec2) -> f32 {
    if p.length_squared() <= 1.0 {
        FRAC_1_PI
    } else {
        0.0
    }
}

/// A uniform direction on the unit sphere.
pub fn square_to_uniform_sphere(u: Vec2) -> Vec3 {
    let z = 1.0 - 2.0 * u.x;
    let r = (1.0 - z * z).max(0.0).sqrt();
    let phi = 2.0 * PI * u.y;
    Vec3::new(r * phi.cos(), r * phi.sin(), z)
}

/// Density of [`square_to_uniform_sphere`] in solid angle: `1 / (4 pi)`.
pub fn square_to_uniform_sphere_pdf() -> f32 {
    0.25 * FRAC_1_PI
}

// ANCHOR: uniform_hemisphere
/// A uniform direction on the hemisphere around `+z`: `p(w) = 1 / (2 pi)`.
pub fn square_to_uniform_hemisphere(u: Vec2) -> Vec3 {
    let z = u.x;
    let r = (1.0 - z * z).max(0.0).sqrt();
    let phi = 2.0 * PI * u.y;
    Vec3::new(r * phi.cos(), r * phi.sin(), z)
}
// ANCHOR_END: uniform_hemisphere

/// Density of [`square_to_uniform_hemisphere`] in solid angle.
pub fn square_to_uniform_hemisphere_pdf(w: Vec3) -> f32 {
    if w.z >= 0.0 { 0.5 * FRAC_1_PI } else { 0.0 }
}

// ANCHOR: cosine_hemisphere
/// A cosine-weighted direction on the hemisphere around `+z` (Malley's method: a uniform disk
/// point lifted to the hemisphere): `p(w) = cos(theta) / pi`.
pub fn square_to_cosine_hemisphere(u: Vec2) -> Vec3 {
    // EXERCISE: cosine_hemisphere
    let d = square_to_uniform_disk(u);
    let z = (1.0 - d.length_squared()).max(0.0).sqrt();
    Vec3::new(d.x, d.y, z)
    // EXERCISE_END
}
// ANCHOR_END: cosine_hemisphere

/// Density of [`square_to_cosine_hemisphere`] in solid angle.
pub fn square_to_cosine_hemisphere_pdf(w: Vec3) -> f32 {
    if w.z > 0.0 { w.z * FRAC_1_PI } else { 0.0 }
}

/// A uniform direction in the cone of half-angle `acos(cos_theta_max)` around `+z`.
pub fn square_to_uniform_cone(u: Vec2, cos_theta_max: f32) -> Vec3 {
    let z = 1.0 - u.x * (1.0 - cos_theta_max);
    let r = (1.0 - z * z).max(0.0).sqrt();
    let phi = 2.0 * PI * u.y;
    Vec3::new(r * phi.cos(), r * phi.sin(), z)
}

/// Density of [`square_to_uniform_cone`] in solid angle: `1 / (2 pi (1 - cos_theta_max))`.
pub fn square_to_uniform_cone_pdf(w: Vec3, cos_theta_max: f32) -> f32 {
    if w.z >= cos_theta_max {
        1.0 / (2.0 * PI * (1.0 - cos_theta_max))
    } else {
        0.0
    }
}

/// A uniform direction in the cone around `+z` of half-angle `theta_max`, given by
/// `one_minus_cos = 1 - cos(theta_max)` instead of the cosine.
///
/// For a narrow cone (`theta_max` below ~2.4e-4, where `1 - cos` is below half an ulp of 1)
/// the cosine itself rounds to 1 in f32, so [`square_to_uniform_cone`] cannot even be told
/// the cone's size, and for somewhat wider ones it is quantised; here `1 - z` and
/// `sin^2 = (1 - z)(1 + z)` are computed without cancellation.
pub fn square_to_uniform_cone_narrow(u: Vec2, one_minus_cos: f32) -> Vec3 {
    let h = u.x * one_minus_cos;
    let z = 1.0 - h;
    let r = (h * (2.0 - h)).max(0.0).sqrt();
    let phi = 2.0 * PI * u.y;
    Vec3::new(r * phi.cos(), r * phi.sin(), z)
}

/// Density of [`square_to_uniform_cone_narrow`] in solid angle, inside the cone:
/// `1 / (2 pi (1 - cos_theta_max))`.
pub fn square_to_uniform_cone_narrow_pdf(one_minus_cos: f32) -> f32 {
    1.0 / (2.0 * PI * one_minus_cos)
}

/// Uniform barycentric coordinates `(b1, b2)` on a triangle (`b0 = 1 - b1 - b2`), by folding
/// the square along its diagonal.
pub fn square_to_uniform_triangle(u: Vec2) -> Vec2 {
    if u.x + u.y > 1.0 {
        Vec2::new(1.0 - u.x, 1.0 - u.y)
    } else {
        u
    }
}

// ANCHOR: area_to_solid_angle
/// The density with respect to solid angle at `p` of the direction `wi` (unit length)
/// towards a point `p_light` of a light, drawn with density `pdf_area` with respect to area,
/// where the light's unit normal is `n_light` and `dist_sq = |p - p_light|^2`.
///
/// Returns 0 when the light surface is seen exactly edge-on, and whenever the density is not a
/// finite float: no estimator can divide by it, so no sample with it is used, and 0 is then
/// the density of the samples that are (MIS gives the other strategy its full weight).
pub fn area_to_solid_angle(pdf_area: f32, dist_sq: f32, n_light: Vec3, wi: Vec3) -> f32 {
    // EXERCISE: area_to_solid_angle
    // p_w dw = p_A dA with dw = |cos(theta_light)| dA / |p - p_light|^2.
    let cos_light = n_light.dot(wi).abs();
    let pdf = pdf_area * dist_sq / cos_light;
    // Edge-on (`x / 0 = inf`), a light whose area underflowed (`1 / area = inf`), a tiny light
    // seen from far away (overflow), or a light point at distance 0 (`0 * inf = NaN`).
    if pdf.is_finite() { pdf } else { 0.0 }
    // EXERCISE_END
}
// ANCHOR_END: area_to_solid_angle

// ANCHOR: heuristics
/// The balance heuristic weight of a sample from strategy `f` against strategy `g`
/// (one sample each): `w_f = p_f / (p_f + p_g)`.
pub fn balance_heuristic(pdf_f: f32, pdf_g: f32) -> f32 {
    if pdf_f + pdf_g <= 0.0 {
        0.0
    } else {
        pdf_f / (pdf_f + pdf_g)
    }
}

/// The power heuristic weight (exponent 2): `w_f = p_f^2 / (p_f^2 + p_g^2)`.
pub fn power_heuristic(pdf_f: f32, pdf_g: f32) -> f32 {
    let (f, g) = (pdf_f * pdf_f, pdf_g * pdf_g);
    if f.is_infinite() {
        return 1.0;
    }
    if f + g <= 0.0 { 0.0 } else { f / (f + g) }
}
// ANCHOR_END: heuristics

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// Every warp but lecture 1's exercise (`square_to_cosine_hemisphere`, checked by
        /// mc-estimator's tests) lands on its domain.
        #[test]
        fn warps_land_on_their_domains(x in 0.0f32..1.0, y in 0.0f32..1.0, c in -0.99f32..0.999) {
            let u = Vec2::new(x, y);
            prop_assert!(square_to_uniform_disk(u).length() <= 1.0 + 1e-6);
            prop_assert!((square_to_uniform_sphere(u).length() - 1.0).abs() < 1e-5);
            let h = square_to_uniform_hemisphere(u);
            prop_assert!((h.length() - 1.0).abs() < 1e-5 && h.z >= 0.0);
            let k = square_to_uniform_cone(u, c);
            prop_assert!((k.length() - 1.0).abs() < 1e-5 && k.z >= c - 1e-5);
            let b = square_to_uniform_triangle(u);
            prop_assert!(b.x >= 0.0 && b.y >= 0.0 && b.x + b.y <= 1.0 + 1e-6);
        }
    }
}
