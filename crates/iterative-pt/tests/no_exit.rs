//! Lecture 4, section 4: a path loop without a depth cap, in a closed room, ends only if
//! `beta` becomes zero. It does not: f32 arithmetic keeps it a few times the smallest
//! subnormal, 2^-149, forever.

use iterative_pt::pt_core::Rgb;
use iterative_pt::pt_core::glam::{Vec2, Vec3};
use iterative_pt::pt_core::material::Material;

/// What a path in `furnace-closed:albedo=0.9` multiplies `beta` by at every bounce: the
/// weight `fr |cos| / pdf` of a cosine-sampled diffuse BSDF, its albedo.
fn bounce_weight() -> Rgb {
    let bsdf = Material::diffuse(Rgb::splat(0.9)).bsdf(Vec3::Z, Vec2::ZERO);
    bsdf.sample(Vec3::Z, 0.5, Vec2::new(0.3, 0.6))
        .expect("a diffuse BSDF seen from above samples a direction")
        .weight
}

/// Under round-to-nearest, `beta = 0.9^k` leaves the normal range (below `f32::MIN_POSITIVE`,
/// 2^-126) after 829 bounces and then loses precision: as a subnormal it is `m 2^-149` with
/// a whole `m`, and `0.9 m` rounds back to `m` as soon as `0.1 m < 1/2`. So from bounce 964
/// on it stays `4 x 2^-149` (`0.9 x 4 = 3.6` rounds to 4), and a million bounces more do not
/// make it zero: `beta.is_black()` never ends such a path. At albedo 1, and between two
/// ideal mirrors, `beta` does not change at all.
#[test]
fn beta_sticks_at_four_times_the_smallest_subnormal() {
    let w = bounce_weight();
    assert_eq!(
        w,
        Rgb::splat(0.9),
        "the weight of a diffuse sample is the albedo"
    );
    let mut beta = Rgb::WHITE;
    let (mut subnormal_from, mut bounces) = (None, 0u32);
    while beta * w != beta {
        beta *= w;
        bounces += 1;
        if subnormal_from.is_none() && beta.max_component() < f32::MIN_POSITIVE {
            subnormal_from = Some(bounces);
        }
        assert!(bounces < 10_000, "beta keeps changing: {beta:?}");
    }
    assert_eq!(subnormal_from, Some(829));
    assert_eq!(bounces, 964);
    let smallest = f32::from_bits(1); // 2^-149
    assert_eq!(beta, Rgb::splat(4.0 * smallest));
    for _ in 0..1_000_000 {
        beta *= w;
    }
    assert!(
        !beta.is_black(),
        "beta became zero: the naive loop would end"
    );
    assert_eq!(beta, Rgb::splat(4.0 * smallest));

    let white = Material::diffuse(Rgb::WHITE).bsdf(Vec3::Z, Vec2::ZERO);
    let mirror = Material::Mirror {
        reflectance: Rgb::WHITE,
    }
    .bsdf(Vec3::Z, Vec2::ZERO);
    for bsdf in [white, mirror] {
        let s = bsdf
            .sample(Vec3::Z, 0.5, Vec2::new(0.3, 0.6))
            .expect("a sample");
        assert_eq!(Rgb::WHITE * s.weight, Rgb::WHITE, "{:?}", bsdf.lobe);
    }
}
