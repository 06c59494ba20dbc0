//! Multiple importance sampling of BSDF and light sampling.

use super::light_sampling::unoccluded_contribution;
use crate::shading::{Seen, ShadingPoint, trace_emission};
use crate::strategy::Heuristic;
use pt_core::light::{LightSampling, LightSelect};
use pt_core::{Rgb, Sampler, Scene};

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
/// BSDF's, and `h` the balance (`p / (p + q)`) or power (`p^2 / (p^2 + q^2)`) heuristic.
/// Delta lights and delta BSDF lobes can only be found by one strategy: their weight is 1.
pub fn mis(
    scene: &Scene,
    sp: &ShadingPoint,
    select: LightSelect,
    heuristic: Heuristic,
    sampler: &mut Sampler,
) -> Rgb {
    let how = LightSampling::SolidAngle;
    let mut lr = Rgb::BLACK;

    // Sample a light.
    let u_select = sampler.next_1d();
    let u_light = sampler.next_2d();
    if !sp.bsdf.is_delta()
        && let Some((k, pmf, _)) = scene.select_light(u_select, select)
        && let Some(ls) = scene.sample_light(k, sp.hit.p, u_light, how)
    {
        let f = unoccluded_contribution(scene, sp, &ls);
        if !f.is_black() {
            let p_light = pmf * ls.pdf;
            let w = if ls.delta {
                1.0
            } else {
                heuristic.weight(p_light, sp.bsdf.pdf(sp.wo, ls.wi))
            };
            lr += f * (w / p_light);
        }
    }

    // Sample the BSDF.
    let u_lobe = sampler.next_1d();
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
        let p_light = match seen {
            Seen::Surface { hit, .. } => hit.light_index().map_or(0.0, |k| {
                scene.light_select_pmf(k, select) * scene.light_pdf(k, sp.hit.p, &hit, how)
            }),
            Seen::Environment { .. } => scene.environment.map_or(0.0, |k| {
                scene.light_select_pmf(k, select) * scene.env_pdf(s.wi)
            }),
        };
        heuristic.weight(s.pdf, p_light)
    };
    lr + s.weight * le * w
}
// ANCHOR_END: mis_estimator
