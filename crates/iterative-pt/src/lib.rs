//! Stage 4 of the lecture: the path tracer as a loop.
//!
//! The rendering equation expanded into a sum over paths of length `n`,
//! `P(p_n) = ∫ Le T(p_n)`, is estimated one path at a time: the path throughput
//! `beta *= fr cos / pdf` is carried along the loop, and `beta * Ld` is added at every vertex.
//! Light sampling and BSDF sampling are combined by MIS (power heuristic) by default; the
//! NEE-only and BSDF-only variants reproduce stage 3's [`recursive_pt::DirectIndirect`] and
//! [`recursive_pt::Kajiya`].
//!
//! The loop is generic over three small [`policy`] traits — when to stop
//! ([`policy::Termination`]), how to choose the next direction ([`policy::DirectionSampler`]),
//! what to record at each vertex ([`policy::Recorder`]) — so Russian roulette (stage 5) and
//! path guiding (stage 6) plug into this loop instead of copying it.
//!
//! # Depth
//! | here (`max_depth`) | meaning | Mitsuba 3 `max_depth` | pbrt-v4 `maxdepth` |
//! |---|---|---|---|
//! | 0 | emission seen by camera rays only | 1 | 0 |
//! | 1 | + direct light (one bounce) | 2 | 1 |
//! | d | paths of at most d bounces | d + 1 | d |
//!
//! Mitsuba counts path segments including the camera ray (`max_depth = 1` shows emitters
//! only); pbrt-v4 and this workspace count bounces.

pub mod path;
pub mod policy;
mod stage;

pub use path::{PathTracer, Sampling};
pub use recursive_pt;
pub use recursive_pt::mc_estimator;
pub use recursive_pt::pt_core;
pub use stage::{SAMPLING, STAGE, sampling};
