//! Reflection, refraction (Snell's law) and Fresnel equations.
//!
//! Directions point away from the surface: `wi` towards where light comes from, `wo`
//! towards where it leaves. `eta` is always the ratio `eta_t / eta_i` of the refractive index
//! on the far side of the boundary to the one on the side of `wi`.

use crate::color::Rgb;
use glam::Vec3;

// ANCHOR: reflect
/// Mirror reflection of `wo` about the unit normal `n`: `wi = -wo + 2 (wo . n) n`.
pub fn reflect(wo: Vec3, n: Vec3) -> Vec3 {
    -wo + 2.0 * wo.dot(n) * n
}
// ANCHOR_END: reflect

// ANCHOR: refract
/// Refraction of `wi` through a boundary with unit normal `n` on the side of `wi` and
/// relative index `eta = eta_t / eta_i` (Snell's law `eta_i sin(theta_i) = eta_t sin(theta_t)`).
///
/// Returns the transmitted direction (unit length if `wi` is), or `None` under total
/// internal reflection, when `sin(theta_t) > 1`.
pub fn refract(wi: Vec3, n: Vec3, eta: f32) -> Option<Vec3> {
    // EXERCISE: refract
    // Snell's law in squares: sin^2(theta_t) = sin^2(theta_i) / eta^2.
    let cos_i = wi.dot(n);
    let sin2_i = (1.0 - cos_i * cos_i).max(0.0);
    let sin2_t = sin2_i / (eta * eta);
    if sin2_t > 1.0 {
        return None;
    }
    // The tangential part of -wi, shrunk by 1 / eta, is that of wt (Snell's law); the normal
    // part, -cos(theta_t) n, makes wt a unit vector:
    // wt = -wi / eta + (cos(theta_i) / eta - cos(theta_t)) n.
    let cos_t = (1.0 - sin2_t).sqrt();
    Some(-wi / eta + (cos_i / eta - cos_t) * n)
    // EXERCISE_END
}
// ANCHOR_END: refract

// ANCHOR: fresnel_dielectric
/// Fresnel reflectance of a dielectric boundary for unpolarised light.
///
/// `cos_i` is the cosine between the incident direction and the normal; a negative value
/// means the direction is on the normal's back side, which swaps the media (`eta -> 1/eta`).
/// Returns 1 under total internal reflection.
pub fn fresnel_dielectric(cos_i: f32, eta: f32) -> f32 {
    let (cos_i, eta) = if cos_i < 0.0 {
        (-cos_i, 1.0 / eta)
    } else {
        (cos_i, eta)
    };
    let cos_i = cos_i.min(1.0);
    let sin2_t = (1.0 - cos_i * cos_i) / (eta * eta);
    if sin2_t >= 1.0 {
        return 1.0;
    }
    let cos_t = (1.0 - sin2_t).max(0.0).sqrt();
    let r_parallel = (eta * cos_i - cos_t) / (eta * cos_i + cos_t);
    let r_perpendicular = (cos_i - eta * cos_t) / (cos_i + eta * cos_t);
    0.5 * (r_parallel * r_parallel + r_perpendicular * r_perpendicular)
}
// ANCHOR_END: fresnel_dielectric

/// Fresnel reflectance of a conductor with complex index `eta + i k` (per channel), for
/// `cos_i` in `[0, 1]`.
pub fn fresnel_conductor(cos_i: f32, eta: Rgb, k: Rgb) -> Rgb {
    let c = cos_i.clamp(0.0, 1.0);
    let f = |eta: f32, k: f32| {
        let cos2 = c * c;
        let sin2 = 1.0 - cos2;
        let t0 = eta * eta - k * k - sin2;
        let a2b2 = (t0 * t0 + 4.0 * eta * eta * k * k).sqrt();
        let a = (0.5 * (a2b2 + t0)).max(0.0).sqrt();
        let t1 = a2b2 + cos2;
        let t2 = 2.0 * c * a;
        // Every term is non-negative, so a sum of 0 means all vanish. For `t1 + t2` that is
        // the index-matched `eta = 1, k = 0` (no interface: F = 0 at every angle) at
        // grazing incidence, where `cos^2` underflowed; 0 / 0 was NaN.
        let rs = if t1 + t2 > 0.0 {
            (t1 - t2) / (t1 + t2)
        } else {
            0.0
        };
        let t3 = cos2 * a2b2 + sin2 * sin2;
        let t4 = t2 * sin2;
        // `t3 + t4 = 0` needs `sin = 0`: normal incidence, where `rp = rs`.
        let rp = if t3 + t4 > 0.0 {
            rs * (t3 - t4) / (t3 + t4)
        } else {
            rs
        };
        (0.5 * (rp + rs)).clamp(0.0, 1.0)
    };
    Rgb::new(f(eta.0.x, k.0.x), f(eta.0.y, k.0.y), f(eta.0.z, k.0.z))
}
