//! pt-core's acceleration (`Scene::intersect` and `Scene::occluded`: the flat SIMD list for
//! tiny scenes, the binary BVH otherwise) against the `obvhs` crate's compressed 8-wide BVH
//! (CWBVH) on the same triangles and rays, on one thread, timed by the thread's CPU time
//! (`/proc/thread-self/schedstat`), best of 7 passes over the ray set.
//!
//! Scenes: `cornell` (18 parallelograms, two triangles each for obvhs) and `mesh-1m` (the
//! Cornell walls and light around a 1.0M-triangle sphere, `builtin::cornell_sphere_mesh`, as
//! `cargo bench -p pt-core --bench rays` has it). Rays: a camera ray through every pixel of a
//! 256 x 256 image and a cosine-distributed continuation ray from each camera hit. Closest-hit and any-hit (each ray
//! cut at a random fraction 0 to 1.5 of its hit distance; obvhs stops at the first hit found).
//! pt's closest-hit time includes building the `Hit` (its surface point); obvhs's only finds
//! the distance, which favours obvhs slightly.
//!
//! Run with `just bvh-compare`.
use glam::{Vec2, Vec3, Vec3A};
use obvhs::BvhBuildParams;
use obvhs::cwbvh::CwBvh;
use obvhs::cwbvh::builder::build_cwbvh_from_tris;
use obvhs::ray::{Ray as ObvhsRay, RayHit};
use obvhs::triangle::Triangle;
use pt_core::builtin;
use pt_core::camera::Camera;
use pt_core::frame::Frame;
use pt_core::sampling::square_to_cosine_hemisphere;
use pt_core::shape::Shape;
use pt_core::{Ray, Sampler, Scene};
use std::hint::black_box;
use std::time::Duration;

/// This thread's CPU seconds so far.
fn cpu_seconds() -> f64 {
    let stat = std::fs::read_to_string("/proc/thread-self/schedstat")
        .expect("bvh-compare needs Linux's /proc/thread-self/schedstat");
    let ns: f64 = stat
        .split_whitespace()
        .next()
        .and_then(|s| s.parse().ok())
        .unwrap_or(0.0);
    ns * 1e-9
}

fn vec3a(v: Vec3) -> Vec3A {
    Vec3A::new(v.x, v.y, v.z)
}

/// The scene's primitives as obvhs triangles (a parallelogram as two).
fn triangles(scene: &Scene) -> Vec<Triangle> {
    let tri = |a: Vec3, b: Vec3, c: Vec3| Triangle {
        v0: vec3a(a),
        v1: vec3a(b),
        v2: vec3a(c),
    };
    let mut out = Vec::new();
    for p in &scene.prims {
        match p.shape {
            Shape::Triangle { p0, e1, e2 } => out.push(tri(p0, p0 + e1, p0 + e2)),
            Shape::Parallelogram { p0, e1, e2 } => {
                out.push(tri(p0, p0 + e1, p0 + e1 + e2));
                out.push(tri(p0, p0 + e1 + e2, p0 + e2));
            }
            _ => panic!("bvh-compare scenes hold triangles and parallelograms only"),
        }
    }
    out
}

/// Camera and continuation rays, and the same rays cut short for any-hit queries.
fn rays(scene: &Scene) -> (Vec<Ray>, Vec<Ray>) {
    let res = 256;
    let camera = Camera::new(&scene.camera, res, res);
    let mut sampler = Sampler::new(7, 0, 0);
    let (mut rays, mut continuation) = (Vec::new(), Vec::new());
    for y in 0..res {
        for x in 0..res {
            let ray = camera.ray(
                Vec2::new(x as f32, y as f32) + sampler.next_2d(),
                Vec2::ZERO,
            );
            rays.push(ray);
            if let Some(hit) = scene.intersect(&ray) {
                let n = if hit.ng.dot(ray.d) < 0.0 {
                    hit.ng
                } else {
                    -hit.ng
                };
                let w =
                    Frame::from_normal(n).to_world(square_to_cosine_hemisphere(sampler.next_2d()));
                continuation.push(hit.spawn_ray(w));
            }
        }
    }
    rays.extend(continuation);
    let cut = rays
        .iter()
        .map(|r| Ray {
            t_max: scene.intersect(r).map_or(1e3, |h| h.t) * 1.5 * sampler.next_1d(),
            ..*r
        })
        .collect();
    (rays, cut)
}

/// Prints the rays/s of `trace` (which traces all `n` rays once), best of 7 passes.
fn report(label: &str, n: usize, mut trace: impl FnMut() -> u32) {
    let mut best = f64::MAX;
    let mut count = 0;
    for _ in 0..7 {
        let start = cpu_seconds();
        count = trace();
        best = best.min(cpu_seconds() - start);
    }
    println!(
        "  {label:38} {:7.2} M rays/s  ({count} hits)",
        n as f64 / best / 1e6
    );
}

fn obvhs_closest(bvh: &CwBvh, tris: &[Triangle], ray: &ObvhsRay) -> bool {
    let mut hit = RayHit::none();
    bvh.ray_traverse(*ray, &mut hit, |r, id| {
        tris[bvh.primitive_indices[id] as usize].intersect(r)
    })
}

fn obvhs_occluded(bvh: &CwBvh, tris: &[Triangle], ray: &ObvhsRay) -> bool {
    let mut state = bvh.new_ray_traversal(*ray);
    let mut hit = RayHit::none();
    bvh.ray_traverse_dynamic(&mut state, &mut hit, |r, id| {
        tris[bvh.primitive_indices[id] as usize].intersect(r)
    })
}

fn main() {
    for (name, rings) in [("cornell", None), ("mesh-1m", Some(708))] {
        let start = cpu_seconds();
        let scene = rings.map_or_else(builtin::cornell, |r| builtin::cornell_sphere_mesh(name, r));
        let pt_build = cpu_seconds() - start;
        let tris = triangles(&scene);
        let mut builds = Vec::new();
        for (label, params) in [
            ("medium", BvhBuildParams::medium_build()),
            ("fast", BvhBuildParams::fast_build()),
        ] {
            let start = cpu_seconds();
            let bvh = build_cwbvh_from_tris(&tris, params, &mut Duration::default());
            builds.push((label, bvh, cpu_seconds() - start));
        }
        println!(
            "{name}: {} primitives ({} triangles); build: pt scene (BVH included) {pt_build:.3} s, \
             obvhs medium {:.3} s, fast {:.3} s",
            scene.prims.len(),
            tris.len(),
            builds[0].2,
            builds[1].2
        );
        let (rays, cut) = rays(&scene);
        let to_obvhs = |r: &Ray| ObvhsRay::new(vec3a(r.o), vec3a(r.d), 0.0, r.t_max);
        let (orays, ocut): (Vec<_>, Vec<_>) = (
            rays.iter().map(to_obvhs).collect(),
            cut.iter().map(to_obvhs).collect(),
        );
        let disagree = rays
            .iter()
            .zip(&orays)
            .filter(|(r, o)| scene.intersect(r).is_some() != obvhs_closest(&builds[0].1, &tris, o))
            .count();
        println!(
            "  hit/miss disagreements between the two: {disagree} of {}",
            rays.len()
        );
        report("pt closest-hit", rays.len(), || {
            rays.iter()
                .map(|r| scene.intersect(black_box(r)).is_some() as u32)
                .sum()
        });
        for (label, bvh, _) in &builds {
            report(&format!("obvhs {label} closest-hit"), orays.len(), || {
                orays
                    .iter()
                    .map(|o| obvhs_closest(bvh, &tris, black_box(o)) as u32)
                    .sum()
            });
        }
        report("pt any-hit", cut.len(), || {
            cut.iter()
                .map(|r| scene.occluded(black_box(r)) as u32)
                .sum()
        });
        report("obvhs medium any-hit", ocut.len(), || {
            ocut.iter()
                .map(|o| obvhs_occluded(&builds[0].1, &tris, black_box(o)) as u32)
                .sum()
        });
    }
}
