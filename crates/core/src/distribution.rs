//! Piecewise-constant distributions: light selection by power and environment importance
//! sampling.

use glam::Vec2;

/// A piecewise-constant density on `[0, 1)` with `n` equal cells, or a discrete distribution
/// over `n` items, built from non-negative weights.
#[derive(Clone, Debug)]
pub struct Distribution1D {
    /// Cell weights as given.
    func: Vec<f32>,
    /// Normalised cumulative sums, `cdf[0] = 0`, `cdf[n] = 1`.
    cdf: Vec<f32>,
    /// Sum of the weights.
    total: f32,
}

impl Distribution1D {
    /// A distribution proportional to `weights`.
    ///
    /// If every weight is zero (or the slice is empty of mass) the distribution is uniform.
    ///
    /// # Panics
    /// If `weights` is empty, or a weight is negative or not finite.
    pub fn new(weights: &[f32]) -> Self {
        assert!(
            !weights.is_empty(),
            "a distribution needs at least one cell"
        );
        assert!(
            weights.iter().all(|w| w.is_finite() && *w >= 0.0),
            "weights must be finite and non-negative"
        );
        let n = weights.len();
        let mut cdf = Vec::with_capacity(n + 1);
        cdf.push(0.0f64);
        for w in weights {
            let last = *cdf.last().unwrap_or(&0.0);
            cdf.push(last + *w as f64);
        }
        let total = cdf[n];
        let (func, cdf) = if total > 0.0 {
            (
                weights.to_vec(),
                cdf.iter().map(|c| (c / total) as f32).collect(),
            )
        } else {
            (vec![1.0; n], (0..=n).map(|i| i as f32 / n as f32).collect())
        };
        let total = if total > 0.0 { total as f32 } else { n as f32 };
        Distribution1D { func, cdf, total }
    }

    /// Number of cells.
    pub fn len(&self) -> usize {
        self.func.len()
    }

    /// Always false: a distribution has at least one cell.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Sum of all weights.
    pub fn total(&self) -> f32 {
        self.total
    }

    /// The probability of picking item `i` in [`Self::sample_discrete`].
    pub fn pmf(&self, i: usize) -> f32 {
        self.func[i] / self.total
    }

    /// Picks a cell with probability proportional to its weight.
    ///
    /// Returns the cell index, its probability, and `u` rescaled to `[0, 1)` within the cell
    /// (so the same random number can be reused).
    pub fn sample_discrete(&self, u: f32) -> (usize, f32, f32) {
        let i = self.find_cell(u);
        let width = self.cdf[i + 1] - self.cdf[i];
        let u_remapped = if width > 0.0 {
            ((u - self.cdf[i]) / width).clamp(0.0, 1.0 - f32::EPSILON / 2.0)
        } else {
            0.0
        };
        (i, self.pmf(i), u_remapped)
    }

    /// Samples a point of `[0, 1)` from the piecewise-constant density.
    ///
    /// Returns the point, its density, and its cell.
    pub fn sample_continuous(&self, u: f32) -> (f32, f32, usize) {
        let (i, _, du) = self.sample_discrete(u);
        let mut x = ((i as f32 + du) / self.len() as f32).min(1.0 - f32::EPSILON / 2.0);
        // Rounding can carry `x` across an edge of cell `i` (`i + du` rounds up to `i + 1` for
        // `du` within an ulp of 1); keep it in the cell whose density is returned.
        while self.cell(x) > i {
            x = x.next_down();
        }
        while self.cell(x) < i {
            x = x.next_up();
        }
        (x, self.pdf_cell(i), i)
    }

    /// The cell containing `x` in `[0, 1)`.
    fn cell(&self, x: f32) -> usize {
        ((x * self.len() as f32) as usize).min(self.len() - 1)
    }

    /// Density of [`Self::sample_continuous`] inside cell `i`.
    pub fn pdf_cell(&self, i: usize) -> f32 {
        self.func[i] * self.len() as f32 / self.total
    }

    /// Density of [`Self::sample_continuous`] at `x` in `[0, 1)`.
    pub fn pdf(&self, x: f32) -> f32 {
        self.pdf_cell(self.cell(x))
    }

    fn find_cell(&self, u: f32) -> usize {
        // Largest i with cdf[i] <= u, skipping zero-width cells.
        let i = self.cdf.partition_point(|&c| c <= u);
        i.saturating_sub(1).min(self.len() - 1)
    }
}

/// A piecewise-constant density on `[0, 1)^2`: a marginal over rows (v) and one conditional
/// distribution over columns (u) per row.
#[derive(Clone, Debug)]
pub struct Distribution2D {
    rows: Vec<Distribution1D>,
    marginal: Distribution1D,
}

impl Distribution2D {
    /// A density proportional to `weights`, stored row-major with `width` columns.
    ///
    /// # Panics
    /// If `weights.len()` is not a positive multiple of `width`.
    pub fn new(weights: &[f32], width: usize) -> Self {
        assert!(width > 0 && !weights.is_empty() && weights.len().is_multiple_of(width));
        let rows: Vec<Distribution1D> = weights.chunks(width).map(Distribution1D::new).collect();
        let row_mass: Vec<f32> = weights
            .chunks(width)
            .map(|r| r.iter().map(|&w| w as f64).sum::<f64>() as f32)
            .collect();
        let marginal = Distribution1D::new(&row_mass);
        Distribution2D { rows, marginal }
    }

    /// Samples a point of `[0, 1)^2`; returns the point and its density.
    pub fn sample(&self, u: Vec2) -> (Vec2, f32) {
        let (y, pdf_y, row) = self.marginal.sample_continuous(u.y);
        let (x, pdf_x, _) = self.rows[row].sample_continuous(u.x);
        (Vec2::new(x, y), pdf_x * pdf_y)
    }

    /// Density of [`Self::sample`] at `p`.
    pub fn pdf(&self, p: Vec2) -> f32 {
        let h = self.rows.len();
        let row = ((p.y * h as f32) as usize).min(h - 1);
        self.marginal.pdf_cell(row) * self.rows[row].pdf(p.x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn discrete_frequencies_follow_weights() {
        let d = Distribution1D::new(&[1.0, 0.0, 3.0]);
        let n = 100_000;
        let mut count = [0usize; 3];
        for k in 0..n {
            let (i, p, _) = d.sample_discrete((k as f32 + 0.5) / n as f32);
            assert!(p > 0.0);
            count[i] += 1;
        }
        assert_eq!(count[1], 0);
        assert!((count[0] as f32 / n as f32 - 0.25).abs() < 1e-3);
    }

    /// A random number just below a cell's upper cdf must still give a point in that cell,
    /// with that cell's density (`i + du` used to round up to `i + 1` for large `i`).
    #[test]
    fn continuous_samples_stay_in_their_cell() {
        let w: Vec<f32> = (0..1024).map(|i| 1.0 + (i % 7) as f32).collect();
        let d = Distribution1D::new(&w);
        for i in 0..d.len() {
            let u = d.cdf[i + 1].next_down();
            let (x, pdf, cell) = d.sample_continuous(u);
            assert_eq!(cell, i);
            assert!(((x * 1024.0) as usize) == i, "cell {i}: x = {x}");
            assert_eq!(d.pdf(x), pdf, "cell {i}");
        }
    }

    #[test]
    fn pdf_2d_matches_sample_and_integrates_to_one() {
        let w: Vec<f32> = (0..12).map(|i| (i % 5) as f32).collect();
        let d = Distribution2D::new(&w, 4);
        let mut integral = 0.0;
        let n = 400;
        for j in 0..n {
            for i in 0..n {
                let p = Vec2::new((i as f32 + 0.5) / n as f32, (j as f32 + 0.5) / n as f32);
                integral += d.pdf(p) / (n * n) as f32;
            }
        }
        assert!((integral - 1.0).abs() < 1e-3, "{integral}");
        for k in 0..50 {
            let u = Vec2::new((k as f32 * 0.618) % 1.0, (k as f32 * 0.377) % 1.0);
            let (p, pdf) = d.sample(u);
            assert!((d.pdf(p) - pdf).abs() <= 1e-4 * pdf);
        }
    }
}
