//! BSDF stress tests: every [`Material`] variant at extreme parameters and directions.
//!
//! Roughness runs from 1e-4 to 1 (log-uniform, and both ends exactly), dielectric indices
//! from 1.0001 to 4 and their inverses (glass seen from inside), conductors over a wide range
//! of complex indices. Directions are generic (uniform on the sphere), at the horizon
//! (`cos = ±10^-e`, `e` in `[7, 45]`, down to subnormals, and `±0`) or near it
//! (`e` in `[1, 7]`), on both sides of the surface. Half of the shading normals are coordinate
//! axes, whose frames are exact, so that the tiny cosines reach the BSDF unrounded; the others
//! are random, so that the frame's rounding is exercised too.
//!
//! The laws, for every material and pair of directions:
//! - `eval` and `pdf` are finite and non-negative; both are zero for delta materials;
//! - a sample is never returned with a pdf that is zero or not finite, or a weight that is not
//!   finite or negative, and its direction is a finite unit vector;
//! - non-delta samples are consistent with `eval` and `pdf`: the returned pdf equals
//!   `pdf(wo, wi)` and the weight equals `f |cos| / pdf` (within [`REL_TOL`]);
//! - delta samples (mirror, glass) have a finite weight, a discrete probability in `(0, 1]`,
//!   follow the law of reflection or Snell's law, and `Bsdf::pdf` of their direction is 0.

use glam::{Vec2, Vec3};
use proptest::prelude::*;
use proptest::test_runner::RngSeed;
use pt_core::Rgb;
use pt_core::material::{Bsdf, BsdfSample, Material, Texture};
use pt_core::sampling::{square_to_cosine_hemisphere, square_to_uniform_sphere};

/// Relative tolerance for the weight against `f |cos| / pdf` and the sample's pdf against
/// `pdf(wo, wi)`.
///
/// The sample computes the same quantities as the test but not always by the same operations
/// (the diffuse weight is the albedo itself, not `(albedo / pi) |cos| / (|cos| / pi)`): they
/// differ by a handful of f32 roundings of at most `2^-24 = 6e-8` each. 1e-5 allows for over a
/// hundred of them, while a real inconsistency (a missing cosine, Jacobian or Fresnel factor,
/// the pdf of another lobe) is off by a factor that differs from 1 by far more than that,
/// above all at the horizon, where the cosines are below 1e-7.
const REL_TOL: f32 = 1e-5;

/// A uniform float in `[lo, hi)` on a grid of `2^24` steps (proptest's own float ranges can
/// trip a debug assertion in its sampler, so floats are made from integers).
fn uniform(lo: f32, hi: f32) -> impl Strategy<Value = f32> {
    (0u32..1 << 24).prop_map(move |i| lo + (hi - lo) * (i as f32 / 16_777_216.0))
}

/// `10^x` for `x` uniform in `[lo, hi]` (exponents, so log-uniform).
fn log_uniform(lo: f32, hi: f32) -> impl Strategy<Value = f32> {
    uniform(lo, hi).prop_map(|e| 10f32.powf(e))
}

/// A random number for a sampling routine: uniform, or exactly 0, or the largest f32 below 1.
fn unit_random() -> impl Strategy<Value = f32> {
    prop_oneof![
        8 => uniform(0.0, 1.0),
        1 => Just(0.0f32),
        1 => Just(1.0f32.next_down()),
    ]
}

fn rgb(lo: f32, hi: f32) -> impl Strategy<Value = Rgb> {
    (uniform(lo, hi), uniform(lo, hi), uniform(lo, hi)).prop_map(|(r, g, b)| Rgb::new(r, g, b))
}

/// GGX roughness in `[1e-4, 1]`: log-uniform, and both ends exactly.
fn roughness() -> impl Strategy<Value = f32> {
    prop_oneof![6 => log_uniform(-4.0, 0.0), 1 => Just(1e-4f32), 1 => Just(1.0f32)]
}

/// A dielectric's relative index in `[1.0001, 4]` or its inverse (`1 + 10^x`, so values next
/// to 1 are as likely as large ones).
fn dielectric_eta() -> impl Strategy<Value = f32> {
    (
        prop_oneof![6 => log_uniform(-4.0, 3f32.log10()), 1 => Just(1e-4f32), 1 => Just(3.0f32)],
        any::<bool>(),
    )
        .prop_map(|(x, inverse)| {
            let eta = 1.0 + x;
            if inverse { 1.0 / eta } else { eta }
        })
}

/// Every material variant, with extreme parameters.
fn material() -> impl Strategy<Value = Material> {
    prop_oneof![
        (rgb(0.0, 1.0), any::<bool>()).prop_map(|(albedo, two_sided)| Material::Diffuse {
            albedo: Texture::Constant(albedo),
            two_sided
        }),
        rgb(0.0, 1.0).prop_map(|reflectance| Material::Mirror { reflectance }),
        dielectric_eta().prop_map(|eta| Material::Dielectric { eta }),
        (rgb(0.05, 4.0), rgb(0.0, 10.0), roughness())
            .prop_map(|(eta, k, alpha)| Material::Conductor { eta, k, alpha }),
        roughness().prop_map(Material::aluminium),
        // A perfect reflector (as in the white furnace) and a conductor with the index of
        // vacuum (no reflection except at grazing angles, where Fresnel goes to 1).
        (
            prop_oneof![Just((0.0f32, 1e4f32)), Just((1.0, 0.0))],
            roughness()
        )
            .prop_map(|((eta, k), alpha)| Material::Conductor {
                eta: Rgb::splat(eta),
                k: Rgb::splat(k),
                alpha
            }),
    ]
}

/// A shading normal: a coordinate axis (exact frame) or a random unit vector.
fn normal() -> impl Strategy<Value = Vec3> {
    prop_oneof![
        (0usize..3, any::<bool>()).prop_map(|(axis, neg)| {
            let mut n = Vec3::ZERO;
            n[axis] = if neg { -1.0 } else { 1.0 };
            n
        }),
        (uniform(0.0, 1.0), uniform(0.0, 1.0))
            .prop_map(|(a, b)| square_to_uniform_sphere(Vec2::new(a, b))),
    ]
}

/// How a direction is placed relative to the shading normal.
#[derive(Clone, Copy, Debug)]
enum DirSpec {
    /// Uniform on the sphere (either side).
    Generic(Vec2),
    /// `cos(theta) = sign 10^-exp` at azimuth `phi`: the horizon for `exp >= 7` (`1e-45` is the
    /// smallest subnormal), near it for `exp` in `[1, 7)`.
    Grazing { exp: f32, below: bool, phi: f32 },
    /// Exactly in the tangent plane (`cos = +0` or `-0`).
    Tangent { below: bool, phi: f32 },
}

fn dir_spec() -> impl Strategy<Value = DirSpec> {
    prop_oneof![
        3 => (uniform(0.0, 1.0), uniform(0.0, 1.0)).prop_map(|(a, b)| DirSpec::Generic(Vec2::new(a, b))),
        3 => (uniform(7.0, 45.0), any::<bool>(), uniform(0.0, std::f32::consts::TAU))
            .prop_map(|(exp, below, phi)| DirSpec::Grazing { exp, below, phi }),
        2 => (uniform(1.0, 7.0), any::<bool>(), uniform(0.0, std::f32::consts::TAU))
            .prop_map(|(exp, below, phi)| DirSpec::Grazing { exp, below, phi }),
        1 => (any::<bool>(), uniform(0.0, std::f32::consts::TAU))
            .prop_map(|(below, phi)| DirSpec::Tangent { below, phi }),
    ]
}

/// The world direction of `spec` around the unit normal `n`.
fn direction(spec: DirSpec, n: Vec3) -> Vec3 {
    let (s, t) = n.any_orthonormal_pair();
    let around = |cos: f32, phi: f32| {
        let sin = (1.0 - cos * cos).max(0.0).sqrt();
        (s * (sin * phi.cos()) + t * (sin * phi.sin()) + n * cos).normalize()
    };
    match spec {
        DirSpec::Generic(u) => square_to_uniform_sphere(u),
        DirSpec::Grazing { exp, below, phi } => {
            let c = 10f32.powf(-exp);
            around(if below { -c } else { c }, phi)
        }
        DirSpec::Tangent { below, phi } => around(if below { -0.0 } else { 0.0 }, phi),
    }
}

fn rgb_ok(c: Rgb) -> bool {
    c.is_finite() && c.0.cmpge(Vec3::ZERO).all()
}

/// `|a - b| <= tol max(|a|, |b|)` per channel (so zero only matches zero).
fn close_rgb(a: Rgb, b: Rgb, tol: f32) -> bool {
    (0..3).all(|i| (a.0[i] - b.0[i]).abs() <= tol * a.0[i].abs().max(b.0[i].abs()))
}

fn close(a: f32, b: f32, tol: f32) -> bool {
    (a - b).abs() <= tol * a.abs().max(b.abs())
}

/// `eval` and `pdf` of one pair of directions.
fn check_eval(m: &Material, bsdf: &Bsdf, wo: Vec3, wi: Vec3) -> Result<(), TestCaseError> {
    let f = bsdf.eval(wo, wi);
    let pdf = bsdf.pdf(wo, wi);
    prop_assert!(rgb_ok(f), "{m:?}: eval({wo:?}, {wi:?}) = {f:?}");
    prop_assert!(
        pdf.is_finite() && pdf >= 0.0,
        "{m:?}: pdf({wo:?}, {wi:?}) = {pdf}"
    );
    if m.is_delta() {
        prop_assert!(
            f.is_black() && pdf == 0.0,
            "{m:?}: delta eval {f:?}, pdf {pdf}"
        );
    }
    if let Material::Diffuse {
        albedo: Texture::Constant(albedo),
        two_sided,
    } = *m
    {
        // Lambert's law holds up to the horizon: albedo / pi whenever both directions are on
        // a reflecting side, however small their cosines.
        let (co, ci) = (bsdf.frame.to_local(wo).z, bsdf.frame.to_local(wi).z);
        let reflects = (co > 0.0 && ci > 0.0) || (two_sided && co < 0.0 && ci < 0.0);
        let expected = if reflects {
            albedo * std::f32::consts::FRAC_1_PI
        } else {
            Rgb::BLACK
        };
        prop_assert_eq!(f, expected, "{:?}: eval at cosines {:e}, {:e}", m, co, ci);
    }
    Ok(())
}

/// One sample from `wo`, if the BSDF returns one.
fn check_sample(m: &Material, bsdf: &Bsdf, wo: Vec3, s: &BsdfSample) -> Result<(), TestCaseError> {
    let n = bsdf.frame.n;
    prop_assert!(
        s.pdf.is_finite() && s.pdf > 0.0,
        "{m:?}: sample with pdf {} for wo {wo:?}: {s:?}",
        s.pdf
    );
    prop_assert!(
        rgb_ok(s.weight),
        "{m:?}: weight {:?} for wo {wo:?}: {s:?}",
        s.weight
    );
    prop_assert!(
        s.wi.is_finite() && (s.wi.length() - 1.0).abs() < 1e-5,
        "{m:?}: wi {:?} not unit",
        s.wi
    );
    prop_assert!(s.eta.is_finite() && s.eta > 0.0, "{m:?}: eta {}", s.eta);
    prop_assert_eq!(s.delta, m.is_delta(), "{:?}: delta flag", m);
    let (co, ci) = (wo.dot(n), s.wi.dot(n));
    if s.delta {
        prop_assert!(s.pdf <= 1.0, "{m:?}: lobe probability {}", s.pdf);
        prop_assert_eq!(bsdf.pdf(wo, s.wi), 0.0, "{:?}: pdf of a delta direction", m);
        prop_assert!(
            bsdf.eval(wo, s.wi).is_black(),
            "{m:?}: eval of a delta direction"
        );
        // Which lobe: the sample says so through the index crossed (1 for reflection; the
        // generated indices are never 1). The side of the surface cannot tell it: at the
        // horizon reflection and refraction differ by less than the rounding of the frame.
        if s.eta == 1.0 {
            let reflected = pt_core::optics::reflect(wo, n);
            prop_assert!(
                (s.wi - reflected).length() < 1e-5,
                "{m:?}: reflected {:?}, mirror direction {reflected:?}",
                s.wi
            );
        } else {
            // Refraction: Snell's law `sin_o = eta sin_i` with `eta` the relative index
            // crossed (`s.eta`, the index on wi's side over the one on wo's), and the opposite
            // tangential direction.
            prop_assert!(m.has_transmission(), "{m:?} transmitted");
            let sin = |c: f32| (1.0 - c * c).max(0.0).sqrt();
            prop_assert!(
                (s.eta * sin(ci) - sin(co)).abs() <= 1e-4 * s.eta.max(1.0),
                "{m:?}: Snell: eta {} sin_i {} vs sin_o {}",
                s.eta,
                sin(ci),
                sin(co)
            );
            let tangential = |w: Vec3, c: f32| w - c * n;
            prop_assert!(
                tangential(s.wi, ci).dot(tangential(wo, co)) <= 1e-5,
                "{m:?}: refracted to the same side of the normal's plane"
            );
        }
    } else {
        // Non-delta: consistent with eval and pdf.
        let pdf = bsdf.pdf(wo, s.wi);
        prop_assert!(
            close(s.pdf, pdf, REL_TOL),
            "{m:?}: sample pdf {} vs pdf(wo, wi) {pdf} for wo {wo:?}, wi {:?}",
            s.pdf,
            s.wi
        );
        let f = bsdf.eval(wo, s.wi);
        let cos = bsdf.frame.to_local(s.wi).z.abs();
        let expected = f * (cos / pdf);
        prop_assert!(
            close_rgb(s.weight, expected, REL_TOL),
            "{m:?}: weight {:?} vs f |cos| / pdf = {expected:?} (f {f:?}, cos {cos:e}, pdf {pdf:e}) \
             for wo {wo:?}, wi {:?}",
            s.weight,
            s.wi
        );
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 100000,
        rng_seed: RngSeed::Fixed(0x5bdf_0001),
        ..ProptestConfig::default()
    })]

    /// `eval` and `pdf` of a pair of directions (generic, at or near the horizon, on either
    /// side) are finite and non-negative, and zero for delta materials.
    #[test]
    fn eval_and_pdf_are_finite_and_non_negative(
        m in material(),
        n in normal(),
        wo in dir_spec(),
        wi in dir_spec(),
    ) {
        let bsdf = m.bsdf(n, Vec2::ZERO);
        let (wo, wi) = (direction(wo, n), direction(wi, n));
        check_eval(&m, &bsdf, wo, wi)?;
        check_eval(&m, &bsdf, wi, wo)?;
    }

    /// Samples for `wo` generic, at or near the horizon, on either side, with random numbers
    /// including 0 and the largest below 1: never a zero or non-finite pdf or a non-finite
    /// weight; non-delta samples agree with `eval` and `pdf`; delta samples reflect or refract
    /// exactly and have `pdf` 0.
    #[test]
    fn samples_are_finite_and_consistent_with_eval_and_pdf(
        m in material(),
        n in normal(),
        wo in dir_spec(),
        us in prop::collection::vec((unit_random(), unit_random(), unit_random()), 4),
    ) {
        let bsdf = m.bsdf(n, Vec2::ZERO);
        let wo = direction(wo, n);
        let co = bsdf.frame.to_local(wo).z;
        for (u_lobe, u1, u2) in us {
            let u = Vec2::new(u1, u2);
            let sample = bsdf.sample(wo, u_lobe, u);
            if let Some(s) = &sample {
                check_sample(&m, &bsdf, wo, s)?;
                check_eval(&m, &bsdf, wo, s.wi)?;
            }
            if let Material::Diffuse { two_sided, .. } = m {
                // A diffuse surface is never black on a reflecting side, however close to the
                // horizon `wo` is: a sample is returned unless the warp itself lands within
                // rounding of the horizon.
                let reflecting = co > 0.0 || (two_sided && co < 0.0);
                if reflecting && square_to_cosine_hemisphere(u).z > 1e-6 {
                    prop_assert!(sample.is_some(), "{:?}: no sample for wo {:?} (cos {:e})", m, wo, co);
                }
            }
        }
    }
}

/// A grid the random cases reach only rarely: every pair of cosines `10^-k`, `k = 0..=45`
/// (down to subnormals) and `0`, at azimuths 0, 90 and 180 degrees apart, for roughness from
/// 1e-4 to 1. Both directions at the horizon on opposite azimuths give a half vector along the
/// normal (largest `D`) with tiny cosines, where `D G2 / (4 cos_o cos_i)` divides by the
/// product of the cosines.
#[test]
fn conductor_is_finite_on_a_grid_of_horizon_cosines() {
    let cosines: Vec<f32> = std::iter::once(0.0)
        .chain((0..=45).map(|k| 10f32.powi(-k)))
        .collect();
    for alpha in [1e-4, 1e-3, 0.1, 1.0] {
        let m = Material::aluminium(alpha);
        let bsdf = m.bsdf(Vec3::Z, Vec2::ZERO);
        for &co in &cosines {
            for &ci in &cosines {
                for phi in [0.0f32, 0.5, 1.0] {
                    let at = |c: f32, phi: f32| {
                        let s = (1.0 - c * c).sqrt();
                        let phi = phi * std::f32::consts::PI;
                        Vec3::new(s * phi.cos(), s * phi.sin(), c)
                    };
                    let (wo, wi) = (at(co, 0.0), at(ci, phi));
                    let f = bsdf.eval(wo, wi);
                    let pdf = bsdf.pdf(wo, wi);
                    assert!(
                        rgb_ok(f),
                        "alpha {alpha}: eval at cos {co:e}, {ci:e}, phi {phi}: {f:?}"
                    );
                    assert!(
                        pdf.is_finite() && pdf >= 0.0,
                        "alpha {alpha}: pdf at cos {co:e}, {ci:e}, phi {phi}: {pdf}"
                    );
                }
            }
        }
    }
}
