//! Stage 1's entry: its parameters and how they make a [`DirectLighting`] integrator.

use crate::direct::DirectLighting;
use crate::strategy::{Heuristic, Strategy};
use pt_core::Scene;
use pt_core::light::LightSelect;
use pt_core::light_sampler::LightSampler;
use pt_core::params::{Kind, Param, Params};
use pt_core::technique::{PerSample, Stage, StageError, Technique, Transport};

/// `--light-select`: how light-sampling strategies choose a light.
pub const LIGHT_SELECT: Param = Param {
    name: "light-select",
    kind: Kind::Choice(&["uniform", "power"]),
    default: "power",
    help: "how light sampling chooses a light: each equally likely, or by emitted power",
};

/// Stage 1: direct light by one Monte Carlo estimator of the reflection equation.
pub const STAGE: Stage = Stage {
    name: "mc-estimator",
    lecture: Some("lectures/01-mc-estimator.md"),
    summary: "direct light by one Monte Carlo estimator of the reflection equation (--strategy)",
    transport: Transport::Direct,
    params: &[
        Param {
            name: "strategy",
            kind: Kind::Choice(&Strategy::NAMES),
            default: "mis",
            help: "the estimator of reflected direct light",
        },
        LIGHT_SELECT,
        Param {
            name: "heuristic",
            kind: Kind::Choice(&["balance", "power"]),
            default: "power",
            help: "the MIS heuristic (strategy mis)",
        },
        Param {
            name: "estimator-samples",
            kind: Kind::Count {
                min: 1,
                max: u32::MAX,
            },
            default: "1",
            help: "estimator samples per camera sample",
        },
    ],
    variants: &[
        "--strategy uniform",
        "--strategy cosine",
        "--strategy bsdf",
        "--strategy light-area",
        "--strategy light-area --light-select uniform",
        "--strategy light-solid-angle",
        "--strategy env",
        "--strategy mis",
        "--strategy mis --light-select uniform",
        "--strategy mis --heuristic balance",
    ],
    build,
};

/// The light selection `--light-select` names.
pub fn light_select(params: &Params) -> LightSelect {
    match params.text("light-select") {
        "uniform" => LightSelect::Uniform,
        _ => LightSelect::Power,
    }
}

fn build(params: &Params, scene: &Scene) -> Result<Box<dyn Technique>, StageError> {
    let heuristic = match params.text("heuristic") {
        "balance" => Heuristic::Balance,
        _ => Heuristic::Power,
    };
    let strategy = Strategy::from_name(params.text("strategy"), heuristic)
        .expect("the parameter table admits only strategy names");
    check_strategy_fits(strategy, scene)?;
    Ok(Box::new(PerSample(DirectLighting {
        strategy,
        samples: params.count("estimator-samples"),
        lights: LightSampler::new(scene, light_select(params)),
    })))
}

/// Refuses strategies that cannot estimate the scene's lighting.
fn check_strategy_fits(strategy: Strategy, scene: &Scene) -> Result<(), StageError> {
    let f = &scene.features;
    if strategy == Strategy::Env && (!f.environment || f.light_count > 1) {
        return Err(StageError::Unsuitable(format!(
            "strategy 'env' estimates light from an environment alone, but scene '{}' has {} environment and {} other lights; use light-area, light-solid-angle or mis",
            scene.name,
            if f.environment { "an" } else { "no" },
            f.light_count - usize::from(f.environment)
        )));
    }
    Ok(())
}
