//! Image-based environment lighting: a latitude-longitude radiance image (EXR, Radiance HDR,
//! PFM or PNG) around the scene, in Mitsuba 3's `envmap` conventions, importance sampled by
//! its [`LatLong`] table.
//!
//! In the map's own frame `+y` is up: the image's top row looks straight up, its middle row
//! at the horizon, and its columns run around `+y` from `-z` (the left edge) through `+x` (a
//! quarter of the width), as Mitsuba's `direction_to_uv` has them:
//! `u = atan2(d.x, -d.z) / 2pi`, `v = acos(d.y) / pi`. A rotation places the map in the
//! world (Mitsuba's `to_world`). Each pixel's radiance is constant over its texel (Mitsuba
//! interpolates bilinearly between pixel centres).

use crate::color::Rgb;
use crate::image_io::{ImageError, RgbImage};
use crate::latlong::LatLong;
use glam::{Mat3, Vec2, Vec3};
use std::path::Path;

/// Largest radiance of a pixel after scaling (so that sums over the map stay finite).
const MAX_RADIANCE: f32 = 1e18;

/// Why an environment map cannot be made.
#[derive(Debug, thiserror::Error)]
pub enum EnvMapError {
    /// The image could not be read.
    #[error("cannot read environment map {path}: {reason}")]
    Read {
        /// The file.
        path: String,
        /// What went wrong.
        reason: String,
    },
    /// A pixel is negative, not finite or above `1e18`, after scaling.
    #[error(
        "environment map pixel ({x}, {y}) is {value:?}: radiance must be finite, not negative and at most 1e18"
    )]
    BadPixel {
        /// Column.
        x: usize,
        /// Row (0 at the top).
        y: usize,
        /// Its value after scaling.
        value: [f32; 3],
    },
    /// The placement is not a rotation (or a reflection).
    #[error("an environment map can only be rotated (its transform must be orthogonal)")]
    NotARotation,
}

/// An environment map: a radiance table in the map's frame and the rotation into the world.
#[derive(Clone, Debug)]
pub struct EnvironmentMap {
    table: LatLong,
    /// World directions to the table's frame (the map's rotation undone, then Mitsuba's
    /// azimuth convention turned into the table's).
    to_table: Mat3,
    /// Table directions to world directions (the inverse of `to_table`).
    to_world: Mat3,
}

/// Mitsuba's map frame to the table's frame: the table's azimuth runs from `+x` towards
/// `+z`, Mitsuba's from `-z` towards `+x`, a quarter turn ahead: `d -> (-d.z, d.y, d.x)`.
const MITSUBA_TO_TABLE: Mat3 = Mat3::from_cols(Vec3::Z, Vec3::Y, Vec3::NEG_X);

impl EnvironmentMap {
    /// The map of `image` with every pixel multiplied by `scale`, rotated into the world by
    /// `rotation` (map frame to world).
    pub fn new(image: &RgbImage, scale: f32, rotation: Mat3) -> Result<Self, EnvMapError> {
        if !(rotation * rotation.transpose()).abs_diff_eq(Mat3::IDENTITY, 1e-4) {
            return Err(EnvMapError::NotARotation);
        }
        let width = image.width as usize;
        let mut texels = Vec::with_capacity(image.data.len() / 3);
        for (k, p) in image.data.chunks_exact(3).enumerate() {
            let c = Rgb::new(p[0], p[1], p[2]) * scale;
            if !(c.is_finite() && c.0.min_element() >= 0.0 && c.0.max_element() <= MAX_RADIANCE) {
                return Err(EnvMapError::BadPixel {
                    x: k % width,
                    y: k / width,
                    value: c.to_array(),
                });
            }
            texels.push(c);
        }
        if texels.is_empty() {
            return Err(EnvMapError::Read {
                path: "<image>".into(),
                reason: "the image has no pixels".into(),
            });
        }
        let to_table = MITSUBA_TO_TABLE * rotation.transpose();
        Ok(EnvironmentMap {
            table: LatLong::new(width, texels),
            to_table,
            to_world: to_table.transpose(),
        })
    }

    /// Reads the image at `path` (`.exr`, `.hdr`, `.pfm` or `.png`) and makes its map.
    pub fn load(path: &Path, scale: f32, rotation: Mat3) -> Result<Self, EnvMapError> {
        let read_error = |reason: String| EnvMapError::Read {
            path: path.display().to_string(),
            reason,
        };
        let is_hdr = path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("hdr"));
        let image = if is_hdr {
            let rgb = image::open(path)
                .map_err(|e| read_error(e.to_string()))?
                .to_rgb32f();
            RgbImage {
                width: rgb.width(),
                height: rgb.height(),
                data: rgb.into_raw(),
            }
        } else {
            RgbImage::read(path).map_err(|e| match e {
                ImageError::UnsupportedFormat { .. } => {
                    read_error("unsupported format (use .exr, .hdr, .pfm or .png)".into())
                }
                e => read_error(e.to_string()),
            })?
        };
        Self::new(&image, scale, rotation)
    }

    /// Radiance arriving from direction `w` (unit, pointing away from the scene).
    pub fn le(&self, w: Vec3) -> Rgb {
        self.table.le(self.to_table * w)
    }

    /// The mean radiance over the sphere of directions.
    pub fn average(&self) -> Rgb {
        self.table.average()
    }

    /// Samples a direction proportionally to radiance (averaged over channels) times solid
    /// angle; returns it with its density in solid angle.
    pub fn sample(&self, u: Vec2) -> Option<(Vec3, f32)> {
        let (d, pdf) = self.table.sample(u)?;
        Some(((self.to_world * d).normalize(), pdf))
    }

    /// Density in solid angle of [`EnvironmentMap::sample`] returning `w`.
    pub fn pdf(&self, w: Vec3) -> f32 {
        self.table.pdf(self.to_table * w)
    }

    /// The world directions of the table frame's axes `(+x, +z, +y)`: the frame in which the
    /// map's azimuth runs from the first towards the second around the third (for charts
    /// that align with its texels).
    pub fn frame(&self) -> (Vec3, Vec3, Vec3) {
        (
            self.to_world * Vec3::X,
            self.to_world * Vec3::Z,
            self.to_world * Vec3::Y,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f32::consts::FRAC_PI_2;

    /// A 4 x 2 map whose pixels are numbered 0..8.
    fn numbered() -> RgbImage {
        RgbImage {
            width: 4,
            height: 2,
            data: (0..8).flat_map(|k| [k as f32; 3]).collect(),
        }
    }

    /// Mitsuba's conventions: the left edge of the image looks along `-z`, a quarter of the
    /// width along `+x`, the top half up.
    #[test]
    fn pixels_are_where_mitsuba_puts_them() {
        let m = EnvironmentMap::new(&numbered(), 1.0, Mat3::IDENTITY).unwrap();
        let up = |d: Vec3| (d + 0.3 * Vec3::Y).normalize();
        let value = |d: Vec3| m.le(d).0.x;
        assert_eq!(value(up(Vec3::new(0.01, 0.0, -1.0))), 0.0);
        assert_eq!(value(up(Vec3::new(1.0, 0.0, 0.01))), 1.0);
        assert_eq!(value(up(Vec3::new(-0.01, 0.0, 1.0))), 2.0);
        assert_eq!(value(up(Vec3::new(-1.0, 0.0, -0.01))), 3.0);
        assert!(value(Vec3::Y) < 4.0 && value(Vec3::NEG_Y) >= 4.0);
    }

    /// A rotation turns the map: turned a quarter about `+y` (counter-clockwise seen from
    /// above, `-z` to `-x`), what was seen along `-z` is seen along `-x`; scale multiplies.
    #[test]
    fn rotation_and_scale_place_the_map() {
        let turn = Mat3::from_rotation_y(FRAC_PI_2);
        let m = EnvironmentMap::new(&numbered(), 2.0, turn).unwrap();
        let d = (turn * Vec3::new(0.01, 0.3, -1.0)).normalize();
        assert_eq!(m.le(d).0.x, 0.0);
        assert_eq!(
            m.le((turn * Vec3::new(1.0, 0.3, 0.01)).normalize()).0.x,
            2.0
        );
        assert!(matches!(
            EnvironmentMap::new(&numbered(), 1.0, Mat3::from_diagonal(Vec3::splat(2.0))),
            Err(EnvMapError::NotARotation)
        ));
    }

    /// Sampled directions come with the density `pdf` reports.
    #[test]
    fn sampled_pdf_matches_pdf() {
        let turn = Mat3::from_axis_angle(Vec3::new(1.0, 2.0, 0.5).normalize(), 0.7);
        let m = EnvironmentMap::new(&numbered(), 1.0, turn).unwrap();
        for k in 0..200 {
            let u = Vec2::new((k as f32 * 0.618_034) % 1.0, (k as f32 + 0.5) / 200.0);
            let (w, pdf) = m.sample(u).unwrap();
            assert!(
                (m.pdf(w) - pdf).abs() <= 1e-3 * pdf,
                "{} vs {pdf}",
                m.pdf(w)
            );
        }
    }

    #[test]
    fn negative_pixels_are_refused() {
        let mut image = numbered();
        image.data[7] = -1.0;
        let e = EnvironmentMap::new(&image, 1.0, Mat3::IDENTITY).unwrap_err();
        assert_eq!(
            e.to_string(),
            "environment map pixel (2, 0) is [2.0, -1.0, 2.0]: radiance must be finite, not negative and at most 1e18"
        );
    }
}
