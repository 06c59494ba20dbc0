//! The directional quadtree (the "D-tree" of practical path guiding): a piecewise-constant
//! density over all world-space directions, learned from the radiance recorded at the points
//! of one spatial leaf.
//!
//! Directions are mapped to the unit square by the equal-area map
//! `(u, v) = ((cos(theta) + 1) / 2, phi / (2 pi))` (`theta` from world `+z`, `phi` around it
//! from `+x`): equal areas of the square are equal solid angles, so a density on the square
//! becomes one on the sphere by a constant factor, `p(w) = p_square(u, v) / (4 pi)`.
//!
//! The square is a quadtree: every node splits its square into four quadrants (child `i` is
//! the quadrant with `u >= 1/2` if `i & 1`, `v >= 1/2` if `i & 2`) and holds each quadrant's
//! sum of recorded values. A quadrant is a leaf (constant density) or has a child node. The
//! density is proportional to the recorded sums: a leaf cell of depth `d` (side `2^-d`)
//! holding the sum `s` of a tree whose total is `S` has density `4^d s / S` on the square.
//! Sampling and the density read each node's *shares*, its sums over its total (the
//! probability of each quadrant), computed once when the tree is made.

use russian_roulette::iterative_pt::pt_core::glam::{Vec2, Vec3};
use std::f32::consts::{FRAC_1_PI, FRAC_PI_2, PI};
use std::mem::size_of;

/// One node: four quadrants, each with its recorded sum and its child node (0: a leaf).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct QuadNode {
    /// Sum of the values recorded in each quadrant (for an inner quadrant, the sum of its
    /// child's four).
    pub sums: [f32; 4],
    /// Index of each quadrant's child node in the tree, 0 for a leaf quadrant (the root,
    /// node 0, is nobody's child).
    pub children: [u32; 4],
}

impl QuadNode {
    /// The total of the four quadrants.
    #[inline]
    pub fn total(&self) -> f32 {
        self.sums[0] + self.sums[1] + self.sums[2] + self.sums[3]
    }
}

/// The quadrant of the unit square holding `p` (which must lie in it), and `p` in that
/// quadrant's own unit square: `2 p` less the quadrant's corner, exact in floating point
/// (doubling is exact, and `2 x - 1` is for `x` in `[1/2, 1]`), so a walk down the tree
/// reads the binary digits of `p`'s coordinates.
#[inline]
pub fn quadrant(p: Vec2) -> (usize, Vec2) {
    let (right, top) = (p.x >= 0.5, p.y >= 0.5);
    let i = usize::from(right) | usize::from(top) << 1;
    (i, 2.0 * p - corner(i))
}

/// `b` as the binary digit 0.0 or 1.0, made from its bit pattern (`1.0`'s bits times `b`):
/// the compiler turns `f32::from(u8::from(b))` into a branch, a coin toss for the branch
/// predictor at every level of a walk down a tree (measured on `cornell`: the walks' digits
/// were two fifths of stage 6's mispredicted branches).
#[inline]
pub fn digit(b: bool) -> f32 {
    f32::from_bits(u32::from(b) * 1.0f32.to_bits())
}

/// The lower-left corner of quadrant `i` of the unit square, in units of the quadrant's side:
/// its binary digits ([`digit`]).
#[inline]
fn corner(i: usize) -> Vec2 {
    Vec2::new(digit(i & 1 != 0), digit(i & 2 != 0))
}

/// The point of the unit square that the equal-area map gives direction `w` (unit length).
#[inline]
pub fn dir_to_square(w: Vec3) -> Vec2 {
    let cos_theta = w.z.clamp(-1.0, 1.0);
    Vec2::new(
        0.5 * (cos_theta + 1.0),
        (azimuth(w.y, w.x) * (0.5 * FRAC_1_PI)).clamp(0.0, 1.0),
    )
}

/// The angle `phi` in `[0, 2 pi]` of the point `(x, y)` from the `+x` axis, counter-clockwise
/// (`atan2(y, x)`, shifted by `2 pi` where negative; 0 at the origin), within 6e-7 radians:
/// as close as `atan2f` and the shift were (5.3e-7 at worst for both; `f32`s near `2 pi` are
/// 4.8e-7 apart).
///
/// Every guided vertex maps two or three directions to the square, and the C library's
/// `atan2f` was 5% of stage 6's instructions on `cornell`: here `atan` on `[0, 1]` is an odd
/// polynomial of degree 15 (minimax, at most 1.3e-7 from `atan` in `f32`), and the octant
/// comes from comparisons and signs.
#[inline]
fn azimuth(y: f32, x: f32) -> f32 {
    const C: [f32; 8] = [
        0.999_999_34,
        -0.333_298_6,
        0.199_465_66,
        -0.139_086_29,
        0.096_421_95,
        -0.055_912_29,
        0.021_862_93,
        -0.004_054_559,
    ];
    let (ax, ay) = (x.abs(), y.abs());
    let steep = ay > ax;
    let (num, den) = if steep { (ax, ay) } else { (ay, ax) };
    let t = if den > 0.0 { num / den } else { 0.0 };
    let t2 = t * t;
    let mut p = C[7];
    for c in C[..7].iter().rev() {
        p = p * t2 + c;
    }
    let mut a = t * p; // atan(t), in [0, pi / 4]
    if steep {
        a = FRAC_PI_2 - a;
    }
    if x < 0.0 {
        a = PI - a;
    }
    if y < 0.0 { 2.0 * PI - a } else { a }
}

/// The direction of a point of the unit square under the equal-area map (the inverse of
/// [`dir_to_square`]).
#[inline]
pub fn square_to_dir(p: Vec2) -> Vec3 {
    let cos_theta = 2.0 * p.x - 1.0;
    let sin_theta = (1.0 - cos_theta * cos_theta).max(0.0).sqrt();
    let (sin_phi, cos_phi) = (2.0 * PI * p.y).sin_cos();
    Vec3::new(sin_theta * cos_phi, sin_theta * sin_phi, cos_theta)
}

/// The Jacobian of the equal-area map: the sphere's `4 pi` steradians over the unit square.
pub const SQUARE_TO_SPHERE: f32 = 4.0 * PI;

/// A directional quadtree: nodes in a flat array, the root first; children come after their
/// parent.
#[derive(Clone, Debug, PartialEq)]
pub struct QuadTree {
    nodes: Vec<QuadNode>,
    /// For each node, the probability of each of its quadrants: its sum over the node's
    /// total (all 0 for an empty node).
    shares: Vec<[f32; 4]>,
}

impl Default for QuadTree {
    /// One node of four empty leaf quadrants: nothing recorded, nothing to sample.
    fn default() -> Self {
        QuadTree::with_shares(vec![QuadNode::default()])
    }
}

impl QuadTree {
    /// A tree of the given nodes (root first, every child index pointing after its parent).
    ///
    /// # Panics
    /// If `nodes` is empty or a child index does not point after its parent into `nodes`.
    pub fn from_nodes(nodes: Vec<QuadNode>) -> Self {
        assert!(!nodes.is_empty(), "a quadtree has a root");
        for (k, n) in nodes.iter().enumerate() {
            for &c in &n.children {
                assert!(
                    c == 0 || (c as usize > k && (c as usize) < nodes.len()),
                    "child {c} of node {k}"
                );
            }
        }
        QuadTree::with_shares(nodes)
    }

    /// The tree of `nodes`, with their shares.
    fn with_shares(nodes: Vec<QuadNode>) -> Self {
        let shares = nodes
            .iter()
            .map(|n| {
                let total = n.total();
                if total > 0.0 && total.is_finite() {
                    n.sums.map(|s| s / total)
                } else {
                    [0.0; 4]
                }
            })
            .collect();
        QuadTree { nodes, shares }
    }

    /// Bytes the tree's nodes and shares take.
    pub fn bytes(&self) -> usize {
        self.nodes.len() * (size_of::<QuadNode>() + size_of::<[f32; 4]>())
    }

    /// The nodes, root first.
    pub fn nodes(&self) -> &[QuadNode] {
        &self.nodes
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// Always false: a quadtree has at least its root.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// The sum of everything recorded.
    pub fn total(&self) -> f32 {
        self.nodes[0].total()
    }

    /// Whether the tree has a density to sample (something positive, and finite in total,
    /// was recorded).
    pub fn can_sample(&self) -> bool {
        self.shares[0].iter().any(|&share| share > 0.0)
    }

    /// The depth of the deepest node (the root has depth 1: its quadrants have side 1/2).
    pub fn depth(&self) -> u32 {
        let mut depth = vec![1u32; self.nodes.len()];
        for (k, n) in self.nodes.iter().enumerate() {
            for &c in n.children.iter().filter(|&&c| c != 0) {
                depth[c as usize] = depth[k] + 1;
            }
        }
        depth.into_iter().max().unwrap_or(1)
    }

    // ANCHOR: quadtree_sample
    /// Warps the point `u` of the unit square (uniform) to a point with the tree's density,
    /// returning it with its density on the square, or `None` if nothing was recorded.
    ///
    /// From the root down, `u.x` chooses the column (left or right half) with probability
    /// its share and `u.y` the quadrant within it with probability its share of the column;
    /// in the leaf cell reached, the point is where `u` lies in the part of the square that
    /// chose it. Each level narrows the interval `[a, a + w)` of each axis in which `u` was
    /// found (like arithmetic coding: `u` itself is never rescaled), so the warp is monotone
    /// in each coordinate, as the BSDF's warps are: points that are well spread over the
    /// square (a pixel's stratified samples) stay well spread over the density. A cell of
    /// probability `P_x P_y` uses up `log2(1 / P_x)` and `log2(1 / P_y)` of the 24 bits each
    /// coordinate has, what is left places the point in the cell. The density is the
    /// product over the levels of `4 share`: each level picks a quarter of the area with
    /// probability `share`.
    pub fn sample(&self, u: Vec2) -> Option<(Vec2, f32)> {
        // EXERCISE: quadtree_sample
        if self.shares[0].iter().all(|&share| share <= 0.0) {
            return None; // nothing recorded
        }
        let (mut a, mut w) = (Vec2::ZERO, Vec2::ONE);
        let (mut k, mut origin, mut size, mut pdf) = (0usize, Vec2::ZERO, 1.0f32, 1.0f32);
        loop {
            let p = self.shares[k];
            // The column: left holds quadrants 0 and 2, right 1 and 3. A column of no
            // share is never chosen, whatever rounding does at the boundary.
            let left = p[0] + p[2];
            let split_x = a.x + w.x * left;
            let right = left <= 0.0 || (u.x >= split_x && p[1] + p[3] > 0.0);
            let column = if right { p[1] + p[3] } else { left };
            (a.x, w.x) = if right {
                (split_x, w.x - w.x * left)
            } else {
                (a.x, w.x * left)
            };
            // The quadrant in the column: bottom (0 or 1) or top (2 or 3).
            let c = usize::from(right);
            let bottom = p[c] / column;
            let split_y = a.y + w.y * bottom;
            let top = p[c] <= 0.0 || (u.y >= split_y && p[c + 2] > 0.0);
            (a.y, w.y) = if top {
                (split_y, w.y - w.y * bottom)
            } else {
                (a.y, w.y * bottom)
            };
            let i = c | usize::from(top) << 1;
            pdf *= 4.0 * p[i];
            size *= 0.5;
            origin += size * corner(i);
            let child = self.nodes[k].children[i];
            if child == 0 {
                break; // a leaf quadrant
            }
            k = child as usize;
        }
        // Where u lies in its interval, in [0, 1) but for rounding; rounding of `origin +
        // size t` can also reach the cell's far edge, which belongs to the next cell (or, at
        // 1, to no cell: the pole, where phi is lost).
        let t = ((u - a) / w.max(Vec2::splat(f32::MIN_POSITIVE))).clamp(Vec2::ZERO, Vec2::ONE);
        let far = origin + Vec2::splat(size);
        let point = origin + size * t;
        Some((
            point.min(Vec2::new(far.x.next_down(), far.y.next_down())),
            pdf,
        ))
        // EXERCISE_END
    }
    // ANCHOR_END: quadtree_sample

    // ANCHOR: quadtree_pdf
    /// The density on the unit square with which [`QuadTree::sample`] draws `p`: the product
    /// of `4 share` over the quadrants from the root down to the leaf holding `p`; 0 where
    /// nothing was recorded.
    pub fn pdf(&self, p: Vec2) -> f32 {
        // EXERCISE: quadtree_pdf
        let (mut k, mut p, mut pdf) = (0usize, p, 1.0f32);
        loop {
            let (i, inner) = quadrant(p);
            let share = self.shares[k][i];
            if share <= 0.0 {
                return 0.0;
            }
            pdf *= 4.0 * share;
            let child = self.nodes[k].children[i];
            if child == 0 {
                return pdf;
            }
            (k, p) = (child as usize, inner);
        }
        // EXERCISE_END
    }
    // ANCHOR_END: quadtree_pdf

    /// The leaf cell holding `p`: its node's index and the quadrant in it.
    pub fn cell(&self, p: Vec2) -> (u32, usize) {
        let (mut k, mut p) = (0u32, p);
        loop {
            let (quad, rest) = quadrant(p);
            match self.nodes[k as usize].children[quad] {
                0 => return (k, quad),
                child => (k, p) = (child, rest),
            }
        }
    }

    /// The density on the unit square of direction `w`'s point, as a density in solid angle.
    #[inline]
    pub fn pdf_dir(&self, w: Vec3) -> f32 {
        self.pdf(dir_to_square(w)) / SQUARE_TO_SPHERE
    }

    /// The topology for the next iteration, made from this tree's sums with the flux
    /// threshold `rho`: a quadrant holding more than `rho` of the total is subdivided (if its
    /// node's depth is below `max_depth`), and a new child inherits a quarter of its parent's
    /// share, so a bright leaf is refined several levels at once; quadrants at or below
    /// `rho` stay (or become) leaves, which merges the finer cells there. The sums of the new
    /// tree are zero. An empty tree gives one node.
    pub fn refined(&self, rho: f32, max_depth: u32) -> QuadTree {
        let total = self.total();
        let mut nodes = vec![QuadNode::default()];
        if !self.can_sample() {
            return QuadTree::with_shares(nodes);
        }
        // (new node, shares of its four quadrants, the old node they came from, its depth)
        let root = &self.nodes[0];
        let mut stack = vec![(0usize, root.sums.map(|s| s / total), Some(0u32), 1u32)];
        while let Some((new, shares, old, depth)) = stack.pop() {
            for (i, &share) in shares.iter().enumerate() {
                if depth >= max_depth || share <= rho {
                    continue;
                }
                let child = nodes.len();
                nodes.push(QuadNode::default());
                nodes[new].children[i] = child as u32;
                let old_child = old.map(|o| self.nodes[o as usize].children[i]);
                let (child_shares, from) = match old_child {
                    Some(c) if c != 0 => (self.nodes[c as usize].sums.map(|s| s / total), Some(c)),
                    _ => ([0.25 * share; 4], None),
                };
                stack.push((child, child_shares, from, depth + 1));
            }
        }
        QuadTree::with_shares(nodes)
    }

    /// This tree's topology with the given sums of its leaf cells (`cells[4 k + i]` for
    /// quadrant `i` of node `k`; inner quadrants' entries are ignored), summed up into the
    /// inner quadrants in f64.
    ///
    /// # Panics
    /// If `cells` does not hold four values per node.
    pub fn with_sums(&self, cells: &[f64]) -> QuadTree {
        assert_eq!(cells.len(), 4 * self.nodes.len(), "four sums per node");
        let mut totals = vec![0f64; self.nodes.len()];
        let mut sums = vec![[0f64; 4]; self.nodes.len()];
        // Children come after their parents: from the last node up, every child is done.
        for k in (0..self.nodes.len()).rev() {
            for i in 0..4 {
                sums[k][i] = match self.nodes[k].children[i] {
                    0 => cells[4 * k + i].max(0.0),
                    c => totals[c as usize],
                };
            }
            totals[k] = sums[k].iter().sum();
        }
        let nodes = self
            .nodes
            .iter()
            .zip(&sums)
            .map(|(n, s)| QuadNode {
                sums: s.map(|x| x as f32),
                children: n.children,
            })
            .collect();
        QuadTree::with_shares(nodes)
    }

    /// The leaf cells as `(lower-left corner, side, density on the square)`, for pictures.
    pub fn leaf_cells(&self) -> Vec<(Vec2, f32, f32)> {
        let total = self.total();
        let mut cells = Vec::new();
        let mut stack = vec![(0u32, Vec2::ZERO, 1.0f32)];
        while let Some((k, origin, size)) = stack.pop() {
            let QuadNode { sums, children } = self.nodes[k as usize];
            let half = 0.5 * size;
            for (i, (&s, &child)) in sums.iter().zip(&children).enumerate() {
                let o = origin + half * corner(i);
                if child != 0 {
                    stack.push((child, o, half));
                } else if total > 0.0 {
                    cells.push((o, half, s / total / (half * half)));
                } else {
                    cells.push((o, half, 0.0));
                }
            }
        }
        cells
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use russian_roulette::iterative_pt::pt_core::sampler::ONE_BELOW;

    /// A tree with a bright quadrant refined twice and an empty one: a hand-made density.
    pub(crate) fn skewed() -> QuadTree {
        let mut root = QuadNode {
            sums: [6.0, 1.0, 0.0, 3.0],
            children: [1, 0, 0, 0],
        };
        let mid = QuadNode {
            sums: [0.5, 0.5, 4.0, 1.0],
            children: [0, 0, 2, 0],
        };
        let deep = QuadNode {
            sums: [1.0, 2.0, 0.5, 0.5],
            children: [0; 4],
        };
        root.sums[0] = mid.total();
        QuadTree::from_nodes(vec![root, mid, deep])
    }

    #[test]
    fn the_equal_area_map_round_trips() {
        for k in 0..1000 {
            let u = Vec2::new((k % 37) as f32 / 37.0 + 0.01, (k % 29) as f32 / 29.0 + 0.01);
            let w = square_to_dir(u);
            assert!((w.length() - 1.0).abs() < 1e-5);
            let back = dir_to_square(w);
            assert!(
                (back - u).abs().max_element() < 1e-5,
                "{u} -> {w} -> {back}"
            );
        }
    }

    /// The polynomial azimuth is `atan2` shifted into `[0, 2 pi)`, within 6e-7 radians, on
    /// every octant, the axes and the origin (compared in f64 over 200 000 directions).
    #[test]
    fn the_azimuth_is_atan2() {
        let mut worst = 0f64;
        for k in 0..200_000u32 {
            let phi = f64::from(k) / 200_000.0 * std::f64::consts::TAU;
            let r = if k % 2 == 0 { 1.0 } else { 1e-3 };
            let (x, y) = ((r * phi.cos()) as f32, (r * phi.sin()) as f32);
            let exact = f64::from(y)
                .atan2(f64::from(x))
                .rem_euclid(std::f64::consts::TAU);
            let mut e = (f64::from(azimuth(y, x)) - exact).abs();
            e = e.min(std::f64::consts::TAU - e); // 2 pi and 0 are the same direction
            worst = worst.max(e);
        }
        assert!(worst < 6e-7, "{worst}");
        for (y, x, phi) in [
            (0.0, 1.0, 0.0),
            (1.0, 0.0, FRAC_PI_2),
            (0.0, -1.0, PI),
            (0.0, 0.0, 0.0),
        ] {
            assert!((azimuth(y, x) - phi).abs() < 1e-6, "({x}, {y})");
        }
        assert!((azimuth(-1.0, 0.0) - 1.5 * PI).abs() < 1e-6);
    }

    /// The density integrates to one over the square: exact for a piecewise-constant tree,
    /// summed cell by cell; and the cells' densities are the pdf at their centres.
    #[test]
    fn the_density_integrates_to_one() {
        let t = skewed();
        let cells = t.leaf_cells();
        let integral: f64 = cells
            .iter()
            .map(|(_, side, d)| f64::from(*d) * f64::from(side * side))
            .sum();
        assert!((integral - 1.0).abs() < 1e-6, "{integral}");
        for (o, side, d) in cells {
            let centre = o + Vec2::splat(0.5 * side);
            assert!((t.pdf(centre) - d).abs() <= 1e-5 * d.max(1.0), "{centre}");
        }
        assert_eq!(t.depth(), 3);
    }

    /// The warp keeps a stratified set of points stratified: an `n x n` grid of points (cell
    /// centres, and the square's edges `0` and the largest float below 1) lands in every
    /// leaf cell in proportion to the cell's probability, up to the points on the edges of
    /// the cell's rectangle of the square (at most `2 (n + 1)` of them; a walk drawing
    /// independent numbers would miss by about `sqrt(P n^2)`); every point lands where the
    /// density is positive and reports the density there.
    #[test]
    fn the_warp_keeps_stratified_points_stratified() {
        use std::collections::HashMap;
        let t = skewed();
        let n = 400usize;
        let mut counts: HashMap<(u32, usize), usize> = HashMap::new();
        let coordinate = |k: usize| (k as f32 + 0.5) / n as f32;
        for ix in 0..n {
            for iy in 0..n {
                let (p, pdf) = t.sample(Vec2::new(coordinate(ix), coordinate(iy))).unwrap();
                assert!(pdf > 0.0 && (t.pdf(p) - pdf).abs() <= 1e-5 * pdf, "{p}");
                *counts.entry(t.cell(p)).or_default() += 1;
            }
        }
        let total = t.total();
        for (k, node) in t.nodes().iter().enumerate() {
            for i in (0..4).filter(|&i| node.children[i] == 0) {
                let expected = f64::from(node.sums[i] / total) * (n * n) as f64;
                let got = counts.get(&(k as u32, i)).copied().unwrap_or(0) as f64;
                assert!(
                    (got - expected).abs() <= 2.0 * (n + 1) as f64,
                    "cell {i} of node {k}: {got} points, {expected} expected"
                );
            }
        }
        for u in [0.0, ONE_BELOW] {
            for v in [0.0, ONE_BELOW] {
                let (p, pdf) = t.sample(Vec2::new(u, v)).unwrap();
                assert!(
                    p.cmplt(Vec2::ONE).all() && pdf > 0.0 && t.pdf(p) == pdf,
                    "{p}"
                );
            }
        }
    }

    /// Refinement subdivides quadrants above rho (a leaf several levels at once), merges those
    /// below, and stops at the maximum depth.
    #[test]
    fn refinement_follows_the_flux() {
        let t = skewed();
        let total = t.total();
        // rho = 0.3: of the root's quadrants only the first (6 / 10) splits; its old child's
        // quadrants hold 0.05, 0.05, 0.4 and 0.1 of the total, so the third splits again,
        // and the old deep node's quadrants (0.1, 0.2, 0.05, 0.05) stay leaves.
        let r = t.refined(0.3, 20);
        assert_eq!(r.len(), 3);
        assert!(r.nodes().iter().all(|n| n.total() == 0.0));
        assert_eq!(r.nodes()[0].children, [1, 0, 0, 0]);
        // A uniform tree refines a quadrant of share 1/4 > rho = 0.01 into quarters until the
        // share drops below rho: 1/4, 1/16, 1/64 (still above), 1/256 -> depth 4.
        let uniform = QuadTree::from_nodes(vec![QuadNode {
            sums: [1.0; 4],
            children: [0; 4],
        }]);
        let r = uniform.refined(0.01, 20);
        assert_eq!(r.depth(), 4);
        assert_eq!(r.len(), 1 + 4 + 16 + 64);
        // The depth cap holds.
        assert_eq!(uniform.refined(0.0, 2).depth(), 2);
        assert!(total > 0.0);
        assert_eq!(QuadTree::default().refined(0.01, 20).len(), 1);
    }

    /// Sums put into a topology add up into the inner quadrants.
    #[test]
    fn sums_add_up_the_tree() {
        let t = skewed().refined(0.0, 3);
        let cells: Vec<f64> = (0..4 * t.len()).map(|k| (k % 3) as f64).collect();
        let s = t.with_sums(&cells);
        for (k, n) in s.nodes().iter().enumerate() {
            for i in 0..4 {
                let expected = match n.children[i] {
                    0 => cells[4 * k + i] as f32,
                    c => s.nodes()[c as usize].total(),
                };
                assert!((n.sums[i] - expected).abs() < 1e-4);
            }
        }
    }
}
