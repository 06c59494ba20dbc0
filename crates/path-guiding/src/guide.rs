//! Guiding in stage 4's path loop: a [`DirectionSampler`] that mixes BSDF sampling with the
//! learned distribution, and a [`Recorder`] that collects what each path found.

use crate::learn::FractionSample;
use crate::quadtree::{SQUARE_TO_SPHERE, square_to_dir};
use crate::sdtree::{Record, SdTree};
use russian_roulette::iterative_pt::mc_estimator::ShadingPoint;
use russian_roulette::iterative_pt::policy::{DirectionSampler, Recorder};
use russian_roulette::iterative_pt::pt_core::glam::Vec3;
use russian_roulette::iterative_pt::pt_core::material::BsdfSample;
use russian_roulette::iterative_pt::pt_core::sampler::ONE_BELOW;
use russian_roulette::iterative_pt::pt_core::{Rgb, Sampler};

/// How the BSDF-sampling fraction `alpha` is chosen.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Fraction {
    /// The same `alpha` everywhere (the 2017 paper: 0.5).
    Fixed(f32),
    /// Each spatial leaf's learned `alpha` ([`crate::learn`]).
    Learned,
}

impl Fraction {
    /// The part of the integrator's name that says how directions are chosen.
    pub fn name(self) -> String {
        match self {
            Fraction::Fixed(a) => format!("-guided-a{a}"),
            Fraction::Learned => "-guided-alearned".into(),
        }
    }
}

/// The guided direction sampler: one-sample MIS of BSDF sampling and the spatial leaf's
/// learned directional distribution,
///
/// ```text
/// wi ~ q(wi) = alpha p_bsdf(wi) + (1 - alpha) p_guide(wi),    weight = fr(wo, wi) |cos(theta_i)| / q(wi)
/// ```
///
/// choosing BSDF sampling with probability `alpha`: by the first coordinate of the point
/// that then drives the chosen technique (`u.x < alpha`, stretched back to `[0, 1)`), so
/// that each technique's directions keep the pixel's stratification (a separate random
/// choice hands each a random subset of the points: relMSE 1.24 times as high on `cornell`
/// at 256 spp, lecture 6 section 5). Every vertex opens the same dimensions whichever
/// technique it takes. At delta BSDFs (mirror, glass), and
/// where the leaf has learned nothing yet, it samples the BSDF alone. `pdf` is `q`, so the
/// light sample's MIS weight is taken against the mixture.
#[derive(Clone, Copy, Debug)]
pub struct Guide<'a> {
    /// The learned distributions (their sampling trees).
    pub tree: &'a SdTree,
    /// The BSDF-sampling fraction.
    pub fraction: Fraction,
}

impl Guide<'_> {
    /// The leaf at `sp` and the fraction `alpha` there, or `None` where the BSDF alone is
    /// sampled.
    #[inline]
    fn leaf(&self, sp: &ShadingPoint) -> Option<(usize, f32)> {
        if sp.bsdf.is_delta() {
            return None;
        }
        let leaf = self
            .tree
            .leaf_at(sp.hit.p, self.tree.class_of(sp.hit.ng, sp.wo));
        let l = &self.tree.leaves()[leaf];
        if !l.sampling.can_sample() {
            return None;
        }
        let alpha = match self.fraction {
            Fraction::Fixed(a) => a,
            Fraction::Learned => l.fraction.fraction(),
        };
        Some((leaf, alpha))
    }

    /// The guide's density of `wi` at leaf `leaf`, in solid angle.
    #[inline]
    fn guide_pdf(&self, leaf: usize, wi: Vec3) -> f32 {
        self.tree.leaves()[leaf].sampling.pdf_dir(wi)
    }
}

impl DirectionSampler for Guide<'_> {
    /// The spatial leaf at the vertex and the fraction `alpha` there, or `None` where the
    /// BSDF alone is sampled.
    type Local = Option<(usize, f32)>;

    #[inline]
    fn local(&self, sp: &ShadingPoint) -> Self::Local {
        self.leaf(sp)
    }

    // ANCHOR: guided_sample
    #[inline]
    fn sample(
        &self,
        sp: &ShadingPoint,
        local: Self::Local,
        sampler: &mut Sampler,
    ) -> Option<BsdfSample> {
        let u_lobe = sp.bsdf.next_lobe_choice(sampler);
        let mut u = sampler.next_2d();
        let Some((leaf, alpha)) = local else {
            return sp.bsdf.sample(sp.wo, u_lobe, u);
        };
        if u.x < alpha {
            // BSDF sampling: reweight its sample by the mixture density.
            u.x = (u.x / alpha).min(ONE_BELOW);
            let s = sp.bsdf.sample(sp.wo, u_lobe, u)?;
            let pdf = alpha * s.pdf + (1.0 - alpha) * self.guide_pdf(leaf, s.wi);
            return Some(BsdfSample {
                weight: s.weight * (s.pdf / pdf),
                pdf,
                ..s
            });
        }
        // Guiding: a direction from the learned distribution, the BSDF evaluated there.
        u.x = ((u.x - alpha) / (1.0 - alpha)).min(ONE_BELOW);
        let (p, pdf_square) = self.tree.leaves()[leaf].sampling.sample(u)?;
        let wi = square_to_dir(p);
        let p_guide = pdf_square / SQUARE_TO_SPHERE;
        let pdf = alpha * sp.bsdf.pdf(sp.wo, wi) + (1.0 - alpha) * p_guide;
        let f = sp.bsdf.eval(sp.wo, wi) * sp.abs_cos(wi);
        Some(BsdfSample {
            wi,
            weight: f * (1.0 / pdf),
            pdf,
            delta: false,
            eta: 1.0,
        })
    }
    // ANCHOR_END: guided_sample

    #[inline]
    fn pdf(&self, sp: &ShadingPoint, local: Self::Local, wi: Vec3) -> f32 {
        let p_bsdf = sp.bsdf.pdf(sp.wo, wi);
        match local {
            Some((leaf, alpha)) => alpha * p_bsdf + (1.0 - alpha) * self.guide_pdf(leaf, wi),
            None => p_bsdf,
        }
    }

    /// `Li(wi) ≈ (∫ Li dω) p_guide(wi)`: the leaf's mean record ([`Leaf::radiance`]) spread
    /// over the sphere as its sampling tree is. `None` where the BSDF alone is sampled, and
    /// where the tree has learned no light from `wi` (its cell got no records, or only
    /// zeros): no estimate, not an estimate of zero.
    ///
    /// [`Leaf::radiance`]: crate::sdtree::Leaf::radiance
    #[inline]
    fn incident(&self, _sp: &ShadingPoint, local: Self::Local, wi: Vec3) -> Option<f32> {
        let (leaf, _) = local?;
        let li = self.tree.leaves()[leaf].radiance * self.guide_pdf(leaf, wi);
        (li > 0.0).then_some(li)
    }

    fn name(&self) -> String {
        self.fraction.name()
    }
}

/// The most vertices of a path that are recorded: later vertices are rendered as usual but
/// teach the guide nothing. With roulette few paths get there (on `cornell`, about one in
/// ten thousand); a small array keeps the per-path state cheap to create.
pub const MAX_VERTICES: usize = 16;

/// One recorded vertex of a path.
#[derive(Clone, Copy, Debug, Default)]
struct Vertex {
    /// Its position.
    p: Vec3,
    /// Its orientation class ([`SdTree::class_of`]).
    class: u8,
    /// The direction it sampled.
    wi: Vec3,
    /// The density it was sampled with.
    pdf: f32,
    /// The path throughput after the bounce, before roulette: `beta fr |cos| / pdf`.
    throughput: Rgb,
    /// The path's radiance estimate when the vertex was recorded: what is added after it
    /// (the path's final estimate less this) arrived through it.
    before: Rgb,
    /// For the learned fraction: `fr |cos|`, the densities of the two techniques, and the
    /// leaf that chose between them (`u32::MAX`: no guiding there).
    f_cos: Rgb,
    p_bsdf: f32,
    p_guide: f32,
    leaf: u32,
}

/// What the recorder keeps of a path: its radiance estimate so far and its first
/// [`MAX_VERTICES`] non-delta vertices, in a fixed-capacity array (no allocation per
/// sample).
#[derive(Clone, Copy, Debug)]
pub struct GuidePath {
    len: usize,
    total: Rgb,
    vertices: [Vertex; MAX_VERTICES],
}

impl Default for GuidePath {
    fn default() -> Self {
        GuidePath {
            len: 0,
            total: Rgb::BLACK,
            vertices: [Vertex::default(); MAX_VERTICES],
        }
    }
}

/// How a record's position is chosen.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SpatialFilter {
    /// The vertex's own position (the 2017 paper).
    None,
    /// The position jittered uniformly over a box the size of the vertex's leaf, centred on
    /// it (Müller 2019's stochastic filter): a record may land in a neighbouring leaf, which
    /// smooths the learned distributions across leaf boundaries.
    Stochastic,
}

/// Records the radiance each non-delta vertex of a path receives along its sampled
/// direction: at the end of the path, `Li = radiance / throughput` per channel (the light
/// added after the vertex, divided by the throughput up to its bounce), averaged over the
/// channels and divided by the density the direction was sampled with, into the building
/// cell of the direction at the vertex's leaf. Contributions are recorded as the loop adds
/// them: emission found by a direction sample with its MIS weight, light samples at later
/// vertices, all of it through roulette's `1 / (1 - q)`: each record is an unbiased estimate
/// of the light the path's estimator draws from that direction.
#[derive(Clone, Copy, Debug)]
pub struct GuideRecorder<'a> {
    /// The tree whose building cells the records go into (and whose sampling trees the
    /// guide samples).
    pub tree: &'a SdTree,
    /// The guide's BSDF-sampling fraction: when learned, the recorder keeps what its
    /// learning needs.
    pub fraction: Fraction,
    /// How a record's position is chosen.
    pub filter: SpatialFilter,
}

impl Recorder for GuideRecorder<'_> {
    type Path = GuidePath;

    #[inline]
    fn vertex(&self, path: &mut GuidePath, sp: &ShadingPoint, s: &BsdfSample, beta: Rgb) {
        if s.delta || s.weight.is_black() || path.len == MAX_VERTICES {
            return;
        }
        let class = self.tree.class_of(sp.hit.ng, sp.wo);
        let mut v = Vertex {
            p: sp.hit.p,
            class: class as u8,
            wi: s.wi,
            pdf: s.pdf,
            throughput: beta * s.weight,
            before: path.total,
            leaf: u32::MAX,
            ..Vertex::default()
        };
        if self.fraction == Fraction::Learned {
            let leaf = self.tree.leaf_at(sp.hit.p, class);
            let sampling = &self.tree.leaves()[leaf].sampling;
            if sampling.can_sample() {
                v.leaf = leaf as u32;
                v.f_cos = s.weight * s.pdf;
                v.p_bsdf = sp.bsdf.pdf(sp.wo, s.wi);
                v.p_guide = sampling.pdf_dir(s.wi);
            }
        }
        path.vertices[path.len] = v;
        path.len += 1;
    }

    #[inline]
    fn radiance(&self, path: &mut GuidePath, l: Rgb) {
        path.total += l;
    }
}

/// The records of one tile, in sample order.
#[derive(Debug, Default)]
pub struct TileRecords {
    /// Radiance records.
    pub records: Vec<Record>,
    /// Samples for the learned fractions (empty unless learned).
    pub fractions: Vec<FractionSample>,
}

impl TileRecords {
    /// Empty buffers with room for `records` records.
    pub fn with_capacity(records: usize, fractions: usize) -> Self {
        TileRecords {
            records: Vec::with_capacity(records),
            fractions: Vec::with_capacity(fractions),
        }
    }
}

impl GuideRecorder<'_> {
    /// Turns a finished path into records (drawing the stochastic filter's jitter from
    /// `sampler`, after the path's own numbers).
    pub fn commit(&self, path: &GuidePath, sampler: &mut Sampler, out: &mut TileRecords) {
        for v in &path.vertices[..path.len] {
            // Li per channel: the light added after the vertex (never negative; rounding
            // of the difference could make it so) over the throughput to it.
            let t = v.throughput.to_array();
            let r = (path.total - v.before).to_array();
            let li = |c: usize| {
                if t[c] > 0.0 {
                    r[c].max(0.0) / t[c]
                } else {
                    0.0
                }
            };
            let li = Rgb::new(li(0), li(1), li(2));
            let value = li.average() / v.pdf;
            if !value.is_finite() {
                continue;
            }
            let class = usize::from(v.class);
            let leaf = match self.filter {
                SpatialFilter::None => self.tree.leaf_at(v.p, class),
                SpatialFilter::Stochastic => {
                    let extent = self.tree.leaves()[self.tree.leaf_at(v.p, class)].extent;
                    let u = Vec3::new(sampler.next_1d(), sampler.next_1d(), sampler.next_1d());
                    self.tree
                        .leaf_at(v.p + (u - Vec3::splat(0.5)) * extent, class)
                }
            };
            out.records.push(self.tree.record(leaf, v.wi, value));
            if v.leaf != u32::MAX {
                let product = (v.f_cos * li).average() / v.pdf;
                if product > 0.0 && product.is_finite() {
                    out.fractions.push(FractionSample {
                        leaf: v.leaf,
                        product,
                        pdf: v.pdf,
                        p_bsdf: v.p_bsdf,
                        p_guide: v.p_guide,
                    });
                }
            }
        }
    }
}
