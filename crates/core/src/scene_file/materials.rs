//! Materials: the `[materials.NAME]` tables, checked against their `type`, and the
//! [`MaterialIds`] shapes refer to them by.

use super::error::{Check, fail};
use super::values::{
    Kind, MAX_MAGNITUDE, NumberOrTriple, PresentKey, Triple, list, number, only_own_keys, positive,
    present, radiance, reflectance, required, three,
};
use crate::color::Rgb;
use crate::material::{Material, Texture};
use crate::scene::{MaterialId, SceneBuilder};
use serde::Deserialize;
use serde::de::{self, Deserializer, MapAccess, SeqAccess, Visitor};
use std::fmt;
use std::ops::Range;
use toml::Spanned;

/// The `[materials.NAME]` tables, in file order.
#[derive(Default)]
pub(super) struct MaterialDefs(Vec<(String, MaterialDef)>);

impl<'de> Deserialize<'de> for MaterialDefs {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_map(MaterialDefsVisitor)
    }
}

/// Reads [`MaterialDefs`], keeping the order of the file.
struct MaterialDefsVisitor;

impl<'de> Visitor<'de> for MaterialDefsVisitor {
    type Value = MaterialDefs;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a table of named material tables")
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<MaterialDefs, A::Error> {
        let mut defs = Vec::new();
        while let Some(entry) = map.next_entry()? {
            defs.push(entry);
        }
        Ok(MaterialDefs(defs))
    }
}

/// A material's `type`.
#[derive(Clone, Copy, Deserialize)]
#[serde(rename_all = "lowercase")]
enum MaterialKind {
    Diffuse,
    Mirror,
    Dielectric,
    Conductor,
}

impl Kind for MaterialKind {
    fn describe(self) -> &'static str {
        match self {
            MaterialKind::Diffuse => "a diffuse material",
            MaterialKind::Mirror => "a mirror material",
            MaterialKind::Dielectric => "a dielectric material",
            MaterialKind::Conductor => "a conductor material",
        }
    }

    fn keys(self) -> &'static [&'static str] {
        match self {
            MaterialKind::Diffuse => &["albedo", "two_sided"],
            MaterialKind::Mirror => &["reflectance"],
            MaterialKind::Dielectric => &["eta"],
            MaterialKind::Conductor => &["alpha", "eta", "k"],
        }
    }
}

/// One `[materials.NAME]` table: the keys of every material type.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct MaterialDef {
    #[serde(rename = "type")]
    kind: Spanned<MaterialKind>,
    albedo: Option<AlbedoDef>,
    two_sided: Option<Spanned<bool>>,
    reflectance: Option<Spanned<Triple>>,
    eta: Option<Spanned<NumberOrTriple>>,
    k: Option<Spanned<Triple>>,
    alpha: Option<Spanned<f32>>,
}

impl MaterialDef {
    /// The type-specific keys present.
    fn present_keys(&self) -> [PresentKey; 6] {
        [
            self.albedo.as_ref().map(|a| ("albedo", a.span())),
            present("two_sided", &self.two_sided),
            present("reflectance", &self.reflectance),
            present("eta", &self.eta),
            present("k", &self.k),
            present("alpha", &self.alpha),
        ]
    }
}

/// A diffuse albedo: a colour or a checker table.
enum AlbedoDef {
    /// `[r, g, b]`, three components with their spans (the value itself may be a table,
    /// which cannot be [`Spanned`], so the components carry the positions).
    Color([Spanned<f32>; 3]),
    /// `{ checker = ..., scale = ... }`.
    Checker(CheckerDef),
}

impl AlbedoDef {
    /// Where it is: from the first to the last component of a colour, or the checker's
    /// colours.
    fn span(&self) -> Range<usize> {
        match self {
            AlbedoDef::Color([r, _, b]) => r.span().start..b.span().end,
            AlbedoDef::Checker(c) => c.checker.span(),
        }
    }
}

impl<'de> Deserialize<'de> for AlbedoDef {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(AlbedoVisitor)
    }
}

/// Reads an [`AlbedoDef`].
struct AlbedoVisitor;

impl<'de> Visitor<'de> for AlbedoVisitor {
    type Value = AlbedoDef;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("an array of 3 numbers or a checker table")
    }

    fn visit_seq<A: SeqAccess<'de>>(self, seq: A) -> Result<AlbedoDef, A::Error> {
        three(seq).map(AlbedoDef::Color)
    }

    fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<AlbedoDef, A::Error> {
        CheckerDef::deserialize(de::value::MapAccessDeserializer::new(map)).map(AlbedoDef::Checker)
    }
}

/// `albedo = { checker = [[r, g, b], [r, g, b]], scale = N }`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CheckerDef {
    checker: Spanned<Vec<Spanned<Triple>>>,
    scale: Spanned<f32>,
}

/// Checks every material and adds it to the builder.
pub(super) fn add_materials(b: &mut SceneBuilder, defs: &MaterialDefs) -> Check<MaterialIds> {
    let mut ids = Vec::with_capacity(defs.0.len());
    for (name, def) in &defs.0 {
        ids.push((name.clone(), b.material(material(def)?)));
    }
    Ok(MaterialIds(ids))
}

/// Checks one material.
fn material(def: &MaterialDef) -> Check<Material> {
    let kind = *def.kind.get_ref();
    only_own_keys(kind, &def.present_keys())?;
    match kind {
        MaterialKind::Diffuse => match &def.albedo {
            Some(albedo) => Ok(Material::Diffuse {
                albedo: texture(albedo)?,
                two_sided: def.two_sided.as_ref().is_some_and(|v| *v.get_ref()),
            }),
            None => fail(&def.kind, "a diffuse material needs `albedo`"),
        },
        MaterialKind::Mirror => Ok(Material::Mirror {
            reflectance: reflectance(
                required(&def.reflectance, "reflectance", &def.kind)?,
                "reflectance",
            )?,
        }),
        MaterialKind::Dielectric => Ok(Material::Dielectric {
            eta: dielectric_eta(required(&def.eta, "eta", &def.kind)?)?,
        }),
        MaterialKind::Conductor => conductor(def),
    }
}

/// Checks a diffuse albedo.
fn texture(def: &AlbedoDef) -> Check<Texture> {
    match def {
        AlbedoDef::Color(c) => {
            let mut rgb = [0.0; 3];
            for (out, v) in rgb.iter_mut().zip(c) {
                *out = number(v, "albedo")?;
                if !(0.0..=1.0).contains(out) {
                    return fail(
                        v,
                        format!("`albedo` components must lie in [0, 1], got {out}"),
                    );
                }
            }
            Ok(Texture::Constant(Rgb::from(rgb)))
        }
        AlbedoDef::Checker(c) => {
            let [a, b] = c.checker.get_ref().as_slice() else {
                return fail(
                    &c.checker,
                    "`checker` must hold two colours: [[r, g, b], [r, g, b]]",
                );
            };
            Ok(Texture::Checker {
                a: reflectance(a, "checker")?,
                b: reflectance(b, "checker")?,
                scale: positive(&c.scale, "scale")?,
            })
        }
    }
}

/// A dielectric's single, positive `eta`.
fn dielectric_eta(v: &Spanned<NumberOrTriple>) -> Check<f32> {
    match *v.get_ref() {
        NumberOrTriple::Number(x) => positive(&Spanned::new(v.span(), x), "eta"),
        NumberOrTriple::Triple(_) => fail(v, "a dielectric's `eta` is a single number"),
    }
}

/// A conductor: aluminium unless `eta` or `k` say otherwise.
fn conductor(def: &MaterialDef) -> Check<Material> {
    let v = required(&def.alpha, "alpha", &def.kind)?;
    let alpha = number(v, "alpha")?;
    if !(1e-3..=1.0).contains(&alpha) {
        return fail(
            v,
            format!("`alpha` (GGX roughness) must lie in [0.001, 1], got {alpha}"),
        );
    }
    let mut m = Material::aluminium(alpha);
    if let Material::Conductor { eta, k, .. } = &mut m {
        if let Some(v) = &def.eta {
            *eta = conductor_eta(v)?;
        }
        if let Some(v) = &def.k {
            *k = radiance(v, "k")?;
        }
    }
    Ok(m)
}

/// A conductor's `eta`: positive, one number or one per channel.
fn conductor_eta(v: &Spanned<NumberOrTriple>) -> Check<Rgb> {
    let e = v.get_ref().to_vec3();
    if e.is_finite() && e.min_element() > 0.0 && e.max_element() <= MAX_MAGNITUDE {
        Ok(Rgb(e))
    } else {
        fail(
            v,
            format!(
                "`eta` must be positive and at most 1e9, got {:?}",
                e.to_array()
            ),
        )
    }
}

/// The materials added to the builder, by name, in file order.
pub(super) struct MaterialIds(Vec<(String, MaterialId)>);

impl MaterialIds {
    /// The material a shape names.
    pub(super) fn get(&self, name: &Spanned<String>) -> Check<MaterialId> {
        let wanted = name.get_ref();
        match self.0.iter().find(|(n, _)| n == wanted) {
            Some((_, id)) => Ok(*id),
            None if self.0.is_empty() => fail(
                name,
                format!("unknown material `{wanted}`: no materials are defined"),
            ),
            None => fail(
                name,
                format!(
                    "unknown material `{wanted}`; defined materials are {}",
                    list(self.0.iter().map(|(n, _)| n.as_str()))
                ),
            ),
        }
    }
}
