//! `pt-core`: everything the lecture's stages share.
//!
//! Geometry ([`shape`], [`bvh`]), the [`camera`], the [`film`] and image files
//! ([`image_io`]), the seeded [`sampler`], warps ([`sampling`]), materials ([`material`]),
//! lights ([`light`], [`sky`]), scenes ([`scene`], [`builtin`], files in [`scene_file`]),
//! the [`Integrator`] trait with the debug integrators, and the parallel [`render`]er.
//!
//! Data flows: scene file or built-in name -> [`SceneBuilder`] -> [`Scene`] (with its BVH)
//! -> an [`Integrator`] called once per sample by [`render::render`] -> [`film::Film`] ->
//! [`image_io::RgbImage`] -> PNG / EXR / PFM.

pub mod aabb;
pub mod builtin;
pub mod bvh;
pub mod camera;
pub mod color;
pub mod distribution;
pub mod estimate;
pub mod film;
pub mod frame;
pub mod image_io;
pub mod integrator;
pub mod light;
pub mod material;
pub mod mesh;
pub mod metrics;
pub mod microfacet;
pub mod optics;
pub mod ray;
pub mod render;
pub mod sampler;
pub mod sampling;
pub mod scene;
pub mod scene_file;
pub mod shape;
pub mod sky;
pub mod stats;

pub use color::Rgb;
pub use estimate::Estimate;
pub use glam;
pub use integrator::Integrator;
pub use ray::Ray;
pub use sampler::Sampler;
pub use scene::{Hit, Scene, SceneBuilder};
