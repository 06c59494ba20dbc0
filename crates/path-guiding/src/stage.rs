//! Stage 6's entry: path guiding on stage 5's loop, with its parameters.

use crate::guide::{Fraction, SpatialFilter};
use crate::learn::MIN_FRACTION;
use crate::roulette::GuidedRoulette;
use crate::sdtree::{Growth, Orientation};
use crate::technique::{Combine, PathGuiding, Training};
use russian_roulette::iterative_pt::pt_core::Scene;
use russian_roulette::iterative_pt::pt_core::light::LightSelect;
use russian_roulette::iterative_pt::pt_core::light_sampler::LightSampler;
use russian_roulette::iterative_pt::pt_core::params::{Kind, Param, Params, UNLIMITED};
use russian_roulette::iterative_pt::pt_core::technique::{Stage, StageError, Technique, Transport};
use russian_roulette::iterative_pt::{SAMPLING, sampling};
use russian_roulette::{MAX_DEPTH, RR, RR_MIN_DEPTH, Rule, roulette};

/// `--rr-min-depth` of stage 6: stage 5's parameter with roulette from the ninth bounce.
/// Throughput roulette right after a guided bounce ends the very paths the guide sent
/// towards the light: their `beta` is small there because the mixture density `q` is large,
/// so `q_rr = 1 - beta` takes back what the guide gained. The paper's implementation starts
/// roulette at the fifth bounce (Mitsuba's `rr_depth` 5, `--rr-min-depth 4`); measured in
/// lecture 6, the ninth gives 0.85, 0.88 and 0.91 times its relMSE at equal time on
/// `two-rooms`, `cornell-ceiling` and `cornell`.
pub const GUIDED_RR_MIN_DEPTH: Param = Param {
    default: "8",
    help: "the first N bounces of a path never end by roulette (8 in path guiding: roulette on the throughput just after a guided bounce undoes the guide; see lecture 6)",
    ..RR_MIN_DEPTH
};

/// `--rr` of stage 6: stage 5's rules, and `learned`, the default (measured in lecture 6: at
/// 60 s 0.63 times the relMSE of throughput roulette on `two-rooms`, 0.93 on
/// `cornell-ceiling`, 1.12 on `cornell`).
pub const GUIDED_RR: Param = Param {
    default: "learned",
    kind: Kind::Text {
        syntax: "learned|none|fixed:Q|throughput|lecture|mitsuba",
        check: |text| parse_guided_rr(text).map(|_| ()),
    },
    help: "Russian roulette, q the probability of termination: stage 5's rules (none, fixed:Q, throughput, lecture, mitsuba), or learned (the default): q from the path's expected contribution beta Li / I, with Li the guide's learned radiance along the direction taken and I its pixel's estimate so far (the throughput rule where there is no estimate; see lecture 6)",
    ..RR
};

/// The roulette `--rr` names for stage 6 (`learned`: `None`, the rule's parameters follow),
/// or what is wrong with the text.
fn parse_guided_rr(text: &str) -> Result<Option<Rule>, String> {
    match text {
        "learned" => Ok(None),
        _ => Rule::parse(text).map(Some).map_err(|e| {
            if text.starts_with("fixed:") {
                e
            } else {
                format!("expected learned|{}", Rule::SYNTAX)
            }
        }),
    }
}

/// The D-trees' flux threshold `rho` of the paper.
pub const RHO: f32 = 0.01;

/// The D-trees' depth cap of the paper.
pub const DTREE_MAX_DEPTH: u32 = 20;

/// `--bsdf-fraction`: the probability `alpha` of sampling the BSDF instead of the guide. The
/// default is 0.75, not the paper's 0.5: with next-event estimation (which the paper ran
/// without) it had lower relMSE at equal time on all three guiding scenes (lecture 6).
pub const BSDF_FRACTION: Param = Param {
    name: "bsdf-fraction",
    kind: Kind::Text {
        syntax: "ALPHA|learn",
        check: |text| parse_fraction(text).map(|_| ()),
    },
    default: "0.75",
    help: "probability alpha of sampling the BSDF rather than the guide (0 < alpha <= 1; 1 is no guiding; the paper's 0.5 ran without light sampling), or learn: each spatial leaf learns its own",
};

/// `--spatial-filter`: where a record goes.
pub const SPATIAL_FILTER: Param = Param {
    name: "spatial-filter",
    kind: Kind::Choice(&["none", "stochastic"]),
    default: "none",
    help: "records go to the vertex's leaf, or to the leaf of the vertex jittered within a box of its leaf's size (stochastic)",
};

/// `--orientations`: whether the S-tree tells surface orientations apart.
pub const ORIENTATIONS: Param = Param {
    name: "orientations",
    kind: Kind::Choice(&["ignored", "keyed"]),
    default: "ignored",
    help: "ignored: one spatial tree (the paper); keyed: one per class of the normal facing the path (its dominant axis and sign), so that the two sides of a wall, a floor and the ceiling, the walls of a corner learn apart (less variance per sample, but longer paths: see lecture 6)",
};

/// `--iterations`: which iterations make the image.
pub const ITERATIONS: Param = Param {
    name: "iterations",
    kind: Kind::Choice(&["last", "all", "weighted"]),
    default: "all",
    help: "the image is the last iteration's samples alone (the paper), every iteration's, training included, averaged with equal weight (both unbiased), or the last four iterations' images weighted by the inverse of their estimated variance (Mueller 2019; consistent, but biased low when an iteration has few samples)",
};

/// `--pass-spp`: samples per pixel of one training pass.
pub const PASS_SPP: Param = Param {
    name: "pass-spp",
    kind: Kind::Count { min: 1, max: 1024 },
    default: "4",
    help: "samples per pixel of one pass; iteration k renders 2^k passes",
};

/// `--spatial-threshold`: the S-tree's split constant `c`.
pub const SPATIAL_THRESHOLD: Param = Param {
    name: "spatial-threshold",
    kind: Kind::Count {
        min: 1,
        max: u32::MAX,
    },
    default: "12000",
    help: "a spatial leaf splits before iteration k when it got more than c sqrt(2^k pass-spp / 4) records",
};

/// `--guiding-memory`: the SD-tree's memory cap.
pub const GUIDING_MEMORY: Param = Param {
    name: "guiding-memory",
    kind: Kind::Number {
        min: 0.001,
        max: 1e6,
    },
    default: "64",
    help: "megabytes the SD-tree may take (both D-trees of every leaf, the building sums, the S-tree); past it, leaves stop splitting and rho grows",
};

/// The fraction `--bsdf-fraction` names, or what is wrong with it.
pub fn parse_fraction(text: &str) -> Result<Fraction, String> {
    if text == "learn" {
        return Ok(Fraction::Learned);
    }
    match text.parse::<f32>() {
        Ok(a) if a > 0.0 && a <= 1.0 => Ok(Fraction::Fixed(a)),
        _ => Err(format!(
            "expected learn or a probability 0 < alpha <= 1 (the learned one stays in [{MIN_FRACTION}, {}])",
            1.0 - MIN_FRACTION
        )),
    }
}

/// Stage 6: path guiding.
pub const STAGE: Stage = Stage {
    name: "path-guiding",
    lecture: Some("lectures/06-path-guiding.md"),
    summary: "practical path guiding: directions drawn from an SD-tree of incident light learned from earlier paths, mixed with BSDF sampling",
    transport: Transport::Full,
    params: &[
        MAX_DEPTH,
        SAMPLING,
        GUIDED_RR,
        GUIDED_RR_MIN_DEPTH,
        BSDF_FRACTION,
        SPATIAL_FILTER,
        ORIENTATIONS,
        ITERATIONS,
        PASS_SPP,
        SPATIAL_THRESHOLD,
        GUIDING_MEMORY,
    ],
    variants: &[
        "",
        "--sampling bsdf",
        "--bsdf-fraction learn --spatial-filter stochastic --pass-spp 1 --rr throughput",
        "--iterations last --orientations keyed",
    ],
    build,
};

/// The technique the parameters describe.
pub fn path_guiding(params: &Params, scene: &Scene) -> Result<PathGuiding, StageError> {
    let max_depth = params.depth(MAX_DEPTH.name);
    let termination = match parse_guided_rr(params.text(GUIDED_RR.name)) {
        Ok(None) => GuidedRoulette::learned(params.count(GUIDED_RR_MIN_DEPTH.name)),
        _ => GuidedRoulette {
            roulette: roulette(params),
            learned: false,
        },
    };
    if termination.roulette.rule == Rule::None && max_depth == UNLIMITED {
        return Err(StageError::Unsuitable(
            "--rr none with --max-depth unlimited never ends a path that stays in a closed scene; give a number of bounces or a roulette rule".into(),
        ));
    }
    let fraction = parse_fraction(params.text(BSDF_FRACTION.name)).expect("the table checked it");
    let filter = match params.text(SPATIAL_FILTER.name) {
        "stochastic" => SpatialFilter::Stochastic,
        _ => SpatialFilter::None,
    };
    Ok(PathGuiding {
        max_depth,
        sampling: sampling(params),
        roulette: termination,
        lights: LightSampler::new(scene, LightSelect::Power),
        training: Training {
            pass_spp: params.count(PASS_SPP.name),
            split: f64::from(params.count(SPATIAL_THRESHOLD.name)),
            growth: Growth {
                rho: RHO,
                max_depth: DTREE_MAX_DEPTH,
                memory: (params.number(GUIDING_MEMORY.name) * 1e6) as usize,
            },
            fraction,
            filter,
            orientation: match params.text(ORIENTATIONS.name) {
                "keyed" => Orientation::Keyed,
                _ => Orientation::Ignored,
            },
            combine: match params.text(ITERATIONS.name) {
                "last" => Combine::Last,
                "weighted" => Combine::Weighted,
                _ => Combine::All,
            },
        },
    })
}

fn build(params: &Params, scene: &Scene) -> Result<Box<dyn Technique>, StageError> {
    Ok(Box::new(path_guiding(params, scene)?))
}
