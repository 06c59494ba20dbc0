//! Building a scene: shapes, materials and lights collected, then the BVH and the light table.

use super::{NONE, Primitive, RenderDefaults, Scene, SceneFeatures};
use crate::aabb::Aabb;
use crate::bvh::Bvh;
use crate::camera::CameraDesc;
use crate::color::Rgb;
use crate::filter::Filter;
use crate::flat::{self, FlatList};
use crate::light::{Environment, Light, Spot};
use crate::material::Material;
use crate::mesh::TriangleMesh;
use crate::shape::Shape;
use glam::{Vec2, Vec3};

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
    vertex_uvs: Vec<[Vec2; 3]>,
    materials: Vec<Material>,
    point_lights: Vec<Light>,
    environment: Option<Environment>,
    camera: CameraDesc,
    filter: Filter,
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
            vertex_uvs: Vec::new(),
            materials: Vec::new(),
            point_lights: Vec::new(),
            environment: None,
            camera,
            filter: Filter::Box,
            defaults: RenderDefaults::default(),
        }
    }

    /// Sets the suggested render settings.
    pub fn defaults(&mut self, defaults: RenderDefaults) -> &mut Self {
        self.defaults = defaults;
        self
    }

    /// Sets the pixel reconstruction filter (the box filter unless set).
    pub fn filter(&mut self, filter: Filter) -> &mut Self {
        self.filter = filter;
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
        self.push(shape, material, emission, None, None)
    }

    /// Adds every triangle of a mesh.
    pub fn mesh(
        &mut self,
        mesh: &TriangleMesh,
        material: MaterialId,
        emission: Option<Emission>,
    ) -> &mut Self {
        for ((tri, normals), uvs) in mesh.triangles().zip(mesh.triangle_uvs()) {
            self.push(tri, material, emission, normals, uvs);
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

    /// Adds a spot light.
    pub fn spot_light(&mut self, spot: Spot) -> &mut Self {
        self.point_lights.push(Light::Spot(spot));
        self
    }

    /// Sets the environment (replacing any earlier one).
    pub fn environment(&mut self, env: Environment) -> &mut Self {
        self.environment = Some(env);
        self
    }

    pub(super) fn push(
        &mut self,
        shape: Shape,
        material: MaterialId,
        emission: Option<Emission>,
        normals: Option<[Vec3; 3]>,
        uvs: Option<[Vec2; 3]>,
    ) -> &mut Self {
        let normals = match normals {
            Some(n) => {
                self.vertex_normals.push(n);
                self.vertex_normals.len() as u32 - 1
            }
            None => NONE,
        };
        let uvs = match uvs {
            Some(t) => {
                self.vertex_uvs.push(t);
                self.vertex_uvs.len() as u32 - 1
            }
            None => NONE,
        };
        self.prims.push(Primitive {
            shape,
            material: material.0,
            light: NONE,
            normals,
            uvs,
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
        let shapes: Vec<Shape> = prims.iter().map(|p| p.shape).collect();
        let constants = shapes.iter().map(Shape::constants).collect();
        let flat = (shapes.len() <= flat::MAX_PRIMS).then(|| FlatList::new(&shapes));
        Scene {
            name: self.name,
            prims,
            vertex_normals: self.vertex_normals,
            vertex_uvs: self.vertex_uvs,
            materials: self.materials,
            lights,
            environment,
            camera: self.camera,
            filter: self.filter,
            defaults: self.defaults,
            features,
            constants,
            flat,
            bvh,
            bounds,
        }
    }
}
