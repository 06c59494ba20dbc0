//! Stage 5's entry: the path loop of stage 4 with a Russian roulette rule.

use crate::roulette::{Roulette, Rule};
use iterative_pt::PathTracer;
use iterative_pt::policy::{BsdfDirections, NoRecorder};
use iterative_pt::pt_core::Scene;
use iterative_pt::pt_core::light::LightSelect;
use iterative_pt::pt_core::light_sampler::LightSampler;
use iterative_pt::pt_core::params::{Kind, Origin, Param, Params, UNLIMITED};
use iterative_pt::pt_core::technique::{PerSample, Stage, StageError, Technique, Transport};
use iterative_pt::{SAMPLING, sampling};

/// `--max-depth` where roulette can end paths.
pub const MAX_DEPTH: Param = Param {
    name: "max-depth",
    kind: Kind::Depth,
    default: "unlimited",
    help: "longest path kept, in bounces, or unlimited: paths then end only by roulette (or by escaping); a scene may suggest its own",
};

/// `--rr`: the roulette rule.
pub const RR: Param = Param {
    name: "rr",
    kind: Kind::Text {
        syntax: Rule::SYNTAX,
        check: |text| Rule::parse(text).map(|_| ()),
    },
    default: "throughput",
    help: "Russian roulette, q the probability of termination: none, a fixed q, q = max(0, 1 - max(beta eta_scale)), the lecture's literal q = 1 - max(beta) (biased), or Mitsuba 3's rule",
};

/// `--rr-min-depth`: bounces exempt from roulette.
pub const RR_MIN_DEPTH: Param = Param {
    name: "rr-min-depth",
    kind: Kind::Count {
        min: 0,
        max: u32::MAX,
    },
    default: "1",
    help: "the first N bounces of a path never end by roulette (1 as pbrt-v4; for mitsuba the default is Mitsuba's rr_depth 5, i.e. 4)",
};

/// Mitsuba 3's `rr_depth` default counts path segments: roulette from its 5th bounce, so 4
/// bounces are exempt.
const MITSUBA_MIN_DEPTH: u32 = 4;

/// Stage 5: the path loop with Russian roulette.
pub const STAGE: Stage = Stage {
    name: "russian-roulette",
    lecture: Some("lectures/05-russian-roulette.md"),
    summary: "the path loop with Russian roulette: paths end with probability q, survivors divided by 1 - q (--rr)",
    transport: Transport::Full,
    params: &[MAX_DEPTH, SAMPLING, RR, RR_MIN_DEPTH],
    variants: &[
        "--rr throughput",
        "--rr throughput --sampling nee",
        "--rr throughput --sampling bsdf",
        "--rr fixed:0.25",
        "--rr mitsuba",
        "--rr none",
    ],
    build,
};

/// The roulette the parameters describe.
pub fn roulette(params: &Params) -> Roulette {
    let rule = Rule::parse(params.text(RR.name)).expect("the table checked the rule");
    let min_depth = match (rule, params.origin(RR_MIN_DEPTH.name)) {
        (Rule::Mitsuba, Origin::Default) => MITSUBA_MIN_DEPTH,
        _ => params.count(RR_MIN_DEPTH.name),
    };
    Roulette { rule, min_depth }
}

fn build(params: &Params, scene: &Scene) -> Result<Box<dyn Technique>, StageError> {
    let max_depth = params.depth(MAX_DEPTH.name);
    let termination = roulette(params);
    if termination.rule == Rule::None && max_depth == UNLIMITED {
        return Err(StageError::Unsuitable(
            "--rr none with --max-depth unlimited never ends a path that stays in a closed scene; give a number of bounces or a roulette rule".into(),
        ));
    }
    Ok(Box::new(PerSample(PathTracer {
        max_depth,
        sampling: sampling(params),
        lights: LightSampler::new(scene, LightSelect::Power),
        termination,
        directions: BsdfDirections,
        recorder: NoRecorder,
    })))
}
