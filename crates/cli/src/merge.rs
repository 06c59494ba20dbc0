//! `pt merge`: combine the parts of a render split over machines (`pt render --sample-range`)
//! into the image one full render would give.
//!
//! Parts must come from the same scene (by content), size, stage with the same parameters,
//! sampler, seed and total spp, and hold disjoint samples; the message of a refusal names the
//! difference. Per pixel the parts' Welford statistics combine in the order of their samples
//! ([`Estimate::merge`](pt_core::estimate::Estimate::merge)): the count is exact, the mean
//! and variance are those of the full render within rounding (within one f32 ulp in the file).

use crate::error::{CliError, usage};
use crate::part::{Header, Part, ranges_text};
use clap::Args;
use pt_core::film::Film;
use pt_core::image_io::{Format, RgbImage};
use std::path::PathBuf;

/// Options of `pt merge`.
#[derive(Args, Debug, Clone)]
pub struct MergeArgs {
    /// The parts: EXR files written by `pt render --sample-range A..B`.
    #[arg(required = true)]
    pub parts: Vec<PathBuf>,
    /// Output: .exr keeps the merged statistics (itself a part, mergeable again); .png or
    /// .pfm hold the image only.
    #[arg(long)]
    pub out: PathBuf,
    /// Exposure in stops applied to PNG output.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub exposure: f32,
}

/// The first field in which `b` differs from `a` that parts of one image must share, as
/// (what, a's value, b's value).
fn difference(a: &Part, b: &Part) -> Option<(&'static str, String, String)> {
    let size = |p: &Part| format!("{}x{}", p.film.width, p.film.height);
    let (ha, hb): (&Header, &Header) = (&a.header, &b.header);
    [
        ("scene", ha.scene.clone(), hb.scene.clone()),
        (
            "scene content (hash)",
            ha.scene_hash.clone(),
            hb.scene_hash.clone(),
        ),
        ("size", size(a), size(b)),
        ("stage", ha.stage.clone(), hb.stage.clone()),
        ("stage parameters", ha.params.clone(), hb.params.clone()),
        ("sampler", ha.sampler.clone(), hb.sampler.clone()),
        ("seed", ha.seed.to_string(), hb.seed.to_string()),
        (
            "spp of the full render",
            ha.spp.to_string(),
            hb.spp.to_string(),
        ),
    ]
    .into_iter()
    .find(|(_, x, y)| x != y)
}

/// Merges `parts` (with their file names, for messages) into one part.
pub fn merge(parts: Vec<(String, Part)>) -> Result<Part, CliError> {
    let Some((first_name, first)) = parts.first() else {
        return Err(usage("pt merge needs at least one part"));
    };
    for (name, p) in &parts[1..] {
        if let Some((what, x, y)) = difference(first, p) {
            return Err(usage(format!(
                "{first_name} and {name} are parts of different renders: {what} {x} vs {y}"
            )));
        }
    }
    let mut ranges: Vec<(u32, u32, &str)> = parts
        .iter()
        .flat_map(|(name, p)| p.header.samples.iter().map(|&(a, b)| (a, b, name.as_str())))
        .collect();
    ranges.sort();
    for w in ranges.windows(2) {
        let ((a0, b0, n0), (a1, b1, n1)) = (w[0], w[1]);
        if a1 < b0 {
            return Err(usage(format!(
                "{n0} (samples {a0}..{b0}) and {n1} (samples {a1}..{b1}) overlap: \
                 a sample would count twice"
            )));
        }
    }
    let mut coalesced: Vec<(u32, u32)> = Vec::new();
    for &(a, b, _) in &ranges {
        match coalesced.last_mut() {
            Some(last) if last.1 == a => last.1 = b,
            _ => coalesced.push((a, b)),
        }
    }
    let mut ordered: Vec<&Part> = parts.iter().map(|(_, p)| p).collect();
    ordered.sort_by_key(|p| p.header.samples.first().copied());
    let mut film = Film::new(first.film.width, first.film.height);
    for p in ordered {
        for (m, q) in film.pixels.iter_mut().zip(&p.film.pixels) {
            *m = m.merge(q);
        }
    }
    Ok(Part {
        header: Header {
            samples: coalesced,
            ..first.header.clone()
        },
        film,
    })
}

/// Runs `pt merge`.
pub fn run(args: &MergeArgs) -> Result<(), CliError> {
    let format = Format::from_path(&args.out).map_err(|e| usage(e.to_string()))?;
    let parts = args
        .parts
        .iter()
        .map(|path| Ok((path.display().to_string(), Part::read(path)?)))
        .collect::<Result<Vec<_>, CliError>>()?;
    let count = parts.len();
    let merged = merge(parts)?;
    if let Some(dir) = args.out.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)?;
    }
    if format == Format::Exr {
        merged.write(&args.out)?;
    } else {
        let image = RgbImage {
            width: merged.film.width,
            height: merged.film.height,
            data: merged.film.to_rgb(),
        };
        image.write(&args.out, args.exposure)?;
    }
    let h = &merged.header;
    let held = h.sample_count();
    let missing = if held < h.spp {
        format!(
            " ({} of {} samples per pixel: parts are missing)",
            held, h.spp
        )
    } else {
        String::new()
    };
    println!(
        "merged {count} parts of {} by {}: samples {} of 0..{}{missing} -> {}",
        h.scene,
        h.stage,
        ranges_text(&h.samples),
        h.spp,
        args.out.display()
    );
    Ok(())
}
