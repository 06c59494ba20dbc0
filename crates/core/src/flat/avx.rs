//! The scan written for AVX: one chunk per 256-bit register, with the reductions across
//! lanes and chunks kept in registers.
//!
//! The compiler vectorises [`Chunk::test`](super::Chunk) well, but not what follows it: it
//! took the minimum of a chunk's eight `t` one lane at a time and searched for the lane,
//! per chunk, and a lane-by-lane blend across chunks it did not vectorise at all. Here each
//! operation of the lane test is the one `Shape::intersect` performs, in its order (no fused
//! multiply-adds), so the hits stay bit-identical to the scalar test's; the closest hit is
//! kept per lane across the chunks and reduced across the lanes once. Chunks whose boxes the
//! ray misses are skipped, as in the portable scan.

use super::{Chunk, ChunkBounds, FlatList, LANES};
use crate::bvh::{ENTER_SHRINK, EXIT_GROW};
use crate::ray::Ray;
use crate::shape::{ShapeHit, T_NUM_MIN};
use glam::Vec2;
use std::arch::x86_64::*;

/// The ray's origin and direction, one component per register, every lane alike.
struct RayLanes {
    o: [__m256; 3],
    d: [__m256; 3],
}

impl RayLanes {
    #[inline]
    #[target_feature(enable = "avx")]
    fn new(ray: &Ray) -> Self {
        RayLanes {
            o: [ray.o.x, ray.o.y, ray.o.z].map(|x| _mm256_set1_ps(x)),
            d: [ray.d.x, ray.d.y, ray.d.z].map(|x| _mm256_set1_ps(x)),
        }
    }
}

/// One chunk's lane test: the mask of lanes hit with `t < t_max`, and `t`, `u`, `v` of every
/// lane (meaningful where the mask is set).
struct ChunkHits {
    hit: __m256,
    t: __m256,
    u: __m256,
    v: __m256,
}

/// Eight floats from an array.
#[inline]
#[target_feature(enable = "avx")]
fn load(a: &[f32; LANES]) -> __m256 {
    // SAFETY: `a` holds exactly the eight floats an unaligned 256-bit load reads.
    unsafe { _mm256_loadu_ps(a.as_ptr()) }
}

/// `a.cross(b)` lane by lane, as glam computes it.
#[inline]
#[target_feature(enable = "avx")]
fn cross(a: &[__m256; 3], b: &[__m256; 3]) -> [__m256; 3] {
    let (m, s) = (_mm256_mul_ps, _mm256_sub_ps);
    [
        s(m(a[1], b[2]), m(b[1], a[2])),
        s(m(a[2], b[0]), m(b[2], a[0])),
        s(m(a[0], b[1]), m(b[0], a[1])),
    ]
}

/// `a.dot(b)` lane by lane, as glam computes it: `(x x' + y y') + z z'`.
#[inline]
#[target_feature(enable = "avx")]
fn dot(a: &[__m256; 3], b: &[__m256; 3]) -> __m256 {
    let (m, p) = (_mm256_mul_ps, _mm256_add_ps);
    p(p(m(a[0], b[0]), m(a[1], b[1])), m(a[2], b[2]))
}

/// [`Chunk::test`](super::Chunk) on all eight lanes at once.
#[inline]
#[target_feature(enable = "avx")]
fn test(c: &Chunk, ray: &RayLanes, t_max: __m256) -> ChunkHits {
    let p0 = c.p0.each_ref().map(|a| load(a));
    let e1 = c.e1.each_ref().map(|a| load(a));
    let e2 = c.e2.each_ref().map(|a| load(a));
    let pvec = cross(&ray.d, &e2);
    let det = dot(&e1, &pvec);
    let abs_det = _mm256_and_ps(det, _mm256_castsi256_ps(_mm256_set1_epi32(0x7fff_ffff)));
    let inv_det = _mm256_div_ps(_mm256_set1_ps(1.0), det);
    let tvec = [0, 1, 2].map(|a| _mm256_sub_ps(ray.o[a], p0[a]));
    let u = _mm256_mul_ps(dot(&tvec, &pvec), inv_det);
    let qvec = cross(&tvec, &e1);
    let v = _mm256_mul_ps(dot(&ray.d, &qvec), inv_det);
    let t_num = dot(&e2, &qvec);
    let t = _mm256_mul_ps(t_num, inv_det);
    let abs_t_num = _mm256_and_ps(t_num, _mm256_castsi256_ps(_mm256_set1_epi32(0x7fff_ffff)));
    let (zero, one) = (_mm256_setzero_ps(), _mm256_set1_ps(1.0));
    // The conditions of `intersect_planar`; ordered comparisons are false for NaN, as Rust's.
    let all = [
        _mm256_cmp_ps::<_CMP_GE_OQ>(abs_det, _mm256_set1_ps(f32::MIN_POSITIVE)),
        _mm256_cmp_ps::<_CMP_LT_OQ>(abs_det, _mm256_set1_ps(f32::INFINITY)),
        _mm256_cmp_ps::<_CMP_GE_OQ>(u, zero),
        _mm256_cmp_ps::<_CMP_LE_OQ>(u, one),
        _mm256_cmp_ps::<_CMP_GE_OQ>(v, zero),
        _mm256_cmp_ps::<_CMP_LE_OQ>(v, one),
        _mm256_cmp_ps::<_CMP_LE_OQ>(_mm256_add_ps(u, v), load(&c.uv_sum_max)),
        _mm256_cmp_ps::<_CMP_GE_OQ>(abs_t_num, _mm256_set1_ps(T_NUM_MIN)),
        _mm256_cmp_ps::<_CMP_GT_OQ>(t, load(&c.t_min)),
        _mm256_cmp_ps::<_CMP_LT_OQ>(t, t_max),
    ];
    let hit = all
        .into_iter()
        .reduce(|a, b| _mm256_and_ps(a, b))
        .unwrap_or(zero);
    ChunkHits { hit, t, u, v }
}

/// The smallest lane in every lane (`_mm256_min_ps` takes `a < b ? a : b`; no lane is NaN).
#[inline]
#[target_feature(enable = "avx")]
fn min_across(x: __m256) -> __m256 {
    let x = _mm256_min_ps(x, _mm256_permute2f128_ps::<1>(x, x));
    let x = _mm256_min_ps(x, _mm256_permute_ps::<0b01_00_11_10>(x));
    _mm256_min_ps(x, _mm256_permute_ps::<0b10_11_00_01>(x))
}

/// [`ChunkBounds::enter`] as a bit mask (bit `k`: the ray enters chunk `k`'s box), the four
/// boxes in one 128-bit register per coordinate: `bvh::slab4`'s operations in its order
/// (`_mm_min_ps(a, b)` is its `a < b ? a : b`, `_mm_max_ps` its `a > b ? a : b`). Written
/// out because `slab4` itself compiled to scalar code inside this scan (callgrind, cornell:
/// 487 instructions a closest-hit ray with it, 359 with this).
#[inline]
#[target_feature(enable = "avx")]
pub(super) fn entered(bounds: &ChunkBounds, ray: &Ray) -> i32 {
    // SAFETY: each array holds the four floats an unaligned 128-bit load reads.
    let load = |a: &[f32; 4]| unsafe { _mm_loadu_ps(a.as_ptr()) };
    let zero = _mm_setzero_ps();
    let infinity = _mm_set1_ps(f32::INFINITY);
    let mut t_enter = zero;
    let mut t_exit = infinity;
    for axis in 0..3 {
        let d = _mm_set1_ps(ray.d[axis]);
        // `1 / d`, `+inf` for either zero.
        let inv = _mm_blendv_ps(
            _mm_div_ps(_mm_set1_ps(1.0), d),
            infinity,
            _mm_cmpeq_ps(d, zero),
        );
        let o = _mm_set1_ps(ray.o[axis]);
        let t0 = _mm_mul_ps(_mm_sub_ps(load(&bounds.min[axis]), o), inv);
        let t1 = _mm_mul_ps(_mm_sub_ps(load(&bounds.max[axis]), o), inv);
        let near = _mm_min_ps(t1, t0);
        let far = _mm_max_ps(t0, t1);
        t_enter = _mm_max_ps(near, t_enter);
        t_exit = _mm_min_ps(far, t_exit);
    }
    let enter = _mm_mul_ps(t_enter, _mm_set1_ps(ENTER_SHRINK));
    let inside = _mm_cmple_ps(enter, _mm_mul_ps(t_exit, _mm_set1_ps(EXIT_GROW)));
    let before = _mm_cmplt_ps(enter, _mm_set1_ps(ray.t_max));
    _mm_movemask_ps(_mm_and_ps(inside, before))
}

/// [`FlatList::intersect`] on AVX.
#[target_feature(enable = "avx")]
pub(super) fn intersect(list: &FlatList, ray: &Ray) -> Option<(usize, ShapeHit)> {
    let lanes = RayLanes::new(ray);
    let t_max = _mm256_set1_ps(ray.t_max);
    let infinity = _mm256_set1_ps(f32::INFINITY);
    // Lane by lane, the nearest hit over the chunks (the first chunk at a tie) and its slot
    // `8 chunk + lane` in the planar order, as a float (exact up to 2^24).
    let (mut t, mut u, mut v, mut slot) = (infinity, infinity, infinity, infinity);
    let lane_numbers = _mm256_setr_ps(0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0);
    let entered = entered(&list.bounds, ray);
    for (k, c) in list.chunks.iter().enumerate() {
        if entered & (1 << k) == 0 {
            continue;
        }
        let slots = _mm256_add_ps(lane_numbers, _mm256_set1_ps((k * LANES) as f32));
        let h = test(c, &lanes, t_max);
        let h_t = _mm256_blendv_ps(infinity, h.t, h.hit);
        let nearer = _mm256_cmp_ps::<_CMP_LT_OQ>(h_t, t);
        t = _mm256_blendv_ps(t, h_t, nearer);
        u = _mm256_blendv_ps(u, h.u, nearer);
        v = _mm256_blendv_ps(v, h.v, nearer);
        slot = _mm256_blendv_ps(slot, slots, nearer);
    }
    let nearest = min_across(t);
    let found = _mm256_cvtss_f32(nearest);
    let best = (found < ray.t_max).then(|| {
        // Of the lanes at the minimum, the first slot: the first planar primitive in
        // primitive order, as the scan one chunk at a time finds it.
        let at_min = _mm256_cmp_ps::<_CMP_EQ_OQ>(t, nearest);
        let first = _mm256_cvtss_f32(min_across(_mm256_blendv_ps(infinity, slot, at_min))) as usize;
        let (mut us, mut vs) = ([0.0; LANES], [0.0; LANES]);
        // SAFETY: each array holds the eight floats an unaligned 256-bit store writes.
        unsafe {
            _mm256_storeu_ps(us.as_mut_ptr(), u);
            _mm256_storeu_ps(vs.as_mut_ptr(), v);
        }
        let lane = first % LANES;
        (
            list.chunks[first / LANES].prim[lane] as usize,
            ShapeHit {
                t: found,
                uv: Vec2::new(us[lane], vs[lane]),
            },
        )
    });
    // `found` is infinite without a planar hit.
    let t_max = found.min(ray.t_max);
    list.nearest_sphere(ray, t_max, best)
}

/// [`FlatList::occluded`] on AVX: stops at the first chunk with a hit.
#[target_feature(enable = "avx")]
pub(super) fn occluded(list: &FlatList, ray: &Ray) -> bool {
    let lanes = RayLanes::new(ray);
    let t_max = _mm256_set1_ps(ray.t_max);
    let entered = entered(&list.bounds, ray);
    list.chunks.iter().enumerate().any(|(k, c)| {
        entered & (1 << k) != 0 && _mm256_movemask_ps(test(c, &lanes, t_max).hit) != 0
    }) || list.any_sphere(ray)
}
