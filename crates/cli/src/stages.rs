//! The stages `pt` knows, in lecture order, and how each is run.
//!
//! A stage is an [`Integrator`]; [`render`] matches on the stage once per render and calls
//! the generic renderer with the concrete integrator type, so no sample pays for dynamic
//! dispatch.

use crate::error::{CliError, usage};
use clap::ValueEnum;
use pt_core::integrator::{Aov, DebugIntegrator};
use pt_core::render::{self, Render, RenderSettings};
use pt_core::{Integrator, Scene};

/// One stage of the lecture.
pub struct StageInfo {
    /// Name on the command line.
    pub name: &'static str,
    /// Lecture file, if the stage has one.
    pub lecture: Option<&'static str>,
    /// One line on what it does.
    pub about: &'static str,
}

/// Every stage, in lecture order; the last is the default of `pt render`.
pub const STAGES: &[StageInfo] = &[StageInfo {
    name: "debug",
    lecture: None,
    about: "no light transport: shows normals, albedo or distance of the first hit (--aov)",
}];

/// Prints the stages in lecture order.
pub fn print_list() {
    for (i, s) in STAGES.iter().enumerate() {
        let lecture = s.lecture.unwrap_or("-");
        println!("{i}  {:16} {:28} {}", s.name, lecture, s.about);
    }
}

/// The name of the most advanced stage.
pub fn default_stage() -> &'static str {
    STAGES[STAGES.len() - 1].name
}

/// Debug AOV names on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum AovArg {
    /// Shading normals as colour.
    Normals,
    /// Reflectance of the first hit.
    Albedo,
    /// Distance to the first hit.
    Distance,
}

impl From<AovArg> for Aov {
    fn from(a: AovArg) -> Aov {
        match a {
            AovArg::Normals => Aov::Normals,
            AovArg::Albedo => Aov::Albedo,
            AovArg::Distance => Aov::Distance,
        }
    }
}

/// Stage options, as given on the command line.
#[derive(Clone, Copy, Debug)]
pub struct StageOptions {
    /// The debug AOV.
    pub aov: Aov,
    /// Maximum number of bounces.
    pub max_depth: u32,
}

/// Checks that `name` is a stage.
pub fn validate(name: &str) -> Result<(), CliError> {
    if STAGES.iter().any(|s| s.name == name) {
        Ok(())
    } else {
        let names: Vec<&str> = STAGES.iter().map(|s| s.name).collect();
        Err(usage(format!(
            "unknown stage '{name}'; stages are: {}",
            names.join(", ")
        )))
    }
}

/// Renders `scene` with stage `name`, returning the render and the integrator's name.
pub fn render(
    name: &str,
    options: &StageOptions,
    scene: &Scene,
    settings: &RenderSettings,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<(Render, String), CliError> {
    validate(name)?;
    match name {
        "debug" => Ok(with(
            DebugIntegrator { aov: options.aov },
            scene,
            settings,
            progress,
        )),
        other => Err(usage(format!("stage '{other}' cannot render"))),
    }
}

fn with<I: Integrator>(
    mut integrator: I,
    scene: &Scene,
    settings: &RenderSettings,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> (Render, String) {
    integrator.prepare(scene, settings);
    let r = render::render(scene, &integrator, settings, progress);
    (r, integrator.name())
}
