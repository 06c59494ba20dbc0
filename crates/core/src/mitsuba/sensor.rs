//! The view and the render settings: `<sensor>` (`perspective`, `thinlens`) with its
//! `<film>` (`hdrfilm`, `ldrfilm`), `<rfilter>` (`box`, `tent`, `gaussian`) and `<sampler>`,
//! and the `<integrator>` (`path`, `direct`).

use super::error::{Check, Warning, list};
use super::props::Props;
use super::transform::affine;
use super::tree::Element;
use crate::camera::CameraDesc;
use crate::filter::Filter;
use crate::params::UNLIMITED;
use glam::Vec3;

/// Largest image width or height.
const MAX_IMAGE_SIDE: i64 = 16384;

/// What the sensor says: the camera, the pixel filter and the suggested image.
pub(super) struct View {
    pub(super) camera: CameraDesc,
    pub(super) filter: Filter,
    pub(super) width: u32,
    pub(super) height: u32,
    pub(super) spp: u32,
}

/// Properties of a film that do not change the image pt renders.
const FILM_HARMLESS: &[(&str, &str)] = &[
    ("pixel_format", "pt writes RGB"),
    (
        "component_format",
        "pt keeps 32-bit floats (EXR, PFM) or writes 8-bit sRGB (PNG)",
    ),
    ("file_format", "the format is the one --out names"),
    ("banner", "pt writes no banner"),
    (
        "high_quality_edges",
        "samples are drawn from the filter around each pixel",
    ),
    (
        "sample_border",
        "samples are drawn from the filter around each pixel",
    ),
    (
        "gamma",
        "tone mapping is --exposure and sRGB for PNG output",
    ),
    (
        "exposure",
        "tone mapping is --exposure and sRGB for PNG output",
    ),
    (
        "tonemap_method",
        "tone mapping is --exposure and sRGB for PNG output",
    ),
];

/// Reads `<sensor>` element `el`.
pub(super) fn sensor(el: &Element, warnings: &mut Vec<Warning>) -> Check<View> {
    let p = Props::of(el)?;
    if !matches!(p.plugin, "perspective" | "thinlens") {
        return Err(p.el.at.error(format!(
            "unsupported sensor `{}`; supported are `perspective`, `thinlens`",
            p.plugin
        )));
    }
    let films = p.nested_objects("film");
    let (width, height, filter) = match films[..] {
        [] => (768, 576, Filter::MITSUBA_DEFAULT),
        [film] => self::film(film, warnings)?,
        [_, second, ..] => return Err(second.at.error("a sensor has at most one <film>")),
    };
    let spp = match p.nested_objects("sampler")[..] {
        [] => 4,
        [s] => sampler(s, warnings)?,
        [_, second, ..] => return Err(second.at.error("a sensor has at most one <sampler>")),
    };
    let Some(fov) = p.float("fov")? else {
        let at = p.at("focal_length");
        return Err(at.error(
            "the sensor needs `fov` (a field of view in degrees; `focal_length` is not supported)",
        ));
    };
    let axis = p.string("fov_axis")?.unwrap_or("x");
    let fov_x = horizontal_fov(fov, axis, width, height).map_err(|m| {
        p.at(if m.contains("axis") {
            "fov_axis"
        } else {
            "fov"
        })
        .error(m)
    })?;
    let (from, forward, up) = match p.transform("to_world")? {
        Some(m) => frame(&affine(&m, p.at("to_world"))?).map_err(|m| p.at("to_world").error(m))?,
        None => (Vec3::ZERO, Vec3::Z, Vec3::Y),
    };
    for name in ["principal_point_offset_x", "principal_point_offset_y"] {
        if p.float(name)?.is_some_and(|x| x != 0.0) {
            return Err(p.at(name).error(format!("`{name}` is not supported")));
        }
    }
    let (lens_radius, focus_distance) = if p.plugin == "thinlens" {
        let r = p.float("aperture_radius")?;
        let f = p.float("focus_distance")?;
        match (r, f) {
            (Some(r), Some(f)) if r >= 0.0 && f > 0.0 => (r as f32, f as f32),
            (Some(_), Some(_)) => {
                return Err(p.el.at.error(
                    "a thinlens needs a non-negative `aperture_radius` and a positive `focus_distance`",
                ));
            }
            _ => {
                return Err(p
                    .el
                    .at
                    .error("a thinlens needs `aperture_radius` and `focus_distance`"));
            }
        }
    } else {
        // A pinhole: the focus distance is never used.
        (0.0, 1.0)
    };
    let mut harmless = vec![
        (
            "near_clip",
            "pt's rays start at the camera and are not clipped",
        ),
        (
            "far_clip",
            "pt's rays start at the camera and are not clipped",
        ),
        ("shutter_open", "nothing moves"),
        ("shutter_close", "nothing moves"),
    ];
    if p.plugin == "perspective" {
        harmless.push(("focus_distance", "a perspective camera is a pinhole"));
    }
    p.finish(
        &[
            "fov",
            "fov_axis",
            "to_world",
            "near_clip",
            "far_clip",
            "focus_distance",
            "aperture_radius",
            "principal_point_offset_x",
            "principal_point_offset_y",
            "shutter_open",
            "shutter_close",
        ],
        &harmless,
        warnings,
    )?;
    Ok(View {
        camera: CameraDesc {
            from,
            to: from + forward,
            up,
            fov_deg: fov_x,
            lens_radius,
            focus_distance,
        },
        filter,
        width,
        height,
        spp,
    })
}

/// The horizontal field of view of `fov` degrees along Mitsuba's `fov_axis` of a
/// `width` x `height` film.
fn horizontal_fov(fov: f64, axis: &str, width: u32, height: u32) -> Result<f32, String> {
    if !(fov > 0.0 && fov < 180.0) {
        return Err(format!(
            "`fov` must lie strictly between 0 and 180 degrees, got {fov}"
        ));
    }
    let (w, h) = (f64::from(width), f64::from(height));
    let t = (0.5 * fov.to_radians()).tan();
    let tan_x = match axis {
        "x" => t,
        "y" => t * w / h,
        "diagonal" => t * w / w.hypot(h),
        "smaller" if w <= h => t,
        "smaller" => t * w / h,
        "larger" if w >= h => t,
        "larger" => t * w / h,
        other => {
            return Err(format!(
                "unknown fov_axis `{other}`; Mitsuba's are `x`, `y`, `diagonal`, `smaller`, `larger`"
            ));
        }
    };
    Ok((2.0 * tan_x.atan()).to_degrees() as f32)
}

/// The camera's position, view direction and up direction from its `to_world` (Mitsuba's
/// camera looks along local `+z` with `+y` up and `+x` to the left of the image).
fn frame(m: &glam::Affine3A) -> Result<(Vec3, Vec3, Vec3), String> {
    let from = m.transform_point3(Vec3::ZERO);
    let [left, up, forward] = [Vec3::X, Vec3::Y, Vec3::Z].map(|a| m.transform_vector3(a));
    let (left_n, up_n, forward_n) = (
        left.normalize_or_zero(),
        up.normalize_or_zero(),
        forward.normalize_or_zero(),
    );
    let orthogonal = left_n.dot(up_n).abs() < 1e-3
        && up_n.dot(forward_n).abs() < 1e-3
        && forward_n.dot(left_n).abs() < 1e-3;
    let uniform = (left.length() - up.length()).abs() <= 1e-3 * up.length()
        && (forward.length() - up.length()).abs() <= 1e-3 * up.length();
    if !(from.is_finite() && orthogonal && uniform && up.length() > 0.0) {
        return Err(
            "the sensor's to_world must be a rotation and translation (and uniform scale)".into(),
        );
    }
    if forward_n.cross(up_n).dot(-left_n) < 0.0 {
        return Err("the sensor's to_world mirrors the image, which pt's camera cannot".into());
    }
    Ok((from, forward_n, up_n))
}

/// Reads a `<film>`: its size and pixel filter.
fn film(el: &Element, warnings: &mut Vec<Warning>) -> Check<(u32, u32, Filter)> {
    let p = Props::of(el)?;
    match p.plugin {
        "hdrfilm" => {}
        "ldrfilm" => warnings.push(p.el.at.warning(
            "ldrfilm is read as hdrfilm: its tone mapping is replaced by --exposure and sRGB for PNG output",
        )),
        other => {
            return Err(p.el.at.error(format!(
                "unsupported film `{other}`; supported are `hdrfilm`, `ldrfilm`"
            )));
        }
    }
    let side = |name: &str, default: i64| -> Check<u32> {
        match p.integer(name)?.unwrap_or(default) {
            n @ 1..=MAX_IMAGE_SIDE => Ok(n as u32),
            n => Err(p.at(name).error(format!(
                "`{name}` must lie in 1..={MAX_IMAGE_SIDE}, got {n}"
            ))),
        }
    };
    let (width, height) = (side("width", 768)?, side("height", 576)?);
    let filter = match p.nested_objects("rfilter")[..] {
        [] => Filter::MITSUBA_DEFAULT,
        [f] => rfilter(f, warnings)?,
        [_, second, ..] => return Err(second.at.error("a film has at most one <rfilter>")),
    };
    let mut takes = vec!["width", "height"];
    takes.extend(FILM_HARMLESS.iter().map(|(n, _)| *n));
    p.finish(&takes, FILM_HARMLESS, warnings)?;
    Ok((width, height, filter))
}

/// Reads an `<rfilter>`.
fn rfilter(el: &Element, warnings: &mut Vec<Warning>) -> Check<Filter> {
    let p = Props::of(el)?;
    let positive = |name: &str, default: f64| -> Check<f32> {
        match p.float(name)?.unwrap_or(default) {
            x if x > 0.0 && x <= 16.0 => Ok(x as f32),
            x => Err(p
                .at(name)
                .error(format!("`{name}` must lie in (0, 16] pixels, got {x}"))),
        }
    };
    let (filter, takes): (Filter, &[&str]) = match p.plugin {
        "box" => (Filter::Box, &[]),
        "tent" => (
            Filter::Tent {
                radius: positive("radius", 1.0)?,
            },
            &["radius"],
        ),
        "gaussian" => (
            Filter::Gaussian {
                stddev: positive("stddev", 0.5)?,
            },
            &["stddev"],
        ),
        other => {
            return Err(p.el.at.error(format!(
                "unsupported reconstruction filter `{other}`; supported are `box`, `tent`, `gaussian`"
            )));
        }
    };
    p.finish(takes, &[], warnings)?;
    Ok(filter)
}

/// Reads a `<sampler>`: its `sample_count`.
fn sampler(el: &Element, warnings: &mut Vec<Warning>) -> Check<u32> {
    let p = Props::of(el)?;
    const TYPES: &[&str] = &[
        "independent",
        "stratified",
        "multijitter",
        "orthogonal",
        "ldsampler",
    ];
    if !TYPES.contains(&p.plugin) {
        return Err(p.el.at.error(format!(
            "unsupported sampler `{}`; supported are {}",
            p.plugin,
            list(TYPES.iter().copied())
        )));
    }
    if p.plugin != "independent" {
        warnings.push(p.el.at.warning(format!(
            "sampler `{}`: pt draws independent samples (the same image, other noise); only `sample_count` is used",
            p.plugin
        )));
    }
    let spp = match p.integer("sample_count")?.unwrap_or(4) {
        n @ 1..=0xFFFF_FFFF => n as u32,
        n => {
            return Err(p
                .at("sample_count")
                .error(format!("`sample_count` must be at least 1, got {n}")));
        }
    };
    let why = "pt's random streams are seeded by (seed, pixel, sample); see --seed";
    p.finish(
        &["sample_count", "seed", "jitter", "strength", "dimension"],
        &[
            ("seed", why),
            ("jitter", "pt draws independent samples"),
            ("strength", "pt draws independent samples"),
            ("dimension", "pt draws independent samples"),
        ],
        warnings,
    )?;
    Ok(spp)
}

/// The depth settings of the `<integrator>` (Mitsuba's `path` if there is none), in pt's
/// convention: `(max_depth, rr_min_depth)` in bounces. Mitsuba's `max_depth` counts path
/// vertices after the camera, one more than bounces (1 is emission only), -1 is unlimited;
/// its `rr_depth` counts the same way.
pub(super) fn integrator(
    el: Option<&Element>,
    warnings: &mut Vec<Warning>,
) -> Check<(u32, Option<u32>)> {
    let Some(el) = el else {
        return Ok((UNLIMITED, Some(4)));
    };
    let p = Props::of(el)?;
    if p.boolean("hide_emitters")? == Some(true) {
        return Err(p
            .at("hide_emitters")
            .error("`hide_emitters` is not supported"));
    }
    match p.plugin {
        "path" => {
            let max_depth = match p.integer("max_depth")?.unwrap_or(-1) {
                -1 => UNLIMITED,
                d @ 1..=1_000_000 => d as u32 - 1,
                0 => {
                    return Err(p.at("max_depth").error(
                        "`max_depth` 0 renders nothing; 1 is emission only (pt's --max-depth 0)",
                    ));
                }
                d => {
                    return Err(p.at("max_depth").error(format!(
                        "`max_depth` must be -1 (unlimited) or at least 1, got {d}"
                    )));
                }
            };
            let rr = match p.integer("rr_depth")?.unwrap_or(5) {
                d @ 1..=1_000_000 => d as u32 - 1,
                d => {
                    return Err(p
                        .at("rr_depth")
                        .error(format!("`rr_depth` must be at least 1, got {d}")));
                }
            };
            p.finish(&["max_depth", "rr_depth", "hide_emitters"], &[], warnings)?;
            Ok((max_depth, Some(rr)))
        }
        "direct" => {
            let why = "pt's stages choose their own sample counts (the same image, other noise)";
            p.finish(
                &[
                    "emitter_samples",
                    "bsdf_samples",
                    "shading_samples",
                    "hide_emitters",
                ],
                &[
                    ("emitter_samples", why),
                    ("bsdf_samples", why),
                    ("shading_samples", why),
                ],
                warnings,
            )?;
            Ok((1, None))
        }
        other => Err(p.el.at.error(format!(
            "unsupported integrator `{other}`; supported are `path` and `direct`"
        ))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fov_axes_convert_to_horizontal() {
        let close = |a: f32, b: f32| (a - b).abs() < 1e-4;
        assert!(close(horizontal_fov(40.0, "x", 200, 100).unwrap(), 40.0));
        assert!(close(
            horizontal_fov(40.0, "smaller", 100, 100).unwrap(),
            40.0
        ));
        // Vertical 40 degrees on a 2:1 film: tan(x / 2) = 2 tan(20).
        let wide = (2.0 * (2.0 * 20f64.to_radians().tan()).atan()).to_degrees() as f32;
        assert!(close(horizontal_fov(40.0, "y", 200, 100).unwrap(), wide));
        assert!(close(
            horizontal_fov(40.0, "smaller", 200, 100).unwrap(),
            wide
        ));
        assert!(close(
            horizontal_fov(40.0, "larger", 200, 100).unwrap(),
            40.0
        ));
        assert!(horizontal_fov(40.0, "z", 1, 1).is_err());
        assert!(horizontal_fov(180.0, "x", 1, 1).is_err());
    }
}
