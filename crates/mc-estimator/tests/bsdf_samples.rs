//! The BSDF samples of the materials stage 1 samples are well formed (`pt_testkit::bsdf`):
//! diffuse (one- and two-sided, through lecture 1's `square_to_cosine_hemisphere`), mirror
//! and rough metal. Glass samples by refraction, lecture 2's exercise: whitted's tests check
//! it. 512 random situations (fixed proptest seed, `.cargo/config.toml`), every material in
//! each.

use proptest::prelude::*;
use pt_core::Rgb;
use pt_core::material::{Material, Texture};
use pt_testkit::bsdf::{check_sample, situation};
use pt_testkit::random::uniform;

fn materials(alpha: f32) -> [Material; 4] {
    [
        Material::diffuse(Rgb::splat(0.7)),
        Material::Diffuse {
            albedo: Texture::Constant(Rgb::splat(0.9)),
            two_sided: true,
        },
        Material::Mirror {
            reflectance: Rgb::splat(0.9),
        },
        Material::aluminium(alpha),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

    #[test]
    fn samples_are_well_formed(s in situation(), alpha in uniform(1e-3, 1.0)) {
        for m in materials(alpha) {
            check_sample(&m, &s).map_err(TestCaseError::fail)?;
        }
    }
}
