//! Parts of a render split over machines: the EXR files `pt render --sample-range A..B`
//! writes and `pt merge` combines.
//!
//! A part holds the film's exact per-pixel statistics and, in its header, everything that
//! must agree between parts of one image. Its channels:
//! - `R`, `G`, `B`, `variance.R` ..., `count` (f32): the mean, the variance of the mean and the
//!   sample count, as in a reference, for viewers and `pt compare`;
//! - `exact.count`, `exact.R.mean`, `exact.R.m2`, ... (pairs of u32 channels `.hi` and `.lo`,
//!   the bits of an f64 or u64): the film's Welford state without rounding, so that merging
//!   parts loses nothing to the file format.
//!
//! Header attributes (text): `pt.scene`, `pt.scene-hash` (the scene's content), `pt.stage`,
//! `pt.params` (every stage parameter as used), `pt.sampler`, `pt.seed`, `pt.spp` (of the full
//! render) and
//! `pt.samples` (the sample indices the part holds, e.g. `0..16` or `0..4,8..16`).

use crate::error::{CliError, usage};
use exr::prelude::*;
use pt_core::Scene;
use pt_core::estimate::Estimate;
use pt_core::film::{Film, PixelStats};
use pt_core::image_io::{Format, write_exr_layer};
use pt_core::params::Params;
use pt_core::render::RenderSettings;
use std::collections::HashMap;
use std::path::Path;

/// What must agree between the parts of one image, and which samples a part holds.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Header {
    /// Scene name as given on the command line.
    pub scene: String,
    /// Hash of the scene's content (a changed scene file gives another).
    pub scene_hash: String,
    /// Stage name.
    pub stage: String,
    /// Every stage parameter with the value used (`name=value ...`).
    pub params: String,
    /// The sample generator (`--sampler`): parts drawn from different ones do not add up.
    pub sampler: String,
    /// Seed of the random streams.
    pub seed: u64,
    /// Samples per pixel of the full render.
    pub spp: u32,
    /// The sample index ranges `start..end` held, sorted and disjoint.
    pub samples: Vec<(u32, u32)>,
}

/// One part: its header and its film (width and height are the film's).
#[derive(Clone, Debug, PartialEq)]
pub struct Part {
    /// Scene, stage, seed, ... and the samples held.
    pub header: Header,
    /// The per-pixel statistics of the samples held.
    pub film: Film,
}

/// Parses `A..B` (a sample range with `A < B`), for `--sample-range`.
pub fn parse_range(text: &str) -> std::result::Result<(u32, u32), String> {
    let (a, b) = text
        .split_once("..")
        .ok_or_else(|| format!("'{text}': expected START..END, e.g. 0..64"))?;
    let number = |s: &str| {
        s.trim()
            .parse::<u32>()
            .map_err(|_| format!("'{text}': '{s}' is not a sample index"))
    };
    let (a, b) = (number(a)?, number(b)?);
    if a >= b {
        return Err(format!(
            "'{text}': the range is empty (START must be below END)"
        ));
    }
    Ok((a, b))
}

/// Checks a `--sample-range` of `pt render`: within `0..spp`, no time limit, no adaptive
/// sampling, EXR output.
pub fn check_render_range(
    (a, b): (u32, u32),
    settings: &RenderSettings,
    format: Format,
) -> std::result::Result<(), CliError> {
    if settings.time_limit.is_some() {
        return Err(usage(
            "--sample-range renders a fixed share of the samples: it does not go with --time",
        ));
    }
    if settings.adaptive.is_some() {
        return Err(usage(
            "--sample-range renders the same samples in every pixel: it does not go with \
             --target-relerr",
        ));
    }
    if b > settings.spp {
        return Err(usage(format!(
            "--sample-range {a}..{b} goes past the {} samples per pixel of the full render \
             (--spp)",
            settings.spp
        )));
    }
    if format != Format::Exr {
        return Err(usage(
            "--sample-range writes a part for `pt merge`: --out must be an .exr file",
        ));
    }
    Ok(())
}

/// The ranges as text: `0..4,8..16`.
pub fn ranges_text(ranges: &[(u32, u32)]) -> String {
    ranges
        .iter()
        .map(|(a, b)| format!("{a}..{b}"))
        .collect::<Vec<_>>()
        .join(",")
}

fn parse_ranges(text: &str) -> std::result::Result<Vec<(u32, u32)>, String> {
    text.split(',').map(parse_range).collect()
}

const KEYS: [&str; 8] = [
    "pt.scene",
    "pt.scene-hash",
    "pt.stage",
    "pt.params",
    "pt.sampler",
    "pt.seed",
    "pt.spp",
    "pt.samples",
];

impl Header {
    fn values(&self) -> [String; 8] {
        [
            self.scene.clone(),
            self.scene_hash.clone(),
            self.stage.clone(),
            self.params.clone(),
            self.sampler.clone(),
            self.seed.to_string(),
            self.spp.to_string(),
            ranges_text(&self.samples),
        ]
    }

    /// The header of the part of `scene` rendered by `stage` with `params` and `settings`
    /// holding the samples `range`.
    pub fn new(
        scene: &Scene,
        stage: &str,
        params: &Params,
        settings: &RenderSettings,
        range: (u32, u32),
    ) -> Header {
        Header {
            scene: scene.name.clone(),
            scene_hash: crate::reference::scene_hash(scene),
            stage: stage.to_string(),
            params: params.to_string(),
            sampler: settings.sampler.to_string(),
            seed: settings.seed,
            spp: settings.spp,
            samples: vec![range],
        }
    }

    /// Total samples per pixel held.
    pub fn sample_count(&self) -> u32 {
        self.samples.iter().map(|(a, b)| b - a).sum()
    }
}

fn bits_channels(
    name: &str,
    values: impl Iterator<Item = u64> + Clone,
) -> [AnyChannel<FlatSamples>; 2] {
    [
        AnyChannel::new(
            format!("{name}.hi").as_str(),
            FlatSamples::U32(values.clone().map(|v| (v >> 32) as u32).collect()),
        ),
        AnyChannel::new(
            format!("{name}.lo").as_str(),
            FlatSamples::U32(values.map(|v| v as u32).collect()),
        ),
    ]
}

impl Part {
    /// Writes the part to the EXR file `path`, atomically.
    pub fn write(&self, path: &Path) -> std::result::Result<(), CliError> {
        let film = &self.film;
        let mut list: Vec<AnyChannel<FlatSamples>> = film
            .to_channels()
            .channels
            .into_iter()
            .map(|(name, values)| AnyChannel::new(name.as_str(), FlatSamples::F32(values)))
            .collect();
        list.extend(bits_channels(
            "exact.count",
            film.pixels.iter().map(|p| p.count()),
        ));
        for (c, name) in ["R", "G", "B"].iter().enumerate() {
            let e = move |p: &PixelStats| p.channels[c];
            list.extend(bits_channels(
                &format!("exact.{name}.mean"),
                film.pixels.iter().map(move |p| e(p).mean.to_bits()),
            ));
            list.extend(bits_channels(
                &format!("exact.{name}.m2"),
                film.pixels.iter().map(move |p| e(p).m2().to_bits()),
            ));
        }
        let mut attributes = LayerAttributes::default();
        for (key, value) in KEYS.iter().zip(self.header.values()) {
            // EXR text is bytes: store UTF-8, decoded again on reading.
            let bytes = SmallVec::from_vec(value.into_bytes());
            attributes.other.insert(
                Text::from(*key),
                AttributeValue::Text(Text::from_bytes_unchecked(bytes)),
            );
        }
        write_exr_layer(path, (film.width, film.height), attributes, list)?;
        Ok(())
    }

    /// Reads a part from `path`; a file that is no part (e.g. a plain EXR) is a usage error
    /// that says so.
    pub fn read(path: &Path) -> std::result::Result<Part, CliError> {
        let shown = path.display();
        let image = read_all_flat_layers_from_file(path)
            .map_err(|e| usage(format!("{shown}: cannot read as EXR: {e}")))?;
        let layer = image
            .layer_data
            .first()
            .ok_or_else(|| usage(format!("{shown}: the EXR file has no layer")))?;
        let not_a_part = |what: &str| {
            usage(format!(
                "{shown}: not a part of a split render ({what}); render parts with \
                 `pt render --sample-range A..B --out PART.exr`"
            ))
        };
        let mut text: HashMap<&str, String> = HashMap::new();
        for key in KEYS {
            match layer.attributes.other.get(&Text::from(key)) {
                Some(AttributeValue::Text(t)) => {
                    text.insert(key, String::from_utf8_lossy(t.bytes()).into_owned());
                }
                _ => return Err(not_a_part(&format!("no {key} attribute"))),
            }
        }
        let bad = |key: &str, e: String| usage(format!("{shown}: attribute {key}: {e}"));
        let header = Header {
            scene: text["pt.scene"].clone(),
            scene_hash: text["pt.scene-hash"].clone(),
            stage: text["pt.stage"].clone(),
            params: text["pt.params"].clone(),
            sampler: text["pt.sampler"].clone(),
            seed: text["pt.seed"]
                .parse()
                .map_err(|_| bad("pt.seed", format!("'{}' is not a seed", text["pt.seed"])))?,
            spp: text["pt.spp"]
                .parse()
                .map_err(|_| bad("pt.spp", format!("'{}' is not a count", text["pt.spp"])))?,
            samples: parse_ranges(&text["pt.samples"]).map_err(|e| bad("pt.samples", e))?,
        };
        let (width, height) = (layer.size.width(), layer.size.height());
        let channel = |name: &str| -> std::result::Result<Vec<u64>, CliError> {
            let get = |half: &str| {
                let full = format!("{name}.{half}");
                layer
                    .channel_data
                    .list
                    .iter()
                    .find(|c| c.name.to_string() == full)
                    .and_then(|c| match &c.sample_data {
                        FlatSamples::U32(v) => Some(v),
                        _ => None,
                    })
                    .ok_or_else(|| not_a_part(&format!("no u32 channel {full}")))
            };
            let (hi, lo) = (get("hi")?, get("lo")?);
            Ok(hi
                .iter()
                .zip(lo)
                .map(|(h, l)| (u64::from(*h) << 32) | u64::from(*l))
                .collect())
        };
        let count = channel("exact.count")?;
        let mut film = Film::new(width as u32, height as u32);
        if count.len() != film.pixels.len() {
            return Err(not_a_part("channel sizes differ from the image's"));
        }
        for (c, name) in ["R", "G", "B"].iter().enumerate() {
            let mean = channel(&format!("exact.{name}.mean"))?;
            let m2 = channel(&format!("exact.{name}.m2"))?;
            for (i, p) in film.pixels.iter_mut().enumerate() {
                p.channels[c] =
                    Estimate::from_state(count[i], f64::from_bits(mean[i]), f64::from_bits(m2[i]));
            }
        }
        Ok(Part { header, film })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use pt_core::color::Rgb;

    #[test]
    fn ranges_parse_and_refuse_what_is_not_one() {
        assert_eq!(parse_range("0..64"), Ok((0, 64)));
        assert_eq!(parse_range("16..17"), Ok((16, 17)));
        for bad in ["8..8", "9..3", "0-4", "a..4", "..4", "-1..3"] {
            assert!(parse_range(bad).is_err(), "{bad}");
        }
        assert_eq!(ranges_text(&[(0, 4), (8, 16)]), "0..4,8..16");
        assert_eq!(parse_ranges("0..4,8..16"), Ok(vec![(0, 4), (8, 16)]));
    }

    /// A part comes back from its file with every bit of its statistics and its header.
    #[test]
    fn a_part_round_trips_exactly() {
        let mut film = Film::new(3, 2);
        for (i, p) in film.pixels.iter_mut().enumerate() {
            for k in 0..=i {
                p.add(Rgb::new(0.1 * k as f32, 1.0 / 3.0, 1e-7 * i as f32));
            }
        }
        let part = Part {
            header: Header {
                scene: "cornell ünïcode".into(),
                scene_hash: "00ff".into(),
                stage: "iterative-pt".into(),
                params: "max-depth=5 sampling=mis".into(),
                sampler: "sobol".into(),
                seed: u64::MAX,
                spp: 64,
                samples: vec![(0, 4), (8, 16)],
            },
            film,
        };
        let dir = tempfile::tempdir().expect("a temporary directory");
        let path = dir.path().join("p.exr");
        part.write(&path).expect("written");
        assert_eq!(Part::read(&path).expect("read back"), part);
    }

    /// A plain EXR is refused as a part, with the reason.
    #[test]
    fn a_plain_exr_is_no_part() {
        let dir = tempfile::tempdir().expect("a temporary directory");
        let path = dir.path().join("plain.exr");
        Film::new(2, 2)
            .to_channels()
            .write_exr(&path)
            .expect("written");
        let e = Part::read(&path).expect_err("no part").to_string();
        assert!(e.contains("not a part") && e.contains("pt.scene"), "{e}");
    }
}
