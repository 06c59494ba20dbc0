//! The direct-lighting strategies by name, and the MIS heuristics.

use crate::estimators;
use crate::shading::ShadingPoint;
use pt_core::light::LightSampling;
use pt_core::light_sampler::LightSampler;
use pt_core::sampling::{balance_heuristic, power_heuristic};
use pt_core::{Rgb, Sampler, Scene};

/// How MIS weights two strategies.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Heuristic {
    /// `w_f = p_f / (p_f + p_g)`.
    Balance,
    /// `w_f = p_f^2 / (p_f^2 + p_g^2)`.
    #[default]
    Power,
}

impl Heuristic {
    /// The weight of a sample from the strategy with density `p_f` against `p_g`.
    pub fn weight(self, p_f: f32, p_g: f32) -> f32 {
        match self {
            Heuristic::Balance => balance_heuristic(p_f, p_g),
            Heuristic::Power => power_heuristic(p_f, p_g),
        }
    }
}

/// A way to estimate reflected direct light.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Strategy {
    /// Uniform directions on the hemisphere.
    Uniform,
    /// Cosine-weighted directions.
    Cosine,
    /// Directions from the BSDF.
    Bsdf,
    /// A light chosen by the light sampler, a point on it by area.
    LightArea,
    /// A light chosen by the light sampler; spheres sampled by the cone they subtend.
    LightSolidAngle,
    /// The environment alone, by its importance map.
    Env,
    /// Light sampling (solid angle) and BSDF sampling combined by MIS.
    Mis(Heuristic),
}

impl Strategy {
    /// Command-line names, in the order of the lecture.
    pub const NAMES: [&'static str; 7] = [
        "uniform",
        "cosine",
        "bsdf",
        "light-area",
        "light-solid-angle",
        "env",
        "mis",
    ];

    /// The strategy called `name`, with MIS heuristic `heuristic` where it applies.
    pub fn from_name(name: &str, heuristic: Heuristic) -> Option<Self> {
        Some(match name {
            "uniform" => Strategy::Uniform,
            "cosine" => Strategy::Cosine,
            "bsdf" => Strategy::Bsdf,
            "light-area" => Strategy::LightArea,
            "light-solid-angle" => Strategy::LightSolidAngle,
            "env" => Strategy::Env,
            "mis" => Strategy::Mis(heuristic),
            _ => return None,
        })
    }

    /// The command-line name.
    pub fn name(&self) -> &'static str {
        match self {
            Strategy::Uniform => "uniform",
            Strategy::Cosine => "cosine",
            Strategy::Bsdf => "bsdf",
            Strategy::LightArea => "light-area",
            Strategy::LightSolidAngle => "light-solid-angle",
            Strategy::Env => "env",
            Strategy::Mis(_) => "mis",
        }
    }

    /// One sample of reflected direct light at `sp`; light-sampling strategies choose their
    /// light with `lights`.
    #[inline]
    pub fn estimate(
        &self,
        scene: &Scene,
        lights: &LightSampler,
        sp: &ShadingPoint,
        sampler: &mut Sampler,
    ) -> Rgb {
        match *self {
            Strategy::Uniform => estimators::uniform_hemisphere(scene, sp, sampler),
            Strategy::Cosine => estimators::cosine_hemisphere(scene, sp, sampler),
            Strategy::Bsdf => estimators::bsdf_sampling(scene, sp, sampler),
            Strategy::LightArea => {
                estimators::light_sampling(scene, lights, sp, LightSampling::Area, sampler)
            }
            Strategy::LightSolidAngle => {
                estimators::light_sampling(scene, lights, sp, LightSampling::SolidAngle, sampler)
            }
            Strategy::Env => estimators::environment(scene, sp, sampler),
            Strategy::Mis(heuristic) => estimators::mis(scene, lights, sp, heuristic, sampler),
        }
    }
}
