//! Ray-tracing throughput, single-threaded: closest-hit (`Scene::intersect`) and any-hit
//! (`Scene::occluded`) queries per second on two scenes.
//!
//! - `cornell`: the built-in Cornell box (18 parallelograms).
//! - `sphere-mesh`: `builtin::cornell_sphere_mesh` with 256 rings, the Cornell walls and light
//!   around `TriangleMesh::uv_sphere(256, 256, 0.05)` (130k triangles).
//! - `mesh-1m`: the same with 708 rings (1.0M triangles), the size where the BVH's build time
//!   and memory traffic matter.
//!
//! `bvh-build` times `Bvh::build` over the boxes of `mesh-1m`'s primitives (criterion reports
//! primitives/s).
//!
//! For each scene the rays are generated once, outside the timed loops, from a fixed seed:
//! camera rays through jittered pixel positions of a 256 x 256 image, plus one
//! cosine-distributed continuation ray from each camera ray's hit (about the normal facing
//! the camera), as a path tracer's first two bounces would trace them. Each benchmark traces
//! the whole set once per iteration; criterion reports rays/s as `elem/s`.
//!
//! - `closest`: `intersect` on camera and continuation rays.
//! - `any-hit`: `occluded` on the same rays, each cut at a random fraction (0 to 1.5) of its
//!   closest-hit distance, so about a third are blocked and the rest run to `t_max`.
//! - `shadow`: `occluded` on shadow rays (`Hit::spawn_ray_to`) from every hit to a point
//!   sampled on the light.
//!
//! Times are the benchmark thread's on-CPU time (from `/proc/thread-self/schedstat`, Linux),
//! not wall-clock time, so that other processes sharing the cores do not count; set
//! `PT_BENCH_WALL=1`, or run where that file is missing, for criterion's wall-clock time.
//! Other processes still compete for caches, so compare runs made under similar load.
//!
//! Run with `cargo bench -p pt-core --bench rays`.

use criterion::measurement::{Measurement, ValueFormatter, WallTime};
use criterion::{BenchmarkId, Criterion, Throughput};
use glam::Vec2;
use pt_core::aabb::Aabb;
use pt_core::builtin;
use pt_core::bvh::Bvh;
use pt_core::camera::Camera;
use pt_core::frame::Frame;
use pt_core::light::{Light, LightPoint};
use pt_core::sampling::square_to_cosine_hemisphere;
use pt_core::{Hit, Ray, Sampler, Scene};
use std::hint::black_box;
use std::time::Duration;

/// Image size the camera rays are spread over.
const RES: u32 = 256;
/// Seed of all random numbers.
const SEED: u64 = 0x7261_7973;

/// The rays one benchmark scene is traced with.
struct RaySet {
    /// Camera rays, then continuation rays.
    rays: Vec<Ray>,
    /// The same rays with `t_max` at a random fraction of their closest-hit distance.
    cut: Vec<Ray>,
    /// Shadow rays from every hit to a point on a light.
    shadow: Vec<Ray>,
}

fn ray_set(scene: &Scene) -> RaySet {
    let camera = Camera::new(&scene.camera, RES, RES);
    let lights: Vec<usize> = scene
        .lights
        .iter()
        .filter_map(|l| match l {
            Light::Area { prim, .. } => Some(*prim as usize),
            _ => None,
        })
        .collect();
    assert!(!lights.is_empty(), "benchmark scenes have an area light");
    let mut rays = Vec::new();
    let mut continuation = Vec::new();
    let mut hits: Vec<Hit> = Vec::new();
    let mut sampler = Sampler::new(SEED, 0, 0);
    for y in 0..RES {
        for x in 0..RES {
            let film = Vec2::new(x as f32, y as f32) + sampler.next_2d();
            let ray = camera.ray(film, Vec2::ZERO);
            rays.push(ray);
            let Some(hit) = scene.intersect(&ray) else {
                continue;
            };
            let n = if hit.ng.dot(ray.d) < 0.0 {
                hit.ng
            } else {
                -hit.ng
            };
            let w = Frame::from_normal(n).to_world(square_to_cosine_hemisphere(sampler.next_2d()));
            continuation.push(hit.spawn_ray(w));
            hits.push(hit);
        }
    }
    for ray in &continuation {
        if let Some(hit) = scene.intersect(ray) {
            hits.push(hit);
        }
    }
    rays.extend(continuation);
    let cut = rays
        .iter()
        .map(|r| {
            let t = scene.intersect(r).map_or(1e3, |h| h.t);
            Ray {
                t_max: t * 1.5 * sampler.next_1d(),
                ..*r
            }
        })
        .collect();
    let shadow = hits
        .iter()
        .map(|hit| {
            let k = lights[(sampler.next_1d() * lights.len() as f32) as usize % lights.len()];
            let sp = scene.prims[k].shape.sample_area(sampler.next_2d()).value;
            hit.spawn_ray_to(&LightPoint {
                p: sp.p,
                n: sp.n,
                error: sp.error,
            })
        })
        .collect();
    RaySet { rays, cut, shadow }
}

fn bench_scene<M: Measurement>(c: &mut Criterion<M>, name: &str, scene: &Scene) {
    let set = ray_set(scene);
    let mut group = c.benchmark_group(name);
    group
        .sample_size(20)
        .warm_up_time(Duration::from_secs(2))
        .measurement_time(Duration::from_secs(6));
    group.throughput(Throughput::Elements(set.rays.len() as u64));
    group.bench_function(BenchmarkId::new("closest", set.rays.len()), |b| {
        b.iter(|| {
            let mut hits = 0u32;
            for r in &set.rays {
                hits += scene.intersect(black_box(r)).is_some() as u32;
            }
            hits
        })
    });
    group.bench_function(BenchmarkId::new("any-hit", set.cut.len()), |b| {
        b.iter(|| {
            let mut blocked = 0u32;
            for r in &set.cut {
                blocked += scene.occluded(black_box(r)) as u32;
            }
            blocked
        })
    });
    group.throughput(Throughput::Elements(set.shadow.len() as u64));
    group.bench_function(BenchmarkId::new("shadow", set.shadow.len()), |b| {
        b.iter(|| {
            let mut blocked = 0u32;
            for r in &set.shadow {
                blocked += scene.occluded(black_box(r)) as u32;
            }
            blocked
        })
    });
    group.finish();
}

fn rays<M: Measurement>(c: &mut Criterion<M>) {
    let cornell = builtin::cornell();
    bench_scene(c, "cornell", &cornell);
    for (name, rings) in [("sphere-mesh", 256), ("mesh-1m", 708)] {
        let mesh = builtin::cornell_sphere_mesh(name, rings);
        println!(
            "{name}: {} primitives, {} BVH nodes",
            mesh.prims.len(),
            mesh.bvh_nodes()
        );
        bench_scene(c, name, &mesh);
        if name == "mesh-1m" {
            bench_build(c, &mesh);
        }
    }
}

/// `Bvh::build` over the boxes of `scene`'s primitives.
fn bench_build<M: Measurement>(c: &mut Criterion<M>, scene: &Scene) {
    let boxes: Vec<Aabb> = scene.prims.iter().map(|p| p.shape.bounds()).collect();
    let mut group = c.benchmark_group("bvh-build");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(20));
    group.throughput(Throughput::Elements(boxes.len() as u64));
    group.bench_function(BenchmarkId::new("mesh-1m", boxes.len()), |b| {
        b.iter(|| Bvh::build(black_box(&boxes)).node_count())
    });
    group.finish();
}

/// The calling thread's on-CPU time in nanoseconds, if the kernel reports it.
fn thread_cpu_ns() -> Option<u64> {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()?
        .split_whitespace()
        .next()?
        .parse()
        .ok()
}

/// Criterion measurement of the benchmark thread's on-CPU time.
struct OnCpuTime;

static WALL: WallTime = WallTime;

impl Measurement for OnCpuTime {
    type Intermediate = u64;
    type Value = Duration;

    fn start(&self) -> u64 {
        thread_cpu_ns().expect("checked before use")
    }
    fn end(&self, start: u64) -> Duration {
        Duration::from_nanos(thread_cpu_ns().expect("checked before use") - start)
    }
    fn add(&self, a: &Duration, b: &Duration) -> Duration {
        *a + *b
    }
    fn zero(&self) -> Duration {
        Duration::ZERO
    }
    fn to_f64(&self, v: &Duration) -> f64 {
        v.as_nanos() as f64
    }
    fn formatter(&self) -> &dyn ValueFormatter {
        WALL.formatter()
    }
}

fn main() {
    if thread_cpu_ns().is_some() && std::env::var_os("PT_BENCH_WALL").is_none() {
        let mut c = Criterion::default()
            .with_measurement(OnCpuTime)
            .configure_from_args();
        rays(&mut c);
        c.final_summary();
    } else {
        let mut c = Criterion::default().configure_from_args();
        rays(&mut c);
        c.final_summary();
    }
}
