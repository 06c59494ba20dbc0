//! A scene ready to render: primitives in BVH order, materials, lights, camera.

mod builder;
mod light_sampling;
pub mod placement;

pub use builder::{Emission, MaterialId, SceneBuilder};
pub use placement::{Placement, PlacementError};

use crate::aabb::Aabb;
use crate::bvh::Bvh;
use crate::camera::CameraDesc;
use crate::color::Rgb;
use crate::filter::Filter;
use crate::flat::FlatList;
use crate::light::{Environment, Light, LightPoint};
use crate::material::{Bsdf, Material};
use crate::params::depth_name;
use crate::ray::{Ray, offset_origin};
use crate::shape::{self, Shape, ShapeConstants};
use crate::stats;
use glam::{Vec2, Vec3};

/// Marks "no light" / "no attributes" in the `u32` index fields of [`Primitive`].
pub const NONE: u32 = u32::MAX;

/// A shape with its material, its light (if it emits) and its per-vertex attributes.
#[derive(Clone, Copy, Debug)]
pub struct Primitive {
    /// The geometry, in world space.
    pub shape: Shape,
    /// Index into [`Scene::materials`].
    pub material: u32,
    /// Index into [`Scene::lights`], or [`NONE`].
    pub light: u32,
    /// Index into the scene's vertex normals, or [`NONE`].
    pub normals: u32,
    /// Index into the scene's vertex texture coordinates, or [`NONE`].
    pub uvs: u32,
}

/// A ray-surface intersection with everything shading needs.
#[derive(Clone, Copy, Debug)]
pub struct Hit {
    /// Ray parameter of the hit.
    pub t: f32,
    /// Position.
    pub p: Vec3,
    /// Unit geometric normal on the shape's front side.
    pub ng: Vec3,
    /// Unit shading normal, in the same hemisphere as `ng`.
    pub ns: Vec3,
    /// Surface coordinates: a mesh's texture coordinates where it has them, else the
    /// shape's own parameterisation; zero on a sphere whose material has no texture
    /// (nothing reads them there, and they cost an `atan2` and an `acos`).
    pub uv: Vec2,
    /// Bound on the absolute floating-point error of `p`.
    pub error: f32,
    /// Index of the primitive hit.
    pub prim: u32,
    /// Index of its material.
    pub material: u32,
    /// Index of its light, or [`NONE`].
    pub light: u32,
}

impl Hit {
    /// A ray leaving the surface in direction `w`, from an origin offset so that it cannot
    /// hit this surface again.
    pub fn spawn_ray(&self, w: Vec3) -> Ray {
        Ray::new(offset_origin(self.p, self.ng, self.error, w), w)
    }

    /// A shadow ray from this surface to the light point `target`: it reports occlusion by
    /// anything strictly between the two surfaces.
    pub fn spawn_ray_to(&self, target: &LightPoint) -> Ray {
        let d0 = target.p - self.p;
        let o = offset_origin(self.p, self.ng, self.error, d0);
        let end = if target.n == Vec3::ZERO {
            target.p
        } else {
            offset_origin(target.p, target.n, target.error, -d0)
        };
        Ray {
            o,
            d: end - o,
            t_max: 1.0 - 1e-4,
        }
    }

    /// The light this hit emits, if any.
    pub fn light_index(&self) -> Option<usize> {
        (self.light != NONE).then_some(self.light as usize)
    }
}

/// What a scene contains, so integrators can skip work it does not need.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SceneFeatures {
    /// Number of emitting primitives.
    pub area_lights: usize,
    /// Number of point and spot lights (the delta lights).
    pub point_lights: usize,
    /// Whether an environment emits.
    pub environment: bool,
    /// Whether any material is a delta BSDF (mirror or glass).
    pub delta_bsdfs: bool,
    /// Whether any material transmits light.
    pub transmission: bool,
    /// Total number of lights (area + point + environment).
    pub light_count: usize,
}

impl SceneFeatures {
    /// True if anything emits light.
    pub fn has_emitters(&self) -> bool {
        self.light_count > 0
    }
}

/// Defaults a scene suggests for rendering it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RenderDefaults {
    /// Image width in pixels.
    pub width: u32,
    /// Image height in pixels.
    pub height: u32,
    /// Samples per pixel.
    pub spp: u32,
    /// Maximum path depth (bounces, [`UNLIMITED`](crate::params::UNLIMITED) for no cap), if the scene asks for one;
    /// otherwise each stage's default applies.
    pub max_depth: Option<u32>,
    /// The depth (bounces) from which Russian roulette may end paths, if the scene asks
    /// (Mitsuba's `rr_depth`); suggested to stages as their `rr-min-depth`.
    pub rr_min_depth: Option<u32>,
    /// Values the scene suggests for other stage parameters (name without `--`, value),
    /// e.g. `("ambient", "constant")` for Whitted's ambient term; a stage without a
    /// parameter of that name, or whose parameter refuses the value, ignores it.
    pub params: &'static [(&'static str, &'static str)],
}

impl Default for RenderDefaults {
    /// 256 x 256 at 64 spp, no depth and no other parameters of its own.
    fn default() -> Self {
        RenderDefaults {
            width: 256,
            height: 256,
            spp: 64,
            max_depth: None,
            rr_min_depth: None,
            params: &[],
        }
    }
}

impl RenderDefaults {
    /// The stage parameters the scene suggests values for (name, value), for
    /// [`Params::parse`](crate::params::Params::parse): `max-depth` (a number of bounces or
    /// `unlimited`), `rr-min-depth`, then [`Self::params`]. A stage without such a parameter,
    /// or whose parameter refuses the value, ignores it.
    pub fn suggestions(&self) -> Vec<(&'static str, String)> {
        let max_depth = self.max_depth.map(|d| ("max-depth", depth_name(d)));
        let rr = self.rr_min_depth.map(|d| ("rr-min-depth", d.to_string()));
        max_depth
            .into_iter()
            .chain(rr)
            .chain(self.params.iter().map(|&(n, v)| (n, v.to_string())))
            .collect()
    }
}

/// A scene ready to render.
#[derive(Clone, Debug)]
pub struct Scene {
    /// Name (built-in name or file stem).
    pub name: String,
    /// Primitives, in BVH leaf order.
    pub prims: Vec<Primitive>,
    /// Vertex normals of mesh triangles, referenced by [`Primitive::normals`].
    pub vertex_normals: Vec<[Vec3; 3]>,
    /// Vertex texture coordinates of mesh triangles, referenced by [`Primitive::uvs`].
    pub vertex_uvs: Vec<[Vec2; 3]>,
    /// Materials, referenced by [`Primitive::material`].
    pub materials: Vec<Material>,
    /// All lights; area lights reference their primitive.
    pub lights: Vec<Light>,
    /// Index of the environment in `lights`, if any.
    pub environment: Option<usize>,
    /// Camera.
    pub camera: CameraDesc,
    /// The pixel reconstruction filter the film positions are drawn from.
    pub filter: Filter,
    /// Suggested render settings.
    pub defaults: RenderDefaults,
    /// Summary of contents.
    pub features: SceneFeatures,
    /// Per primitive, what its surface points need of its shape alone.
    constants: Vec<ShapeConstants>,
    /// The primitive list that replaces BVH traversal in scenes of at most
    /// [`MAX_PRIMS`](crate::flat::MAX_PRIMS) primitives.
    flat: Option<FlatList>,
    /// The BVH (which also defines the primitive order, flat list or not).
    bvh: Bvh,
    bounds: Aabb,
}

impl Scene {
    /// The closest intersection of `ray` with `0 < t < ray.t_max`.
    #[inline]
    pub fn intersect(&self, ray: &Ray) -> Option<Hit> {
        stats::count_closest();
        let (k, h) = match &self.flat {
            Some(list) => list.intersect(ray)?,
            None => {
                let mut r = *ray;
                let mut best = None;
                self.bvh.traverse(&mut r, false, |k, r| {
                    if let Some(h) = self.prims[k].shape.intersect(r) {
                        r.t_max = h.t;
                        best = Some((k, h));
                        true
                    } else {
                        false
                    }
                });
                best?
            }
        };
        Some(self.make_hit(ray, k, &h))
    }

    /// True if anything blocks `ray` before `ray.t_max` (an any-hit query).
    #[inline]
    pub fn occluded(&self, ray: &Ray) -> bool {
        stats::count_shadow();
        if let Some(list) = &self.flat {
            return list.occluded(ray);
        }
        let mut r = *ray;
        self.bvh.traverse(&mut r, true, |k, r| {
            self.prims[k].shape.intersect(r).is_some()
        })
    }

    /// The intersection of `ray` with primitive `k` only (brute-force reference for tests).
    pub fn intersect_prim(&self, ray: &Ray, k: usize) -> Option<Hit> {
        let h = self.prims[k].shape.intersect(ray)?;
        Some(self.make_hit(ray, k, &h))
    }

    fn make_hit(&self, ray: &Ray, k: usize, h: &shape::ShapeHit) -> Hit {
        let prim = &self.prims[k];
        let c = &self.constants[k];
        let sp = if self.materials[prim.material as usize].is_textured() {
            prim.shape.surface_point_with(c, ray, h)
        } else {
            prim.shape.surface_point_untextured(c, ray, h)
        };
        let (mut ng, mut ns) = (sp.n, sp.n);
        if prim.normals != NONE {
            let [n0, n1, n2] = self.vertex_normals[prim.normals as usize];
            let n = (n0 * (1.0 - h.uv.x - h.uv.y) + n1 * h.uv.x + n2 * h.uv.y).normalize_or_zero();
            if n != Vec3::ZERO {
                // The mesh's normals define its front side.
                if n.dot(ng) < 0.0 {
                    ng = -ng;
                }
                ns = n;
            }
        }
        if !ns.is_finite() || ns == Vec3::ZERO {
            ns = ng;
        }
        let uv = if prim.uvs == NONE {
            sp.uv
        } else {
            let [t0, t1, t2] = self.vertex_uvs[prim.uvs as usize];
            t0 * (1.0 - h.uv.x - h.uv.y) + t1 * h.uv.x + t2 * h.uv.y
        };
        Hit {
            t: h.t,
            p: sp.p,
            ng,
            ns,
            uv,
            error: sp.error,
            prim: k as u32,
            material: prim.material,
            light: prim.light,
        }
    }

    /// The BSDF at a hit.
    pub fn bsdf(&self, hit: &Hit) -> Bsdf {
        self.materials[hit.material as usize].bsdf(hit.ns, hit.uv)
    }

    /// The material at a hit.
    pub fn material(&self, hit: &Hit) -> &Material {
        &self.materials[hit.material as usize]
    }

    /// Radiance `Le` emitted from the hit point towards `wo` (unit, pointing away from the
    /// surface).
    pub fn le(&self, hit: &Hit, wo: Vec3) -> Rgb {
        match hit.light_index().map(|i| &self.lights[i]) {
            Some(Light::Area { le, two_sided, .. }) if *two_sided || hit.ng.dot(wo) > 0.0 => *le,
            _ => Rgb::BLACK,
        }
    }

    /// Radiance of the environment seen looking in direction `w` (black without one).
    pub fn env_le(&self, w: Vec3) -> Rgb {
        match self.environment() {
            Some(env) => env.le(w),
            None => Rgb::BLACK,
        }
    }

    /// The environment, if any.
    pub fn environment(&self) -> Option<&Environment> {
        self.environment.map(|i| match &self.lights[i] {
            Light::Environment(e) => e,
            _ => unreachable!("environment index points at an environment"),
        })
    }

    /// Bounding box of all primitives.
    pub fn bounds(&self) -> Aabb {
        self.bounds
    }

    /// Radius of the bounding sphere of the primitives (at least 1e-6).
    pub fn radius(&self) -> f32 {
        (0.5 * self.bounds.extent().length()).max(1e-6)
    }

    /// Number of BVH nodes (for statistics).
    pub fn bvh_nodes(&self) -> usize {
        self.bvh.node_count()
    }

    /// Whether rays test every primitive of a flat list instead of traversing the BVH (in
    /// scenes of at most [`MAX_PRIMS`](crate::flat::MAX_PRIMS) primitives).
    pub fn uses_flat_list(&self) -> bool {
        self.flat.is_some()
    }

    /// The constants of primitive `k`'s shape ([`Shape::constants`]), computed when the
    /// scene was built.
    #[inline]
    pub fn shape_constants(&self, k: usize) -> &ShapeConstants {
        &self.constants[k]
    }
}

#[cfg(test)]
mod tests {
    use super::{RenderDefaults, SceneBuilder};
    use crate::camera::CameraDesc;
    use crate::color::Rgb;
    use crate::light::{LightSampling, Spot};
    use crate::params::UNLIMITED;
    use glam::{Vec2, Vec3};

    /// A spot light is sampled like a point light within its cone (intensity times falloff
    /// over distance squared, a delta sample) and gives nothing outside it.
    #[test]
    fn spot_lights_light_their_cone_only() {
        let camera = CameraDesc {
            from: Vec3::Z,
            to: Vec3::ZERO,
            up: Vec3::Y,
            fov_deg: 40.0,
            lens_radius: 0.0,
            focus_distance: 1.0,
        };
        let mut b = SceneBuilder::new("spot", camera);
        b.spot_light(Spot {
            position: Vec3::new(0.0, 2.0, 0.0),
            axis: Vec3::NEG_Y,
            intensity: Rgb::splat(8.0),
            cutoff: 0.5,
            beam: 0.3,
        });
        let s = b.build();
        assert!(s.lights[0].is_delta() && s.features.point_lights == 1);
        let below = s
            .sample_light(0, Vec3::ZERO, Vec2::ZERO, LightSampling::Area)
            .expect("inside the beam");
        assert!(below.delta && below.pdf == 1.0 && below.li == Rgb::splat(2.0));
        assert!((below.wi - Vec3::Y).length() < 1e-6);
        let outside = Vec3::new(2.0, 0.0, 0.0);
        assert!(
            s.sample_light(0, outside, Vec2::ZERO, LightSampling::Area)
                .is_none()
        );
    }

    /// An unlimited depth is suggested as `unlimited` (the number would be refused), and a
    /// Russian-roulette depth as `rr-min-depth`.
    #[test]
    fn suggestions_name_depths_as_stages_take_them() {
        let d = RenderDefaults {
            max_depth: Some(UNLIMITED),
            rr_min_depth: Some(4),
            ..RenderDefaults::default()
        };
        assert_eq!(
            d.suggestions(),
            [
                ("max-depth", "unlimited".to_string()),
                ("rr-min-depth", "4".to_string())
            ]
        );
        assert!(RenderDefaults::default().suggestions().is_empty());
    }
}
