//! The learned BSDF-sampling fraction of a spatial leaf (after Müller 2019, "Practical path
//! guiding in production"): `alpha = logistic(theta)`, with `theta` fitted by Adam to the
//! paths recorded in the leaf.
//!
//! The loss is the Kullback-Leibler divergence from the normalised product `F = fr Li cos`
//! to the one-sample mixture `q = alpha p_bsdf + (1 - alpha) p_guide`. Its derivative,
//! estimated from a direction drawn with density `pdf`, is
//!
//! ```text
//! dKL / dalpha ≈ -(F / pdf) (p_bsdf - p_guide) / q,     dalpha / dtheta = alpha (1 - alpha)
//! ```
//!
//! (up to the unknown normalisation of `F`, which Adam's per-parameter scaling absorbs), plus
//! a small L2 penalty on `theta`. Updates are applied when the records are merged, in their
//! fixed order, so the learned fractions are deterministic.

/// Adam's step size.
const LEARNING_RATE: f32 = 0.01;
/// Adam's decay of the first moment.
const BETA1: f32 = 0.9;
/// Adam's decay of the second moment.
const BETA2: f32 = 0.999;
/// Adam's regulariser of the step.
const EPSILON: f32 = 1e-8;
/// The weight of the L2 penalty on `theta`, which keeps it from running off where the
/// gradient is tiny.
const L2: f32 = 0.001;
/// The learned fraction stays in `[MIN_FRACTION, 1 - MIN_FRACTION]`: BSDF sampling keeps
/// some probability everywhere (where the guide's density is zero it is the only technique
/// that reaches a direction, so a tiny fraction would bring fireflies), and so does the guide.
pub const MIN_FRACTION: f32 = 0.05;

/// What one recorded direction says about the fraction: its estimate `F / pdf` of the
/// product `fr Li cos` over the density it was drawn with, and the densities of the two
/// techniques there.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FractionSample {
    /// The leaf whose fraction drew the direction.
    pub leaf: u32,
    /// `fr Li cos / pdf`, averaged over the colour channels.
    pub product: f32,
    /// The density with which the direction was drawn.
    pub pdf: f32,
    /// The BSDF's density of the direction.
    pub p_bsdf: f32,
    /// The guide's density of the direction.
    pub p_guide: f32,
}

/// Adam's state for one leaf's `theta`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FractionLearner {
    theta: f32,
    first: f32,
    second: f32,
    steps: u32,
}

impl FractionLearner {
    /// The BSDF-sampling fraction: `logistic(theta)`, kept within
    /// [`MIN_FRACTION`]`..=1 - MIN_FRACTION`; 0.5 before any update.
    #[inline]
    pub fn fraction(&self) -> f32 {
        (1.0 / (1.0 + (-self.theta).exp())).clamp(MIN_FRACTION, 1.0 - MIN_FRACTION)
    }

    /// One Adam step on the gradient that sample `s` gives.
    pub fn learn(&mut self, s: &FractionSample) {
        let alpha = self.fraction();
        let q = alpha * s.p_bsdf + (1.0 - alpha) * s.p_guide;
        if !(q > 0.0 && s.pdf > 0.0 && s.product.is_finite()) {
            return;
        }
        let d_alpha = -s.product * (s.p_bsdf - s.p_guide) / q;
        let gradient = d_alpha * alpha * (1.0 - alpha) + L2 * self.theta;
        if !gradient.is_finite() {
            return;
        }
        self.steps += 1;
        self.first = BETA1 * self.first + (1.0 - BETA1) * gradient;
        self.second = BETA2 * self.second + (1.0 - BETA2) * gradient * gradient;
        let t = self.steps as i32;
        let rate = LEARNING_RATE * (1.0 - BETA2.powi(t)).sqrt() / (1.0 - BETA1.powi(t));
        self.theta -= rate * self.first / (self.second.sqrt() + EPSILON);
        self.theta = self.theta.clamp(-20.0, 20.0);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Where the guide's density is where the product is, the fraction falls; where the
    /// BSDF's is, it rises.
    #[test]
    fn the_fraction_follows_the_better_technique() {
        let mut guide_wins = FractionLearner::default();
        let mut bsdf_wins = FractionLearner::default();
        for k in 0..2000 {
            let product = 1.0 + (k % 3) as f32;
            let good = FractionSample {
                leaf: 0,
                product,
                pdf: 1.0,
                p_bsdf: 0.2,
                p_guide: 3.0,
            };
            guide_wins.learn(&good);
            bsdf_wins.learn(&FractionSample {
                p_bsdf: 3.0,
                p_guide: 0.2,
                ..good
            });
        }
        assert!(guide_wins.fraction() < 0.2, "{}", guide_wins.fraction());
        assert!(bsdf_wins.fraction() > 0.8, "{}", bsdf_wins.fraction());
        assert_eq!(FractionLearner::default().fraction(), 0.5);
    }
}
