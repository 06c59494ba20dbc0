//! Roulette driven by the learned radiance (after Vorba and Křivánek 2016, "Adjoint-driven
//! Russian roulette and splitting"; the roulette half: their splitting was measured and
//! did not win, lecture 6).
//!
//! Throughput roulette guesses what a path can still bring from `beta` alone, so it ends
//! the paths the guide just sent towards the light as readily as those it sent into the
//! dark: their `beta` is small because the mixture density was large. The guide knows
//! better: after a bounce in direction `wi`, the path can expect to bring `beta Li(wi)`,
//! with `Li(wi)` the learned estimate ([`Guide::incident`]), and the pixel it is for is
//! worth about `I` (the image after the last finished iteration, averaged over the 5 x 5
//! pixels around it: a few samples per pixel are too noisy to judge by). Their ratio is the
//! path's expected contribution relative to its pixel,
//!
//! ```text
//! r = beta Li(wi) / I,        q = max(0, 1 - max(r / r_low, s_min)),
//! ```
//!
//! with `r_low = 2 / (1 + s)` the lower edge of Vorba and Křivánek's weight window (centred
//! on 1, upper edge `s` times the lower, `s = 5`): a path worth less than a third of its
//! pixel survives with probability `r / r_low`, and the survivors, their `beta` divided by
//! it, are worth `r_low`. Paths worth more play no roulette. Like every roulette with
//! `q < 1` this is unbiased whatever the estimates are; they only decide how well it works.
//! The survival floor `s_min = 0.2` bounds what a path the estimates misjudge can gain by
//! surviving (at most `1 / s_min` times its weight), so a learned estimate that is far too
//! low brings noise, not fireflies (measured in lecture 6: 0.2 did as well as 0.05 or
//! better). Where there is no estimate (the first iteration, delta vertices, directions the
//! guide has learned nothing about, a black pixel) the throughput rule decides.
//!
//! [`Guide::incident`]: crate::guide::Guide

use russian_roulette::iterative_pt::policy::Termination;
use russian_roulette::iterative_pt::pt_core::Rgb;
use russian_roulette::{Roulette, Rule};

/// The weight window's ratio `s` of its upper to its lower edge (Vorba and Křivánek's 5).
pub const WINDOW_RATIO: f32 = 5.0;

/// The lower edge `r_low = 2 / (1 + s)` of the weight window centred on 1.
pub const WINDOW_LOW: f32 = 2.0 / (1.0 + WINDOW_RATIO);

/// The smallest survival probability `s_min` of the learned rule.
pub const MIN_SURVIVAL: f32 = 0.2;

// ANCHOR: learned_q
/// The learned rule's `q = max(0, 1 - max(r / r_low, s_min))` for a path whose expected
/// contribution relative to its pixel is `r`, or `None` where that is 0 (no roulette).
pub fn learned_q(r: f32) -> Option<f32> {
    let survival = (r / WINDOW_LOW).max(MIN_SURVIVAL);
    (survival < 1.0).then_some(1.0 - survival)
}
// ANCHOR_END: learned_q

/// Stage 5's roulette, or the learned rule where the guide has an estimate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GuidedRoulette {
    /// Stage 5's rule, and the bounces exempt from any roulette.
    pub roulette: Roulette,
    /// Whether the learned rule decides where there is an estimate (`--rr learned`); stage
    /// 5's throughput rule decides elsewhere.
    pub learned: bool,
}

impl Termination for GuidedRoulette {
    #[inline]
    fn q(
        &self,
        depth: u32,
        beta: Rgb,
        eta_scale: f32,
        expected: impl FnOnce() -> Option<f32>,
    ) -> Option<f32> {
        if depth <= self.roulette.min_depth {
            return None;
        }
        match self.learned.then(expected).flatten() {
            Some(r) => learned_q(r),
            None => self.roulette.q(depth, beta, eta_scale, || None),
        }
    }

    fn name(&self) -> String {
        if self.learned {
            format!("-rr-learned-m{}", self.roulette.min_depth)
        } else {
            self.roulette.name()
        }
    }
}

impl GuidedRoulette {
    /// The learned rule with the throughput rule where it has no estimate, from bounce
    /// `min_depth + 1`.
    pub fn learned(min_depth: u32) -> Self {
        GuidedRoulette {
            roulette: Roulette {
                rule: Rule::Throughput,
                min_depth,
            },
            learned: true,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Paths worth a third of their pixel or more play no roulette; below, the survivors are
    /// worth `r_low`; the floor holds; without an estimate, or before `min_depth`, stage 5's
    /// rule decides.
    #[test]
    fn the_window_decides_where_there_is_an_estimate() {
        assert_eq!(learned_q(WINDOW_LOW), None);
        assert_eq!(learned_q(10.0), None);
        let r = 0.1;
        let q = learned_q(r).expect("played");
        assert!(
            (r / (1.0 - q) - WINDOW_LOW).abs() < 1e-6,
            "survivors at r_low"
        );
        assert!((learned_q(1e-9).expect("played") - (1.0 - MIN_SURVIVAL)).abs() < 1e-6);

        let rule = GuidedRoulette::learned(2);
        let beta = Rgb::splat(0.5);
        assert_eq!(rule.q(3, beta, 1.0, || Some(10.0)), None);
        assert_eq!(rule.q(3, beta, 1.0, || None), Some(0.5), "throughput");
        assert_eq!(rule.q(2, beta, 1.0, || Some(0.01)), None, "exempt");
        let off = GuidedRoulette {
            learned: false,
            ..rule
        };
        assert_eq!(off.q(3, beta, 1.0, || Some(10.0)), Some(0.5));
    }
}
