//! The pixel filters' film offsets follow their filters: a chi-square test per filter of
//! `Filter::sample` against `Filter::pdf` (pt-testkit's harness).
//!
//! Each test draws `N = 10^6` offsets (one seeded stream) on a 32 x 32 grid over the filter's
//! support `[-r, r]^2`; the filters are continuous there (the windowed gaussian reaches 0 at
//! `r`, the tent at its radius), so the adaptive cubature of the expected counts is exact to
//! far below the statistic's resolution. Three tests at the family-wise level
//! `alpha = 0.01` with Šidák's correction reject each at `p < 1 - 0.99^(1/3) ≈ 3.34e-3`; a
//! fourth, a negative control, must reject a gaussian of standard deviation 0.5 tested
//! against the density of 0.55.

use pt_core::filter::Filter;
use pt_core::glam::{Vec2, Vec3};
use pt_testkit::chi2::{Drawn, Planar, PlanarChart, Setup, chi2_2d};
use pt_testkit::sidak_alpha;

/// Samples per test.
const N: usize = 1_000_000;

/// Runs the chi-square test of `sampled` against the density of `claimed`; returns `p`.
fn p_value(name: &str, sampled: Filter, claimed: Filter, seed: u64) -> f64 {
    let r = sampled.radius().max(claimed.radius());
    let chart = PlanarChart::new(
        Vec3::new(-r, -r, 0.0),
        Vec3::new(2.0 * r, 0.0, 0.0),
        Vec3::new(0.0, 2.0 * r, 0.0),
        Planar::Parallelogram,
    );
    let report = chi2_2d(
        name,
        &chart,
        Setup::new((32, 32), N, seed),
        |s| {
            let d = sampled.sample(s) - Vec2::splat(0.5);
            Some(Drawn::point(Vec3::new(d.x, d.y, 0.0)))
        },
        |x| claimed.pdf(Vec2::new(x.x, x.y)),
    );
    report.print();
    if sampled == claimed {
        report.assert_pdf_consistent();
        report.assert_normalised(1e-3);
    }
    report.chi2.p_value
}

/// Significance: `alpha_i = 1 - 0.99^(1/3)`, `N = 10^6`, seeds 1 to 3.
#[test]
fn film_offsets_follow_the_filter() {
    let alpha = sidak_alpha(0.01, 3);
    for (seed, f) in [
        Filter::Box,
        Filter::Tent { radius: 1.0 },
        Filter::MITSUBA_DEFAULT,
    ]
    .into_iter()
    .enumerate()
    {
        let p = p_value(&format!("{f:?}"), f, f, seed as u64 + 1);
        assert!(p >= alpha, "{f:?}: p = {p:.3e} < {alpha:.3e}");
    }
}

/// The test has power: a 10% error in the gaussian's width is rejected.
#[test]
fn negative_control_wrong_gaussian_width() {
    let p = p_value(
        "control: gaussian 0.5 vs 0.55",
        Filter::Gaussian { stddev: 0.5 },
        Filter::Gaussian { stddev: 0.55 },
        4,
    );
    assert!(p < 1e-12, "p = {p}");
}
