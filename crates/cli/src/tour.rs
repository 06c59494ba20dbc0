//! `pt tour`: every stage's pictures at a small budget, with an HTML gallery.

use crate::bench;
use crate::error::CliError;
use crate::figures::russian_roulette::{self, RULES, SceneBench};
use crate::merge;
use crate::part::{Header, Part};
use crate::report::{Stats, advance, progress_bar};
use crate::stages::{self, STAGES};
use clap::Args;
use pt_core::builtin;
use pt_core::image_io::{RgbImage, write_atomically};
use pt_core::render::{Clock, RenderSettings};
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

/// One picture of the tour: a stage, its options, a built-in scene and samples per pixel.
struct Entry {
    stage: &'static str,
    options: &'static str,
    scene: &'static str,
    spp: u32,
}

/// The pictures of the tour, stage by stage in lecture order, from each stage's entry (at
/// the depth each scene suggests, or the stage's default).
fn entries() -> Vec<Entry> {
    let mut v = Vec::new();
    for e in STAGES {
        for shot in e.tour {
            let scenes = if shot.scene == "*" {
                builtin::names()
            } else {
                vec![shot.scene]
            };
            for scene in scenes {
                v.push(Entry {
                    stage: e.stage.name,
                    options: shot.options,
                    scene,
                    spp: shot.spp,
                });
            }
        }
    }
    v
}

struct Row {
    stage: &'static str,
    technique: String,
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
            threads: args.threads,
            ..RenderSettings::new(width, height, e.spp)
        };
        let bar = progress_bar(&format!("{} {} {}", e.stage, e.options, e.scene));
        let rendered =
            stages::render_with(e.stage, e.options, &scene, &settings, &|f| advance(&bar, f))?;
        bar.finish_and_clear();
        let image = RgbImage {
            width,
            height,
            data: rendered.render.film.to_rgb(),
        };
        let exposure = if e.options == "--aov distance" {
            // Map the farthest hit to white.
            let max = image.data.iter().copied().fold(0.0f32, f32::max);
            if max > 0.0 { -max.log2() } else { 0.0 }
        } else {
            0.0
        };
        let file = format!("{}/{}-{}.png", e.stage, e.scene, rendered.name);
        let path = args.out_dir.join(&file);
        std::fs::create_dir_all(path.parent().expect("tour files live in a stage directory"))?;
        image.write(&path, exposure)?;
        let st = Stats::new(
            e.stage,
            &rendered.name,
            e.scene,
            &settings,
            &rendered.params,
            &rendered.render,
        );
        rows.push(Row {
            stage: e.stage,
            technique: rendered.name.clone(),
            scene: e.scene,
            file,
            stats: st.summary(),
            seconds: st.seconds,
            samples_per_second: st.samples_per_second,
        });
    }
    print_table(&rows);
    let bench = stages_at_equal_time(args)?;
    println!(
        "\nThe path tracers on cornell at equal time:\n{}",
        bench::table_md(&bench)
    );
    // Lecture 5's table as `pt figures russian-roulette` measures it, at a small budget and
    // without the shorter runs of its plots.
    let roulette = russian_roulette::bench(&russian_roulette::TOUR, args.threads, false)?;
    for scene in &roulette {
        println!(
            "\nLecture 5's bench, the roulette rules on {} at equal time:\n{}",
            scene.name,
            bench::table_md(&scene.measured.rows)
        );
    }
    let split = split_render(args)?;
    let index = args.out_dir.join("index.html");
    write_atomically(&index, html(&rows, &bench, &roulette, &split).as_bytes())?;
    println!("wrote {} images and {}", rows.len(), index.display());
    Ok(())
}

/// The stages that solve the rendering equation, on `cornell` at equal time and one depth
/// (so that they estimate one image): the tour's closing `pt bench` table.
fn stages_at_equal_time(args: &TourArgs) -> Result<Vec<bench::Row>, CliError> {
    const VARIANTS: [&str; 4] = [
        "recursive-pt --integrator kajiya --max-depth 8",
        "recursive-pt --integrator direct-indirect --max-depth 8",
        "iterative-pt --sampling mis --max-depth 8",
        "russian-roulette --rr throughput --max-depth 8",
    ];
    let scene = crate::scenes::load("cornell")?;
    let width = args.max_width.clamp(1, 64);
    let texts: Vec<String> = VARIANTS.iter().map(|v| v.to_string()).collect();
    let variants = bench::parse_variants(&texts, &scene)?;
    let (reference, _) =
        bench::default_reference(&variants, &scene, (width, width, 1024), args.threads)?;
    let plan = bench::Plan {
        budget: bench::Budget::Time(0.5),
        width,
        height: width,
        seed: 0,
        repeat: 1,
        threads: args.threads,
        points: false,
        clock: Clock::Cpu,
    };
    Ok(bench::measure_variants(&scene, &variants, &reference, &plan)?.rows)
}

/// The stage, scene and samples of the tour's split render.
const SPLIT: (&str, &str, u32) = ("russian-roulette", "cornell", 16);

/// One image rendered in two parts (`--sample-range 0..8` and `8..16`) and merged, as
/// machines of a cluster would: the parts and the merged image into OUT/split/. Returns
/// the merged PNG's path relative to the output directory.
fn split_render(args: &TourArgs) -> Result<String, CliError> {
    let (stage, scene_name, spp) = SPLIT;
    let scene = crate::scenes::load(scene_name)?;
    let width = args.max_width.clamp(1, 160);
    let height =
        (scene.defaults.height as u64 * width as u64 / scene.defaults.width as u64).max(1) as u32;
    let dir = args.out_dir.join("split");
    std::fs::create_dir_all(&dir)?;
    let mut parts = Vec::new();
    for range in [(0, spp / 2), (spp / 2, spp)] {
        let settings = RenderSettings {
            threads: args.threads,
            sample_range: Some(range),
            ..RenderSettings::new(width, height, spp)
        };
        let rendered = stages::render(stage, &[], &scene, &settings, &|_| {})?;
        let part = Part {
            header: Header::new(&scene, stage, &rendered.params, &settings, range),
            film: rendered.render.film,
        };
        let path = dir.join(format!("{scene_name}-{}-{}.exr", range.0, range.1));
        part.write(&path)?;
        parts.push((path.display().to_string(), part));
    }
    let merged = merge::merge(parts)?;
    merged.write(&dir.join(format!("{scene_name}-merged.exr")))?;
    let file = format!("split/{scene_name}-merged.png");
    RgbImage {
        width,
        height,
        data: merged.film.to_rgb(),
    }
    .write(&args.out_dir.join(&file), 0.0)?;
    Ok(file)
}

/// The lecture page of `stage` in the book (`just book` builds it into OUT/book/).
fn lecture_link(stage: &str) -> Option<String> {
    let lecture = STAGES
        .iter()
        .find(|e| e.stage.name == stage)?
        .stage
        .lecture?;
    let page = lecture.strip_prefix("lectures/")?.strip_suffix(".md")?;
    Some(format!(
        "<p>Lecture: <a href=\"book/{page}.html\">{page}</a> (<code>{lecture}</code>)</p>"
    ))
}

/// Efficiencies as an SVG bar chart, one labelled bar each, their lengths relative to the
/// largest.
fn efficiency_chart(bars: &[(String, f64)]) -> String {
    let best = bars
        .iter()
        .map(|(_, e)| *e)
        .filter(|e| e.is_finite())
        .fold(0.0f64, f64::max);
    let (bar_height, label_width, bar_width) = (22, 160, 300);
    let mut s = format!(
        "<svg width=\"{}\" height=\"{}\" role=\"img\" aria-label=\"efficiency per variant\">\n",
        label_width + bar_width + 120,
        bar_height * bars.len().max(1)
    );
    for (i, (label, efficiency)) in bars.iter().enumerate() {
        let y = i * bar_height;
        let w = if best > 0.0 && efficiency.is_finite() {
            (efficiency / best * bar_width as f64).round() as usize
        } else {
            0
        };
        let _ = writeln!(
            s,
            "<text x=\"0\" y=\"{}\" fill=\"#ddd\" font-size=\"12\">{label}</text>\
             <rect x=\"{label_width}\" y=\"{}\" width=\"{w}\" height=\"{}\" fill=\"#6a9fd4\"/>\
             <text x=\"{}\" y=\"{}\" fill=\"#ddd\" font-size=\"12\">{}</text>",
            y + 15,
            y + 3,
            bar_height - 6,
            label_width + w + 6,
            y + 15,
            bench::significant(*efficiency)
        );
    }
    s.push_str("</svg>\n");
    s
}

/// Lecture 5's bench: per scene, the rules' table and their efficiency as a chart.
fn roulette_section(roulette: &[SceneBench]) -> String {
    let seconds = roulette.first().map_or(0.0, |b| b.seconds);
    let mut s = format!(
        "<h2>Lecture 5's bench: the roulette rules at equal time</h2>\n<p>Every <code>--rr</code> \
         rule of stage 5 at <code>--max-depth {}</code> for {seconds} CPU seconds per worker \
         thread on small images: the bench of lecture 5's table (<code>pt figures \
         russian-roulette</code>, which gives each rule {} s on larger images) at the tour's \
         budget; efficiency is 1 / (MSE x seconds), higher is better.</p>\n",
        russian_roulette::MAX_DEPTH,
        russian_roulette::FULL.seconds
    );
    s.push_str(&lecture_link("russian-roulette").unwrap_or_default());
    for scene in roulette {
        let rows = &scene.measured.rows;
        let _ = writeln!(
            s,
            "<h3>{} ({}x{}), against {}</h3>\n<table><tr><th>--rr</th><th>rule</th><th>spp</th>\
             <th>seconds</th><th>MSE</th><th>efficiency</th><th>vs none</th></tr>",
            scene.name, scene.width, scene.height, scene.against
        );
        let first = rows.first().map_or(1.0, |r| r.efficiency);
        for (r, (rule, meaning)) in rows.iter().zip(RULES) {
            let _ = writeln!(
                s,
                "<tr><td>{rule}</td><td style=\"text-align:left;white-space:normal\">{meaning}</td><td>{}</td>\
                 <td>{:.3}</td><td>{:.4e}</td><td>{}</td><td>{:.2}</td></tr>",
                r.spp,
                r.seconds,
                r.mse,
                bench::significant(r.efficiency),
                r.efficiency / first
            );
        }
        s.push_str("</table>\n");
        let bars: Vec<(String, f64)> = rows
            .iter()
            .zip(RULES)
            .map(|(r, (rule, _))| (format!("--rr {rule}"), r.efficiency))
            .collect();
        s.push_str(&efficiency_chart(&bars));
    }
    s
}

fn print_table(rows: &[Row]) {
    println!(
        "{:14} {:26} {:15} {:>9} {:>12}  file",
        "stage", "technique", "scene", "seconds", "samples/s"
    );
    for r in rows {
        println!(
            "{:14} {:26} {:15} {:>9.3} {:>12.0}  {}",
            r.stage, r.technique, r.scene, r.seconds, r.samples_per_second, r.file
        );
    }
}

fn html(rows: &[Row], bench: &[bench::Row], roulette: &[SceneBench], split: &str) -> String {
    let mut s = String::from(
        "<!doctype html>\n<html><head><meta charset=\"utf-8\"><title>pt tour</title>\n<style>\
         body{font-family:sans-serif;background:#222;color:#ddd;margin:2em}\
         figure{display:inline-block;margin:0.5em;vertical-align:top;max-width:240px}\
         img{image-rendering:pixelated;width:240px}figcaption{font-size:0.8em}\
         table{border-collapse:collapse}td,th{padding:0.2em 0.6em;text-align:right;white-space:nowrap}</style></head><body>\n\
         <h1>pt tour</h1>\n",
    );
    let mut current = "";
    for r in rows {
        if r.stage != current {
            current = r.stage;
            let about = STAGES
                .iter()
                .find(|e| e.stage.name == r.stage)
                .map_or("", |e| e.stage.summary);
            let _ = writeln!(s, "<h2>{}</h2><p>{}</p>", r.stage, about);
            s.push_str(&lecture_link(r.stage).unwrap_or_default());
        }
        let _ = writeln!(
            s,
            "<figure><a href=\"{}\"><img src=\"{}\" alt=\"{} {}\"></a><figcaption><b>{} / {}</b><br>{}</figcaption></figure>",
            r.file, r.file, r.scene, r.technique, r.scene, r.technique, r.stats
        );
    }
    s.push_str(&roulette_section(roulette));
    s.push_str(
        "<h2>The path tracers on cornell at equal time</h2>\n<p>0.5 CPU seconds per worker \
         thread each, max depth 8, against a cached reference (<code>pt bench</code>; \
         efficiency is 1 / (MSE x seconds)).</p>\n<table><tr><th>variant</th><th>spp</th>\
         <th>seconds</th><th>MSE</th><th>relMSE</th><th>efficiency</th></tr>\n",
    );
    for r in bench {
        let _ = writeln!(
            s,
            "<tr><td>{}</td><td>{}</td><td>{:.3}</td><td>{:.4e}</td><td>{:.4e}</td><td>{}</td></tr>",
            r.variant,
            r.spp,
            r.seconds,
            r.mse,
            r.relmse,
            bench::significant(r.efficiency)
        );
    }
    s.push_str("</table>\n");
    let (stage, scene, spp) = SPLIT;
    let _ = writeln!(
        s,
        "<h2>One image over many machines</h2>\n<p>{scene} by {stage} at {spp} spp, rendered \
         as two parts (<code>pt render --sample-range 0..{h} --out split/{scene}-0-{h}.exr</code>, \
         <code>--sample-range {h}..{spp}</code>) and merged (<code>pt merge split/{scene}-0-{h}.exr \
         split/{scene}-{h}-{spp}.exr --out split/{scene}-merged.exr</code>) into the image of one full render: \
         <a href=\"{split}\"><img src=\"{split}\" alt=\"merged {scene}\"></a></p>",
        h = spp / 2
    );
    s.push_str("</body></html>\n");
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The gallery opens each image at full size, names each stage's lecture, tabulates and
    /// charts lecture 5's bench of the roulette rules and shows the merged image of the split
    /// render.
    #[test]
    fn the_gallery_links_images_lectures_and_the_merged_image() {
        let rows = [Row {
            stage: "iterative-pt",
            technique: "pt-mis".into(),
            scene: "cornell",
            file: "iterative-pt/cornell-pt-mis.png".into(),
            stats: "a summary".into(),
            seconds: 1.0,
            samples_per_second: 1.0,
        }];
        let row = |variant: &str, efficiency: f64| bench::Row {
            variant: variant.into(),
            spp: 4,
            mean_spp: 4.0,
            seconds: 0.5,
            wall_seconds: 0.5,
            cpu_seconds: 0.5,
            samples_per_second: 1.0,
            rays_per_second: 1.0,
            mse: 1.0,
            relmse: 1.0,
            efficiency,
            efficiency_relmse: efficiency,
            details: Default::default(),
        };
        let bench = [row("iterative-pt --sampling mis", 2.0)];
        let roulette = [SceneBench {
            name: "cornell",
            width: 32,
            height: 32,
            seconds: 0.05,
            against: "a reference".into(),
            measured: bench::Measured {
                rows: RULES
                    .iter()
                    .enumerate()
                    .map(|(i, (rule, _))| row(&format!("russian-roulette --rr {rule}"), i as f64))
                    .collect(),
                series: Vec::new(),
                images: Vec::new(),
            },
        }];
        let page = html(&rows, &bench, &roulette, "split/cornell-merged.png");
        assert!(page.contains("<a href=\"iterative-pt/cornell-pt-mis.png\"><img"));
        assert!(page.contains("a summary"));
        assert!(page.contains("href=\"book/04-iterative-pt.html\""));
        assert!(page.contains("<h3>cornell (32x32), against a reference</h3>"));
        assert!(page.contains(
            "<td>fixed:0.9</td><td style=\"text-align:left;white-space:normal\">terminate 90%</td>"
        ));
        // One bar per rule, the most efficient (the last) the full 300 pixels long.
        assert!(page.contains("<svg") && page.contains(">--rr mitsuba</text>"));
        assert_eq!(page.matches("<rect ").count(), RULES.len());
        assert!(page.contains("width=\"300\""));
        assert!(page.contains("<a href=\"split/cornell-merged.png\">"));
    }
}
