//! Sampling the lights: pick one light, then a point on it.

use crate::shading::ShadingPoint;
use pt_core::light::{LightSample, LightSampling};
use pt_core::light_sampler::LightSampler;
use pt_core::{Rgb, Sampler, Scene};

/// The contribution `fr Li |cos| ` of a light sample if it is unoccluded (before dividing by
/// any density), or black.
pub(crate) fn unoccluded_contribution(scene: &Scene, sp: &ShadingPoint, ls: &LightSample) -> Rgb {
    let f = sp.bsdf.eval(sp.wo, ls.wi);
    if f.is_black() || ls.li.is_black() {
        return Rgb::BLACK;
    }
    let shadow = match &ls.point {
        Some(point) => sp.hit.spawn_ray_to(point),
        None => sp.hit.spawn_ray(ls.wi),
    };
    if scene.occluded(&shadow) {
        return Rgb::BLACK;
    }
    f * ls.li * sp.abs_cos(ls.wi)
}

// ANCHOR: light_estimator
/// Light sampling: choose light `k` with probability `P(k)` (`lights` chooses uniformly or by
/// power), then a point `p'` on it by area (`how = Area`), or a direction in the cone a
/// sphere subtends (`how = SolidAngle`). In the area form
///
/// ```text
/// Lr ≈ fr(wo, wi) Le(p') G(p, p') / (P(k) p_A(p')),   G = V cos(theta) cos(theta') / |p - p'|^2
/// ```
///
/// which is the solid-angle estimate `fr Le |cos(theta)| / (P(k) p_w(wi))` with `p_w` the
/// density `p_A` converted to solid angle ([`pt_core::sampling::area_to_solid_angle`]).
/// Point lights are exact: `Le G / p_A` becomes `I / |p - p'|^2`.
pub fn light_sampling(
    scene: &Scene,
    lights: &LightSampler,
    sp: &ShadingPoint,
    how: LightSampling,
    sampler: &mut Sampler,
) -> Rgb {
    let Some(light) = lights.sample(sp.hit.p, lights.next_choice(sampler)) else {
        return Rgb::BLACK;
    };
    let Some(ls) = scene.sample_light(light.light, sp.hit.p, sampler.next_2d(), how) else {
        return Rgb::BLACK;
    };
    unoccluded_contribution(scene, sp, &ls) / (light.pmf * ls.pdf)
}
// ANCHOR_END: light_estimator
