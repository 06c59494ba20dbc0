//! The parallel renderer: tiles over rayon, one seeded sampler per (pixel, sample).

use crate::camera::Camera;
use crate::film::{Film, PixelStats};
use crate::integrator::Integrator;
use crate::sampler::Sampler;
use crate::scene::Scene;
use crate::stats::{self, RayCounts};
use glam::Vec2;
use rayon::prelude::*;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

/// Edge length of a square render tile, in pixels.
pub const TILE: u32 = 16;

/// What to render.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RenderSettings {
    /// Image width in pixels.
    pub width: u32,
    /// Image height in pixels.
    pub height: u32,
    /// Samples per pixel.
    pub spp: u32,
    /// Seed of every random stream.
    pub seed: u64,
    /// Worker threads; 0 means one per core.
    pub threads: usize,
}

/// What a render cost and what it dropped.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RenderStats {
    /// Wall-clock seconds.
    pub seconds: f64,
    /// Samples taken (pixels x spp).
    pub samples: u64,
    /// Rays traced by kind.
    pub rays: RayCounts,
    /// Samples whose value was NaN or infinite: counted and left out of the film.
    pub nonfinite_samples: u64,
}

impl RenderStats {
    /// Samples per wall-clock second.
    pub fn samples_per_second(&self) -> f64 {
        self.samples as f64 / self.seconds.max(1e-9)
    }

    /// Rays per wall-clock second.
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

/// Renders `scene` with `integrator`; `progress(done, total)` is called after each tile.
///
/// The result is bit-identical for any thread count: every sample draws from its own
/// [`Sampler`] stream, and each pixel's samples are accumulated in sample order.
pub fn render<I: Integrator + ?Sized>(
    scene: &Scene,
    integrator: &I,
    settings: &RenderSettings,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Render {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(settings.threads)
        .build()
        .expect("a thread pool can be created");
    pool.install(|| render_in_pool(scene, integrator, settings, progress))
}

struct TileResult {
    x0: u32,
    y0: u32,
    w: u32,
    pixels: Vec<PixelStats>,
    rays: RayCounts,
    nonfinite: u64,
}

fn render_in_pool<I: Integrator + ?Sized>(
    scene: &Scene,
    integrator: &I,
    s: &RenderSettings,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Render {
    let start = Instant::now();
    let camera = Camera::new(&scene.camera, s.width, s.height);
    let tiles: Vec<(u32, u32)> = (0..s.height.div_ceil(TILE))
        .flat_map(|ty| (0..s.width.div_ceil(TILE)).map(move |tx| (tx * TILE, ty * TILE)))
        .collect();
    let done = AtomicUsize::new(0);
    let total = tiles.len();
    let results: Vec<TileResult> = tiles
        .par_iter()
        .map(|&(x0, y0)| {
            stats::take_thread_counts();
            let (w, h) = (TILE.min(s.width - x0), TILE.min(s.height - y0));
            let mut pixels = vec![PixelStats::default(); (w * h) as usize];
            let mut nonfinite = 0;
            for y in y0..y0 + h {
                for x in x0..x0 + w {
                    let pixel_index = y as u64 * s.width as u64 + x as u64;
                    let px = &mut pixels[((y - y0) * w + (x - x0)) as usize];
                    for i in 0..s.spp {
                        let mut sampler = Sampler::new(s.seed, pixel_index, i as u64);
                        let film = Vec2::new(x as f32, y as f32) + sampler.next_2d();
                        let ray = camera.ray(film, sampler.next_2d());
                        let l = integrator.li(&ray, scene, &mut sampler);
                        if l.is_finite() {
                            px.add(l);
                        } else {
                            nonfinite += 1;
                        }
                    }
                }
            }
            let rays = stats::take_thread_counts();
            progress(done.fetch_add(1, Ordering::Relaxed) + 1, total);
            TileResult {
                x0,
                y0,
                w,
                pixels,
                rays,
                nonfinite,
            }
        })
        .collect();
    let mut film = Film::new(s.width, s.height);
    let mut stats = RenderStats {
        samples: s.width as u64 * s.height as u64 * s.spp as u64,
        ..Default::default()
    };
    for t in results {
        for (i, p) in t.pixels.iter().enumerate() {
            let (x, y) = (t.x0 + i as u32 % t.w, t.y0 + i as u32 / t.w);
            film.pixels[(y * s.width + x) as usize] = *p;
        }
        stats.rays += t.rays;
        stats.nonfinite_samples += t.nonfinite;
    }
    stats.seconds = start.elapsed().as_secs_f64();
    Render { film, stats }
}
