//! Stage 6 of the lecture: path guiding.
//!
//! The path loop samples `wi` in proportion to `fr`, but the integrand is
//! `fr Li cos(theta)`: where the light arrives from a few directions that the BSDF does not
//! favour (through a slit, off a bright patch of ceiling), most paths miss it. Path guiding
//! learns the distribution of incident light from the paths already traced and samples from
//! it, mixed with the BSDF:
//!
//! ```text
//! Lo(x, wo) ≈ fr(x, wi, wo) Li(x, wi) |cos(theta_i)| / q(wi),
//! q(wi) = alpha p_bsdf(wi) + (1 - alpha) p_guide(x, wi)
//! ```
//!
//! This is practical path guiding (Müller, Gross and Novák 2017): the learned distribution is
//! an SD-tree ([`sdtree`]), a binary tree over space whose leaves hold quadtrees over
//! directions ([`quadtree`]); it is a [`DirectionSampler`](iterative_pt::policy::DirectionSampler)
//! and a [`Recorder`](iterative_pt::policy::Recorder) of stage 4's loop ([`guide`]), with
//! roulette driven by the learned radiance ([`roulette`]; stage 5's rules as options),
//! rendered in iterations of doubling length that each learn from the one before
//! ([`technique`]). The learned BSDF fraction of Müller 2019 is in [`learn`].

pub mod guide;
pub mod learn;
pub mod quadtree;
pub mod roulette;
pub mod sdtree;
mod stage;
pub mod technique;

pub use guide::{Fraction, Guide, GuideRecorder, SpatialFilter};
pub use quadtree::QuadTree;
pub use russian_roulette;
pub use russian_roulette::iterative_pt;
pub use russian_roulette::iterative_pt::pt_core;
pub use sdtree::SdTree;
pub use stage::{
    BSDF_FRACTION, DTREE_MAX_DEPTH, GUIDED_RR, GUIDED_RR_MIN_DEPTH, GUIDING_MEMORY, ITERATIONS,
    PASS_SPP, RHO, SPATIAL_FILTER, SPATIAL_THRESHOLD, STAGE, parse_fraction, path_guiding,
};
pub use technique::{Combine, Iteration, PathGuiding, Training, WEIGHTED_ITERATIONS};
