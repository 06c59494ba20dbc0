//! Camera and render settings: `[camera]` and `[render]`.

use super::error::{Check, fail};
use super::values::{Triple, direction, non_negative, number, positive, vector};
use crate::camera::CameraDesc;
use crate::scene::RenderDefaults;
use glam::Vec3;
use serde::Deserialize;
use toml::Spanned;

/// Largest image width or height in `[render]`.
const MAX_IMAGE_SIDE: u32 = 16384;

/// `[camera]`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct CameraDef {
    from: Spanned<Triple>,
    to: Spanned<Triple>,
    up: Option<Spanned<Triple>>,
    fov: Spanned<f32>,
    lens_radius: Option<Spanned<f32>>,
    focus_distance: Option<Spanned<f32>>,
}

/// Checks the camera.
pub(super) fn camera(def: &CameraDef) -> Check<CameraDesc> {
    let from = vector(&def.from, "from")?;
    let to = vector(&def.to, "to")?;
    let view = (to - from).normalize_or_zero();
    if view == Vec3::ZERO {
        return fail(&def.to, "`to` must differ from `from`");
    }
    let up = match &def.up {
        Some(v) => direction(v, "up")?,
        None => Vec3::Y,
    };
    if view.cross(up).length() < 1e-4 {
        return match &def.up {
            Some(v) => fail(
                v,
                "`up` must not be parallel to the view direction `to - from`",
            ),
            None => fail(
                &def.to,
                "the view direction `to - from` is parallel to the default `up` [0, 1, 0]: give `up`",
            ),
        };
    }
    let fov = number(&def.fov, "fov")?;
    if !(fov > 0.0 && fov < 180.0) {
        return fail(
            &def.fov,
            format!("`fov` must lie strictly between 0 and 180 degrees, got {fov}"),
        );
    }
    let lens_radius = match &def.lens_radius {
        Some(v) => non_negative(v, "lens_radius")?,
        None => 0.0,
    };
    let focus_distance = match &def.focus_distance {
        Some(v) => positive(v, "focus_distance")?,
        None => (to - from).length(),
    };
    Ok(CameraDesc {
        from,
        to,
        up,
        fov_deg: fov,
        lens_radius,
        focus_distance,
    })
}

/// `[render]`.
#[derive(Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RenderDef {
    width: Option<Spanned<u32>>,
    height: Option<Spanned<u32>>,
    spp: Option<Spanned<u32>>,
    max_depth: Option<Spanned<u32>>,
}

/// Checks the render settings, filling in defaults.
pub(super) fn render_defaults(def: &RenderDef) -> Check<RenderDefaults> {
    let d = RenderDefaults::default();
    Ok(RenderDefaults {
        width: count(&def.width, "width", d.width, MAX_IMAGE_SIDE)?,
        height: count(&def.height, "height", d.height, MAX_IMAGE_SIDE)?,
        spp: count(&def.spp, "spp", d.spp, u32::MAX)?,
        max_depth: def.max_depth.as_ref().map(|v| *v.get_ref()),
        rr_min_depth: None,
        params: d.params,
    })
}

/// A count in `1..=max`, or `default` if absent.
fn count(v: &Option<Spanned<u32>>, key: &str, default: u32, max: u32) -> Check<u32> {
    match v {
        None => Ok(default),
        Some(v) if *v.get_ref() == 0 => fail(v, format!("`{key}` must be at least 1")),
        Some(v) if *v.get_ref() > max => fail(
            v,
            format!("`{key}` must be at most {max}, got {}", v.get_ref()),
        ),
        Some(v) => Ok(*v.get_ref()),
    }
}
