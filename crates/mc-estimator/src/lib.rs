//! Stage 1 of the lecture: Monte Carlo estimates of the reflection equation
//!
//! ```text
//! Lr(p, wo) = ∫_H fr(p, wi -> wo) Li(p, wi) cos(theta_i) dwi
//! ```
//!
//! in its two forms: sampling solid angle (`wi ~ p(w)`, estimate `fr Li cos / p`) and
//! sampling points `p'` on the lights (estimate `fr Le G / p(p')` with the geometry term
//! `G = V cos(theta) cos(theta') / |p - p'|^2`). Each estimator in [`estimators`] takes a
//! [`ShadingPoint`] and returns one sample; [`DirectLighting`] is the integrator that adds
//! them to the emission seen by the camera.
//!
//! Later stages call these estimators for their direct-lighting part.

pub mod direct;
pub mod estimators;
pub mod shading;
pub mod stage;
pub mod strategy;

pub use direct::DirectLighting;
pub use pt_core;
pub use pt_core::Estimate;
pub use shading::ShadingPoint;
pub use stage::STAGE;
pub use strategy::{Heuristic, Strategy};
