//! Multiple importance sampling of BSDF and light sampling.

use super::light_sampling::unoccluded_contribution;
use crate::shading::{Seen, ShadingPoint, trace_emission};
use crate::strategy::Heuristic;
use pt_core::glam::Vec3;
use pt_core::light::LightSampling;
use pt_core::light_sampler::LightSampler;
use pt_core::{Rgb, Sampler, Scene};

/// Light sampling in solid angle, the way MIS uses it.
const HOW: LightSampling = LightSampling::SolidAngle;

// ANCHOR: mis_estimator
/// One light sample and one BSDF sample, each weighted by a heuristic `w` (Veach's
/// multi-sample model with one sample per strategy):
///
/// ```text
/// Lr ≈ w_l(x_l) f(x_l) / p_l(x_l) + w_b(x_b) f(x_b) / p_b(x_b),
/// w_l = h(p_l, p_b),  w_b = h(p_b, p_l)
/// ```
///
/// where `p_l = P(k) p_w(wi)` is the density of the light strategy in solid angle, `p_b` the
/// BSDF's, and `h` the balance (`h(p_a, p_b) = p_a / (p_a + p_b)`) or power
/// (`p_a^2 / (p_a^2 + p_b^2)`) heuristic.
/// Delta lights and delta BSDF lobes can only be found by one strategy: their weight is 1.
pub fn mis(
    scene: &Scene,
    lights: &LightSampler,
    sp: &ShadingPoint,
    heuristic: Heuristic,
    sampler: &mut Sampler,
) -> Rgb {
    let bsdf_pdf = |wi: Vec3| sp.bsdf.pdf(sp.wo, wi);
    let lr = light_sample_mis(scene, lights, sp, heuristic, bsdf_pdf, sampler);
    let u_lobe = sp.bsdf.next_lobe_choice(sampler);
    let Some(s) = sp.bsdf.sample(sp.wo, u_lobe, sampler.next_2d()) else {
        return lr;
    };
    let seen = trace_emission(scene, sp, s.wi);
    let le = seen.le();
    if le.is_black() {
        return lr;
    }
    let w = if s.delta {
        1.0
    } else {
        emission_mis_weight(scene, lights, sp.hit.p, &seen, s.wi, s.pdf, heuristic)
    };
    lr + s.weight * le * w
}
// ANCHOR_END: mis_estimator

// ANCHOR: mis_light_half
/// The light half of MIS: one light sample weighted against `other_pdf`, the solid-angle
/// density with which the other strategy (the BSDF, or any direction sampler) would
/// have produced the same direction: `w_l f / p_l`, `w_l = h(p_l, p_other)`.
///
/// Black at delta BSDFs, which light sampling cannot help.
pub fn light_sample_mis(
    scene: &Scene,
    lights: &LightSampler,
    sp: &ShadingPoint,
    heuristic: Heuristic,
    other_pdf: impl Fn(Vec3) -> f32,
    sampler: &mut Sampler,
) -> Rgb {
    let u_select = lights.next_choice(sampler);
    let u_light = sampler.next_2d();
    if sp.bsdf.is_delta() {
        return Rgb::BLACK;
    }
    let Some(light) = lights.sample(sp.hit.p, u_select) else {
        return Rgb::BLACK;
    };
    let Some(ls) = scene.sample_light(light.light, sp.hit.p, u_light, HOW) else {
        return Rgb::BLACK;
    };
    let f = unoccluded_contribution(scene, sp, &ls);
    if f.is_black() {
        return Rgb::BLACK;
    }
    let p_light = light.pmf * ls.pdf;
    let w = if ls.delta {
        1.0
    } else {
        heuristic.weight(p_light, other_pdf(ls.wi))
    };
    f * (w / p_light)
}
// ANCHOR_END: mis_light_half

// ANCHOR: mis_emission_weight
/// The BSDF half of MIS: the weight `w_b = h(p_b, p_l)` of emission `seen` along `wi` from
/// the point `p`, where `p_b = p_direction` is the density the direction was sampled with
/// and `p_l` the density in solid angle with which light sampling (choosing lights with
/// `lights`, then sampling the light the way [`light_sample_mis`] does) would have chosen
/// the same direction: 0 if what is seen is no light.
pub fn emission_mis_weight(
    scene: &Scene,
    lights: &LightSampler,
    p: Vec3,
    seen: &Seen,
    wi: Vec3,
    p_direction: f32,
    heuristic: Heuristic,
) -> f32 {
    // EXERCISE: mis_weight
    let p_light = match seen {
        Seen::Surface { hit, .. } => hit
            .light_index()
            .map_or(0.0, |k| lights.pmf(p, k) * scene.light_pdf(k, p, hit, HOW)),
        Seen::Environment { .. } => scene
            .environment
            .map_or(0.0, |k| lights.pmf(p, k) * scene.env_pdf(wi)),
    };
    heuristic.weight(p_direction, p_light)
    // EXERCISE_END
}
// ANCHOR_END: mis_emission_weight
