//! Stage 3's entry: Kajiya or direct + indirect, with the emission rule.

use crate::direct_indirect::{DirectIndirect, EmissionRule};
use crate::kajiya::Kajiya;
use whitted::bounded_depth;
use whitted::pt_core::Scene;
use whitted::pt_core::params::{Kind, Origin, Param, Params};
use whitted::pt_core::technique::{PerSample, Stage, StageError, Technique, Transport};

/// `--max-depth` of the path tracers whose paths end only at the depth cap (stages 3 and 4).
pub const MAX_DEPTH: Param = Param {
    name: "max-depth",
    kind: Kind::Depth,
    default: "8",
    help: "longest path kept, in bounces: 0 shows emission only, 1 adds direct light, each more one more bounce (a scene may suggest its own; not unlimited: nothing else ends a path)",
};

/// Stage 3: recursive path tracing.
pub const STAGE: Stage = Stage {
    name: "recursive-pt",
    lecture: Some("lectures/03-recursive-pt.md"),
    summary: "recursive path tracing: Kajiya, or direct + indirect (--integrator, --emission)",
    transport: Transport::Full,
    params: &[
        MAX_DEPTH,
        Param {
            name: "integrator",
            kind: Kind::Choice(&["kajiya", "direct-indirect"]),
            default: "direct-indirect",
            help: "BSDF sampling only with emission at every hit, or light sampling at every vertex plus BSDF-sampled indirect light",
        },
        Param {
            name: "emission",
            kind: Kind::Choice(&["camera-only", "camera-and-specular"]),
            default: "camera-and-specular",
            help: "direct-indirect: which rays count the emission they hit (camera-only is the lecture's first rule, and loses lights seen in mirrors)",
        },
    ],
    variants: &["--integrator kajiya", "--integrator direct-indirect"],
    build,
};

fn build(params: &Params, scene: &Scene) -> Result<Box<dyn Technique>, StageError> {
    let max_depth = bounded_depth(STAGE.name, params)?;
    let emission = match params.text("emission") {
        "camera-only" => EmissionRule::CameraOnly,
        _ => EmissionRule::CameraAndSpecular,
    };
    Ok(match params.text("integrator") {
        "kajiya" if params.origin("emission") == Origin::Given => {
            return Err(StageError::Unsuitable(
                "--emission applies to --integrator direct-indirect only: Kajiya counts emission at every hit".into(),
            ));
        }
        "kajiya" => Box::new(PerSample(Kajiya { max_depth })),
        _ => Box::new(PerSample(DirectIndirect {
            emission,
            ..DirectIndirect::new(scene, max_depth)
        })),
    })
}
