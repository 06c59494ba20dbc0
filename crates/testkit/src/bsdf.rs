//! Well-formed BSDF samples: the property every material's `Bsdf::sample` must have, checked
//! by the stage whose lecture first samples the material (stage 1 the diffuse, mirror and
//! metal lobes; stage 2 glass, whose sampling refracts with lecture 2's `refract`), so that
//! each stage's check needs no later lecture's exercise.

use proptest::prelude::*;
use pt_core::glam::{Vec2, Vec3};
use pt_core::material::Material;

/// One sampling situation: a shading normal, a direction `wo` (both unit length) and the
/// three random numbers of a sample (`u_lobe`, then the direction's two).
#[derive(Clone, Copy, Debug)]
pub struct Situation {
    /// The shading normal.
    pub n: Vec3,
    /// The direction towards the viewer.
    pub wo: Vec3,
    /// The lobe choice's random number.
    pub u_lobe: f32,
    /// The direction's random numbers.
    pub u: Vec2,
}

/// A unit vector: a [`super::random::v3`]`(1)` of length at least `1e-3`, normalised.
fn unit() -> impl Strategy<Value = Vec3> {
    super::random::v3(1.0)
        .prop_filter("not too short to normalise", |v| v.length() > 1e-3)
        .prop_map(Vec3::normalize)
}

/// Random normals and directions on the whole sphere (either side of each other), random
/// numbers in `[0, 1)`.
pub fn situation() -> impl Strategy<Value = Situation> {
    (
        unit(),
        unit(),
        super::random::uniform(0.0, 1.0),
        super::random::unit2(),
    )
        .prop_map(|(n, wo, u_lobe, u)| Situation { n, wo, u_lobe, u })
}

/// Checks one sample of `material` in situation `s`: if the BSDF gives one, its weight and
/// density are finite, the density is not negative, the direction has unit length and
/// crosses the surface only if the material transmits, and for a lobe that is not a delta
/// the density `pdf` returns for the direction equals the one the sample carries (to 1e-3
/// relative). `Err` says what is wrong.
pub fn check_sample(material: &Material, s: &Situation) -> Result<(), String> {
    let bsdf = material.bsdf(s.n, Vec2::ZERO);
    let Some(x) = bsdf.sample(s.wo, s.u_lobe, s.u) else {
        return Ok(());
    };
    let what = format!("{material:?} at {s:?}: {x:?}");
    if !(x.weight.is_finite() && x.pdf.is_finite() && x.pdf >= 0.0) {
        return Err(format!("{what}: weight or pdf not finite, or pdf negative"));
    }
    if (x.wi.length() - 1.0).abs() >= 1e-4 {
        return Err(format!("{what}: wi is not a unit vector"));
    }
    let transmitted = s.wo.dot(s.n) * x.wi.dot(s.n) < 0.0;
    if transmitted && !material.has_transmission() {
        return Err(format!(
            "{what}: transmitted by a material that only reflects"
        ));
    }
    if !material.is_delta() {
        let pdf = bsdf.pdf(s.wo, x.wi);
        if !(pdf.is_finite() && pdf >= 0.0) || (pdf - x.pdf).abs() > 1e-3 * x.pdf.max(1.0) {
            return Err(format!("{what}: pdf() gives {pdf}"));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use pt_core::Rgb;

    proptest! {
        /// Situations are unit vectors and random numbers in range; a mirror, which needs no
        /// exercise, samples well.
        #[test]
        fn situations_are_in_range_and_a_mirror_passes(s in situation()) {
            prop_assert!((s.n.length() - 1.0).abs() < 1e-5 && (s.wo.length() - 1.0).abs() < 1e-5);
            prop_assert!((0.0..1.0).contains(&s.u_lobe) && (0.0..1.0).contains(&s.u.x));
            let mirror = Material::Mirror { reflectance: Rgb::splat(0.9) };
            prop_assert!(check_sample(&mirror, &s).is_ok());
        }
    }
}
