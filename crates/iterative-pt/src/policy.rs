//! The three policies the path loop is generic over, with the defaults that reproduce
//! stage 3.

use recursive_pt::mc_estimator::ShadingPoint;
use recursive_pt::pt_core::glam::Vec3;
use recursive_pt::pt_core::material::BsdfSample;
use recursive_pt::pt_core::{Rgb, Sampler};

// ANCHOR: termination
/// When to stop a path before `max_depth`: Russian roulette's probability of termination.
pub trait Termination: Sync {
    /// The probability `q` of ending the path after the bounce that brought it to `depth`
    /// (bounces so far) with throughput `beta`, or `None` to play no roulette there (then no
    /// random number is drawn). The loop ends the path with probability `q` and divides the
    /// survivors' `beta` by `1 - q`. `eta_scale` is the product of the squared relative
    /// indices crossed, which `beta` contains as `1 / eta^2` factors. `expected()`, where the
    /// direction sampler has learned the radiance `Li` arriving along the direction just
    /// taken and the path an estimate `I` of its pixel, is the path's expected contribution
    /// relative to its pixel, `r = beta Li / I` (channel averages); `None` elsewhere. It is a
    /// function because it costs a look-up: a rule calls it only where it decides by it.
    fn q(
        &self,
        depth: u32,
        beta: Rgb,
        eta_scale: f32,
        expected: impl FnOnce() -> Option<f32>,
    ) -> Option<f32>;

    /// A short name for the integrator's name.
    fn name(&self) -> String;
}
// ANCHOR_END: termination

/// Never stop early: only `max_depth` ends a path (stage 3's behaviour).
#[derive(Clone, Copy, Debug, Default)]
pub struct NoTermination;

impl Termination for NoTermination {
    #[inline]
    fn q(&self, _: u32, _: Rgb, _: f32, _: impl FnOnce() -> Option<f32>) -> Option<f32> {
        None
    }

    fn name(&self) -> String {
        String::new()
    }
}

// ANCHOR: direction_sampler
/// How to choose the direction in which a path continues.
pub trait DirectionSampler: Sync {
    /// What the sampler looks up once per vertex for its `sample` and `pdf` there (path
    /// guiding: the learned distribution at the point); `()` where there is nothing to look
    /// up.
    type Local: Copy;

    /// The lookup at `sp`, which the loop makes once and hands to `sample` and `pdf`.
    fn local(&self, sp: &ShadingPoint) -> Self::Local;

    /// Samples the next direction at `sp`; `weight` is `fr |cos| / pdf`.
    fn sample(
        &self,
        sp: &ShadingPoint,
        local: Self::Local,
        sampler: &mut Sampler,
    ) -> Option<BsdfSample>;

    /// Density in solid angle with which [`DirectionSampler::sample`] returns `wi` (0 for
    /// delta lobes): MIS weighs light samples against it.
    fn pdf(&self, sp: &ShadingPoint, local: Self::Local, wi: Vec3) -> f32;

    /// The sampler's learned estimate of the radiance arriving at `sp` along `wi` (averaged
    /// over the channels), for roulette that weighs what a path can still bring; `None`
    /// where it has learned nothing (the default: BSDF sampling learns nothing).
    #[inline]
    fn incident(&self, _sp: &ShadingPoint, _local: Self::Local, _wi: Vec3) -> Option<f32> {
        None
    }

    /// A short name for the integrator's name.
    fn name(&self) -> String;
}
// ANCHOR_END: direction_sampler

/// Sample the BSDF (stage 3's behaviour).
#[derive(Clone, Copy, Debug, Default)]
pub struct BsdfDirections;

impl DirectionSampler for BsdfDirections {
    type Local = ();

    #[inline]
    fn local(&self, _: &ShadingPoint) {}

    #[inline]
    fn sample(&self, sp: &ShadingPoint, _: (), sampler: &mut Sampler) -> Option<BsdfSample> {
        let u_lobe = sp.bsdf.next_lobe_choice(sampler);
        sp.bsdf.sample(sp.wo, u_lobe, sampler.next_2d())
    }

    #[inline]
    fn pdf(&self, sp: &ShadingPoint, _: (), wi: Vec3) -> f32 {
        sp.bsdf.pdf(sp.wo, wi)
    }

    fn name(&self) -> String {
        String::new()
    }
}

// ANCHOR: recorder
/// What to record along a path (path guiding learns from it). The loop returns the path's
/// state when the path ends ([`PathTracer::trace`](crate::PathTracer::trace)), so a
/// technique can collect it without shared mutable state.
pub trait Recorder: Sync {
    /// Per-path state, created empty for every camera sample.
    type Path: Default;

    /// A vertex chose direction `s` with throughput `beta` (before `s.weight` is applied).
    fn vertex(&self, path: &mut Self::Path, sp: &ShadingPoint, s: &BsdfSample, beta: Rgb);

    /// `l` was added to the sample's radiance estimate (it arrived through every vertex
    /// recorded so far).
    fn radiance(&self, path: &mut Self::Path, l: Rgb);
}
// ANCHOR_END: recorder

/// Record nothing.
#[derive(Clone, Copy, Debug, Default)]
pub struct NoRecorder;

impl Recorder for NoRecorder {
    type Path = ();

    #[inline]
    fn vertex(&self, _: &mut (), _: &ShadingPoint, _: &BsdfSample, _: Rgb) {}

    #[inline]
    fn radiance(&self, _: &mut (), _: Rgb) {}
}
