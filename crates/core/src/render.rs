//! The parallel renderer: tiles over rayon, one seeded sampler per (pixel, sample), samples
//! added to the film in passes.
//!
//! [`Renderer::pass`] adds a range of sample indices to every pixel of a [`Film`]; it is the
//! building block of every [`Technique`](crate::technique::Technique): [`render`] runs a
//! per-sample [`Integrator`] in one pass (or in passes until a time limit), a learning
//! technique alternates passes with training. Each pixel's samples are added in sample
//! order whatever the pass sizes, so an image is bit-identical for any thread count and any
//! split into passes.

use crate::camera::Camera;
use crate::color::Rgb;
use crate::film::{Film, PixelStats};
use crate::filter::Filter;
use crate::integrator::Integrator;
use crate::ray::Ray;
use crate::sampler::{PixelSamples, Sampler, SamplerKind};
use crate::scene::Scene;
use crate::stats::{self, RayCounts};
use glam::Vec2;
use rayon::prelude::*;
use std::ops::Range;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Mutex, PoisonError};
use std::time::Instant;

/// Edge length of a square render tile, in pixels.
pub const TILE: u32 = 16;

/// Reports progress as the fraction of the work done, in `[0, 1]`.
pub type Progress<'a> = dyn Fn(f64) + Sync + 'a;

/// The pixels of one tile just finished by a pass, for a live view.
#[derive(Clone, Copy, Debug)]
pub struct TileView<'a> {
    /// Left column.
    pub x0: u32,
    /// Top row.
    pub y0: u32,
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// The tile's pixels with every sample so far, row-major.
    pub pixels: &'a [PixelStats],
}

/// Sees each tile as it finishes (called from the worker threads).
pub type TileObserver<'a> = dyn Fn(&TileView<'_>) + Sync + 'a;

/// What to render.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RenderSettings {
    /// Image width in pixels.
    pub width: u32,
    /// Image height in pixels.
    pub height: u32,
    /// Samples per pixel (with a time limit: at most this many).
    pub spp: u32,
    /// Seed of every random stream.
    pub seed: u64,
    /// Worker threads; 0 means one per core.
    pub threads: usize,
    /// Stop adding samples once this many seconds have passed on `clock` (progressive
    /// rendering); `None` renders all `spp`.
    pub time_limit: Option<f64>,
    /// The clock of `time_limit` and of [`RenderStats::seconds`].
    pub clock: Clock,
    /// The sample generator.
    pub sampler: SamplerKind,
    /// Stop sampling each pixel once its estimated relative error is small enough
    /// ([`Adaptive`]); `None` gives every pixel the same samples.
    pub adaptive: Option<Adaptive>,
    /// Render only the sample indices `start..end` of `0..spp` in every pixel (one part of
    /// a render split over machines, with the random streams of the full render); `None`
    /// renders all `spp`.
    pub sample_range: Option<(u32, u32)>,
}

/// Adaptive sampling: after `min_spp` samples, and then after each pass (passes double the
/// samples taken), a pixel whose estimated relative standard error
/// `e = (sum_c s_c / 3) / sqrt(m^2 + 0.01)` is at most `target_relerr` takes no more samples.
/// Here `s_c` is the standard error of channel `c`'s mean (from the film's per-pixel
/// variance), `m` the mean over the channels, and the `0.01` is relMSE's floor for dark
/// pixels. The mean of the channels' standard errors bounds the standard error of their mean
/// whatever their correlation. See docs/sampling.md for what the stopping rule does to bias.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Adaptive {
    /// The relative standard error at which a pixel stops.
    pub target_relerr: f64,
    /// Samples every pixel takes before its error is first estimated (at least 2).
    pub min_spp: u32,
}

/// Why adaptive sampling settings were refused.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum AdaptiveError {
    /// The target is not a positive finite number.
    #[error("--target-relerr {0}: must be a positive number")]
    Target(f64),
    /// Fewer than 2 samples cannot estimate a variance.
    #[error("--min-spp {0}: must be at least 2 (a variance needs two samples)")]
    MinSpp(u32),
}

impl Adaptive {
    /// Checked settings: `target_relerr > 0` and finite, `min_spp >= 2`.
    pub fn new(target_relerr: f64, min_spp: u32) -> Result<Self, AdaptiveError> {
        if !(target_relerr.is_finite() && target_relerr > 0.0) {
            return Err(AdaptiveError::Target(target_relerr));
        }
        if min_spp < 2 {
            return Err(AdaptiveError::MinSpp(min_spp));
        }
        Ok(Adaptive {
            target_relerr,
            min_spp,
        })
    }

    /// The estimated relative standard error of a pixel's mean (see [`Adaptive`]).
    pub fn relative_error(p: &PixelStats) -> f64 {
        let var = p.variance_of_mean();
        let mean = p.mean();
        let s = var.iter().map(|v| v.max(0.0).sqrt()).sum::<f64>() / 3.0;
        let m = mean.iter().sum::<f64>() / 3.0;
        s / (m * m + 0.01).sqrt()
    }

    /// Whether a pixel has taken enough samples.
    pub fn converged(&self, p: &PixelStats) -> bool {
        p.count() >= u64::from(self.min_spp) && Self::relative_error(p) <= self.target_relerr
    }
}

/// How the seconds of a render are counted.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Clock {
    /// Wall-clock time.
    #[default]
    Wall,
    /// The process's CPU time divided by the worker threads: on an idle machine the same as
    /// wall-clock time, on a loaded one the time the work itself took, so that equal-time
    /// comparisons stay fair while other programs compete for the cores.
    Cpu,
}

/// A running measurement of seconds on a [`Clock`], started with a render.
pub struct Stopwatch {
    clock: Clock,
    threads: f64,
    wall: Instant,
    cpu: cpu_time::ProcessTime,
}

impl Stopwatch {
    /// Starts now, for a render on `threads` worker threads (0: one per core).
    pub fn start(clock: Clock, threads: usize) -> Self {
        let threads = if threads == 0 {
            std::thread::available_parallelism().map_or(1, |n| n.get())
        } else {
            threads
        };
        Stopwatch {
            clock,
            threads: threads as f64,
            wall: Instant::now(),
            cpu: cpu_time::ProcessTime::now(),
        }
    }

    /// Seconds on the stopwatch's clock.
    pub fn seconds(&self) -> f64 {
        self.read().0
    }

    /// Seconds on the stopwatch's clock, wall-clock seconds and CPU seconds, read together.
    pub fn read(&self) -> (f64, f64, f64) {
        let (wall, cpu) = (self.wall_seconds(), self.cpu_seconds());
        let seconds = match self.clock {
            Clock::Wall => wall,
            Clock::Cpu => cpu / self.threads,
        };
        (seconds, wall, cpu)
    }

    /// Wall-clock seconds since the start.
    pub fn wall_seconds(&self) -> f64 {
        self.wall.elapsed().as_secs_f64()
    }

    /// CPU seconds of the process since the start, summed over its threads.
    pub fn cpu_seconds(&self) -> f64 {
        self.cpu.elapsed().as_secs_f64()
    }
}

impl RenderSettings {
    /// `width` x `height` at `spp` samples per pixel, seed 0, every core, no time limit.
    pub fn new(width: u32, height: u32, spp: u32) -> Self {
        RenderSettings {
            width,
            height,
            spp,
            seed: 0,
            threads: 0,
            time_limit: None,
            clock: Clock::Wall,
            sampler: SamplerKind::default(),
            adaptive: None,
            sample_range: None,
        }
    }
}

/// What a render cost and what it dropped.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RenderStats {
    /// Seconds on the settings' clock.
    pub seconds: f64,
    /// Wall-clock seconds.
    pub wall_seconds: f64,
    /// CPU seconds of the whole process, summed over its threads.
    pub cpu_seconds: f64,
    /// Samples per pixel rendered (below the settings' `spp` when a time limit stopped it).
    pub spp: u32,
    /// Samples taken (pixels x spp).
    pub samples: u64,
    /// Rays traced by kind.
    pub rays: RayCounts,
    /// Samples whose value was NaN or infinite: counted and left out of the film.
    pub nonfinite_samples: u64,
    /// Counters of the technique's own (e.g. a learned structure's size), by name.
    pub details: Vec<(&'static str, f64)>,
}

impl RenderStats {
    /// Samples per second (on the settings' clock).
    pub fn samples_per_second(&self) -> f64 {
        self.samples as f64 / self.seconds.max(1e-9)
    }

    /// Rays per second (on the settings' clock).
    pub fn rays_per_second(&self) -> f64 {
        self.rays.total() as f64 / self.seconds.max(1e-9)
    }
}

/// A finished render.
#[derive(Clone, Debug)]
pub struct Render {
    /// The image with per-pixel statistics.
    pub film: Film,
    /// Cost and counters.
    pub stats: RenderStats,
}

/// What one pass traced and dropped.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct PassStats {
    /// Rays traced by kind.
    pub rays: RayCounts,
    /// Samples that were NaN or infinite (left out of the film).
    pub nonfinite_samples: u64,
}

/// Renders passes of samples of one scene at one resolution on a pool of threads.
pub struct Renderer {
    settings: RenderSettings,
    camera: Camera,
    filter: Filter,
    tiles: Vec<(u32, u32)>,
    samples: PixelSamples,
    pool: rayon::ThreadPool,
}

impl Renderer {
    /// A renderer of `scene` with `settings` (resolution, seed, threads).
    ///
    /// # Panics
    /// If the operating system refuses to start the worker threads.
    pub fn new(scene: &Scene, settings: &RenderSettings) -> Self {
        let s = settings;
        let tiles = (0..s.height.div_ceil(TILE))
            .flat_map(|ty| (0..s.width.div_ceil(TILE)).map(move |tx| (tx * TILE, ty * TILE)))
            .collect();
        Renderer {
            settings: *settings,
            camera: Camera::new(&scene.camera, s.width, s.height),
            filter: scene.filter,
            tiles,
            samples: PixelSamples::new(s.sampler, s.spp),
            pool: rayon::ThreadPoolBuilder::new()
                .num_threads(s.threads)
                .build()
                .expect("a thread pool can be created"),
        }
    }

    /// Number of tiles of a pass.
    pub fn tile_count(&self) -> usize {
        self.tiles.len()
    }

    /// Adds samples `samples` (indices, the same in every pixel) to every pixel of `film`.
    ///
    /// The same as [`Renderer::pass_where`] with every pixel active.
    ///
    /// # Panics
    /// If `film` does not have the renderer's resolution.
    pub fn pass<S, N, L>(
        &self,
        film: &mut Film,
        samples: Range<u32>,
        new_tile: N,
        li: L,
        tile_done: &(dyn Fn() + Sync),
    ) -> (Vec<S>, PassStats)
    where
        S: Send,
        N: Fn() -> S + Sync,
        L: Fn(&mut S, usize, &Ray, &mut Sampler) -> Rgb + Sync,
    {
        self.pass_where(film, samples, None, new_tile, li, &|_| tile_done())
    }

    /// [`Renderer::pass`], showing each finished tile's pixels to `tile_done`.
    ///
    /// # Panics
    /// If `film` does not have the renderer's resolution.
    pub fn pass_observed<S, N, L>(
        &self,
        film: &mut Film,
        samples: Range<u32>,
        new_tile: N,
        li: L,
        tile_done: &TileObserver<'_>,
    ) -> (Vec<S>, PassStats)
    where
        S: Send,
        N: Fn() -> S + Sync,
        L: Fn(&mut S, usize, &Ray, &mut Sampler) -> Rgb + Sync,
    {
        self.pass_where(film, samples, None, new_tile, li, tile_done)
    }

    /// Adds samples `samples` (indices, the same in every pixel) to the pixels of `film` that
    /// `active` marks (row-major, one flag per pixel; `None`: every pixel).
    ///
    /// Each tile gets a fresh state from `new_tile`; `li(state, pixel, ray, sampler)` estimates
    /// the radiance along a camera ray through pixel `pixel` (its row-major index); the tiles' states are returned in tile order (row-major),
    /// so merging them in that order is deterministic. `tile_done` is shown each finished
    /// tile's pixels.
    ///
    /// # Panics
    /// If `film` (or `active`) does not have the renderer's resolution.
    pub fn pass_where<S, N, L>(
        &self,
        film: &mut Film,
        samples: Range<u32>,
        active: Option<&[bool]>,
        new_tile: N,
        li: L,
        tile_done: &TileObserver<'_>,
    ) -> (Vec<S>, PassStats)
    where
        S: Send,
        N: Fn() -> S + Sync,
        L: Fn(&mut S, usize, &Ray, &mut Sampler) -> Rgb + Sync,
    {
        let s = &self.settings;
        assert_eq!((film.width, film.height), (s.width, s.height), "film size");
        if let Some(a) = active {
            assert_eq!(a.len(), film.pixels.len(), "one activity flag per pixel");
        }
        let width = s.width as usize;
        // Tiles read their pixels from the film and write them back under a lock (two short
        // copies per tile), through a buffer each rayon job reuses: a pass allocates no
        // per-tile images, and the film's memory is written once, not copied again after
        // the pass (at 640 x 480 and 1 spp that copy and its page faults were a tenth of the
        // frame's CPU time).
        let film_pixels = Mutex::new(&mut film.pixels);
        let results: Vec<(S, PassStats)> = self.pool.install(|| {
            self.tiles
                .par_iter()
                .map_init(
                    || Vec::with_capacity((TILE * TILE) as usize),
                    |pixels: &mut Vec<PixelStats>, &(x0, y0)| {
                        stats::take_thread_counts();
                        let (w, h) = (TILE.min(s.width - x0), TILE.min(s.height - y0));
                        let rows = || (y0..y0 + h).map(|y| y as usize * width + x0 as usize);
                        pixels.clear();
                        {
                            let film = film_pixels.lock().unwrap_or_else(PoisonError::into_inner);
                            for row in rows() {
                                pixels.extend_from_slice(&film[row..row + w as usize]);
                            }
                        }
                        let mut state = new_tile();
                        let mut nonfinite = 0;
                        for (k, px) in pixels.iter_mut().enumerate() {
                            let (x, y) = (x0 + k as u32 % w, y0 + k as u32 / w);
                            let pixel_index = y as u64 * s.width as u64 + x as u64;
                            let on = active.is_none_or(|a| a[pixel_index as usize]);
                            for i in samples.clone().filter(|_| on) {
                                let mut sampler =
                                    self.samples.sampler(s.seed, pixel_index, u64::from(i));
                                let film_pos = Vec2::new(x as f32, y as f32)
                                    + self.filter.sample(&mut sampler);
                                // A pinhole camera ignores its lens sample: its dimension
                                // is skipped, not computed, and the later ones keep their
                                // numbers.
                                let u_lens = if self.camera.has_lens() {
                                    sampler.next_2d()
                                } else {
                                    sampler.skip_2d();
                                    Vec2::ZERO
                                };
                                let ray = self.camera.ray(film_pos, u_lens);
                                let l = li(&mut state, pixel_index as usize, &ray, &mut sampler);
                                if l.is_finite() {
                                    px.add(l);
                                } else {
                                    nonfinite += 1;
                                }
                            }
                        }
                        let rays = stats::take_thread_counts();
                        {
                            let mut film =
                                film_pixels.lock().unwrap_or_else(PoisonError::into_inner);
                            for (row, tile_row) in rows().zip(pixels.chunks(w as usize)) {
                                film[row..row + w as usize].copy_from_slice(tile_row);
                            }
                        }
                        tile_done(&TileView {
                            x0,
                            y0,
                            width: w,
                            height: h,
                            pixels,
                        });
                        let stats = PassStats {
                            rays,
                            nonfinite_samples: nonfinite,
                        };
                        (state, stats)
                    },
                )
                .collect()
        });
        let mut total = PassStats::default();
        let mut states = Vec::with_capacity(results.len());
        for (state, stats) in results {
            total.rays += stats.rays;
            total.nonfinite_samples += stats.nonfinite_samples;
            states.push(state);
        }
        (states, total)
    }
}

/// Renders `scene` with the per-sample estimator `integrator`: all of `settings.spp` in one
/// pass, or, with a time limit, in passes (1 sample per pixel first, then as many as the
/// time left allows, at most doubling) until the time is up or `spp` is reached.
///
/// With [`Adaptive`] sampling the first pass takes `min_spp` samples and each later pass at
/// most doubles the samples, adding them only to the pixels that have not yet converged;
/// the render stops when every pixel has converged, `spp` is reached or the time is up.
///
/// The result is bit-identical for any thread count: every sample draws from its own
/// [`Sampler`] stream, and each pixel's samples are accumulated in sample order.
pub fn render<I: Integrator + ?Sized>(
    scene: &Scene,
    integrator: &I,
    settings: &RenderSettings,
    progress: &Progress<'_>,
) -> Render {
    render_observed(scene, integrator, settings, progress, &|_| {})
}

/// [`render`], showing each finished tile of every pass to `on_tile` (a live view).
pub fn render_observed<I: Integrator + ?Sized>(
    scene: &Scene,
    integrator: &I,
    settings: &RenderSettings,
    progress: &Progress<'_>,
    on_tile: &TileObserver<'_>,
) -> Render {
    let watch = Stopwatch::start(settings.clock, settings.threads);
    let renderer = Renderer::new(scene, settings);
    let mut film = Film::new(settings.width, settings.height);
    let mut stats = RenderStats::default();
    let mut active = settings.adaptive.map(|_| vec![true; film.pixels.len()]);
    let mut active_pixels = film.pixels.len() as u64;
    let (first, end) = settings.sample_range.unwrap_or((0, settings.spp));
    let first_pass = settings.adaptive.map_or(1, |a| a.min_spp);
    let mut done = first;
    while done < end && active_pixels > 0 {
        let taken = done - first;
        let n = if taken == 0 {
            match (settings.time_limit, settings.adaptive) {
                (None, None) => end - first,
                _ => first_pass,
            }
        } else {
            match settings.time_limit {
                None => taken,
                Some(limit) => {
                    let elapsed = watch.seconds();
                    let per_sample = elapsed / stats.samples.max(1) as f64;
                    let affordable =
                        ((limit - elapsed) / per_sample / active_pixels as f64).floor();
                    if affordable < 1.0 {
                        break;
                    }
                    (affordable.min(f64::from(u32::MAX)) as u32).min(taken)
                }
            }
        }
        .min(end - done);
        let tile_count = renderer.tile_count() as f64;
        let tiles_done = AtomicUsize::new(0);
        let tile_done = |tile: &TileView<'_>| {
            let t = tiles_done.fetch_add(1, Ordering::Relaxed) + 1;
            progress(match settings.time_limit {
                None => {
                    (f64::from(taken) + f64::from(n) * t as f64 / tile_count)
                        / f64::from(end - first)
                }
                Some(limit) => (watch.seconds() / limit).min(1.0),
            });
            on_tile(tile);
        };
        let (_, pass) = renderer.pass_where(
            &mut film,
            done..done + n,
            active.as_deref(),
            || (),
            |_, _, ray, sampler| integrator.li(ray, scene, sampler),
            &tile_done,
        );
        stats.rays += pass.rays;
        stats.nonfinite_samples += pass.nonfinite_samples;
        stats.samples += active_pixels * u64::from(n);
        done += n;
        if let (Some(adaptive), Some(active)) = (&settings.adaptive, &mut active) {
            for (on, p) in active.iter_mut().zip(&film.pixels) {
                if *on && adaptive.converged(p) {
                    *on = false;
                    active_pixels -= 1;
                }
            }
        }
    }
    stats.spp = done - first;
    (stats.seconds, stats.wall_seconds, stats.cpu_seconds) = watch.read();
    Render { film, stats }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::builtin;
    use crate::integrator::{Aov, DebugIntegrator};

    /// An image rendered in passes of 1, 2 and 5 samples equals the one rendered in one pass
    /// of 8, bit for bit, with every sampler (the stratified one stratifies over the 8).
    #[test]
    fn passes_add_up_to_one_render() {
        let scene = builtin::load("cornell").expect("built-in");
        for sampler in SamplerKind::ALL {
            let settings = RenderSettings {
                sampler,
                ..RenderSettings::new(20, 18, 8)
            };
            let integrator = DebugIntegrator { aov: Aov::Normals };
            let whole = render(&scene, &integrator, &settings, &|_| {});
            let renderer = Renderer::new(&scene, &settings);
            let mut film = Film::new(20, 18);
            for samples in [0..1, 1..3, 3..8] {
                renderer.pass(
                    &mut film,
                    samples,
                    || (),
                    |_, _, ray, sampler| integrator.li(ray, &scene, sampler),
                    &|| {},
                );
            }
            assert_eq!(film, whole.film, "{sampler}");
            assert_eq!(whole.stats.spp, 8);
        }
    }

    /// Adaptive sampling: with a target no pixel can miss, every pixel stops at the minimum;
    /// with one no pixel can meet, every pixel of the distance image (each sample sees a
    /// different distance) takes all samples (5 passes: 4, 4, 8, 16, 32 of the 64); in the
    /// albedo image, pixels inside a flat wall (all samples equal, no error) stop at the
    /// minimum and pixels on an edge between walls go on.
    #[test]
    fn adaptive_sampling_stops_pixels_by_their_error() {
        let scene = builtin::load("cornell").expect("built-in");
        let counts = |target, aov| {
            let settings = RenderSettings {
                adaptive: Some(Adaptive::new(target, 4).expect("valid")),
                ..RenderSettings::new(12, 10, 64)
            };
            let r = render(&scene, &DebugIntegrator { aov }, &settings, &|_| {});
            let counts: Vec<u64> = r.film.pixels.iter().map(PixelStats::count).collect();
            assert_eq!(r.stats.samples, counts.iter().sum::<u64>());
            counts
        };
        assert!(counts(1e9, Aov::Normals).iter().all(|&c| c == 4));
        assert!(counts(1e-9, Aov::Distance).iter().all(|&c| c == 64));
        let albedo = counts(1e-9, Aov::Albedo);
        assert!(albedo.contains(&4) && albedo.contains(&64), "{albedo:?}");
    }

    #[test]
    fn bad_adaptive_settings_name_the_value() {
        let e = Adaptive::new(0.0, 16).unwrap_err().to_string();
        assert!(e.contains("--target-relerr 0"), "{e}");
        let e = Adaptive::new(f64::NAN, 16).unwrap_err().to_string();
        assert!(e.contains("NaN"), "{e}");
        let e = Adaptive::new(0.1, 1).unwrap_err().to_string();
        assert!(e.contains("--min-spp 1"), "{e}");
    }

    /// Parts rendered with sample ranges hold exactly the samples of the full render: their
    /// merge has the full render's counts and, within rounding, its statistics.
    #[test]
    fn sample_ranges_are_parts_of_the_full_render() {
        let scene = builtin::load("cornell").expect("built-in");
        let settings = RenderSettings::new(12, 10, 7);
        let integrator = DebugIntegrator { aov: Aov::Distance };
        let whole = render(&scene, &integrator, &settings, &|_| {});
        let part = |a, b| {
            let s = RenderSettings {
                sample_range: Some((a, b)),
                ..settings
            };
            render(&scene, &integrator, &s, &|_| {})
        };
        let (a, b) = (part(0, 3), part(3, 7));
        assert_eq!((a.stats.spp, b.stats.spp), (3, 4));
        for ((w, a), b) in whole
            .film
            .pixels
            .iter()
            .zip(&a.film.pixels)
            .zip(&b.film.pixels)
        {
            let m = a.merge(b);
            assert_eq!(m.count(), w.count());
            for (x, y) in m.mean().iter().zip(w.mean()) {
                assert!((x - y).abs() <= 1e-12 * y.abs(), "{x} vs {y}");
            }
        }
        assert_eq!(part(0, 7).film, whole.film);
    }

    /// A time limit stops a render early, after at least one sample per pixel.
    #[test]
    fn a_time_limit_stops_early() {
        let scene = builtin::load("cornell").expect("built-in");
        let settings = RenderSettings {
            time_limit: Some(0.0),
            ..RenderSettings::new(8, 8, 1000)
        };
        let r = render(
            &scene,
            &DebugIntegrator { aov: Aov::Albedo },
            &settings,
            &|_| {},
        );
        assert_eq!(r.stats.spp, 1);
        assert!(r.film.pixels.iter().all(|p| p.count() == 1));
    }

    /// On the CPU clock a render on one thread reports the process's CPU seconds, and both
    /// clocks are always measured. (Other tests run in this process at the same time, so the
    /// CPU seconds are not the render's alone here.)
    #[test]
    fn both_clocks_are_measured() {
        let scene = builtin::load("cornell").expect("built-in");
        let settings = RenderSettings {
            clock: Clock::Cpu,
            threads: 1,
            ..RenderSettings::new(32, 32, 16)
        };
        let r = render(
            &scene,
            &DebugIntegrator { aov: Aov::Albedo },
            &settings,
            &|_| {},
        );
        assert!(r.stats.cpu_seconds > 0.0 && r.stats.wall_seconds > 0.0);
        assert_eq!(r.stats.seconds, r.stats.cpu_seconds);
    }

    /// A scene of nothing but an environment renders the environment: the empty BVH answers
    /// every ray with a miss.
    #[test]
    fn a_scene_without_shapes_renders() {
        use crate::camera::CameraDesc;
        use crate::light::Environment;
        let camera = CameraDesc {
            from: glam::Vec3::ZERO,
            to: glam::Vec3::NEG_Z,
            up: glam::Vec3::Y,
            fov_deg: 40.0,
            lens_radius: 0.0,
            focus_distance: 1.0,
        };
        let mut b = crate::SceneBuilder::new("sky", camera);
        b.environment(Environment::Constant { le: Rgb::WHITE });
        let scene = b.build();
        let r = render(
            &scene,
            &DebugIntegrator { aov: Aov::Albedo },
            &RenderSettings::new(4, 4, 2),
            &|_| {},
        );
        assert!(r.film.pixels.iter().all(|p| p.mean() == [0.0; 3]));
        assert!(
            scene
                .intersect(&crate::Ray::new(glam::Vec3::ZERO, glam::Vec3::X))
                .is_none()
        );
    }

    /// Tile states come back in tile order, one per tile.
    #[test]
    fn tile_states_come_back_in_order() {
        let scene = builtin::load("cornell").expect("built-in");
        let settings = RenderSettings::new(40, 20, 1);
        let renderer = Renderer::new(&scene, &settings);
        let mut film = Film::new(40, 20);
        let (states, _) = renderer.pass(
            &mut film,
            0..1,
            || None,
            |first: &mut Option<Vec2>, _, ray, _| {
                first.get_or_insert(Vec2::new(ray.d.x, ray.d.y));
                Rgb::BLACK
            },
            &|| {},
        );
        assert_eq!(states.len(), renderer.tile_count());
        assert_eq!(states.len(), 3 * 2);
        // Row-major: the first tile is top left, looking up and left.
        let first = states[0].expect("every tile renders");
        assert!(first.x < 0.0 && first.y > 0.0, "{first}");
    }
}
