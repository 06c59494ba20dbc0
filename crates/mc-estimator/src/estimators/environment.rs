//! Importance sampling an environment map.

use crate::shading::ShadingPoint;
use pt_core::light::LightSample;
use pt_core::{Rgb, Sampler, Scene};

// ANCHOR: env_estimator
/// Environment importance sampling: `wi` drawn from the environment's own piecewise-constant
/// density (proportional to its radiance times solid angle),
///
/// ```text
/// Lr_env ≈ fr(wo, wi) Le_env(wi) V(wi) |cos(theta_i)| / p_env(wi)
/// ```
///
/// This estimates the light of the environment only; other lights are left out. Black if the
/// scene has no environment.
pub fn environment(scene: &Scene, sp: &ShadingPoint, sampler: &mut Sampler) -> Rgb {
    let Some(env) = scene.environment() else {
        return Rgb::BLACK;
    };
    let Some((wi, pdf)) = env.sample(sampler.next_2d()) else {
        return Rgb::BLACK;
    };
    let ls = LightSample {
        wi,
        li: env.le(wi),
        pdf,
        point: None,
        delta: false,
    };
    super::light_sampling::unoccluded_contribution(scene, sp, &ls) / pdf
}
// ANCHOR_END: env_estimator
