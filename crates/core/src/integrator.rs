//! The one interface every stage implements, and the debug integrators.

use crate::color::Rgb;
use crate::params::{Kind, Param, Params};
use crate::ray::Ray;
use crate::sampler::Sampler;
use crate::scene::Scene;
use crate::technique::{PerSample, Stage, StageError, Technique, Transport};

/// An estimator of the radiance `Li` arriving at the camera along a ray.
///
/// The per-sample level of the rendering interface: [`PerSample`](crate::PerSample) renders
/// an image with it, so stages whose estimator works one camera sample at a time implement
/// only this.
pub trait Integrator: Sync {
    /// A short name for tables and file names.
    fn name(&self) -> String;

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

    /// The names used on the command line, in the order of [`Aov::ALL`].
    pub const NAMES: [&'static str; 3] = ["normals", "albedo", "distance"];

    /// The name used on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Aov::Normals => "normals",
            Aov::Albedo => "albedo",
            Aov::Distance => "distance",
        }
    }
}

/// The debug stage: no light transport, a property of the first hit.
pub const DEBUG_STAGE: Stage = Stage {
    name: "debug",
    lecture: None,
    summary: "no light transport: shows normals, albedo or distance of the first hit (--aov)",
    transport: Transport::Nothing,
    params: &[Param {
        name: "aov",
        kind: Kind::Choice(&Aov::NAMES),
        default: "albedo",
        help: "which surface property of the first hit to show",
    }],
    variants: &["--aov normals", "--aov albedo", "--aov distance"],
    build: build_debug,
};

fn build_debug(params: &Params, _: &Scene) -> Result<Box<dyn Technique>, StageError> {
    let aov = Aov::ALL
        .into_iter()
        .find(|a| a.name() == params.text("aov"))
        .unwrap_or(Aov::Albedo);
    Ok(Box::new(PerSample(DebugIntegrator { aov })))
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
