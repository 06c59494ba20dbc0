//! The guided path tracer as a technique that learns while it renders: iterations of
//! doubling length, each sampling from the SD-tree the previous one built.

use crate::guide::{Fraction, Guide, GuideRecorder, SpatialFilter, TileRecords};
use crate::roulette::GuidedRoulette;
use crate::sdtree::{Growth, Orientation, SdTree};
use russian_roulette::iterative_pt::PathTracer;
use russian_roulette::iterative_pt::Sampling;
use russian_roulette::iterative_pt::policy::Termination;
use russian_roulette::iterative_pt::policy::{NoRecorder, Recorder};
use russian_roulette::iterative_pt::pt_core::estimate::Estimate;
use russian_roulette::iterative_pt::pt_core::film::Film;
use russian_roulette::iterative_pt::pt_core::light_sampler::LightSampler;
use russian_roulette::iterative_pt::pt_core::params::depth_name;
use russian_roulette::iterative_pt::pt_core::render::{
    PassStats, Progress, Render, RenderSettings, RenderStats, Renderer, Stopwatch,
};
use russian_roulette::iterative_pt::pt_core::{Scene, Technique};
use std::collections::VecDeque;
use std::sync::atomic::{AtomicUsize, Ordering};

/// How the guide learns.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Training {
    /// Samples per pixel of one pass; iteration `k` renders `2^k` passes.
    pub pass_spp: u32,
    /// The S-tree's split constant `c`: before iteration `k` a leaf splits when it received
    /// more than `c sqrt(2^k pass_spp / 4)` records in iteration `k - 1` (the paper's
    /// `c = 12000` at 4 spp per pass).
    pub split: f64,
    /// The D-trees' flux threshold, depth cap and the memory cap.
    pub growth: Growth,
    /// The BSDF-sampling fraction.
    pub fraction: Fraction,
    /// Where records go.
    pub filter: SpatialFilter,
    /// Whether the S-tree tells the orientations of surfaces apart.
    pub orientation: Orientation,
    /// Which iterations' samples make the image.
    pub combine: Combine,
}

/// Which iterations' samples make the image. Every iteration's estimator is unbiased
/// (each samples from a distribution fixed before it starts, mixed with the BSDF), so
/// [`Combine::Last`] and [`Combine::All`] are unbiased; [`Combine::Weighted`] is only
/// consistent. They differ in variance.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Combine {
    /// The last iteration's alone (the 2017 paper): earlier iterations sampled from worse
    /// distributions, and the last one has at least half the budget.
    Last,
    /// Every sample of every iteration, averaged with equal weight: the training's samples
    /// are not thrown away. The optimal weighting when guiding changes the variance per
    /// sample little (where it is not needed); where the first iterations are much noisier
    /// than the last, they add more noise than their samples take off.
    All,
    /// The last [`WEIGHTED_ITERATIONS`] iterations' images weighted by the inverse of their
    /// estimated variance (Müller 2019, "Practical path guiding in production"):
    ///
    /// ```text
    /// I = sum_i w_i I_i / sum_i w_i,    w_i = N_i / v_i,
    /// v_i = mean over pixels p and channels of s_i^2(p) / (m(p)^2 + 0.01)
    /// ```
    ///
    /// with `N_i` the iteration's samples per pixel, `s_i^2(p)` the variance of one of its
    /// samples in pixel `p` (the film's Welford estimate) and `m(p)` the mean of all the
    /// combined samples there: `v_i` is the relative variance of one sample of iteration
    /// `i`, the variance of its image `v_i / N_i`, and these weights minimise the variance
    /// of the combination. Each `I_i` is unbiased, and the weights are one global number
    /// per iteration (a per-pixel weight would correlate with the pixel's own noise), but
    /// they still come from the samples they weight: an iteration that missed a rare bright
    /// path has a smaller mean *and* a smaller variance, so more weight, and the image comes
    /// out too dark by an amount that falls with the samples per iteration. On a 4 x 4
    /// image of `furnace-closed` at 256 spp that is 17% (4.6 standard errors), so this is
    /// an option, not the default.
    Weighted,
}

/// How many of the last iterations [`Combine::Weighted`] combines (Müller 2019 combines
/// the last four): earlier ones have few samples, whose variance estimate is unreliable
/// (a rare bright path missed makes it small and the weight large), and little weight.
pub const WEIGHTED_ITERATIONS: usize = 4;

/// The films combined with the weights of [`Combine::Weighted`]: per pixel and channel the
/// weighted mean, the variance of the mean `sum_i w_i^2 Var(I_i) / (sum_i w_i)^2` and the
/// total count (a Welford state with that mean and variance of the mean).
pub fn inverse_variance(films: &[Film]) -> Film {
    let Some(first) = films.first() else {
        return Film::new(0, 0);
    };
    let mut pooled = first.clone();
    for f in &films[1..] {
        for (p, q) in pooled.pixels.iter_mut().zip(&f.pixels) {
            *p = p.merge(q);
        }
    }
    let weights: Vec<f64> = films
        .iter()
        .map(|f| {
            let n = f.pixels.iter().map(|p| p.count()).sum::<u64>() as f64
                / f.pixels.len().max(1) as f64;
            let mut v = 0.0;
            for (p, m) in f.pixels.iter().zip(&pooled.pixels) {
                for (e, mean) in p.channels.iter().zip(m.mean()) {
                    v += e.variance() / (mean * mean + 0.01);
                }
            }
            let v = v / (3 * f.pixels.len().max(1)) as f64;
            // A film with no spread (too few samples, or a black image) takes the weight
            // of its samples alone.
            if v > 0.0 { n / v } else { n }
        })
        .collect();
    let total: f64 = weights.iter().sum();
    if total <= 0.0 {
        return pooled; // no samples at all
    }
    let mut out = Film::new(first.width, first.height);
    for (k, pixel) in out.pixels.iter_mut().enumerate() {
        for c in 0..3 {
            let (mut mean, mut var, mut count) = (0.0, 0.0, 0u64);
            for (f, w) in films.iter().zip(&weights) {
                let e = &f.pixels[k].channels[c];
                let w = w / total;
                mean += w * e.mean;
                var += w * w * e.variance_of_mean();
                count += e.count;
            }
            let n = count as f64;
            pixel.channels[c] = Estimate::from_state(count, mean, var * n * (n - 1.0).max(0.0));
        }
    }
    out
}

/// Path guiding (Müller, Gross and Novák 2017) on stage 4's path loop with roulette
/// ([`GuidedRoulette`]: the learned rule, or stage 5's).
///
/// The estimator of every pixel is the path loop's,
///
/// ```text
/// L ≈ sum over vertices x_k of beta_k (w_e Le(x_k) + w_l Ld(x_k)),
/// beta_{k+1} = beta_k fr(x_k) |cos(theta_k)| / q(w_k) / (1 - q_rr),
/// q(w) = alpha p_bsdf(w) + (1 - alpha) p_guide(x_k, w)
/// ```
///
/// with the directions drawn from the one-sample mixture `q` of BSDF sampling and the learned
/// incident radiance ([`Guide`]); unbiased for any learned distribution, since `q` is the
/// density the directions were drawn with and BSDF sampling keeps every direction the BSDF
/// reaches possible.
///
/// Iteration `k` renders `2^k` passes of `pass_spp` samples per pixel with the SD-tree built
/// by iteration `k - 1` (iteration 0 samples the BSDF alone), recording into the tree for
/// iteration `k + 1`. The last iteration gets at least half the budget: with a sample
/// budget, an iteration that would leave less than twice its own length takes all that
/// remains (as in the paper); with a time limit, training stops once it would pass half the
/// time (training counts in the time), and the last iteration renders until the limit. The
/// image is the last iteration's alone, every iteration's samples averaged, or the last
/// few iterations weighted by their inverse variance ([`Combine`], `--iterations
/// last|all|weighted`).
#[derive(Clone, Debug)]
pub struct PathGuiding {
    /// Longest path kept, in bounces.
    pub max_depth: u32,
    /// Estimators combined at each vertex (light sampling, direction sampling, both).
    pub sampling: Sampling,
    /// Stage 5's roulette, or the learned rule.
    pub roulette: GuidedRoulette,
    /// How light samples choose a light.
    pub lights: LightSampler,
    /// How the guide learns.
    pub training: Training,
}

/// What one finished iteration rendered, for a caller that watches the learning.
pub struct Iteration<'a> {
    /// Its index `k` (from 0).
    pub index: u32,
    /// Its samples per pixel.
    pub spp: u32,
    /// Seconds on the render's clock since the render began, when it ended.
    pub seconds: f64,
    /// Its image (with [`Combine::All`], that of every iteration so far; with
    /// [`Combine::Weighted`], the weighted combination of the last ones so far).
    pub film: &'a Film,
    /// The tree it sampled from (its sampling trees) and recorded into (its building trees).
    pub tree: &'a SdTree,
    /// Whether it was the last (its image is the render's).
    pub last: bool,
}

impl PathGuiding {
    /// The path loop with the guide and recorder `recorder`, sampling from `tree`.
    fn tracer<'a, R: Recorder>(
        &self,
        tree: &'a SdTree,
        recorder: R,
    ) -> PathTracer<GuidedRoulette, Guide<'a>, R> {
        PathTracer {
            max_depth: self.max_depth,
            sampling: self.sampling,
            lights: self.lights.clone(),
            termination: self.roulette,
            directions: Guide {
                tree,
                fraction: self.training.fraction,
            },
            recorder,
        }
    }

    /// Renders as [`Technique::render`] does, calling `on_iteration` after every iteration.
    pub fn render_iterations(
        &self,
        scene: &Scene,
        settings: &RenderSettings,
        progress: &Progress<'_>,
        mut on_iteration: impl FnMut(&Iteration<'_>),
    ) -> Render {
        let watch = Stopwatch::start(settings.clock, settings.threads);
        let renderer = Renderer::new(scene, settings);
        let t = &self.training;
        let pass_spp = t.pass_spp.max(1);
        let mut tree = SdTree::new(scene.bounds(), t.orientation);
        let mut stats = RenderStats::default();
        let mut film = Film::new(settings.width, settings.height);
        // Combine::Weighted: the last iterations' films.
        let mut kept: VecDeque<Film> = VecDeque::new();
        let (mut done, mut k) = (0u32, 0u32);
        let (mut training_seconds, mut last_length) = (0.0f64, 0.0f64);
        let (mut peak_memory, mut peak_nodes, mut records) = (0usize, 0usize, 0u64);
        // Room for the next pass's records in each tile: the previous pass's largest.
        let mut room = (0usize, 0usize);
        // The learned roulette's estimate of each pixel: the image after the last finished
        // iteration (with `Combine::All`, of every iteration so far).
        let mut pixels: Vec<f32> = Vec::new();
        let tiles_done = AtomicUsize::new(0);
        let tile_count = renderer.tile_count();
        loop {
            let remaining = settings.spp - done;
            let planned = pass_spp.saturating_mul(1 << k.min(24));
            let mut last = remaining.saturating_sub(planned) < planned.saturating_mul(2);
            if let Some(limit) = settings.time_limit {
                last |= k > 0 && training_seconds + 2.0 * last_length > 0.5 * limit;
            }
            if !last {
                let split = (k > 0).then(|| {
                    t.split * (f64::from(1u32 << k.min(24)) * f64::from(pass_spp) / 4.0).sqrt()
                });
                tree.prepare(split, &t.growth);
                peak_memory = peak_memory.max(tree.memory());
                peak_nodes = peak_nodes.max(tree.node_count());
            }
            if t.combine != Combine::All {
                film = Film::new(settings.width, settings.height);
            }
            let start = watch.seconds();
            let mut target = if last { remaining } else { planned };
            let mut rendered = 0u32;
            while rendered < target {
                let mut n = pass_spp.min(target - rendered);
                if let Some(limit) = settings.time_limit {
                    let now = watch.seconds();
                    let per_spp = if rendered > 0 {
                        (now - start) / f64::from(rendered)
                    } else if k > 0 {
                        last_length / f64::from(pass_spp << (k - 1).min(24))
                    } else {
                        0.0
                    };
                    if !last && now + per_spp * f64::from(n) > 0.5 * limit && per_spp > 0.0 {
                        last = true;
                        target = remaining;
                    }
                    if last {
                        if rendered == 0 {
                            n = 1;
                        } else {
                            let affordable = ((limit - now) / per_spp.max(1e-12)).floor();
                            if affordable < 1.0 {
                                break;
                            }
                            n = (affordable.min(f64::from(u32::MAX)) as u32)
                                .min(rendered.max(pass_spp))
                                .min(target - rendered);
                        }
                    }
                }
                let range = done + rendered..done + rendered + n;
                let estimate = |pixel: usize| pixels.get(pixel).copied().filter(|&i| i > 0.0);
                let tile_done = || {
                    let d = tiles_done.fetch_add(1, Ordering::Relaxed) + 1;
                    progress(match settings.time_limit {
                        Some(limit) => (watch.seconds() / limit).min(1.0),
                        None => {
                            let per_tile = f64::from(n) / tile_count as f64;
                            (f64::from(done + rendered) + per_tile * d as f64)
                                / f64::from(settings.spp.max(1))
                        }
                    });
                };
                tiles_done.store(0, Ordering::Relaxed);
                let pass = if last {
                    let tracer = self.tracer(&tree, NoRecorder);
                    renderer
                        .pass(
                            &mut film,
                            range,
                            || (),
                            |_, pixel, ray, sampler| {
                                tracer.trace(ray, estimate(pixel), scene, sampler).0
                            },
                            &tile_done,
                        )
                        .1
                } else {
                    let recorder = GuideRecorder {
                        tree: &tree,
                        fraction: t.fraction,
                        filter: t.filter,
                    };
                    let tracer = self.tracer(&tree, recorder);
                    let (tiles, pass) = renderer.pass(
                        &mut film,
                        range,
                        || TileRecords::with_capacity(room.0, room.1),
                        |state, pixel, ray, sampler| {
                            let (l, path) = tracer.trace(ray, estimate(pixel), scene, sampler);
                            tracer.recorder.commit(&path, sampler, state);
                            l
                        },
                        &tile_done,
                    );
                    room = merge(&mut tree, &tiles);
                    pass
                };
                add(&mut stats, &pass);
                rendered += n;
            }
            done += rendered;
            let now = watch.seconds();
            if !last {
                records += tree.recorded();
            }
            if t.combine == Combine::Weighted {
                if kept.len() == WEIGHTED_ITERATIONS {
                    kept.pop_front();
                }
                kept.push_back(std::mem::replace(
                    &mut film,
                    Film::new(settings.width, settings.height),
                ));
                film = inverse_variance(kept.make_contiguous());
            }
            if self.roulette.learned && !last {
                pixels = pixel_estimates(&film, PIXEL_ESTIMATE_RADIUS);
            }
            on_iteration(&Iteration {
                index: k,
                spp: rendered,
                seconds: now,
                film: &film,
                tree: &tree,
                last,
            });
            if last {
                break;
            }
            tree.build();
            training_seconds = watch.seconds();
            last_length = training_seconds - start;
            k += 1;
        }
        stats.spp = done;
        stats.samples = u64::from(settings.width) * u64::from(settings.height) * u64::from(done);
        (stats.seconds, stats.wall_seconds, stats.cpu_seconds) = watch.read();
        stats.details = vec![
            ("guiding_iterations", f64::from(k + 1)),
            (
                "guiding_final_spp",
                film.pixels.first().map_or(0.0, |p| p.count() as f64),
            ),
            ("guiding_training_seconds", training_seconds),
            (
                "guiding_training_share",
                training_seconds / stats.seconds.max(1e-9),
            ),
            ("guiding_spatial_leaves", tree.leaves().len() as f64),
            ("guiding_nodes", peak_nodes as f64),
            ("guiding_memory_mb", peak_memory as f64 / 1e6),
            ("guiding_records", records as f64),
            ("guiding_rho", f64::from(tree.rho())),
        ];
        Render { film, stats }
    }
}

/// The radius of the box around a pixel over which [`pixel_estimates`] averages: 5 x 5
/// pixels.
pub const PIXEL_ESTIMATE_RADIUS: usize = 2;

/// The learned roulette's estimate `I` of every pixel (row-major): the channel average of
/// `film`'s means, averaged over the box of `radius` pixels around it (clipped at the
/// image's edges). An estimate from a few samples per pixel is noisy: a pixel whose samples
/// missed the light would spare every path, one whose samples found it by luck would end
/// the paths that could find it again.
pub fn pixel_estimates(film: &Film, radius: usize) -> Vec<f32> {
    let (w, h) = (film.width as usize, film.height as usize);
    let mean: Vec<f64> = film
        .pixels
        .iter()
        .map(|p| p.mean().iter().sum::<f64>() / 3.0)
        .collect();
    let mut out = Vec::with_capacity(mean.len());
    for y in 0..h {
        for x in 0..w {
            let rows = y.saturating_sub(radius)..(y + radius + 1).min(h);
            let columns = x.saturating_sub(radius)..(x + radius + 1).min(w);
            let n = rows.len() * columns.len();
            let sum: f64 = rows
                .flat_map(|yy| mean[yy * w + columns.start..yy * w + columns.end].iter())
                .sum();
            out.push((sum / n as f64) as f32);
        }
    }
    out
}

/// Merges the tiles' records into the tree in tile order, and returns the most records and
/// fraction samples one tile held (room to reserve for the next pass).
fn merge(tree: &mut SdTree, tiles: &[TileRecords]) -> (usize, usize) {
    let mut room = (0, 0);
    for tile in tiles {
        tree.merge(&tile.records);
        for s in &tile.fractions {
            tree.leaf_mut(s.leaf as usize).fraction.learn(s);
        }
        room = (
            room.0.max(tile.records.len()),
            room.1.max(tile.fractions.len()),
        );
    }
    room
}

fn add(stats: &mut RenderStats, pass: &PassStats) {
    stats.rays += pass.rays;
    stats.nonfinite_samples += pass.nonfinite_samples;
}

impl Technique for PathGuiding {
    fn name(&self) -> String {
        let filter = match self.training.filter {
            SpatialFilter::None => "",
            SpatialFilter::Stochastic => "-filtered",
        };
        let combine = match self.training.combine {
            Combine::Last => "",
            Combine::All => "-all",
            Combine::Weighted => "-weighted",
        };
        format!(
            "path-{}-d{}{}{}{filter}{combine}",
            self.sampling.name(),
            depth_name(self.max_depth),
            self.roulette.name(),
            self.training.fraction.name()
        )
    }

    fn render(
        &mut self,
        scene: &Scene,
        settings: &RenderSettings,
        progress: &Progress<'_>,
    ) -> Render {
        self.render_iterations(scene, settings, progress, |_| {})
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use russian_roulette::iterative_pt::pt_core::Rgb;

    /// A 2 x 1 film whose pixels got the given samples (the same in every channel).
    fn film(samples: &[[f32; 2]]) -> Film {
        let mut f = Film::new(2, 1);
        for s in samples {
            for (p, &x) in f.pixels.iter_mut().zip(s) {
                p.add(Rgb::splat(x));
            }
        }
        f
    }

    /// The pixel estimates average the channel means over the box around each pixel,
    /// clipped at the edges: a 2 x 1 image of 0 and 6 (one sample each) is 3 in both pixels
    /// with radius 1, itself with radius 0.
    #[test]
    fn pixel_estimates_average_the_box_around_a_pixel() {
        let mut f = Film::new(2, 1);
        f.pixels[1].add(Rgb::new(3.0, 6.0, 9.0));
        f.pixels[0].add(Rgb::BLACK);
        assert_eq!(pixel_estimates(&f, 1), vec![3.0, 3.0]);
        assert_eq!(pixel_estimates(&f, 0), vec![0.0, 6.0]);
    }

    /// Two images of one value, one six times noisier per sample (variance 8 against 4 / 3)
    /// with half the samples: the weights are `N_i / v_i`, 1 : 12, so the combination's mean is the weighted mean
    /// and its variance of the mean `sum w_i^2 Var(I_i) / (sum w_i)^2`, below both.
    #[test]
    fn inverse_variance_weights_by_samples_over_variance() {
        let noisy = film(&[[0.0, 0.0], [4.0, 4.0]]);
        let quiet = film(&[[1.0, 1.0], [3.0, 3.0], [1.0, 1.0], [3.0, 3.0]]);
        let c = inverse_variance(&[noisy.clone(), quiet.clone()]);
        let (wn, wq) = (1.0 / 13.0, 12.0 / 13.0);
        for k in 0..2 {
            let (n, q, e) = (
                &noisy.pixels[k].channels[0],
                &quiet.pixels[k].channels[0],
                &c.pixels[k].channels[0],
            );
            assert!((e.mean - (wn * n.mean + wq * q.mean)).abs() < 1e-12);
            let var = wn * wn * n.variance_of_mean() + wq * wq * q.variance_of_mean();
            assert!((e.variance_of_mean() - var).abs() < 1e-12 * var.max(1.0));
            assert!(e.variance_of_mean() < q.variance_of_mean());
            assert_eq!(e.count, 6);
        }
        // One film is itself; films without spread are weighted by their samples.
        assert_eq!(
            inverse_variance(std::slice::from_ref(&quiet)).pixels[0].mean(),
            quiet.pixels[0].mean()
        );
        let flat = inverse_variance(&[film(&[[1.0, 1.0]]), film(&[[4.0, 4.0]; 3])]);
        assert!((flat.pixels[1].channels[2].mean - 3.25).abs() < 1e-12);
    }
}
