//! One Monte Carlo sample of the reflected direct light `Lr(p, wo)`, by strategy.
//!
//! Every function returns an unbiased one-sample estimate; averaging `N` of them gives the
//! estimator `(1/N) sum_j f(X_j) / p(X_j)`.

mod bsdf_sampling;
mod environment;
mod hemisphere;
mod light_sampling;
mod mis;

pub use bsdf_sampling::bsdf_sampling;
pub use environment::environment;
pub use hemisphere::{cosine_hemisphere, uniform_hemisphere};
pub use light_sampling::light_sampling;
pub use mis::{emission_mis_weight, light_sample_mis, mis};
