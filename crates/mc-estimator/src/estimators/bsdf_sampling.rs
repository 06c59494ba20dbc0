//! Sampling the BSDF: the right choice when it is highly peaked (glossy, mirror, glass).

use crate::shading::{ShadingPoint, trace_emission};
use pt_core::{Rgb, Sampler, Scene};

// ANCHOR: bsdf_estimator
/// BSDF importance sampling, `wi ~ p_bsdf`:
///
/// ```text
/// Lr ≈ fr(wo, wi) Le(wi) |cos(theta_i)| / p_bsdf(wi)
/// ```
///
/// The BSDF returns the weight `fr |cos| / p` directly, which stays finite for delta lobes.
pub fn bsdf_sampling(scene: &Scene, sp: &ShadingPoint, sampler: &mut Sampler) -> Rgb {
    let u_lobe = sp.bsdf.next_lobe_choice(sampler);
    let Some(s) = sp.bsdf.sample(sp.wo, u_lobe, sampler.next_2d()) else {
        return Rgb::BLACK;
    };
    s.weight * trace_emission(scene, sp, s.wi).le()
}
// ANCHOR_END: bsdf_estimator
