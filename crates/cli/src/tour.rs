//! `pt tour`: every stage's pictures at a small budget, with an HTML gallery.

use crate::error::CliError;
use crate::report::{Stats, progress_bar};
use crate::stages::{self, RecursiveArg, StageOptions};
use clap::Args;
use mc_estimator::{Heuristic, Strategy};
use pt_core::builtin::SCENES;
use pt_core::image_io::{RgbImage, write_atomically};
use pt_core::integrator::Aov;
use pt_core::light::LightSelect;
use pt_core::render::RenderSettings;
use std::fmt::Write as _;
use std::path::PathBuf;

/// Options of `pt tour`.
#[derive(Args, Debug, Clone)]
pub struct TourArgs {
    /// Directory for the images and index.html.
    #[arg(long, default_value = "out")]
    pub out_dir: PathBuf,
    /// Largest image width; scenes are scaled down to it, keeping their aspect ratio.
    #[arg(long, default_value_t = 160)]
    pub max_width: u32,
    /// Worker threads (default: one per core).
    #[arg(long, default_value_t = 0)]
    pub threads: usize,
}

impl Default for TourArgs {
    fn default() -> Self {
        TourArgs {
            out_dir: PathBuf::from("out"),
            max_width: 160,
            threads: 0,
        }
    }
}

/// One picture of the tour.
struct Entry {
    stage: &'static str,
    variant: String,
    scene: &'static str,
    options: StageOptions,
    spp: u32,
}

/// The pictures of the tour, stage by stage in lecture order.
fn entries() -> Vec<Entry> {
    let mut v = Vec::new();
    for (scene, _) in SCENES {
        for aov in Aov::ALL {
            v.push(Entry {
                stage: "debug",
                variant: aov.name().to_string(),
                scene,
                options: StageOptions {
                    aov,
                    ..StageOptions::default()
                },
                spp: 4,
            });
        }
    }
    for (scene, _) in SCENES {
        let strategy = Strategy::Mis(LightSelect::Power, Heuristic::Power);
        v.push(Entry {
            stage: "mc-estimator",
            variant: strategy.name().to_string(),
            scene,
            options: StageOptions {
                strategy,
                ..StageOptions::default()
            },
            spp: 16,
        });
    }
    for (scene, max_depth) in [("mirrors", 10), ("glass", 10), ("whitted", 10)] {
        v.push(Entry {
            stage: "whitted",
            variant: format!("d{max_depth}"),
            scene,
            options: StageOptions {
                max_depth,
                light_samples: 4,
                ..StageOptions::default()
            },
            spp: 8,
        });
    }
    for (scene, recursive) in [
        ("cornell", RecursiveArg::Kajiya),
        ("cornell", RecursiveArg::DirectIndirect),
    ] {
        v.push(Entry {
            stage: "recursive-pt",
            variant: match recursive {
                RecursiveArg::Kajiya => "kajiya",
                RecursiveArg::DirectIndirect => "direct-indirect",
            }
            .to_string(),
            scene,
            options: StageOptions {
                recursive,
                ..StageOptions::default()
            },
            spp: 16,
        });
    }
    for scene in ["cornell", "glossy-lights", "env-sun", "whitted"] {
        v.push(Entry {
            stage: "iterative-pt",
            variant: "mis".to_string(),
            scene,
            options: StageOptions::default(),
            spp: 16,
        });
    }
    v
}

struct Row {
    stage: &'static str,
    variant: String,
    scene: &'static str,
    file: String,
    stats: String,
    seconds: f64,
    samples_per_second: f64,
}

/// Runs `pt tour`.
pub fn run(args: &TourArgs) -> Result<(), CliError> {
    let mut rows = Vec::new();
    for e in entries() {
        let scene = crate::scenes::load(e.scene)?;
        let d = scene.defaults;
        let width = d.width.min(args.max_width.max(1));
        let height = (d.height as u64 * width as u64 / d.width as u64).max(1) as u32;
        let settings = RenderSettings {
            width,
            height,
            spp: e.spp,
            seed: 0,
            threads: args.threads,
        };
        let bar = progress_bar(&format!("{} {} {}", e.stage, e.variant, e.scene));
        let progress = |done: usize, total: usize| {
            bar.set_length(total as u64);
            bar.set_position(done as u64);
        };
        let (render, integrator) =
            stages::render(e.stage, &e.options, &scene, &settings, &progress)?;
        bar.finish_and_clear();
        let image = RgbImage {
            width,
            height,
            data: render.film.to_rgb(),
        };
        let exposure = if e.options.aov == Aov::Distance && e.stage == "debug" {
            // Map the farthest hit to white.
            let max = image.data.iter().copied().fold(0.0f32, f32::max);
            if max > 0.0 { -max.log2() } else { 0.0 }
        } else {
            0.0
        };
        let file = format!("{}/{}-{}.png", e.stage, e.scene, e.variant);
        let path = args.out_dir.join(&file);
        std::fs::create_dir_all(path.parent().expect("tour files live in a stage directory"))?;
        image.write(&path, exposure)?;
        let st = Stats::new(
            e.stage,
            &integrator,
            e.scene,
            &settings,
            e.options.max_depth,
            &render,
        );
        rows.push(Row {
            stage: e.stage,
            variant: e.variant,
            scene: e.scene,
            file,
            stats: st.summary(),
            seconds: st.seconds,
            samples_per_second: st.samples_per_second,
        });
    }
    print_table(&rows);
    let index = args.out_dir.join("index.html");
    write_atomically(&index, html(&rows).as_bytes())?;
    println!("wrote {} images and {}", rows.len(), index.display());
    Ok(())
}

fn print_table(rows: &[Row]) {
    println!(
        "{:14} {:16} {:15} {:>9} {:>12}  file",
        "stage", "variant", "scene", "seconds", "samples/s"
    );
    for r in rows {
        println!(
            "{:14} {:16} {:15} {:>9.3} {:>12.0}  {}",
            r.stage, r.variant, r.scene, r.seconds, r.samples_per_second, r.file
        );
    }
}

fn html(rows: &[Row]) -> String {
    let mut s = String::from(
        "<!doctype html>\n<html><head><meta charset=\"utf-8\"><title>pt tour</title>\n<style>\
         body{font-family:sans-serif;background:#222;color:#ddd;margin:2em}\
         figure{display:inline-block;margin:0.5em;vertical-align:top;max-width:240px}\
         img{image-rendering:pixelated;width:240px}figcaption{font-size:0.8em}</style></head><body>\n\
         <h1>pt tour</h1>\n",
    );
    let mut current = "";
    for r in rows {
        if r.stage != current {
            current = r.stage;
            let about = stages::STAGES
                .iter()
                .find(|st| st.name == r.stage)
                .map_or("", |st| st.about);
            let _ = writeln!(s, "<h2>{}</h2><p>{}</p>", r.stage, about);
        }
        let _ = writeln!(
            s,
            "<figure><img src=\"{}\" alt=\"{} {}\"><figcaption><b>{} / {}</b><br>{}</figcaption></figure>",
            r.file, r.scene, r.variant, r.scene, r.variant, r.stats
        );
    }
    s.push_str("</body></html>\n");
    s
}
