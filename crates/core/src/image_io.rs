//! Reading and writing images: PNG (tone-mapped sRGB), EXR and PFM (linear floats).
//!
//! Every write goes to a temporary file in the target directory that is renamed into place,
//! so a failed or interrupted write never leaves a half-written image.

use std::io::Write;
use std::path::{Path, PathBuf};

/// An image in linear RGB, row-major, `y` down.
#[derive(Clone, Debug, PartialEq)]
pub struct RgbImage {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `3 * width * height` linear values.
    pub data: Vec<f32>,
}

/// Image file formats, chosen by file extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// 8-bit sRGB PNG (tone-mapped by exposure, clamped to `[0, 1]`).
    Png,
    /// OpenEXR, linear 32-bit float.
    Exr,
    /// Portable float map, linear 32-bit float.
    Pfm,
}

/// Why an image could not be read or written.
#[derive(Debug, thiserror::Error)]
pub enum ImageError {
    /// The extension names no supported format.
    #[error("{path}: unsupported image format (use .png, .exr or .pfm)")]
    UnsupportedFormat {
        /// The file.
        path: String,
    },
    /// Reading or writing failed.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// Cause.
        source: std::io::Error,
    },
    /// The `image` crate failed to encode or decode.
    #[error("{path}: {source}")]
    Codec {
        /// The file.
        path: String,
        /// Cause.
        source: image::ImageError,
    },
    /// A PFM file is malformed.
    #[error("{path}: malformed PFM file: {reason}")]
    Pfm {
        /// The file.
        path: String,
        /// What is wrong.
        reason: String,
    },
    /// An EXR file with named channels could not be read or written.
    #[error("{path}: EXR: {reason}")]
    Exr {
        /// The file.
        path: String,
        /// What is wrong.
        reason: String,
    },
}

impl Format {
    /// The format named by `path`'s extension.
    pub fn from_path(path: &Path) -> Result<Format, ImageError> {
        match path
            .extension()
            .and_then(|e| e.to_str())
            .map(|e| e.to_ascii_lowercase())
            .as_deref()
        {
            Some("png") => Ok(Format::Png),
            Some("exr") => Ok(Format::Exr),
            Some("pfm") => Ok(Format::Pfm),
            _ => Err(ImageError::UnsupportedFormat {
                path: path.display().to_string(),
            }),
        }
    }
}

/// The sRGB transfer function for a linear value in `[0, 1]`.
pub fn linear_to_srgb(x: f32) -> f32 {
    if x <= 0.003_130_8 {
        12.92 * x
    } else {
        1.055 * x.powf(1.0 / 2.4) - 0.055
    }
}

/// The inverse of [`linear_to_srgb`].
pub fn srgb_to_linear(x: f32) -> f32 {
    if x <= 0.040_45 {
        x / 12.92
    } else {
        ((x + 0.055) / 1.055).powf(2.4)
    }
}

impl RgbImage {
    /// 8-bit sRGB bytes after scaling by `2^exposure` and clamping (NaN maps to 0).
    pub fn to_srgb8(&self, exposure: f32) -> Vec<u8> {
        let scale = exposure.exp2();
        self.data
            .iter()
            .map(|&v| {
                let v = (v * scale).clamp(0.0, 1.0);
                let v = if v.is_nan() { 0.0 } else { v };
                (linear_to_srgb(v) * 255.0 + 0.5) as u8
            })
            .collect()
    }

    /// Encodes the image in `format` into bytes.
    pub fn encode(
        &self,
        format: Format,
        exposure: f32,
        path_for_errors: &Path,
    ) -> Result<Vec<u8>, ImageError> {
        let codec = |source| ImageError::Codec {
            path: path_for_errors.display().to_string(),
            source,
        };
        let mut bytes = Vec::new();
        match format {
            Format::Png => {
                let buf =
                    image::RgbImage::from_raw(self.width, self.height, self.to_srgb8(exposure))
                        .expect("buffer size matches dimensions");
                buf.write_to(
                    &mut std::io::Cursor::new(&mut bytes),
                    image::ImageFormat::Png,
                )
                .map_err(codec)?;
            }
            Format::Exr => {
                let buf = image::Rgb32FImage::from_raw(self.width, self.height, self.data.clone())
                    .expect("buffer size matches dimensions");
                buf.write_to(
                    &mut std::io::Cursor::new(&mut bytes),
                    image::ImageFormat::OpenExr,
                )
                .map_err(codec)?;
            }
            Format::Pfm => {
                // Little-endian colour PFM, rows stored bottom to top.
                write!(bytes, "PF\n{} {}\n-1.0\n", self.width, self.height)
                    .expect("writing to a Vec");
                let row = 3 * self.width as usize;
                for y in (0..self.height as usize).rev() {
                    for v in &self.data[y * row..(y + 1) * row] {
                        bytes.extend_from_slice(&v.to_le_bytes());
                    }
                }
            }
        }
        Ok(bytes)
    }

    /// Writes the image to `path` (format from the extension) atomically.
    pub fn write(&self, path: &Path, exposure: f32) -> Result<(), ImageError> {
        let format = Format::from_path(path)?;
        let bytes = self.encode(format, exposure, path)?;
        write_atomically(path, &bytes)
    }

    /// Reads a PNG (converted to linear), EXR or PFM file.
    pub fn read(path: &Path) -> Result<RgbImage, ImageError> {
        let format = Format::from_path(path)?;
        let p = || path.display().to_string();
        match format {
            Format::Pfm => {
                let bytes =
                    std::fs::read(path).map_err(|source| ImageError::Io { path: p(), source })?;
                parse_pfm(&bytes).map_err(|reason| ImageError::Pfm { path: p(), reason })
            }
            Format::Png | Format::Exr => {
                let img =
                    image::open(path).map_err(|source| ImageError::Codec { path: p(), source })?;
                let linear = format == Format::Exr;
                let rgb = img.to_rgb32f();
                let (width, height) = rgb.dimensions();
                let mut data = rgb.into_raw();
                if !linear {
                    data.iter_mut().for_each(|v| *v = srgb_to_linear(*v));
                }
                Ok(RgbImage {
                    width,
                    height,
                    data,
                })
            }
        }
    }
}

fn parse_pfm(bytes: &[u8]) -> Result<RgbImage, String> {
    // Header: three whitespace-separated tokens lines, then raw floats.
    let mut tokens = Vec::new();
    let mut pos = 0;
    while tokens.len() < 4 {
        while pos < bytes.len() && bytes[pos].is_ascii_whitespace() {
            pos += 1;
        }
        let start = pos;
        while pos < bytes.len() && !bytes[pos].is_ascii_whitespace() {
            pos += 1;
        }
        if start == pos {
            return Err("truncated header".into());
        }
        tokens.push(String::from_utf8_lossy(&bytes[start..pos]).into_owned());
    }
    pos += 1;
    if tokens[0] != "PF" {
        return Err(format!("expected colour PFM 'PF', found '{}'", tokens[0]));
    }
    let width: u32 = tokens[1].parse().map_err(|_| "bad width".to_string())?;
    let height: u32 = tokens[2].parse().map_err(|_| "bad height".to_string())?;
    let scale: f32 = tokens[3].parse().map_err(|_| "bad scale".to_string())?;
    let n = 3 * width as usize * height as usize;
    let body = bytes.get(pos..pos + 4 * n).ok_or("truncated pixel data")?;
    let mut data = vec![0.0f32; n];
    let row = 3 * width as usize;
    for (i, chunk) in body.chunks_exact(4).enumerate() {
        let b = [chunk[0], chunk[1], chunk[2], chunk[3]];
        let v = if scale < 0.0 {
            f32::from_le_bytes(b)
        } else {
            f32::from_be_bytes(b)
        };
        let (y, x) = (i / row, i % row);
        data[(height as usize - 1 - y) * row + x] = v;
    }
    Ok(RgbImage {
        width,
        height,
        data,
    })
}

/// An image of named channels of `f32` values, row-major, `y` down: what an EXR file holds
/// beyond RGB (a film's variance and sample count).
#[derive(Clone, Debug, PartialEq)]
pub struct Channels {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// (name, one value per pixel), in any order.
    pub channels: Vec<(String, Vec<f32>)>,
}

impl Channels {
    /// The values of channel `name`, if present.
    pub fn get(&self, name: &str) -> Option<&[f32]> {
        self.channels
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.as_slice())
    }

    /// The `R`, `G`, `B` channels as an image, if all three are present.
    pub fn rgb(&self) -> Option<RgbImage> {
        let (r, g, b) = (self.get("R")?, self.get("G")?, self.get("B")?);
        Some(RgbImage {
            width: self.width,
            height: self.height,
            data: r
                .iter()
                .zip(g)
                .zip(b)
                .flat_map(|((r, g), b)| [*r, *g, *b])
                .collect(),
        })
    }

    /// Writes the channels to an EXR file at `path`, atomically (lossless compression).
    ///
    /// # Panics
    /// If a channel does not hold one value per pixel.
    pub fn write_exr(&self, path: &Path) -> Result<(), ImageError> {
        use exr::prelude::*;
        let pixels = self.width as usize * self.height as usize;
        let list: Vec<AnyChannel<FlatSamples>> = self
            .channels
            .iter()
            .map(|(name, values)| {
                assert_eq!(
                    values.len(),
                    pixels,
                    "channel {name} has one value per pixel"
                );
                AnyChannel::new(name.as_str(), FlatSamples::F32(values.clone()))
            })
            .collect();
        write_exr_layer(
            path,
            (self.width, self.height),
            LayerAttributes::default(),
            list,
        )
    }

    /// Reads every channel of the first layer of the EXR file at `path`.
    pub fn read_exr(path: &Path) -> Result<Channels, ImageError> {
        use exr::prelude::*;
        let fail = |reason: String| ImageError::Exr {
            path: path.display().to_string(),
            reason,
        };
        let image = read_all_flat_layers_from_file(path).map_err(|e| fail(e.to_string()))?;
        let layer = image
            .layer_data
            .first()
            .ok_or_else(|| fail("no layer".into()))?;
        Ok(Channels {
            width: layer.size.width() as u32,
            height: layer.size.height() as u32,
            channels: layer
                .channel_data
                .list
                .iter()
                .map(|c| (c.name.to_string(), c.sample_data.values_as_f32().collect()))
                .collect(),
        })
    }
}

/// Writes one EXR layer of `size` (width, height) with `attributes` and `channels` (one
/// value per pixel each, any sample type) to `path`, atomically, losslessly compressed.
pub fn write_exr_layer(
    path: &Path,
    size: (u32, u32),
    attributes: exr::meta::header::LayerAttributes,
    channels: Vec<exr::image::AnyChannel<exr::image::FlatSamples>>,
) -> Result<(), ImageError> {
    use exr::prelude::*;
    let layer = Layer::new(
        (size.0 as usize, size.1 as usize),
        attributes,
        Encoding::FAST_LOSSLESS,
        AnyChannels::sort(SmallVec::from_vec(channels)),
    );
    let mut bytes = Vec::new();
    Image::from_layer(layer)
        .write()
        .to_buffered(std::io::Cursor::new(&mut bytes))
        .map_err(|e| ImageError::Exr {
            path: path.display().to_string(),
            reason: e.to_string(),
        })?;
    write_atomically(path, &bytes)
}

/// Writes `bytes` to a temporary file beside `path`, then renames it over `path`.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> Result<(), ImageError> {
    let io = |source| ImageError::Io {
        path: path.display().to_string(),
        source,
    };
    let dir = path
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp: PathBuf = dir.join(format!(".{name}.tmp-{}", std::process::id()));
    let result = std::fs::File::create(&tmp)
        .and_then(|mut f| f.write_all(bytes).and_then(|_| f.sync_all()))
        .and_then(|_| std::fs::rename(&tmp, path));
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result.map_err(io)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pfm_and_exr_round_trip() {
        let dir = tempfile::tempdir().unwrap();
        let img = RgbImage {
            width: 3,
            height: 2,
            data: (0..18).map(|i| i as f32 * 0.25).collect(),
        };
        for ext in ["pfm", "exr"] {
            let p = dir.path().join(format!("a.{ext}"));
            img.write(&p, 0.0).unwrap();
            assert_eq!(RgbImage::read(&p).unwrap(), img);
        }
    }

    #[test]
    fn named_channels_round_trip_through_exr() {
        let dir = tempfile::tempdir().expect("a temporary directory");
        let path = dir.path().join("c.exr");
        let channels = Channels {
            width: 3,
            height: 2,
            channels: vec![
                ("R".into(), vec![0.0, 1.0, 2.0, 3.0, 4.0, 5.0]),
                ("variance.R".into(), vec![1e-9, 0.5, 1e9, 0.0, 7.0, 8.0]),
                ("count".into(), vec![4.0; 6]),
            ],
        };
        channels.write_exr(&path).expect("written");
        let back = Channels::read_exr(&path).expect("read back");
        assert_eq!((back.width, back.height), (3, 2));
        for (name, values) in &channels.channels {
            assert_eq!(back.get(name), Some(values.as_slice()), "{name}");
        }
        assert!(back.rgb().is_none(), "no G and B channels");
    }

    #[test]
    fn unknown_extension_is_refused_and_writes_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.bmp");
        let img = RgbImage {
            width: 1,
            height: 1,
            data: vec![0.0; 3],
        };
        assert!(matches!(
            img.write(&p, 0.0),
            Err(ImageError::UnsupportedFormat { .. })
        ));
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
    }
}
