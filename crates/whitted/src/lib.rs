//! Stage 2 of the lecture: Whitted's recursive ray tracer (1979/80).
//!
//! Always send rays to the light sources unless the surface is a mirror or glass; at mirrors
//! and glass recursively trace the reflected ray (`wr = -wo + 2 (wo . n) n`) and the
//! transmitted ray (Snell's law `eta_i sin(theta_i) = eta_t sin(theta_t)`), weighted by
//! the Fresnel reflectance `F` and `1 - F`, up to a maximum depth in bounces, where a hit
//! returns only its emission.
//! Under total internal reflection no transmitted ray exists and `F = 1`.
//!
//! The optics live in [`pt_core::optics`] (`reflect`, `refract`, `fresnel_dielectric`); the
//! light sampling on other surfaces is stage 1's [`mc_estimator::estimators::light_sampling`].

mod integrator;
mod stage;

pub use integrator::{Ambient, GlassMode, Whitted};
pub use mc_estimator;
pub use mc_estimator::pt_core;
pub use stage::{STAGE, bounded_depth};
