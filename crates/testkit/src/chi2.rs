//! Chi-square goodness-of-fit machinery for the sampling tests, after Nori's `warptest` and
//! pbrt's chi-square tests (own code).
//!
//! A test draws `N` samples from a routine, maps each onto a *chart* `[0, 1]^2` of the
//! routine's domain (directions or points on a surface) and counts them in a regular grid of
//! cells. The expected count of a cell is `N` times the integral of the routine's reported
//! density over the cell, computed by adaptive Gauss-Legendre cubature in chart coordinates
//! (or a midpoint rule for densities constant on sub-cells) with the chart's Jacobian (solid
//! angle `d omega = |d cos(theta)| d phi` for directions, area for points). Charts put the
//! density's jumps on cell edges (see [`Chart`]). Samples the routine failed to produce, or
//! that fall outside the chart, go to one extra category whose expected count is
//! `N (1 - integral over the chart)`.
//! Cells expected to hold fewer than [`MIN_EXPECTED`] samples are pooled into one category;
//! Pearson's statistic over the categories is compared with the chi-square distribution of
//! `categories - 1` degrees of freedom, whose tail [`chi2_sf`] is the regularised upper
//! incomplete gamma function implemented here (series and continued fraction; the `statrs`
//! crate would do, but its current release needs a newer Rust than the workspace's 1.88).
//! Every sample's reported density is also compared with the density function at the sample.

use pt_core::Sampler;
use pt_core::glam::{DVec2, DVec3, Vec3};
use std::f64::consts::PI;
use std::time::Instant;

/// Cells whose expected count is below this are pooled (the usual rule of thumb under which
/// Pearson's statistic is close to chi-square distributed).
pub const MIN_EXPECTED: f64 = 5.0;

/// Relative tolerance with which a sample's reported density must equal the density function
/// evaluated at the sample.
pub const PDF_REL_TOL: f64 = 1e-3;

/// Distance in chart coordinates within which a sample counts as lying *on* a discontinuity
/// of its density (a cone's rim, a texel edge) when the density function there disagrees
/// with the reported one: a few ulps of single precision, a thousandth of a cell. Such a
/// sample is consistent if the density a probe this far away along `u` or `v` matches.
/// Charts also accept samples this far outside their domain (clamped onto its edge).
pub const EDGE_PROBE: f64 = 1e-6;

/// At most this fraction of the samples may be excused as lying on a discontinuity.
pub const EDGE_MAX_FRACTION: f64 = 1e-4;

// ---------------------------------------------------------------------------------------
// The chi-square distribution.
// ---------------------------------------------------------------------------------------

/// `ln Gamma(x)` for `x > 0` (Lanczos, g = 7, 9 terms: about 15 significant digits).
pub fn ln_gamma(x: f64) -> f64 {
    const C: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    assert!(x > 0.0, "ln_gamma needs x > 0, got {x}");
    if x < 0.5 {
        // Reflection keeps the series in its accurate range.
        return (PI / (PI * x).sin()).ln() - ln_gamma(1.0 - x);
    }
    let x = x - 1.0;
    let t = x + 7.5;
    let series = C[1..]
        .iter()
        .enumerate()
        .fold(C[0], |acc, (i, c)| acc + c / (x + i as f64 + 1.0));
    0.5 * (2.0 * PI).ln() + (x + 0.5) * t.ln() - t + series.ln()
}

/// The regularised upper incomplete gamma function `Q(a, x) = Gamma(a, x) / Gamma(a)`.
pub fn gamma_q(a: f64, x: f64) -> f64 {
    assert!(a > 0.0 && x >= 0.0, "gamma_q({a}, {x}) is undefined");
    if x == 0.0 {
        return 1.0;
    }
    if x.is_infinite() {
        return 0.0;
    }
    // ln(x^a e^-x / Gamma(a)), the common prefactor.
    let log_prefactor = a * x.ln() - x - ln_gamma(a);
    if x < a + 1.0 {
        // P(a, x) = prefactor * sum_n x^n / (a (a+1) ... (a+n)).
        let (mut term, mut sum, mut ap) = (1.0 / a, 1.0 / a, a);
        for _ in 0..1_000_000 {
            ap += 1.0;
            term *= x / ap;
            sum += term;
            if term < sum * 1e-17 {
                break;
            }
        }
        (1.0 - (log_prefactor + sum.ln()).exp()).max(0.0)
    } else {
        // Q(a, x) = prefactor / (x + 1 - a - 1 (1 - a) / (x + 3 - a - ...)), modified Lentz.
        let tiny = 1e-300;
        let mut b = x + 1.0 - a;
        let mut c = 1.0 / tiny;
        let mut d = 1.0 / b;
        let mut h = d;
        for i in 1..1_000_000 {
            let an = -(i as f64) * (i as f64 - a);
            b += 2.0;
            d = an * d + b;
            if d.abs() < tiny {
                d = tiny;
            }
            c = b + an / c;
            if c.abs() < tiny {
                c = tiny;
            }
            d = 1.0 / d;
            let delta = d * c;
            h *= delta;
            if (delta - 1.0).abs() < 1e-16 {
                break;
            }
        }
        (log_prefactor + h.ln()).exp()
    }
}

/// The upper tail `P(X >= x)` of the chi-square distribution with `dof` degrees of freedom.
pub fn chi2_sf(x: f64, dof: usize) -> f64 {
    assert!(
        dof > 0,
        "a chi-square distribution needs at least one degree of freedom"
    );
    gamma_q(0.5 * dof as f64, 0.5 * x.max(0.0))
}

// ---------------------------------------------------------------------------------------
// Pearson's test with pooling.
// ---------------------------------------------------------------------------------------

/// The outcome of one Pearson chi-square test.
#[derive(Clone, Copy, Debug)]
pub struct Chi2 {
    /// Pearson's statistic `sum (O - E)^2 / E` over the categories.
    pub statistic: f64,
    /// Degrees of freedom: categories minus one.
    pub dof: usize,
    /// `P(X >= statistic)` for `X ~ chi2(dof)`.
    pub p_value: f64,
    /// Cells pooled because their expected count was below [`MIN_EXPECTED`].
    pub pooled_cells: usize,
}

/// Pearson's test of `observed` counts against `expected` ones (same total).
///
/// Cells expected to hold fewer than [`MIN_EXPECTED`] samples are pooled into one category; a
/// pool still below that is merged into the regular category with the smallest expectation.
/// (Samples where the density is zero are caught one by one by [`chi2_2d`]'s consistency
/// check, [`Report::zero_pdf`], rather than by rejecting on a sparse pool.)
///
/// # Panics
/// If the slices differ in length, fewer than two categories remain, or one of them (a
/// lone pool) expects nothing.
pub fn pearson(observed: &[u64], expected: &[f64]) -> Chi2 {
    assert_eq!(observed.len(), expected.len());
    let mut cats: Vec<(f64, f64)> = Vec::new();
    let (mut pool_o, mut pool_e, mut pooled_cells) = (0.0, 0.0, 0usize);
    for (&o, &e) in observed.iter().zip(expected) {
        assert!(e >= 0.0 && e.is_finite(), "expected count {e} is not valid");
        if e < MIN_EXPECTED {
            pool_o += o as f64;
            pool_e += e;
            pooled_cells += 1;
        } else {
            cats.push((o as f64, e));
        }
    }
    if pool_o > 0.0 || pool_e > 0.0 {
        if pool_e >= MIN_EXPECTED {
            cats.push((pool_o, pool_e));
        } else if let Some(smallest) = cats
            .iter_mut()
            .min_by(|a, b| a.1.partial_cmp(&b.1).expect("expectations are finite"))
        {
            smallest.0 += pool_o;
            smallest.1 += pool_e;
        } else {
            cats.push((pool_o, pool_e));
        }
    }
    assert!(
        cats.len() >= 2 && cats.iter().all(|c| c.1 > 0.0),
        "a chi-square test needs at least two categories with positive expectation"
    );
    // Every category has a positive expectation: regular ones at least MIN_EXPECTED, and
    // the pool is kept alone only when it reaches that too.
    let statistic: f64 = cats.iter().map(|&(o, e)| (o - e) * (o - e) / e).sum();
    let dof = cats.len() - 1;
    Chi2 {
        statistic,
        dof,
        p_value: chi2_sf(statistic, dof),
        pooled_cells,
    }
}

// ---------------------------------------------------------------------------------------
// Charts: parameterisations of the domains.
// ---------------------------------------------------------------------------------------

/// A parameterisation of a sampling domain (directions or surface points) by `[0, 1]^2`.
///
/// The cubature assumes the density is continuous inside each cell (kinks are fine): a chart
/// must put every jump of the density, such as the edge of its support, on cell edges. (An
/// adaptive cubature can miss a jump that cuts a cell: its coarse and refined estimates may
/// agree by chance, or all its nodes may fall on one side of a jump that clips a corner. Such
/// errors of a few percent in single cells are what chi-square tests of 10^7 samples find.)
pub trait Chart {
    /// Chart coordinates of `x`, or `None` when `x` is not in the charted domain.
    fn to_uv(&self, x: Vec3) -> Option<DVec2>;

    /// The point at chart coordinates `uv` and the Jacobian `|d measure / (du dv)|` there.
    fn at_uv(&self, uv: DVec2) -> (Vec3, f64);
}

/// `x` clamped to `[0, 1]` if it lies within [`EDGE_PROBE`] of it (samples on the domain's
/// edge up to rounding belong to the domain), else `None`.
fn on_chart(x: f64) -> Option<f64> {
    (-EDGE_PROBE..=1.0 + EDGE_PROBE)
        .contains(&x)
        .then(|| x.clamp(0.0, 1.0))
}

/// How a [`SphereChart`] maps the polar angle `theta` (from its axis) to its first
/// coordinate `u`, increasing with `theta`.
#[derive(Clone, Copy, Debug)]
pub enum Radial {
    /// `u = (1 - cos(theta)) / (1 - lo)` for `cos(theta)` in `[lo, 1]`: equal-area cells;
    /// `lo = -1` charts the sphere, `lo = 0` the hemisphere.
    Cos {
        /// Smallest charted `cos(theta)`.
        lo: f64,
    },
    /// The whole sphere with a knot at `cos(theta) = c`: `u` in `[0, 1/2]` covers the cap
    /// `cos(theta) >= c` and `[1/2, 1]` the rest, each linearly in `cos(theta)`, so the cap's
    /// rim is a cell boundary.
    Knot {
        /// Cosine of the cap's half-angle.
        c: f64,
    },
    /// `u = theta / max` for `theta <= max` (the latitude of a lat-long map when `max = pi`).
    Theta {
        /// Largest charted `theta`.
        max: f64,
    },
    /// `u = sqrt(theta / max)` for `theta <= max`: many small cells near the axis, for
    /// peaked lobes centred on it.
    SqrtTheta {
        /// Largest charted `theta`.
        max: f64,
    },
}

impl Radial {
    fn to_u(self, cos: f64, theta: f64) -> Option<f64> {
        let u = match self {
            Radial::Cos { lo } => (1.0 - cos) / (1.0 - lo),
            Radial::Knot { c } => {
                if cos >= c {
                    0.5 * (1.0 - cos) / (1.0 - c)
                } else {
                    0.5 + 0.5 * (c - cos) / (1.0 + c)
                }
            }
            Radial::Theta { max } => theta / max,
            Radial::SqrtTheta { max } => (theta / max).sqrt(),
        };
        on_chart(u)
    }

    /// `(cos(theta), sin(theta), |d cos(theta) / du|)` at `u`.
    fn at_u(self, u: f64) -> (f64, f64, f64) {
        let from_cos = |cos: f64, dcos: f64| {
            let cos = cos.clamp(-1.0, 1.0);
            (cos, (1.0 - cos * cos).max(0.0).sqrt(), dcos)
        };
        match self {
            Radial::Cos { lo } => from_cos(1.0 - (1.0 - lo) * u, 1.0 - lo),
            Radial::Knot { c } => {
                if u <= 0.5 {
                    from_cos(1.0 - (1.0 - c) * 2.0 * u, 2.0 * (1.0 - c))
                } else {
                    from_cos(c - (1.0 + c) * (2.0 * u - 1.0), 2.0 * (1.0 + c))
                }
            }
            Radial::Theta { max } => {
                let theta = max * u;
                (theta.cos(), theta.sin(), theta.sin() * max)
            }
            Radial::SqrtTheta { max } => {
                let theta = max * u * u;
                (theta.cos(), theta.sin(), theta.sin() * 2.0 * max * u)
            }
        }
    }
}

/// Directions charted by `(u(theta), phi / 2 pi)` in a frame `(s, t, n)`: `theta` is the
/// angle from `n`, `phi` the azimuth from `s` towards `t`. The measure is solid angle,
/// `d omega = |d cos(theta)| d phi`.
#[derive(Clone, Copy, Debug)]
pub struct SphereChart {
    s: DVec3,
    t: DVec3,
    n: DVec3,
    radial: Radial,
}

impl SphereChart {
    /// The chart around the axis `n` (any unit-length orthogonal tangents).
    pub fn around(n: Vec3, radial: Radial) -> Self {
        let n = n.as_dvec3().normalize();
        let (s, t) = n.any_orthonormal_pair();
        SphereChart { s, t, n, radial }
    }

    /// The chart with the given orthonormal frame (`s` is the azimuth origin).
    pub fn with_frame(s: Vec3, t: Vec3, n: Vec3, radial: Radial) -> Self {
        SphereChart {
            s: s.as_dvec3(),
            t: t.as_dvec3(),
            n: n.as_dvec3(),
            radial,
        }
    }
}

impl Chart for SphereChart {
    fn to_uv(&self, x: Vec3) -> Option<DVec2> {
        let w = x.as_dvec3();
        let (lx, ly, lz) = (w.dot(self.s), w.dot(self.t), w.dot(self.n));
        let sin = lx.hypot(ly);
        let theta = sin.atan2(lz);
        let cos = lz / w.length();
        let u = self.radial.to_u(cos, theta)?;
        let phi = ly.atan2(lx);
        let phi = if phi < 0.0 { phi + 2.0 * PI } else { phi };
        Some(DVec2::new(u, (phi / (2.0 * PI)).min(1.0)))
    }

    fn at_uv(&self, uv: DVec2) -> (Vec3, f64) {
        let (cos, sin, dcos) = self.radial.at_u(uv.x);
        let phi = 2.0 * PI * uv.y;
        let w = self.s * (sin * phi.cos()) + self.t * (sin * phi.sin()) + self.n * cos;
        (w.as_vec3(), dcos * 2.0 * PI)
    }
}

/// Points of a sphere charted by its own surface coordinates `(phi / 2 pi, theta / pi)`
/// (`theta` from `+z`, `phi` from `+x` towards `+y`, as `Shape::Sphere`'s `uv`); area
/// measure, `dA = r^2 sin(theta) dtheta dphi`.
#[derive(Clone, Copy, Debug)]
pub struct SphereSurfaceChart {
    center: DVec3,
    radius: f64,
}

impl SphereSurfaceChart {
    /// The chart of the sphere `(center, radius)`.
    pub fn new(center: Vec3, radius: f32) -> Self {
        SphereSurfaceChart {
            center: center.as_dvec3(),
            radius: radius as f64,
        }
    }
}

impl Chart for SphereSurfaceChart {
    fn to_uv(&self, x: Vec3) -> Option<DVec2> {
        let d = x.as_dvec3() - self.center;
        if (d.length() - self.radius).abs() > 1e-5 * (self.radius + self.center.length()) {
            return None;
        }
        let theta = d.x.hypot(d.y).atan2(d.z);
        let phi = d.y.atan2(d.x);
        let phi = if phi < 0.0 { phi + 2.0 * PI } else { phi };
        Some(DVec2::new((phi / (2.0 * PI)).min(1.0), theta / PI))
    }

    fn at_uv(&self, uv: DVec2) -> (Vec3, f64) {
        let (phi, theta) = (2.0 * PI * uv.x, PI * uv.y);
        let n = DVec3::new(
            theta.sin() * phi.cos(),
            theta.sin() * phi.sin(),
            theta.cos(),
        );
        let jac = self.radius * self.radius * theta.sin() * 2.0 * PI * PI;
        ((self.center + self.radius * n).as_vec3(), jac)
    }
}

/// Which planar region a [`PlanarChart`] covers.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Planar {
    /// `p0 + a e1 + b e2`, `(a, b)` in `[0, 1]^2`, charted by `(a, b)`.
    Parallelogram,
    /// The triangle `p0 + b1 e1 + b2 e2`, `b1, b2 >= 0`, `b1 + b2 <= 1`, charted by
    /// `s = b1 + b2`, `t = b2 / s` (so the edges are cell boundaries); `dA = s |e1 x e2| ds dt`.
    Triangle,
}

/// Points of a parallelogram or triangle; area measure.
#[derive(Clone, Copy, Debug)]
pub struct PlanarChart {
    p0: DVec3,
    e1: DVec3,
    e2: DVec3,
    kind: Planar,
}

impl PlanarChart {
    /// The chart of the region `kind` spanned by `e1`, `e2` from `p0`.
    pub fn new(p0: Vec3, e1: Vec3, e2: Vec3, kind: Planar) -> Self {
        PlanarChart {
            p0: p0.as_dvec3(),
            e1: e1.as_dvec3(),
            e2: e2.as_dvec3(),
            kind,
        }
    }
}

impl Chart for PlanarChart {
    fn to_uv(&self, x: Vec3) -> Option<DVec2> {
        let d = x.as_dvec3() - self.p0;
        let n = self.e1.cross(self.e2);
        let n2 = n.length_squared();
        let scale = self.p0.length() + self.e1.length() + self.e2.length();
        if d.dot(n).abs() / n2.sqrt() > 1e-5 * scale {
            return None;
        }
        // d = a e1 + b e2: cross with e2 and e1 to isolate each coefficient.
        let a = d.cross(self.e2).dot(n) / n2;
        let b = self.e1.cross(d).dot(n) / n2;
        let uv = match self.kind {
            Planar::Parallelogram => DVec2::new(a, b),
            Planar::Triangle => {
                let s = a + b;
                DVec2::new(s, if s > 0.0 { b / s } else { 0.0 })
            }
        };
        Some(DVec2::new(on_chart(uv.x)?, on_chart(uv.y)?))
    }

    fn at_uv(&self, uv: DVec2) -> (Vec3, f64) {
        let area2 = self.e1.cross(self.e2).length();
        let (a, b, jac) = match self.kind {
            Planar::Parallelogram => (uv.x, uv.y, area2),
            Planar::Triangle => (uv.x * (1.0 - uv.y), uv.x * uv.y, area2 * uv.x),
        };
        ((self.p0 + a * self.e1 + b * self.e2).as_vec3(), jac)
    }
}

/// Directions from a point `p` charted by where they cross a plane: the window
/// `q = p0 + a e1 + b e2`, `(a, b)` in `[-m, 1 + m]^2`, chart coordinates
/// `((a + m) / (1 + 2m), (b + m) / (1 + 2m))`. Solid angle measure,
/// `d omega = |cos(theta_q)| dA / |q - p|^2` with `dA = |e1 x e2| (1 + 2m)^2 du dv`. A
/// parallelogram light `(p0, e1, e2)` seen from `p` covers `[m, 1 + m] / (1 + 2m)` of each
/// coordinate, so with `m = 1/2` and a multiple of 4 cells its edges are cell edges.
#[derive(Clone, Copy, Debug)]
pub struct PlaneWindowChart {
    p: DVec3,
    p0: DVec3,
    e1: DVec3,
    e2: DVec3,
    margin: f64,
}

impl PlaneWindowChart {
    /// The window with margin `margin` around the parallelogram `(p0, e1, e2)`, seen from
    /// `p` (not on its plane).
    pub fn new(p: Vec3, p0: Vec3, e1: Vec3, e2: Vec3, margin: f64) -> Self {
        PlaneWindowChart {
            p: p.as_dvec3(),
            p0: p0.as_dvec3(),
            e1: e1.as_dvec3(),
            e2: e2.as_dvec3(),
            margin,
        }
    }
}

impl Chart for PlaneWindowChart {
    fn to_uv(&self, x: Vec3) -> Option<DVec2> {
        let w = x.as_dvec3();
        let n = self.e1.cross(self.e2);
        let t = (self.p0 - self.p).dot(n) / w.dot(n);
        if !(t > 0.0 && t.is_finite()) {
            return None;
        }
        let d = self.p + t * w - self.p0;
        let n2 = n.length_squared();
        let a = d.cross(self.e2).dot(n) / n2;
        let b = self.e1.cross(d).dot(n) / n2;
        let uv = (DVec2::new(a, b) + self.margin) / (1.0 + 2.0 * self.margin);
        Some(DVec2::new(on_chart(uv.x)?, on_chart(uv.y)?))
    }

    fn at_uv(&self, uv: DVec2) -> (Vec3, f64) {
        let ab = uv * (1.0 + 2.0 * self.margin) - self.margin;
        let q = self.p0 + ab.x * self.e1 + ab.y * self.e2;
        let d = q - self.p;
        let dist2 = d.length_squared();
        let w = d / dist2.sqrt();
        let n = self.e1.cross(self.e2);
        let cos = w.dot(n).abs() / n.length();
        let jac = n.length() * (1.0 + 2.0 * self.margin).powi(2) * cos / dist2;
        (w.as_vec3(), jac)
    }
}

/// Points `(x, y, 0)` of the unit disk charted by `(r^2, phi / 2 pi)`; area measure,
/// `dA = r dr dphi = pi du dv`.
#[derive(Clone, Copy, Debug)]
pub struct DiskChart;

impl Chart for DiskChart {
    fn to_uv(&self, x: Vec3) -> Option<DVec2> {
        let p = x.as_dvec3();
        if p.z != 0.0 {
            return None;
        }
        let phi = p.y.atan2(p.x);
        let phi = if phi < 0.0 { phi + 2.0 * PI } else { phi };
        Some(DVec2::new(
            on_chart(p.x * p.x + p.y * p.y)?,
            (phi / (2.0 * PI)).min(1.0),
        ))
    }

    fn at_uv(&self, uv: DVec2) -> (Vec3, f64) {
        let (r, phi) = (uv.x.sqrt(), 2.0 * PI * uv.y);
        (DVec3::new(r * phi.cos(), r * phi.sin(), 0.0).as_vec3(), PI)
    }
}

// ---------------------------------------------------------------------------------------
// Cubature.
// ---------------------------------------------------------------------------------------

/// Deepest subdivision of a cell by [`integrate_cell`] (cells of `4^-12` of the original).
const MAX_DEPTH: u32 = 12;

/// Tensor 3 x 3 Gauss-Legendre rule on `[u0, u1] x [v0, v1]` (exact for degree 5 per axis;
/// no node on the rectangle's edges).
fn gauss3(f: &impl Fn(f64, f64) -> f64, r: [f64; 4]) -> f64 {
    const X: [f64; 3] = [-0.774_596_669_241_483_4, 0.0, 0.774_596_669_241_483_4];
    const W: [f64; 3] = [5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0];
    let [u0, u1, v0, v1] = r;
    let (hu, hv) = (0.5 * (u1 - u0), 0.5 * (v1 - v0));
    let (mu, mv) = (0.5 * (u0 + u1), 0.5 * (v0 + v1));
    let mut sum = 0.0;
    for (xi, wi) in X.iter().zip(W) {
        for (xj, wj) in X.iter().zip(W) {
            sum += wi * wj * f(mu + hu * xi, mv + hv * xj);
        }
    }
    sum * hu * hv
}

fn quarters(r: [f64; 4]) -> [[f64; 4]; 4] {
    let [u0, u1, v0, v1] = r;
    let (um, vm) = (0.5 * (u0 + u1), 0.5 * (v0 + v1));
    [
        [u0, um, v0, vm],
        [um, u1, v0, vm],
        [u0, um, vm, v1],
        [um, u1, vm, v1],
    ]
}

fn refine(f: &impl Fn(f64, f64) -> f64, r: [f64; 4], coarse: f64, tol: f64, depth: u32) -> f64 {
    let qs = quarters(r);
    let fine = qs.map(|q| gauss3(f, q));
    let sum: f64 = fine.iter().sum();
    if depth >= MAX_DEPTH || (sum - coarse).abs() <= tol {
        return sum;
    }
    // Halving (not quartering) the tolerance per level lets the recursion end along a line
    // of discontinuity, where each level only halves the error of the cells it crosses.
    qs.iter()
        .zip(fine)
        .map(|(&q, c)| refine(f, q, c, 0.5 * tol, depth + 1))
        .sum()
}

/// The integral of `f` over the rectangle `r = [u0, u1, v0, v1]`: 3 x 3 Gauss-Legendre,
/// recursively split in four until a split changes the result by at most
/// `max(rel_tol |I|, abs_tol)`.
pub fn integrate_cell(
    f: &impl Fn(f64, f64) -> f64,
    r: [f64; 4],
    rel_tol: f64,
    abs_tol: f64,
) -> f64 {
    let coarse = gauss3(f, r);
    let fine: f64 = quarters(r).iter().map(|&q| gauss3(f, q)).sum();
    let tol = (rel_tol * coarse.abs().max(fine.abs())).max(abs_tol);
    refine(f, r, coarse, tol, 0)
}

/// The density `pdf` times the chart's Jacobian, as a function of the chart coordinates.
fn density_on(chart: &impl Chart, pdf: &impl Fn(Vec3) -> f32) -> impl Fn(f64, f64) -> f64 {
    move |u, v| {
        let (x, jac) = chart.at_uv(DVec2::new(u, v));
        let p = pdf(x) as f64;
        if p > 0.0 && jac > 0.0 { p * jac } else { 0.0 }
    }
}

/// The cells of a `res` grid as `[u0, u1, v0, v1]`, row-major with `v` fastest.
fn cells(res: (usize, usize)) -> impl Iterator<Item = [f64; 4]> {
    let (nu, nv) = res;
    (0..nu).flat_map(move |i| {
        (0..nv).map(move |j| {
            [
                i as f64 / nu as f64,
                (i + 1) as f64 / nu as f64,
                j as f64 / nv as f64,
                (j + 1) as f64 / nv as f64,
            ]
        })
    })
}

/// Midpoint-rule masses of the cells of a `res` grid, `k x k` sub-cells each.
fn midpoint_masses(
    chart: &impl Chart,
    res: (usize, usize),
    k: usize,
    pdf: &impl Fn(Vec3) -> f32,
) -> Vec<f64> {
    let f = density_on(chart, pdf);
    cells(res)
        .map(|[u0, u1, v0, v1]| {
            let (du, dv) = ((u1 - u0) / k as f64, (v1 - v0) / k as f64);
            let mut sum = 0.0;
            for a in 0..k {
                for b in 0..k {
                    sum += f(u0 + (a as f64 + 0.5) * du, v0 + (b as f64 + 0.5) * dv);
                }
            }
            sum * du * dv
        })
        .collect()
}

/// Integrals of the density `pdf` (in the chart's measure) over each cell of a
/// `res_u x res_v` grid on `chart`, row-major with `v` fastest.
pub fn cell_masses(
    chart: &impl Chart,
    res: (usize, usize),
    pdf: &impl Fn(Vec3) -> f32,
    rel_tol: f64,
    abs_tol: f64,
) -> Vec<f64> {
    let f = density_on(chart, pdf);
    cells(res)
        .map(|r| integrate_cell(&f, r, rel_tol, abs_tol))
        .collect()
}

// ---------------------------------------------------------------------------------------
// The 2D test.
// ---------------------------------------------------------------------------------------

/// One sample of a routine: the point or direction, and the density it reported with it
/// (`None` for warps, whose density is only available as a function).
#[derive(Clone, Copy, Debug)]
pub struct Drawn {
    /// The sampled direction or point.
    pub x: Vec3,
    /// The density reported with it, in the chart's measure.
    pub pdf: Option<f32>,
}

impl Drawn {
    /// A sample without a reported density.
    pub fn point(x: Vec3) -> Self {
        Drawn { x, pdf: None }
    }

    /// A sample with its reported density.
    pub fn with_pdf(x: Vec3, pdf: f32) -> Self {
        Drawn { x, pdf: Some(pdf) }
    }
}

/// How a 2D test histograms and integrates.
#[derive(Clone, Copy, Debug)]
pub struct Setup {
    /// Cells along the chart's `u` and `v`.
    pub res: (usize, usize),
    /// Number of samples `N`.
    pub samples: usize,
    /// Seed of the one `Sampler::new(seed, 0, 0)` stream all samples are drawn from.
    pub seed: u64,
    /// How each cell's expected mass is integrated.
    pub rule: Rule,
}

/// How [`chi2_2d`] integrates the density over a cell.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Rule {
    /// Adaptive 3 x 3 Gauss-Legendre cubature ([`integrate_cell`]), for any density.
    Adaptive,
    /// The midpoints of `k x k` equal sub-cells: exact for a density that is constant on each
    /// sub-cell (a tabulated map whose texels the grid aligns with).
    Midpoint(usize),
}

impl Setup {
    /// `samples` samples on a `res` grid, no forced subdivision.
    pub fn new(res: (usize, usize), samples: usize, seed: u64) -> Self {
        Setup {
            res,
            samples,
            seed,
            rule: Rule::Adaptive,
        }
    }
}

/// Everything a 2D test measured.
#[derive(Clone, Debug)]
pub struct Report {
    /// What was tested.
    pub name: String,
    /// The chi-square test of the histogram (cells plus the failed / outside category).
    pub chi2: Chi2,
    /// Integral of the density over the chart.
    pub integral: f64,
    /// Samples drawn.
    pub samples: usize,
    /// Samples the routine did not produce (`None`).
    pub failed: u64,
    /// Samples outside the chart.
    pub outside: u64,
    /// Samples where the density function is not positive and finite.
    pub zero_pdf: u64,
    /// Samples whose reported density was compared with the density function.
    pub pdf_checked: u64,
    /// Of those, how many differ by more than [`PDF_REL_TOL`] (relative), even at a probe
    /// [`EDGE_PROBE`] away.
    pub pdf_mismatches: u64,
    /// Samples on a discontinuity of the density (within [`EDGE_PROBE`]) whose reported
    /// density, or positive density, was found only at a probe.
    pub on_edge: u64,
    /// The largest relative difference, with the sample, its reported and evaluated density.
    pub worst_pdf: (f64, Vec3, f32, f32),
    /// The first few mismatches: sample, reported and evaluated density.
    pub mismatch_examples: Vec<(Vec3, f32, f32)>,
    /// Seconds spent sampling and integrating.
    pub seconds: (f64, f64),
    /// The categories contributing most to the statistic (for diagnosing a rejection).
    pub worst_cells: Vec<CellCount>,
}

/// One category of a 2D test.
#[derive(Clone, Copy, Debug)]
pub struct CellCount {
    /// Cell index `(i, j)` along `(u, v)`; `None` for the failed / outside category.
    pub cell: Option<(usize, usize)>,
    /// Samples counted.
    pub observed: u64,
    /// Samples expected.
    pub expected: f64,
}

impl CellCount {
    /// The cell's term `(O - E)^2 / E` of Pearson's statistic.
    pub fn contribution(&self) -> f64 {
        (self.observed as f64 - self.expected).powi(2) / self.expected
    }
}

impl Report {
    /// Prints a one-line summary (shown with `--nocapture`).
    pub fn print(&self) {
        println!(
            "{:<44} chi2 = {:>10.1}  dof = {:>5}  p = {:.4}  integral = {:.6}  failed = {}/{}  \
             outside = {}  pooled = {}  pdf max rel err = {:.1e} ({} of {} > tol, {} on an edge)  \
             time = {:.2} s + {:.2} s",
            self.name,
            self.chi2.statistic,
            self.chi2.dof,
            self.chi2.p_value,
            self.integral,
            self.failed,
            self.samples,
            self.outside,
            self.chi2.pooled_cells,
            self.worst_pdf.0,
            self.pdf_mismatches,
            self.pdf_checked,
            self.on_edge,
            self.seconds.0,
            self.seconds.1,
        );
    }

    /// Prints the categories contributing most to the statistic.
    pub fn print_worst_cells(&self) {
        for c in &self.worst_cells {
            println!(
                "    cell {:?}: observed {}, expected {:.1}, (O - E)^2 / E = {:.1}",
                c.cell,
                c.observed,
                c.expected,
                c.contribution()
            );
        }
    }

    /// Asserts that every reported density equals the density function at its sample
    /// (relative [`PDF_REL_TOL`]) and that no sample lies where the density is zero.
    pub fn assert_pdf_consistent(&self) {
        assert_eq!(
            self.pdf_mismatches,
            0,
            "{}: {} of {} reported densities differ from the density function by more than \
             {PDF_REL_TOL} (worst: relative {:.3e} at {:?}: reported {}, evaluated {}; \
             first (sample, reported, evaluated): {:?})",
            self.name,
            self.pdf_mismatches,
            self.pdf_checked,
            self.worst_pdf.0,
            self.worst_pdf.1,
            self.worst_pdf.2,
            self.worst_pdf.3,
            self.mismatch_examples
        );
        assert_eq!(
            self.zero_pdf, 0,
            "{}: {} samples lie where the density function is zero",
            self.name, self.zero_pdf
        );
        assert!(
            self.on_edge as f64 <= EDGE_MAX_FRACTION * self.samples as f64,
            "{}: {} of {} samples needed a probe {EDGE_PROBE} away to match their density",
            self.name,
            self.on_edge,
            self.samples
        );
    }

    /// Asserts that the density integrates to 1 over the chart within `tol`.
    pub fn assert_normalised(&self, tol: f64) {
        assert!(
            (self.integral - 1.0).abs() <= tol,
            "{}: the density integrates to {} over its domain, not 1 (tolerance {tol})",
            self.name,
            self.integral
        );
    }
}

/// `|reported - evaluated| / reported`, infinite if undefined.
fn relative_error(reported: f32, evaluated: f32) -> f64 {
    let rel = ((reported as f64 - evaluated as f64) / reported as f64).abs();
    if rel.is_nan() { f64::INFINITY } else { rel }
}

/// The points [`EDGE_PROBE`] away from `x` along the chart's `u` and `v` (none if `x` is
/// off the chart).
fn probes(chart: &impl Chart, x: Vec3) -> impl Iterator<Item = Vec3> + '_ {
    let uv = chart.to_uv(x);
    [(1.0, 0.0), (-1.0, 0.0), (0.0, 1.0), (0.0, -1.0)]
        .into_iter()
        .filter_map(move |(du, dv)| {
            let q = (uv? + EDGE_PROBE * DVec2::new(du, dv)).clamp(DVec2::ZERO, DVec2::ONE);
            Some(chart.at_uv(q).0)
        })
}

/// Relative tolerance of the cubature per cell. A relative error `e` in a cell expecting `E`
/// samples adds about `e^2 E` to Pearson's statistic: with `e = 3e-4` that is below `0.1` in
/// total for `N = 10^7`, against the statistic's standard deviation `sqrt(2 dof) > 40`.
/// (Smooth cells converge far below the tolerance: the refined rule is 64 times as accurate
/// as the coarse one it is compared with.)
const CUBATURE_REL_TOL: f64 = 3e-4;

/// Runs the chi-square test of `sample` against the density `pdf` on `chart`.
///
/// `sample` draws one sample from the shared stream (or `None` if the routine produced
/// none); `pdf` is the routine's density function in the chart's measure. Also records
/// whether each reported density matches `pdf` at its sample.
pub fn chi2_2d(
    name: &str,
    chart: &impl Chart,
    setup: Setup,
    mut sample: impl FnMut(&mut Sampler) -> Option<Drawn>,
    pdf: impl Fn(Vec3) -> f32,
) -> Report {
    let (nu, nv) = setup.res;
    let cells = nu * nv;
    // The last category holds the failed and outside samples.
    let mut observed = vec![0u64; cells + 1];
    let mut sampler = Sampler::new(setup.seed, 0, 0);
    let (mut failed, mut outside, mut zero_pdf) = (0u64, 0u64, 0u64);
    let (mut pdf_checked, mut pdf_mismatches, mut on_edge) = (0u64, 0u64, 0u64);
    let mut worst_pdf = (0.0f64, Vec3::ZERO, 0.0f32, 0.0f32);
    let mut mismatch_examples = Vec::new();
    let start = Instant::now();
    for _ in 0..setup.samples {
        let Some(d) = sample(&mut sampler) else {
            failed += 1;
            observed[cells] += 1;
            continue;
        };
        let evaluated = pdf(d.x);
        let positive = |p: f32| p > 0.0 && p.is_finite();
        let mut edge = false;
        if !positive(evaluated) {
            if probes(chart, d.x).any(|x| positive(pdf(x))) {
                edge = true;
            } else {
                zero_pdf += 1;
            }
        }
        if let Some(reported) = d.pdf {
            pdf_checked += 1;
            let rel = relative_error(reported, evaluated);
            if rel > PDF_REL_TOL {
                if probes(chart, d.x).any(|x| relative_error(reported, pdf(x)) <= PDF_REL_TOL) {
                    edge = true;
                } else {
                    pdf_mismatches += 1;
                    if mismatch_examples.len() < 8 {
                        mismatch_examples.push((d.x, reported, evaluated));
                    }
                }
            }
            if rel > worst_pdf.0 {
                worst_pdf = (rel, d.x, reported, evaluated);
            }
        }
        on_edge += edge as u64;
        match chart.to_uv(d.x) {
            Some(uv) => {
                let i = ((uv.x * nu as f64) as usize).min(nu - 1);
                let j = ((uv.y * nv as f64) as usize).min(nv - 1);
                observed[i * nv + j] += 1;
            }
            None => {
                outside += 1;
                observed[cells] += 1;
            }
        }
    }
    let sampling_seconds = start.elapsed().as_secs_f64();
    let start = Instant::now();
    let n = setup.samples as f64;
    // Absolute floor: a hundredth of a sample.
    let masses = match setup.rule {
        Rule::Adaptive => cell_masses(chart, setup.res, &pdf, CUBATURE_REL_TOL, 0.01 / n),
        Rule::Midpoint(k) => midpoint_masses(chart, setup.res, k, &pdf),
    };
    let integral: f64 = masses.iter().sum();
    let mut expected: Vec<f64> = masses.iter().map(|m| m * n).collect();
    // No rescaling to N: a density that integrates to more than 1 must show in the statistic.
    expected.push(((1.0 - integral) * n).max(0.0));
    let mut worst_cells: Vec<CellCount> = (0..=cells)
        .filter(|&k| expected[k] >= MIN_EXPECTED)
        .map(|k| CellCount {
            cell: (k < cells).then_some((k / nv, k % nv)),
            observed: observed[k],
            expected: expected[k],
        })
        .collect();
    worst_cells.sort_by(|a, b| b.contribution().total_cmp(&a.contribution()));
    worst_cells.truncate(6);
    Report {
        name: name.to_string(),
        chi2: pearson(&observed, &expected),
        worst_cells,
        integral,
        samples: setup.samples,
        failed,
        outside,
        zero_pdf,
        pdf_checked,
        pdf_mismatches,
        on_edge,
        worst_pdf,
        mismatch_examples,
        seconds: (sampling_seconds, start.elapsed().as_secs_f64()),
    }
}

/// The integral of `f` over `chart` (in the chart's measure), by the cubature of the tests on
/// a `res` grid.
pub fn integrate(chart: &impl Chart, res: (usize, usize), f: impl Fn(Vec3) -> f32) -> f64 {
    cell_masses(chart, res, &f, CUBATURE_REL_TOL, 1e-12)
        .iter()
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `ln Gamma` at the integers is the log factorial, and `Gamma(1/2) = sqrt(pi)`.
    #[test]
    fn ln_gamma_matches_factorials() {
        let mut log_fact = 0.0f64;
        for n in 1..300u32 {
            // ln Gamma(n) = ln (n-1)!
            let lg = ln_gamma(n as f64);
            assert!(
                (lg - log_fact).abs() <= 1e-12 * log_fact.max(1.0),
                "ln_gamma({n}) = {lg}, ln({}!) = {log_fact}",
                n - 1
            );
            log_fact += (n as f64).ln();
        }
        assert!((ln_gamma(0.5) - 0.5 * PI.ln()).abs() < 1e-13);
    }

    /// The chi-square tail against closed forms: `e^(-x/2)` for 2 degrees of freedom, the
    /// Poisson sum `Q(k, x) = sum_{i<k} e^-x x^i / i!` for `2k` degrees of freedom (up to 2000,
    /// both branches of `gamma_q`), and tabulated quantiles for odd degrees of freedom.
    #[test]
    fn chi2_tail_matches_closed_forms() {
        for x in [0.01, 0.5, 1.0, 2.0, 5.0, 10.0, 50.0, 200.0] {
            let q = chi2_sf(x, 2);
            let exact = (-x / 2.0f64).exp();
            assert!(
                (q - exact).abs() <= 1e-13 * exact.max(1e-300),
                "{x}: {q} vs {exact}"
            );
        }
        for k in [1u32, 2, 3, 7, 20, 100, 500, 1000] {
            let kf = k as f64;
            for x in [
                0.3 * kf,
                kf - 2.0 * kf.sqrt(),
                kf,
                kf + 1.5,
                kf + 3.0 * kf.sqrt(),
                2.0 * kf,
            ] {
                if x <= 0.0 {
                    continue;
                }
                // sum_{i<k} exp(-x + i ln x - ln i!), terms in log space.
                let mut log_fact = 0.0;
                let mut exact = 0.0;
                for i in 0..k {
                    if i > 0 {
                        log_fact += (i as f64).ln();
                    }
                    exact += (-x + i as f64 * x.ln() - log_fact).exp();
                }
                let q = gamma_q(kf, x);
                assert!(
                    (q - exact).abs() <= 1e-10 * exact + 1e-300,
                    "Q({k}, {x}) = {q}, Poisson sum {exact}"
                );
            }
        }
        // Upper quantiles: chi2(1) at 3.8415 is 5%, chi2(10) at 23.209 is 1%, chi2(3) at 16.266
        // is 0.1%.
        assert!((chi2_sf(3.841_458_820_694_124, 1) - 0.05).abs() < 1e-12);
        assert!((chi2_sf(23.209_251_158_954_356, 10) - 0.01).abs() < 1e-12);
        assert!((chi2_sf(16.266_236_196_238_13, 3) - 0.001).abs() < 1e-12);
    }

    /// Pearson's test pools sparse cells, and merges a pool that stays sparse.
    #[test]
    fn pearson_pools_sparse_cells() {
        // Two regular cells and three sparse ones (pooled: expected 6, observed 6).
        let c = pearson(&[100, 90, 2, 3, 1], &[95.0, 95.0, 1.0, 2.0, 3.0]);
        assert_eq!(c.pooled_cells, 3);
        assert_eq!(c.dof, 2);
        let stat = 25.0 / 95.0 + 25.0 / 95.0;
        assert!((c.statistic - stat).abs() < 1e-12, "{}", c.statistic);
        // A pool below 5 expected is merged into the smallest regular cell.
        let c = pearson(&[50, 40, 10], &[49.0, 50.0, 1.0]);
        assert_eq!(c.dof, 1);
        // (50 + 10 - 49 - 1)^2 / 50 + (40 - 50)^2 / 50
        assert!((c.statistic - 4.0).abs() < 1e-12, "{}", c.statistic);
        // Samples in cells expected to be empty count against the smallest regular cell.
        let c = pearson(&[500, 500, 100], &[550.0, 550.0, 0.0]);
        assert_eq!(c.dof, 1);
        assert!(
            (c.statistic - 2.0 * 2500.0 / 550.0).abs() < 1e-12,
            "{}",
            c.statistic
        );
    }

    /// The cubature integrates smooth densities, densities with a kink, and densities whose jump
    /// lies on cell edges (the charts' contract) to better than `1e-5` relative; the charts
    /// invert each other.
    #[test]
    fn cubature_integrates_what_the_charts_promise() {
        let sphere = SphereChart::around(Vec3::new(0.3, 0.4, 0.5), Radial::Cos { lo: -1.0 });
        // max(0, cos) about an axis off the chart's (a kink across cells): pi.
        let cos = integrate(&sphere, (32, 64), |w| w.z.max(0.0));
        assert!((cos - PI).abs() < 1e-5 * PI, "{cos}");
        // A cone about the chart's axis with its rim at the knot: 2 pi (1 - c).
        let (axis, c) = (Vec3::new(0.3, 0.4, 0.5).normalize(), 0.8f32);
        let cone = SphereChart::around(axis, Radial::Knot { c: c as f64 });
        let omega = integrate(
            &cone,
            (32, 64),
            |w| if w.dot(axis) >= c { 1.0 } else { 0.0 },
        );
        let exact = 2.0 * PI * (1.0 - c as f64);
        assert!((omega - exact).abs() < 1e-5 * exact, "{omega} vs {exact}");
        // A unit square at height 1 seen from below its corner, on a window chart whose cell
        // edges include the square's: atan(a b / (h sqrt(a^2 + b^2 + h^2))) = atan(1 / sqrt(3)).
        let window = PlaneWindowChart::new(Vec3::ZERO, Vec3::Z, Vec3::X, Vec3::Y, 0.5);
        let inside = |w: Vec3| {
            let q = w / w.z;
            if w.z > 0.0 && (0.0..=1.0).contains(&q.x) && (0.0..=1.0).contains(&q.y) {
                1.0
            } else {
                0.0
            }
        };
        let omega = integrate(&window, (32, 32), inside);
        let exact = (1.0f64 / 3.0f64.sqrt()).atan();
        assert!((omega - exact).abs() < 1e-5 * exact, "{omega} vs {exact}");
        // The charts invert each other.
        let uv = DVec2::new(0.3, 0.7);
        for chart in [&sphere as &dyn Chart, &cone, &window] {
            let back = chart.to_uv(chart.at_uv(uv).0).expect("on the chart");
            assert!((back - uv).abs().max_element() < 1e-6, "{back}");
        }
    }
}
