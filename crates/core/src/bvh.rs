//! Bounding volume hierarchy: binned SAH build of a binary tree, collapsed into a 4-wide
//! tree whose four child boxes one traversal step tests together.
//!
//! A binary tree tests two boxes per step and visits about twice as many levels as a 4-wide
//! one. The 4-wide node stores its children's boxes as structures of arrays, so the four slab
//! tests run as one set of vector instructions (the compiler's, from plain loops over the
//! lanes; no `unsafe`). On the meshes of `cargo bench -p pt-core --bench rays` (binary and
//! 4-wide runs alternated, twice each, on a loaded 2-core machine) the 4-wide tree traced
//! closest-hit rays 1.46x as fast on `mesh-1m` (1M triangles; 115 -> 79 ms for the ray set)
//! and 1.5x on `sphere-mesh` (130k), any-hit rays 1.41x and 1.3x. Scenes of at most
//! [`MAX_PRIMS`](crate::flat::MAX_PRIMS) primitives use no tree at all ([`crate::flat`]).

use crate::aabb::Aabb;
use crate::ray::{Ray, gamma};
use glam::Vec3;
use std::mem::MaybeUninit;

/// One node of the binary tree the build makes, 32 bytes.
///
/// An interior node's first child is the next node in the array and its second child is at
/// `offset`; a leaf holds `count > 0` primitives starting at `offset`.
#[derive(Clone, Copy, Debug)]
struct Node {
    min: Vec3,
    offset: u32,
    max: Vec3,
    count: u32,
}

/// Children per node of the traversed tree.
pub(crate) const WIDTH: usize = 4;

/// One node of the traversed tree: up to four children, their boxes as structures of arrays.
///
/// Child `i` is an interior node at index `child[i]` when `count[i] == 0`, or a leaf of
/// `count[i]` primitives starting at `child[i]`. An unused lane has the box `min = max =
/// +inf`, which no ray enters (see [`slab4`]).
#[derive(Clone, Copy, Debug)]
#[repr(C, align(64))]
struct Node4 {
    min: [[f32; WIDTH]; 3],
    max: [[f32; WIDTH]; 3],
    child: [u32; WIDTH],
    count: [u32; WIDTH],
}

impl Node4 {
    /// A node with no children.
    const EMPTY: Node4 = Node4 {
        min: [[f32::INFINITY; WIDTH]; 3],
        max: [[f32::INFINITY; WIDTH]; 3],
        child: [0; WIDTH],
        count: [0; WIDTH],
    };
}

/// A bounding volume hierarchy over primitives given by their boxes.
///
/// The primitives are identified by index in the order returned by [`Bvh::order`]: callers
/// store their primitives in that order so leaves address contiguous ranges.
#[derive(Clone, Debug)]
pub struct Bvh {
    nodes: Vec<Node4>,
    order: Vec<u32>,
    bounds: Aabb,
}

/// Number of SAH bins per axis.
const BINS: usize = 16;
/// Leaves never hold more primitives than this.
const MAX_LEAF: usize = 8;
/// Relative cost of one box test against one primitive test.
const TRAVERSAL_COST: f32 = 1.0;
/// Traversal stack depth: a step pushes at most three entries more than it pops, and a
/// binned SAH tree over `2^32` primitives stays far below 40 levels of four.
const STACK: usize = 128;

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
        if prims.is_empty() {
            return Bvh {
                nodes: vec![Node4::EMPTY],
                order: Vec::new(),
                bounds: Aabb::EMPTY,
            };
        }
        let mut binary = Vec::with_capacity(2 * prims.len());
        build_node(&mut binary, &mut prims, 0);
        let mut nodes = Vec::with_capacity(binary.len() / 2 + 1);
        collapse(&binary, 0, &mut nodes);
        let order = prims.iter().map(|p| p.index).collect();
        let root = &binary[0];
        Bvh {
            nodes,
            order,
            bounds: Aabb {
                min: root.min,
                max: root.max,
            },
        }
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
        self.bounds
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
        // Uninitialised: zeroing the stack was a `memset` per ray, 2% of a Cornell-box
        // render's instructions (callgrind).
        let mut stack = [MaybeUninit::<Entry>::uninit(); STACK];
        let mut sp = 0usize;
        let mut found = false;
        let mut entry = Entry {
            t: 0.0,
            child: 0,
            count: 0,
        };
        loop {
            if entry.count > 0 {
                let first = entry.child as usize;
                for k in first..first + entry.count as usize {
                    if test(k, ray) {
                        found = true;
                        if any_hit {
                            return true;
                        }
                    }
                }
            } else {
                let node = &self.nodes[entry.child as usize];
                let t = slab4(&node.min, &node.max, &rd, ray.t_max);
                // The children the ray enters, farthest first.
                let mut hits = [(0.0f32, 0usize); WIDTH];
                let mut n = 0;
                for (lane, &t_lane) in t.iter().enumerate() {
                    if t_lane != f32::INFINITY {
                        let mut i = n;
                        while i > 0 && hits[i - 1].0 < t_lane {
                            hits[i] = hits[i - 1];
                            i -= 1;
                        }
                        hits[i] = (t_lane, lane);
                        n += 1;
                    }
                }
                let child = |(t, lane): (f32, usize)| Entry {
                    t,
                    child: node.child[lane],
                    count: node.count[lane],
                };
                if n > 0 {
                    // Go on into the nearest; the others wait on the stack, nearest on top.
                    for &hit in &hits[..n - 1] {
                        stack[sp].write(child(hit));
                        sp += 1;
                    }
                    entry = child(hits[n - 1]);
                    continue;
                }
            }
            // Pop the next child that can still hold a closer hit.
            loop {
                if sp == 0 {
                    return found;
                }
                sp -= 1;
                // SAFETY: every entry below `sp` was written by the pushes above before `sp`
                // passed it.
                let e = unsafe { stack[sp].assume_init() };
                if e.t < ray.t_max {
                    entry = e;
                    break;
                }
            }
        }
    }
}

/// A child waiting on the traversal stack, with the distance at which the ray enters it.
#[derive(Clone, Copy)]
struct Entry {
    t: f32,
    child: u32,
    count: u32,
}

/// Collapses the binary subtree at `root` (an interior node, or the whole tree's root) into
/// 4-wide nodes appended to `out`; returns the index of the node made for it.
///
/// The node's children are found by opening, while fewer than four, the interior child with
/// the largest surface area (the one a ray is most likely to enter) into its two children.
fn collapse(binary: &[Node], root: usize, out: &mut Vec<Node4>) -> u32 {
    let children_of = |i: usize| [i + 1, binary[i].offset as usize];
    let mut kids = [0usize; WIDTH];
    let mut n = if binary[root].count > 0 {
        kids[0] = root;
        1
    } else {
        kids[..2].copy_from_slice(&children_of(root));
        2
    };
    while n < WIDTH {
        let area = |i: usize| {
            let b = &binary[i];
            Aabb {
                min: b.min,
                max: b.max,
            }
            .surface_area()
        };
        let Some(open) = (0..n)
            .filter(|&k| binary[kids[k]].count == 0)
            .max_by(|&a, &b| area(kids[a]).total_cmp(&area(kids[b])))
        else {
            break;
        };
        let [first, second] = children_of(kids[open]);
        kids[open] = first;
        kids[n] = second;
        n += 1;
    }
    let index = out.len();
    out.push(Node4::EMPTY);
    for (lane, &k) in kids[..n].iter().enumerate() {
        let b = &binary[k];
        let (child, count) = if b.count > 0 {
            (b.offset, b.count)
        } else {
            (collapse(binary, k, out), 0)
        };
        let node = &mut out[index];
        for axis in 0..3 {
            node.min[axis][lane] = b.min[axis];
            node.max[axis][lane] = b.max[axis];
        }
        node.child[lane] = child;
        node.count[lane] = count;
    }
    index as u32
}

/// What the slab test needs of a ray, computed once per traversal.
pub(crate) struct RayData {
    o: Vec3,
    /// `1 / d`, with `+inf` for both `+0` and `-0` components (see [`slab`]).
    inv_d: Vec3,
}

impl RayData {
    #[inline(always)]
    pub(crate) fn new(ray: &Ray) -> Self {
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
pub(crate) const ENTER_SHRINK: f32 = 1.0 - 2.0 * gamma(10);
/// Widens the exit distance of a box by the rounding of its computation (pbrt's bound).
pub(crate) const EXIT_GROW: f32 = 1.0 + 2.0 * gamma(3);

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

/// Entry distances of the ray into four boxes (`min[axis][lane]`, `max[axis][lane]`: a
/// node's children), infinity for a box it misses or enters only after `t_max`.
///
/// A direction component of `±0` has reciprocal `+inf`; an origin exactly on that axis's
/// `min` (`max`) plane then gives `t0 = 0 * inf = NaN` (`t1 = NaN`), and the other plane `+inf`
/// (`-inf`). The operand order below turns the NaN into "no constraint": `near` is NaN or
/// `-inf`, `far` is `+inf` or NaN, and the reductions, which keep their accumulator when the
/// comparison fails, drop the NaNs. So a ray running inside a box face stays inside the
/// closed box (`tests/bvh.rs` checks this for `d.x = ±0`). An unused lane (`min = max =
/// +inf`) gives `t_enter = +inf` along a positive (or zero) component and `t_exit = -inf`
/// along a negative one: a miss either way.
///
/// Each lane computes what the binary tree's single-box test computed; the loops run over
/// lanes innermost so that the compiler turns each line into one vector instruction.
#[inline(always)]
pub(crate) fn slab4(
    min: &[[f32; WIDTH]; 3],
    max: &[[f32; WIDTH]; 3],
    rd: &RayData,
    t_max: f32,
) -> [f32; WIDTH] {
    let mut t_enter = [0.0f32; WIDTH];
    let mut t_exit = [f32::INFINITY; WIDTH];
    for axis in 0..3 {
        let (o, inv) = (rd.o[axis], rd.inv_d[axis]);
        for lane in 0..WIDTH {
            let t0 = (min[axis][lane] - o) * inv;
            let t1 = (max[axis][lane] - o) * inv;
            let near = min_or_second(t1, t0);
            let far = max_or_second(t0, t1);
            t_enter[lane] = max_or_second(near, t_enter[lane]);
            t_exit[lane] = min_or_second(far, t_exit[lane]);
        }
    }
    let mut out = [f32::INFINITY; WIDTH];
    for lane in 0..WIDTH {
        let enter = t_enter[lane] * ENTER_SHRINK;
        if enter <= t_exit[lane] * EXIT_GROW && enter < t_max {
            out[lane] = enter;
        }
    }
    out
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
