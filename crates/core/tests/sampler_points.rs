//! The point sets of the three sample generators: nets, strata, uniformity over pixels and
//! independence between dimensions. Every test uses fixed seeds and is deterministic; the
//! chi-square tests reject at significance 1e-4 (a correct generator would fail one with
//! that probability for a fresh seed; with the fixed seeds the outcome never changes).

use pt_core::sampler::{PixelSamples, Sampler, SamplerKind};
use pt_testkit::chi2::pearson;

/// Significance of every chi-square test here.
const ALPHA: f64 = 1e-4;

/// Point `sample` of pixel `pixel` in 2D dimension `dim` (after `dim` earlier 2D draws).
fn point_2d(set: &PixelSamples, pixel: u64, sample: u32, dim: usize) -> (f32, f32) {
    let mut s = set.sampler(11, pixel, u64::from(sample));
    for _ in 0..dim {
        s.next_2d();
    }
    let p = s.next_2d();
    (p.x, p.y)
}

/// Number `sample` of pixel `pixel` in dimension `dim`, the earlier dimensions drawn as
/// 1D numbers.
fn number_1d(s: &mut Sampler, dim: usize) -> f32 {
    for _ in 0..dim {
        s.next_1d();
    }
    s.next_1d()
}

/// Sobol: every aligned block of `2^m` samples of a pixel (m = 0..=8, the first two blocks),
/// in 2D dimensions 0, 1 and 6, is a (0,m,2)-net: each elementary interval
/// `[a 2^-i, (a+1) 2^-i) x [b 2^-(m-i), (b+1) 2^-(m-i))` holds exactly one point.
#[test]
fn sobol_blocks_of_two_to_the_m_are_nets() {
    let set = PixelSamples::new(SamplerKind::Sobol, 512);
    for pixel in [0u64, 77, 65_535] {
        for dim in [0usize, 1, 6] {
            for m in 0..=8u32 {
                let n = 1u32 << m;
                for block in 0..2 {
                    let points: Vec<(f32, f32)> = (block * n..(block + 1) * n)
                        .map(|i| point_2d(&set, pixel, i, dim))
                        .collect();
                    for i in 0..=m {
                        let (cols, rows) = (1u32 << i, 1u32 << (m - i));
                        let mut seen = vec![false; n as usize];
                        for &(x, y) in &points {
                            let cx = (x * cols as f32) as u32;
                            let cy = (y * rows as f32) as u32;
                            let cell = (cy * cols + cx) as usize;
                            assert!(
                                !seen[cell],
                                "pixel {pixel} dim {dim} m {m} block {block}: two points in cell ({cx}, {cy}) of {cols}x{rows}"
                            );
                            seen[cell] = true;
                        }
                    }
                }
            }
        }
    }
}

/// Sobol in 1D dimensions (0 and 5) and stratified in 1D and 2D (counts 7, 12, 64): the
/// first `n` numbers of a pixel fall one in each of the `n` strata (for Sobol, `n = 2^m`).
#[test]
fn one_point_per_stratum() {
    let sobol = PixelSamples::new(SamplerKind::Sobol, 256);
    for dim in [0usize, 5] {
        for m in 0..=8u32 {
            let n = 1u32 << m;
            let mut seen = vec![false; n as usize];
            for i in 0..n {
                let x = number_1d(&mut sobol.sampler(5, 9, u64::from(i)), dim);
                let k = (x * n as f32) as usize;
                assert!(!seen[k], "sobol dim {dim} m {m}: stratum {k} twice");
                seen[k] = true;
            }
        }
    }
    for n in [7u32, 12, 64] {
        let set = PixelSamples::new(SamplerKind::Stratified, n);
        for dim in [0usize, 3] {
            let mut strata = vec![false; n as usize];
            let mut cells = vec![false; n as usize];
            let cols = (1..=n.isqrt())
                .rev()
                .find(|a| n.is_multiple_of(*a))
                .unwrap_or(1);
            let rows = n / cols;
            for i in 0..n {
                let x = number_1d(&mut set.sampler(5, 9, u64::from(i)), dim);
                let k = (x * n as f32) as usize;
                assert!(!strata[k], "stratified n {n} dim {dim}: stratum {k} twice");
                strata[k] = true;
                let (px, py) = point_2d(&set, 9, i, dim);
                let c = ((py * rows as f32) as u32 * cols + (px * cols as f32) as u32) as usize;
                assert!(!cells[c], "stratified n {n} dim {dim}: cell {c} twice");
                cells[c] = true;
            }
        }
    }
}

/// Chi-square of `points` on a `k x k` grid against the uniform distribution.
fn uniform_p_value(points: impl Iterator<Item = (f32, f32)>, k: usize) -> f64 {
    let mut counts = vec![0u64; k * k];
    let mut n = 0usize;
    for (x, y) in points {
        assert!(
            (0.0..1.0).contains(&x) && (0.0..1.0).contains(&y),
            "({x}, {y})"
        );
        let (cx, cy) = ((x * k as f32) as usize, (y * k as f32) as usize);
        counts[cy * k + cx] += 1;
        n += 1;
    }
    let expected = vec![n as f64 / (k * k) as f64; k * k];
    pearson(&counts, &expected).p_value
}

/// Over pixels (the per-pixel randomisation), one sample's point is uniform in `[0,1)^2`,
/// for every generator, in the first 2D dimension and a later one, for a sample index
/// that is not a power of two: 40 000 pixels on a 10 x 10 grid (99 degrees of freedom).
#[test]
fn points_are_uniform_over_pixels() {
    for kind in SamplerKind::ALL {
        let set = PixelSamples::new(kind, 100);
        for (sample, dim) in [(0u32, 0usize), (37, 0), (37, 4)] {
            let p = uniform_p_value((0..40_000).map(|px| point_2d(&set, px, sample, dim)), 10);
            assert!(p > ALPHA, "{kind} sample {sample} dim {dim}: p = {p}");
        }
    }
}

/// Within one pixel, different dimensions do not correlate: 4096 samples of the pairs
/// (dimension 0's x, dimension 3's x) and (dimension 1's y, the 1D dimension drawn after
/// two 2D ones) are uniform on an 8 x 8 grid (63 degrees of freedom). Sobol points that
/// shared one ordering in every dimension would put all pairs on a few lines.
#[test]
fn dimensions_of_a_pixel_are_independent() {
    for kind in SamplerKind::ALL {
        let set = PixelSamples::new(kind, 4096);
        let pairs = |pixel: u64| {
            (0..4096u64).map(move |i| {
                let mut s = set.sampler(2, pixel, i);
                let a = s.next_2d();
                let b = s.next_2d();
                let c = s.next_1d();
                s.next_2d();
                let d = s.next_2d();
                ((a.x, d.x), (b.y, c))
            })
        };
        for pixel in [3u64, 1000] {
            let p = uniform_p_value(pairs(pixel).map(|(first, _)| first), 8);
            assert!(p > ALPHA, "{kind} pixel {pixel} (x0, x3): p = {p}");
            let p = uniform_p_value(pairs(pixel).map(|(_, second)| second), 8);
            assert!(p > ALPHA, "{kind} pixel {pixel} (y1, 1D): p = {p}");
        }
    }
}

/// A smooth integrand, `f(x, y) = x y^2 + sin(pi x)`, integrated with 100 samples a pixel
/// (not a power of two) in dimension 2: over 2000 pixels the mean of the per-pixel estimates
/// is within 4 standard errors of the integral `1/6 + 2/pi` for every generator (unbiased),
/// and the Sobol and stratified estimates' spread is below half the independent one's.
#[test]
fn estimates_are_unbiased_and_correlated_samples_help() {
    let f = |(x, y): (f32, f32)| {
        let (x, y) = (f64::from(x), f64::from(y));
        x * y * y + (std::f64::consts::PI * x).sin()
    };
    let exact = 1.0 / 6.0 + 2.0 / std::f64::consts::PI;
    let spread = |kind| {
        let set = PixelSamples::new(kind, 100);
        let estimates: Vec<f64> = (0..2000u64)
            .map(|px| (0..100).map(|i| f(point_2d(&set, px, i, 2))).sum::<f64>() / 100.0)
            .collect();
        let n = estimates.len() as f64;
        let mean = estimates.iter().sum::<f64>() / n;
        let var = estimates.iter().map(|e| (e - mean).powi(2)).sum::<f64>() / (n - 1.0);
        let se = (var / n).sqrt();
        assert!(
            (mean - exact).abs() <= 4.0 * se + 1e-6,
            "{kind}: {mean} +- {se} vs {exact}"
        );
        var.sqrt()
    };
    let independent = spread(SamplerKind::Independent);
    for kind in [SamplerKind::Stratified, SamplerKind::Sobol] {
        let s = spread(kind);
        assert!(
            s < 0.5 * independent,
            "{kind}: spread {s} vs independent {independent}"
        );
    }
}
