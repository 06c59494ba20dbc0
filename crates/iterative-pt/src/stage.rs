//! Stage 4's entry: the path loop with its samplings.

use crate::path::{PathTracer, Sampling};
use recursive_pt::MAX_DEPTH;
use recursive_pt::pt_core::Scene;
use recursive_pt::pt_core::params::{Kind, Param, Params};
use recursive_pt::pt_core::technique::{PerSample, Stage, StageError, Technique, Transport};
use recursive_pt::whitted::bounded_depth;

/// `--sampling`: the estimators the path loop combines (stage 4 and later).
pub const SAMPLING: Param = Param {
    name: "sampling",
    kind: Kind::Choice(&["mis", "nee", "bsdf"]),
    default: "mis",
    help: "the estimators the path loop combines: light and BSDF sampling by MIS, light sampling only, or BSDF sampling only",
};

/// The sampling `--sampling` names.
pub fn sampling(params: &Params) -> Sampling {
    match params.text(SAMPLING.name) {
        "nee" => Sampling::NeeOnly,
        "bsdf" => Sampling::BsdfOnly,
        _ => Sampling::Mis,
    }
}

/// Stage 4: the path tracer as a loop with throughput `beta`.
pub const STAGE: Stage = Stage {
    name: "iterative-pt",
    lecture: Some("lectures/04-iterative-pt.md"),
    summary: "the path loop with throughput beta: MIS, NEE only or BSDF only (--sampling)",
    transport: Transport::Full,
    params: &[MAX_DEPTH, SAMPLING],
    variants: &["--sampling mis", "--sampling nee", "--sampling bsdf"],
    build,
};

fn build(params: &Params, scene: &Scene) -> Result<Box<dyn Technique>, StageError> {
    let max_depth = bounded_depth(STAGE.name, params)?;
    Ok(Box::new(PerSample(PathTracer::new(
        scene,
        max_depth,
        sampling(params),
    ))))
}
