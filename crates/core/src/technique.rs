//! The render-level interface: a [`Technique`] renders a whole image, and a [`Stage`] is the
//! entry of one lecture stage (its name, its parameter table and its constructor).
//!
//! Two levels, as pbrt-v4 has them (`Integrator::Render` above `RayIntegrator::Li`): a
//! technique may render passes that learn from earlier ones, or keep per-pixel state across
//! passes; most stages are a per-sample [`Integrator`] rendered by the tile renderer, which
//! [`PerSample`] turns into a technique. The command line, the benchmarks and the tests see
//! only techniques, created from a stage's entry: dynamic dispatch once per render, never per
//! sample.

use crate::integrator::Integrator;
use crate::params::{Param, ParamError, Params, Style};
use crate::render::{self, Progress, Render, RenderSettings, TileObserver};
use crate::scene::Scene;

/// A way to render a whole image.
pub trait Technique {
    /// A short name with the options that matter, for tables and file names.
    fn name(&self) -> String;

    /// Renders `scene` with `settings`, reporting progress as a fraction in `[0, 1]`.
    ///
    /// Must be deterministic: the same settings give a bit-identical image for any number of
    /// threads.
    fn render(
        &mut self,
        scene: &Scene,
        settings: &RenderSettings,
        progress: &Progress<'_>,
    ) -> Render;

    /// [`Technique::render`], showing finished tiles to `on_tile` for a live view. By
    /// default no tile is shown (the caller shows the finished image).
    fn render_observed(
        &mut self,
        scene: &Scene,
        settings: &RenderSettings,
        progress: &Progress<'_>,
        on_tile: &TileObserver<'_>,
    ) -> Render {
        let _ = on_tile;
        self.render(scene, settings, progress)
    }

    /// Whether [`Technique::render`] honours [`RenderSettings::sample_range`], so that parts
    /// of a render can be rendered apart and merged. Techniques that learn from earlier
    /// samples cannot.
    fn renders_sample_ranges(&self) -> bool {
        false
    }
}

/// A per-sample estimator rendered by the tile renderer ([`render::render`]).
#[derive(Clone, Copy, Debug)]
pub struct PerSample<I>(pub I);

impl<I: Integrator> Technique for PerSample<I> {
    fn name(&self) -> String {
        self.0.name()
    }

    fn render(
        &mut self,
        scene: &Scene,
        settings: &RenderSettings,
        progress: &Progress<'_>,
    ) -> Render {
        render::render(scene, &self.0, settings, progress)
    }

    fn render_observed(
        &mut self,
        scene: &Scene,
        settings: &RenderSettings,
        progress: &Progress<'_>,
        on_tile: &TileObserver<'_>,
    ) -> Render {
        render::render_observed(scene, &self.0, settings, progress, on_tile)
    }

    fn renders_sample_ranges(&self) -> bool {
        true
    }
}

/// Which part of light transport a stage estimates, so that shared tests know which known
/// answers apply to it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Transport {
    /// None: shows surface properties.
    Nothing,
    /// Emission seen by the camera and one bounce of direct light.
    Direct,
    /// Direct light at non-specular surfaces, carried through chains of mirror and glass
    /// bounces (Whitted).
    Specular,
    /// The rendering equation, up to the depth cap.
    Full,
}

/// Why a stage could not be set up.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum StageError {
    /// A parameter was refused.
    #[error(transparent)]
    Param(#[from] ParamError),
    /// The parameters are valid but cannot render this scene (said why).
    #[error("{0}")]
    Unsuitable(String),
}

/// Creates a stage's technique for a scene from its checked parameters.
pub type Build = fn(&Params, &Scene) -> Result<Box<dyn Technique>, StageError>;

/// One stage of the lecture, as its crate exports it.
#[derive(Clone, Copy, Debug)]
pub struct Stage {
    /// Name on the command line (`--stage`).
    pub name: &'static str,
    /// The lecture file, if the stage has one.
    pub lecture: Option<&'static str>,
    /// One line on what it does.
    pub summary: &'static str,
    /// What it estimates.
    pub transport: Transport,
    /// Its parameters, with their defaults.
    pub params: &'static [Param],
    /// Option sets that the tour, the shared tests and the stress suite exercise (each a
    /// string of `--name value` options; `""` is the defaults).
    pub variants: &'static [&'static str],
    /// The constructor.
    pub build: Build,
}

impl Stage {
    /// The technique for `scene` with the `given` parameters (name, value), the scene's
    /// suggestions (e.g. its `max_depth`) and the table's defaults for the rest; returns the
    /// resolved parameters too.
    pub fn technique(
        &self,
        given: &[(String, String)],
        scene: &Scene,
    ) -> Result<(Box<dyn Technique>, Params), StageError> {
        let owner = format!("stage '{}'", self.name);
        let suggested = scene.defaults.suggestions();
        let params = Params::parse(&owner, self.params, given, &suggested, Style::Flags)?;
        let technique = (self.build)(&params, scene)?;
        Ok((technique, params))
    }

    /// Whether the stage has a parameter called `name`.
    pub fn takes(&self, name: &str) -> bool {
        self.params.iter().any(|p| p.name == name)
    }
}
