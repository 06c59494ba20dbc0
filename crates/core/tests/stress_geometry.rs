//! Geometric stress tests: shapes, rays and lights where floating point is at its weakest.
//!
//! The cases: rays grazing a surface (within 1e-6 of its tangent plane, down to exactly in
//! it), rays spawned from a surface with [`Hit::spawn_ray`], degenerate triangles and
//! parallelograms (zero area, collinear vertices), spheres of radius 1e-30 to 1e-6 and 0,
//! coincident surfaces, rays parallel to rectangles, a camera inside a sphere or a box, and
//! very bright tiny lights next to very dim large ones; scenes at scales from 1e-15 to 1e15.
//!
//! Everywhere: no panic and no non-finite value (ray parameters, points, normals, surface
//! coordinates, error bounds, pdfs, radiance). Where an intersection is defined it must be
//! right: hit points lie on their surface within their error bound, and the ray's own point
//! at the hit's `t` lies on it within the rounding that the intersection test's conditioning
//! allows; zero-area shapes and rays parallel to a rectangle's plane never hit; hits and
//! misses of tiny spheres agree with exact (f64) arithmetic.
//!
//! Three limits lie in code these tests do not fix (scene.rs, light.rs, mesh.rs); each
//! restriction of the inputs names its cause, and an ignored test reproduces it:
//! `sample_light_next_to_a_tiny_light_gives_a_unit_direction`,
//! `bright_large_light_does_not_make_the_builder_panic` and
//! `transform_shape_accepts_boxes_at_any_scale` (`cargo test -- --ignored` runs them).

use glam::{Affine3A, DVec3, Quat, Vec2, Vec3};
use proptest::prelude::*;
use proptest::sample::select;
use proptest::test_runner::RngSeed;
use pt_core::camera::{Camera, CameraDesc};
use pt_core::light::{LightSampling, LightSelect};
use pt_core::light_sampler::LightSampler;
use pt_core::material::Material;
use pt_core::mesh::{transform_shape, unit_cube_faces};
use pt_core::ray::gamma;
use pt_core::sampling::square_to_uniform_sphere;
use pt_core::scene::Emission;
use pt_core::shape::{self, Shape, ShapeHit, SurfacePoint};
use pt_core::{Hit, Ray, Rgb, Scene, SceneBuilder};
use pt_testkit::random::{hit_at, place, query_camera};

// ---------------------------------------------------------------------------------------------
// Generators (floats from integers: proptest's float ranges can trip a debug assertion).

/// A uniform float in `[lo, hi)` on a grid of `2^24` steps.
fn uniform(lo: f32, hi: f32) -> impl Strategy<Value = f32> {
    (0u32..1 << 24).prop_map(move |i| lo + (hi - lo) * (i as f32 / 16_777_216.0))
}

/// `10^x` for `x` uniform in `[lo, hi)`.
fn log_uniform(lo: f32, hi: f32) -> impl Strategy<Value = f32> {
    uniform(lo, hi).prop_map(|e| 10f32.powf(e))
}

fn v3(r: f32) -> impl Strategy<Value = Vec3> {
    (uniform(-r, r), uniform(-r, r), uniform(-r, r)).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

fn unit2() -> impl Strategy<Value = Vec2> {
    (uniform(0.0, 1.0), uniform(0.0, 1.0)).prop_map(|(x, y)| Vec2::new(x, y))
}

fn unit_dir() -> impl Strategy<Value = Vec3> {
    unit2().prop_map(square_to_uniform_sphere)
}

/// Two edges of length up to ~1.7: arbitrary, or along two coordinate axes.
fn edges() -> impl Strategy<Value = (Vec3, Vec3)> {
    prop_oneof![
        3 => (v3(1.0), v3(1.0)),
        1 => (0usize..3, 1usize..3, uniform(0.05, 1.0), uniform(0.05, 1.0), any::<bool>()).prop_map(
            |(a, da, la, lb, flip)| {
                let (mut e1, mut e2) = (Vec3::ZERO, Vec3::ZERO);
                e1[a] = la;
                e2[(a + da) % 3] = lb;
                if flip { (e2, e1) } else { (e1, e2) }
            }
        ),
    ]
}

/// `sin` of the angle between two edges (f64).
fn sin_angle(e1: Vec3, e2: Vec3) -> f64 {
    let (e1, e2) = (dv(e1), dv(e2));
    e1.cross(e2).length() / (e1.length() * e2.length())
}

/// A triangle or parallelogram of size ~1 near the origin, not a needle (`sin` of its edge
/// angle at least 1e-3: degenerate shapes have their own test).
fn unit_planar() -> impl Strategy<Value = Shape> {
    prop_oneof![
        (v3(1.0), edges()).prop_map(|(p0, (e1, e2))| Shape::Triangle { p0, e1, e2 }),
        (v3(1.0), edges()).prop_map(|(p0, (e1, e2))| Shape::Parallelogram { p0, e1, e2 }),
    ]
    .prop_filter("needle", |s| match *s {
        Shape::Triangle { e1, e2, .. } | Shape::Parallelogram { e1, e2, .. } => {
            sin_angle(e1, e2) >= 1e-3
        }
        Shape::Sphere { .. } => true,
    })
}

fn unit_shape() -> impl Strategy<Value = Shape> {
    prop_oneof![
        2 => unit_planar(),
        1 => (v3(1.0), uniform(0.05, 1.0)).prop_map(|(center, radius)| Shape::Sphere { center, radius }),
    ]
}

/// The size of a shape: its diameter, or its longest edge or diagonal.
fn size_of(s: &Shape) -> f32 {
    match *s {
        Shape::Triangle { e1, e2, .. } => e1.length().max(e2.length()).max((e2 - e1).length()),
        Shape::Parallelogram { e1, e2, .. } => (e1 + e2).length().max((e1 - e2).length()),
        Shape::Sphere { radius, .. } => 2.0 * radius,
    }
}

/// A scale `10^k`, `k` in `[lo, hi]`, and an offset of the shape from the world origin of 0,
/// 1 or 100 times the scale.
fn placement(lo: i32, hi: i32) -> impl Strategy<Value = (f32, Vec3)> {
    (lo..=hi, v3(1.0), select(vec![0.0f32, 1.0, 100.0])).prop_map(|(k, dir, reach)| {
        let scale = 10f32.powi(k);
        (scale, dir * reach * scale)
    })
}

/// A direction within `10^-exp` of the tangent plane of the unit normal `n` (signed towards
/// `n` or away from it; exactly in the plane for `exp = None`), at azimuth `phi`.
fn grazing_dir(n: Vec3, phi: f32, exp: Option<f32>, below: bool) -> Vec3 {
    let (s, t) = n.any_orthonormal_pair();
    let h = exp.map_or(0.0, |e| 10f32.powf(-e));
    let h = if below { -h } else { h };
    let tangent = s * phi.cos() + t * phi.sin();
    (tangent * (1.0 - h * h).sqrt() + n * h).normalize()
}

/// `Some(exp)` for a grazing elevation `10^-exp` in `[lo, hi]`, or `None` (in the plane).
fn grazing_exp(lo: f32, hi: f32) -> impl Strategy<Value = Option<f32>> {
    prop_oneof![4 => uniform(lo, hi).prop_map(Some), 1 => Just(None)]
}

// ---------------------------------------------------------------------------------------------
// Exact (f64) geometry on the f32 inputs, and the checks every hit must pass.

fn dv(v: Vec3) -> DVec3 {
    v.as_dvec3()
}

/// `v / |v|` in f64, so that tiny and huge vectors (directions between points of tiny
/// spheres) normalise.
fn unit(v: Vec3) -> Vec3 {
    dv(v).normalize().as_vec3()
}

/// The point a shape is measured from: its corner `p0` or its centre.
fn anchor(shape: &Shape) -> Vec3 {
    match *shape {
        Shape::Triangle { p0, .. } | Shape::Parallelogram { p0, .. } => p0,
        Shape::Sphere { center, .. } => center,
    }
}

/// Distance to the plane of a planar shape, or to a sphere's surface, of the point
/// `anchor(shape) + rel`. Points are passed relative to the anchor because f64 cannot hold
/// `1 + 1e-24`: a sphere of radius 1e-21 centred at `y = 1` is measured in offsets from it.
fn rel_distance(shape: &Shape, rel: DVec3) -> f64 {
    match *shape {
        Shape::Triangle { e1, e2, .. } | Shape::Parallelogram { e1, e2, .. } => {
            rel.dot(dv(e1).cross(dv(e2)).normalize()).abs()
        }
        Shape::Sphere { radius, .. } => (rel.length() - radius as f64).abs(),
    }
}

/// Distance from the f32 point `p` to the surface (see [`rel_distance`]).
fn surface_distance(shape: &Shape, p: Vec3) -> f64 {
    rel_distance(shape, dv(p) - dv(anchor(shape)))
}

/// Distance from the ray's point `o + t d`, in exact arithmetic, to the surface.
fn ray_point_distance(shape: &Shape, ray: &Ray, t: f32) -> f64 {
    rel_distance(
        shape,
        (dv(ray.o) - dv(anchor(shape))) + dv(ray.d) * t as f64,
    )
}

/// How far the point `o + t d` may lie from the surface for a hit at `t` computed in f32.
///
/// Planar shapes: Moeller-Trumbore's `t = T / det` has numerator and denominator off by about
/// `u |o - p0| |e1| |e2|` and `u |d| |e1| |e2|` (`u = 2^-24`); measured along the normal
/// (divided by `|e1 x e2|`) that moves the point by `u (|o - p0| + t |d|) / sin(angle)`.
/// Spheres: `o - c` is rounded by `u |o - c|` and the discriminant `r^2 - |l|^2` by about
/// `2 u r |o - c|`, which at the hit moves the point by `u |o - c|` off the sphere.
/// `gamma(16)` covers the constants.
fn ray_point_bound(shape: &Shape, ray: &Ray, t: f32) -> f64 {
    let travel = (t as f64) * dv(ray.d).length();
    match *shape {
        Shape::Triangle { p0, e1, e2 } | Shape::Parallelogram { p0, e1, e2 } => {
            let inv_sin = 1.0 / sin_angle(e1, e2);
            gamma(16) as f64 * ((dv(ray.o) - dv(p0)).length() + travel) * inv_sin
        }
        Shape::Sphere { center, radius } => {
            gamma(16) as f64 * ((dv(ray.o) - dv(center)).length() + travel + radius as f64)
        }
    }
}

/// A surface point: finite, unit normal, coordinates in `[0, 1]^2`, a finite non-negative
/// error bound, and on the surface within that bound.
fn check_surface_point(shape: &Shape, sp: &SurfacePoint) -> Result<(), TestCaseError> {
    prop_assert!(sp.p.is_finite(), "point {:?} of {shape:?}", sp.p);
    prop_assert!(
        sp.n.is_finite() && (sp.n.length() - 1.0).abs() < 1e-5,
        "normal {:?} of {shape:?}",
        sp.n
    );
    prop_assert!(
        sp.uv.is_finite() && sp.uv.cmpge(Vec2::ZERO).all() && sp.uv.cmple(Vec2::ONE).all(),
        "uv {:?} of {shape:?}",
        sp.uv
    );
    prop_assert!(
        sp.error.is_finite() && sp.error >= 0.0,
        "error bound {} of {shape:?}",
        sp.error
    );
    if shape.area() > 0.0 {
        let dist = surface_distance(shape, sp.p);
        prop_assert!(
            dist <= sp.error as f64,
            "point {:?} off {shape:?} by {dist:e}, error bound {:e}",
            sp.p,
            sp.error
        );
    }
    Ok(())
}

/// A hit of `ray` on `shape`: `0 < t < t_max`, the surface point passes
/// [`check_surface_point`], the ray's own point at `t` is on the surface within
/// [`ray_point_bound`], and the surface coordinates lie inside the shape.
fn check_shape_hit(shape: &Shape, ray: &Ray, h: &ShapeHit) -> Result<SurfacePoint, TestCaseError> {
    prop_assert!(
        h.t.is_finite() && h.t > 0.0 && h.t < ray.t_max,
        "t = {} for {ray:?} on {shape:?}",
        h.t
    );
    prop_assert!(h.uv.is_finite());
    if let Shape::Triangle { .. } = shape {
        prop_assert!(h.uv.x >= 0.0 && h.uv.y >= 0.0 && h.uv.x + h.uv.y <= 1.0);
    }
    let sp = shape.surface_point(ray, h);
    check_surface_point(shape, &sp)?;
    let (dist, bound) = (
        ray_point_distance(shape, ray, h.t),
        ray_point_bound(shape, ray, h.t),
    );
    prop_assert!(
        dist <= bound,
        "ray point at t = {:e} off {shape:?} by {dist:e} (bound {bound:e}); {ray:?}",
        h.t
    );
    Ok(sp)
}

/// A scene hit: every field finite, the shading normal in the geometric normal's hemisphere,
/// and the same as the hit of the primitive alone.
fn check_hit(scene: &Scene, ray: &Ray, hit: &Hit) -> Result<(), TestCaseError> {
    let shape = scene.prims[hit.prim as usize].shape;
    let alone = shape.intersect(ray);
    prop_assert!(
        alone.is_some(),
        "scene hit {hit:?} that its shape does not report"
    );
    let sp = check_shape_hit(&shape, ray, &alone.unwrap())?;
    prop_assert!(
        hit.t.is_finite() && hit.p.is_finite() && hit.ng.is_finite() && hit.ns.is_finite(),
        "{hit:?}"
    );
    prop_assert!(
        hit.uv.is_finite() && hit.error.is_finite() && hit.error >= 0.0,
        "{hit:?}"
    );
    prop_assert!(hit.ns.dot(hit.ng) > 0.0, "{hit:?}");
    prop_assert_eq!(hit.p, sp.p);
    Ok(())
}

fn build(shapes: &[Shape]) -> Scene {
    let mut b = SceneBuilder::new("stress", query_camera());
    let m = b.material(Material::diffuse(Rgb::splat(0.5)));
    for s in shapes {
        b.shape(*s, m, None);
    }
    b.build()
}

/// The scene's closest hit, checked, and agreeing with the brute-force closest hit.
fn scene_hit(scene: &Scene, ray: &Ray) -> Result<Option<Hit>, TestCaseError> {
    let hit = scene.intersect(ray);
    let brute = (0..scene.prims.len())
        .filter_map(|k| scene.intersect_prim(ray, k))
        .map(|h| h.t)
        .fold(f32::INFINITY, f32::min);
    match &hit {
        Some(h) => {
            check_hit(scene, ray, h)?;
            prop_assert_eq!(h.t, brute, "BVH and brute force disagree for {:?}", ray);
        }
        None => prop_assert!(
            brute == f32::INFINITY,
            "BVH missed a hit at {brute} for {ray:?}"
        ),
    }
    Ok(hit)
}

/// Checks a continuation ray spawned from `hit` on its own primitive: the origin is finite,
/// and the ray does not meet the surface it left (into a sphere: only its far side).
fn check_spawned(scene: &Scene, hit: &Hit, w: Vec3) -> Result<Ray, TestCaseError> {
    let ray = hit.spawn_ray(w);
    prop_assert!(
        ray.o.is_finite() && ray.d.is_finite(),
        "{ray:?} from {hit:?}"
    );
    let shape = scene.prims[hit.prim as usize].shape;
    if let Some(again) = shape.intersect(&ray) {
        check_shape_hit(&shape, &ray, &again)?;
        match shape {
            Shape::Sphere { center, radius } if w.dot(hit.ng) < 0.0 => {
                // The far side: at least half the exact chord away.
                let (f, d) = (dv(ray.o) - dv(center), dv(ray.d));
                let (a, b, c) = (
                    d.length_squared(),
                    f.dot(d),
                    f.length_squared() - (radius as f64).powi(2),
                );
                let far = (-b + (b * b - a * c).max(0.0).sqrt()) / a;
                prop_assert!(
                    again.t as f64 >= 0.5 * far,
                    "inward ray re-hit its sphere at t = {:e}, far side at {far:e}; {hit:?} {ray:?}",
                    again.t
                );
            }
            _ => prop_assert!(
                false,
                "spawned ray re-hit its {shape:?} at t = {:e}; {hit:?} {ray:?}",
                again.t
            ),
        }
    }
    Ok(ray)
}

// ---------------------------------------------------------------------------------------------
// Grazing rays, spawned rays.

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 15000,
        rng_seed: RngSeed::Fixed(0x57e5_0001),
        ..ProptestConfig::default()
    })]

    /// Rays through a point of a surface, within `10^-e` (`e` in `[6, 12]`) of its tangent
    /// plane there or exactly in it, on either side, from 0.01 to 10 sizes away, with
    /// direction lengths from 1e-3 to 1e3, at scales 1e-15 to 1e15: every hit (of the shape
    /// and of the scene) is finite and on the surface, and the scene agrees with brute force.
    #[test]
    fn grazing_rays_hit_on_the_surface(
        shape in unit_shape(),
        (scale, offset) in placement(-15, 15),
        u in unit2(),
        phi in uniform(0.0, std::f32::consts::TAU),
        exp in grazing_exp(6.0, 12.0),
        below in any::<bool>(),
        dist in log_uniform(-2.0, 1.0),
        dlen in log_uniform(-3.0, 3.0),
    ) {
        let s = place(&shape, scale, offset);
        let size = size_of(&s);
        let sp = s.sample_area(u).value;
        check_surface_point(&s, &sp)?;
        let d = grazing_dir(sp.n, phi, exp, below) * dlen;
        let reach = dist * size / dlen;
        let o = sp.p - d * reach;
        let scene = build(&[s]);
        for ray in [Ray::new(o, d), Ray { t_max: 2.0 * reach, ..Ray::new(o, d) }] {
            if let Some(h) = s.intersect(&ray) {
                check_shape_hit(&s, &ray, &h)?;
            }
            scene_hit(&scene, &ray)?;
        }
    }

    /// Continuation rays spawned with `Hit::spawn_ray` from points on a surface (found by a
    /// ray or by area sampling), in generic directions or within `10^-e` (`e` in `[1, 12]`)
    /// of the tangent plane on either side, at scales 1e-15 to 1e15: finite origins, no
    /// re-hit of the surface left (into a sphere only its far side), and finite hits
    /// elsewhere in a scene of a few shapes.
    #[test]
    fn spawned_rays_are_finite_and_leave_their_surface(
        shapes in prop::collection::vec(unit_shape(), 1..5),
        (scale, offset) in placement(-15, 15),
        k in any::<prop::sample::Index>(),
        u in unit2(),
        shot in prop::option::of(unit_dir()),
        dirs in prop::collection::vec(
            prop_oneof![
                unit_dir().prop_map(|w| (w, 0.0, None, false)),
                (uniform(0.0, std::f32::consts::TAU), grazing_exp(1.0, 12.0), any::<bool>())
                    .prop_map(|(phi, e, below)| (Vec3::ZERO, phi, e, below)),
            ],
            8,
        ),
    ) {
        let shapes: Vec<Shape> = shapes.iter().map(|s| place(s, scale, offset)).collect();
        let scene = build(&shapes);
        let k = k.index(scene.prims.len());
        let s = scene.prims[k].shape;
        let sp = s.sample_area(u).value;
        let hit = match shot {
            // Shoot at the sampled point from outside.
            Some(dir) => {
                let size = size_of(&s);
                let from = match s {
                    Shape::Sphere { center, radius } => center + dir * (2.0 * radius),
                    _ => sp.p + dir * size,
                };
                let ray = Ray::new(from, sp.p - from);
                match scene.intersect_prim(&ray, k) {
                    Some(h) => {
                        check_hit(&scene, &ray, &h)?;
                        h
                    }
                    None => return Ok(()),
                }
            }
            None => hit_at(&scene, k, &sp),
        };
        for (w, phi, e, below) in dirs {
            let w = if w == Vec3::ZERO { grazing_dir(hit.ng, phi, e, below) } else { w };
            let ray = check_spawned(&scene, &hit, w)?;
            scene_hit(&scene, &ray)?;
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Degenerate planar shapes.

/// How a degenerate planar shape is made from a random `p0`, edge `e` and factor.
#[derive(Clone, Copy, Debug)]
enum Degenerate {
    /// `e1 = 0`.
    FirstEdgeZero,
    /// `e2 = 0`.
    SecondEdgeZero,
    /// All three vertices equal.
    Point,
    /// `e2 = ±2^k e1`: collinear vertices with an exact zero cross product.
    Parallel { k: i32, negative: bool },
    /// Both edges along the same coordinate axis, of different lengths.
    SameAxis { axis: usize, b: f32 },
    /// Vertices `p0`, `p0 + a e`, `p0 + b e` rounded to f32: collinear in exact arithmetic
    /// before rounding, so the shape is at most a rounding error away from degenerate.
    Collinear { a: f32, b: f32 },
    /// A sliver: `e1` along a coordinate axis, `e2` along it too but for a component
    /// `10^-k` of its length (`k` in `[8, 44]`, down to subnormals) along another axis, so
    /// that the edge angle's `sin` is about `10^-k`.
    Sliver { axis: usize, k: f32, b: f32 },
}

fn degenerate() -> impl Strategy<Value = Degenerate> {
    prop_oneof![
        Just(Degenerate::FirstEdgeZero),
        Just(Degenerate::SecondEdgeZero),
        Just(Degenerate::Point),
        (-3i32..=3, any::<bool>()).prop_map(|(k, negative)| Degenerate::Parallel { k, negative }),
        (0usize..3, uniform(-2.0, 2.0)).prop_map(|(axis, b)| Degenerate::SameAxis { axis, b }),
        (uniform(-2.0, 2.0), uniform(-2.0, 2.0)).prop_map(|(a, b)| Degenerate::Collinear { a, b }),
        (0usize..3, uniform(8.0, 44.0), uniform(0.1, 2.0))
            .prop_map(|(axis, k, b)| Degenerate::Sliver { axis, k, b }),
    ]
}

fn degenerate_edges(kind: Degenerate, p0: Vec3, e: Vec3) -> (Vec3, Vec3) {
    match kind {
        Degenerate::FirstEdgeZero => (Vec3::ZERO, e),
        Degenerate::SecondEdgeZero => (e, Vec3::ZERO),
        Degenerate::Point => (Vec3::ZERO, Vec3::ZERO),
        Degenerate::Parallel { k, negative } => {
            let f = 2f32.powi(k);
            (e, if negative { -e * f } else { e * f })
        }
        Degenerate::SameAxis { axis, b } => {
            let (mut e1, mut e2) = (Vec3::ZERO, Vec3::ZERO);
            e1[axis] = e.x;
            e2[axis] = b * e.x.abs().max(0.1);
            (e1, e2)
        }
        Degenerate::Collinear { a, b } => ((p0 + e * a) - p0, (p0 + e * b) - p0),
        Degenerate::Sliver { axis, k, b } => {
            let len = e.x.abs().max(0.1);
            let (mut e1, mut e2) = (Vec3::ZERO, Vec3::ZERO);
            e1[axis] = len;
            e2[axis] = b * len;
            e2[(axis + 1) % 3] = len * 10f32.powf(-k);
            (e1, e2)
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 15000,
        rng_seed: RngSeed::Fixed(0x57e5_0002),
        ..ProptestConfig::default()
    })]

    /// Zero-area triangles and parallelograms (an edge or both zero, parallel edges, edges on
    /// one axis) and slivers below f32's resolution (`sin` of the edge angle at most
    /// `gamma(6)`, down to 1e-44) are never hit, by rays from anywhere or aimed at points of
    /// their segment, alone or in a scene; nearly degenerate ones (collinear vertices rounded
    /// to f32) give only finite, checked hits. Area sampling of either gives finite points, unit normals
    /// and finite, non-negative pdfs.
    #[test]
    fn degenerate_planar_shapes_are_never_hit(
        kind in degenerate(),
        triangle in any::<bool>(),
        (scale, offset) in placement(-15, 15),
        p0 in v3(1.0),
        e in v3(1.0),
        us in prop::collection::vec((unit2(), unit_dir(), uniform(0.0, 1.0), uniform(0.1, 3.0)), 6),
    ) {
        let p0 = p0 * scale + offset;
        let (e1, e2) = degenerate_edges(kind, p0, e * scale);
        let s = if triangle {
            Shape::Triangle { p0, e1, e2 }
        } else {
            Shape::Parallelogram { p0, e1, e2 }
        };
        let exact_zero = dv(e1).cross(dv(e2)) == DVec3::ZERO;
        if exact_zero {
            prop_assert_eq!(s.area(), 0.0);
        }
        // Zero area, or a sliver whose edge angle is below what the f32 cross product can
        // resolve (`sin <= gamma(6)`): indistinguishable from zero area, never hit.
        let never_hit = exact_zero || sin_angle(e1, e2) <= gamma(6) as f64;
        let neighbour = Shape::Sphere { center: p0 + Vec3::splat(4.0 * scale), radius: scale };
        let scene = build(&[s, neighbour]);
        for (u, dir, frac, dist) in us {
            let smp = s.sample_area(u);
            prop_assert!(smp.value.p.is_finite(), "{:?}", smp.value);
            prop_assert!(smp.value.n.is_finite() && (smp.value.n.length() - 1.0).abs() < 1e-5, "{:?}", smp.value);
            prop_assert!(smp.value.error.is_finite() && smp.value.error >= 0.0, "{:?}", smp.value);
            prop_assert!(smp.pdf.is_finite() && smp.pdf >= 0.0, "pdf {} of {s:?}", smp.pdf);
            // Aimed at a point of the segment the shape collapses to, and a free ray.
            let target = p0 + e1 * frac;
            let from = target + dir * (dist * scale);
            for ray in [Ray::new(from, target - from), Ray::new(from, dir), Ray::new(target, dir)] {
                if let Some(h) = s.intersect(&ray) {
                    prop_assert!(!never_hit, "degenerate {s:?} hit at t = {:e} by {ray:?}", h.t);
                    check_shape_hit(&s, &ray, &h)?;
                }
                // Near-degenerate shapes: Moeller-Trumbore's answer is rounding noise once
                // `sin(edge angle) cos(incidence)` nears 2^-24 (a sliver with `sin = 3e-6`, hit
                // at 4e-3 from its plane, was hit at a corner by a ray that misses it by 300
                // of its sizes), and the BVH, whose boxes hold the exact shape, may disagree
                // with the brute-force loop. Only that hits are finite and on the surface is
                // checked there.
                let hit = if never_hit {
                    scene_hit(&scene, &ray)?
                } else {
                    let hit = scene.intersect(&ray);
                    if let Some(h) = &hit {
                        check_hit(&scene, &ray, h)?;
                    }
                    hit
                };
                if let Some(h) = hit {
                    prop_assert!(!never_hit || scene.prims[h.prim as usize].shape != s,
                        "degenerate {s:?} hit in the scene by {ray:?}");
                }
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Tiny and zero spheres.

/// The exact (f64) entry of the f32 ray into the sphere: `Some(t)` for the smallest
/// `t > 0`, `None` for a miss; also how far the ray's line passes from the surface, relative
/// to the radius (`|closest approach - r| / r`), to skip rays within rounding of tangency.
fn exact_sphere_hit(center: Vec3, radius: f32, ray: &Ray) -> (Option<f64>, f64) {
    let (f, d, r) = (dv(ray.o) - dv(center), dv(ray.d), radius as f64);
    let a = d.length_squared();
    let b = f.dot(d);
    let closest = (f - d * (b / a)).length();
    let disc = r * r - closest * closest;
    let tangency = (closest - r).abs() / r;
    if disc < 0.0 {
        return (None, tangency);
    }
    let (t0, t1) = ((-b - (a * disc).sqrt()) / a, (-b + (a * disc).sqrt()) / a);
    let t = if t0 > 0.0 {
        Some(t0)
    } else if t1 > 0.0 {
        Some(t1)
    } else {
        None
    };
    (t, tangency)
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 15000,
        rng_seed: RngSeed::Fixed(0x57e5_0003),
        ..ProptestConfig::default()
    })]

    /// Spheres of radius `10^-e`, `e` in `[6, 30]`, centred within 10 or 4096 radii of the
    /// world origin (resolvable: at least 2^10 ulps of their centre across) or at distance
    /// up to 1 from it, hit by rays from 1.5 to 10 radii away: for resolvable ones hits and
    /// misses agree with exact arithmetic (except within 1e-3 of tangency), `t` within 1e-4
    /// (relative) and normals within 1e-3 of the exact ones; for all, hits are finite and on
    /// the sphere within their error bound, and rays spawned from them do not hit the sphere
    /// again (inwards, only its far side). Cone sampling from the ray origin and from
    /// distance 1 gives finite samples and a finite pdf equal to `sphere_cone_pdf`, and equal
    /// within 1e-4 to the exact density of the cone wherever f32 can hold that.
    #[test]
    fn tiny_spheres_are_hit_exactly(
        e in uniform(6.0, 30.0),
        reach in select(vec![10.0f32, 4096.0, 0.0]),
        c in v3(1.0),
        from_dir in unit_dir(),
        from_dist in uniform(1.5, 10.0),
        aim in v3(1.5),
        unnormalised in any::<bool>(),
        u in unit2(),
    ) {
        let radius = 10f32.powf(-e);
        let center = if reach > 0.0 { c * (reach * radius) } else { c };
        let s = Shape::Sphere { center, radius };
        let o = center + from_dir * (from_dist * radius);
        let target = center + aim * radius;
        let d = if unnormalised { target - o } else { (target - o).normalize() };
        if !d.is_finite() || d == Vec3::ZERO {
            // An unresolvable sphere: origin and target rounded to its centre.
            return Ok(());
        }
        let ray = Ray::new(o, d);
        let (exact, tangency) = exact_sphere_hit(center, radius, &ray);
        let hit = s.intersect(&ray);
        // Resolvable: the sphere is at least 2^10 ulps of its centre across.
        let resolvable = radius >= 1024.0 * f32::EPSILON * center.abs().max_element();
        if resolvable && tangency > 1e-3 {
            prop_assert_eq!(hit.is_some(), exact.is_some(), "ray {:?}: exact {:?}", ray, exact);
        }
        if let Some(h) = hit {
            let sp = check_shape_hit(&s, &ray, &h)?;
            if let (true, Some(t)) = (resolvable && tangency > 1e-3, exact) {
                prop_assert!((h.t as f64 - t).abs() <= 1e-4 * t, "t = {:e}, exact {t:e}", h.t);
                let n_exact = (dv(sp.p) - dv(center)).normalize();
                prop_assert!(dv(sp.n).dot(n_exact) >= 1.0 - 1e-3, "normal {:?} vs {n_exact:?}", sp.n);
            }
            let scene = build(&[s]);
            let hit = scene.intersect(&ray).expect("the scene hits where the shape does");
            let w = unit(ray.d);
            for w in [w, -w, grazing_dir(hit.ng, 0.3, Some(7.0), false)] {
                check_spawned(&scene, &hit, w)?;
            }
        }
        for p in [o, center + Vec3::X] {
            let pdf = shape::sphere_cone_pdf(center, radius, p);
            let smp = shape::sample_sphere_cone(center, radius, p, u);
            prop_assert_eq!(pdf.is_some(), smp.is_some());
            if let (Some(pdf), Some(smp)) = (pdf, smp) {
                prop_assert!(pdf.is_finite() && pdf >= 0.0, "cone pdf {pdf} from {p:?}");
                prop_assert_eq!(smp.pdf, pdf);
                check_surface_point(&s, &smp.value)?;
                // The density of the cone the sphere really subtends, wherever f32 can hold
                // it (a cone of solid angle 1e-30 sr or more).
                let sin2 = (radius as f64 / (dv(center) - dv(p)).length()).powi(2);
                let exact = 1.0 / (2.0 * std::f64::consts::PI * sin2 / (1.0 + (1.0 - sin2).sqrt()));
                if exact < 1e30 {
                    prop_assert!(
                        (pdf as f64 - exact).abs() <= 1e-4 * exact,
                        "cone pdf {pdf:e} from {p:?}, exact {exact:e}"
                    );
                }
            }
        }
    }

    /// A sphere of radius 0 is never hit, not even by rays through its centre, and its area
    /// samples are finite with a finite, non-negative pdf.
    #[test]
    fn zero_radius_spheres_are_never_hit(
        (scale, offset) in placement(-15, 15),
        c in v3(1.0),
        dir in unit_dir(),
        u in unit2(),
    ) {
        let center = c * scale + offset;
        let s = Shape::Sphere { center, radius: 0.0 };
        prop_assert_eq!(s.area(), 0.0);
        let o = center + dir * scale;
        for ray in [Ray::new(o, center - o), Ray::new(o, (center - o).normalize()), Ray::new(center, dir)] {
            prop_assert!(s.intersect(&ray).is_none(), "{:?} hit by {:?}", s, ray);
        }
        let smp = s.sample_area(u);
        prop_assert!(smp.value.p.is_finite() && smp.value.n.is_finite() && smp.value.error.is_finite());
        prop_assert!(smp.pdf.is_finite() && smp.pdf >= 0.0, "pdf {}", smp.pdf);
    }
}

// ---------------------------------------------------------------------------------------------
// Coincident surfaces, rays parallel to rectangles.

/// A shape and one that coincides with it: a bit-identical copy, or (planar shapes) the same
/// plane parameterised differently (a parallelogram's two triangle halves, or the
/// parallelogram with its corner and edges swapped).
fn coincident(s: &Shape, variant: usize) -> Vec<Shape> {
    match (*s, variant % 3) {
        (_, 0) | (Shape::Sphere { .. }, _) => vec![*s, *s],
        (Shape::Triangle { p0, e1, e2 } | Shape::Parallelogram { p0, e1, e2 }, 1) => vec![
            Shape::Parallelogram { p0, e1, e2 },
            Shape::Triangle { p0, e1, e2 },
            Shape::Triangle {
                p0: p0 + e1 + e2,
                e1: -e1,
                e2: -e2,
            },
        ],
        (Shape::Triangle { p0, e1, e2 } | Shape::Parallelogram { p0, e1, e2 }, _) => vec![
            Shape::Parallelogram { p0, e1, e2 },
            Shape::Parallelogram {
                p0: p0 + e1 + e2,
                e1: -e2,
                e2: -e1,
            },
        ],
    }
}

/// The corners of a planar shape (a sphere: its centre pushed out by the radius, on it).
fn vertices(s: &Shape) -> Vec<Vec3> {
    match *s {
        Shape::Triangle { p0, e1, e2 } => vec![p0, p0 + e1, p0 + e2],
        Shape::Parallelogram { p0, e1, e2 } => vec![p0, p0 + e1, p0 + e2, p0 + e1 + e2],
        Shape::Sphere { center, radius } => vec![center + Vec3::X * radius],
    }
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 10000,
        rng_seed: RngSeed::Fixed(0x57e5_0004),
        ..ProptestConfig::default()
    })]

    /// Coincident surfaces (bit-identical copies, and planar ones parameterised differently,
    /// which coincide up to the rounding of their vertices) at scales 1e-15 to 1e15: rays
    /// aimed at them (not unit length, as shadow rays) hit one of them, always where the aim
    /// is well-conditioned (planar shapes: at scales 1e-10 to 1e12), at the `t` brute force
    /// finds, all hits are finite and on
    /// their surface, every copy is hit at the same `t` within the gap between them and their
    /// error bounds (seen at the ray's angle), and rays spawned from the hit point leave every
    /// bit-identical copy of its surface (as they leave the surface itself).
    #[test]
    fn coincident_surfaces_hit_consistently(
        shape in unit_shape(),
        variant in 0usize..3,
        (scale, offset) in placement(-15, 15),
        aims in prop::collection::vec((unit2(), unit_dir(), uniform(0.1, 4.0), unit_dir()), 4),
    ) {
        let base = place(&shape, scale, offset);
        let shapes = coincident(&base, variant);
        let scene = build(&shapes);
        let size = size_of(&base);
        for (u, dir, dist, w) in aims {
            let sp = base.sample_area(u).value;
            let target = sp.p;
            let from = match base {
                Shape::Sphere { center, radius } => center + dir * (radius * (1.5 + dist)),
                _ => target + dir * (size * dist),
            };
            // Not unit length: `|d|` is up to 4 sizes, as for shadow rays.
            let ray = Ray::new(from, target - from);
            let hit = scene_hit(&scene, &ray)?;
            // A well-conditioned aim must hit: at least 0.05 inside the shape, at a cosine of
            // at least 0.05, on a shape whose edge angle has `sin` at least 0.05, at a scale
            // where Moeller-Trumbore's products of three lengths (`|d|` among them) are
            // normal floats (beyond, planar shapes report misses: see `intersect_planar`).
            let inside = match base {
                Shape::Triangle { .. } => sp.uv.min_element().min(1.0 - sp.uv.x - sp.uv.y) >= 0.05,
                Shape::Parallelogram { .. } => sp.uv.min_element() >= 0.05 && sp.uv.max_element() <= 0.95,
                Shape::Sphere { .. } => true,
            };
            let conditioned = match base {
                Shape::Triangle { e1, e2, .. } | Shape::Parallelogram { e1, e2, .. } => sin_angle(e1, e2) >= 0.05,
                Shape::Sphere { .. } => true,
            };
            let cos = dv(sp.n).dot(dv(target - from).normalize()).abs();
            let in_range = matches!(base, Shape::Sphere { .. }) || (1e-10..=1e12).contains(&scale);
            if inside && conditioned && cos >= 0.05 && in_range {
                prop_assert!(hit.is_some(), "well-conditioned {ray:?} missed {shapes:?}");
            }
            let Some(hit) = hit else { continue };
            for k in 0..scene.prims.len() {
                if let Some(other) = scene.intersect_prim(&ray, k) {
                    check_hit(&scene, &ray, &other)?;
                    // The same surface up to the rounding of the other's vertices (its gap
                    // from the hit surface) and the error bounds of both points, seen along
                    // the ray at the angle it meets them.
                    let a = scene.prims[hit.prim as usize].shape;
                    let b = scene.prims[k].shape;
                    let gap = vertices(&b).iter().map(|v| surface_distance(&a, *v)).fold(0.0, f64::max);
                    let cos = (dv(ray.d).normalize().dot(dv(hit.ng))).abs().max(1e-30);
                    let tol = ((4.0 * (hit.error + other.error) as f64 + gap) / cos
                        / dv(ray.d).length()) as f32;
                    prop_assert!(
                        (other.t - hit.t).abs() <= tol,
                        "coincident hits at t = {:e} and {:e} (tolerance {tol:e})",
                        other.t,
                        hit.t
                    );
                }
            }
            let spawned = check_spawned(&scene, &hit, w)?;
            let own = scene.prims[hit.prim as usize].shape;
            for (k, prim) in scene.prims.iter().enumerate() {
                if k != hit.prim as usize && prim.shape == own {
                    let again = scene.intersect_prim(&spawned, k);
                    match own {
                        Shape::Sphere { .. } if w.dot(hit.ng) < 0.0 => {}
                        _ => prop_assert!(
                            again.is_none(),
                            "spawned ray hit a copy of its surface at t = {:e}; {spawned:?}",
                            again.map_or(0.0, |h| h.t)
                        ),
                    }
                }
            }
        }
    }

    /// Rays exactly parallel to a parallelogram's plane (along `±2^k e1`, `±2^k e2`, or for
    /// axis-aligned rectangles any direction in the plane), offset from it by `10^-j` of its
    /// size, `j` in `[0, 4]`, on either side, at scales 1e-15 to 1e15: the rectangle is never
    /// hit, alone or in a scene, and shadow rays along them are not occluded. Rays in the
    /// plane itself give only finite, checked hits.
    #[test]
    fn rays_parallel_to_rectangles_miss(
        p0 in v3(1.0),
        (e1, e2) in edges(),
        axis_aligned in any::<bool>(),
        (scale, offset) in placement(-15, 15),
        u in unit2(),
        along in 0usize..3,
        k in -2i32..=2,
        negative in any::<bool>(),
        phi in uniform(0.0, std::f32::consts::TAU),
        j in uniform(0.0, 4.0),
        below in any::<bool>(),
    ) {
        let (e1, e2) = if axis_aligned {
            (Vec3::new(e1.x.abs().max(0.05), 0.0, 0.0), Vec3::new(0.0, e2.y.abs().max(0.05), 0.0))
        } else {
            (e1, e2)
        };
        prop_assume!(sin_angle(e1, e2) >= 1e-3);
        let rect = place(&Shape::Parallelogram { p0, e1, e2 }, scale, offset);
        let Shape::Parallelogram { e1, e2, .. } = rect else { unreachable!() };
        let size = size_of(&rect);
        let n = dv(e1).cross(dv(e2)).normalize().as_vec3();
        let f = if negative { -(2f32.powi(k)) } else { 2f32.powi(k) };
        let d = match along {
            0 => e1 * f,
            1 => e2 * f,
            // Exactly in the plane z = const of an axis-aligned rectangle; for the others
            // along e1 again.
            _ if axis_aligned => Vec3::new(phi.cos(), phi.sin(), 0.0) * (f * size),
            _ => e1 * f,
        };
        let on = rect.sample_area(u).value.p;
        let h = size * 10f32.powf(-j) * if below { -1.0 } else { 1.0 };
        // Start a rectangle's length back along the direction, so the ray sweeps over it.
        let o = on + n * h - d * (size / d.length());
        let scene = build(&[rect]);
        let ray = Ray::new(o, d);
        prop_assert!(rect.intersect(&ray).is_none(), "{:?} hit by parallel {:?}", rect, ray);
        prop_assert!(scene.intersect(&ray).is_none());
        let shadow = Ray { t_max: 4.0 * size / d.length(), ..ray };
        prop_assert!(!scene.occluded(&shadow), "parallel shadow ray occluded: {:?}", shadow);
        // In the plane: whatever is reported must be finite and on the surface.
        let in_plane = Ray::new(on - d * (size / d.length()), d);
        if let Some(hit) = rect.intersect(&in_plane) {
            check_shape_hit(&rect, &in_plane, &hit)?;
        }
        scene_hit(&scene, &in_plane)?;
    }
}

// ---------------------------------------------------------------------------------------------
// A camera inside a closed surface.

/// A closed surface around `center`: a sphere, or a box (the unit cube's six parallelograms
/// scaled by `half`, rotated and translated).
fn enclosure(is_box: bool, center: Vec3, half: Vec3, radius: f32, rot: Quat) -> Vec<Shape> {
    if is_box {
        let t = Affine3A::from_scale_rotation_translation(half, rot, center);
        unit_cube_faces()
            .iter()
            .map(|f| transform_shape(f, &t).expect("a non-singular box"))
            .collect()
    } else {
        vec![Shape::Sphere { center, radius }]
    }
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 7500,
        rng_seed: RngSeed::Fixed(0x57e5_0005),
        ..ProptestConfig::default()
    })]

    /// A pinhole or thin-lens camera inside a sphere or a rotated box, at scales 1e-10 to
    /// 1e12, with fields of view from 1 to 170 degrees: every camera ray is finite and hits
    /// the enclosure from inside (leaving through a front side), at the exact exit distance
    /// for a sphere and on the box's surface for a box; continuation rays spawned inwards
    /// from that hit meet the enclosure again and never the surface they left.
    #[test]
    fn camera_inside_sphere_or_box_sees_the_inside(
        is_box in any::<bool>(),
        // Not 1e-15 to 1e15 as elsewhere: `mesh::transform_shape` rejects a box beyond 1e12
        // as singular (see `transform_shape_accepts_boxes_at_any_scale`), and below 1e-10
        // a box's thinner faces (down to 0.05 of the scale) are beyond the range where
        // `intersect_planar` is defined and reports hits.
        (scale, offset) in placement(-10, 12),
        half in v3(1.0),
        radius in uniform(0.05, 1.0),
        axis in unit_dir(),
        angle in uniform(0.0, std::f32::consts::TAU),
        eye in v3(0.9),
        look in unit_dir(),
        fov in uniform(1.0, 170.0),
        lens in select(vec![0.0f32, 1e-3, 1e-2]),
        pixels in prop::collection::vec((unit2(), unit2(), unit_dir()), 8),
    ) {
        let rot = Quat::from_axis_angle(axis, angle);
        let half = (half.abs() + Vec3::splat(0.05)) * scale;
        let (radius, center) = (radius * scale, offset);
        let shapes = enclosure(is_box, center, half, radius, rot);
        let scene = build(&shapes);
        // The eye well inside: within 0.9 of the half extents, or of the radius.
        let from = if is_box {
            center + rot * (eye * half)
        } else {
            center + eye.clamp_length_max(0.9) * radius
        };
        let inner = if is_box { half.min_element() } else { radius };
        let desc = CameraDesc {
            from,
            to: from + look * scale,
            up: look.any_orthonormal_vector(),
            fov_deg: fov,
            lens_radius: lens * inner,
            focus_distance: scale,
        };
        let cam = Camera::new(&desc, 32, 24);
        for (film, u_lens, w) in pixels {
            let ray = cam.ray(film * Vec2::new(32.0, 24.0), u_lens);
            prop_assert!(ray.o.is_finite() && ray.d.is_finite(), "camera ray {:?}", ray);
            let hit = scene_hit(&scene, &ray)?;
            prop_assert!(hit.is_some(), "camera ray {:?} escaped the enclosure {:?}", ray, shapes);
            let hit = hit.unwrap();
            prop_assert!(ray.d.dot(hit.ng) > 0.0, "hit {hit:?} from outside");
            if is_box {
                // On the surface: the largest box-local coordinate is 1.
                let t = glam::DAffine3::from_scale_rotation_translation(dv(half), rot.as_dquat(), dv(center));
                let local = t.inverse().transform_point3(dv(hit.p)).as_vec3();
                // Within the point's error bound and the rounding of the transformed faces
                // (a few ulps of the box's coordinates), in units of the box's half size.
                let slack = 8.0 * (hit.error + f32::EPSILON * (center.abs().max_element() + half.max_element()));
                let tol = slack / half.min_element();
                prop_assert!((local.abs().max_element() - 1.0).abs() <= tol, "box-local {local:?}, tolerance {tol:e}");
            } else {
                let (exact, _) = exact_sphere_hit(center, radius, &ray);
                let exact = exact.expect("a ray from inside leaves the sphere");
                prop_assert!((hit.t as f64 - exact).abs() <= 1e-5 * exact, "t {} vs exact {exact}", hit.t);
            }
            // Back inwards, at least 0.05 from the tangent plane.
            let w = if w.dot(hit.ng) > -0.05 { (w - hit.ng * (w.dot(hit.ng) + 0.5)).normalize() } else { w };
            let inward = check_spawned(&scene, &hit, w)?;
            let again = scene_hit(&scene, &inward)?;
            prop_assert!(again.is_some(), "inward ray {inward:?} from {hit:?} escaped");
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Very bright tiny lights and very dim large ones.

/// A tiny light: a sphere, triangle or parallelogram `10^-e` of the scene's scale.
#[derive(Clone, Copy, Debug)]
enum Tiny {
    Sphere { e: f32 },
    Triangle { e: f32 },
    Parallelogram { e: f32 },
}

fn tiny() -> impl Strategy<Value = Tiny> {
    prop_oneof![
        uniform(3.0, 30.0).prop_map(|e| Tiny::Sphere { e }),
        uniform(3.0, 12.0).prop_map(|e| Tiny::Triangle { e }),
        uniform(3.0, 12.0).prop_map(|e| Tiny::Parallelogram { e }),
    ]
}

/// A point from which lights are sampled.
#[derive(Clone, Copy, Debug)]
enum Query {
    /// A point of the floor (as after a camera ray).
    Floor(Vec2),
    /// Anywhere in the scene's box.
    Free(Vec3),
    /// Near the tiny light: `dist` of its size away in direction `dir`.
    NearTiny { dir: Vec3, dist: f32 },
    /// On the tiny light or on the large one.
    OnLight { large: bool, u: Vec2 },
}

fn query() -> impl Strategy<Value = Query> {
    prop_oneof![
        unit2().prop_map(Query::Floor),
        v3(3.0).prop_map(Query::Free),
        (unit_dir(), uniform(1.5, 10.0)).prop_map(|(dir, dist)| Query::NearTiny { dir, dist }),
        (any::<bool>(), unit2()).prop_map(|(large, u)| Query::OnLight { large, u }),
    ]
}

/// Checks light `i` sampled from `p` with `how`: a sample has a finite positive pdf, finite
/// non-negative radiance, a finite unit direction and a finite light point; a ray along it
/// that hits light `i` has a finite non-negative `light_pdf` and emission.
fn check_light_sample(
    scene: &Scene,
    i: usize,
    from: &From,
    u: Vec2,
    how: LightSampling,
) -> Result<(), TestCaseError> {
    let p = from.p();
    let Some(ls) = scene.sample_light(i, p, u, how) else {
        return Ok(());
    };
    prop_assert!(
        ls.pdf.is_finite() && ls.pdf > 0.0,
        "light {i} from {p:?}: pdf {}",
        ls.pdf
    );
    prop_assert!(
        ls.li.is_finite() && ls.li.0.cmpge(Vec3::ZERO).all(),
        "light {i}: radiance {:?}",
        ls.li
    );
    prop_assert!(
        ls.wi.is_finite() && (ls.wi.length() - 1.0).abs() < 1e-5,
        "wi {:?}",
        ls.wi
    );
    if let Some(lp) = ls.point {
        prop_assert!(
            lp.p.is_finite() && lp.n.is_finite() && lp.error.is_finite(),
            "{lp:?}"
        );
    }
    check_light_pdf(scene, i, from, ls.wi, how)
}

/// Where lights are sampled from: a point in space, or a point on a surface, whose rays are
/// spawned off it as an integrator's are.
enum From {
    Point(Vec3),
    Surface(Hit),
}

impl From {
    fn p(&self) -> Vec3 {
        match self {
            From::Point(p) => *p,
            From::Surface(h) => h.p,
        }
    }

    fn ray(&self, w: Vec3) -> Ray {
        match self {
            From::Point(p) => Ray::new(*p, w),
            From::Surface(h) => h.spawn_ray(w),
        }
    }
}

/// `light_pdf` and `le` for a ray from `from` in direction `w` that hits light `i`.
fn check_light_pdf(
    scene: &Scene,
    i: usize,
    from: &From,
    w: Vec3,
    how: LightSampling,
) -> Result<(), TestCaseError> {
    let (p, ray) = (from.p(), from.ray(w));
    if let Some(hit) = scene_hit(scene, &ray)?
        && hit.light_index() == Some(i)
    {
        let pdf = scene.light_pdf(i, p, &hit, how);
        prop_assert!(
            pdf.is_finite() && pdf >= 0.0,
            "light_pdf {pdf} of light {i} ({:?}) from {p:?} at {hit:?}",
            scene.prims[hit.prim as usize].shape
        );
        let le = scene.le(&hit, -unit(ray.d));
        prop_assert!(le.is_finite() && le.0.cmpge(Vec3::ZERO).all(), "le {le:?}");
    }
    Ok(())
}

/// Lights are sampled from next to or on the tiny light only if it is at least this large.
///
/// `Scene::sample_light` and `Scene::light_pdf` (scene.rs, not ours to change here) normalise
/// the direction to the light point as `d / sqrt(|d|^2)`: below distances of ~1e-19 the
/// squared length is subnormal or 0 and the direction comes out off unit length (by 2.5e-3
/// for a sphere of radius 1e-21), or the sample is dropped. Next to a light of size 1e-12 or
/// more, or on it, distances that short have a probability of ~1e-14. See
/// `sample_light_next_to_a_tiny_light_gives_a_unit_direction`, ignored until that is fixed.
const MIN_NEAR_SIZE: f32 = 1e-12;

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 7500,
        rng_seed: RngSeed::Fixed(0x57e5_0006),
        ..ProptestConfig::default()
    })]

    /// A scene at scale 1e-6 to 1e6 with a floor, a tiny light (sphere `10^-e`, `e` in
    /// `[3, 30]`, or triangle or parallelogram `10^-e`, `e` in `[3, 12]`, of the scale) of
    /// radiance up to 1e30, a large one (sphere around everything, or a rectangle above,
    /// `10^2` to `10^6` times the scale) of radiance down to 1e-30, and a point light of
    /// intensity 1e-20 to 1e20 (times the scale squared). From points on the floor, anywhere, next to the tiny light
    /// and on either light, by area and by solid angle: light powers and selection
    /// probabilities are finite, non-negative and consistent, samples have finite positive
    /// pdfs and finite radiance, and `light_pdf` and `le` of rays that hit a light are
    /// finite and non-negative.
    #[test]
    fn bright_tiny_and_dim_large_lights(
        (scale, offset) in placement(-6, 6),
        tiny in tiny(),
        bright in log_uniform(0.0, 30.0),
        large_sphere in any::<bool>(),
        large in log_uniform(2.0, 6.0),
        dim in log_uniform(-30.0, 0.0),
        intensity in log_uniform(-20.0, 20.0),
        two_sided in any::<bool>(),
        queries in prop::collection::vec((query(), unit2(), any::<bool>()), 6),
        select_u in uniform(0.0, 1.0),
    ) {
        let at = |v: Vec3| v * scale + offset;
        let mut b = SceneBuilder::new("lights", query_camera());
        let grey = b.material(Material::diffuse(Rgb::splat(0.5)));
        let floor = Shape::Parallelogram { p0: at(Vec3::new(-3.0, 0.0, -3.0)), e1: Vec3::Z * 6.0 * scale, e2: Vec3::X * 6.0 * scale };
        b.shape(floor, grey, None);
        let tiny_center = at(Vec3::Y);
        let tiny_shape = match tiny {
            Tiny::Sphere { e } => Shape::Sphere { center: tiny_center, radius: scale * 10f32.powf(-e) },
            Tiny::Triangle { e } => {
                let s = scale * 10f32.powf(-e);
                Shape::Triangle { p0: tiny_center, e1: Vec3::new(s, 0.0, 0.3 * s), e2: Vec3::new(0.2 * s, -0.1 * s, s) }
            }
            Tiny::Parallelogram { e } => {
                let s = scale * 10f32.powf(-e);
                Shape::Parallelogram { p0: tiny_center, e1: Vec3::new(s, 0.0, 0.3 * s), e2: Vec3::new(0.2 * s, -0.1 * s, s) }
            }
        };
        let tiny_size = size_of(&tiny_shape);
        b.shape(tiny_shape, grey, Some(Emission { le: Rgb::splat(bright), two_sided }));
        let large_shape = if large_sphere {
            Shape::Sphere { center: offset, radius: scale * large }
        } else {
            let s = scale * large;
            Shape::Parallelogram { p0: at(Vec3::new(0.0, 2.0, 0.0)) - Vec3::new(s, 0.0, s) * 0.5, e1: Vec3::X * s, e2: Vec3::Z * s }
        };
        b.shape(large_shape, grey, Some(Emission { le: Rgb::splat(dim), two_sided: true }));
        // In units of the scene's scale squared, so that the radiance it delivers, I / d^2,
        // is as scale-free as an area light's and stays within f32 (at 1e30 W/sr seen from
        // 1e-5 away the true I / d^2 of 1e40 is not a float).
        b.point_light(at(Vec3::new(0.5, 1.5, 0.5)), Rgb::splat(intensity * scale * scale));
        let scene = b.build();

        // Light selection: powers and probabilities.
        let p0 = at(Vec3::new(0.5, 0.5, 0.5));
        for sel in [LightSelect::Power, LightSelect::Uniform] {
            let sampler = LightSampler::new(&scene, sel);
            let mut sum = 0.0f64;
            for (i, light) in scene.lights.iter().enumerate() {
                let power = scene.light_power(i);
                prop_assert!(power.is_finite() && power >= 0.0, "power {power} of {light:?}");
                let pmf = sampler.pmf(p0, i);
                prop_assert!(pmf.is_finite() && (0.0..=1.0).contains(&pmf), "pmf {pmf} of light {i}");
                sum += pmf as f64;
            }
            prop_assert!((sum - 1.0).abs() < 1e-5, "{:?} pmfs sum to {}", sel, sum);
            let chosen = sampler.sample(p0, select_u).expect("the scene has lights");
            let (i, pmf) = (chosen.light, chosen.pmf);
            prop_assert!(pmf.is_finite() && pmf > 0.0 && pmf == sampler.pmf(p0, i), "selected {i} with {pmf}");
        }

        let prim_of = |shape: &Shape| scene.prims.iter().position(|p| p.shape == *shape);
        let on = |shape: &Shape, u: Vec2| {
            let k = prim_of(shape).expect("the shape is in the scene");
            From::Surface(hit_at(&scene, k, &shape.sample_area(u).value))
        };
        for (q, u, solid_angle) in queries {
            if matches!(q, Query::NearTiny { .. } | Query::OnLight { large: false, .. }) && tiny_size < MIN_NEAR_SIZE {
                continue;
            }
            let from = match q {
                Query::Floor(u) => on(&floor, u),
                Query::Free(v) => From::Point(at(v)),
                Query::NearTiny { dir, dist } => From::Point(tiny_center + dir * (dist * tiny_size)),
                Query::OnLight { large, u } => on(if large { &large_shape } else { &tiny_shape }, u),
            };
            let how = if solid_angle { LightSampling::SolidAngle } else { LightSampling::Area };
            for i in 0..scene.lights.len() {
                check_light_sample(&scene, i, &from, u, how)?;
            }
            // Rays aimed at the tiny light's centre and at a point of the large one, as a
            // BSDF sample that finds them would be.
            for (shape, target) in [(tiny_shape, tiny_center), (large_shape, large_shape.sample_area(u).value.p)] {
                let i = scene.prims[prim_of(&shape).expect("in the scene")].light as usize;
                if target != from.p() {
                    check_light_pdf(&scene, i, &from, target - from.p(), how)?;
                }
            }
        }
    }
}

/// A case [`MIN_NEAR_SIZE`] excludes from the property: a sphere light of radius 1e-21
/// sampled from 1.5 to 10 radii away, where `|d|^2` is subnormal and `d / sqrt(|d|^2)` would
/// be up to 2.5e-3 off unit length. `Scene::sample_light` must still return unit directions.
#[test]
fn sample_light_next_to_a_tiny_light_gives_a_unit_direction() {
    let (center, radius) = (Vec3::Y, 1e-21f32);
    let mut b = SceneBuilder::new("tiny-light", query_camera());
    let m = b.material(Material::diffuse(Rgb::splat(0.5)));
    b.shape(
        Shape::Sphere { center, radius },
        m,
        Some(Emission {
            le: Rgb::splat(1e20),
            two_sided: false,
        }),
    );
    let scene = b.build();
    for dist in [1.5f32, 3.0, 10.0] {
        let p = center + Vec3::new(0.6, 0.0, 0.8) * (dist * radius);
        for how in [LightSampling::Area, LightSampling::SolidAngle] {
            for k in 0..64 {
                let u = Vec2::new((k % 8) as f32 / 8.0 + 0.01, (k / 8) as f32 / 8.0 + 0.01);
                if let Some(ls) = scene.sample_light(0, p, u, how) {
                    assert!(
                        (ls.wi.length() - 1.0).abs() < 1e-5,
                        "{how:?}: wi {:?}",
                        ls.wi
                    );
                }
            }
        }
    }
}

/// `mesh::transform_shape` accepts uniform scales of 1e-15 and 1e14, whose determinants
/// (1e-45 and 1e42) are not normal f32s: a box or rectangle can be placed at any scale.
#[test]
fn transform_shape_accepts_boxes_at_any_scale() {
    for scale in [1e-15f32, 1e14] {
        let t = Affine3A::from_scale(Vec3::splat(scale));
        for face in unit_cube_faces() {
            assert!(transform_shape(&face, &t).is_ok(), "scale {scale}");
        }
    }
}

/// A bright large light: radiance 1e30 on a rectangle of 1e5 by 1e5, whose power for light
/// selection, `pi area Le = 3e40`, is not an f32, next to a point light of power 4 pi.
/// Choosing by power must give both finite probabilities that add up to 1, the large light
/// almost all of it.
#[test]
fn bright_large_light_does_not_make_the_builder_panic() {
    let mut b = SceneBuilder::new("bright-large", query_camera());
    let m = b.material(Material::diffuse(Rgb::splat(0.5)));
    let s = 1e5;
    b.shape(
        Shape::Parallelogram {
            p0: Vec3::ZERO,
            e1: Vec3::X * s,
            e2: Vec3::Z * s,
        },
        m,
        Some(Emission {
            le: Rgb::splat(1e30),
            two_sided: false,
        }),
    );
    b.point_light(Vec3::Y, Rgb::splat(1.0));
    let scene = b.build();
    let sampler = LightSampler::new(&scene, LightSelect::Power);
    let pmf: Vec<f32> = (0..scene.lights.len())
        .map(|i| sampler.pmf(Vec3::ZERO, i))
        .collect();
    assert!(
        pmf.iter().all(|p| p.is_finite() && (0.0..=1.0).contains(p)),
        "pmfs {pmf:?}"
    );
    assert!((pmf.iter().sum::<f32>() - 1.0).abs() < 1e-6, "pmfs {pmf:?}");
    let large = pmf.iter().copied().fold(0.0f32, f32::max);
    assert!(large > 1.0 - 1e-6, "pmfs {pmf:?}");
}
