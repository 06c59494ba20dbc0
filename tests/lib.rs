//! Shared render helpers of the workspace-level tests (their statistical comparisons are in
//! `pt_testkit`).

use pt_core::Integrator;
use pt_core::image_io::{Format, RgbImage};
use pt_core::render::{Render, RenderSettings, render};
use pt_core::scene::Scene;
use std::path::Path;

/// Renders `scene` at `width` x `height` with `spp` samples, seed 0, on `threads` threads.
pub fn render_with<I: Integrator + ?Sized>(
    scene: &Scene,
    integrator: &I,
    width: u32,
    height: u32,
    spp: u32,
    threads: usize,
) -> Render {
    let settings = RenderSettings {
        width,
        height,
        spp,
        seed: 0,
        threads,
    };
    render(scene, integrator, &settings, &|_, _| {})
}

/// PNG bytes of a render (sRGB, exposure 0), for binary snapshots.
pub fn png_bytes(r: &Render) -> Vec<u8> {
    RgbImage {
        width: r.film.width,
        height: r.film.height,
        data: r.film.to_rgb(),
    }
    .encode(Format::Png, 0.0, Path::new("snapshot.png"))
    .expect("PNG encoding of a finite image succeeds")
}
