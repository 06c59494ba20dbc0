//! Error of an image against a reference: the numbers every run-time-versus-error claim uses.

/// Offset in the relative MSE denominator that keeps dark reference pixels from dominating
/// (as tev does): `relMSE = mean((I - R)^2 / (R^2 + 0.01))`.
pub const RELMSE_EPSILON: f64 = 0.01;

/// Error of an image `a` against a reference `b`, over all pixels and channels.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct ErrorMetrics {
    /// Mean squared error `mean((a - b)^2)`.
    pub mse: f64,
    /// Root mean squared error.
    pub rmse: f64,
    /// Relative MSE `mean((a - b)^2 / (b^2 + 0.01))`.
    pub relmse: f64,
    /// Mean absolute error `mean(|a - b|)`.
    pub mae: f64,
    /// Mean of `a`.
    pub mean_a: f64,
    /// Mean of `b`.
    pub mean_b: f64,
}

/// Compares two images given as equally long slices of linear values.
///
/// # Panics
/// If the slices differ in length or are empty.
pub fn compare(a: &[f32], b: &[f32]) -> ErrorMetrics {
    assert!(
        !a.is_empty() && a.len() == b.len(),
        "images must have the same size"
    );
    let (mut se, mut rel, mut ae, mut sa, mut sb) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for (&x, &r) in a.iter().zip(b) {
        let (x, r) = (x as f64, r as f64);
        let d = x - r;
        se += d * d;
        rel += d * d / (r * r + RELMSE_EPSILON);
        ae += d.abs();
        sa += x;
        sb += r;
    }
    let n = a.len() as f64;
    ErrorMetrics {
        mse: se / n,
        rmse: (se / n).sqrt(),
        relmse: rel / n,
        mae: ae / n,
        mean_a: sa / n,
        mean_b: sb / n,
    }
}

/// Efficiency of an estimator: `1 / (MSE x seconds)`.
pub fn efficiency(mse: f64, seconds: f64) -> f64 {
    1.0 / (mse * seconds)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_values() {
        let m = compare(&[1.0, 3.0], &[1.0, 1.0]);
        assert_eq!(m.mse, 2.0);
        assert_eq!(m.mae, 1.0);
        assert_eq!(m.mean_a, 2.0);
        assert_eq!(m.mean_b, 1.0);
        assert!((m.relmse - 2.0 / 1.01).abs() < 1e-12);
    }
}
