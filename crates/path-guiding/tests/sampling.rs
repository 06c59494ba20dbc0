//! The guide's sampling routines against their densities: chi-square goodness of fit (the
//! shared harness, `pt_testkit::chi2`) of the directional quadtree and of the guided
//! one-sample mixture, and the mixture density's integral over the sphere.
//!
//! The learned tree is made by the SD-tree's own learning from a fixed set of synthetic
//! records (a bright lobe and a dim floor), capped at depth 5 so that its cells, of side
//! 1/32 on the square, are cells of the 32 x 32 chart: the equal-area map
//! `((cos(theta) + 1) / 2, phi / 2 pi)` is the chart `SphereChart` draws around world `+z`
//! with `Radial::Cos { lo: -1 }` (its `u` runs the other way), so every jump of the
//! piecewise-constant density lies on a cell edge.
//!
//! Each test draws `N = 10^6` samples from one fixed stream. The suite holds `M = 3`
//! chi-square tests; at family-wise level `alpha = 0.01` with Šidák's correction each
//! rejects when `p < 1 - (1 - alpha)^(1/M) = 3.34e-3`. The reported density must equal the
//! density function at every sample (relative `1e-3`) and integrate to 1 within `1e-3`.

use path_guiding::guide::{Fraction, Guide};
use path_guiding::iterative_pt::mc_estimator::ShadingPoint;
use path_guiding::iterative_pt::policy::DirectionSampler;
use path_guiding::pt_core::Ray;
use path_guiding::pt_core::aabb::Aabb;
use path_guiding::pt_core::glam::{Vec2, Vec3};
use path_guiding::pt_core::shape::Shape;
use path_guiding::quadtree::square_to_dir;
use path_guiding::sdtree::{Growth, Orientation, SdTree};
use pt_testkit::chi2::{Drawn, Radial, Report, Setup, SphereChart, chi2_2d};
use pt_testkit::random::scene_of;
use pt_testkit::sidak_alpha;

/// Family-wise significance level of the suite.
const ALPHA: f64 = 0.01;
/// Chi-square tests in the suite.
const M: usize = 3;
/// Samples per test.
const N: usize = 1_000_000;
/// Chart cells per axis: the finest cell of a depth-5 tree.
const RES: usize = 32;

/// An SD-tree of one leaf over the unit cube that learned, over four iterations, from
/// records of `f(w) = 20 exp(12 (w . d - 1)) + 0.1` on a 97 x 89 grid of the square
/// (`d` a fixed direction), with the paper's `rho = 0.01` and a depth cap of 5.
fn learned_tree() -> SdTree {
    let mut tree = SdTree::new(
        Aabb {
            min: Vec3::ZERO,
            max: Vec3::ONE,
        },
        Orientation::Ignored,
    );
    let growth = Growth {
        rho: 0.01,
        max_depth: 5,
        memory: 1 << 30,
    };
    let d = Vec3::new(0.3, -0.5, 0.8).normalize();
    for _ in 0..4 {
        tree.prepare(None, &growth);
        let records: Vec<_> = (0..97 * 89)
            .map(|k| {
                let u = Vec2::new(
                    ((k % 97) as f32 + 0.5) / 97.0,
                    ((k / 97) as f32 + 0.5) / 89.0,
                );
                let w = square_to_dir(u);
                let f = 20.0 * (12.0 * (w.dot(d) - 1.0)).exp() + 0.1;
                tree.record(0, w, f)
            })
            .collect();
        tree.merge(&records);
        tree.build();
    }
    tree
}

/// The chart of the equal-area square: the sphere around world `+z`, azimuth from `+x`.
fn world_chart() -> SphereChart {
    SphereChart::with_frame(Vec3::X, Vec3::Y, Vec3::Z, Radial::Cos { lo: -1.0 })
}

fn finish(report: Report) {
    report.print();
    if report.chi2.p_value < sidak_alpha(ALPHA, M) {
        report.print_worst_cells();
    }
    report.assert_pdf_consistent();
    report.assert_normalised(1e-3);
    assert!(
        report.chi2.p_value >= sidak_alpha(ALPHA, M),
        "{}: p = {} below {}",
        report.name,
        report.chi2.p_value,
        sidak_alpha(ALPHA, M)
    );
}

/// `QuadTree::sample` against `QuadTree::pdf_dir` in solid angle over the sphere.
#[test]
fn quadtree_sampling_passes_chi_square() {
    let tree = learned_tree();
    let q = &tree.leaves()[0].sampling;
    assert!(
        q.depth() == 5 && q.len() > 20,
        "the learned tree is adaptive: {} nodes, depth {}",
        q.len(),
        q.depth()
    );
    let report = chi2_2d(
        "quadtree",
        &world_chart(),
        Setup::new((RES, RES), N, 61),
        |s| {
            q.sample(s.next_2d()).map(|(p, pdf)| {
                Drawn::with_pdf(
                    square_to_dir(p),
                    pdf / path_guiding::quadtree::SQUARE_TO_SPHERE,
                )
            })
        },
        |w| q.pdf_dir(w),
    );
    finish(report);
}

/// A shading point on the diffuse plane `z = 0`, seen from above: its shading normal is
/// world `+z`, so the BSDF's horizon is the chart's `u = 1/2`, a cell edge.
fn plane_point() -> ShadingPoint {
    let scene = scene_of(
        "plane",
        &[Shape::Parallelogram {
            p0: Vec3::new(-1.0, -1.0, 0.0),
            e1: Vec3::new(2.0, 0.0, 0.0),
            e2: Vec3::new(0.0, 2.0, 0.0),
        }],
    );
    let ray = Ray::new(
        Vec3::new(0.4, 0.6, 1.0),
        Vec3::new(0.1, -0.2, -1.0).normalize(),
    );
    let hit = scene.intersect(&ray).expect("the ray meets the plane");
    ShadingPoint::new(&scene, hit, -ray.d)
}

/// The guided mixture `alpha p_bsdf + (1 - alpha) p_guide` (`Guide::sample` against
/// `Guide::pdf`) for alpha 0.5 and 0.2, on the whole sphere: the guide reaches directions
/// below the surface (where the BSDF, and so the sample's weight, is zero), which count
/// with their density like any other.
#[test]
fn guided_mixture_passes_chi_square_and_integrates_to_one() {
    let learned = learned_tree();
    let mut sp = plane_point();
    assert!((sp.hit.ns - Vec3::Z).length() < 1e-6);
    // The point is moved into the tree's cube (the sampling does not depend on where).
    sp.hit.p = Vec3::splat(0.5);
    for (alpha, seed) in [(0.5f32, 62u64), (0.2, 63)] {
        let guide = Guide {
            tree: &learned,
            fraction: Fraction::Fixed(alpha),
        };
        let name = format!("guided mixture, alpha {alpha}");
        let report = chi2_2d(
            &name,
            &world_chart(),
            Setup::new((RES, RES), N, seed),
            |s| {
                guide
                    .sample(&sp, guide.local(&sp), s)
                    .map(|b| Drawn::with_pdf(b.wi, b.pdf))
            },
            |w| guide.pdf(&sp, guide.local(&sp), w),
        );
        finish(report);
    }
}
