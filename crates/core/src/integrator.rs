//! The one interface every stage implements, and the debug integrators.

use crate::color::Rgb;
use crate::ray::Ray;
use crate::render::RenderSettings;
use crate::sampler::Sampler;
use crate::scene::Scene;

/// An estimator of the radiance `Li` arriving at the camera along a ray.
///
/// The renderer, the CLI and the benchmarks only see this trait, so every stage is run,
/// compared and timed the same way.
pub trait Integrator: Sync {
    /// A short name for tables and file names.
    fn name(&self) -> String;

    /// Per-render preparation before any `li` call (e.g. training passes); nothing by
    /// default.
    fn prepare(&mut self, _scene: &Scene, _settings: &RenderSettings) {}

    /// One sample of the radiance arriving along `ray` (from the scene towards its origin).
    fn li(&self, ray: &Ray, scene: &Scene, sampler: &mut Sampler) -> Rgb;
}

/// Which surface property a [`DebugIntegrator`] shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Aov {
    /// Shading normal mapped to colour, `0.5 + 0.5 n`.
    Normals,
    /// BSDF reflectance at normal incidence.
    Albedo,
    /// Distance to the first hit.
    Distance,
}

impl Aov {
    /// Every AOV, in the order `pt` lists them.
    pub const ALL: [Aov; 3] = [Aov::Normals, Aov::Albedo, Aov::Distance];

    /// The name used on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Aov::Normals => "normals",
            Aov::Albedo => "albedo",
            Aov::Distance => "distance",
        }
    }
}

/// Shows a property of the first surface hit: no light transport at all. Escaping rays
/// are black.
#[derive(Clone, Copy, Debug)]
pub struct DebugIntegrator {
    /// What to show.
    pub aov: Aov,
}

impl Integrator for DebugIntegrator {
    fn name(&self) -> String {
        format!("debug-{}", self.aov.name())
    }

    fn li(&self, ray: &Ray, scene: &Scene, _sampler: &mut Sampler) -> Rgb {
        let Some(hit) = scene.intersect(ray) else {
            return Rgb::BLACK;
        };
        match self.aov {
            Aov::Normals => Rgb((hit.ns + 1.0) * 0.5),
            Aov::Albedo => scene.bsdf(&hit).albedo(),
            Aov::Distance => Rgb::splat(hit.t * ray.d.length()),
        }
    }
}
