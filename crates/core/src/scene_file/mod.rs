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
//! | `"mesh"` | `file`: a Wavefront OBJ or PLY (`.ply`) file, relative to the scene file's directory; its texture coordinates (OBJ `vt`, PLY `u` and `v`), if every vertex has them, are the `u`, `v` of checker albedos, else each triangle's barycentrics |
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
//! | `"envmap"` | an [`EnvironmentMap`]: `file` (a latitude-longitude `.exr`, `.hdr`, `.pfm` or `.png` image, relative to the scene file's directory, in Mitsuba's `envmap` orientation), optional `scale` (radiance factor, non-negative, default 1) and `rotate = { axis = [x, y, z], degrees = d }` |
//!
//! A scene has at most one environment (`constant`, `sky` or `envmap`).
//!
//! # Example
//!
//! `scenes/spheres.toml` from the repository:
//!
#![doc = concat!("```toml\n", include_str!("../../../../scenes/spheres.toml"), "```")]
//!
//! # Implementation
//!
//! The file is deserialized with `serde` and `toml`; values that need checking are wrapped in
//! [`Spanned`] so an error can point at them. Tables with a `type` are each read into one
//! struct holding every key any type accepts, then checked against their type: serde's
//! internally tagged enums would buffer the table and lose the source positions. Table-valued
//! keys are never wrapped in [`Spanned`], because tables written with dotted keys have no
//! position.
//!
//! The parts, one file each: `error` (the error type, locations, line and column), `values`
//! (numbers, vectors and colours, and the keys of typed tables), `camera` (with the render
//! settings), `materials`, `shapes` (with transforms, boxes and meshes) and `lights`.

mod camera;
mod error;
mod lights;
mod materials;
mod shapes;
#[cfg(test)]
mod tests;
mod values;

pub use error::SceneFileError;

use crate::scene::{Scene, SceneBuilder};
use camera::{CameraDef, RenderDef, camera, render_defaults};
use error::{Check, Located, line_column, toml_error};
use lights::{LightDef, add_lights};
use materials::{MaterialDefs, add_materials};
use serde::Deserialize;
use shapes::{ShapeDef, add_shape};
use std::path::Path;

// Named only in the module docs above.
#[cfg(doc)]
use crate::{
    envmap::EnvironmentMap,
    material::Material,
    scene::RenderDefaults,
    sky::{Sky, SkyParams},
};
#[cfg(doc)]
use toml::Spanned;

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
    add_lights(&mut b, &def.lights, base_dir)?;
    Ok(b.build())
}
