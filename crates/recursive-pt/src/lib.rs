//! Stage 3 of the lecture: the rendering equation solved by recursion.
//!
//! ```text
//! L(p, wo) = Le(p, wo) + ∫ fr(p, wi -> wo) L(tr(p, wi), -wi) cos(theta_i) dwi
//! ```
//!
//! [`Kajiya`] (1986) samples one direction per bounce from the BSDF and counts emission at
//! every hit. [`DirectIndirect`] partitions the incident light into direct (stage 1's
//! estimators, at every vertex) and indirect (the recursion), which lowers variance because
//! small lights are found by light sampling instead of by chance.
//!
//! Depth: the camera ray's hit is at depth 0; a vertex at depth `k` has `k` bounces behind it.
//! `max_depth = d` keeps paths of at most `d` bounces (see lectures/04-iterative-pt.md for
//! how this relates to Mitsuba 3's and pbrt-v4's settings).

mod direct_indirect;
mod kajiya;
mod stage;

pub use direct_indirect::{DirectIndirect, EmissionRule};
pub use kajiya::Kajiya;
pub use stage::{MAX_DEPTH, STAGE};
pub use whitted;
pub use whitted::mc_estimator;
pub use whitted::pt_core;
