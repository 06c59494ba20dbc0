//! Lights: the `[[lights]]` tables, at most one of them an environment.

use super::error::{Check, fail};
use super::shapes::RotateDef;
use super::values::{
    Kind, PresentKey, Triple, direction, non_negative, only_own_keys, positive, present, radiance,
    required, vector,
};
use crate::color::Rgb;
use crate::envmap::EnvironmentMap;
use crate::light::Environment;
use crate::scene::SceneBuilder;
use crate::sky::{Sky, SkyParams};
use glam::Mat3;
use serde::Deserialize;
use std::path::Path;
use toml::Spanned;

/// A light's `type`.
#[derive(Clone, Copy, Deserialize)]
#[serde(rename_all = "lowercase")]
enum LightKind {
    Point,
    Constant,
    Sky,
    Envmap,
}

impl Kind for LightKind {
    fn describe(self) -> &'static str {
        match self {
            LightKind::Point => "a point light",
            LightKind::Constant => "a constant environment",
            LightKind::Sky => "a sky",
            LightKind::Envmap => "an environment map",
        }
    }

    fn keys(self) -> &'static [&'static str] {
        match self {
            LightKind::Point => &["position", "intensity"],
            LightKind::Constant => &["radiance"],
            LightKind::Sky => &[
                "sun_direction",
                "sun_radius_deg",
                "sun_radiance",
                "zenith",
                "horizon",
                "ground",
            ],
            LightKind::Envmap => &["file", "scale", "rotate"],
        }
    }
}

/// One `[[lights]]` table: the keys of every light type.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct LightDef {
    #[serde(rename = "type")]
    kind: Spanned<LightKind>,
    position: Option<Spanned<Triple>>,
    intensity: Option<Spanned<Triple>>,
    radiance: Option<Spanned<Triple>>,
    sun_direction: Option<Spanned<Triple>>,
    sun_radius_deg: Option<Spanned<f32>>,
    sun_radiance: Option<Spanned<Triple>>,
    zenith: Option<Spanned<Triple>>,
    horizon: Option<Spanned<Triple>>,
    ground: Option<Spanned<Triple>>,
    file: Option<Spanned<String>>,
    scale: Option<Spanned<f32>>,
    rotate: Option<RotateDef>,
}

impl LightDef {
    /// The type-specific keys present.
    fn present_keys(&self) -> [PresentKey; 12] {
        [
            present("position", &self.position),
            present("intensity", &self.intensity),
            present("radiance", &self.radiance),
            present("sun_direction", &self.sun_direction),
            present("sun_radius_deg", &self.sun_radius_deg),
            present("sun_radiance", &self.sun_radiance),
            present("zenith", &self.zenith),
            present("horizon", &self.horizon),
            present("ground", &self.ground),
            present("file", &self.file),
            present("scale", &self.scale),
            self.rotate.as_ref().map(|r| ("rotate", r.axis.span())),
        ]
    }
}

/// Checks the lights and adds them to the builder; environment map files are found relative
/// to `base_dir`.
pub(super) fn add_lights(b: &mut SceneBuilder, defs: &[LightDef], base_dir: &Path) -> Check<()> {
    let mut has_environment = false;
    for def in defs {
        let kind = &def.kind;
        only_own_keys(*kind.get_ref(), &def.present_keys())?;
        match kind.get_ref() {
            LightKind::Point => {
                let position = required(&def.position, "position", kind)?;
                let intensity = required(&def.intensity, "intensity", kind)?;
                b.point_light(
                    vector(position, "position")?,
                    radiance(intensity, "intensity")?,
                );
            }
            LightKind::Constant | LightKind::Sky | LightKind::Envmap if has_environment => {
                return fail(
                    kind,
                    "a second environment: a scene has at most one `constant`, `sky` or `envmap` light",
                );
            }
            LightKind::Constant => {
                let le = radiance(required(&def.radiance, "radiance", kind)?, "radiance")?;
                b.environment(Environment::Constant { le });
                has_environment = true;
            }
            LightKind::Sky => {
                b.environment(Environment::Sky(Box::new(Sky::new(sky_params(def)?))));
                has_environment = true;
            }
            LightKind::Envmap => {
                b.environment(Environment::Map(Box::new(environment_map(def, base_dir)?)));
                has_environment = true;
            }
        }
    }
    Ok(())
}

/// The sky's parameters, defaults filled in.
fn sky_params(def: &LightDef) -> Check<SkyParams> {
    let d = SkyParams::default();
    let color = |v: &Option<Spanned<Triple>>, key: &str, default: Rgb| match v {
        Some(v) => radiance(v, key),
        None => Ok(default),
    };
    let sun_radius_deg = match &def.sun_radius_deg {
        Some(v) => {
            let r = positive(v, "sun_radius_deg")?;
            if r > 90.0 {
                return fail(v, format!("`sun_radius_deg` must be at most 90, got {r}"));
            }
            r
        }
        None => d.sun_radius_deg,
    };
    Ok(SkyParams {
        sun_direction: match &def.sun_direction {
            Some(v) => direction(v, "sun_direction")?,
            None => d.sun_direction,
        },
        sun_radius_deg,
        sun_radiance: color(&def.sun_radiance, "sun_radiance", d.sun_radiance)?,
        zenith: color(&def.zenith, "zenith", d.zenith)?,
        horizon: color(&def.horizon, "horizon", d.horizon)?,
        ground: color(&def.ground, "ground", d.ground)?,
    })
}

/// Loads and places an environment map.
fn environment_map(def: &LightDef, base_dir: &Path) -> Check<EnvironmentMap> {
    let file = required(&def.file, "file", &def.kind)?;
    let scale = match &def.scale {
        Some(v) => non_negative(v, "scale")?,
        None => 1.0,
    };
    let rotation = match &def.rotate {
        Some(r) => Mat3::from(r.affine()?.matrix3),
        None => Mat3::IDENTITY,
    };
    EnvironmentMap::load(&base_dir.join(file.get_ref()), scale, rotation)
        .or_else(|e| fail(file, e.to_string()))
}
