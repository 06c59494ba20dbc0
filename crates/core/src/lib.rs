//! `pt-core`: everything the lecture's stages share.
//!
//! Geometry ([`shape`], [`bvh`]), the [`camera`], the [`film`] and image files
//! ([`image_io`]), the seeded [`sampler`], warps ([`sampling`]), materials ([`material`]),
//! lights ([`light`], [`sky`]) and the choice among them ([`light_sampler`]), scenes
//! ([`scene`], [`builtin`], files in [`scene_file`]), named parameters ([`params`]), the
//! two levels of the rendering interface ([`Technique`] for a whole image, [`Integrator`]
//! per sample, a lecture [`Stage`]'s entry) with the debug integrators, and the parallel
//! [`render`]er.
//!
//! Data flows: scene file or built-in name -> [`SceneBuilder`] -> [`Scene`] (with its BVH)
//! -> a [`Stage`]'s [`Technique`] made from its parameters -> [`render::Renderer`] passes
//! calling an [`Integrator`] once per sample -> [`film::Film`] -> [`image_io::RgbImage`] ->
//! PNG / EXR / PFM.

pub mod aabb;
pub mod builtin;
pub mod bvh;
pub mod camera;
pub mod color;
pub mod distribution;
pub mod envmap;
pub mod estimate;
pub mod film;
pub mod filter;
pub mod flat;
pub mod frame;
pub mod image_io;
pub mod integrator;
pub mod latlong;
pub mod light;
pub mod light_sampler;
pub mod material;
pub mod mesh;
pub mod metrics;
pub mod microfacet;
pub mod mitsuba;
pub mod optics;
pub mod params;
pub mod ply;
pub mod ray;
pub mod render;
pub mod sampler;
pub mod sampling;
pub mod scene;
pub mod scene_file;
pub mod shape;
pub mod sky;
pub mod stats;
pub mod technique;

pub use color::Rgb;
pub use estimate::Estimate;
pub use glam;
pub use integrator::Integrator;
pub use ray::Ray;
pub use sampler::{PixelSamples, Sampler, SamplerKind};
pub use scene::{Hit, Scene, SceneBuilder};
pub use technique::{PerSample, Stage, Technique};
