//! A flat primitive list for tiny scenes: at most four chunks of [`LANES`] planar primitives,
//! each tested all at once, behind one 4-wide box test.
//!
//! A tree pays for itself when it lets a ray skip most primitives. The Cornell box's 18
//! parallelograms are mostly walls spanning the whole box, so a BVH over them culls little and
//! a ray visits most of its nodes, each a box test; a scan without boxes does less. The planar
//! primitives are stored as structures of arrays, [`LANES`] shapes per `Chunk`, and the
//! Moeller-Trumbore test runs on all lanes of a chunk without branches, which the compiler
//! turns into SIMD instructions (SSE on any x86-64, no `unsafe`). Each lane computes exactly
//! what [`Shape::intersect`] computes for its shape, operation for operation (no fused
//! multiply-adds), so the `t`, `u` and `v` it finds are bit-identical to the scalar test's.
//! The chunks are runs of the BVH's primitive order chosen so that their boxes are small
//! (`partition`); a ray tests only the chunks whose boxes it enters (the BVH's slab test,
//! all four boxes at once), which on the Cornell box is 1.5 chunks a closest-hit ray instead
//! of 3. Spheres are tested one at a time. Where the CPU has AVX (detected at run time) the
//! scan written for it in `avx` runs instead, eight lanes per instruction.

use crate::aabb::Aabb;
use crate::bvh::{RayData, WIDTH, slab4};
use crate::ray::Ray;
use crate::shape::{Shape, ShapeHit, T_NUM_MIN, is_degenerate};
use glam::{Vec2, Vec3};

#[cfg(target_arch = "x86_64")]
mod avx;

/// Primitives per chunk: eight lanes are two SSE or one AVX register.
pub const LANES: usize = 8;

/// Scenes with at most this many primitives are scanned instead of traversing a BVH.
///
/// On the Cornell box (18 primitives, then in 3 chunks) the AVX scan, with the shape constants
/// the scene precomputes, took a render's instructions per ray from 1723 to 1345 (callgrind,
/// `russian-roulette` at 64 x 64, 16 spp); the SSE scan alone was no faster than the BVH. The
/// bound of 4 chunks (the lanes of one box test) is a judgement, not a measured crossover.
pub const MAX_PRIMS: usize = 32;

// Every primitive of a flat list fits its chunks.
const _: () = assert!(MAX_PRIMS <= WIDTH * LANES);

/// `LANES` planar primitives as structures of arrays.
#[derive(Clone, Debug)]
struct Chunk {
    /// Corner `p0`, per axis.
    p0: [[f32; LANES]; 3],
    /// Edge `e1`, per axis.
    e1: [[f32; LANES]; 3],
    /// Edge `e2`, per axis.
    e2: [[f32; LANES]; 3],
    /// The largest `u + v` of a hit: 1 for a triangle, infinity for a parallelogram (whose
    /// `u, v` in `[0, 1]` is all it asks).
    uv_sum_max: [f32; LANES],
    /// The `t` a hit must exceed: 0, or infinity for a lane that cannot be hit (padding, and
    /// degenerate shapes, which [`Shape::intersect`] never reports). Floats rather than flags
    /// so that the test stays in vector registers.
    t_min: [f32; LANES],
    /// Primitive index of each lane.
    prim: [u32; LANES],
}

/// The primitives of a tiny scene, for a linear scan.
#[derive(Clone, Debug)]
pub struct FlatList {
    /// At most [`WIDTH`] chunks.
    chunks: Vec<Chunk>,
    /// The chunks' bounding boxes, one per lane (`+inf` for a lane without a chunk): a ray
    /// tests the chunks whose boxes it enters.
    bounds: ChunkBounds,
    /// The spheres, with their primitive indices.
    spheres: Vec<(u32, Shape)>,
    /// Whether the CPU has AVX, so the scan can run eight lanes per instruction.
    avx: bool,
}

/// The result of one chunk's test: per lane, `t` (infinity for a miss) and the surface
/// coordinates.
struct LaneHits {
    t: [f32; LANES],
    u: [f32; LANES],
    v: [f32; LANES],
}

impl FlatList {
    /// The list of `shapes`, primitive `k` being `shapes[k]`.
    ///
    /// # Panics
    /// If more than [`MAX_PRIMS`] of the shapes are planar (four chunks of [`LANES`]).
    pub fn new(shapes: &[Shape]) -> Self {
        let mut planar = Vec::new();
        let mut spheres = Vec::new();
        for (k, s) in shapes.iter().enumerate() {
            match *s {
                Shape::Triangle { p0, e1, e2 } => planar.push((k as u32, p0, e1, e2, true)),
                Shape::Parallelogram { p0, e1, e2 } => planar.push((k as u32, p0, e1, e2, false)),
                Shape::Sphere { .. } => spheres.push((k as u32, *s)),
            }
        }
        let boxes: Vec<Aabb> = planar
            .iter()
            .map(|p| shapes[p.0 as usize].bounds())
            .collect();
        let runs = partition(&boxes);
        let mut bounds = ChunkBounds {
            min: [[f32::INFINITY; WIDTH]; 3],
            max: [[f32::INFINITY; WIDTH]; 3],
        };
        for (lane, run) in runs.iter().enumerate() {
            let b = union(&boxes[run.clone()]);
            for axis in 0..3 {
                bounds.min[axis][lane] = b.min[axis];
                bounds.max[axis][lane] = b.max[axis];
            }
        }
        let chunks = runs
            .iter()
            .map(|run| {
                let group = &planar[run.clone()];
                let mut c = Chunk {
                    p0: [[0.0; LANES]; 3],
                    e1: [[0.0; LANES]; 3],
                    e2: [[0.0; LANES]; 3],
                    uv_sum_max: [f32::INFINITY; LANES],
                    t_min: [f32::INFINITY; LANES],
                    prim: [0; LANES],
                };
                for (i, &(k, p0, e1, e2, triangle)) in group.iter().enumerate() {
                    for axis in 0..3 {
                        c.p0[axis][i] = p0[axis];
                        c.e1[axis][i] = e1[axis];
                        c.e2[axis][i] = e2[axis];
                    }
                    c.uv_sum_max[i] = if triangle { 1.0 } else { f32::INFINITY };
                    c.t_min[i] = if is_degenerate(e1, e2) {
                        f32::INFINITY
                    } else {
                        0.0
                    };
                    c.prim[i] = k;
                }
                c
            })
            .collect();
        FlatList {
            chunks,
            bounds,
            spheres,
            avx: has_avx(),
        }
    }

    /// The closest hit of `ray`: the primitive index and the hit. Of equally distant hits,
    /// the first planar one in primitive order wins, then the first sphere.
    #[inline]
    pub fn intersect(&self, ray: &Ray) -> Option<(usize, ShapeHit)> {
        #[cfg(target_arch = "x86_64")]
        if self.avx {
            // SAFETY: `avx` is set only where the CPU reports AVX (`FlatList::new`).
            return unsafe { avx::intersect(self, ray) };
        }
        self.intersect_lanes(ray)
    }

    /// Whether anything is hit by `ray` before `ray.t_max`.
    #[inline]
    pub fn occluded(&self, ray: &Ray) -> bool {
        #[cfg(target_arch = "x86_64")]
        if self.avx {
            // SAFETY: `avx` is set only where the CPU reports AVX (`FlatList::new`).
            return unsafe { avx::occluded(self, ray) };
        }
        self.occluded_lanes(ray)
    }

    #[inline(always)]
    fn intersect_lanes(&self, ray: &Ray) -> Option<(usize, ShapeHit)> {
        let mut t_max = ray.t_max;
        let mut best: Option<(usize, ShapeHit)> = None;
        let enter = self.bounds.enter(ray);
        for (c, _) in self
            .chunks
            .iter()
            .zip(enter)
            .filter(|(_, t)| *t < f32::INFINITY)
        {
            let h = c.test(ray, t_max);
            let nearest =
                h.t.iter()
                    .fold(f32::INFINITY, |a, &t| if t < a { t } else { a });
            if nearest < t_max {
                // The first lane at the minimum, as a lane-by-lane `t < t_max` scan finds it.
                let i = h.t.iter().position(|&t| t == nearest).unwrap_or(0);
                t_max = nearest;
                best = Some((
                    c.prim[i] as usize,
                    ShapeHit {
                        t: nearest,
                        uv: Vec2::new(h.u[i], h.v[i]),
                    },
                ));
            }
        }
        self.nearest_sphere(ray, t_max, best)
    }

    /// `best`, the nearest planar hit if any (at `t_max`, else `t_max` is the ray's), or a
    /// nearer sphere hit.
    #[inline(always)]
    fn nearest_sphere(
        &self,
        ray: &Ray,
        mut t_max: f32,
        mut best: Option<(usize, ShapeHit)>,
    ) -> Option<(usize, ShapeHit)> {
        for &(k, sphere) in &self.spheres {
            let r = Ray { t_max, ..*ray };
            if let Some(h) = sphere.intersect(&r) {
                t_max = h.t;
                best = Some((k as usize, h));
            }
        }
        best
    }

    #[inline(always)]
    fn occluded_lanes(&self, ray: &Ray) -> bool {
        let enter = self.bounds.enter(ray);
        self.chunks.iter().zip(enter).any(|(c, t)| {
            t < f32::INFINITY && c.test(ray, ray.t_max).t.iter().any(|&t| t < f32::INFINITY)
        }) || self.any_sphere(ray)
    }

    /// Whether `ray` hits a sphere before `ray.t_max`.
    #[inline(always)]
    fn any_sphere(&self, ray: &Ray) -> bool {
        self.spheres
            .iter()
            .any(|(_, sphere)| sphere.intersect(ray).is_some())
    }
}

/// The boxes of up to [`WIDTH`] chunks as structures of arrays, for one 4-wide slab test.
#[derive(Clone, Debug)]
struct ChunkBounds {
    min: [[f32; WIDTH]; 3],
    max: [[f32; WIDTH]; 3],
}

impl ChunkBounds {
    /// Per chunk, the distance at which `ray` enters its box, infinity if it misses it (or
    /// enters after `t_max`): the BVH's slab test, which never culls a hit on the box.
    #[inline(always)]
    fn enter(&self, ray: &Ray) -> [f32; WIDTH] {
        slab4(&self.min, &self.max, &RayData::new(ray), ray.t_max)
    }
}

/// The union of `boxes`.
fn union(boxes: &[Aabb]) -> Aabb {
    boxes.iter().fold(Aabb::EMPTY, |a, b| a.union(*b))
}

/// Splits primitives in BVH order, given by their `boxes`, into at most [`WIDTH`]
/// consecutive runs of at most [`LANES`] (there are at most `WIDTH * LANES`), such that the
/// runs' boxes have the least total surface area: a ray tests a chunk only if it enters its
/// box, which a ray through the scene does with probability about proportional to the box's
/// area. The Cornell box's 18 parallelograms come in BVH order as the left wall, the tall
/// box, then the other walls, the light and the short box; three runs of eight put walls and
/// boxes together, and every ray tested all three chunks; split by area, the walls, the tall
/// box and the short box each get a chunk of their own, which most rays skip.
fn partition(boxes: &[Aabb]) -> Vec<std::ops::Range<usize>> {
    let n = boxes.len();
    assert!(n <= WIDTH * LANES, "{n} planar primitives for a flat list");
    // cost[c][i]: the least total area covering the first `i` boxes with `c` runs, and the
    // start of the last run.
    let mut cost = vec![vec![(f32::INFINITY, 0); n + 1]; WIDTH + 1];
    cost[0][0] = (0.0, 0);
    for c in 1..=WIDTH {
        for i in 1..=n {
            for start in i.saturating_sub(LANES)..i {
                let before = cost[c - 1][start].0;
                let total = before + union(&boxes[start..i]).surface_area();
                if total < cost[c][i].0 {
                    cost[c][i] = (total, start);
                }
            }
        }
    }
    let Some(mut c) = (0..=WIDTH).min_by(|&a, &b| cost[a][n].0.total_cmp(&cost[b][n].0)) else {
        return Vec::new();
    };
    let mut runs = Vec::new();
    let mut end = n;
    while c > 0 && end > 0 {
        let start = cost[c][end].1;
        runs.push(start..end);
        end = start;
        c -= 1;
    }
    runs.reverse();
    runs
}

/// Whether the CPU supports AVX (detected at run time; false off x86-64).
fn has_avx() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

impl Chunk {
    /// Moeller-Trumbore on every lane (`shape::intersect_planar` lane by lane): `t` of the hit
    /// with `0 < t < t_max`, or infinity.
    #[inline(always)]
    #[expect(
        clippy::manual_range_contains,
        reason = "plain comparisons joined by `&` keep the lanes branch-free"
    )]
    fn test(&self, ray: &Ray, t_max: f32) -> LaneHits {
        let (o, d) = (ray.o, ray.d);
        let mut out = LaneHits {
            t: [f32::INFINITY; LANES],
            u: [0.0; LANES],
            v: [0.0; LANES],
        };
        for i in 0..LANES {
            let p0 = Vec3::new(self.p0[0][i], self.p0[1][i], self.p0[2][i]);
            let e1 = Vec3::new(self.e1[0][i], self.e1[1][i], self.e1[2][i]);
            let e2 = Vec3::new(self.e2[0][i], self.e2[1][i], self.e2[2][i]);
            let pvec = d.cross(e2);
            let det = e1.dot(pvec);
            let abs_det = det.abs();
            let inv_det = 1.0 / det;
            let tvec = o - p0;
            let u = tvec.dot(pvec) * inv_det;
            let qvec = tvec.cross(e1);
            let v = d.dot(qvec) * inv_det;
            let t_num = e2.dot(qvec);
            let t = t_num * inv_det;
            // The conditions of `intersect_planar`, combined without branches; `&` (not
            // `&&`) keeps them branch-free.
            let hit = (abs_det >= f32::MIN_POSITIVE)
                & (abs_det < f32::INFINITY)
                & (u >= 0.0)
                & (u <= 1.0)
                & (v >= 0.0)
                & (v <= 1.0)
                & (u + v <= self.uv_sum_max[i])
                & (t_num.abs() >= T_NUM_MIN)
                & (t > self.t_min[i])
                & (t < t_max);
            out.t[i] = if hit { t } else { f32::INFINITY };
            out.u[i] = u;
            out.v[i] = v;
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampler::Sampler;

    /// The closest hit by testing every shape in order (ties to the first).
    fn brute_force(shapes: &[Shape], ray: &Ray) -> Option<(usize, ShapeHit)> {
        let mut r = *ray;
        let mut best = None;
        for (k, s) in shapes.iter().enumerate() {
            if let Some(h) = s.intersect(&r) {
                r.t_max = h.t;
                best = Some((k, h));
            }
        }
        best
    }

    /// Both compiled versions of the scan (the portable one and, where the CPU has it, the
    /// AVX one) find bit for bit the hits and occlusions of `Shape::intersect` on 20 000 rays
    /// through a random mix of 21 triangles, parallelograms and spheres (2 chunks, one
    /// partly padded) plus a degenerate parallelogram.
    #[test]
    fn the_scan_is_the_scalar_test_lane_by_lane() {
        let mut s = Sampler::new(11, 0, 0);
        let mut v = |scale: f32| (Vec3::new(s.next_1d(), s.next_1d(), s.next_1d()) - 0.5) * scale;
        let mut shapes: Vec<Shape> = (0..21)
            .map(|k| match k % 3 {
                0 => Shape::Triangle {
                    p0: v(4.0),
                    e1: v(3.0),
                    e2: v(3.0),
                },
                1 => Shape::Parallelogram {
                    p0: v(4.0),
                    e1: v(3.0),
                    e2: v(3.0),
                },
                _ => Shape::Sphere {
                    center: v(4.0),
                    radius: 0.3,
                },
            })
            .collect();
        shapes.push(Shape::Parallelogram {
            p0: Vec3::ZERO,
            e1: Vec3::X,
            e2: Vec3::X * 2.0,
        });
        let list = FlatList::new(&shapes);
        for _ in 0..20_000 {
            let o = v(8.0);
            let d = v(2.0);
            let t_max = if v(1.0).x > 0.0 { f32::INFINITY } else { 6.0 };
            let ray = Ray { o, d, t_max };
            let expected = brute_force(&shapes, &ray);
            let bits = |h: Option<(usize, ShapeHit)>| {
                h.map(|(k, h)| (k, h.t.to_bits(), h.uv.x.to_bits(), h.uv.y.to_bits()))
            };
            assert_eq!(bits(list.intersect_lanes(&ray)), bits(expected), "{ray:?}");
            assert_eq!(list.occluded_lanes(&ray), expected.is_some(), "{ray:?}");
            assert_eq!(bits(list.intersect(&ray)), bits(expected), "{ray:?}");
            assert_eq!(list.occluded(&ray), expected.is_some(), "{ray:?}");
        }
    }

    /// Two clusters of unit boxes far apart, six boxes each, in order: one run per cluster
    /// (not the 8 + 4 that fill chunks), since a box around both would be huge.
    #[test]
    fn partition_keeps_clusters_apart() {
        let unit = |x: f32| Aabb {
            min: Vec3::new(x, 0.0, 0.0),
            max: Vec3::new(x + 1.0, 1.0, 1.0),
        };
        let boxes: Vec<Aabb> = (0..6)
            .map(|i| unit(i as f32 * 0.1))
            .chain((0..6).map(|i| unit(100.0 + i as f32 * 0.1)))
            .collect();
        assert_eq!(partition(&boxes), vec![0..6, 6..12]);
        assert_eq!(partition(&[]), Vec::<std::ops::Range<usize>>::new());
        let many: Vec<Aabb> = (0..32).map(|i| unit(i as f32)).collect();
        let runs = partition(&many);
        assert!(
            runs.len() <= WIDTH && runs.iter().all(|r| r.len() <= LANES),
            "{runs:?}"
        );
        assert_eq!(runs.iter().map(|r| r.len()).sum::<usize>(), 32);
    }

    /// The AVX slab test of the chunk boxes is the portable one (`bvh::slab4`), bit for bit,
    /// on 20 000 rays, axis-parallel ones among them.
    #[cfg(target_arch = "x86_64")]
    #[test]
    fn the_avx_box_test_is_the_portable_one() {
        if !has_avx() {
            return;
        }
        let mut s = Sampler::new(5, 0, 0);
        let mut v = |scale: f32| (Vec3::new(s.next_1d(), s.next_1d(), s.next_1d()) - 0.5) * scale;
        let mut bounds = ChunkBounds {
            min: [[f32::INFINITY; WIDTH]; 3],
            max: [[f32::INFINITY; WIDTH]; 3],
        };
        for lane in 0..3 {
            let (a, b) = (v(4.0), v(4.0));
            let b = if lane == 2 {
                Vec3::new(b.x, a.y, b.z)
            } else {
                b
            };
            for axis in 0..3 {
                bounds.min[axis][lane] = a[axis].min(b[axis]);
                bounds.max[axis][lane] = a[axis].max(b[axis]);
            }
        }
        for i in 0..20_000 {
            let o = v(8.0);
            let mut d = v(2.0);
            if i % 4 == 0 {
                d[i / 4 % 3] = if i % 8 == 0 { 0.0 } else { -0.0 };
            }
            let t_max = if i % 3 == 0 { 2.0 } else { f32::INFINITY };
            let ray = Ray { o, d, t_max };
            let portable = bounds.enter(&ray);
            let mask = (0..WIDTH).fold(0, |m, k| m | (i32::from(portable[k] < f32::INFINITY) << k));
            // SAFETY: the CPU has AVX (checked above).
            assert_eq!(unsafe { avx::entered(&bounds, &ray) }, mask, "{ray:?}");
        }
    }
}
