//! The stages `pt` knows, in lecture order, and how each is run.
//!
//! A stage is an [`Integrator`]; [`render`] matches on the stage once per render and calls
//! the generic renderer with the concrete integrator type, so no sample pays for dynamic
//! dispatch.

use crate::error::{CliError, usage};
use clap::ValueEnum;
use iterative_pt::{PathTracer, Sampling};
use mc_estimator::{DirectLighting, Heuristic, Strategy};
use pt_core::integrator::{Aov, DebugIntegrator};
use pt_core::light::LightSelect;
use pt_core::render::{self, Render, RenderSettings};
use pt_core::{Integrator, Scene};
use recursive_pt::{DirectIndirect, EmissionRule, Kajiya};
use whitted::{GlassMode, Whitted};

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
pub const STAGES: &[StageInfo] = &[
    StageInfo {
        name: "debug",
        lecture: None,
        about: "no light transport: shows normals, albedo or distance of the first hit (--aov)",
    },
    StageInfo {
        name: "mc-estimator",
        lecture: Some("lectures/01-mc-estimator.md"),
        about: "direct light by one Monte Carlo estimator of the reflection equation (--strategy)",
    },
    StageInfo {
        name: "whitted",
        lecture: Some("lectures/02-whitted.md"),
        about: "Whitted's recursive ray tracer: mirrors and glass recurse to --max-depth (--glass)",
    },
    StageInfo {
        name: "recursive-pt",
        lecture: Some("lectures/03-recursive-pt.md"),
        about: "recursive path tracing: Kajiya, or direct + indirect (--integrator, --emission)",
    },
    StageInfo {
        name: "iterative-pt",
        lecture: Some("lectures/04-iterative-pt.md"),
        about: "the path loop with throughput beta: MIS, NEE only or BSDF only (--sampling)",
    },
];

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

/// Light selection on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum LightSelectArg {
    /// Every light equally likely.
    Uniform,
    /// Proportional to emitted power.
    Power,
}

impl From<LightSelectArg> for LightSelect {
    fn from(a: LightSelectArg) -> LightSelect {
        match a {
            LightSelectArg::Uniform => LightSelect::Uniform,
            LightSelectArg::Power => LightSelect::Power,
        }
    }
}

/// MIS heuristics on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum HeuristicArg {
    /// `p / (p + q)`.
    Balance,
    /// `p^2 / (p^2 + q^2)`.
    Power,
}

impl From<HeuristicArg> for Heuristic {
    fn from(a: HeuristicArg) -> Heuristic {
        match a {
            HeuristicArg::Balance => Heuristic::Balance,
            HeuristicArg::Power => Heuristic::Power,
        }
    }
}

/// Glass branching on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum GlassArg {
    /// Trace reflection and refraction, weighted by Fresnel.
    Both,
    /// Trace one of them, chosen by Fresnel probability.
    Stochastic,
}

impl From<GlassArg> for GlassMode {
    fn from(a: GlassArg) -> GlassMode {
        match a {
            GlassArg::Both => GlassMode::Both,
            GlassArg::Stochastic => GlassMode::Stochastic,
        }
    }
}

/// The two recursive path tracers on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum RecursiveArg {
    /// BSDF sampling only, emission at every hit.
    Kajiya,
    /// Direct light by light sampling at every vertex, indirect by recursion.
    DirectIndirect,
}

/// When indirect rays count emission (recursive-pt direct-indirect).
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum EmissionArg {
    /// The lecture's first rule, depth == 0: loses lights seen in mirrors.
    CameraOnly,
    /// Camera rays and specular bounces: correct.
    CameraAndSpecular,
}

impl From<EmissionArg> for EmissionRule {
    fn from(a: EmissionArg) -> EmissionRule {
        match a {
            EmissionArg::CameraOnly => EmissionRule::CameraOnly,
            EmissionArg::CameraAndSpecular => EmissionRule::CameraAndSpecular,
        }
    }
}

/// The path loop's estimators on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum SamplingArg {
    /// Light and BSDF sampling combined by MIS (power heuristic).
    Mis,
    /// Light sampling only (next-event estimation).
    Nee,
    /// BSDF sampling only.
    Bsdf,
}

impl From<SamplingArg> for Sampling {
    fn from(a: SamplingArg) -> Sampling {
        match a {
            SamplingArg::Mis => Sampling::Mis,
            SamplingArg::Nee => Sampling::NeeOnly,
            SamplingArg::Bsdf => Sampling::BsdfOnly,
        }
    }
}

/// Stage options, as given on the command line.
#[derive(Clone, Copy, Debug)]
pub struct StageOptions {
    /// The debug AOV.
    pub aov: Aov,
    /// The mc-estimator strategy.
    pub strategy: Strategy,
    /// Estimator samples per camera sample (mc-estimator).
    pub estimator_samples: u32,
    /// Maximum number of bounces.
    pub max_depth: u32,
    /// Light samples per diffuse hit (whitted).
    pub light_samples: u32,
    /// Glass branching (whitted).
    pub glass: GlassMode,
    /// Which recursive path tracer (recursive-pt).
    pub recursive: RecursiveArg,
    /// When indirect rays count emission (recursive-pt).
    pub emission: EmissionRule,
    /// Estimators of the path loop (iterative-pt).
    pub sampling: Sampling,
}

impl Default for StageOptions {
    /// The command line's defaults.
    fn default() -> Self {
        StageOptions {
            aov: Aov::Albedo,
            strategy: Strategy::Mis(LightSelect::Power, Heuristic::Power),
            estimator_samples: 1,
            max_depth: 8,
            light_samples: 1,
            glass: GlassMode::Both,
            recursive: RecursiveArg::DirectIndirect,
            emission: EmissionRule::CameraAndSpecular,
            sampling: Sampling::Mis,
        }
    }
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
        "mc-estimator" => {
            check_strategy_fits(options.strategy, scene)?;
            let integrator = DirectLighting {
                strategy: options.strategy,
                samples: options.estimator_samples,
            };
            Ok(with(integrator, scene, settings, progress))
        }
        "whitted" => {
            let integrator = Whitted {
                max_depth: options.max_depth,
                light_samples: options.light_samples,
                glass: options.glass,
            };
            Ok(with(integrator, scene, settings, progress))
        }
        "recursive-pt" => Ok(match options.recursive {
            RecursiveArg::Kajiya => with(
                Kajiya {
                    max_depth: options.max_depth,
                },
                scene,
                settings,
                progress,
            ),
            RecursiveArg::DirectIndirect => {
                let integrator = DirectIndirect {
                    emission: options.emission,
                    ..DirectIndirect::new(options.max_depth)
                };
                with(integrator, scene, settings, progress)
            }
        }),
        "iterative-pt" => {
            let integrator = PathTracer::new(options.max_depth, options.sampling);
            Ok(with(integrator, scene, settings, progress))
        }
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

/// Refuses strategies that cannot estimate the scene's lighting.
fn check_strategy_fits(strategy: Strategy, scene: &Scene) -> Result<(), CliError> {
    let f = &scene.features;
    if strategy == Strategy::Env && (!f.environment || f.light_count > 1) {
        return Err(usage(format!(
            "strategy 'env' estimates light from an environment alone, but scene '{}' has {} environment and {} other lights; use light-area, light-solid-angle or mis",
            scene.name,
            if f.environment { "an" } else { "no" },
            f.light_count - usize::from(f.environment)
        )));
    }
    Ok(())
}
