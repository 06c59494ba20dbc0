//! Stage 5 of the lecture: Russian roulette.
//!
//! The path loop of stage 4 runs until `max_depth`, spending as much work on paths that
//! carry almost nothing as on the others. Russian roulette ends a path after a bounce with
//! probability `q` (the probability of termination) and scales the survivors' contribution
//! by `1 / (1 - q)`, which keeps the estimator unbiased:
//!
//! ```text
//! (1 - q) E[X / (1 - q)] + q E[0] = E[X]       for any q in [0, 1)
//! ```
//!
//! [`Roulette`] is a [`Termination`](iterative_pt::policy::Termination) policy plugged into
//! stage 4's loop (no copy of it): `fixed:Q` is the lecture's first version, `throughput`
//! its second made correct (`q = max(0, 1 - max(beta eta_scale))`), `lecture` its second
//! taken literally (`q = 1 - max(beta)`, biased where `max(beta) > 1`), `mitsuba` Mitsuba 3's
//! rule. With roulette a path needs no depth cap: the stage's default is `--max-depth
//! unlimited`.

pub mod roulette;
mod stage;

pub use iterative_pt;
pub use iterative_pt::pt_core;
pub use roulette::{Roulette, Rule, throughput_q};
pub use stage::{MAX_DEPTH, RR, RR_MIN_DEPTH, STAGE, roulette};
