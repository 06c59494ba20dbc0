//! Property tests of the BVH: on random scenes, [`Scene::intersect`] and [`Scene::occluded`]
//! answer exactly what a brute-force loop over [`Scene::intersect_prim`] answers.
//!
//! Scenes mix triangles, parallelograms and spheres (1 to 200 primitives, some of the planar
//! ones axis-aligned so that leaf boxes are flat, as in the Cornell box), drawn and built with
//! `SceneBuilder` by `pt_testkit::random`, so the test also covers the builder's reordering of
//! primitives into BVH leaf order. Half of the rays aim at a point sampled on a primitive, so most of them hit.

use glam::{Vec2, Vec3};
use proptest::prelude::*;
use proptest::sample::Index;
use proptest::test_runner::RngSeed;
use pt_core::shape::Shape;
use pt_core::{Hit, Ray, Scene};
use pt_testkit::random::{ShapeSizes, scene_of, shape, uniform, unit2, v3};

/// Half the side of the cube the scenes live in.
const EXTENT: f32 = 10.0;

/// The shapes of the scenes: corners and centres in the cube, edges up to ~5 long.
const SIZES: ShapeSizes = ShapeSizes {
    extent: EXTENT,
    edge: 3.0,
    min_axis_edge: 0.1,
    min_radius: 0.05,
    max_radius: 2.0,
};

/// How a test ray is made.
#[derive(Clone, Debug)]
enum RaySpec {
    /// From `origin` in direction `dir` (normalised; skipped if too short).
    Free { origin: Vec3, dir: Vec3 },
    /// From `origin` towards the area sample `u` of primitive `prim` (unnormalised direction
    /// of length up to ~35, so `t` is not a distance).
    Aimed { origin: Vec3, prim: Index, u: Vec2 },
}

fn ray_spec() -> impl Strategy<Value = RaySpec> {
    prop_oneof![
        (v3(2.0 * EXTENT), v3(1.0)).prop_map(|(origin, dir)| RaySpec::Free { origin, dir }),
        (v3(2.0 * EXTENT), any::<Index>(), unit2()).prop_map(|(origin, prim, u)| RaySpec::Aimed {
            origin,
            prim,
            u
        }),
    ]
}

fn make_ray(scene: &Scene, spec: &RaySpec) -> Option<Ray> {
    match spec {
        RaySpec::Free { origin, dir } => {
            (dir.length() > 1e-3).then(|| Ray::new(*origin, dir.normalize()))
        }
        RaySpec::Aimed { origin, prim, u } => {
            let k = prim.index(scene.prims.len());
            let target = scene.prims[k].shape.sample_area(*u).value.p;
            let d = target - *origin;
            (d.length() > 1e-3).then(|| Ray::new(*origin, d))
        }
    }
}

/// The closest hit by testing every primitive; ties go to the lowest index.
fn brute_force(scene: &Scene, ray: &Ray) -> Option<Hit> {
    let mut best: Option<Hit> = None;
    for k in 0..scene.prims.len() {
        if let Some(h) = scene.intersect_prim(ray, k)
            && best.is_none_or(|b| h.t < b.t)
        {
            best = Some(h);
        }
    }
    best
}

fn close(a: f32, b: f32) -> bool {
    (a - b).abs() <= 1e-6 * a.abs().max(b.abs())
}

/// Checks the closest-hit law for one ray.
fn check_closest(scene: &Scene, ray: &Ray) -> Result<(), TestCaseError> {
    let bvh = scene.intersect(ray);
    let reference = brute_force(scene, ray);
    match (bvh, reference) {
        (None, None) => {}
        (Some(h), Some(r)) => {
            prop_assert!(
                close(h.t, r.t),
                "BVH t {} (prim {}) vs brute force t {} (prim {}) for {ray:?}",
                h.t,
                h.prim,
                r.t,
                r.prim
            );
            // Two primitives hit at bit-identical t are equally closest: either may be reported,
            // but then the reported one must really be hit at that t.
            let tie = h.prim != r.prim
                && scene
                    .intersect_prim(ray, h.prim as usize)
                    .is_some_and(|o| o.t == r.t);
            prop_assert!(
                h.prim == r.prim || tie,
                "BVH hit prim {} at t {}, brute force prim {} at t {} for {ray:?}",
                h.prim,
                h.t,
                r.prim,
                r.t
            );
        }
        (h, r) => prop_assert!(
            false,
            "BVH {:?} vs brute force {:?} for {ray:?}",
            h.map(|h| (h.prim, h.t)),
            r.map(|h| (h.prim, h.t))
        ),
    }
    Ok(())
}

/// Checks the any-hit law for one ray with finite `t_max`.
fn check_occluded(scene: &Scene, ray: &Ray) -> Result<(), TestCaseError> {
    prop_assert!(ray.t_max.is_finite());
    let expected = brute_force(scene, ray).is_some_and(|h| h.t < ray.t_max);
    prop_assert_eq!(scene.occluded(ray), expected, "for {:?}", ray);
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 512,
        rng_seed: RngSeed::Fixed(0x6276_6821),
        ..ProptestConfig::default()
    })]

    /// The BVH's closest hit is the brute-force closest hit (same primitive, same `t` within
    /// relative 1e-6), or both miss; this holds for unbounded rays and for rays cut short at
    /// a random `t_max`.
    #[test]
    fn closest_hit_matches_brute_force(
        shapes in prop::collection::vec(shape(SIZES), 1..200),
        rays in prop::collection::vec((ray_spec(), uniform(0.0, 1.5)), 32),
    ) {
        let scene = scene_of("bvh-test", &shapes);
        prop_assert_eq!(scene.prims.len(), shapes.len());
        for (spec, frac) in &rays {
            let Some(ray) = make_ray(&scene, spec) else { continue };
            check_closest(&scene, &ray)?;
            let short = Ray { t_max: frac * 2.0 * EXTENT / ray.d.length().max(1.0), ..ray };
            if short.t_max > 0.0 {
                check_closest(&scene, &short)?;
            }
        }
    }

    /// `occluded` reports a blocker exactly when brute force finds a hit with `t < t_max`,
    /// for finite `t_max` drawn at random and placed just before and just after the closest
    /// hit (where the slab test's entry distance and the shape's `t` are compared).
    #[test]
    fn any_hit_matches_brute_force(
        shapes in prop::collection::vec(shape(SIZES), 1..200),
        rays in prop::collection::vec((ray_spec(), uniform(0.0, 1.5)), 32),
    ) {
        let scene = scene_of("bvh-test", &shapes);
        for (spec, frac) in &rays {
            let Some(ray) = make_ray(&scene, spec) else { continue };
            let t_maxes = [
                frac * 4.0 * EXTENT / ray.d.length().max(1.0),
                ray.d.length().recip() * 1e30,
            ];
            let near = brute_force(&scene, &ray).map(|h| h.t);
            let around_hit = near.into_iter().flat_map(|t| {
                [t * (1.0 - 1e-4), t.next_down(), t, t.next_up(), t * (1.0 + 1e-4), t * frac]
            });
            for t_max in t_maxes.into_iter().chain(around_hit) {
                if t_max > 0.0 && t_max.is_finite() {
                    check_occluded(&scene, &Ray { t_max, ..ray })?;
                }
            }
        }
    }
}

/// The Cornell box's rays from its camera (axis-aligned walls and light, rotated boxes):
/// a fixed grid of closest-hit and any-hit queries agrees with brute force.
#[test]
fn cornell_camera_grid_matches_brute_force() {
    let scene = pt_core::builtin::cornell();
    let camera = pt_core::camera::Camera::new(&scene.camera, 64, 64);
    for y in 0..64 {
        for x in 0..64 {
            let ray = camera.ray(Vec2::new(x as f32 + 0.5, y as f32 + 0.5), Vec2::ZERO);
            check_closest(&scene, &ray).unwrap();
            let Some(hit) = brute_force(&scene, &ray) else {
                continue;
            };
            let t = hit.t;
            for t_max in [t * 0.999, t, t.next_up(), t * 1.001] {
                check_occluded(&scene, &Ray { t_max, ..ray }).unwrap();
            }
        }
    }
}

/// A ray parallel to a box face whose origin lies exactly in that face's plane (`d.x == ±0`,
/// `o.x == min.x`) still enters the box: the slab test must not turn `0 * inf = NaN` into a
/// miss. The triangle's edge lies on the ray's plane, and the ray hits that edge.
#[test]
fn rays_in_a_box_face_plane_hit() {
    let tri = Shape::Triangle {
        p0: Vec3::new(0.0, -1.0, -5.0),
        e1: Vec3::new(1.0, 0.0, 0.0),
        e2: Vec3::new(0.0, 2.0, 0.0),
    };
    let far = Shape::Sphere {
        center: Vec3::new(3.0, 3.0, -20.0),
        radius: 1.0,
    };
    for shapes in [vec![tri], vec![tri, far]] {
        let scene = scene_of("bvh-test", &shapes);
        for dx in [0.0f32, -0.0] {
            let ray = Ray::new(Vec3::new(0.0, 0.0, 0.0), Vec3::new(dx, 0.0, -1.0));
            let reference = brute_force(&scene, &ray).expect("the ray meets the triangle's edge");
            assert!((reference.t - 5.0).abs() < 1e-6);
            check_closest(&scene, &ray).unwrap();
            check_occluded(&scene, &Ray { t_max: 10.0, ..ray }).unwrap();
        }
    }
}
