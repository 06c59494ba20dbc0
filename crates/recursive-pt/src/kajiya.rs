//! Kajiya's path tracer: BSDF sampling only.

use whitted::pt_core::{Integrator, Ray, Rgb, Sampler, Scene};

/// Kajiya's recursive estimator of the rendering equation:
///
/// ```text
/// L(x, wo) ≈ Le(x, wo) + fr(x, wi -> wo) L(x', -wi) |cos(theta_i)| / p(wi),   wi ~ p_bsdf
/// ```
///
/// with `x'` the surface seen from `x` along `wi`. Emission is counted at every hit, so light
/// is found only when a sampled direction happens to hit it.
#[derive(Clone, Copy, Debug)]
pub struct Kajiya {
    /// Longest path kept, in bounces.
    pub max_depth: u32,
}

impl Kajiya {
    // ANCHOR: kajiya_trace
    /// Radiance arriving along `ray`, whose origin is a vertex with `depth` bounces behind it.
    pub fn trace(&self, ray: &Ray, scene: &Scene, sampler: &mut Sampler, depth: u32) -> Rgb {
        // EXERCISE: kajiya_trace
        let Some(hit) = scene.intersect(ray) else {
            return scene.env_le(ray.d);
        };
        let wo = -ray.d.normalize();
        let le = scene.le(&hit, wo);
        if depth == self.max_depth {
            return le;
        }
        let u_lobe = sampler.next_1d();
        let Some(s) = scene.bsdf(&hit).sample(wo, u_lobe, sampler.next_2d()) else {
            return le;
        };
        le + s.weight * self.trace(&hit.spawn_ray(s.wi), scene, sampler, depth + 1)
        // EXERCISE_END
    }
    // ANCHOR_END: kajiya_trace
}

impl Integrator for Kajiya {
    fn name(&self) -> String {
        format!("kajiya-d{}", self.max_depth)
    }

    fn li(&self, ray: &Ray, scene: &Scene, sampler: &mut Sampler) -> Rgb {
        self.trace(ray, scene, sampler, 0)
    }
}
