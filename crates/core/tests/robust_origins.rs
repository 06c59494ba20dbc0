//! Property tests of robust ray origins: rays spawned from a surface point never hit that
//! surface again, at any scene scale and distance from the world origin.
//!
//! Scenes of a few random triangles, parallelograms and spheres are scaled by 1e-3, 1e-1, 1,
//! 1e2 or 1e4 and translated by up to 100 times their scale, so coordinates range over
//! `[1e-3, 1e6]`. Points on the shapes come from rays shot at them from outside and from area
//! sampling; continuation rays leave them in random and in grazing directions on both sides
//! of the geometric normal, and shadow rays join two points on different shapes.
//!
//! Where the laws cannot hold in f32 arithmetic the inputs are restricted, and each
//! restriction says why. They all concern shadow rays: needle triangles ([`MIN_SIN_ANGLE`]),
//! arrival within 0.6 degrees of tangent ([`MIN_ARRIVAL_COS`]) and endpoints within their
//! error bounds of the other endpoint's surface ([`check_shadow`]). Continuation rays only
//! exclude degenerate triangles ([`MIN_SIN_ANGLE_CONTINUATION`]). Runs of these laws with
//! 150,000 cases on each of several seeds found no failure.

use glam::{DVec3, Vec2, Vec3};
use proptest::prelude::*;
use proptest::sample::{Index, select};
use proptest::test_runner::RngSeed;
use pt_core::light::LightPoint;
use pt_core::sampling::square_to_uniform_sphere;
use pt_core::shape::{Shape, ShapeHit};
use pt_core::{Hit, Ray, Scene};
use pt_testkit::random::{ShapeSizes, hit_at, place, scene_of, shape, uniform, unit2, v3};

/// Shapes of size ~1 near the origin (scaled and moved by [`place`]): corners and centres in
/// `[-1, 1)^3`, edges of length up to ~1.7.
const UNIT_SIZES: ShapeSizes = ShapeSizes {
    extent: 1.0,
    edge: 1.0,
    min_axis_edge: 0.05,
    min_radius: 0.05,
    max_radius: 1.0,
};

/// The largest extent of a shape, its "size".
fn size(s: &Shape) -> f32 {
    s.bounds().extent().max_element()
}

/// For shadow rays, planar shapes must have `sin` of the angle between their edges at least
/// this (0.6 degrees).
///
/// Moeller-Trumbore's `t` is ill-conditioned for needles: its error, measured along the
/// normal, is about `u |o - p0| / sin(angle)`, which for a shadow ray arriving at a needle
/// exceeds the ray's end margin (`4 error` off the surface plus `1e-4` of the ray). Such
/// needles (found by these tests at 0.04 degrees, and at 1.1 degrees with a near-grazing
/// arrival) need a better-conditioned triangle test, not a different offset.
const MIN_SIN_ANGLE: f32 = 0.01;

/// For continuation rays, planar shapes only need `sin` of their edge angle at least this
/// (0.006 degrees): the origin's side of its own plane is decided with an error of about
/// `u |o - p0| / sin(angle)`, `|o - p0| <~ size`, which the surface point's error bound
/// includes (the fix these tests prompted, see `shape::planar_point`).
const MIN_SIN_ANGLE_CONTINUATION: f32 = 1e-4;

/// Shadow rays must arrive at their target surface at a cosine of at least this (0.6 degrees
/// off tangent); they may leave their origin at any angle.
///
/// Near the far end the intersection routines' error grows with the ray's length, and for
/// rays arriving near tangent it is divided by the small cosine (triangles) or is the square
/// root of a cancelled discriminant (spheres): it then exceeds the ray's end margin, as these
/// tests found at cosines of 6e-5 (sphere) and 9e-3 (thin triangle).
const MIN_ARRIVAL_COS: f32 = 1e-2;

/// `sin` of the angle between a planar shape's edges (1 for spheres).
fn sin_angle(s: &Shape) -> f32 {
    match *s {
        Shape::Triangle { e1, e2, .. } | Shape::Parallelogram { e1, e2, .. } => {
            let (e1, e2) = (dv(e1), dv(e2));
            (e1.cross(e2).length() / (e1.length() * e2.length())) as f32
        }
        Shape::Sphere { .. } => 1.0,
    }
}

/// A random scene: scale, offset and 2 to 6 shapes, none of whose edge angles has a `sin`
/// below `min_sin_angle`.
#[derive(Clone, Debug)]
struct Setup {
    scale: f32,
    offset: Vec3,
    shapes: Vec<Shape>,
}

fn setup(min_sin_angle: f32) -> impl Strategy<Value = Setup> {
    (
        select(vec![1e-3f32, 1e-1, 1.0, 1e2, 1e4]),
        select(vec![0.0f32, 1.0, 10.0, 100.0]),
        v3(1.0),
        prop::collection::vec(shape(UNIT_SIZES), 2..7),
    )
        .prop_map(|(scale, reach, dir, shapes)| {
            let offset = dir * reach * scale;
            let shapes = shapes.iter().map(|s| place(s, scale, offset)).collect();
            Setup {
                scale,
                offset,
                shapes,
            }
        })
        .prop_filter("needle-like planar shape", move |s| {
            s.shapes.iter().all(|sh| sin_angle(sh) >= min_sin_angle)
        })
}

/// The scene of `setup`, checking that every shape lies within `3 scale` of `offset`.
fn build(setup: &Setup) -> Scene {
    let reach = Vec3::splat(3.0 * setup.scale * (1.0 + 1e-5));
    for s in &setup.shapes {
        let bounds = s.bounds();
        assert!(bounds.min.cmpge(setup.offset - reach).all());
        assert!(bounds.max.cmple(setup.offset + reach).all());
    }
    scene_of("robust-origins", &setup.shapes)
}

/// How a point on a shape is found.
#[derive(Clone, Debug)]
enum PointSpec {
    /// Shoot a ray at area sample `u` from `dir * dist` (in units of the shape's size) away.
    Shot { u: Vec2, dir: Vec2, dist: f32 },
    /// Take area sample `u`.
    Sampled { u: Vec2 },
}

fn point_spec() -> impl Strategy<Value = PointSpec> {
    prop_oneof![
        (unit2(), unit2(), uniform(0.3, 4.0)).prop_map(|(u, dir, dist)| PointSpec::Shot {
            u,
            dir,
            dist
        }),
        unit2().prop_map(|u| PointSpec::Sampled { u }),
    ]
}

/// A hit on primitive `k`, or `None` if the ray aimed at it missed (grazing).
fn find_hit(scene: &Scene, k: usize, spec: &PointSpec) -> Option<Hit> {
    let prim = &scene.prims[k];
    let shape = &prim.shape;
    match spec {
        PointSpec::Shot { u, dir, dist } => {
            let target = shape.sample_area(*u).value.p;
            let from = match *shape {
                // Outside the sphere, by at least 0.3 radii.
                Shape::Sphere { center, radius } => {
                    center + square_to_uniform_sphere(*dir) * radius * (1.3 + dist)
                }
                _ => target + square_to_uniform_sphere(*dir) * size(shape) * dist,
            };
            scene.intersect_prim(&Ray::new(from, (target - from).normalize()), k)
        }
        PointSpec::Sampled { u } => Some(hit_at(scene, k, &shape.sample_area(*u).value)),
    }
}

/// A continuation direction: uniform on the sphere, or grazing the surface at a small
/// signed elevation `sin(elevation) = ±10^-e`, `e` in `[1, 7]`.
#[derive(Clone, Debug)]
enum DirSpec {
    Uniform(Vec2),
    Grazing { azimuth: f32, exp: f32, below: bool },
}

fn dir_spec() -> impl Strategy<Value = DirSpec> {
    prop_oneof![
        2 => unit2().prop_map(DirSpec::Uniform),
        1 => (uniform(0.0, std::f32::consts::TAU), uniform(1.0, 7.0), any::<bool>())
            .prop_map(|(azimuth, exp, below)| DirSpec::Grazing { azimuth, exp, below }),
    ]
}

fn direction(spec: &DirSpec, n: Vec3) -> Vec3 {
    match *spec {
        DirSpec::Uniform(u) => square_to_uniform_sphere(u),
        DirSpec::Grazing {
            azimuth,
            exp,
            below,
        } => {
            let (s, t) = n.any_orthonormal_pair();
            let h = 10f32.powf(-exp);
            let tangent = s * azimuth.cos() + t * azimuth.sin();
            let w = tangent * (1.0 - h * h).sqrt() + n * if below { -h } else { h };
            w.normalize()
        }
    }
}

fn dv(v: Vec3) -> DVec3 {
    v.as_dvec3()
}

/// The larger root `t` of `|o + t d - c| = r`, in exact (f64) arithmetic on the f32 inputs.
fn far_root(o: Vec3, d: Vec3, center: Vec3, radius: f32) -> Option<f64> {
    let (f, d) = (dv(o) - dv(center), dv(d));
    let (a, b, c) = (
        d.length_squared(),
        f.dot(d),
        f.length_squared() - (radius as f64).powi(2),
    );
    let disc = b * b - a * c;
    (disc >= 0.0).then(|| (-b + disc.sqrt()) / a)
}

/// The law for a continuation ray `ray` leaving `hit` on its own primitive `shape`.
fn check_continuation(scene: &Scene, hit: &Hit, ray: &Ray) -> Result<(), TestCaseError> {
    let shape = scene.prims[hit.prim as usize].shape;
    let again = scene.intersect_prim(ray, hit.prim as usize);
    match shape {
        Shape::Sphere { center, radius } if ray.d.dot(hit.ng) < 0.0 => {
            // Into the sphere: only the far side may be hit, at least half the exact distance
            // from the spawned origin to the far side away (a self-hit is at ~0).
            if let Some(h) = again {
                let far = far_root(ray.o, ray.d, center, radius).unwrap_or(0.0);
                prop_assert!(
                    h.t as f64 >= 0.5 * far,
                    "inward ray re-hit its sphere at t = {} (far side at {far}); {hit:?} {ray:?}",
                    h.t
                );
            }
        }
        _ => prop_assert!(
            again.is_none(),
            "ray re-hit its own {} at t = {:e} (size {:e}); {hit:?} {ray:?}",
            if matches!(shape, Shape::Sphere { .. }) {
                "sphere"
            } else {
                "planar shape"
            },
            again.map_or(0.0, |h| h.t),
            size(&shape)
        ),
    }
    Ok(())
}

/// Whether the exact segment from `from` (a point on the sphere about `center`) to `to` passes
/// through the sphere's interior and so legitimately meets it a second time: true if the
/// other crossing lies within `[0, 1 + 1e-3]` of the segment.
fn segment_crosses_sphere(center: Vec3, from: Vec3, to: Vec3) -> bool {
    // `from` is the endpoint on the sphere; the other crossing of the line from `from`
    // towards `to` is at s = -2 f.d / |d|^2 (f = from - center), exactly if `from` is on it.
    let (f, d) = (dv(from) - dv(center), dv(to) - dv(from));
    let s = -2.0 * f.dot(d) / d.length_squared();
    (0.0..=1.0 + 1e-3).contains(&s)
}

/// Exact (f64) distance from `p` to the plane of a planar shape or to a sphere's surface.
fn distance_to_surface(shape: &Shape, p: Vec3) -> f64 {
    match *shape {
        Shape::Triangle { p0, e1, e2 } | Shape::Parallelogram { p0, e1, e2 } => {
            (dv(p) - dv(p0)).dot(dv(e1).cross(dv(e2)).normalize()).abs()
        }
        Shape::Sphere { center, radius } => ((dv(p) - dv(center)).length() - radius as f64).abs(),
    }
}

fn light_point(h: &Hit) -> LightPoint {
    LightPoint {
        p: h.p,
        n: h.ng,
        error: h.error,
    }
}

/// The law for the shadow ray from `hit` to `target`, a point on primitive `kb`.
///
/// It applies to endpoints that are resolvably off each other's surface, farther than
/// `8 (error_a + error_b)` from it. Closer than that (near the line where the two surfaces
/// meet) a point lies on both surfaces as far as its error bound can tell, and an offset of
/// `4 error` off its own surface may cross the other one: no offset rule can help there.
fn check_shadow(
    scene: &Scene,
    hit: &Hit,
    kb: usize,
    target: &LightPoint,
) -> Result<(), TestCaseError> {
    let ka = hit.prim as usize;
    let margin = 8.0 * (hit.error + target.error) as f64;
    if distance_to_surface(&scene.prims[ka].shape, target.p) <= margin
        || distance_to_surface(&scene.prims[kb].shape, hit.p) <= margin
    {
        return Ok(());
    }
    let arrival = (hit.p - target.p).normalize().dot(target.n).abs();
    if arrival < MIN_ARRIVAL_COS {
        return Ok(());
    }
    let ray = hit.spawn_ray_to(target);
    for (k, here, there) in [(ka, hit.p, target.p), (kb, target.p, hit.p)] {
        if let Shape::Sphere { center, .. } = scene.prims[k].shape
            && segment_crosses_sphere(center, here, there)
        {
            continue;
        }
        let blocked = scene.intersect_prim(&ray, k);
        prop_assert!(
            blocked.is_none(),
            "shadow ray blocked by endpoint prim {k} ({}) at t = {:e}; {ray:?}, \
             from {hit:?} to {target:?}",
            if k == ka { "source" } else { "target" },
            blocked.map_or(0.0, |h| h.t)
        );
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 16000,
        rng_seed: RngSeed::Fixed(0x0f_f5e7),
        ..ProptestConfig::default()
    })]

    /// Continuation rays `Hit::spawn_ray(w)` from points on a shape, for random and grazing
    /// `w` on both sides of the geometric normal, never hit that shape again; into a sphere
    /// they may only hit its far side.
    #[test]
    fn spawned_rays_do_not_self_intersect(
        setup in setup(MIN_SIN_ANGLE_CONTINUATION),
        points in prop::collection::vec((any::<Index>(), point_spec()), 4),
        dirs in prop::collection::vec(dir_spec(), 16),
    ) {
        let scene = build(&setup);
        for (k, spec) in &points {
            let k = k.index(scene.prims.len());
            let Some(hit) = find_hit(&scene, k, spec) else { continue };
            for d in &dirs {
                let w = direction(d, hit.ng);
                check_continuation(&scene, &hit, &hit.spawn_ray(w))?;
            }
        }
    }

    /// Shadow rays `Hit::spawn_ray_to` between points on two different shapes are not
    /// occluded by either endpoint's shape, unless the exact segment passes through the
    /// interior of an endpoint sphere (and so meets it a second time).
    #[test]
    fn shadow_rays_are_not_blocked_by_their_endpoints(
        setup in setup(MIN_SIN_ANGLE),
        pairs in prop::collection::vec((any::<Index>(), point_spec(), any::<Index>(), unit2()), 8),
    ) {
        let scene = build(&setup);
        let n = scene.prims.len();
        for (a, spec, b, u) in &pairs {
            let ka = a.index(n);
            // A different primitive for the light end.
            let kb = (ka + 1 + b.index(n - 1)) % n;
            let Some(hit) = find_hit(&scene, ka, spec) else { continue };
            let sp = scene.prims[kb].shape.sample_area(*u).value;
            let target = LightPoint { p: sp.p, n: sp.n, error: sp.error };
            check_shadow(&scene, &hit, kb, &target)?;
        }
    }

    /// Shadow rays between mutually visible points found by ray casting (a continuation ray
    /// from a point `a`, random or grazing, and its closest hit `b` on another shape), in both
    /// directions, so that they leave or arrive at grazing angles: not blocked by either
    /// endpoint's shape (with the same exception for endpoint spheres).
    #[test]
    fn shadow_rays_between_visible_points_are_not_blocked_by_their_endpoints(
        setup in setup(MIN_SIN_ANGLE),
        points in prop::collection::vec((any::<Index>(), point_spec(), dir_spec()), 8),
    ) {
        let scene = build(&setup);
        for (k, spec, d) in &points {
            let k = k.index(scene.prims.len());
            let Some(a) = find_hit(&scene, k, spec) else { continue };
            let Some(b) = scene.intersect(&a.spawn_ray(direction(d, a.ng))) else { continue };
            if b.prim == a.prim {
                continue;
            }
            check_shadow(&scene, &a, b.prim as usize, &light_point(&b))?;
            check_shadow(&scene, &b, a.prim as usize, &light_point(&a))?;
        }
    }
}

/// The case that prompted the conditioning term in the planar error bound: a point on a thin
/// triangle (edge angle 0.4 degrees) at scale 0.1 and a continuation ray leaving it just below
/// the surface (`cos = -9e-4`) re-hit the triangle at `t = 1.8e-4`.
#[test]
fn thin_triangle_grazing_continuation_does_not_self_intersect() {
    let tri = Shape::Triangle {
        p0: Vec3::new(-0.012524748, -0.081567325, -0.048604216),
        e1: Vec3::new(-0.07370329, 0.0787042, -0.037606385),
        e2: Vec3::new(-0.08589188, 0.09042505, -0.043338694),
    };
    let setup = Setup {
        scale: 0.1,
        offset: Vec3::ZERO,
        shapes: vec![tri],
    };
    let scene = build(&setup);
    let uv = Vec2::new(0.3336275, 0.3139127);
    let sp = tri.surface_point(&Ray::new(Vec3::ZERO, Vec3::Z), &ShapeHit { t: 1.0, uv });
    let hit = Hit {
        t: 0.0,
        p: sp.p,
        ng: sp.n,
        ns: sp.n,
        uv,
        error: sp.error,
        prim: 0,
        material: 0,
        light: pt_core::scene::NONE,
    };
    let w = Vec3::new(-0.34495878, -0.8905416, 0.29654527);
    assert!(w.dot(hit.ng) < 0.0 && w.dot(hit.ng) > -1e-3);
    check_continuation(&scene, &hit, &hit.spawn_ray(w)).unwrap();
}
