//! A scene ready to render: primitives in BVH order, materials, lights, camera.

use crate::aabb::Aabb;
use crate::bvh::Bvh;
use crate::camera::CameraDesc;
use crate::color::Rgb;
use crate::distribution::Distribution1D;
use crate::light::{Environment, Light, LightPoint, LightSample, LightSampling, LightSelect};
use crate::material::{Bsdf, Material};
use crate::mesh::TriangleMesh;
use crate::ray::{Ray, offset_origin};
use crate::sampling;
use crate::shape::{self, Shape};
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
    /// Surface coordinates.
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
    /// Number of point lights.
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
    /// Maximum path depth (bounces).
    pub max_depth: u32,
}

impl Default for RenderDefaults {
    fn default() -> Self {
        RenderDefaults {
            width: 256,
            height: 256,
            spp: 64,
            max_depth: 8,
        }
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
    /// Materials, referenced by [`Primitive::material`].
    pub materials: Vec<Material>,
    /// All lights; area lights reference their primitive.
    pub lights: Vec<Light>,
    /// Index of the environment in `lights`, if any.
    pub environment: Option<usize>,
    /// Camera.
    pub camera: CameraDesc,
    /// Suggested render settings.
    pub defaults: RenderDefaults,
    /// Summary of contents.
    pub features: SceneFeatures,
    bvh: Bvh,
    bounds: Aabb,
    power: Option<Distribution1D>,
}

impl Scene {
    /// The closest intersection of `ray` with `0 < t < ray.t_max`.
    #[inline]
    pub fn intersect(&self, ray: &Ray) -> Option<Hit> {
        stats::count_closest();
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
        let (k, h) = best?;
        Some(self.make_hit(ray, k, &h))
    }

    /// True if anything blocks `ray` before `ray.t_max` (an any-hit query).
    #[inline]
    pub fn occluded(&self, ray: &Ray) -> bool {
        stats::count_shadow();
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
        let sp = prim.shape.surface_point(ray, h);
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
        Hit {
            t: h.t,
            p: sp.p,
            ng,
            ns,
            uv: sp.uv,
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

    /// Picks one light; returns its index, its selection probability and `u` remapped to
    /// `[0, 1)`. `None` if the scene has no lights.
    pub fn select_light(&self, u: f32, select: LightSelect) -> Option<(usize, f32, f32)> {
        let n = self.lights.len();
        if n == 0 {
            return None;
        }
        match (select, &self.power) {
            (LightSelect::Power, Some(d)) => Some(d.sample_discrete(u)),
            _ => {
                let i = ((u * n as f32) as usize).min(n - 1);
                Some((i, 1.0 / n as f32, u * n as f32 - i as f32))
            }
        }
    }

    /// The probability that [`Scene::select_light`] picks light `i`.
    pub fn light_select_pmf(&self, i: usize, select: LightSelect) -> f32 {
        match (select, &self.power) {
            (LightSelect::Power, Some(d)) => d.pmf(i),
            _ => 1.0 / self.lights.len() as f32,
        }
    }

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
                let (point, pdf_solid_angle) = match (how, shape) {
                    (LightSampling::SolidAngle, Shape::Sphere { center, radius }) => {
                        match shape::sample_sphere_cone(*center, *radius, p, u) {
                            Some(s) => (s.value, Some(s.pdf)),
                            None => (shape.sample_area(u).value, None),
                        }
                    }
                    _ => (shape.sample_area(u).value, None),
                };
                let d = point.p - p;
                let dist_sq = d.length_squared();
                if dist_sq == 0.0 {
                    return None;
                }
                let wi = d / dist_sq.sqrt();
                if !two_sided && point.n.dot(-wi) <= 0.0 {
                    return None;
                }
                let pdf = pdf_solid_angle.unwrap_or_else(|| {
                    sampling::area_to_solid_angle(1.0 / shape.area(), dist_sq, point.n, wi)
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
            Light::Point { .. } => 0.0,
            Light::Environment(_) => 0.0,
            Light::Area { prim, .. } => {
                let shape = &self.prims[*prim as usize].shape;
                if let (LightSampling::SolidAngle, Shape::Sphere { center, radius }) = (how, shape)
                    && let Some(pdf) = shape::sphere_cone_pdf(*center, *radius, p)
                {
                    return pdf;
                }
                let d = hit.p - p;
                let dist_sq = d.length_squared();
                sampling::area_to_solid_angle(
                    1.0 / shape.area(),
                    dist_sq,
                    hit.ng,
                    d / dist_sq.sqrt(),
                )
            }
        }
    }

    /// Density in solid angle with which the environment would be sampled in direction `w`.
    pub fn env_pdf(&self, w: Vec3) -> f32 {
        self.environment().map_or(0.0, |e| e.pdf(w))
    }

    /// Number of BVH nodes (for statistics).
    pub fn bvh_nodes(&self) -> usize {
        self.bvh.node_count()
    }
}

/// An area light's emission, attached to a shape.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Emission {
    /// Emitted radiance.
    pub le: Rgb,
    /// Emit from the back side too.
    pub two_sided: bool,
}

/// Index of a material added to a [`SceneBuilder`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct MaterialId(pub u32);

/// Collects shapes, materials and lights, then builds the BVH and the light tables.
#[derive(Clone, Debug)]
pub struct SceneBuilder {
    name: String,
    prims: Vec<Primitive>,
    emissions: Vec<Option<Emission>>,
    vertex_normals: Vec<[Vec3; 3]>,
    materials: Vec<Material>,
    point_lights: Vec<Light>,
    environment: Option<Environment>,
    camera: CameraDesc,
    defaults: RenderDefaults,
}

impl SceneBuilder {
    /// An empty scene seen by `camera`.
    pub fn new(name: impl Into<String>, camera: CameraDesc) -> Self {
        SceneBuilder {
            name: name.into(),
            prims: Vec::new(),
            emissions: Vec::new(),
            vertex_normals: Vec::new(),
            materials: Vec::new(),
            point_lights: Vec::new(),
            environment: None,
            camera,
            defaults: RenderDefaults::default(),
        }
    }

    /// Sets the suggested render settings.
    pub fn defaults(&mut self, defaults: RenderDefaults) -> &mut Self {
        self.defaults = defaults;
        self
    }

    /// Adds a material.
    pub fn material(&mut self, m: Material) -> MaterialId {
        self.materials.push(m);
        MaterialId(self.materials.len() as u32 - 1)
    }

    /// Adds one shape, emitting if `emission` is given.
    pub fn shape(
        &mut self,
        shape: Shape,
        material: MaterialId,
        emission: Option<Emission>,
    ) -> &mut Self {
        self.push(shape, material, emission, None)
    }

    /// Adds every triangle of a mesh.
    pub fn mesh(
        &mut self,
        mesh: &TriangleMesh,
        material: MaterialId,
        emission: Option<Emission>,
    ) -> &mut Self {
        for (tri, normals) in mesh.triangles() {
            self.push(tri, material, emission, normals);
        }
        self
    }

    /// Adds a point light.
    pub fn point_light(&mut self, position: Vec3, intensity: Rgb) -> &mut Self {
        self.point_lights.push(Light::Point {
            position,
            intensity,
        });
        self
    }

    /// Sets the environment (replacing any earlier one).
    pub fn environment(&mut self, env: Environment) -> &mut Self {
        self.environment = Some(env);
        self
    }

    fn push(
        &mut self,
        shape: Shape,
        material: MaterialId,
        emission: Option<Emission>,
        normals: Option<[Vec3; 3]>,
    ) -> &mut Self {
        let normals = match normals {
            Some(n) => {
                self.vertex_normals.push(n);
                self.vertex_normals.len() as u32 - 1
            }
            None => NONE,
        };
        self.prims.push(Primitive {
            shape,
            material: material.0,
            light: NONE,
            normals,
        });
        self.emissions.push(emission.filter(|e| !e.le.is_black()));
        self
    }

    /// Builds the BVH, orders primitives for it, and creates the light tables.
    pub fn build(self) -> Scene {
        let boxes: Vec<Aabb> = self.prims.iter().map(|p| p.shape.bounds()).collect();
        let bvh = Bvh::build(&boxes);
        let bounds = boxes.iter().fold(Aabb::EMPTY, |a, b| a.union(*b));
        let mut prims: Vec<Primitive> = bvh
            .order()
            .iter()
            .map(|&i| self.prims[i as usize])
            .collect();
        let mut lights = Vec::new();
        for (k, &i) in bvh.order().iter().enumerate() {
            if let Some(e) = self.emissions[i as usize] {
                prims[k].light = lights.len() as u32;
                lights.push(Light::Area {
                    prim: k as u32,
                    le: e.le,
                    two_sided: e.two_sided,
                });
            }
        }
        let area_lights = lights.len();
        let point_lights = self.point_lights.len();
        lights.extend(self.point_lights);
        let environment = self.environment.map(|e| {
            lights.push(Light::Environment(e));
            lights.len() - 1
        });
        let features = SceneFeatures {
            area_lights,
            point_lights,
            environment: environment.is_some(),
            delta_bsdfs: self.materials.iter().any(|m| m.is_delta()),
            transmission: self.materials.iter().any(|m| m.has_transmission()),
            light_count: lights.len(),
        };
        let mut scene = Scene {
            name: self.name,
            prims,
            vertex_normals: self.vertex_normals,
            materials: self.materials,
            lights,
            environment,
            camera: self.camera,
            defaults: self.defaults,
            features,
            bvh,
            bounds,
            power: None,
        };
        let radius = scene.radius();
        let powers: Vec<f32> = scene
            .lights
            .iter()
            .map(|l| {
                let area = match l {
                    Light::Area { prim, .. } => scene.prims[*prim as usize].shape.area(),
                    _ => 0.0,
                };
                l.power(area, radius).max(0.0)
            })
            .collect();
        if !powers.is_empty() {
            scene.power = Some(Distribution1D::new(&powers));
        }
        scene
    }
}
