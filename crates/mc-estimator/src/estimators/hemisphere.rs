//! Sampling the solid angle of the hemisphere, blind to the BSDF and to the lights.

use crate::shading::{ShadingPoint, trace_emission};
use pt_core::glam::Vec3;
use pt_core::sampling::{
    square_to_cosine_hemisphere, square_to_cosine_hemisphere_pdf, square_to_uniform_hemisphere,
    square_to_uniform_hemisphere_pdf,
};
use pt_core::{Rgb, Sampler, Scene};

/// Maps a local direction on the `+z` hemisphere to the world hemisphere on `wo`'s side of
/// the shading normal (where reflection happens).
fn to_world_on_wo_side(sp: &ShadingPoint, mut local: Vec3) -> Vec3 {
    if sp.bsdf.frame.to_local(sp.wo).z < 0.0 {
        local.z = -local.z;
    }
    sp.bsdf.frame.to_world(local)
}

// ANCHOR: uniform_estimator
/// Uniform hemisphere sampling, `p(wi) = 1 / (2 pi)`:
///
/// ```text
/// Lr ≈ fr(wo, wi) Le(wi) |cos(theta_i)| / p(wi)
/// ```
pub fn uniform_hemisphere(scene: &Scene, sp: &ShadingPoint, sampler: &mut Sampler) -> Rgb {
    let local = square_to_uniform_hemisphere(sampler.next_2d());
    let pdf = square_to_uniform_hemisphere_pdf(local);
    let wi = to_world_on_wo_side(sp, local);
    let f = sp.bsdf.eval(sp.wo, wi);
    if f.is_black() {
        return Rgb::BLACK;
    }
    f * trace_emission(scene, sp, wi).le() * (sp.abs_cos(wi) / pdf)
}
// ANCHOR_END: uniform_estimator

/// Cosine-weighted hemisphere sampling, `p(wi) = cos(theta_i) / pi`: the cosine cancels,
///
/// ```text
/// Lr ≈ fr(wo, wi) Le(wi) |cos(theta_i)| / p(wi) = pi fr(wo, wi) Le(wi)
/// ```
pub fn cosine_hemisphere(scene: &Scene, sp: &ShadingPoint, sampler: &mut Sampler) -> Rgb {
    let local = square_to_cosine_hemisphere(sampler.next_2d());
    let pdf = square_to_cosine_hemisphere_pdf(local);
    if pdf <= 0.0 {
        return Rgb::BLACK;
    }
    let wi = to_world_on_wo_side(sp, local);
    let f = sp.bsdf.eval(sp.wo, wi);
    if f.is_black() {
        return Rgb::BLACK;
    }
    f * trace_emission(scene, sp, wi).le() * (sp.abs_cos(wi) / pdf)
}
