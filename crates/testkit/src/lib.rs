//! `pt-testkit`: the statistical test machinery the stages' tests share, so that every stage
//! (and the sampling routines a later stage adds) is tested by one harness, not by copies.
//!
//! - [`chi2`]: chi-square goodness-of-fit tests of sampling routines against their densities.
//! - [`bsdf`]: the well-formedness of BSDF samples, for property tests of every material.
//! - [`ztest`]: per-pixel Z-tests of two films, the normal quantile and Šidák-corrected
//!   critical values.
//! - [`random`]: proptest strategies for random floats, vectors, shapes and small scenes.
//! - [`known`]: the known-answer scenes and their answers in closed form.
//!
//! Only ever a dev-dependency. pt-core's integration tests may use it too (cargo allows that
//! dev-dependency cycle: they link the same pt-core as this crate); pt-core's unit tests must
//! not, since they are built against a second copy of pt-core whose types differ from ours.

pub mod bsdf;
pub mod chi2;
pub mod known;
pub mod random;
pub mod ztest;

/// The per-test significance level that keeps the family-wise level at `alpha` over `n`
/// independent tests (Šidák's correction): `1 - (1 - alpha)^(1/n)`.
///
/// # Panics
/// If `alpha` is not in `(0, 1)` or `n` is zero.
pub fn sidak_alpha(alpha: f64, n: usize) -> f64 {
    assert!(
        alpha > 0.0 && alpha < 1.0,
        "a significance level lies in (0, 1), got {alpha}"
    );
    assert!(n > 0, "Šidák's correction needs at least one test");
    1.0 - (1.0 - alpha).powf(1.0 / n as f64)
}

#[cfg(test)]
mod tests {
    use super::sidak_alpha;

    /// One test keeps the level; 27 tests at 0.01 give 3.72e-4 and 28 (stage 1's chi-square
    /// suite) 3.59e-4; the
    /// corrected level is a little above Bonferroni's `alpha / n`.
    #[test]
    fn sidak_alpha_matches_known_levels() {
        assert!((sidak_alpha(0.05, 1) - 0.05).abs() < 1e-15);
        assert!((sidak_alpha(0.01, 27) - 3.7216e-4).abs() < 1e-8);
        assert!((sidak_alpha(0.01, 28) - 3.5888e-4).abs() < 1e-8);
        let (alpha, n) = (0.01, 1728);
        let a = sidak_alpha(alpha, n);
        assert!(a > alpha / n as f64 && a < 1.01 * alpha / n as f64, "{a}");
    }
}
