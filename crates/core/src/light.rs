//! Emitters: area lights, point lights and environments.

use crate::color::Rgb;
use crate::sampling;
use crate::sky::Sky;
use glam::{Vec2, Vec3};
use std::f32::consts::PI;

/// Light arriving from infinitely far away, in every direction.
#[derive(Clone, Debug)]
pub enum Environment {
    /// The same radiance from every direction.
    Constant {
        /// Radiance.
        le: Rgb,
    },
    /// The procedural sky with a sun (boxed: the tabulated map is large).
    Sky(Box<Sky>),
}

impl Environment {
    /// Radiance arriving along `-w`, i.e. seen when looking in direction `w`.
    pub fn le(&self, w: Vec3) -> Rgb {
        match self {
            Environment::Constant { le } => *le,
            Environment::Sky(sky) => sky.le(w),
        }
    }

    /// Samples a direction towards the environment; returns it and its density in solid angle.
    pub fn sample(&self, u: Vec2) -> Option<(Vec3, f32)> {
        match self {
            Environment::Constant { .. } => Some((
                sampling::square_to_uniform_sphere(u),
                sampling::square_to_uniform_sphere_pdf(),
            )),
            Environment::Sky(sky) => sky.sample(u),
        }
    }

    /// Density of [`Environment::sample`] for direction `w`.
    pub fn pdf(&self, w: Vec3) -> f32 {
        match self {
            Environment::Constant { .. } => sampling::square_to_uniform_sphere_pdf(),
            Environment::Sky(sky) => sky.pdf(w),
        }
    }

    /// Mean radiance over all directions.
    pub fn average(&self) -> Rgb {
        match self {
            Environment::Constant { le } => *le,
            Environment::Sky(sky) => sky.average(),
        }
    }
}

/// One light source of a scene.
#[derive(Clone, Debug)]
pub enum Light {
    /// An emitting primitive with uniform radiance `le`.
    Area {
        /// Index of the primitive in `Scene::prims`.
        prim: u32,
        /// Emitted radiance.
        le: Rgb,
        /// Emit from the back side too (otherwise only along the geometric normal).
        two_sided: bool,
    },
    /// An isotropic point light (a delta light: only light sampling can find it).
    Point {
        /// Position.
        position: Vec3,
        /// Radiant intensity (W/sr per channel).
        intensity: Rgb,
    },
    /// The scene's environment.
    Environment(Environment),
}

impl Light {
    /// Radiant power (averaged over channels), for light selection proportional to power.
    /// `scene_radius` bounds the scene, for the power an environment delivers into it.
    pub fn power(&self, area: f32, scene_radius: f32) -> f32 {
        match self {
            Light::Area { le, two_sided, .. } => {
                PI * area * le.average() * if *two_sided { 2.0 } else { 1.0 }
            }
            Light::Point { intensity, .. } => 4.0 * PI * intensity.average(),
            Light::Environment(env) => {
                PI * scene_radius * scene_radius * PI * env.average().average()
            }
        }
    }

    /// True for lights that no ray can hit (point lights).
    pub fn is_delta(&self) -> bool {
        matches!(self, Light::Point { .. })
    }
}

/// How lights are chosen when one light is sampled per estimate.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum LightSelect {
    /// Every light with probability `1 / n`.
    Uniform,
    /// Proportionally to emitted power.
    #[default]
    Power,
}

/// How a point on an area light is sampled.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum LightSampling {
    /// Uniformly by area, the density converted to solid angle
    /// ([`area_to_solid_angle`](crate::sampling::area_to_solid_angle)).
    Area,
    /// Spheres: uniformly within the cone they subtend; other shapes: by area.
    #[default]
    SolidAngle,
}

/// A sampled point on a light, seen from a reference point.
#[derive(Clone, Copy, Debug)]
pub struct LightSample {
    /// Unit direction from the reference point towards the light.
    pub wi: Vec3,
    /// Radiance arriving along `wi` (for a point light: intensity / distance^2).
    pub li: Rgb,
    /// Density of `wi` in solid angle (1 for delta lights); light selection not included.
    pub pdf: f32,
    /// The point on the light (for environments: `None`).
    pub point: Option<LightPoint>,
    /// True for point lights.
    pub delta: bool,
}

/// The position of a light sample, for the shadow ray.
#[derive(Clone, Copy, Debug)]
pub struct LightPoint {
    /// Position.
    pub p: Vec3,
    /// Unit surface normal at `p` (zero for point lights).
    pub n: Vec3,
    /// Error bound of `p`.
    pub error: f32,
}
