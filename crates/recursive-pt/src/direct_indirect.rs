//! The direct + indirect split of incident light.

use whitted::mc_estimator::Strategy;
use whitted::pt_core::light::LightSelect;
use whitted::pt_core::light_sampler::LightSampler;
use whitted::pt_core::{Integrator, Ray, Rgb, Sampler, Scene};

// ANCHOR: emission_rule
/// When a vertex reached by an indirect ray counts the light it emits.
///
/// Direct lighting already accounts for light reached after a non-specular bounce, so that
/// emission must not be counted again. After a mirror or glass bounce, however, direct
/// lighting found nothing (a delta BSDF has no density for light sampling to hit), so the
/// emission seen through it must be counted, or lights seen in mirrors go black.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum EmissionRule {
    /// The lecture's first version, `depth == 0`: only camera rays count emission. Loses
    /// every light seen through mirrors and glass.
    CameraOnly,
    /// Camera rays and rays leaving a delta (specular) bounce count emission: correct.
    #[default]
    CameraAndSpecular,
}
// ANCHOR_END: emission_rule

/// Direct plus indirect:
///
/// ```text
/// L(x, wo) = [counted] Le(x, wo) + Ld(x, wo) + Li(x, wo)
/// Ld ≈ stage 1's estimator of reflected direct light (light sampling by default)
/// Li ≈ fr(x, wi -> wo) L_no_emission(x', -wi) |cos(theta_i)| / p_bsdf(wi)
/// ```
///
/// where the recursion for `Li` leaves out the emission of `x'` (it is in `Ld`) unless the
/// [`EmissionRule`] says it must be counted.
#[derive(Clone, Debug)]
pub struct DirectIndirect {
    /// Longest path kept, in bounces.
    pub max_depth: u32,
    /// Stage 1 estimator for the direct part.
    pub direct: Strategy,
    /// How the direct part chooses a light.
    pub lights: LightSampler,
    /// When indirect rays count emission.
    pub emission: EmissionRule,
}

impl DirectIndirect {
    /// The correct split for `scene` with light sampling (solid angle, lights chosen by
    /// power).
    pub fn new(scene: &Scene, max_depth: u32) -> Self {
        DirectIndirect {
            max_depth,
            direct: Strategy::LightSolidAngle,
            lights: LightSampler::new(scene, LightSelect::Power),
            emission: EmissionRule::CameraAndSpecular,
        }
    }

    // ANCHOR: direct_indirect_trace
    /// Radiance arriving along `ray` from a vertex with `depth` bounces behind it;
    /// `count_emission` says whether the surface hit counts its own emission.
    pub fn trace(
        &self,
        ray: &Ray,
        scene: &Scene,
        sampler: &mut Sampler,
        depth: u32,
        count_emission: bool,
    ) -> Rgb {
        // EXERCISE: direct_indirect_trace
        use whitted::mc_estimator::ShadingPoint;
        let Some(hit) = scene.intersect(ray) else {
            return if count_emission {
                scene.env_le(ray.d)
            } else {
                Rgb::BLACK
            };
        };
        let wo = -ray.d.normalize();
        let mut l = if count_emission {
            scene.le(&hit, wo)
        } else {
            Rgb::BLACK
        };
        if depth == self.max_depth {
            return l;
        }
        let sp = ShadingPoint::new(scene, hit, wo);
        // Direct light: paths of depth + 1 bounces ending on a light.
        if !sp.bsdf.is_delta() {
            l += self.direct.estimate(scene, &self.lights, &sp, sampler);
        }
        // Indirect light: one BSDF sample, recursively.
        let u_lobe = sampler.next_1d();
        let Some(s) = sp.bsdf.sample(wo, u_lobe, sampler.next_2d()) else {
            return l;
        };
        let count_next = match self.emission {
            EmissionRule::CameraOnly => false,
            EmissionRule::CameraAndSpecular => s.delta,
        };
        l + s.weight * self.trace(&hit.spawn_ray(s.wi), scene, sampler, depth + 1, count_next)
        // EXERCISE_END
    }
    // ANCHOR_END: direct_indirect_trace
}

impl Integrator for DirectIndirect {
    fn name(&self) -> String {
        let rule = match self.emission {
            EmissionRule::CameraOnly => "-camera-only",
            EmissionRule::CameraAndSpecular => "",
        };
        format!("direct-indirect-d{}{rule}", self.max_depth)
    }

    fn li(&self, ray: &Ray, scene: &Scene, sampler: &mut Sampler) -> Rgb {
        self.trace(ray, scene, sampler, 0, true)
    }
}
