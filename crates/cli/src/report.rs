//! What a render reports: the progress bar, the summary line and the `--stats` JSON.

use indicatif::{ProgressBar, ProgressStyle};
use pt_core::render::{Render, RenderSettings};
use serde::Serialize;
use std::io::IsTerminal;

/// A progress bar on stderr when it is a terminal; hidden otherwise.
pub fn progress_bar(label: &str) -> ProgressBar {
    if !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(0);
    bar.set_style(
        ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} tiles {elapsed}/{eta}")
            .expect("the template is valid")
            .progress_chars("=> "),
    );
    bar.set_message(label.to_string());
    bar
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
    /// Samples per pixel.
    pub spp: u32,
    /// Seed.
    pub seed: u64,
    /// Maximum path depth asked for.
    pub max_depth: u32,
    /// Worker threads (0 = all cores).
    pub threads: usize,
    /// Wall-clock seconds of the render.
    pub seconds: f64,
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
}

impl<'a> Stats<'a> {
    /// The statistics of a finished render.
    pub fn new(
        stage: &'a str,
        integrator: &'a str,
        scene: &'a str,
        settings: &RenderSettings,
        max_depth: u32,
        render: &Render,
    ) -> Self {
        let st = &render.stats;
        Stats {
            stage,
            integrator,
            scene,
            width: settings.width,
            height: settings.height,
            spp: settings.spp,
            seed: settings.seed,
            max_depth,
            threads: settings.threads,
            seconds: st.seconds,
            samples_per_second: st.samples_per_second(),
            rays_per_second: st.rays_per_second(),
            closest_rays: st.rays.closest,
            shadow_rays: st.rays.shadow,
            mean_rgb: render.film.mean_rgb(),
            nonfinite_samples: st.nonfinite_samples,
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
