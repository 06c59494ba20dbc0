//! What a render reports: the progress bar, the summary line and the `--stats` JSON.

use indicatif::{ProgressBar, ProgressStyle};
use pt_core::params::Params;
use pt_core::render::{Clock, Render, RenderSettings};
use serde::Serialize;
use std::collections::BTreeMap;
use std::io::IsTerminal;

/// Steps of a progress bar from 0 to 1.
const STEPS: u64 = 1000;

/// A progress bar on stderr when it is a terminal; hidden otherwise.
pub fn progress_bar(label: &str) -> ProgressBar {
    if !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(STEPS);
    bar.set_style(
        ProgressStyle::with_template("{msg} [{bar:40}] {percent}% {elapsed}/{eta}")
            .expect("the template is valid")
            .progress_chars("=> "),
    );
    bar.set_message(label.to_string());
    bar
}

/// Moves `bar` to `fraction` of the way (for a renderer's progress callback).
pub fn advance(bar: &ProgressBar, fraction: f64) {
    bar.set_position((fraction.clamp(0.0, 1.0) * STEPS as f64) as u64);
}

/// The fields of `--stats FILE.json`.
#[derive(Serialize, Debug)]
pub struct Stats<'a> {
    /// Stage name.
    pub stage: &'a str,
    /// Integrator name with its options.
    pub integrator: &'a str,
    /// Scene name.
    pub scene: &'a str,
    /// Image width.
    pub width: u32,
    /// Image height.
    pub height: u32,
    /// Samples per pixel rendered (with adaptive sampling: the most any pixel took).
    pub spp: u32,
    /// Samples per pixel on average over the image.
    pub mean_spp: f64,
    /// Seed.
    pub seed: u64,
    /// The sample generator (`independent`, `stratified`, `sobol`).
    pub sampler: &'static str,
    /// Adaptive sampling's target relative error, or `null` without adaptive sampling.
    pub target_relerr: Option<f64>,
    /// Maximum path depth in bounces (`"unlimited"`), or `null` for stages without one.
    pub max_depth: serde_json::Value,
    /// Every parameter of the stage with the value used.
    pub params: BTreeMap<&'static str, String>,
    /// Worker threads (0 = all cores).
    pub threads: usize,
    /// Seconds of the render on its clock (`clock`).
    pub seconds: f64,
    /// `wall` or `cpu`: wall-clock seconds, or CPU seconds per worker thread.
    pub clock: &'static str,
    /// Wall-clock seconds of the render.
    pub wall_seconds: f64,
    /// CPU seconds of the process during the render, summed over its threads.
    pub cpu_seconds: f64,
    /// Samples per second.
    pub samples_per_second: f64,
    /// Rays per second (closest-hit and shadow).
    pub rays_per_second: f64,
    /// Closest-hit rays traced.
    pub closest_rays: u64,
    /// Shadow rays traced.
    pub shadow_rays: u64,
    /// Mean of the image per channel.
    pub mean_rgb: [f64; 3],
    /// Samples dropped because they were NaN or infinite.
    pub nonfinite_samples: u64,
    /// The technique's own counters (e.g. a learned structure's size).
    pub details: BTreeMap<&'static str, f64>,
}

impl<'a> Stats<'a> {
    /// The statistics of a finished render.
    pub fn new(
        stage: &'a str,
        integrator: &'a str,
        scene: &'a str,
        settings: &RenderSettings,
        params: &Params,
        render: &Render,
    ) -> Self {
        let st = &render.stats;
        let max_depth = params.iter().find(|(name, _)| *name == "max-depth").map_or(
            serde_json::Value::Null,
            |(_, v)| match v.parse::<u64>() {
                Ok(n) => n.into(),
                Err(_) => v.into(),
            },
        );
        Stats {
            stage,
            integrator,
            scene,
            width: settings.width,
            height: settings.height,
            spp: st.spp,
            mean_spp: st.samples as f64
                / (f64::from(settings.width) * f64::from(settings.height)).max(1.0),
            seed: settings.seed,
            sampler: settings.sampler.name(),
            target_relerr: settings.adaptive.map(|a| a.target_relerr),
            max_depth,
            params: params.iter().map(|(n, v)| (n, v.to_string())).collect(),
            threads: settings.threads,
            seconds: st.seconds,
            clock: match settings.clock {
                Clock::Wall => "wall",
                Clock::Cpu => "cpu",
            },
            wall_seconds: st.wall_seconds,
            cpu_seconds: st.cpu_seconds,
            samples_per_second: st.samples_per_second(),
            rays_per_second: st.rays_per_second(),
            closest_rays: st.rays.closest,
            shadow_rays: st.rays.shadow,
            mean_rgb: render.film.mean_rgb(),
            nonfinite_samples: st.nonfinite_samples,
            details: st.details.iter().copied().collect(),
        }
    }

    /// The one-line summary printed after a render.
    pub fn summary(&self) -> String {
        format!(
            "{} on {} {}x{} {} spp: {:.3} s, {:.3} M samples/s, {:.3} M rays/s, {} non-finite samples dropped",
            self.integrator,
            self.scene,
            self.width,
            self.height,
            self.spp,
            self.seconds,
            self.samples_per_second * 1e-6,
            self.rays_per_second * 1e-6,
            self.nonfinite_samples
        )
    }
}
