//! The SD-tree: a binary tree over space (the S-tree) whose leaves hold directional
//! quadtrees (D-trees), after Müller, Gross and Novák 2017.
//!
//! The S-tree covers the scene's bounding cube; a node splits its box at the midpoint of one
//! axis, the axes cycling x, y, z down the tree, to depth [`MAX_SPATIAL_DEPTH`] at most. Every leaf holds two D-trees: the *sampling*
//! tree, learned in the previous iteration and read (never written) while paths sample from
//! it, and the *building* tree, whose topology is fixed at the start of an iteration and whose
//! cells collect this iteration's records. Records come back from the render threads in
//! per-tile buffers and are merged in tile order (each tile's in sample order), summed in
//! f64: the learned tree does not depend on the number of threads.
//!
//! Between iterations ([`SdTree::prepare`]): a leaf that received more than the threshold
//! number of records is split (its children inherit its sampling tree and half its count, and
//! may split again); every leaf's building topology is its sampling tree refined by the flux
//! threshold `rho` ([`QuadTree::refined`]). After an iteration ([`SdTree::build`]) the
//! building trees' sums become the sampling trees.
//!
//! Beyond the paper, the S-tree can be keyed by orientation as well as position
//! ([`Orientation::Keyed`]): one binary tree over the cube for each of six classes of the
//! normal on the side a path arrives from (its dominant axis and sign). The two sides of a
//! thin wall, a floor and the ceiling above it, the three walls in a corner: their incident
//! light comes from different hemispheres, and one leaf holding all of them learns a
//! mixture in which most of each surface's guided samples point into the surface itself.
//!
//! A memory cap bounds everything the tree holds (both D-trees of every leaf, the building
//! sums, the S-tree): a leaf is not split when its copy would not fit, and when the refined
//! building trees would not fit, `rho` is doubled until they do.

use crate::learn::FractionLearner;
use crate::quadtree::{QuadTree, dir_to_square};
use russian_roulette::iterative_pt::pt_core::aabb::Aabb;
use russian_roulette::iterative_pt::pt_core::glam::Vec3;
use std::mem::size_of;

/// The binary digits of a point of the unit cube in the order a walk down the S-tree reads
/// them: at depth `d`, the digit of coordinate `d % 3` at place `d / 3`, which says on which
/// side of its node's split the point lies. The first 21 digits of each coordinate are read
/// from its bit pattern at once, so the walk only follows its nodes: they are exactly the
/// digits that doubling the coordinates level by level gives (`q = 1` has all its digits 1,
/// as a point on the far faces belongs to the far leaves), and after 63 levels
/// ([`MAX_SPATIAL_DEPTH`]) they are 0.
#[derive(Clone, Copy, Debug)]
pub struct SpatialDigits {
    /// The digits of the coordinate read next, then of the two after it, each from bit 63
    /// down.
    next: [u64; 3],
}

impl SpatialDigits {
    /// The digits of `q`, clamped into the unit cube.
    #[inline]
    pub fn new(q: Vec3) -> Self {
        const SCALE: f32 = (1u32 << 21) as f32;
        let q = q.clamp(Vec3::ZERO, Vec3::ONE) * SCALE;
        let digits = |x: f32| u64::from((x as u32).min((1 << 21) - 1)) << 43;
        SpatialDigits {
            next: [digits(q.x), digits(q.y), digits(q.z)],
        }
    }

    /// The next digit, 0 or 1.
    #[inline]
    pub fn next_digit(&mut self) -> usize {
        let [x, y, z] = self.next;
        self.next = [y, z, x << 1];
        (x >> 63) as usize
    }
}

/// The deepest a node of the S-tree can be (a root has depth 0): a leaf there, 2^-21 of the
/// cube along each axis, is not split again, so that [`SdTree::leaf_at`] finds every leaf
/// from the first 63 of a point's [`SpatialDigits`].
pub const MAX_SPATIAL_DEPTH: u8 = 63;

/// One node of the S-tree.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SpatialNode {
    /// Its depth below its root: it is split along axis `depth % 3` (x, y, z), if it is split.
    pub depth: u8,
    /// The index of its first child (the second follows), 0 for a leaf.
    pub child: u32,
    /// For a leaf, its index in [`SdTree::leaves`].
    pub leaf: u32,
}

/// A leaf of the S-tree: its box and its two D-trees.
#[derive(Clone, Debug)]
pub struct Leaf {
    /// The lower corner of its box.
    pub min: Vec3,
    /// The edge lengths of its box.
    pub extent: Vec3,
    /// The distribution paths sample from in this iteration (learned in the previous one).
    pub sampling: QuadTree,
    /// The topology this iteration's records go into.
    pub building: QuadTree,
    /// The index of the building tree's first cell in the shared sums.
    offset: usize,
    /// Records it received in the last finished iteration (halved when it is split).
    pub records: f64,
    /// The mean of those records' values, `Li / pdf`: an estimate of the incident radiance
    /// integrated over the sphere, `∫ Li dω`, in the leaf (kept by both halves of a split).
    /// The sampling tree's density times it estimates `Li(ω)` itself.
    pub radiance: f32,
    /// Records received so far in this iteration.
    recording: u64,
    /// The learned BSDF-sampling fraction.
    pub fraction: FractionLearner,
}

impl Leaf {
    fn new(min: Vec3, extent: Vec3) -> Self {
        Leaf {
            min,
            extent,
            sampling: QuadTree::default(),
            building: QuadTree::default(),
            offset: 0,
            records: 0.0,
            radiance: 0.0,
            recording: 0,
            fraction: FractionLearner::default(),
        }
    }

    /// Bytes the leaf's two D-trees and its building sums take.
    fn bytes(&self) -> usize {
        size_of::<Leaf>()
            + self.sampling.bytes()
            + self.building.bytes()
            + 4 * self.building.len() * size_of::<f64>()
    }
}

/// A record of the radiance arriving at a point from a direction, as the render threads
/// produce it: the building cell it goes into and its value (incident radiance over the
/// density the direction was sampled with).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Record {
    /// The leaf.
    pub leaf: u32,
    /// The cell of the leaf's building tree, as an index into the shared sums.
    pub slot: u32,
    /// `Li / pdf`, averaged over the colour channels.
    pub value: f32,
}

/// How the tree grows.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Growth {
    /// The D-trees' flux threshold `rho`: a cell holding more than this fraction of its
    /// tree's total is subdivided.
    pub rho: f32,
    /// The D-trees' largest depth (the root is depth 1).
    pub max_depth: u32,
    /// The most bytes the whole SD-tree may take.
    pub memory: usize,
}

/// Whether the S-tree tells orientations apart.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Orientation {
    /// One binary tree over space (the 2017 paper).
    Ignored,
    /// One binary tree over space for each of the [`ORIENTATIONS`] classes of the normal
    /// facing the arriving path ([`orientation_class`]).
    Keyed,
}

/// The number of orientation classes of [`Orientation::Keyed`].
pub const ORIENTATIONS: usize = 6;

/// The orientation class of a surface point with unit geometric normal `ng` reached from
/// the side `wo` points to: the dominant axis of the normal on that side, and its sign
/// (`2 axis + 1` if it points down the axis).
#[inline]
pub fn orientation_class(ng: Vec3, wo: Vec3) -> usize {
    let n = if ng.dot(wo) < 0.0 { -ng } else { ng };
    let a = n.abs();
    let axis = if a.x >= a.y && a.x >= a.z {
        0
    } else if a.y >= a.z {
        1
    } else {
        2
    };
    2 * axis + usize::from(n[axis] < 0.0)
}

/// The spatio-directional tree.
#[derive(Clone, Debug)]
pub struct SdTree {
    /// The lower corner of the cube it covers.
    min: Vec3,
    /// The cube's edge length.
    size: f32,
    /// The number of roots of the S-tree: one per orientation class
    /// ([`Orientation::Keyed`]), or one. Root `c` is node `c`.
    roots: usize,
    /// The S-tree, roots first.
    nodes: Vec<SpatialNode>,
    /// The S-tree's leaves.
    leaves: Vec<Leaf>,
    /// The building trees' cell sums, every leaf's cells in one array (4 per node).
    sums: Vec<f64>,
    /// The `rho` the last [`SdTree::prepare`] used (larger than asked if memory was short).
    rho: f32,
}

impl SdTree {
    /// One leaf over the cube around `bounds` (enlarged by a thousandth so that points on the
    /// scene's faces lie inside) for every orientation class `orientation` tells apart, with
    /// empty D-trees.
    pub fn new(bounds: Aabb, orientation: Orientation) -> Self {
        let (min, extent) = if bounds.is_empty() {
            (Vec3::splat(-1.0), Vec3::splat(2.0))
        } else {
            (bounds.min, bounds.extent())
        };
        let size = extent.max_element().max(1e-3) * 1.001;
        let min = min - Vec3::splat(0.0005 * size);
        let roots = match orientation {
            Orientation::Ignored => 1,
            Orientation::Keyed => ORIENTATIONS,
        };
        SdTree {
            min,
            size,
            roots,
            nodes: (0..roots as u32)
                .map(|leaf| SpatialNode {
                    leaf,
                    ..SpatialNode::default()
                })
                .collect(),
            leaves: vec![Leaf::new(min, Vec3::splat(size)); roots],
            sums: vec![0.0; 4 * roots],
            rho: 0.0,
        }
    }

    /// The leaves.
    pub fn leaves(&self) -> &[Leaf] {
        &self.leaves
    }

    /// The S-tree's nodes.
    pub fn spatial_nodes(&self) -> &[SpatialNode] {
        &self.nodes
    }

    /// The `rho` the building trees were made with.
    pub fn rho(&self) -> f32 {
        self.rho
    }

    /// The class of a surface point with unit geometric normal `ng` reached from the side
    /// `wo` points to, among those the tree tells apart: its [`orientation_class`], or 0 in
    /// a tree of one class.
    #[inline]
    pub fn class_of(&self, ng: Vec3, wo: Vec3) -> usize {
        if self.roots == 1 {
            0
        } else {
            orientation_class(ng, wo)
        }
    }

    /// The index of the leaf whose box holds `p` in the tree of class `class` (from
    /// [`SdTree::class_of`]). Points outside the cube go to the nearest leaf.
    ///
    /// # Panics
    /// If `class` is not below the tree's number of classes.
    #[inline]
    pub fn leaf_at(&self, p: Vec3, class: usize) -> usize {
        assert!(class < self.roots, "class {class} of {}", self.roots);
        let mut digits = SpatialDigits::new((p - self.min) / self.size);
        let mut node = self.nodes[class];
        while node.child != 0 {
            node = self.nodes[node.child as usize + digits.next_digit()];
        }
        node.leaf as usize
    }

    /// The cube the tree covers: its lower corner and edge length.
    pub fn cube(&self) -> (Vec3, f32) {
        (self.min, self.size)
    }

    /// The record of value `value` for direction `wi` at leaf `leaf`.
    #[inline]
    pub fn record(&self, leaf: usize, wi: Vec3, value: f32) -> Record {
        let l = &self.leaves[leaf];
        let (node, quadrant) = l.building.cell(dir_to_square(wi));
        Record {
            leaf: leaf as u32,
            slot: (l.offset + 4 * node as usize + quadrant) as u32,
            value,
        }
    }

    /// Nodes of the S-tree and of every D-tree (sampling and building).
    pub fn node_count(&self) -> usize {
        self.nodes.len()
            + self
                .leaves
                .iter()
                .map(|l| l.sampling.len() + l.building.len())
                .sum::<usize>()
    }

    /// Bytes the tree takes: its S-tree, its leaves with both D-trees, and the building sums.
    pub fn memory(&self) -> usize {
        size_of::<SdTree>()
            + self.nodes.len() * size_of::<SpatialNode>()
            + self.leaves.iter().map(Leaf::bytes).sum::<usize>()
    }

    /// Gets the tree ready for an iteration: splits leaves that received more than
    /// `split_above` records (if given), then makes every leaf's building topology from its
    /// sampling tree and zeroes the building sums; all within `growth.memory` bytes as far as
    /// a tree of one cell per leaf allows.
    pub fn prepare(&mut self, split_above: Option<f64>, growth: &Growth) {
        for l in &mut self.leaves {
            l.building = QuadTree::default();
        }
        if let Some(threshold) = split_above {
            self.split(threshold, growth.memory);
        }
        let mut rho = growth.rho;
        loop {
            for l in &mut self.leaves {
                l.building = l.sampling.refined(rho, growth.max_depth);
            }
            if self.memory() <= growth.memory || rho >= 1.0 {
                break;
            }
            rho = (2.0 * rho).max(1e-4);
        }
        self.rho = rho;
        let mut offset = 0;
        for l in &mut self.leaves {
            l.offset = offset;
            l.recording = 0;
            offset += 4 * l.building.len();
        }
        self.sums = vec![0.0; offset];
    }

    /// Splits every leaf with more than `threshold` records, and its children while they
    /// still have, as long as the copies fit in `memory` bytes (with room for building
    /// trees twice the size of the sampling ones).
    fn split(&mut self, threshold: f64, memory: usize) {
        let mut used = self.memory();
        let mut stack: Vec<usize> = (0..self.roots).collect();
        while let Some(n) = stack.pop() {
            let node = self.nodes[n];
            if node.child == 0 {
                let leaf = &self.leaves[node.leaf as usize];
                let copy = 3 * leaf.bytes() + 2 * size_of::<SpatialNode>();
                if leaf.records > threshold
                    && node.depth < MAX_SPATIAL_DEPTH
                    && used + copy <= memory
                {
                    used += copy;
                    self.split_leaf(n);
                }
            }
            let child = self.nodes[n].child as usize;
            if child != 0 {
                stack.extend([child, child + 1]);
            }
        }
    }

    /// Splits leaf node `n` at the midpoint of its axis: the children inherit its sampling
    /// tree, its learned fraction and half its records.
    fn split_leaf(&mut self, n: usize) {
        let SpatialNode { depth, leaf, .. } = self.nodes[n];
        let a = usize::from(depth % 3);
        let parent = &mut self.leaves[leaf as usize];
        parent.extent[a] *= 0.5;
        parent.records *= 0.5;
        let mut second = parent.clone();
        second.min[a] += second.extent[a];
        self.leaves.push(second);
        let child = self.nodes.len() as u32;
        self.nodes[n].child = child;
        self.nodes.push(SpatialNode {
            depth: depth + 1,
            child: 0,
            leaf,
        });
        self.nodes.push(SpatialNode {
            depth: depth + 1,
            child: 0,
            leaf: self.leaves.len() as u32 - 1,
        });
    }

    /// Adds records to the building trees, in the order given.
    pub fn merge(&mut self, records: &[Record]) {
        for r in records {
            self.leaves[r.leaf as usize].recording += 1;
            self.sums[r.slot as usize] += f64::from(r.value);
        }
    }

    /// The learned fractions of the leaves, for updates in a fixed order.
    pub fn leaf_mut(&mut self, leaf: usize) -> &mut Leaf {
        &mut self.leaves[leaf]
    }

    /// Ends an iteration: every leaf's building tree with its sums becomes its sampling
    /// tree, its records this iteration its count for the next split, and their mean value
    /// its [`Leaf::radiance`].
    pub fn build(&mut self) {
        for l in &mut self.leaves {
            let cells = &self.sums[l.offset..l.offset + 4 * l.building.len()];
            l.sampling = l.building.with_sums(cells);
            l.building = QuadTree::default();
            l.records = l.recording as f64;
            l.radiance = if l.recording > 0 {
                (cells.iter().sum::<f64>() / l.records) as f32
            } else {
                0.0
            };
            l.recording = 0;
        }
        self.sums = Vec::new();
        for l in &mut self.leaves {
            l.offset = 0;
        }
    }

    /// Records received so far in this iteration, over all leaves.
    pub fn recorded(&self) -> u64 {
        self.leaves.iter().map(|l| l.recording).sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The digits are the ones doubling each coordinate level by level gives (how the walk
    /// read them before), for points all over the cube, on its faces, just inside them
    /// and outside (clamped), down to depth 63.
    #[test]
    fn spatial_digits_are_the_doubling_digits() {
        let mut points = vec![
            Vec3::ZERO,
            Vec3::ONE,
            Vec3::splat(0.5),
            Vec3::new(1.0f32.next_down(), 0.5f32.next_down(), f32::MIN_POSITIVE),
            Vec3::new(-3.0, 7.0, 0.25),
        ];
        let mut state = 0x2545_f491_4f6c_dd1du64;
        for _ in 0..10_000 {
            let mut next = || {
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                (state >> 40) as f32 / (1u64 << 24) as f32
            };
            points.push(Vec3::new(next(), next(), next()));
        }
        for p in points {
            let mut digits = SpatialDigits::new(p);
            let mut q = p.clamp(Vec3::ZERO, Vec3::ONE).to_array();
            for d in 0..63 {
                let a = d % 3;
                let x = 2.0 * q[a];
                let right = x >= 1.0;
                q[a] = x - if right { 1.0 } else { 0.0 };
                assert_eq!(digits.next_digit() == 1, right, "{p} at depth {d}");
            }
            assert_eq!(digits.next_digit(), 0, "{p}: no digits after depth 63");
        }
    }
    use russian_roulette::iterative_pt::pt_core::glam::Vec2;

    fn unit() -> SdTree {
        SdTree::new(
            Aabb {
                min: Vec3::ZERO,
                max: Vec3::ONE,
            },
            Orientation::Ignored,
        )
    }

    const GROWTH: Growth = Growth {
        rho: 0.01,
        max_depth: 20,
        memory: 1 << 30,
    };

    /// Records above the threshold split a leaf, and its children while they still have
    /// more than the threshold (half each): 1000 records over a threshold of 200 make 8
    /// leaves (1000 / 8 = 125), along x, y and z in turn.
    #[test]
    fn leaves_split_by_their_record_counts() {
        let mut t = unit();
        t.prepare(None, &GROWTH);
        let records: Vec<Record> = (0..1000).map(|_| t.record(0, Vec3::Z, 1.0)).collect();
        t.merge(&records);
        t.build();
        t.prepare(Some(200.0), &GROWTH);
        assert_eq!(t.leaves().len(), 8);
        for l in t.leaves() {
            assert_eq!(l.extent, Vec3::splat(0.5 * t.cube().1));
            assert_eq!(l.records, 125.0);
            assert!(l.sampling.can_sample());
        }
        // Every point finds the leaf whose box holds it.
        for k in 0..200 {
            let p = Vec3::new(
                (k % 7) as f32 / 7.0 + 0.01,
                (k % 5) as f32 / 5.0 + 0.02,
                (k % 11) as f32 / 11.0 + 0.03,
            );
            let l = &t.leaves()[t.leaf_at(p, 0)];
            assert!(
                (p - l.min).min_element() >= 0.0 && (l.min + l.extent - p).min_element() >= 0.0
            );
        }
    }

    /// Orientation classes: the dominant axis and sign of the normal on the side the path
    /// came from (so both sides of a two-sided wall differ, and a normal facing away from the
    /// path is flipped first); a keyed tree sends the two sides of a wall to different
    /// leaves, and a tree of one class ignores them.
    #[test]
    fn orientations_key_the_leaves() {
        let wall = Vec3::Z;
        assert_eq!(orientation_class(wall, Vec3::new(0.1, 0.2, 1.0)), 4);
        assert_eq!(orientation_class(wall, Vec3::new(0.1, 0.2, -1.0)), 5);
        assert_eq!(orientation_class(Vec3::new(0.6, -0.8, 0.0), Vec3::Y), 2);
        assert_eq!(orientation_class(Vec3::X, Vec3::X), 0);
        let (ng, p) = (wall, Vec3::splat(0.5));
        let (front, back) = (Vec3::Z, -Vec3::Z);
        let keyed = SdTree::new(
            Aabb {
                min: Vec3::ZERO,
                max: Vec3::ONE,
            },
            Orientation::Keyed,
        );
        assert_eq!(keyed.leaves().len(), ORIENTATIONS);
        let (a, b) = (keyed.class_of(ng, front), keyed.class_of(ng, back));
        assert_ne!(keyed.leaf_at(p, a), keyed.leaf_at(p, b));
        let one = unit();
        assert_eq!(one.class_of(ng, front), 0);
        assert_eq!(one.class_of(ng, back), 0);
    }

    /// What is recorded becomes the sampling distribution: all records in one direction
    /// put (almost) all the density there.
    #[test]
    fn records_become_the_sampling_tree() {
        let mut t = unit();
        t.prepare(None, &GROWTH);
        let up = Vec3::Z;
        let records: Vec<Record> = (0..100).map(|_| t.record(0, up, 2.0)).collect();
        t.merge(&records);
        t.build();
        let s = &t.leaves()[0].sampling;
        assert_eq!(s.total(), 200.0);
        assert_eq!(t.leaves()[0].radiance, 2.0, "the mean record");
        assert!(
            s.pdf(dir_to_square(up)) == 4.0,
            "one quadrant of the root holds it all"
        );
        assert_eq!(s.pdf(Vec2::new(0.1, 0.1)), 0.0);
        // The next building tree refines the bright quadrant uniformly while a cell's share
        // is above rho (1, 1/4, 1/16, 1/64: depth 5); iteration by iteration the refinement
        // follows the light down to the depth cap, and no further.
        t.prepare(None, &GROWTH);
        assert_eq!(t.leaves()[0].building.depth(), 5);
        for _ in 0..8 {
            let records: Vec<Record> = (0..100).map(|_| t.record(0, up, 2.0)).collect();
            t.merge(&records);
            t.build();
            t.prepare(None, &GROWTH);
        }
        assert_eq!(t.leaves()[0].building.depth(), 20);
    }

    /// The memory cap holds: a tiny cap stops splits and coarsens the building trees.
    #[test]
    fn the_memory_cap_holds() {
        for memory in [2_000usize, 20_000, 1 << 30] {
            let growth = Growth { memory, ..GROWTH };
            let mut t = unit();
            t.prepare(None, &growth);
            for _ in 0..4 {
                let records: Vec<Record> = (0..4000)
                    .map(|k| {
                        let w = crate::quadtree::square_to_dir(Vec2::new(
                            (k % 61) as f32 / 61.0,
                            (k % 47) as f32 / 47.0,
                        ));
                        let p = Vec3::new((k % 13) as f32 / 13.0, 0.5, (k % 3) as f32 / 3.0);
                        t.record(t.leaf_at(p, 0), w, 1.0 + (k % 5) as f32)
                    })
                    .collect();
                t.merge(&records);
                t.build();
                t.prepare(Some(100.0), &growth);
                if memory < 1 << 20 {
                    assert!(t.memory() <= memory, "{} > {memory}", t.memory());
                }
            }
            if memory == 1 << 30 {
                assert!(
                    t.memory() > 20_000,
                    "a large cap lets it grow: {}",
                    t.memory()
                );
            }
        }
    }
}
