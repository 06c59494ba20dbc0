//! Scene files: a scene described in TOML, loaded into a [`Scene`].
//!
//! [`load_scene_file`] reads a file, [`parse_scene`] parses text. The scene is named after the
//! file stem (`scenes/cornell.toml` gives `cornell`). Every problem is a [`SceneFileError`]
//! that names the file, the 1-based line and column of the offending text and what is wrong:
//!
//! ```text
//! scenes/broken.toml:14:10: `radius` must be positive, got -0.5
//! ```
//!
//! No input makes the loader panic.
//!
//! # Format
//!
//! Points, directions and colours are arrays of three numbers (colours are linear RGB);
//! angles are in degrees. Integers are accepted wherever a number is expected. Unknown keys,
//! and keys that belong to another `type`, are errors. Every number must be finite and at
//! most `1e9` in magnitude, and so must every coordinate of a shape after its transform.
//!
//! ## `[camera]` (required)
//!
//! | key | meaning | default |
//! |---|---|---|
//! | `from` | eye position | required |
//! | `to` | point looked at | required |
//! | `up` | up direction, not parallel to `to - from` | `[0, 1, 0]` |
//! | `fov` | horizontal field of view, in `(0, 180)` | required |
//! | `lens_radius` | thin-lens radius, `0` for a pinhole | `0` |
//! | `focus_distance` | distance to the plane in focus | `\|to - from\|` |
//!
//! ## `[render]` (optional)
//!
//! Suggested settings ([`RenderDefaults`]): `width` and `height` (pixels, 1 to 16384), `spp`
//! (at least 1) and `max_depth` (bounces); each defaults to [`RenderDefaults::default`].
//!
//! ## `[materials.NAME]`
//!
//! One table per material, referenced by shapes as `material = "NAME"`; `type` selects the
//! [`Material`]:
//!
//! | `type` | keys |
//! |---|---|
//! | `"diffuse"` | `albedo = [r, g, b]` or `albedo = { checker = [[r, g, b], [r, g, b]], scale = N }` (`N` squares per unit of `u` and `v`), components in `[0, 1]`; `two_sided = false` |
//! | `"mirror"` | `reflectance = [r, g, b]`, in `[0, 1]` |
//! | `"dielectric"` | `eta` (interior over exterior index, positive) |
//! | `"conductor"` | `alpha` (GGX roughness in `[0.001, 1]`); optional `eta` and `k` (a number or `[r, g, b]`), defaults from [`Material::aluminium`] |
//!
//! Materials are added to the scene in file order, used or not.
//!
//! ## `[[shapes]]`
//!
//! | `type` | keys |
//! |---|---|
//! | `"sphere"` | `center`, `radius` (positive) |
//! | `"rectangle"` | `corner`, `edge1`, `edge2`: the parallelogram `corner + a edge1 + b edge2`, `a, b` in `[0, 1]`; its front side faces along `edge1 x edge2` |
//! | `"triangle"` | `p0`, `p1`, `p2`; front side along `(p1 - p0) x (p2 - p0)` |
//! | `"box"` | the cube `[-1, 1]^3`, or the box between corners `min` and `max`; faces point outwards |
//! | `"mesh"` | `file`: a Wavefront OBJ file, relative to the scene file's directory |
//!
//! Every shape also takes:
//!
//! - `material = "NAME"` (required);
//! - `emission = [r, g, b]`: makes it an area light of that radiance (non-negative), emitted
//!   from the front side, or from both if `two_sided_emission = true`; a box or a mesh emits
//!   from every face;
//! - `transform = { translate = [x, y, z], rotate_y = degrees, rotate = { axis = [x, y, z],
//!   degrees = d }, scale = s or [sx, sy, sz] }`, every part optional, applied as
//!   `translate * rotate * scale` (scale first, then rotate about the origin, then
//!   translate). At most one of `rotate_y` and `rotate`; scale factors must be non-zero
//!   (negative ones mirror); a sphere takes only a uniform scale.
//!
//! ## `[[lights]]`
//!
//! | `type` | keys |
//! |---|---|
//! | `"point"` | `position`, `intensity = [r, g, b]` (non-negative) |
//! | `"constant"` | an environment of `radiance = [r, g, b]` (non-negative) from every direction |
//! | `"sky"` | the procedural [`Sky`]: optional `sun_direction`, `sun_radius_deg` (in `(0, 90]`), `sun_radiance`, `zenith`, `horizon`, `ground`, defaults from [`SkyParams::default`] |
//!
//! A scene has at most one environment (`constant` or `sky`).
//!
//! # Example
//!
//! `scenes/spheres.toml` from the repository:
//!
#![doc = concat!("```toml\n", include_str!("../../../scenes/spheres.toml"), "```")]
//!
//! # Implementation
//!
//! The file is deserialized with `serde` and `toml`; values that need checking are wrapped in
//! [`Spanned`] so an error can point at them. Tables with a `type` are each read into one
//! struct holding every key any type accepts, then checked against their type: serde's
//! internally tagged enums would buffer the table and lose the source positions. Table-valued
//! keys are never wrapped in [`Spanned`], because tables written with dotted keys have no
//! position.

use crate::camera::CameraDesc;
use crate::color::Rgb;
use crate::light::Environment;
use crate::material::{Material, Texture};
use crate::mesh::{TransformError, TriangleMesh, transform_shape, unit_cube_faces};
use crate::scene::{Emission, MaterialId, RenderDefaults, Scene, SceneBuilder};
use crate::shape::Shape;
use crate::sky::{Sky, SkyParams};
use glam::{Affine3A, Vec3};
use serde::Deserialize;
use serde::de::{self, Deserializer, MapAccess, SeqAccess, Visitor};
use std::fmt;
use std::ops::Range;
use std::path::Path;
use toml::Spanned;

/// Largest magnitude of any number in a scene file, and of any coordinate of a placed shape:
/// larger values are typos, and products of them (areas, light powers) would overflow `f32`.
const MAX_MAGNITUDE: f32 = 1e9;

/// Largest image width or height in `[render]`.
const MAX_IMAGE_SIDE: u32 = 16384;

/// Why a scene file could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum SceneFileError {
    /// The file could not be read.
    #[error("{file}: cannot read scene file: {source}")]
    Io {
        /// The file, as given.
        file: String,
        /// The operating system's reason.
        source: std::io::Error,
    },
    /// The text is not a valid scene: malformed TOML, a wrong or missing key, or a value out
    /// of range.
    #[error("{file}:{line}:{column}: {message}")]
    Invalid {
        /// The file name, as given.
        file: String,
        /// 1-based line of the offending text.
        line: usize,
        /// 1-based column of the offending text, in characters.
        column: usize,
        /// What is wrong.
        message: String,
    },
}

/// Reads and parses the scene file at `path`; mesh files are found relative to its directory.
pub fn load_scene_file(path: &Path) -> Result<Scene, SceneFileError> {
    let file = path.display().to_string();
    let source = match std::fs::read_to_string(path) {
        Ok(source) => source,
        Err(source) => return Err(SceneFileError::Io { file, source }),
    };
    parse_scene(&source, &file, path.parent().unwrap_or(Path::new("")))
}

/// Parses the scene in `source`. `file_name` names it in errors and gives the scene its name
/// (the file stem); relative mesh paths are resolved against `base_dir`.
pub fn parse_scene(
    source: &str,
    file_name: &str,
    base_dir: &Path,
) -> Result<Scene, SceneFileError> {
    let invalid = |e: Located| {
        let (line, column) = line_column(source, e.span.start);
        SceneFileError::Invalid {
            file: file_name.to_owned(),
            line,
            column,
            message: e.message,
        }
    };
    let def: SceneDef = toml::from_str(source).map_err(|e| invalid(toml_error(&e)))?;
    build(&def, &scene_name(file_name), base_dir).map_err(invalid)
}

/// A problem with the text at `span` (byte offsets into the source).
struct Located {
    span: Range<usize>,
    message: String,
}

/// The result of checking one part of a scene file.
type Check<T> = Result<T, Located>;

/// An error located at `value`.
fn fail<T, V>(value: &Spanned<V>, message: impl Into<String>) -> Check<T> {
    Err(Located {
        span: value.span(),
        message: message.into(),
    })
}

/// A `toml` error as a one-line message at its span.
fn toml_error(e: &toml::de::Error) -> Located {
    Located {
        span: e.span().unwrap_or(0..0),
        message: e.message().lines().collect::<Vec<_>>().join(": "),
    }
}

/// 1-based line and column (counted in characters) of byte `offset` in `source`.
fn line_column(source: &str, offset: usize) -> (usize, usize) {
    let mut offset = offset.min(source.len());
    while !source.is_char_boundary(offset) {
        offset -= 1;
    }
    let before = &source[..offset];
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    (
        before.matches('\n').count() + 1,
        before[line_start..].chars().count() + 1,
    )
}

/// The file stem of `file_name`, or all of it if it has none.
fn scene_name(file_name: &str) -> String {
    Path::new(file_name).file_stem().map_or_else(
        || file_name.to_owned(),
        |s| s.to_string_lossy().into_owned(),
    )
}

/// The whole file.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SceneDef {
    camera: CameraDef,
    #[serde(default)]
    render: RenderDef,
    #[serde(default)]
    materials: MaterialDefs,
    #[serde(default)]
    shapes: Vec<ShapeDef>,
    #[serde(default)]
    lights: Vec<LightDef>,
}

/// Checks everything and builds the scene.
fn build(def: &SceneDef, name: &str, base_dir: &Path) -> Check<Scene> {
    let mut b = SceneBuilder::new(name, camera(&def.camera)?);
    b.defaults(render_defaults(&def.render)?);
    let materials = add_materials(&mut b, &def.materials)?;
    for shape in &def.shapes {
        add_shape(&mut b, shape, &materials, base_dir)?;
    }
    add_lights(&mut b, &def.lights)?;
    Ok(b.build())
}

// ---------------------------------------------------------------------------------------
// Values

/// Three numbers `[x, y, z]`: a point, a direction or a colour.
#[derive(Clone, Copy)]
struct Triple([f32; 3]);

impl<'de> Deserialize<'de> for Triple {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_seq(TripleVisitor).map(Triple)
    }
}

/// Reads an array of exactly three numbers (`toml` itself ignores extra elements).
struct TripleVisitor;

impl<'de> Visitor<'de> for TripleVisitor {
    type Value = [f32; 3];

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("an array of 3 numbers")
    }

    fn visit_seq<A: SeqAccess<'de>>(self, seq: A) -> Result<[f32; 3], A::Error> {
        three(seq)
    }
}

/// The elements of an array that must have exactly three.
fn three<'de, T: Deserialize<'de>, A: SeqAccess<'de>>(mut seq: A) -> Result<[T; 3], A::Error> {
    let mut values = Vec::with_capacity(3);
    while let Some(v) = seq.next_element()? {
        values.push(v);
    }
    let n = values.len();
    values
        .try_into()
        .map_err(|_| de::Error::invalid_length(n, &"an array of 3 numbers"))
}

/// A number, or an array of three numbers (`scale`, a conductor's `eta`).
#[derive(Clone, Copy)]
enum NumberOrTriple {
    Number(f32),
    Triple([f32; 3]),
}

impl NumberOrTriple {
    /// The three values, repeating a single number.
    fn to_vec3(self) -> Vec3 {
        match self {
            NumberOrTriple::Number(x) => Vec3::splat(x),
            NumberOrTriple::Triple(t) => Vec3::from(t),
        }
    }
}

impl<'de> Deserialize<'de> for NumberOrTriple {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(NumberOrTripleVisitor)
    }
}

/// Reads a [`NumberOrTriple`].
struct NumberOrTripleVisitor;

impl<'de> Visitor<'de> for NumberOrTripleVisitor {
    type Value = NumberOrTriple;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a number or an array of 3 numbers")
    }

    fn visit_f64<E: de::Error>(self, v: f64) -> Result<NumberOrTriple, E> {
        Ok(NumberOrTriple::Number(v as f32))
    }

    fn visit_i64<E: de::Error>(self, v: i64) -> Result<NumberOrTriple, E> {
        Ok(NumberOrTriple::Number(v as f32))
    }

    fn visit_u64<E: de::Error>(self, v: u64) -> Result<NumberOrTriple, E> {
        Ok(NumberOrTriple::Number(v as f32))
    }

    fn visit_seq<A: SeqAccess<'de>>(self, seq: A) -> Result<NumberOrTriple, A::Error> {
        TripleVisitor.visit_seq(seq).map(NumberOrTriple::Triple)
    }
}

/// `x` if it is finite and at most [`MAX_MAGNITUDE`] in magnitude.
fn number(v: &Spanned<f32>, key: &str) -> Check<f32> {
    let x = *v.get_ref();
    if x.is_finite() && x.abs() <= MAX_MAGNITUDE {
        Ok(x)
    } else {
        fail(
            v,
            format!("`{key}` must be a finite number of magnitude at most 1e9, got {x}"),
        )
    }
}

/// A [`number`] greater than zero.
fn positive(v: &Spanned<f32>, key: &str) -> Check<f32> {
    let x = number(v, key)?;
    if x > 0.0 {
        Ok(x)
    } else {
        fail(v, format!("`{key}` must be positive, got {x}"))
    }
}

/// A [`number`] that is not negative.
fn non_negative(v: &Spanned<f32>, key: &str) -> Check<f32> {
    let x = number(v, key)?;
    if x >= 0.0 {
        Ok(x)
    } else {
        fail(v, format!("`{key}` must not be negative, got {x}"))
    }
}

/// Three [`number`]s.
fn vector(v: &Spanned<Triple>, key: &str) -> Check<Vec3> {
    let t = v.get_ref().0;
    if t.iter().all(|x| x.is_finite() && x.abs() <= MAX_MAGNITUDE) {
        Ok(Vec3::from(t))
    } else {
        fail(
            v,
            format!("`{key}` must hold finite numbers of magnitude at most 1e9, got {t:?}"),
        )
    }
}

/// A [`vector`] of unit length after normalisation; it must not be zero.
fn direction(v: &Spanned<Triple>, key: &str) -> Check<Vec3> {
    let d = vector(v, key)?.normalize_or_zero();
    if d == Vec3::ZERO {
        fail(v, format!("`{key}` must not be the zero vector"))
    } else {
        Ok(d)
    }
}

/// A colour with no negative component (radiance, intensity).
fn radiance(v: &Spanned<Triple>, key: &str) -> Check<Rgb> {
    let c = vector(v, key)?;
    if c.min_element() >= 0.0 {
        Ok(Rgb(c))
    } else {
        fail(
            v,
            format!("`{key}` must not be negative, got {:?}", v.get_ref().0),
        )
    }
}

/// A colour with every component in `[0, 1]` (a reflectance).
fn reflectance(v: &Spanned<Triple>, key: &str) -> Check<Rgb> {
    let c = vector(v, key)?;
    if c.min_element() >= 0.0 && c.max_element() <= 1.0 {
        Ok(Rgb(c))
    } else {
        fail(
            v,
            format!(
                "`{key}` components must lie in [0, 1], got {:?}",
                v.get_ref().0
            ),
        )
    }
}

/// `"`a`, `b`"`, for messages.
fn list<'a>(names: impl IntoIterator<Item = &'a str>) -> String {
    names
        .into_iter()
        .map(|n| format!("`{n}`"))
        .collect::<Vec<_>>()
        .join(", ")
}

// ---------------------------------------------------------------------------------------
// Typed tables

/// The `type` of a material, shape or light: how messages call it, and its own keys.
trait Kind: Copy {
    /// Its name with an article, e.g. "a sphere".
    fn describe(self) -> &'static str;
    /// The keys only this type takes.
    fn keys(self) -> &'static [&'static str];
}

/// An optional type-specific key of a table, with its span if present.
type PresentKey = Option<(&'static str, Range<usize>)>;

/// `name` and the span of `value`, if it is present.
fn present<T>(name: &'static str, value: &Option<Spanned<T>>) -> PresentKey {
    value.as_ref().map(|v| (name, v.span()))
}

/// Rejects a present key that belongs to another type than `kind`.
fn only_own_keys(kind: impl Kind, present: &[PresentKey]) -> Check<()> {
    match present
        .iter()
        .flatten()
        .find(|(name, _)| !kind.keys().contains(name))
    {
        Some((name, span)) => Err(Located {
            span: span.clone(),
            message: format!(
                "`{name}` does not apply to {}, whose own keys are {}",
                kind.describe(),
                list(kind.keys().iter().copied())
            ),
        }),
        None => Ok(()),
    }
}

/// The key `name` that `kind` requires, or an error at the `type`.
fn required<'a, T, K: Kind>(
    value: &'a Option<Spanned<T>>,
    name: &str,
    kind: &Spanned<K>,
) -> Check<&'a Spanned<T>> {
    match value {
        Some(v) => Ok(v),
        None => fail(
            kind,
            format!("{} needs `{name}`", kind.get_ref().describe()),
        ),
    }
}

// ---------------------------------------------------------------------------------------
// Camera and render settings

/// `[camera]`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CameraDef {
    from: Spanned<Triple>,
    to: Spanned<Triple>,
    up: Option<Spanned<Triple>>,
    fov: Spanned<f32>,
    lens_radius: Option<Spanned<f32>>,
    focus_distance: Option<Spanned<f32>>,
}

/// Checks the camera.
fn camera(def: &CameraDef) -> Check<CameraDesc> {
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
struct RenderDef {
    width: Option<Spanned<u32>>,
    height: Option<Spanned<u32>>,
    spp: Option<Spanned<u32>>,
    max_depth: Option<Spanned<u32>>,
}

/// Checks the render settings, filling in defaults.
fn render_defaults(def: &RenderDef) -> Check<RenderDefaults> {
    let d = RenderDefaults::default();
    Ok(RenderDefaults {
        width: count(&def.width, "width", d.width, MAX_IMAGE_SIDE)?,
        height: count(&def.height, "height", d.height, MAX_IMAGE_SIDE)?,
        spp: count(&def.spp, "spp", d.spp, u32::MAX)?,
        max_depth: def.max_depth.as_ref().map(|v| *v.get_ref()),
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

// ---------------------------------------------------------------------------------------
// Materials

/// The `[materials.NAME]` tables, in file order.
#[derive(Default)]
struct MaterialDefs(Vec<(String, MaterialDef)>);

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
fn add_materials(b: &mut SceneBuilder, defs: &MaterialDefs) -> Check<MaterialIds> {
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
struct MaterialIds(Vec<(String, MaterialId)>);

impl MaterialIds {
    /// The material a shape names.
    fn get(&self, name: &Spanned<String>) -> Check<MaterialId> {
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

// ---------------------------------------------------------------------------------------
// Shapes

/// A shape's `type`.
#[derive(Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
enum ShapeKind {
    Sphere,
    Rectangle,
    Triangle,
    Box,
    Mesh,
}

impl Kind for ShapeKind {
    fn describe(self) -> &'static str {
        match self {
            ShapeKind::Sphere => "a sphere",
            ShapeKind::Rectangle => "a rectangle",
            ShapeKind::Triangle => "a triangle",
            ShapeKind::Box => "a box",
            ShapeKind::Mesh => "a mesh",
        }
    }

    fn keys(self) -> &'static [&'static str] {
        match self {
            ShapeKind::Sphere => &["center", "radius"],
            ShapeKind::Rectangle => &["corner", "edge1", "edge2"],
            ShapeKind::Triangle => &["p0", "p1", "p2"],
            ShapeKind::Box => &["min", "max"],
            ShapeKind::Mesh => &["file"],
        }
    }
}

/// One `[[shapes]]` table: the keys of every shape type.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ShapeDef {
    #[serde(rename = "type")]
    kind: Spanned<ShapeKind>,
    material: Spanned<String>,
    emission: Option<Spanned<Triple>>,
    #[serde(default)]
    two_sided_emission: bool,
    transform: Option<TransformDef>,
    center: Option<Spanned<Triple>>,
    radius: Option<Spanned<f32>>,
    corner: Option<Spanned<Triple>>,
    edge1: Option<Spanned<Triple>>,
    edge2: Option<Spanned<Triple>>,
    p0: Option<Spanned<Triple>>,
    p1: Option<Spanned<Triple>>,
    p2: Option<Spanned<Triple>>,
    min: Option<Spanned<Triple>>,
    max: Option<Spanned<Triple>>,
    file: Option<Spanned<String>>,
}

impl ShapeDef {
    /// The type-specific keys present.
    fn present_keys(&self) -> [PresentKey; 11] {
        [
            present("center", &self.center),
            present("radius", &self.radius),
            present("corner", &self.corner),
            present("edge1", &self.edge1),
            present("edge2", &self.edge2),
            present("p0", &self.p0),
            present("p1", &self.p1),
            present("p2", &self.p2),
            present("min", &self.min),
            present("max", &self.max),
            present("file", &self.file),
        ]
    }
}

/// `transform = { ... }`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TransformDef {
    translate: Option<Spanned<Triple>>,
    rotate_y: Option<Spanned<f32>>,
    rotate: Option<RotateDef>,
    scale: Option<Spanned<NumberOrTriple>>,
}

/// `rotate = { axis = [x, y, z], degrees = d }`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RotateDef {
    axis: Spanned<Triple>,
    degrees: Spanned<f32>,
}

/// A checked transform, with the text to blame if it cannot be applied to a shape: its
/// `scale` if given (the only part that can distort or flatten), else its first part.
struct Placement {
    affine: Affine3A,
    blame: Range<usize>,
}

/// Checks a transform; `None` if it has no parts.
fn placement(def: &TransformDef) -> Check<Option<Placement>> {
    let translate = match &def.translate {
        Some(v) => vector(v, "translate")?,
        None => Vec3::ZERO,
    };
    let scale = match &def.scale {
        Some(v) => scale(v)?,
        None => Vec3::ONE,
    };
    let affine =
        Affine3A::from_translation(translate) * rotation(def)? * Affine3A::from_scale(scale);
    let blame = [
        def.scale.as_ref().map(Spanned::span),
        def.translate.as_ref().map(Spanned::span),
        def.rotate_y.as_ref().map(Spanned::span),
        def.rotate.as_ref().map(|r| r.axis.span()),
    ]
    .into_iter()
    .flatten()
    .next();
    Ok(blame.map(|blame| Placement { affine, blame }))
}

/// The rotation part of a transform.
fn rotation(def: &TransformDef) -> Check<Affine3A> {
    match (&def.rotate_y, &def.rotate) {
        (Some(y), Some(_)) => fail(y, "give either `rotate_y` or `rotate`, not both"),
        (Some(y), None) => Ok(Affine3A::from_rotation_y(
            number(y, "rotate_y")?.to_radians(),
        )),
        (None, Some(r)) => Ok(Affine3A::from_axis_angle(
            direction(&r.axis, "axis")?,
            number(&r.degrees, "degrees")?.to_radians(),
        )),
        (None, None) => Ok(Affine3A::IDENTITY),
    }
}

/// Non-zero scale factors.
fn scale(v: &Spanned<NumberOrTriple>) -> Check<Vec3> {
    let s = v.get_ref().to_vec3();
    if s.is_finite() && s.abs().min_element() > 0.0 && s.abs().max_element() <= MAX_MAGNITUDE {
        Ok(s)
    } else {
        fail(
            v,
            format!(
                "`scale` factors must be non-zero and at most 1e9 in magnitude, got {:?}",
                s.to_array()
            ),
        )
    }
}

/// Checks one shape and adds it to the builder.
fn add_shape(
    b: &mut SceneBuilder,
    def: &ShapeDef,
    materials: &MaterialIds,
    base_dir: &Path,
) -> Check<()> {
    only_own_keys(*def.kind.get_ref(), &def.present_keys())?;
    let material = materials.get(&def.material)?;
    let emission = match &def.emission {
        Some(v) => Some(Emission {
            le: radiance(v, "emission")?,
            two_sided: def.two_sided_emission,
        }),
        None => None,
    };
    let placement = match &def.transform {
        Some(t) => placement(t)?,
        None => None,
    };
    let blame = placement
        .as_ref()
        .map_or_else(|| def.kind.span(), |p| p.blame.clone());
    if *def.kind.get_ref() == ShapeKind::Mesh {
        let mesh = mesh(def, base_dir, placement.as_ref())?;
        for (shape, _) in mesh.triangles() {
            within_limits(&shape, &blame)?;
        }
        b.mesh(&mesh, material, emission);
        return Ok(());
    }
    for shape in local_shapes(def)? {
        let shape = match &placement {
            Some(p) => {
                transform_shape(&shape, &p.affine).map_err(|e| transform_error(&e, &p.blame))?
            }
            None => shape,
        };
        within_limits(&shape, &blame)?;
        b.shape(shape, material, emission);
    }
    Ok(())
}

/// A [`TransformError`] at `blame`.
fn transform_error(e: &TransformError, blame: &Range<usize>) -> Located {
    Located {
        span: blame.clone(),
        message: e.to_string(),
    }
}

/// Rejects a placed shape that is not finite or reaches beyond [`MAX_MAGNITUDE`].
fn within_limits(shape: &Shape, blame: &Range<usize>) -> Check<()> {
    let finite = match *shape {
        Shape::Triangle { p0, e1, e2 } | Shape::Parallelogram { p0, e1, e2 } => {
            p0.is_finite() && e1.is_finite() && e2.is_finite()
        }
        Shape::Sphere { center, radius } => center.is_finite() && radius.is_finite(),
    };
    if finite && shape.bounds().max_abs() <= MAX_MAGNITUDE {
        Ok(())
    } else {
        Err(Located {
            span: blame.clone(),
            message: "the shape is not finite or reaches farther than 1e9 from the origin"
                .to_owned(),
        })
    }
}

/// The shapes of a non-mesh shape table, before its transform.
fn local_shapes(def: &ShapeDef) -> Check<Vec<Shape>> {
    let kind = &def.kind;
    Ok(match *kind.get_ref() {
        ShapeKind::Sphere => {
            let center = required(&def.center, "center", kind)?;
            let radius = required(&def.radius, "radius", kind)?;
            vec![Shape::Sphere {
                center: vector(center, "center")?,
                radius: positive(radius, "radius")?,
            }]
        }
        ShapeKind::Rectangle => {
            let corner = required(&def.corner, "corner", kind)?;
            let edge1 = required(&def.edge1, "edge1", kind)?;
            let edge2 = required(&def.edge2, "edge2", kind)?;
            let (p0, e1) = (vector(corner, "corner")?, vector(edge1, "edge1")?);
            let e2 = vector(edge2, "edge2")?;
            if e1.cross(e2) == Vec3::ZERO {
                return fail(
                    edge2,
                    "`edge1` and `edge2` span no area (one is zero or they are parallel)",
                );
            }
            vec![Shape::Parallelogram { p0, e1, e2 }]
        }
        ShapeKind::Triangle => {
            let p0 = required(&def.p0, "p0", kind)?;
            let p1 = required(&def.p1, "p1", kind)?;
            let p2 = required(&def.p2, "p2", kind)?;
            let a = vector(p0, "p0")?;
            let (e1, e2) = (vector(p1, "p1")? - a, vector(p2, "p2")? - a);
            if e1.cross(e2) == Vec3::ZERO {
                return fail(
                    p2,
                    "`p0`, `p1` and `p2` are collinear (the triangle has no area)",
                );
            }
            vec![Shape::Triangle { p0: a, e1, e2 }]
        }
        ShapeKind::Box => box_faces(def)?,
        ShapeKind::Mesh => Vec::new(),
    })
}

/// The faces of a box: the cube `[-1, 1]^3`, or the box between `min` and `max`.
fn box_faces(def: &ShapeDef) -> Check<Vec<Shape>> {
    let (min, max) = match (&def.min, &def.max) {
        (None, None) => return Ok(unit_cube_faces().to_vec()),
        (Some(min), Some(max)) => (min, max),
        (Some(v), None) | (None, Some(v)) => {
            return fail(v, "a box needs both `min` and `max`, or neither");
        }
    };
    let (lo, hi) = (vector(min, "min")?, vector(max, "max")?);
    if !lo.cmplt(hi).all() {
        return fail(max, "`max` must exceed `min` in every coordinate");
    }
    let t = Affine3A::from_translation(0.5 * (lo + hi)) * Affine3A::from_scale(0.5 * (hi - lo));
    unit_cube_faces()
        .iter()
        .map(|f| transform_shape(f, &t).map_err(|e| transform_error(&e, &max.span())))
        .collect()
}

/// Loads and places a mesh's OBJ file.
fn mesh(def: &ShapeDef, base_dir: &Path, placement: Option<&Placement>) -> Check<TriangleMesh> {
    let file = required(&def.file, "file", &def.kind)?;
    let mesh = TriangleMesh::load_obj(&base_dir.join(file.get_ref()))
        .or_else(|e| fail(file, e.to_string()))?;
    Ok(match placement {
        Some(p) => mesh.transformed(&p.affine),
        None => mesh,
    })
}

// ---------------------------------------------------------------------------------------
// Lights

/// A light's `type`.
#[derive(Clone, Copy, Deserialize)]
#[serde(rename_all = "lowercase")]
enum LightKind {
    Point,
    Constant,
    Sky,
}

impl Kind for LightKind {
    fn describe(self) -> &'static str {
        match self {
            LightKind::Point => "a point light",
            LightKind::Constant => "a constant environment",
            LightKind::Sky => "a sky",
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
        }
    }
}

/// One `[[lights]]` table: the keys of every light type.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct LightDef {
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
}

impl LightDef {
    /// The type-specific keys present.
    fn present_keys(&self) -> [PresentKey; 9] {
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
        ]
    }
}

/// Checks the lights and adds them to the builder.
fn add_lights(b: &mut SceneBuilder, defs: &[LightDef]) -> Check<()> {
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
            LightKind::Constant | LightKind::Sky if has_environment => {
                return fail(
                    kind,
                    "a second environment: a scene has at most one `constant` or `sky` light",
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::builtin;
    use crate::light::Light;
    use proptest::prelude::*;

    const CORNELL: &str = include_str!("../../../scenes/cornell.toml");
    const SPHERES: &str = include_str!("../../../scenes/spheres.toml");

    fn scenes_dir() -> &'static Path {
        Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenes"))
    }

    #[test]
    fn cornell_file_matches_builtin() {
        let file = parse_scene(CORNELL, "scenes/cornell.toml", scenes_dir()).unwrap();
        let builtin = builtin::cornell();
        assert_eq!(file.name, "cornell");
        assert_eq!(file.prims.len(), builtin.prims.len());
        assert_eq!(file.materials, builtin.materials);
        assert_eq!(file.features, builtin.features);
        assert_eq!(file.defaults, builtin.defaults);
        let (a, b) = (&file.camera, &builtin.camera);
        assert_eq!((a.from, a.to, a.up), (b.from, b.to, b.up));
        assert_eq!((a.fov_deg, a.lens_radius), (b.fov_deg, b.lens_radius));
        assert_eq!(a.focus_distance, 3.9);
        for (p, q) in file.prims.iter().zip(&builtin.prims) {
            assert_eq!(
                (p.shape, p.material, p.light),
                (q.shape, q.material, q.light)
            );
        }
        let radiance = |s: &Scene| match s.lights[..] {
            [Light::Area { le, two_sided, .. }] => (le, two_sided),
            _ => panic!("cornell has one area light"),
        };
        assert_eq!(radiance(&file), radiance(&builtin));
    }

    #[test]
    fn spheres_file_uses_every_feature() {
        let s = parse_scene(SPHERES, "spheres.toml", scenes_dir()).unwrap();
        assert_eq!(s.name, "spheres");
        // Floor, 3 spheres, 4 mesh triangles, 6 box faces, 1 lamp triangle.
        assert_eq!(s.prims.len(), 1 + 3 + 4 + 6 + 1);
        assert!(s.features.environment && s.features.delta_bsdfs && s.features.transmission);
        assert_eq!((s.features.area_lights, s.features.point_lights), (1, 1));
        assert!(matches!(s.environment(), Some(Environment::Sky(_))));
        assert!(s.materials.iter().any(|m| matches!(
            m,
            Material::Diffuse {
                albedo: Texture::Checker { .. },
                ..
            }
        )));
        let focus = Vec3::new(0.0, 0.8, 6.0).length();
        assert!((s.camera.focus_distance - focus).abs() < 1e-6);
        let gold = Vec3::new(1.6, 0.5, -0.8);
        assert!(s.prims.iter().any(|p| p.shape
            == Shape::Sphere {
                center: gold,
                radius: 0.5
            }));
    }

    #[test]
    fn tetrahedron_faces_point_outwards() {
        let mesh = TriangleMesh::load_obj(&scenes_dir().join("meshes/tetrahedron.obj")).unwrap();
        assert_eq!(mesh.indices.len(), 4);
        for (shape, _) in mesh.triangles() {
            let Shape::Triangle { p0, e1, e2 } = shape else {
                panic!("meshes are triangles")
            };
            let centroid = p0 + (e1 + e2) / 3.0;
            assert!(e1.cross(e2).dot(centroid) > 0.0);
        }
    }

    #[test]
    fn mesh_vertices_must_be_finite() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(
            dir.path().join("nan.obj"),
            "v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
        )
        .unwrap();
        let source = r#"
            [camera]
            from = [0, 0, 5]
            to = [0, 0, 0]
            fov = 40
            [materials.m]
            type = "diffuse"
            albedo = [0.5, 0.5, 0.5]
            [[shapes]]
            type = "mesh"
            file = "nan.obj"
            material = "m"
        "#;
        let e = parse_scene(source, "nan.toml", dir.path()).err().unwrap();
        assert_eq!(
            e.to_string(),
            "nan.toml:10:20: the shape is not finite or reaches farther than 1e9 from the origin"
        );
    }

    #[test]
    fn transform_is_translate_rotate_scale() {
        let source = r#"
            [camera]
            from = [0, 0, 5]
            to = [0, 0, 0]
            fov = 40
            [materials.m]
            type = "diffuse"
            albedo = [0.5, 0.5, 0.5]
            [[shapes]]
            type = "triangle"
            p0 = [1, 0, 0]
            p1 = [0, 1, 0]
            p2 = [0, 0, 1]
            material = "m"
            transform = { translate = [10, 0, 0], rotate_y = 90, scale = 2 }
        "#;
        let s = parse_scene(source, "t.toml", Path::new("")).unwrap();
        let Shape::Triangle { p0, .. } = s.prims[0].shape else {
            panic!("a triangle")
        };
        // Scaled to (2, 0, 0), turned to (0, 0, -2), moved to (10, 0, -2).
        assert!((p0 - Vec3::new(10.0, 0.0, -2.0)).length() < 1e-5, "{p0}");
    }

    #[test]
    fn tables_may_use_dotted_keys_and_sub_tables() {
        let source = r#"
            camera = { from = [0, 0, 5], to = [0, 0, 0], fov = 40 }
            materials.white = { type = "diffuse", albedo = [0.5, 0.5, 0.5] }
            [materials.floor]
            type = "diffuse"
            [materials.floor.albedo]
            checker = [[0.1, 0.1, 0.1], [0.9, 0.9, 0.9]]
            scale = 2
            [[shapes]]
            type = "box"
            material = "floor"
            transform.scale = 2
            transform.rotate.axis = [0, 0, 1]
            transform.rotate.degrees = 45
        "#;
        let s = parse_scene(source, "dotted.toml", Path::new("")).unwrap();
        assert_eq!(s.prims.len(), 6);
        assert!(matches!(
            s.materials[1],
            Material::Diffuse {
                albedo: Texture::Checker { scale: 2.0, .. },
                ..
            }
        ));
        let bad = source.replace("scale = 2\n", "scale = -2\n");
        let e = parse_scene(&bad, "dotted.toml", Path::new(""))
            .err()
            .unwrap();
        assert_eq!(
            e.to_string(),
            "dotted.toml:8:21: `scale` must be positive, got -2"
        );
    }

    #[test]
    fn line_column_counts_characters() {
        let s = "a = 1\r\nbé = [\n  ×x";
        assert_eq!(line_column(s, 0), (1, 1));
        assert_eq!(line_column(s, 7), (2, 1));
        assert_eq!(line_column(s, s.find('×').unwrap() + 2), (3, 4));
        assert_eq!(line_column(s, s.len() + 10), (3, 5));
        // Inside a multi-byte character: the character's own position.
        assert_eq!(line_column(s, s.find('×').unwrap() + 1), (3, 3));
    }

    /// A TOML spelling of any `f64`, including the non-finite ones.
    fn toml_number(x: f64) -> String {
        if x.is_nan() {
            "nan".to_owned()
        } else if x.is_infinite() {
            if x > 0.0 { "inf" } else { "-inf" }.to_owned()
        } else {
            format!("{x:?}")
        }
    }

    proptest! {
        #[test]
        fn mangled_files_never_panic(start in 0usize..2000, len in 0usize..40, junk in "[\\[\\]{}=,.\"a-z0-9 \n-]{0,12}") {
            let start = start.min(CORNELL.len());
            let end = (start + len).min(CORNELL.len());
            if CORNELL.is_char_boundary(start) && CORNELL.is_char_boundary(end) {
                let mangled = format!("{}{junk}{}", &CORNELL[..start], &CORNELL[end..]);
                let _ = parse_scene(&mangled, "m.toml", scenes_dir());
            }
        }

        #[test]
        fn any_numbers_never_panic(v in proptest::collection::vec(
            prop_oneof![any::<f64>(), -3.0f64..3.0, Just(0.0), Just(1e38), Just(f64::INFINITY)],
            13,
        )) {
            let n: Vec<String> = v.iter().map(|&x| toml_number(x)).collect();
            let source = format!(
                "[camera]\nfrom = [{}, 0, 4]\nto = [0, {}, 0]\nfov = {}\n\
                 [materials.m]\ntype = \"conductor\"\nalpha = {}\n\
                 [[shapes]]\ntype = \"sphere\"\ncenter = [0, 0, {}]\nradius = {}\nmaterial = \"m\"\n\
                 emission = [{}, 1, 1]\ntransform = {{ translate = [{}, 0, 0], scale = {} }}\n\
                 [[shapes]]\ntype = \"box\"\nmaterial = \"m\"\ntransform = {{ scale = [{}, {}, {}] }}\n\
                 [[lights]]\ntype = \"point\"\nposition = [0, 1, 0]\nintensity = [{}, 1, 1]\n",
                n[0], n[1], n[2], n[3], n[4], n[5], n[6], n[7], n[8], n[9], n[10], n[11], n[12],
            );
            let _ = parse_scene(&source, "n.toml", scenes_dir());
        }
    }
}
