//! Bounding volume hierarchy: binned SAH build, flat node array, ordered traversal.

use crate::aabb::Aabb;
use crate::ray::{Ray, gamma};
use glam::Vec3;
use std::mem::MaybeUninit;

/// One BVH node, 32 bytes.
///
/// An interior node's first child is the next node in the array and its second child is at
/// `offset`; a leaf holds `count > 0` primitives starting at `offset`.
#[derive(Clone, Copy, Debug)]
#[repr(C, align(32))]
struct Node {
    min: Vec3,
    offset: u32,
    max: Vec3,
    count: u32,
}

/// A bounding volume hierarchy over primitives given by their boxes.
///
/// The primitives are identified by index in the order returned by [`Bvh::order`]: callers
/// store their primitives in that order so leaves address contiguous ranges.
#[derive(Clone, Debug, Default)]
pub struct Bvh {
    nodes: Vec<Node>,
    order: Vec<u32>,
}

/// Number of SAH bins per axis.
const BINS: usize = 16;
/// Leaves never hold more primitives than this.
const MAX_LEAF: usize = 8;
/// Relative cost of one box test against one primitive test.
const TRAVERSAL_COST: f32 = 1.0;
/// Traversal stack depth; a binned SAH tree over `2^32` primitives stays far below it.
const STACK: usize = 64;

struct BuildPrim {
    bounds: Aabb,
    centroid: Vec3,
    index: u32,
}

impl Bvh {
    /// Builds a BVH over primitives with the given bounding boxes.
    pub fn build(bounds: &[Aabb]) -> Self {
        let mut prims: Vec<BuildPrim> = bounds
            .iter()
            .enumerate()
            .map(|(i, b)| BuildPrim {
                bounds: *b,
                centroid: b.center(),
                index: i as u32,
            })
            .collect();
        let mut nodes = Vec::with_capacity(2 * prims.len().max(1));
        if prims.is_empty() {
            nodes.push(Node {
                min: Vec3::splat(f32::INFINITY),
                offset: 0,
                max: Vec3::splat(f32::NEG_INFINITY),
                count: 0,
            });
            return Bvh {
                nodes,
                order: Vec::new(),
            };
        }
        build_node(&mut nodes, &mut prims, 0);
        let order = prims.iter().map(|p| p.index).collect();
        Bvh { nodes, order }
    }

    /// The primitive order of the leaves: `order()[k]` is the input index of the primitive
    /// the traversal calls `k`.
    pub fn order(&self) -> &[u32] {
        &self.order
    }

    /// Number of nodes.
    pub fn node_count(&self) -> usize {
        self.nodes.len()
    }

    /// Bounds of everything in the tree.
    pub fn bounds(&self) -> Aabb {
        Aabb {
            min: self.nodes[0].min,
            max: self.nodes[0].max,
        }
    }

    /// Visits, front to back, the primitives whose leaf boxes `ray` crosses before
    /// `ray.t_max`.
    ///
    /// `test(k, ray)` intersects primitive `k` (in [`Bvh::order`] order) and returns true on a
    /// hit; for a closest-hit query it also shrinks `ray.t_max` to the hit distance. When
    /// `any_hit` is set the traversal stops at the first hit (shadow rays).
    ///
    /// Returns true if any test returned true.
    #[inline]
    pub fn traverse<F: FnMut(usize, &mut Ray) -> bool>(
        &self,
        ray: &mut Ray,
        any_hit: bool,
        mut test: F,
    ) -> bool {
        if self.order.is_empty() {
            return false;
        }
        let rd = RayData::new(ray);
        // Uninitialised: zeroing 512 bytes was a `memset` per ray, 2% of a Cornell-box render's
        // instructions (callgrind).
        let mut stack = [MaybeUninit::<(u32, f32)>::uninit(); STACK];
        let mut sp = 0usize;
        let mut found = false;
        let root = &self.nodes[0];
        if slab(root, &rd, ray.t_max) == f32::INFINITY {
            return false;
        }
        let mut current = 0usize;
        loop {
            let node = &self.nodes[current];
            if node.count > 0 {
                let first = node.offset as usize;
                for k in first..first + node.count as usize {
                    if test(k, ray) {
                        found = true;
                        if any_hit {
                            return true;
                        }
                    }
                }
            } else {
                let (a, b) = (current + 1, node.offset as usize);
                let ta = slab(&self.nodes[a], &rd, ray.t_max);
                let tb = slab(&self.nodes[b], &rd, ray.t_max);
                let (near, t_near, far, t_far) = if ta <= tb {
                    (a, ta, b, tb)
                } else {
                    (b, tb, a, ta)
                };
                if t_near != f32::INFINITY {
                    if t_far != f32::INFINITY {
                        stack[sp].write((far as u32, t_far));
                        sp += 1;
                    }
                    current = near;
                    continue;
                }
            }
            // Pop the next node that can still hold a closer hit.
            loop {
                if sp == 0 {
                    return found;
                }
                sp -= 1;
                // SAFETY: every entry below `sp` was written by the push above before `sp`
                // passed it.
                let (n, t) = unsafe { stack[sp].assume_init() };
                if t < ray.t_max {
                    current = n as usize;
                    break;
                }
            }
        }
    }
}

/// What the slab test needs of a ray, computed once per traversal.
struct RayData {
    o: Vec3,
    /// `1 / d`, with `+inf` for both `+0` and `-0` components (see [`slab`]).
    inv_d: Vec3,
}

impl RayData {
    #[inline(always)]
    fn new(ray: &Ray) -> Self {
        let d = ray.d;
        let inv = |x: f32| if x == 0.0 { f32::INFINITY } else { 1.0 / x };
        RayData {
            o: ray.o,
            inv_d: Vec3::new(inv(d.x), inv(d.y), inv(d.z)),
        }
    }
}

/// Shrinks the entry distance of a box so that rounding cannot cull a primitive hit lying on
/// the box's face.
///
/// The entry distance is off by at most `gamma(3)` (reciprocal, subtraction, product), and
/// Moeller-Trumbore's `t` for an axis-aligned triangle or parallelogram (whose box is flat,
/// so every hit lies on the box face) by at most `gamma(7)`; shrinking by twice their sum keeps
/// the entry at or below the hit there. (Found by `tests/bvh.rs`: a Cornell-box camera ray
/// with `t_max` one ulp past its hit on the light was reported unoccluded, the hit being 2 ulps
/// before the light box's computed entry.)
const ENTER_SHRINK: f32 = 1.0 - 2.0 * gamma(10);
/// Widens the exit distance of a box by the rounding of its computation (pbrt's bound).
const EXIT_GROW: f32 = 1.0 + 2.0 * gamma(3);

/// `a < b ? a : b`: the second operand when either is NaN (one `minss` on x86).
#[inline(always)]
fn min_or_second(a: f32, b: f32) -> f32 {
    if a < b { a } else { b }
}

/// `a > b ? a : b`: the second operand when either is NaN (one `maxss` on x86).
#[inline(always)]
fn max_or_second(a: f32, b: f32) -> f32 {
    if a > b { a } else { b }
}

/// Entry distance of the ray into the node's box, or infinity if it misses before `t_max`.
///
/// A direction component of `±0` has reciprocal `+inf`; an origin exactly on that axis's
/// `min` (`max`) plane then gives `t0 = 0 * inf = NaN` (`t1 = NaN`), and the other plane `+inf`
/// (`-inf`). The operand order below turns the NaN into "no constraint": `near` is NaN or
/// `-inf`, `far` is `+inf` or NaN, and the reductions, which keep their accumulator when the
/// comparison fails, drop the NaNs. So a ray running inside a box face stays inside the
/// closed box (`tests/bvh.rs` checks this for `d.x = ±0`).
#[inline(always)]
fn slab(node: &Node, rd: &RayData, t_max: f32) -> f32 {
    let t0 = (node.min - rd.o) * rd.inv_d;
    let t1 = (node.max - rd.o) * rd.inv_d;
    let (mut t_enter, mut t_exit) = (0.0f32, f32::INFINITY);
    for axis in 0..3 {
        let near = min_or_second(t1[axis], t0[axis]);
        let far = max_or_second(t0[axis], t1[axis]);
        t_enter = max_or_second(near, t_enter);
        t_exit = min_or_second(far, t_exit);
    }
    let t_enter = t_enter * ENTER_SHRINK;
    if t_enter <= t_exit * EXIT_GROW && t_enter < t_max {
        t_enter
    } else {
        f32::INFINITY
    }
}

fn build_node(nodes: &mut Vec<Node>, prims: &mut [BuildPrim], first: usize) -> usize {
    let bounds = prims.iter().fold(Aabb::EMPTY, |b, p| b.union(p.bounds));
    let index = nodes.len();
    nodes.push(Node {
        min: bounds.min,
        offset: first as u32,
        max: bounds.max,
        count: prims.len() as u32,
    });
    let n = prims.len();
    if n <= 2 {
        return index;
    }
    let centroids = prims.iter().fold(Aabb::EMPTY, |b, p| b.grow(p.centroid));
    let split = best_split(prims, &bounds, &centroids);
    let mid = match split {
        Some((axis, pos, cost)) if cost < n as f32 || n > MAX_LEAF => {
            let mid = partition(prims, |p| p.centroid[axis] < pos);
            if mid == 0 || mid == n { n / 2 } else { mid }
        }
        // All centroids coincide: any split is as good as another.
        None if n > MAX_LEAF => n / 2,
        _ => return index,
    };
    let (left, right) = prims.split_at_mut(mid);
    build_node(nodes, left, first);
    let second = build_node(nodes, right, first + mid);
    nodes[index].offset = second as u32;
    nodes[index].count = 0;
    index
}

/// The cheapest binned SAH split: (axis, centroid threshold, cost in primitive tests).
fn best_split(prims: &[BuildPrim], bounds: &Aabb, centroids: &Aabb) -> Option<(usize, f32, f32)> {
    let extent = centroids.extent();
    let area = bounds.surface_area().max(f32::MIN_POSITIVE);
    let mut best: Option<(usize, f32, f32)> = None;
    for axis in 0..3 {
        if extent[axis] <= 0.0 {
            continue;
        }
        let lo = centroids.min[axis];
        let scale = BINS as f32 / extent[axis];
        let mut bins = [(Aabb::EMPTY, 0u32); BINS];
        for p in prims {
            let b = (((p.centroid[axis] - lo) * scale) as usize).min(BINS - 1);
            bins[b].0 = bins[b].0.union(p.bounds);
            bins[b].1 += 1;
        }
        // Sweep from the right to get suffix areas and counts.
        let mut right_area = [0.0f32; BINS];
        let mut right_count = [0u32; BINS];
        let (mut acc, mut cnt) = (Aabb::EMPTY, 0);
        for i in (1..BINS).rev() {
            acc = acc.union(bins[i].0);
            cnt += bins[i].1;
            right_area[i] = acc.surface_area();
            right_count[i] = cnt;
        }
        let (mut acc, mut cnt) = (Aabb::EMPTY, 0);
        for i in 0..BINS - 1 {
            acc = acc.union(bins[i].0);
            cnt += bins[i].1;
            if cnt == 0 || right_count[i + 1] == 0 {
                continue;
            }
            let cost = TRAVERSAL_COST
                + (acc.surface_area() * cnt as f32 + right_area[i + 1] * right_count[i + 1] as f32)
                    / area;
            if best.is_none_or(|(_, _, c)| cost < c) {
                best = Some((axis, lo + (i + 1) as f32 / scale, cost));
            }
        }
    }
    best
}

/// Moves the elements satisfying `pred` to the front; returns how many there are.
fn partition<T>(v: &mut [T], pred: impl Fn(&T) -> bool) -> usize {
    let mut i = 0;
    for j in 0..v.len() {
        if pred(&v[j]) {
            v.swap(i, j);
            i += 1;
        }
    }
    i
}
