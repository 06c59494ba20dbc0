//! Running Monte Carlo estimates: mean, variance and standard error (Welford's algorithm).

/// The running mean and variance of a stream of samples of one random variable.
///
/// Welford's update is numerically stable for any number of samples; the film keeps one
/// per pixel and channel, and the tests use it for their k-standard-error tolerances.
#[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Zeroable)]
pub struct Estimate {
    /// Number of samples.
    pub count: u64,
    /// Sample mean.
    pub mean: f64,
    /// Sum of squared deviations from the mean (`M2`).
    m2: f64,
}

impl Estimate {
    /// Adds one sample.
    #[inline]
    pub fn add(&mut self, x: f64) {
        self.count += 1;
        let delta = x - self.mean;
        self.mean += delta / self.count as f64;
        self.m2 += delta * (x - self.mean);
    }

    /// An estimate from its state: `count` samples with mean `mean` and sum of squared
    /// deviations `m2` (as [`Estimate::m2`] returns it), e.g. read back from a file.
    pub fn from_state(count: u64, mean: f64, m2: f64) -> Self {
        Estimate { count, mean, m2 }
    }

    /// The sum of squared deviations from the mean (Welford's `M2`).
    pub fn m2(&self) -> f64 {
        self.m2
    }

    /// The estimate over the samples of `self` and `other` together (the parallel
    /// combination of Chan, Golub and LeVeque). Exact where one side is empty; otherwise
    /// within a few rounding errors of adding `other`'s samples one by one.
    pub fn merge(&self, other: &Estimate) -> Estimate {
        if other.count == 0 {
            return *self;
        }
        if self.count == 0 {
            return *other;
        }
        let count = self.count + other.count;
        let (na, nb, n) = (self.count as f64, other.count as f64, count as f64);
        let delta = other.mean - self.mean;
        Estimate {
            count,
            mean: self.mean + delta * (nb / n),
            m2: self.m2 + other.m2 + delta * delta * (na * nb / n),
        }
    }

    /// The estimate of `f(X)` over `n` samples `X` from `sample`.
    pub fn from_samples(n: u64, mut sample: impl FnMut() -> f64) -> Self {
        let mut e = Estimate::default();
        for _ in 0..n {
            e.add(sample());
        }
        e
    }

    /// Unbiased sample variance of one sample (0 with fewer than two samples).
    pub fn variance(&self) -> f64 {
        if self.count < 2 {
            0.0
        } else {
            self.m2 / (self.count - 1) as f64
        }
    }

    /// Variance of the mean: `variance / count`.
    pub fn variance_of_mean(&self) -> f64 {
        self.variance() / self.count.max(1) as f64
    }

    /// Standard error of the mean: `sqrt(variance / count)`.
    pub fn standard_error(&self) -> f64 {
        self.variance_of_mean().sqrt()
    }

    /// How many standard errors the mean lies from `expected` (infinite if the estimate
    /// has no spread but misses).
    pub fn z_score(&self, expected: f64) -> f64 {
        let d = (self.mean - expected).abs();
        let se = self.standard_error();
        if se > 0.0 {
            d / se
        } else if d == 0.0 {
            0.0
        } else {
            f64::INFINITY
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn welford_matches_two_pass() {
        let xs = [1.0, 2.0, 4.0, 8.0, 16.0];
        let mut it = xs.iter();
        let e = Estimate::from_samples(5, || *it.next().unwrap());
        let mean = xs.iter().sum::<f64>() / 5.0;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / 4.0;
        assert!((e.mean - mean).abs() < 1e-12);
        assert!((e.variance() - var).abs() < 1e-9);
        assert!((e.standard_error() - (var / 5.0).sqrt()).abs() < 1e-9);
    }

    /// Merging the estimates of two halves gives the estimate of the whole, and an empty
    /// side changes nothing.
    #[test]
    fn merged_halves_equal_the_whole() {
        let xs: Vec<f64> = (0..37).map(|i| ((i * 7919) % 101) as f64 * 0.37).collect();
        let whole = Estimate::from_samples(37, {
            let mut it = xs.iter();
            move || *it.next().unwrap()
        });
        let (a, b) = xs.split_at(12);
        let part = |v: &[f64]| {
            let mut it = v.iter().copied();
            Estimate::from_samples(v.len() as u64, move || it.next().unwrap())
        };
        let merged = part(a).merge(&part(b));
        assert_eq!(merged.count, whole.count);
        assert!((merged.mean - whole.mean).abs() <= 4.0 * f64::EPSILON * whole.mean);
        assert!((merged.m2 - whole.m2).abs() <= 1e-12 * whole.m2);
        assert_eq!(whole.merge(&Estimate::default()), whole);
        assert_eq!(Estimate::default().merge(&whole), whole);
    }
}
