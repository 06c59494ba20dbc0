//! BSDFs: `diffuse`, `conductor`, `roughconductor` (GGX), `dielectric` and `twosided`, as
//! [`Material`]s.

use super::error::{Check, Warning, list};
use super::props::{Nested, Props};
use super::tables::{CONDUCTORS, IORS, conductor, ior};
use super::tree::Element;
use crate::color::Rgb;
use crate::material::{Material, Texture};
use std::collections::HashMap;

/// The BSDF plugins the loader takes.
pub(super) const SUPPORTED: &[&str] = &[
    "diffuse",
    "conductor",
    "roughconductor",
    "dielectric",
    "twosided",
];

/// GGX roughness standing in for a smooth conductor with a complex index of refraction
/// (pt's mirror has no Fresnel term; at this roughness the lobe is a mirror to the eye).
pub(super) const SMOOTH_ALPHA: f32 = 1e-3;

/// Objects with an `id`, for `<ref>`s.
pub(super) type Ids<'a> = HashMap<String, &'a Element>;

/// The element a nested BSDF or reference stands for, which must be a `<bsdf>`.
pub(super) fn resolve<'a>(n: Nested<'a>, ids: &Ids<'a>) -> Check<&'a Element> {
    match n {
        Nested::Object(e) => Ok(e),
        Nested::Ref(r) => {
            let id = r.value("id").expect("checked by Props");
            match ids.get(id) {
                Some(e) if e.tag == "bsdf" => Ok(e),
                Some(e) => Err(r.at.error(format!(
                    "`{id}` is a <{}>, not a <bsdf> (defined at line {})",
                    e.tag, e.at.line
                ))),
                None => Err(r.at.error(format!(
                    "no object has id `{id}` (objects must be defined before they are referenced)"
                ))),
            }
        }
    }
}

/// The material of `<bsdf>` element `el`.
pub(super) fn material(
    el: &Element,
    ids: &Ids<'_>,
    warnings: &mut Vec<Warning>,
) -> Check<Material> {
    let p = Props::of(el)?;
    match p.plugin {
        "diffuse" => {
            let albedo = reflectance(&p, "reflectance", 0.5)?;
            p.finish(&["reflectance"], &[], warnings)?;
            Ok(Material::Diffuse {
                albedo: Texture::Constant(albedo),
                two_sided: false,
            })
        }
        "conductor" => {
            let m = conductor_material(&p, None)?;
            p.finish(
                &["material", "eta", "k", "specular_reflectance"],
                &[],
                warnings,
            )?;
            Ok(m)
        }
        "roughconductor" => {
            match p.string("distribution")? {
                Some("ggx") => {}
                Some(other) => {
                    return Err(p.at("distribution").error(format!(
                        "distribution `{other}` is not supported: pt's microfacet model is `ggx`"
                    )));
                }
                None => {
                    return Err(p.el.at.error(
                        "a roughconductor's distribution defaults to `beckmann` in Mitsuba, and pt's microfacet model is GGX: add <string name=\"distribution\" value=\"ggx\"/>",
                    ));
                }
            }
            if p.boolean("sample_visible")? == Some(false) {
                warnings.push(p.at("sample_visible").warning(
                    "`sample_visible` is ignored: pt always samples visible normals (the same image, less noise)",
                ));
            }
            let alpha = roughness(&p)?;
            let m = conductor_material(&p, Some(alpha))?;
            p.finish(
                &[
                    "distribution",
                    "alpha",
                    "alpha_u",
                    "alpha_v",
                    "material",
                    "eta",
                    "k",
                    "specular_reflectance",
                    "sample_visible",
                ],
                &[],
                warnings,
            )?;
            Ok(m)
        }
        "dielectric" => {
            let index = |name: &str, default: &str| -> Check<f32> {
                match p.float_or_name(name)? {
                    Some(Ok(x)) if x > 0.0 => Ok(x as f32),
                    Some(Ok(x)) => Err(p
                        .at(name)
                        .error(format!("`{name}` must be positive, got {x}"))),
                    Some(Err(n)) => ior(n).ok_or_else(|| {
                        p.at(name).error(format!(
                            "unknown index of refraction `{n}`; known names are {}",
                            list(IORS.iter().map(|(n, _)| *n))
                        ))
                    }),
                    None => Ok(ior(default).expect("a known default")),
                }
            };
            let eta = index("int_ior", "bk7")? / index("ext_ior", "air")?;
            for name in ["specular_reflectance", "specular_transmittance"] {
                if p.color(name)?.is_some_and(|c| c != Rgb::WHITE) {
                    return Err(p.at(name).error(format!(
                        "`{name}` other than 1 is not supported: pt's glass is clear"
                    )));
                }
            }
            p.finish(
                &[
                    "int_ior",
                    "ext_ior",
                    "specular_reflectance",
                    "specular_transmittance",
                ],
                &[],
                warnings,
            )?;
            Ok(Material::Dielectric { eta })
        }
        "twosided" => {
            let inner = p.nested("bsdf");
            let [one] = inner[..] else {
                return Err(p.el.at.error(if inner.is_empty() {
                    "a twosided BSDF needs one nested <bsdf>".to_string()
                } else {
                    "twosided with different front and back BSDFs is not supported: give one nested <bsdf>".to_string()
                }));
            };
            let el = resolve(one, ids)?;
            let m = material(el, ids, warnings)?;
            p.finish(&[], &[], warnings)?;
            match m {
                Material::Diffuse { albedo, .. } => Ok(Material::Diffuse {
                    albedo,
                    two_sided: true,
                }),
                Material::Dielectric { .. } => Err(one
                    .element()
                    .at
                    .error("twosided cannot wrap a dielectric (it transmits)")),
                other => {
                    warnings.push(p.el.at.warning(
                        "twosided around a conductor: pt's conductors reflect on their front side only (the same image for closed shapes)",
                    ));
                    Ok(other)
                }
            }
        }
        other => Err(p.el.at.error(format!(
            "unsupported BSDF `{other}`; supported are {}",
            list(SUPPORTED.iter().copied())
        ))),
    }
}

/// A reflectance in `[0, 1]` per channel, `default` if absent.
fn reflectance(p: &Props<'_>, name: &str, default: f32) -> Check<Rgb> {
    match p.color(name)? {
        None => Ok(Rgb::splat(default)),
        Some(c) if c.0.min_element() >= 0.0 && c.0.max_element() <= 1.0 => Ok(c),
        Some(c) => Err(p.at(name).error(format!(
            "`{name}` must lie in [0, 1] per channel, got {:?}",
            c.to_array()
        ))),
    }
}

/// A roughconductor's isotropic GGX roughness, in `[0.001, 1]`.
fn roughness(p: &Props<'_>) -> Check<f32> {
    let alpha = p.float("alpha")?;
    let (u, v) = (p.float("alpha_u")?, p.float("alpha_v")?);
    let (value, name) = match (alpha, u, v) {
        (Some(a), None, None) => (a, "alpha"),
        (None, None, None) => (0.1, "alpha"),
        (None, Some(u), Some(v)) if u == v => (u, "alpha_u"),
        (None, Some(_), Some(_)) => {
            return Err(p
                .at("alpha_v")
                .error("anisotropic roughness (alpha_u != alpha_v) is not supported"));
        }
        _ => {
            return Err(p
                .at("alpha")
                .error("give either `alpha`, or both `alpha_u` and `alpha_v` (equal), not a mix"));
        }
    };
    if (1e-3..=1.0).contains(&value) {
        Ok(value as f32)
    } else {
        Err(p.at(name).error(format!(
            "`{name}` (GGX roughness) must lie in [0.001, 1], got {value}"
        )))
    }
}

/// A conductor from `material` or `eta` and `k`; smooth if `alpha` is `None`.
fn conductor_material(p: &Props<'_>, alpha: Option<f32>) -> Check<Material> {
    let name = p.string("material")?;
    let (eta, k) = (p.color("eta")?, p.color("k")?);
    let tint = p.color("specular_reflectance")?;
    let (eta, k) = match (name, eta, k) {
        (Some(_), Some(_), _) | (Some(_), _, Some(_)) => {
            return Err(p
                .at("material")
                .error("give either `material` or `eta` and `k`, not both"));
        }
        (None, Some(eta), Some(k)) => (eta, k),
        (None, Some(_), None) | (None, None, Some(_)) => {
            return Err(p.el.at.error("a conductor needs both `eta` and `k`"));
        }
        (Some("none") | None, None, None) => {
            // Mitsuba's default: a perfect reflector, tinted by `specular_reflectance`.
            let tint = tint.unwrap_or(Rgb::WHITE);
            if !(tint.0.min_element() >= 0.0 && tint.0.max_element() <= 1.0) {
                return Err(p
                    .at("specular_reflectance")
                    .error("`specular_reflectance` must lie in [0, 1] per channel"));
            }
            return Ok(match alpha {
                None => Material::Mirror { reflectance: tint },
                Some(alpha) if tint == Rgb::WHITE => Material::Conductor {
                    eta: Rgb::BLACK,
                    k: Rgb::WHITE,
                    alpha,
                },
                Some(_) => {
                    return Err(p.at("specular_reflectance").error(
                        "`specular_reflectance` other than 1 is supported only for a smooth conductor of material `none` (a mirror)",
                    ));
                }
            });
        }
        (Some(n), None, None) => conductor(n).ok_or_else(|| {
            p.at("material").error(format!(
                "unknown conductor `{n}`; supported are `none`, {}",
                list(CONDUCTORS.iter().map(|(n, _, _)| *n))
            ))
        })?,
    };
    if tint.is_some_and(|t| t != Rgb::WHITE) {
        return Err(p.at("specular_reflectance").error(
            "`specular_reflectance` other than 1 is supported only for a smooth conductor of material `none` (a mirror)",
        ));
    }
    for (name, c) in [("eta", eta), ("k", k)] {
        if c.0.min_element() < 0.0 {
            return Err(p.at(name).error(format!("`{name}` must not be negative")));
        }
    }
    Ok(Material::Conductor {
        eta,
        k,
        alpha: alpha.unwrap_or(SMOOTH_ALPHA),
    })
}
