//! Stage 2's entry, and the depth parameter that the later stages share.

use crate::integrator::{Ambient, GlassMode, Whitted};
use mc_estimator::pt_core::light::LightSelect;
use mc_estimator::pt_core::light_sampler::LightSampler;
use mc_estimator::pt_core::params::{Kind, Param, Params, UNLIMITED};
use mc_estimator::pt_core::technique::{PerSample, Stage, StageError, Technique, Transport};
use mc_estimator::pt_core::{Rgb, Scene};

/// `--max-depth` of Whitted's tracer.
const MAX_DEPTH: Param = Param {
    name: "max-depth",
    kind: Kind::Depth,
    default: "8",
    help: "longest path kept, in bounces: every mirror or glass bounce counts one, and so does the light sample that ends a path at a diffuse surface (1 is direct light; a scene may suggest its own; not unlimited)",
};

/// The depth cap of a stage that has nothing else to end its paths: `unlimited` is refused,
/// since a path in a closed scene would never end.
pub fn bounded_depth(stage: &str, params: &Params) -> Result<u32, StageError> {
    match params.depth("max-depth") {
        UNLIMITED => Err(StageError::Unsuitable(format!(
            "stage '{stage}' ends paths only at --max-depth, so `unlimited` would never end a path that stays in a closed scene; give a number of bounces, or use russian-roulette, which ends paths at random"
        ))),
        depth => Ok(depth),
    }
}

/// Stage 2: Whitted's recursive ray tracer.
pub const STAGE: Stage = Stage {
    name: "whitted",
    lecture: Some("lectures/02-whitted.md"),
    summary: "Whitted's recursive ray tracer: mirrors and glass recurse to --max-depth (--glass)",
    transport: Transport::Specular,
    params: &[
        MAX_DEPTH,
        Param {
            name: "light-samples",
            kind: Kind::Count {
                min: 1,
                max: u32::MAX,
            },
            default: "1",
            help: "light samples per diffuse or glossy hit",
        },
        Param {
            name: "glass",
            kind: Kind::Choice(&["both", "stochastic"]),
            default: "both",
            help: "trace both glass branches weighted by Fresnel, or one chosen with Fresnel probability",
        },
        Param {
            name: "ambient",
            kind: Kind::Choice(&["sampled", "constant"]),
            default: "sampled",
            help: "the environment's light at diffuse and glossy hits: sampled as a light (shadow rays in random directions: noisy), or Whitted's ambient term, albedo times its mean radiance, unshadowed and noiseless (the whitted scene suggests it)",
        },
    ],
    variants: &["", "--glass stochastic", "--light-samples 4"],
    build,
};

fn build(params: &Params, scene: &Scene) -> Result<Box<dyn Technique>, StageError> {
    let (ambient, lights) = match params.text("ambient") {
        "constant" => {
            let la = scene.environment().map_or(Rgb::BLACK, |env| env.average());
            (
                Ambient::Constant(la),
                LightSampler::by_power_without_environment(scene),
            )
        }
        _ => (
            Ambient::Sampled,
            LightSampler::new(scene, LightSelect::Power),
        ),
    };
    Ok(Box::new(PerSample(Whitted {
        max_depth: bounded_depth(STAGE.name, params)?,
        light_samples: params.count("light-samples"),
        glass: match params.text("glass") {
            "stochastic" => GlassMode::Stochastic,
            _ => GlassMode::Both,
        },
        ambient,
        lights,
    })))
}
