//! Stage 1 sampling test suite: chi-square goodness-of-fit tests of every sampling routine
//! the direct-lighting estimators rely on, after Nori's `warptest` and pbrt's chi-square
//! tests.
//!
//! Each test draws `N = 10^6` samples from one routine (one seeded stream,
//! `Sampler::new(seed, 0, 0)`, the seed a hash of the test's name), histograms them over a
//! chart of the routine's domain and compares the counts with the routine's own density
//! integrated over each cell (see `pt_testkit::chi2`). The suite holds `m = 28` chi-square tests
//! ([`M`], checked against the suite by `documented_m_matches_the_suite`); with the
//! family-wise level `alpha = 0.01` and Šidák's correction each test rejects when
//! `p < alpha_i = 1 - (1 - alpha)^(1/m) ≈ 3.59e-4`. All tests are deterministic: a
//! correct routine passes every run; under the null hypothesis the chance that any test of a
//! fresh seed fails is 1%.
//!
//! Alongside each chi-square test the same samples check that
//! - the density reported with a sample equals the density function at the sample
//!   (relative `1e-3`, every sample) and no sample lies where the density is zero;
//! - the density integrates to 1 over its domain (cubature, [`INTEGRAL_TOL`]), for routines
//!   that always return a sample (GGX sampling loses the samples reflected below the horizon:
//!   its chi-square test counts them as a category of their own).
//!
//! Every chart puts the jumps of its density (the edge of a cone, the horizon of a BSDF, the
//! edges of a light seen through its plane, the texels of the sky) on cell edges, where the
//! cubature of the expected counts is accurate to far better than the statistic can see.
//!
//! The negative controls show that the tests have power: they must reject a sampler tested
//! against a wrong density (cosine samples against the uniform density, GGX of roughness 0.3
//! against 0.33, an area-to-solid-angle conversion without the light's cosine).
//!
//! `PT_CHI2_SAMPLES=10000000` reruns the suite with ten times the samples (about ten times
//! the time; it passes too), and `PT_CHI2_SEED=<any text>` on other streams.

use pt_core::camera::CameraDesc;
use pt_core::envmap::EnvironmentMap;
use pt_core::glam::Mat3;
use pt_core::glam::{Vec2, Vec3};
use pt_core::image_io::RgbImage;
use pt_core::light::{Environment, Light, LightSampling, LightSelect};
use pt_core::light_sampler::LightSampler;
use pt_core::material::{Bsdf, Material, Texture};
use pt_core::microfacet::Ggx;
use pt_core::sampling::{
    square_to_cosine_hemisphere, square_to_cosine_hemisphere_pdf, square_to_uniform_cone,
    square_to_uniform_cone_pdf, square_to_uniform_disk, square_to_uniform_disk_pdf,
    square_to_uniform_hemisphere, square_to_uniform_hemisphere_pdf, square_to_uniform_sphere,
    square_to_uniform_sphere_pdf, square_to_uniform_triangle,
};
use pt_core::scene::{Emission, SceneBuilder};
use pt_core::shape::{self, Shape};
use pt_core::sky::{Sky, SkyParams};
use pt_core::{Ray, Rgb, Sampler, Scene};
use pt_testkit::chi2::{
    Chart, Chi2, DiskChart, Drawn, Planar, PlanarChart, PlaneWindowChart, Radial, Report, Rule,
    Setup, SphereChart, SphereSurfaceChart, chi2_2d, integrate, pearson,
};
use pt_testkit::sidak_alpha;
use std::f64::consts::PI;

/// Family-wise significance level of the suite.
const ALPHA: f64 = 0.01;

/// Number of chi-square tests in the suite (`m` of the Šidák correction).
const M: usize = 28;

/// Samples per chi-square test.
const N: usize = 1_000_000;

/// The number of samples per test: [`N`], or `PT_CHI2_SAMPLES` if set (to re-check a
/// sampler with more power, e.g. `10000000`: then any bias in the density ten times smaller
/// in relative terms shows).
fn samples() -> usize {
    std::env::var("PT_CHI2_SAMPLES")
        .ok()
        .map(|s| s.parse().expect("PT_CHI2_SAMPLES is a sample count"))
        .unwrap_or(N)
}

/// Tolerance of `|integral of the density - 1|`. The cubature meets a relative `3e-4` per
/// cell at worst (the suite's integrals are within `2e-5` of 1, the largest error from the
/// single-precision constant density of a narrow cone), and this is still three orders of
/// magnitude below the factors a wrong density usually misses (`pi`, 2, a cosine).
const INTEGRAL_TOL: f64 = 1e-3;

/// The per-test significance level after Šidák's correction.
fn alpha_i() -> f64 {
    sidak_alpha(ALPHA, M)
}

/// A seed per test (FNV-1a of its name, and of `PT_CHI2_SEED` if set, to run the suite on
/// other streams), so that the tests draw independent streams.
fn seed_of(name: &str) -> u64 {
    let extra = std::env::var("PT_CHI2_SEED").unwrap_or_default();
    name.bytes()
        .chain(extra.bytes())
        .fold(0xcbf2_9ce4_8422_2325, |h, b| {
            (h ^ b as u64).wrapping_mul(0x0100_0000_01b3)
        })
}

/// The standard setup: `N` samples on a `res` grid, seeded by `name`.
fn setup(name: &str, res: (usize, usize)) -> Setup {
    Setup::new(res, samples(), seed_of(name))
}

/// Whether a routine's density must integrate to 1 over the chart.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Mass {
    /// The routine always returns a sample: its density integrates to 1.
    One,
    /// The routine may return no sample: its density integrates to less than 1.
    AtMostOne,
}

/// Prints the report and asserts its density checks; returns its chi-square test.
fn finish(report: Report, mass: Mass) -> Chi2 {
    report.print();
    if report.chi2.p_value < alpha_i() {
        report.print_worst_cells();
    }
    report.assert_pdf_consistent();
    match mass {
        Mass::One => report.assert_normalised(INTEGRAL_TOL),
        Mass::AtMostOne => assert!(
            report.integral <= 1.0 + INTEGRAL_TOL,
            "{}: the density integrates to {} > 1",
            report.name,
            report.integral
        ),
    }
    report.chi2
}

/// Defines one `#[test]` per chi-square case, each asserting `p >= alpha_i`, and counts them
/// in `SUITE_SIZE`.
macro_rules! chi2_suite {
    ($($(#[$attr:meta])* fn $name:ident() $body:block)*) => {
        /// Number of chi-square tests the suite defines.
        const SUITE_SIZE: usize = [$(stringify!($name)),*].len();
        $(
            $(#[$attr])*
            ///
            /// Significance: rejects when `p < alpha_i = 1 - 0.99^(1/28) ≈ 3.59e-4` (Šidák over
            /// the suite's 28 chi-square tests, family-wise `alpha = 0.01`), `N = 10^6`.
            #[test]
            fn $name() {
                let chi2: Chi2 = $body;
                let alpha = alpha_i();
                assert!(
                    chi2.p_value >= alpha,
                    "{}: rejected, p = {:.3e} < alpha_i = {alpha:.3e} (statistic {:.1}, {} dof)",
                    stringify!($name),
                    chi2.p_value,
                    chi2.statistic,
                    chi2.dof,
                );
            }
        )*
    };
}

// ---------------------------------------------------------------------------------------
// Fixtures.
// ---------------------------------------------------------------------------------------

/// A camera for the test scenes (never used to render).
fn camera() -> CameraDesc {
    CameraDesc {
        from: Vec3::new(0.0, 0.0, 5.0),
        to: Vec3::ZERO,
        up: Vec3::Y,
        fov_deg: 40.0,
        lens_radius: 0.0,
        focus_distance: 1.0,
    }
}

/// The direction at polar angle `theta_deg` and azimuth `phi` in `bsdf`'s shading frame.
fn local_direction(bsdf: &Bsdf, theta_deg: f32, phi: f32) -> Vec3 {
    let t = theta_deg.to_radians();
    bsdf.frame
        .to_world(Vec3::new(t.sin() * phi.cos(), t.sin() * phi.sin(), t.cos()))
        .normalize()
}

/// A tilted shading normal, so that the BSDF frames are not the world axes.
fn tilted_normal() -> Vec3 {
    Vec3::new(0.2, -0.3, 1.0).normalize()
}

/// The chart of the GGX tests: the hemisphere around `ns` by `(theta / (pi/2), phi / 2 pi)`
/// in 32 x 128 cells of about 2.8 x 2.8 degrees at the equator, fine enough for the lobe of
/// `alpha = 0.1` (about 11 degrees wide) and with the horizon, where `Bsdf::pdf` drops to
/// zero, on a cell edge.
const GGX_RES: (usize, usize) = (32, 128);

/// GGX visible-normal sampling through `Bsdf::sample` of an aluminium conductor with roughness
/// `alpha`, seen from polar angle `theta_o_deg`, against `Bsdf::pdf`, on the hemisphere
/// chart [`GGX_RES`].
fn ggx_case(name: &str, alpha: f32, theta_o_deg: f32) -> Chi2 {
    let ns = tilted_normal();
    let bsdf = Material::aluminium(alpha).bsdf(ns, Vec2::ZERO);
    let wo = local_direction(&bsdf, theta_o_deg, 0.7);
    let chart = SphereChart::around(ns, Radial::Theta { max: 0.5 * PI });
    let report = chi2_2d(
        name,
        &chart,
        setup(name, GGX_RES),
        |s| {
            let u_lobe = s.next_1d();
            bsdf.sample(wo, u_lobe, s.next_2d())
                .map(|b| Drawn::with_pdf(b.wi, b.pdf))
        },
        |wi| bsdf.pdf(wo, wi),
    );
    finish(report, Mass::AtMostOne)
}

/// The Lambertian BSDF's `sample` against its `pdf` on the whole sphere around the shading
/// normal (`wo` on the side given by `theta_o_deg`).
fn diffuse_case(name: &str, two_sided: bool, theta_o_deg: f32) -> Chi2 {
    let ns = tilted_normal();
    let material = Material::Diffuse {
        albedo: Texture::Constant(Rgb::new(0.2, 0.5, 0.8)),
        two_sided,
    };
    let bsdf = material.bsdf(ns, Vec2::ZERO);
    let wo = local_direction(&bsdf, theta_o_deg, -1.2);
    let chart = SphereChart::around(ns, Radial::Cos { lo: -1.0 });
    let report = chi2_2d(
        name,
        &chart,
        setup(name, (32, 64)),
        |s| {
            let u_lobe = s.next_1d();
            bsdf.sample(wo, u_lobe, s.next_2d())
                .map(|b| Drawn::with_pdf(b.wi, b.pdf))
        },
        |wi| bsdf.pdf(wo, wi),
    );
    finish(report, Mass::One)
}

/// `Shape::sample_area` against the uniform area density `1 / area` on the shape's chart.
fn area_case(name: &str, shape: Shape, chart: &impl Chart, res: (usize, usize)) -> Chi2 {
    let area = shape.area();
    let report = chi2_2d(
        name,
        chart,
        setup(name, res),
        |s| {
            let smp = shape.sample_area(s.next_2d());
            Some(Drawn::with_pdf(smp.value.p, smp.pdf))
        },
        |_| 1.0 / area,
    );
    finish(report, Mass::One)
}

/// `shape::sample_sphere_cone` from `p` outside the sphere: directions towards the returned
/// points against `sphere_cone_pdf` (for directions that hit the sphere, else 0), on a chart
/// around the cone's axis whose knot is the cone's rim.
fn sphere_cone_case(name: &str, center: Vec3, radius: f32, p: Vec3) -> Chi2 {
    let axis = center - p;
    let d2 = axis.as_dvec3().length_squared();
    let c = (1.0 - (radius as f64).powi(2) / d2).sqrt();
    let chart = SphereChart::around(axis, Radial::Knot { c });
    let sphere = Shape::Sphere { center, radius };
    let cone_pdf = shape::sphere_cone_pdf(center, radius, p).expect("p is outside the sphere");
    let report = chi2_2d(
        name,
        &chart,
        setup(name, (32, 64)),
        |s| {
            shape::sample_sphere_cone(center, radius, p, s.next_2d())
                .map(|smp| Drawn::with_pdf((smp.value.p - p).normalize(), smp.pdf))
        },
        |w| {
            if sphere.intersect(&Ray::new(p, w)).is_some() {
                cone_pdf
            } else {
                0.0
            }
        },
    );
    finish(report, Mass::One)
}

/// A scene holding one emitting `shape`, its light index and primitive index.
fn one_light_scene(shape: Shape, two_sided: bool) -> (Scene, usize, usize) {
    let mut b = SceneBuilder::new("chi2-light", camera());
    let black = b.material(Material::diffuse(Rgb::BLACK));
    b.shape(
        shape,
        black,
        Some(Emission {
            le: Rgb::new(2.0, 3.0, 4.0),
            two_sided,
        }),
    );
    let scene = b.build();
    let prim = match scene.lights.first() {
        Some(Light::Area { prim, .. }) => *prim as usize,
        other => panic!("the scene's only light is an area light, got {other:?}"),
    };
    (scene, 0, prim)
}

/// `Scene::sample_light(how)` of the scene's only light seen from `p`, in solid angle,
/// against `Scene::light_pdf` of the point a ray along the direction hits.
fn scene_light_case(
    name: &str,
    (scene, light, prim): &(Scene, usize, usize),
    p: Vec3,
    how: LightSampling,
    chart: &impl Chart,
) -> Chi2 {
    let report = chi2_2d(
        name,
        chart,
        setup(name, (32, 64)),
        |s| {
            scene
                .sample_light(*light, p, s.next_2d(), how)
                .map(|ls| Drawn::with_pdf(ls.wi, ls.pdf))
        },
        |w| {
            scene
                .intersect_prim(&Ray::new(p, w), *prim)
                .map_or(0.0, |hit| scene.light_pdf(*light, p, &hit, how))
        },
    );
    finish(report, Mass::One)
}

/// The rectangle light of the solid-angle test: 1 x 0.6 at height 1, facing down.
fn rect_light() -> Shape {
    Shape::Parallelogram {
        p0: Vec3::new(-0.5, 1.0, -0.3),
        e1: Vec3::new(1.0, 0.0, 0.0),
        e2: Vec3::new(0.0, 0.0, 0.6),
    }
}

/// Where the rectangle light is seen from: below it, off its centre.
fn rect_light_viewpoint() -> Vec3 {
    Vec3::new(0.2, 0.0, 0.1)
}

/// Directions from `p` by where they cross the rectangle light's plane, in a window with a
/// margin of half the light's size on every side.
fn rect_window(p: Vec3) -> PlaneWindowChart {
    match rect_light() {
        Shape::Parallelogram { p0, e1, e2 } => PlaneWindowChart::new(p, p0, e1, e2, 0.5),
        other => unreachable!("the rectangle light is a parallelogram, not {other:?}"),
    }
}

/// A scene with lights of very different power: two rectangles (one two-sided), a sphere, a
/// triangle, a point light and a constant environment.
fn selection_scene() -> Scene {
    let mut b = SceneBuilder::new("chi2-selection", camera());
    let black = b.material(Material::diffuse(Rgb::BLACK));
    let emit = |le: Rgb, two_sided| Some(Emission { le, two_sided });
    b.shape(
        Shape::Parallelogram {
            p0: Vec3::new(-1.0, 1.0, -1.0),
            e1: Vec3::X,
            e2: Vec3::Z,
        },
        black,
        emit(Rgb::new(1.0, 1.0, 1.0), false),
    );
    b.shape(
        Shape::Parallelogram {
            p0: Vec3::new(0.5, 1.0, 0.5),
            e1: Vec3::X * 0.5,
            e2: Vec3::Z * 0.5,
        },
        black,
        emit(Rgb::new(2.0, 4.0, 6.0), true),
    );
    b.shape(
        Shape::Sphere {
            center: Vec3::new(0.0, -0.5, 0.0),
            radius: 0.2,
        },
        black,
        emit(Rgb::splat(10.0), false),
    );
    b.shape(
        Shape::Triangle {
            p0: Vec3::new(-1.0, -1.0, 0.0),
            e1: Vec3::new(0.3, 0.0, 0.0),
            e2: Vec3::new(0.0, 0.2, 0.0),
        },
        black,
        emit(Rgb::splat(3.0), false),
    );
    b.point_light(Vec3::new(0.0, 2.0, 0.0), Rgb::new(0.1, 0.3, 0.5));
    b.environment(Environment::Constant {
        le: Rgb::splat(0.01),
    });
    b.build()
}

/// `LightSampler::sample` against `LightSampler::pmf`: a discrete chi-square test over the
/// lights, whose expected counts are `N pmf(i)`. Also checks that the reported probability
/// is the pmf and that the probabilities sum to 1.
fn selection_case(name: &str, select: LightSelect) -> Chi2 {
    let scene = selection_scene();
    let lights = LightSampler::new(&scene, select);
    let n_lights = scene.lights.len();
    assert_eq!(n_lights, 6, "the selection scene has six lights");
    let pmf: Vec<f64> = (0..n_lights)
        .map(|i| lights.pmf(Vec3::ZERO, i) as f64)
        .collect();
    let total: f64 = pmf.iter().sum();
    assert!(
        (total - 1.0).abs() < 1e-6,
        "{name}: light probabilities sum to {total}"
    );
    if select == LightSelect::Power {
        // Proportional to `Scene::light_power`, each area light with its shape's area.
        let power: Vec<f64> = (0..scene.lights.len())
            .map(|i| scene.light_power(i))
            .collect();
        let total_power: f64 = power.iter().sum();
        for (i, (p, w)) in pmf.iter().zip(&power).enumerate() {
            assert!(
                (p - w / total_power).abs() <= 1e-5 * p,
                "{name}: light {i} has probability {p}, its share of the power is {}",
                w / total_power
            );
        }
    }
    let mut observed = vec![0u64; n_lights];
    let n = samples();
    let mut sampler = Sampler::new(seed_of(name), 0, 0);
    for _ in 0..n {
        let chosen = lights
            .sample(Vec3::ZERO, sampler.next_1d())
            .expect("the scene has lights");
        let (i, p) = (chosen.light, chosen.pmf);
        assert!(
            ((p as f64 - pmf[i]) / pmf[i]).abs() < 1e-6,
            "{name}: light {i} reported probability {p}, the pmf says {}",
            pmf[i]
        );
        observed[i] += 1;
    }
    let expected: Vec<f64> = pmf.iter().map(|p| n as f64 * p).collect();
    let chi2 = pearson(&observed, &expected);
    println!(
        "{name:<44} chi2 = {:>10.1}  dof = {:>5}  p = {:.4}  pmf = {pmf:.4?}",
        chi2.statistic, chi2.dof, chi2.p_value
    );
    chi2
}

// ---------------------------------------------------------------------------------------
// The suite: one chi-square test per routine and configuration.
// ---------------------------------------------------------------------------------------

chi2_suite! {
    /// `square_to_uniform_hemisphere` against its pdf on `(cos(theta) in [0, 1], phi)`,
    /// 32 x 64 cells.
    fn uniform_hemisphere() {
        let name = "square_to_uniform_hemisphere";
        let chart = SphereChart::around(Vec3::Z, Radial::Cos { lo: 0.0 });
        let r = chi2_2d(name, &chart, setup(name, (32, 64)),
            |s| Some(Drawn::point(square_to_uniform_hemisphere(s.next_2d()))),
            square_to_uniform_hemisphere_pdf);
        finish(r, Mass::One)
    }

    /// `square_to_cosine_hemisphere` against `cos(theta) / pi` on `(cos(theta) in [0, 1],
    /// phi)`, 32 x 64 cells.
    fn cosine_hemisphere() {
        let name = "square_to_cosine_hemisphere";
        let chart = SphereChart::around(Vec3::Z, Radial::Cos { lo: 0.0 });
        let r = chi2_2d(name, &chart, setup(name, (32, 64)),
            |s| Some(Drawn::point(square_to_cosine_hemisphere(s.next_2d()))),
            square_to_cosine_hemisphere_pdf);
        finish(r, Mass::One)
    }

    /// `square_to_uniform_sphere` against `1 / (4 pi)` on `(cos(theta) in [-1, 1], phi)`.
    fn uniform_sphere() {
        let name = "square_to_uniform_sphere";
        let chart = SphereChart::around(Vec3::Z, Radial::Cos { lo: -1.0 });
        let r = chi2_2d(name, &chart, setup(name, (32, 64)),
            |s| Some(Drawn::point(square_to_uniform_sphere(s.next_2d()))),
            |_| square_to_uniform_sphere_pdf());
        finish(r, Mass::One)
    }

    /// `square_to_uniform_cone` with a narrow cone (`cos_theta_max = 0.95`), on the whole
    /// sphere with the rim as a cell boundary.
    fn uniform_cone_narrow() {
        uniform_cone_case("square_to_uniform_cone(0.95)", 0.95)
    }

    /// `square_to_uniform_cone` with a 60 degree half-angle (`cos_theta_max = 0.5`).
    fn uniform_cone_medium() {
        uniform_cone_case("square_to_uniform_cone(0.5)", 0.5)
    }

    /// `square_to_uniform_cone` wider than a hemisphere (`cos_theta_max = -0.3`).
    fn uniform_cone_wide() {
        uniform_cone_case("square_to_uniform_cone(-0.3)", -0.3)
    }

    /// `square_to_uniform_disk` (concentric map) against `1 / pi` in area, on `(r^2, phi)`.
    fn uniform_disk() {
        let name = "square_to_uniform_disk";
        let r = chi2_2d(name, &DiskChart, setup(name, (32, 64)),
            |s| {
                let p = square_to_uniform_disk(s.next_2d());
                Some(Drawn::point(Vec3::new(p.x, p.y, 0.0)))
            },
            |x| square_to_uniform_disk_pdf(Vec2::new(x.x, x.y)));
        finish(r, Mass::One)
    }

    /// `square_to_uniform_triangle`: barycentrics `(b1, b2)` uniform on the triangle
    /// `b1, b2 >= 0, b1 + b2 <= 1` (area 1/2, density 2), on the chart
    /// `(b1 + b2, b2 / (b1 + b2))`.
    fn uniform_triangle() {
        let name = "square_to_uniform_triangle";
        let chart = PlanarChart::new(Vec3::ZERO, Vec3::X, Vec3::Y, Planar::Triangle);
        let r = chi2_2d(name, &chart, setup(name, (32, 32)),
            |s| {
                let b = square_to_uniform_triangle(s.next_2d());
                Some(Drawn::point(Vec3::new(b.x, b.y, 0.0)))
            },
            |x| if x.x >= 0.0 && x.y >= 0.0 && x.x + x.y <= 1.0 { 2.0 } else { 0.0 });
        finish(r, Mass::One)
    }

    /// GGX visible normals, `alpha = 0.1`, normal incidence.
    fn ggx_alpha_0_1_normal() {
        ggx_case("ggx(alpha 0.1, theta_o 0)", 0.1, 0.0)
    }

    /// GGX visible normals, `alpha = 0.1`, `theta_o = 60` degrees.
    fn ggx_alpha_0_1_oblique() {
        ggx_case("ggx(alpha 0.1, theta_o 60)", 0.1, 60.0)
    }

    /// GGX visible normals, `alpha = 0.3`, `theta_o = 45` degrees.
    fn ggx_alpha_0_3_oblique() {
        ggx_case("ggx(alpha 0.3, theta_o 45)", 0.3, 45.0)
    }

    /// GGX visible normals, `alpha = 0.3`, grazing `theta_o = 85` degrees.
    fn ggx_alpha_0_3_grazing() {
        ggx_case("ggx(alpha 0.3, theta_o 85)", 0.3, 85.0)
    }

    /// GGX visible normals, `alpha = 0.7`, `theta_o = 20` degrees.
    fn ggx_alpha_0_7() {
        ggx_case("ggx(alpha 0.7, theta_o 20)", 0.7, 20.0)
    }

    /// GGX visible normals, `alpha = 1`, grazing `theta_o = 88` degrees (many samples lost
    /// below the horizon).
    fn ggx_alpha_1_grazing() {
        ggx_case("ggx(alpha 1, theta_o 88)", 1.0, 88.0)
    }

    /// The one-sided Lambertian BSDF seen from its front.
    fn diffuse_one_sided() {
        diffuse_case("diffuse(one-sided, front)", false, 35.0)
    }

    /// The two-sided Lambertian BSDF seen from its back (samples must flip to the back).
    fn diffuse_two_sided_back() {
        diffuse_case("diffuse(two-sided, back)", true, 130.0)
    }

    /// `Shape::sample_area` on a skewed parallelogram, in area on its `(a, b)` edge fractions.
    fn area_parallelogram() {
        let p0 = Vec3::new(0.3, -0.2, 1.0);
        let (e1, e2) = (Vec3::new(1.5, 0.2, 0.1), Vec3::new(-0.3, 0.8, 0.4));
        area_case("sample_area(parallelogram)", Shape::Parallelogram { p0, e1, e2 },
            &PlanarChart::new(p0, e1, e2, Planar::Parallelogram), (32, 32))
    }

    /// `Shape::sample_area` on a triangle, in area on `(b1 + b2, b2 / (b1 + b2))`.
    fn area_triangle() {
        let p0 = Vec3::new(-1.0, 0.5, 0.2);
        let (e1, e2) = (Vec3::new(0.4, 1.1, -0.3), Vec3::new(1.2, -0.2, 0.5));
        area_case("sample_area(triangle)", Shape::Triangle { p0, e1, e2 },
            &PlanarChart::new(p0, e1, e2, Planar::Triangle), (32, 32))
    }

    /// `Shape::sample_area` on a sphere, in area on its own `(phi / 2 pi, theta / pi)`.
    fn area_sphere() {
        let (center, radius) = (Vec3::new(0.5, -1.0, 2.0), 0.7);
        area_case("sample_area(sphere)", Shape::Sphere { center, radius },
            &SphereSurfaceChart::new(center, radius), (64, 32))
    }

    /// `sample_sphere_cone` close to the sphere (distance 1.25 radii: a wide cone).
    fn sphere_cone_near() {
        sphere_cone_case("sample_sphere_cone(near)", Vec3::new(0.1, 0.2, -0.3), 0.8,
            Vec3::new(0.1, 0.2, -0.3) + Vec3::new(0.6, -0.6, 0.529_15))
    }

    /// `sample_sphere_cone` far from the sphere (distance 20 radii: a narrow cone).
    fn sphere_cone_far() {
        sphere_cone_case("sample_sphere_cone(far)", Vec3::new(1.0, 2.0, 3.0), 0.25,
            Vec3::new(1.0, 2.0, 3.0) - 5.0 * Vec3::new(0.48, 0.6, 0.64))
    }

    /// `Scene::sample_light(LightSampling::Area)` on a rectangle light, converted to solid
    /// angle, against `Scene::light_pdf`, on directions charted by where they cross the
    /// light's plane (a window twice the light's size, its edges on cell edges).
    fn scene_rect_area_in_solid_angle() {
        let lit = one_light_scene(rect_light(), false);
        let p = rect_light_viewpoint();
        scene_light_case("scene rect light (area -> solid angle)", &lit, p, LightSampling::Area,
            &rect_window(p))
    }

    /// `Scene::sample_light(LightSampling::SolidAngle)` on a one-sided sphere light seen from
    /// outside (the cone it subtends), against `Scene::light_pdf`.
    fn scene_sphere_solid_angle() {
        let (center, radius) = (Vec3::new(0.2, 2.0, -0.3), 0.5);
        let lit = one_light_scene(Shape::Sphere { center, radius }, false);
        let p = Vec3::ZERO;
        let c = (1.0 - (radius as f64).powi(2) / (center - p).as_dvec3().length_squared()).sqrt();
        let chart = SphereChart::around(center - p, Radial::Knot { c });
        scene_light_case("scene sphere light (solid angle)", &lit, p, LightSampling::SolidAngle,
            &chart)
    }

    /// `Scene::sample_light(LightSampling::SolidAngle)` from inside a two-sided sphere light,
    /// where it falls back to area sampling converted to solid angle: every direction.
    fn scene_sphere_inside() {
        let lit = one_light_scene(Shape::Sphere { center: Vec3::ZERO, radius: 1.0 }, true);
        let p = Vec3::new(0.3, -0.2, 0.4);
        let chart = SphereChart::around(Vec3::Z, Radial::Cos { lo: -1.0 });
        scene_light_case("scene sphere light (inside, area fallback)", &lit, p,
            LightSampling::SolidAngle, &chart)
    }

    /// `Sky::sample` against `Sky::pdf` on the sky's own lat-long parameterisation
    /// (`theta / pi` from `+y` by `phi / 2 pi` from `+x` towards `+z`), 128 x 256 cells of
    /// 4 x 4 texels each, so that the piecewise-constant density is resolved exactly.
    fn sky_environment() {
        let name = "Sky::sample";
        let sky = Sky::new(SkyParams::default());
        let chart = SphereChart::with_frame(Vec3::X, Vec3::Z, Vec3::Y, Radial::Theta { max: PI });
        // The density is constant on each texel: the midpoints of a cell's 4 x 4 texels
        // integrate it exactly.
        let mut st = setup(name, (128, 256));
        st.rule = Rule::Midpoint(4);
        let r = chi2_2d(name, &chart, st,
            |s| sky.sample(s.next_2d()).map(|(w, pdf)| Drawn::with_pdf(w, pdf)),
            |w| sky.pdf(w));
        finish(r, Mass::One)
    }

    /// `EnvironmentMap::sample` against `EnvironmentMap::pdf` for a 256 x 128 map with a
    /// bright spot, a gradient and a black band, turned about an oblique axis, on the map's
    /// own lat-long chart (its frame from `EnvironmentMap::frame`), 64 x 128 cells of 2 x 2
    /// texels each, integrated exactly by the midpoint rule.
    fn environment_map() {
        let name = "EnvironmentMap::sample";
        let (w, h) = (256usize, 128usize);
        let data = (0..w * h)
            .flat_map(|k| {
                let (x, y) = ((k % w) as f32 / w as f32, (k / w) as f32 / h as f32);
                let spot = if (x - 0.3).abs() < 0.02 && (y - 0.35).abs() < 0.03 { 500.0 } else { 0.0 };
                let band = if (0.6..0.7).contains(&y) { 0.0 } else { 1.0 };
                [band * (0.2 + x) + spot, band * (1.0 - y), 0.5 * band + spot]
            })
            .collect();
        let image = RgbImage { width: w as u32, height: h as u32, data };
        let rotation = Mat3::from_axis_angle(Vec3::new(0.3, 1.0, -0.4).normalize(), 0.9);
        let map = EnvironmentMap::new(&image, 2.0, rotation).expect("a valid map");
        let (s, t, n) = map.frame();
        let chart = SphereChart::with_frame(s, t, n, Radial::Theta { max: PI });
        let mut st = setup(name, (64, 128));
        st.rule = Rule::Midpoint(2);
        let r = chi2_2d(name, &chart, st,
            |s| map.sample(s.next_2d()).map(|(w, pdf)| Drawn::with_pdf(w, pdf)),
            |w| map.pdf(w));
        finish(r, Mass::One)
    }

    /// `LightSampler` by power against its pmf.
    fn select_light_power() {
        selection_case("select_light(Power)", LightSelect::Power)
    }

    /// `LightSampler` uniform against its pmf.
    fn select_light_uniform() {
        selection_case("select_light(Uniform)", LightSelect::Uniform)
    }
}

/// `square_to_uniform_cone(cos_theta_max)` against its pdf, on the sphere chart whose knot
/// is the cone's rim (samples outside the cone would land in cells expected to be empty).
fn uniform_cone_case(name: &str, c: f32) -> Chi2 {
    let chart = SphereChart::around(Vec3::Z, Radial::Knot { c: c as f64 });
    let r = chi2_2d(
        name,
        &chart,
        setup(name, (32, 64)),
        |s| Some(Drawn::point(square_to_uniform_cone(s.next_2d(), c))),
        |w| square_to_uniform_cone_pdf(w, c),
    );
    finish(r, Mass::One)
}

// ---------------------------------------------------------------------------------------
// Tests of the suite (the machinery's own tests are in `pt_testkit::chi2`).
// ---------------------------------------------------------------------------------------

/// The Šidák family size in the documentation is the number of chi-square tests defined.
#[test]
fn documented_m_matches_the_suite() {
    assert_eq!(
        SUITE_SIZE, M,
        "update M (and the module docs) to the suite size"
    );
    let alpha = alpha_i();
    assert!((alpha - 3.59e-4).abs() < 1e-6, "alpha_i = {alpha}");
}

/// The GGX distributions are normalised: `integral D(wm) cos(theta_m) = 1` and
/// `integral D_wo(wm) = 1` over the hemisphere for several roughnesses and views, to
/// [`INTEGRAL_TOL`]. (`Bsdf::pdf` itself integrates to less than 1: its chi-square tests
/// check its mass against the fraction of samples `Bsdf::sample` returns.)
#[test]
fn ggx_distributions_integrate_to_one() {
    let chart = SphereChart::around(Vec3::Z, Radial::SqrtTheta { max: 0.5 * PI });
    for alpha in [0.05f32, 0.1, 0.3, 0.7, 1.0] {
        let ggx = Ggx { alpha };
        let projected = integrate(&chart, (32, 64), |wm| ggx.d(wm) * wm.z);
        assert!(
            (projected - 1.0).abs() < INTEGRAL_TOL,
            "alpha {alpha}: integral of D cos = {projected}"
        );
        for theta_o in [0.0f32, 45.0, 80.0, 89.0] {
            let t = theta_o.to_radians();
            let wo = Vec3::new(t.sin(), 0.0, t.cos());
            let visible = integrate(&chart, (32, 64), |wm| ggx.visible_pdf(wo, wm));
            assert!(
                (visible - 1.0).abs() < INTEGRAL_TOL,
                "alpha {alpha}, theta_o {theta_o}: integral of D_wo = {visible}"
            );
        }
    }
}

/// A one-sided Lambertian BSDF seen from behind samples nothing and has zero density.
#[test]
fn diffuse_one_sided_is_black_from_behind() {
    let bsdf = Material::diffuse(Rgb::splat(0.5)).bsdf(tilted_normal(), Vec2::ZERO);
    let wo = local_direction(&bsdf, 120.0, 0.3);
    let mut s = Sampler::new(seed_of("diffuse back"), 0, 0);
    for _ in 0..1000 {
        let u_lobe = s.next_1d();
        assert!(bsdf.sample(wo, u_lobe, s.next_2d()).is_none());
        let wi = square_to_uniform_sphere(s.next_2d());
        assert_eq!(bsdf.pdf(wo, wi), 0.0);
    }
}

// ---------------------------------------------------------------------------------------
// Negative controls: the tests must reject wrong densities.
// ---------------------------------------------------------------------------------------

/// Cosine-weighted samples tested against the uniform hemisphere density: rejected with a
/// vanishing p-value.
#[test]
fn negative_control_cosine_samples_are_not_uniform() {
    let name = "control: cosine vs uniform";
    let chart = SphereChart::around(Vec3::Z, Radial::Cos { lo: 0.0 });
    let r = chi2_2d(
        name,
        &chart,
        Setup::new((32, 64), 100_000, seed_of(name)),
        |s| Some(Drawn::point(square_to_cosine_hemisphere(s.next_2d()))),
        square_to_uniform_hemisphere_pdf,
    );
    r.print();
    assert!(r.chi2.p_value < 1e-12, "p = {}", r.chi2.p_value);
}

/// GGX samples of roughness 0.3 tested against the density of roughness 0.33: a 10% error
/// in roughness is rejected.
#[test]
fn negative_control_ggx_roughness_off_by_ten_percent() {
    let name = "control: ggx alpha 0.3 vs 0.33";
    let ns = tilted_normal();
    let sampled = Material::aluminium(0.3).bsdf(ns, Vec2::ZERO);
    let claimed = Material::aluminium(0.33).bsdf(ns, Vec2::ZERO);
    let wo = local_direction(&sampled, 45.0, 0.7);
    let chart = SphereChart::around(ns, Radial::Theta { max: 0.5 * PI });
    let r = chi2_2d(
        name,
        &chart,
        Setup::new(GGX_RES, N, seed_of(name)),
        |s| {
            let u_lobe = s.next_1d();
            sampled
                .sample(wo, u_lobe, s.next_2d())
                .map(|b| Drawn::point(b.wi))
        },
        |wi| claimed.pdf(wo, wi),
    );
    r.print();
    assert!(r.chi2.p_value < 1e-12, "p = {}", r.chi2.p_value);
}

/// Area samples of a rectangle light whose solid-angle density forgets the light's cosine
/// (`p_A d^2` instead of `p_A d^2 / cos(theta_l)`): rejected.
#[test]
fn negative_control_missing_cosine_in_solid_angle() {
    let name = "control: area -> solid angle without cosine";
    let (scene, light, prim) = one_light_scene(rect_light(), false);
    let p = rect_light_viewpoint();
    let area = rect_light().area();
    let r = chi2_2d(
        name,
        &rect_window(p),
        Setup::new((32, 64), N, seed_of(name)),
        |s| {
            scene
                .sample_light(light, p, s.next_2d(), LightSampling::Area)
                .map(|ls| Drawn::point(ls.wi))
        },
        |w| {
            scene
                .intersect_prim(&Ray::new(p, w), prim)
                .map_or(0.0, |hit| (hit.p - p).length_squared() / area)
        },
    );
    r.print();
    assert!(r.chi2.p_value < 1e-12, "p = {}", r.chi2.p_value);
}
