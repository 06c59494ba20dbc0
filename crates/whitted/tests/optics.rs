//! The laws of reflection, refraction and Fresnel that Whitted's tracer relies on
//! (`pt_core::optics`), as properties over random directions and indices, and the samples
//! of glass's BSDF, which refracts.

use proptest::prelude::*;
use pt_testkit::bsdf::{check_sample, situation};
use pt_testkit::random::uniform;
use whitted::pt_core::glam::Vec3;
use whitted::pt_core::material::Material;
use whitted::pt_core::optics::{fresnel_dielectric, reflect, refract};

fn unit() -> impl Strategy<Value = Vec3> {
    (-1.0f32..1.0, -1.0f32..1.0, -1.0f32..1.0)
        .prop_filter("not too short", |(x, y, z)| {
            Vec3::new(*x, *y, *z).length() > 1e-2
        })
        .prop_map(|(x, y, z)| Vec3::new(x, y, z).normalize())
}

/// A unit direction `w` and a unit normal `n` on the same side (`w . n > 0`).
fn w_and_n() -> impl Strategy<Value = (Vec3, Vec3)> {
    (unit(), unit())
        .prop_filter("same side", |(w, n)| w.dot(*n) > 1e-3)
        .prop_map(|(w, n)| (w, n))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, ..ProptestConfig::default() })]

    /// Reflection keeps the angle to the normal, stays in the plane of incidence and is unit.
    #[test]
    fn reflection_laws((wo, n) in w_and_n()) {
        let wr = reflect(wo, n);
        prop_assert!((wr.length() - 1.0).abs() < 1e-5);
        prop_assert!((wr.dot(n) - wo.dot(n)).abs() < 1e-5);
        // In the plane spanned by wo and n: perpendicular to their normal.
        let plane = wo.cross(n);
        if plane.length() > 1e-3 {
            prop_assert!(wr.dot(plane.normalize()).abs() < 1e-5);
        }
    }

    /// Snell's law holds to 1e-5; a direction is returned exactly when sin(theta_t) <= 1;
    /// refracting back returns the original direction.
    #[test]
    fn refraction_laws((wi, n) in w_and_n(), eta in 0.3f32..3.0) {
        let cos_i = wi.dot(n);
        let sin_i = (1.0 - cos_i * cos_i).max(0.0).sqrt();
        let sin_t = sin_i / eta;
        match refract(wi, n, eta) {
            Some(wt) => {
                prop_assert!(sin_t <= 1.0 + 1e-5, "refracted although sin_t = {sin_t}");
                prop_assert!((wt.length() - 1.0).abs() < 1e-4);
                prop_assert!(wt.dot(n) < 0.0, "transmitted ray must cross the surface");
                let cos_t = -wt.dot(n);
                let sin_t_actual = (1.0 - cos_t * cos_t).max(0.0).sqrt();
                prop_assert!((sin_i - eta * sin_t_actual).abs() < 1e-5 * eta.max(1.0) * 4.0,
                    "Snell: {sin_i} vs {}", eta * sin_t_actual);
                // Coplanar with wi and n.
                let plane = wi.cross(n);
                if plane.length() > 1e-3 {
                    prop_assert!(wt.dot(plane.normalize()).abs() < 1e-4);
                }
                // Back through the boundary from the other side. A grazing wi puts wt at the
                // critical angle, where f32 rounding can tip the reverse into total internal
                // reflection: check where cos_i > 1e-2.
                if cos_i > 1e-2 {
                    let back = refract(wt, -n, 1.0 / eta);
                    prop_assert!(back.is_some_and(|b| (b - wi).length() < 1e-3), "{back:?} vs {wi}");
                }
            }
            None => prop_assert!(sin_t > 1.0 - 1e-5, "no direction although sin_t = {sin_t}"),
        }
    }

    /// Fresnel reflectance lies in [0, 1]; R + T = 1 with the transmittance T computed
    /// independently from the transmission amplitudes (`T_s = eta cos_t / cos_i t_s^2`,
    /// `t_s = 2 cos_i / (cos_i + eta cos_t)`, `t_p = 2 cos_i / (eta cos_i + cos_t)`); and R is
    /// the same seen from either side of the boundary.
    #[test]
    fn fresnel_bounds_and_reciprocity(cos_i in 1e-3f32..1.0, eta in 0.3f32..3.0) {
        let r = fresnel_dielectric(cos_i, eta);
        prop_assert!((0.0..=1.0).contains(&r));
        let (c, e) = (cos_i as f64, eta as f64);
        let sin2_t64 = (1.0 - c * c) / (e * e);
        if sin2_t64 < 1.0 {
            let ct = (1.0 - sin2_t64).sqrt();
            let ts = 2.0 * c / (c + e * ct);
            let tp = 2.0 * c / (e * c + ct);
            let t = e * ct / c * 0.5 * (ts * ts + tp * tp);
            prop_assert!((r as f64 + t - 1.0).abs() < 1e-4, "R {r} + T {t} != 1");
        }
        // From the other side, at the refracted angle, the reflectance is the same. Near
        // grazing incidence the far side sits at its critical angle, where dR/dcos_t is
        // unbounded and f32 rounding dominates: check where cos_i > 0.05, to 1e-3.
        let sin2_t = (1.0 - cos_i * cos_i) / (eta * eta);
        if sin2_t < 1.0 && cos_i > 0.05 {
            let cos_t = (1.0 - sin2_t).sqrt();
            let r_back = fresnel_dielectric(cos_t, 1.0 / eta);
            prop_assert!((r - r_back).abs() < 1e-3, "{r} vs {r_back}");
        }
    }
}

/// At normal incidence `R = ((eta1 - eta2) / (eta1 + eta2))^2`; at grazing incidence R -> 1;
/// a negative cosine swaps the media.
#[test]
fn fresnel_special_angles() {
    for eta in [1.33f32, 1.5, 2.4, 0.5] {
        let r0 = ((1.0 - eta) / (1.0 + eta)).powi(2);
        assert!(
            (fresnel_dielectric(1.0, eta) - r0).abs() < 1e-6,
            "eta {eta}"
        );
        assert!(fresnel_dielectric(1e-4, eta) > 0.99, "eta {eta}");
        assert_eq!(
            fresnel_dielectric(-0.8, eta),
            fresnel_dielectric(0.8, 1.0 / eta)
        );
    }
    // Total internal reflection from glass to air beyond the critical angle (41.8 degrees).
    let cos_beyond = 50f32.to_radians().cos();
    assert_eq!(fresnel_dielectric(cos_beyond, 1.0 / 1.5), 1.0);
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

    /// Glass's BSDF samples (reflection with probability F, else refraction by `refract`) are
    /// well formed, for indices from 1.05 to 2.5 and directions on either side
    /// (`pt_testkit::bsdf`; stage 1's tests check the other materials).
    #[test]
    fn glass_samples_are_well_formed(s in situation(), eta in uniform(1.05, 2.5)) {
        check_sample(&Material::Dielectric { eta }, &s).map_err(TestCaseError::fail)?;
    }
}
