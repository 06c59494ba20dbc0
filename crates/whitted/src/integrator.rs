//! The recursive Whitted integrator.

use mc_estimator::ShadingPoint;
use mc_estimator::estimators::light_sampling;
use mc_estimator::pt_core::glam::Vec3;
use mc_estimator::pt_core::light::LightSampling;
use mc_estimator::pt_core::light_sampler::LightSampler;
use mc_estimator::pt_core::material::Material;
use mc_estimator::pt_core::optics;
use mc_estimator::pt_core::{Hit, Integrator, Ray, Rgb, Sampler, Scene};

/// How glass splits a ray between reflection and refraction.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum GlassMode {
    /// Classic Whitted: trace both branches, weighted by `F` and `1 - F` (deterministic, but
    /// the number of rays doubles at every glass hit).
    #[default]
    Both,
    /// Trace one branch, chosen with probability `F` (reflection) or `1 - F` (refraction);
    /// the weights `F / F` and `(1 - F) / (1 - F)` cancel, leaving an unbiased estimate.
    Stochastic,
}

/// How the light of the environment reaches diffuse and glossy surfaces.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub enum Ambient {
    /// Sampled like any other light: shadow rays in random directions, so the sky casts
    /// shadows and the image is noisy.
    #[default]
    Sampled,
    /// Whitted's ambient term `ka Ia`: the surface's albedo (for metals, its reflectance at
    /// normal incidence) times this radiance, with no shadow ray and no noise; the
    /// environment is then not sampled as a light, and only rays that escape see it.
    Constant(Rgb),
}

/// Whitted's ray tracer.
///
/// ```text
/// L(x, wo) = Le(x, wo) + { R L(x, wr)                                   mirror
///                        { F L(x, wr) + (1 - F) / eta^2 L(x, wt)          glass
///                        { (1/M) sum_j fr Le G / p(p'_j) + ka La          otherwise
/// ```
///
/// where the last line is light sampling plus the ambient term of [`Ambient::Constant`]
/// (`ka` the albedo, `La` its radiance; 0 for [`Ambient::Sampled`]).
///
/// Depth counts bounces, as in every stage: the camera ray's hit has depth 0, and a hit at
/// depth `max_depth` returns only its emission, without light samples or further rays. So
/// `max_depth = 1` is direct lighting, and every further level allows one more mirror or
/// glass bounce before the light sample (which is itself the path's last bounce). `1 / eta^2`
/// is the change of radiance across the boundary (`eta` = index ratio in the direction light
/// travels).
#[derive(Clone, Debug)]
pub struct Whitted {
    /// Longest path kept, in bounces (the light sample included).
    pub max_depth: u32,
    /// Light samples `M` per diffuse or glossy hit (point lights are exact with one).
    pub light_samples: u32,
    /// Glass branching.
    pub glass: GlassMode,
    /// How the environment's light reaches diffuse and glossy surfaces.
    pub ambient: Ambient,
    /// How light sampling chooses a light (never the environment with
    /// [`Ambient::Constant`]: see [`LightSampler::by_power_without_environment`]).
    pub lights: LightSampler,
}

impl Whitted {
    // ANCHOR: whitted_trace
    /// Radiance arriving along `ray`, traced at recursion depth `depth`.
    pub fn trace(&self, ray: &Ray, scene: &Scene, sampler: &mut Sampler, depth: u32) -> Rgb {
        let Some(hit) = scene.intersect(ray) else {
            return scene.env_le(ray.d);
        };
        let wo = -ray.d.normalize();
        let le = scene.le(&hit, wo);
        if depth == self.max_depth {
            return le;
        }
        match *scene.material(&hit) {
            Material::Mirror { reflectance } => {
                let wr = optics::reflect(wo, hit.ns);
                le + reflectance * self.trace(&hit.spawn_ray(wr), scene, sampler, depth + 1)
            }
            Material::Dielectric { eta } => le + self.glass(&hit, wo, eta, scene, sampler, depth),
            _ => {
                let sp = ShadingPoint::new(scene, hit, wo);
                let mut lr = Rgb::BLACK;
                for _ in 0..self.light_samples {
                    lr += light_sampling(
                        scene,
                        &self.lights,
                        &sp,
                        LightSampling::SolidAngle,
                        sampler,
                    );
                }
                let ambient = match self.ambient {
                    Ambient::Sampled => Rgb::BLACK,
                    Ambient::Constant(la) => sp.bsdf.albedo() * la,
                };
                le + lr / self.light_samples.max(1) as f32 + ambient
            }
        }
    }
    // ANCHOR_END: whitted_trace

    // ANCHOR: whitted_glass
    /// Light leaving glass of index `eta` (inside over outside) towards `wo` at `hit`, a
    /// vertex at `depth`: the reflected and the transmitted light, each traced at `depth + 1`,
    /// weighted by the Fresnel reflectance `F` and by `(1 - F) / eta_rel^2`, where `eta_rel`
    /// is the index beyond the boundary over the index on `wo`'s side (both branches, or one
    /// chosen with probability `F`, as [`GlassMode`] says); under total internal reflection,
    /// only the reflected light.
    fn glass(
        &self,
        hit: &Hit,
        wo: Vec3,
        eta: f32,
        scene: &Scene,
        sampler: &mut Sampler,
        depth: u32,
    ) -> Rgb {
        // EXERCISE: whitted_glass
        // Entering when wo is on the side the normal points to (outside); the normal on wo's
        // side and the index ratio eta_t / eta_i follow from that.
        let entering = wo.dot(hit.ns) > 0.0;
        let (n, eta_rel) = if entering {
            (hit.ns, eta)
        } else {
            (-hit.ns, 1.0 / eta)
        };
        let f = optics::fresnel_dielectric(wo.dot(n), eta_rel);
        let wr = optics::reflect(wo, n);
        let reflected = |s: &mut Sampler| self.trace(&hit.spawn_ray(wr), scene, s, depth + 1);
        // Total internal reflection: no transmitted ray, and F = 1.
        let Some(wt) = optics::refract(wo, n, eta_rel) else {
            return reflected(sampler);
        };
        let transmitted = |s: &mut Sampler| {
            self.trace(&hit.spawn_ray(wt), scene, s, depth + 1) / (eta_rel * eta_rel)
        };
        match self.glass {
            GlassMode::Both => f * reflected(sampler) + (1.0 - f) * transmitted(sampler),
            GlassMode::Stochastic => {
                if sampler.next_1d() < f {
                    reflected(sampler)
                } else {
                    transmitted(sampler)
                }
            }
        }
        // EXERCISE_END
    }
    // ANCHOR_END: whitted_glass
}

impl Integrator for Whitted {
    fn name(&self) -> String {
        let mode = match self.glass {
            GlassMode::Both => "",
            GlassMode::Stochastic => "-stochastic",
        };
        format!("whitted-d{}{mode}", self.max_depth)
    }

    fn li(&self, ray: &Ray, scene: &Scene, sampler: &mut Sampler) -> Rgb {
        self.trace(ray, scene, sampler, 0)
    }
}
