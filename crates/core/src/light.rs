//! Emitters: area lights, point lights and environments.

use crate::color::Rgb;
use crate::envmap::EnvironmentMap;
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
    /// A radiance image around the scene.
    Map(Box<EnvironmentMap>),
}

impl Environment {
    /// Radiance arriving along `-w`, i.e. seen when looking in direction `w`.
    pub fn le(&self, w: Vec3) -> Rgb {
        match self {
            Environment::Constant { le } => *le,
            Environment::Sky(sky) => sky.le(w),
            Environment::Map(map) => map.le(w),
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
            Environment::Map(map) => map.sample(u),
        }
    }

    /// Density of [`Environment::sample`] for direction `w`.
    pub fn pdf(&self, w: Vec3) -> f32 {
        match self {
            Environment::Constant { .. } => sampling::square_to_uniform_sphere_pdf(),
            Environment::Sky(sky) => sky.pdf(w),
            Environment::Map(map) => map.pdf(w),
        }
    }

    /// Mean radiance over all directions.
    pub fn average(&self) -> Rgb {
        match self {
            Environment::Constant { le } => *le,
            Environment::Sky(sky) => sky.average(),
            Environment::Map(map) => map.average(),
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
    /// A spot light (Mitsuba's `spot`): a point light whose intensity falls off linearly in
    /// angle from `beam` to `cutoff` around its axis, and is zero beyond (a delta light).
    Spot(Spot),
    /// The scene's environment.
    Environment(Environment),
}

/// A spot light's position, axis and cone.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Spot {
    /// Position.
    pub position: Vec3,
    /// Unit direction of the cone's axis.
    pub axis: Vec3,
    /// Radiant intensity on the axis (W/sr per channel).
    pub intensity: Rgb,
    /// Half-angle of the cone beyond which nothing is emitted, in radians.
    pub cutoff: f32,
    /// Half-angle within which the full intensity is emitted, in radians (at most `cutoff`).
    pub beam: f32,
}

impl Spot {
    /// The fraction of the axis intensity emitted in unit direction `w` (from the light):
    /// 1 within `beam`, falling linearly in angle to 0 at `cutoff`.
    pub fn falloff(&self, w: Vec3) -> f32 {
        let cos_theta = w.dot(self.axis);
        if cos_theta <= self.cutoff.cos() {
            0.0
        } else if cos_theta >= self.beam.cos() {
            1.0
        } else {
            ((self.cutoff - cos_theta.clamp(-1.0, 1.0).acos()) / (self.cutoff - self.beam))
                .clamp(0.0, 1.0)
        }
    }

    /// Power per unit intensity, `integral falloff d omega`
    /// `= 2 pi (1 - (sin c - sin b) / (c - b))` for cutoff `c` and beam `b`
    /// (`2 pi (1 - cos c)` when they are equal).
    pub fn solid_angle(&self) -> f32 {
        let (c, b) = (self.cutoff, self.beam);
        if c - b < 1e-6 {
            2.0 * PI * (1.0 - c.cos())
        } else {
            2.0 * PI * (1.0 - (c.sin() - b.sin()) / (c - b))
        }
    }
}

impl Light {
    /// Radiant power (averaged over channels), for light selection proportional to power.
    /// `scene_radius` bounds the scene, for the power an environment delivers into it.
    ///
    /// In f64: the power of a bright, large light (radiance 1e30 on 1e10 m^2) is not an f32.
    pub fn power(&self, area: f32, scene_radius: f32) -> f64 {
        let pi = std::f64::consts::PI;
        match self {
            Light::Area { le, two_sided, .. } => {
                pi * area as f64 * le.average() as f64 * if *two_sided { 2.0 } else { 1.0 }
            }
            Light::Point { intensity, .. } => 4.0 * pi * intensity.average() as f64,
            Light::Spot(spot) => spot.solid_angle() as f64 * spot.intensity.average() as f64,
            Light::Environment(env) => {
                let r = scene_radius as f64;
                pi * r * r * pi * env.average().average() as f64
            }
        }
    }

    /// True for lights that no ray can hit (point and spot lights).
    pub fn is_delta(&self) -> bool {
        matches!(self, Light::Point { .. } | Light::Spot(_))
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
    /// Radiance arriving along `wi` (for a point or spot light: intensity / distance^2).
    pub li: Rgb,
    /// Density of `wi` in solid angle (1 for delta lights); light selection not included.
    pub pdf: f32,
    /// The point on the light (for environments: `None`).
    pub point: Option<LightPoint>,
    /// True for point and spot lights.
    pub delta: bool,
}

/// The position of a light sample, for the shadow ray.
#[derive(Clone, Copy, Debug)]
pub struct LightPoint {
    /// Position.
    pub p: Vec3,
    /// Unit surface normal at `p` (zero for point and spot lights).
    pub n: Vec3,
    /// Error bound of `p`.
    pub error: f32,
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The falloff is 1 within the beam, linear in angle to 0 at the cutoff; its integral
    /// over the sphere (midpoint rule in theta) is `solid_angle`.
    #[test]
    fn spot_falloff_and_its_integral() {
        let spot = Spot {
            position: Vec3::ZERO,
            axis: Vec3::Z,
            intensity: Rgb::WHITE,
            cutoff: 0.5,
            beam: 0.3,
        };
        let at = |theta: f32| spot.falloff(Vec3::new(theta.sin(), 0.0, theta.cos()));
        assert_eq!((at(0.0), at(0.29), at(0.51)), (1.0, 1.0, 0.0));
        assert!((at(0.4) - 0.5).abs() < 1e-5);
        let n = 100_000;
        let integral: f64 = (0..n)
            .map(|i| {
                let theta = (i as f64 + 0.5) / n as f64 * std::f64::consts::PI;
                f64::from(at(theta as f32)) * theta.sin() * std::f64::consts::PI / n as f64
            })
            .sum::<f64>()
            * 2.0
            * std::f64::consts::PI;
        assert!(
            (integral - f64::from(spot.solid_angle())).abs() < 1e-4,
            "{integral}"
        );
        let hard = Spot { beam: 0.5, ..spot };
        assert!((hard.solid_angle() - 2.0 * PI * (1.0 - 0.5f32.cos())).abs() < 1e-6);
    }
}
