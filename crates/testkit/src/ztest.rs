//! Per-pixel Z-tests of two films with the same expected image, and the critical values for
//! many such tests at once.
//!
//! Two renders of one image by different (unbiased) estimators agree when, in every pixel
//! channel, the difference of their means is within `z` times its standard error
//! `sqrt(var_a / n_a + var_b / n_b)` (both films' Welford variances of the mean). With the
//! two-sided critical value `z = Phi^-1(1 - alpha / 2)` a correct pair accepts a fraction
//! `1 - alpha` of the channels on average ([`agreement_at`]); to accept *every* channel with
//! family-wise level `alpha`, each test runs at Šidák's level ([`sidak_critical_z`]).

use crate::sidak_alpha;
use pt_core::film::Film;

/// Statistical agreement of two renders with the same expected image.
#[derive(Clone, Copy, Debug)]
pub struct Agreement {
    /// Fraction of pixel channels whose two-sided Z-test accepts at the critical value used.
    pub accepted: f64,
    /// Difference of the image means in combined standard errors.
    pub mean_z: f64,
}

/// Compares two films pixel by pixel (Z-test on the means with both variances, alpha = 0.01
/// two-sided, critical value 2.576) and as a whole (image means).
pub fn agreement(a: &Film, b: &Film) -> Agreement {
    agreement_at(a, b, 2.576)
}

/// [`agreement`] with a given critical value of the per-channel two-sided Z-test. Channels
/// whose means differ by less than `1e-9` accept even with zero variance (black in both).
pub fn agreement_at(a: &Film, b: &Film, critical_z: f64) -> Agreement {
    let mut accepted = 0usize;
    let mut total = 0usize;
    for (pa, pb) in a.pixels.iter().zip(&b.pixels) {
        for c in 0..3 {
            let (ea, eb) = (pa.channels[c], pb.channels[c]);
            let se = (ea.variance_of_mean() + eb.variance_of_mean()).sqrt();
            let d = (ea.mean - eb.mean).abs();
            total += 1;
            if d <= critical_z * se || d < 1e-9 {
                accepted += 1;
            }
        }
    }
    let (ma, sa) = a.mean_with_standard_error();
    let (mb, sb) = b.mean_with_standard_error();
    Agreement {
        accepted: accepted as f64 / total as f64,
        mean_z: (ma - mb).abs() / (sa * sa + sb * sb).sqrt(),
    }
}

/// The two-sided critical value of `n` independent Z-tests with family-wise level `alpha`:
/// `Phi^-1(1 - alpha_i / 2)` with Šidák's per-test level `alpha_i = 1 - (1 - alpha)^(1/n)`
/// ([`sidak_alpha`]). A correct pair of films passes all `n` tests at once with probability
/// `1 - alpha`; e.g. `alpha = 0.01` over the 24 x 24 x 3 channels of a small render gives
/// `alpha_i = 5.8e-6` and a critical `|z|` of 4.533.
///
/// # Panics
/// If `alpha` is not in `(0, 1)` or `n` is zero.
pub fn sidak_critical_z(alpha: f64, n: usize) -> f64 {
    // The lower tail keeps alpha_i / 2 exact, where 1 - alpha_i / 2 would round.
    -normal_quantile(0.5 * sidak_alpha(alpha, n))
}

/// The standard normal quantile `Phi^-1(p)`, the `z` with `P(Z <= z) = p`, for `p` in
/// `(0, 1)`: Wichura's algorithm AS241 (`PPND16`, Applied Statistics 37(3), 1988), rational
/// approximations accurate to about 1e-16 relative, in the centre `|p - 1/2| <= 0.425` and in
/// the two tails (down to `p` near `f64::MIN_POSITIVE`).
///
/// # Panics
/// If `p` is not in `(0, 1)`.
pub fn normal_quantile(p: f64) -> f64 {
    assert!(
        p > 0.0 && p < 1.0,
        "the normal quantile needs p in (0, 1), got {p}"
    );
    // Coefficients from the highest power down; each denominator's constant term is 1.
    const CENTRAL_NUM: [f64; 8] = [
        2509.0809287301227,
        33430.57558358813,
        67265.7709270087,
        45921.95393154987,
        13731.69376550946,
        1971.5909503065513,
        133.14166789178438,
        3.3871328727963665,
    ];
    const CENTRAL_DEN: [f64; 8] = [
        5226.495278852854,
        28729.085735721943,
        39307.89580009271,
        21213.794301586597,
        5394.196021424751,
        687.1870074920579,
        42.31333070160091,
        1.0,
    ];
    const NEAR_NUM: [f64; 8] = [
        0.0007745450142783414,
        0.022723844989269184,
        0.2417807251774506,
        1.2704582524523684,
        3.6478483247632045,
        5.769497221460691,
        4.630337846156546,
        1.4234371107496835,
    ];
    const NEAR_DEN: [f64; 8] = [
        1.0507500716444169e-09,
        0.0005475938084995345,
        0.015198666563616457,
        0.14810397642748008,
        0.6897673349851,
        1.6763848301838038,
        2.053191626637759,
        1.0,
    ];
    const FAR_NUM: [f64; 8] = [
        2.0103343992922881e-07,
        2.7115555687434876e-05,
        0.0012426609473880784,
        0.026532189526576124,
        0.29656057182850487,
        1.7848265399172913,
        5.463784911164114,
        6.657904643501103,
    ];
    const FAR_DEN: [f64; 8] = [
        2.0442631033899397e-15,
        1.421511758316446e-07,
        1.8463183175100548e-05,
        0.0007868691311456133,
        0.014875361290850615,
        0.1369298809227358,
        0.599832206555888,
        1.0,
    ];
    let horner = |c: &[f64; 8], x: f64| c.iter().fold(0.0, |acc, &ci| acc * x + ci);
    let q = p - 0.5;
    if q.abs() <= 0.425 {
        let r = 0.180625 - q * q;
        return q * horner(&CENTRAL_NUM, r) / horner(&CENTRAL_DEN, r);
    }
    // r = sqrt(-ln(tail probability)), from 1.3 at the centre's edge to 27 at p = 1e-308.
    let r = (-(if q < 0.0 { p } else { 1.0 - p }).ln()).sqrt();
    let z = if r <= 5.0 {
        let r = r - 1.6;
        horner(&NEAR_NUM, r) / horner(&NEAR_DEN, r)
    } else {
        let r = r - 5.0;
        horner(&FAR_NUM, r) / horner(&FAR_DEN, r)
    };
    if q < 0.0 { -z } else { z }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn assert_close(got: f64, exact: f64, what: &str) {
        assert!(
            (got - exact).abs() <= 1e-14 * exact.abs().max(1.0),
            "{what}: {got} vs {exact}"
        );
    }

    /// Quantiles in all three regions of AS241 against `sqrt(2) erf^-1(2p - 1)` at the `f64`
    /// nearest each `p` (mpmath at 40 digits, rounded to `f64`), and the symmetry
    /// `Phi^-1(1 - p) = -Phi^-1(p)`.
    #[test]
    fn normal_quantile_matches_known_quantiles() {
        assert_eq!(normal_quantile(0.5), 0.0);
        assert_close(normal_quantile(0.8), 0.841_621_233_572_914_4, "z(0.8)");
        assert_close(normal_quantile(0.975), 1.959_963_984_540_053_8, "z(0.975)");
        assert_close(normal_quantile(0.995), 2.575_829_303_548_900_4, "z(0.995)");
        assert_close(normal_quantile(0.999), 3.090_232_306_167_813, "z(0.999)");
        assert_close(normal_quantile(1e-3), -3.090_232_306_167_813_6, "z(1e-3)");
        assert_close(normal_quantile(1e-20), -9.262_340_089_798_407, "z(1e-20)");
        assert_close(normal_quantile(1e-300), -37.047_096_299_361_2, "z(1e-300)");
        assert_close(
            normal_quantile(1.0 - 5.8e-6 / 2.0),
            4.533_551_923_617_952,
            "z(1 - 5.8e-6 / 2)",
        );
        // Powers of two, so that 1 - p and 1 - (1 - p) are exact.
        for p in [0.375, 0.125, 2f64.powi(-10), 2f64.powi(-30), 2f64.powi(-50)] {
            assert_eq!(normal_quantile(1.0 - p), -normal_quantile(p), "p = {p}");
        }
    }

    /// The quantile is increasing across the boundaries of AS241's three regions.
    #[test]
    fn normal_quantile_is_monotonic() {
        let mut last = f64::NEG_INFINITY;
        for k in 1..4000 {
            let p = 10f64.powf(-(k as f64) / 100.0);
            let z = -normal_quantile(p);
            assert!(z > last, "z({p}) = {z} after {last}");
            last = z;
        }
    }

    /// One test at 0.01 is the usual two-sided 2.576; 24 x 24 x 3 channels at 0.01 overall
    /// need 4.533 (mpmath: 4.53296484949695).
    #[test]
    fn sidak_critical_z_matches_known_values() {
        assert_close(sidak_critical_z(0.01, 1), 2.575_829_303_548_900_4, "n = 1");
        let z = sidak_critical_z(0.01, 24 * 24 * 3);
        assert!((z - 4.532_964_849_496_952).abs() < 1e-9, "{z}");
    }
}
