//! The direct-lighting integrator: emission seen by the camera plus one bounce of direct light.

use crate::shading::ShadingPoint;
use crate::strategy::Strategy;
use pt_core::light_sampler::LightSampler;
use pt_core::{Integrator, Ray, Rgb, Sampler, Scene};

/// Direct lighting with a chosen estimator:
///
/// ```text
/// L(x, wo) = Le(x, wo) + (1/N) sum_{j=1..N} estimate_j(Lr(x, wo))
/// ```
///
/// at the first surface `x` the camera ray hits (the environment if it hits nothing).
#[derive(Clone, Debug)]
pub struct DirectLighting {
    /// The estimator of reflected direct light.
    pub strategy: Strategy,
    /// Estimator samples per camera sample, `N`.
    pub samples: u32,
    /// How light-sampling strategies choose a light.
    pub lights: LightSampler,
}

impl Integrator for DirectLighting {
    fn name(&self) -> String {
        format!("mc-estimator-{}", self.strategy.name())
    }

    fn li(&self, ray: &Ray, scene: &Scene, sampler: &mut Sampler) -> Rgb {
        let Some(hit) = scene.intersect(ray) else {
            return scene.env_le(ray.d);
        };
        let wo = -ray.d.normalize();
        let le = scene.le(&hit, wo);
        let sp = ShadingPoint::new(scene, hit, wo);
        let mut lr = Rgb::BLACK;
        for _ in 0..self.samples {
            lr += self.strategy.estimate(scene, &self.lights, &sp, sampler);
        }
        le + lr / self.samples.max(1) as f32
    }
}
