//! Mitsuba 3 XML scenes: a practical subset, loaded into a [`Scene`].
//!
//! [`load_mitsuba_file`] reads a file, [`parse_mitsuba`] parses text; both take the values of
//! the scene's `$name` parameters (`pt render --param name=value`). The scene is named after
//! the file stem. Every problem is a [`MitsubaError`] naming the file, the 1-based line and
//! column and what is wrong; an element outside the subset is an error that names it and
//! what is supported, and a property that does not change the image pt renders is a
//! [`Warning`] that names what was ignored. Nothing is skipped silently, and no input makes
//! the loader panic.
//!
//! ```text
//! scenes/broken.xml:12:9: unsupported BSDF `plastic`; supported are `diffuse`, `conductor`, `roughconductor`, `dielectric`, `twosided`
//! ```
//!
//! # The subset
//!
//! | element | supported | notes |
//! |---|---|---|
//! | `<scene version="...">` | `version` required | versions below 2 have their camelCase property names renamed (`maxDepth` to `max_depth`), as Mitsuba 3 does |
//! | `<default name value>`, `$name` | in every attribute, `\$` for a literal `$` | command-line values first, then defaults in document order; an undefined parameter is an error, an unused `--param` a warning |
//! | `<include filename>` | the included `<scene>`'s children spliced in | paths relative to the including file; at most 16 deep |
//! | `<alias id as>`, `<ref id [name]>` | references to any object with an `id` | |
//! | properties | `<float>`, `<integer>`, `<boolean>`, `<string>`, `<point>`, `<vector>`, `<rgb>`, `<spectrum value="x">` (uniform only), `<transform>` | spectra by wavelength or from files, and textures, are errors |
//! | `<transform>` | `translate`, `rotate` (`value` or `x`/`y`/`z` axis, `angle` in degrees), `scale`, `matrix` (9 or 16 values, row-major), `lookat` (`origin`, `target`, `up`) | each left-multiplied onto the ones before (the first written is applied first), in double precision |
//! | `<sensor>` | `perspective`, `thinlens` (`aperture_radius`, `focus_distance`): `fov`, `fov_axis` (`x`, `y`, `diagonal`, `smaller`, `larger`), `to_world` (a rotation and translation) | `near_clip`, `far_clip` ignored with a warning; the field of view is turned into a horizontal one for the film's aspect ratio |
//! | `<film>` | `hdrfilm` (`ldrfilm` read as one): `width`, `height` (768 x 576 by default), one `<rfilter>` | the suggested image size; format properties ignored with a warning; crops are errors |
//! | `<rfilter>` | `box`, `tent` (`radius`), `gaussian` (`stddev`; Mitsuba's default) | [`Filter`], applied by filter importance sampling |
//! | `<sampler>` | `independent` (others with a warning): `sample_count` (4 by default) | the suggested samples per pixel |
//! | `<integrator>` | `path` (`max_depth`, `rr_depth`), `direct` | suggested depths in bounces: Mitsuba's `max_depth` counts one more (1 is emission only), -1 (its default) is `unlimited`; `rr_depth` becomes `rr-min-depth = rr_depth - 1`; `direct` suggests depth 1 |
//! | `<shape>` | `obj`, `ply` (`filename`, `face_normals`), `rectangle`, `cube`, `sphere` (`center`, `radius`), `disk` (a fan of 256 triangles) | `to_world`, `flip_normals` (not on spheres), one `<bsdf>` or `<ref>` (diffuse 0.5 if none), one `area` emitter; meshes without normals get Mitsuba's angle-weighted vertex normals |
//! | `<bsdf>` | `diffuse` (`reflectance`), `conductor` and `roughconductor` (`material` `none`, `Au`, `Ag`, `Cu`, `Al`, or `eta` and `k`; `distribution` must be `ggx`, `alpha` in `[0.001, 1]`), `dielectric` (`int_ior`, `ext_ior`, by value or name), `twosided` (around a diffuse BSDF; around a conductor with a warning) | a smooth conductor of material `none` is a mirror (tinted by `specular_reflectance`), of another material a GGX conductor of roughness 0.001 |
//! | `<emitter>` | `area` (in a shape: `radiance`), `point` (`position` or `to_world`, `intensity`), `spot` (`to_world`, `intensity`, `cutoff_angle`, `beam_width`), `constant` (`radiance`), `envmap` (`filename` of an EXR, HDR, PFM or PNG image, `scale`, `to_world` a rotation) | at most one environment |
//!
//! Not supported, each an error naming it: other sensors, films, filters, samplers,
//! integrators, shapes, BSDFs (`thindielectric`, `plastic`, `roughdielectric`, `principled`,
//! ...) and emitters (`directional`, `sunsky`, ...), textures, media, anisotropic roughness,
//! Beckmann microfacets.
//!
//! # Implementation
//!
//! The parts, one file each: `error` (errors, warnings, places), `tree` (XML through
//! `roxmltree` into an owned tree: parameters, includes, the version upgrade), `props` (typed
//! properties of an object, queried by name, the unread ones reported), `transform`,
//! `sensor` (with film, filter, sampler and integrator), `bsdf`, `tables` (named conductors
//! and indices of refraction), `shapes`, `emitters` and `build` (the scene).

mod bsdf;
mod build;
mod emitters;
mod error;
mod props;
mod sensor;
mod shapes;
mod tables;
#[cfg(test)]
mod tests;
mod transform;
mod tree;

pub use error::{MitsubaError, Warning};

use crate::scene::Scene;
use std::path::Path;

// Named only in the module docs above.
#[cfg(doc)]
use crate::filter::Filter;

/// A loaded Mitsuba scene and what the loader ignored.
#[derive(Debug)]
pub struct MitsubaScene {
    /// The scene.
    pub scene: Scene,
    /// Properties ignored because they do not change the image (each with its place).
    pub warnings: Vec<Warning>,
}

/// Reads and parses the Mitsuba scene at `path` with the parameter values `params`
/// (name, value); relative file names resolve against the directory of the file that
/// writes them.
pub fn load_mitsuba_file(
    path: &Path,
    params: &[(String, String)],
) -> Result<MitsubaScene, MitsubaError> {
    let file = path.display().to_string();
    let source = std::fs::read_to_string(path).map_err(|source| MitsubaError::Io {
        file: file.clone(),
        source,
    })?;
    parse_mitsuba(
        &source,
        &file,
        path.parent().unwrap_or(Path::new("")),
        params,
    )
}

/// Parses the Mitsuba scene in `source` with the parameter values `params`. `file_name`
/// names it in errors and gives the scene its name (the file stem); relative file names
/// resolve against `base_dir`.
pub fn parse_mitsuba(
    source: &str,
    file_name: &str,
    base_dir: &Path,
    params: &[(String, String)],
) -> Result<MitsubaScene, MitsubaError> {
    let mut warnings = Vec::new();
    let mut reader = tree::Reader::new(params, &mut warnings);
    let root = reader.read(source, file_name, base_dir, 0)?;
    let unused: Vec<String> = reader
        .unused_given()
        .into_iter()
        .map(String::from)
        .collect();
    for name in unused {
        warnings.push(
            root.at
                .warning(format!("--param {name} is not used by the scene")),
        );
    }
    let name = Path::new(file_name).file_stem().map_or_else(
        || file_name.to_owned(),
        |s| s.to_string_lossy().into_owned(),
    );
    let (scene, warnings) = build::build(&root, &name, warnings)?;
    Ok(MitsubaScene { scene, warnings })
}
