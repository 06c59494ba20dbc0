//! Emitters outside shapes: `point`, `spot`, `constant` and `envmap` (at most one
//! environment).

use super::build::Build;
use super::error::Check;
use super::props::Props;
use super::transform::affine;
use super::tree::Element;
use crate::color::Rgb;
use crate::envmap::EnvironmentMap;
use crate::light::{Environment, Spot};
use glam::{Mat3, Vec3};

/// Adds `<emitter>` element `el` to the scene.
pub(super) fn emitter(el: &Element, ctx: &mut Build<'_>) -> Check<()> {
    let p = Props::of(el)?;
    let radiance = |name: &str| -> Check<Rgb> {
        match p.color(name)?.unwrap_or(Rgb::WHITE) {
            c if c.0.min_element() >= 0.0 => Ok(c),
            _ => Err(p.at(name).error(format!("`{name}` must not be negative"))),
        }
    };
    match p.plugin {
        "point" => {
            let position = match (p.vector("position")?, p.transform("to_world")?) {
                (Some(_), Some(_)) => {
                    return Err(p
                        .at("to_world")
                        .error("give either `position` or `to_world`, not both"));
                }
                (Some(x), None) => x,
                (None, Some(m)) => affine(&m, p.at("to_world"))?.transform_point3(Vec3::ZERO),
                (None, None) => Vec3::ZERO,
            };
            let intensity = radiance("intensity")?;
            ctx.b.point_light(position, intensity);
            p.finish(&["position", "to_world", "intensity"], &[], &mut ctx.warnings)
        }
        "spot" => {
            let m = match p.transform("to_world")? {
                Some(m) => affine(&m, p.at("to_world"))?,
                None => glam::Affine3A::IDENTITY,
            };
            let axis = m.transform_vector3(Vec3::Z).normalize_or_zero();
            if axis == Vec3::ZERO {
                return Err(p.at("to_world").error("the spot's to_world flattens its axis"));
            }
            let degrees = |name: &str, default: f64, max: f64| -> Check<f32> {
                match p.float(name)?.unwrap_or(default) {
                    x if x > 0.0 && x <= max => Ok(x.to_radians() as f32),
                    x => Err(p
                        .at(name)
                        .error(format!("`{name}` must lie in (0, {max}] degrees, got {x}"))),
                }
            };
            let cutoff = degrees("cutoff_angle", 20.0, 180.0)?;
            let beam = degrees("beam_width", f64::from(cutoff.to_degrees()) * 0.75, f64::from(cutoff.to_degrees()))?;
            ctx.b.spot_light(Spot {
                position: m.transform_point3(Vec3::ZERO),
                axis,
                intensity: radiance("intensity")?,
                cutoff,
                beam,
            });
            p.finish(
                &["to_world", "intensity", "cutoff_angle", "beam_width"],
                &[],
                &mut ctx.warnings,
            )
        }
        "constant" | "envmap" => {
            if ctx.has_environment {
                return Err(p.el.at.error(
                    "a second environment: a scene has at most one `constant` or `envmap` emitter",
                ));
            }
            ctx.has_environment = true;
            let env = if p.plugin == "constant" {
                let le = radiance("radiance")?;
                p.finish(&["radiance"], &[], &mut ctx.warnings)?;
                Environment::Constant { le }
            } else {
                Environment::Map(Box::new(envmap(&p, ctx)?))
            };
            ctx.b.environment(env);
            Ok(())
        }
        "area" => Err(p.el.at.error("an `area` emitter belongs inside a <shape>")),
        other => Err(p.el.at.error(format!(
            "unsupported emitter `{other}`; supported are `area` (inside a shape), `point`, `spot`, `constant`, `envmap`"
        ))),
    }
}

/// An `envmap`: `filename`, `scale` and a rotation `to_world`.
fn envmap(p: &Props<'_>, ctx: &mut Build<'_>) -> Check<EnvironmentMap> {
    let Some(file) = p.string("filename")? else {
        return Err(p.el.at.error("an envmap needs `filename`"));
    };
    let scale = match p.float("scale")?.unwrap_or(1.0) {
        s if s >= 0.0 => s as f32,
        s => {
            return Err(p
                .at("scale")
                .error(format!("`scale` must not be negative, got {s}")));
        }
    };
    let rotation = match p.transform("to_world")? {
        Some(m) => {
            let a = affine(&m, p.at("to_world"))?;
            if a.translation.length() > 0.0 {
                ctx.warnings.push(p.at("to_world").warning(
                    "the translation of an envmap's to_world is ignored: the map is infinitely far",
                ));
            }
            Mat3::from(a.matrix3)
        }
        None => Mat3::IDENTITY,
    };
    let map = EnvironmentMap::load(&p.el.dir.join(file), scale, rotation).map_err(|e| {
        let name = if matches!(e, crate::envmap::EnvMapError::NotARotation) {
            "to_world"
        } else {
            "filename"
        };
        p.at(name).error(e.to_string())
    })?;
    p.finish(
        &["filename", "scale", "to_world", "mis_compensation"],
        &[(
            "mis_compensation",
            "pt samples the map by radiance alone (the same image, other noise)",
        )],
        &mut ctx.warnings,
    )?;
    Ok(map)
}
