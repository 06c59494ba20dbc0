//! Sampling a given light from a point, and the density of that sampling: what light sampling
//! and MIS ask of a scene once a [`LightSampler`](crate::light_sampler::LightSampler) has
//! chosen the light.

use super::{Hit, Scene};
use crate::light::{Light, LightPoint, LightSample, LightSampling};
use crate::sampling;
use crate::shape::{self, Shape};
use glam::{Vec2, Vec3};

impl Scene {
    /// Samples light `i` as seen from `p`: a direction, the radiance arriving along it, and
    /// its density in solid angle (selection not included).
    pub fn sample_light(
        &self,
        i: usize,
        p: Vec3,
        u: Vec2,
        how: LightSampling,
    ) -> Option<LightSample> {
        match &self.lights[i] {
            Light::Point {
                position,
                intensity,
            } => {
                let d = *position - p;
                let dist_sq = d.length_squared();
                if dist_sq == 0.0 {
                    return None;
                }
                Some(LightSample {
                    wi: d / dist_sq.sqrt(),
                    li: *intensity / dist_sq,
                    pdf: 1.0,
                    point: Some(LightPoint {
                        p: *position,
                        n: Vec3::ZERO,
                        error: 0.0,
                    }),
                    delta: true,
                })
            }
            Light::Spot(spot) => {
                let d = spot.position - p;
                let dist_sq = d.length_squared();
                let wi = d / dist_sq.sqrt();
                let falloff = spot.falloff(-wi);
                if !(dist_sq > 0.0 && falloff > 0.0) {
                    return None;
                }
                Some(LightSample {
                    wi,
                    li: spot.intensity * (falloff / dist_sq),
                    pdf: 1.0,
                    point: Some(LightPoint {
                        p: spot.position,
                        n: Vec3::ZERO,
                        error: 0.0,
                    }),
                    delta: true,
                })
            }
            Light::Environment(env) => {
                let (wi, pdf) = env.sample(u)?;
                Some(LightSample {
                    wi,
                    li: env.le(wi),
                    pdf,
                    point: None,
                    delta: false,
                })
            }
            Light::Area {
                prim,
                le,
                two_sided,
            } => {
                let shape = &self.prims[*prim as usize].shape;
                let c = self.shape_constants(*prim as usize);
                let (point, pdf_solid_angle) = match (how, shape) {
                    (LightSampling::SolidAngle, Shape::Sphere { center, radius }) => {
                        match shape::sample_sphere_cone(*center, *radius, p, u) {
                            Some(s) => (s.value, Some(s.pdf)),
                            None => (shape.sample_area_with(c, u).value, None),
                        }
                    }
                    _ => (shape.sample_area_with(c, u).value, None),
                };
                let (wi, dist_sq) = unit_and_length_squared(point.p - p)?;
                if !two_sided && point.n.dot(-wi) <= 0.0 {
                    return None;
                }
                let pdf = pdf_solid_angle.unwrap_or_else(|| {
                    sampling::area_to_solid_angle(c.inv_area, dist_sq, point.n, wi)
                });
                if !(pdf > 0.0 && pdf.is_finite()) {
                    return None;
                }
                Some(LightSample {
                    wi,
                    li: *le,
                    pdf,
                    point: Some(LightPoint {
                        p: point.p,
                        n: point.n,
                        error: point.error,
                    }),
                    delta: false,
                })
            }
        }
    }

    /// Density in solid angle with which [`Scene::sample_light`] would sample the direction
    /// from `p` to `hit` on light `i` (for MIS after a BSDF sample hit it).
    pub fn light_pdf(&self, i: usize, p: Vec3, hit: &Hit, how: LightSampling) -> f32 {
        match &self.lights[i] {
            Light::Point { .. } | Light::Spot(_) => 0.0,
            Light::Environment(_) => 0.0,
            Light::Area { prim, .. } => {
                let shape = &self.prims[*prim as usize].shape;
                if let (LightSampling::SolidAngle, Shape::Sphere { center, radius }) = (how, shape)
                    && let Some(pdf) = shape::sphere_cone_pdf(*center, *radius, p)
                {
                    return pdf;
                }
                let Some((wi, dist_sq)) = unit_and_length_squared(hit.p - p) else {
                    return 0.0;
                };
                let inv_area = self.shape_constants(*prim as usize).inv_area;
                sampling::area_to_solid_angle(inv_area, dist_sq, hit.ng, wi)
            }
        }
    }

    /// Radiant power of light `i` (see [`Light::power`]): what choosing lights by power
    /// weighs them by.
    pub fn light_power(&self, i: usize) -> f64 {
        let light = &self.lights[i];
        let area = match light {
            Light::Area { prim, .. } => self.prims[*prim as usize].shape.area(),
            _ => 0.0,
        };
        light.power(area, self.radius())
    }

    /// Density in solid angle with which the environment would be sampled in direction `w`.
    pub fn env_pdf(&self, w: Vec3) -> f32 {
        self.environment().map_or(0.0, |e| e.pdf(w))
    }
}

/// The unit vector along `d` and `|d|^2`, or `None` for `d = 0`. `d` is divided by its
/// largest component before it is normalised, so that the direction is unit length even
/// where `|d|^2` is subnormal or overflows (a light of radius 1e-21, or one 1e20 away).
fn unit_and_length_squared(d: Vec3) -> Option<(Vec3, f32)> {
    let largest = d.abs().max_element();
    if !(largest > 0.0 && largest.is_finite()) {
        return None;
    }
    let scaled = d / largest;
    let length = scaled.length();
    let dist = length * largest;
    Some((scaled / length, dist * dist))
}
