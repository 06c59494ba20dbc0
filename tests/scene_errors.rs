//! Scene-file errors: each kind of mistake is reported at the right line and column with a
//! message that says what is wrong; and every shipped scene file (TOML and Mitsuba XML)
//! loads.

use pt_core::mitsuba::load_mitsuba_file;
use pt_core::scene_file::{SceneFileError, load_scene_file, parse_scene};
use std::path::{Path, PathBuf};

/// The repository's `scenes/` directory.
fn scenes_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes")
}

/// A valid camera and one material; tests append the part they get wrong.
const PRELUDE: &str = r#"[camera]
from = [0, 1, 5]
to = [0, 0, 0]
fov = 40

[materials.white]
type = "diffuse"
albedo = [0.8, 0.8, 0.8]
"#;

/// Lines in [`PRELUDE`].
const PRELUDE_LINES: usize = 8;

/// The error `source` produces, as (line, column, message).
fn error(source: &str) -> (usize, usize, String) {
    match parse_scene(source, "test.toml", &scenes_dir()) {
        Err(SceneFileError::Invalid {
            file,
            line,
            column,
            message,
        }) => {
            assert_eq!(file, "test.toml");
            (line, column, message)
        }
        Err(e) => panic!("expected an invalid-scene error, got {e}"),
        Ok(_) => panic!("expected an error, but the scene loaded"),
    }
}

/// Asserts that [`PRELUDE`] followed by `rest` fails at `line` (counted within `rest`, from
/// 1) and `column`, with a message containing `needle`.
#[track_caller]
fn assert_error_after_prelude(rest: &str, line: usize, column: usize, needle: &str) {
    assert_error(
        &format!("{PRELUDE}{rest}"),
        PRELUDE_LINES + line,
        column,
        needle,
    );
}

/// Asserts that `source` fails at `line`, `column` with a message containing `needle`.
#[track_caller]
fn assert_error(source: &str, line: usize, column: usize, needle: &str) {
    let (l, c, message) = error(source);
    assert!(
        message.contains(needle),
        "message {message:?} does not contain {needle:?}"
    );
    assert_eq!((l, c), (line, column), "position of {message:?}");
}

#[test]
fn prelude_is_valid() {
    assert_eq!(PRELUDE.lines().count(), PRELUDE_LINES);
    let scene = parse_scene(PRELUDE, "dir/prelude.toml", &scenes_dir()).unwrap();
    assert_eq!(scene.name, "prelude");
    assert!(scene.prims.is_empty());
}

#[test]
fn toml_syntax_error() {
    assert_error_after_prelude(
        "[[shapes]]\ntype = \"sphere\"\nradius = 0.5 0.5\n",
        3,
        14,
        "expected newline",
    );
}

#[test]
fn unknown_field() {
    assert_error_after_prelude(
        "[[shapes]]\ntype = \"sphere\"\nradus = 1\n",
        3,
        1,
        "unknown field `radus`",
    );
}

#[test]
fn key_of_another_shape_type() {
    assert_error_after_prelude(
        "[[shapes]]\ntype = \"rectangle\"\nradius = 1\nmaterial = \"white\"\n",
        3,
        10,
        "`radius` does not apply to a rectangle, whose own keys are `corner`, `edge1`, `edge2`",
    );
}

#[test]
fn wrong_value_type() {
    assert_error_after_prelude(
        "[[shapes]]\ntype = \"sphere\"\ncenter = [0, 0, 0]\nradius = \"big\"\n",
        4,
        10,
        "invalid type: string \"big\", expected f32",
    );
}

#[test]
fn wrong_array_length() {
    assert_error_after_prelude(
        "[[shapes]]\ntype = \"sphere\"\ncenter = [0, 0, 0, 1]\nradius = 1\n",
        3,
        10,
        "invalid length 4, expected an array of 3 numbers",
    );
}

#[test]
fn missing_required_field() {
    assert_error(
        "[camera]\nfrom = [0, 0, 5]\nto = [0, 0, 0]\n",
        1,
        1,
        "missing field `fov`",
    );
}

#[test]
fn missing_type_specific_field() {
    assert_error_after_prelude(
        "[[shapes]]\ntype = \"sphere\"\ncenter = [0, 0, 0]\nmaterial = \"white\"\n",
        2,
        8,
        "a sphere needs `radius`",
    );
}

#[test]
fn unknown_material_reference() {
    assert_error_after_prelude(
        "[[shapes]]\ntype = \"sphere\"\ncenter = [0, 0, 0]\nradius = 1\nmaterial = \"whit\"\n",
        5,
        12,
        "unknown material `whit`; defined materials are `white`",
    );
}

#[test]
fn negative_radius() {
    assert_error_after_prelude(
        "[[shapes]]\ntype = \"sphere\"\ncenter = [0, 0, 0]\nradius = -0.5\nmaterial = \"white\"\n",
        4,
        10,
        "`radius` must be positive, got -0.5",
    );
}

#[test]
fn albedo_out_of_range() {
    assert_error(
        "[camera]\nfrom = [0, 0, 5]\nto = [0, 0, 0]\nfov = 40\n\
         [materials.hot]\ntype = \"diffuse\"\nalbedo = [0.5, 1.5, 0.5]\n",
        7,
        16,
        "`albedo` components must lie in [0, 1], got 1.5",
    );
}

#[test]
fn roughness_out_of_range() {
    assert_error_after_prelude(
        "[materials.metal]\ntype = \"conductor\"\nalpha = 0\n",
        3,
        9,
        "`alpha` (GGX roughness) must lie in [0.001, 1], got 0",
    );
}

#[test]
fn negative_emission() {
    assert_error_after_prelude(
        "[[shapes]]\ntype = \"sphere\"\ncenter = [0, 0, 0]\nradius = 1\nmaterial = \"white\"\n\
         emission = [1, -1, 1]\n",
        6,
        12,
        "`emission` must not be negative",
    );
}

#[test]
fn non_finite_number() {
    assert_error_after_prelude(
        "[[lights]]\ntype = \"point\"\nposition = [0, nan, 0]\nintensity = [1, 1, 1]\n",
        3,
        12,
        "`position` must hold finite numbers",
    );
}

#[test]
fn zero_size_image() {
    assert_error_after_prelude("[render]\nwidth = 0\n", 2, 9, "`width` must be at least 1");
}

#[test]
fn unknown_shape_type() {
    assert_error_after_prelude(
        "[[shapes]]\ntype = \"cone\"\nmaterial = \"white\"\n",
        2,
        8,
        "unknown variant `cone`, expected one of `sphere`, `rectangle`, `triangle`, `box`, `mesh`",
    );
}

#[test]
fn missing_obj_file() {
    assert_error_after_prelude(
        "[[shapes]]\ntype = \"mesh\"\nfile = \"meshes/missing.obj\"\nmaterial = \"white\"\n",
        3,
        8,
        "cannot load OBJ file",
    );
}

#[test]
fn mesh_paths_are_relative_to_the_base_dir() {
    let source = format!(
        "{PRELUDE}[[shapes]]\ntype = \"mesh\"\nfile = \"meshes/tetrahedron.obj\"\nmaterial = \"white\"\n"
    );
    let scene = parse_scene(&source, "mesh.toml", &scenes_dir()).unwrap();
    assert_eq!(scene.prims.len(), 4);
}

#[test]
fn second_environment() {
    assert_error_after_prelude(
        "[[lights]]\ntype = \"sky\"\n\n[[lights]]\ntype = \"constant\"\nradiance = [1, 1, 1]\n",
        5,
        8,
        "a second environment",
    );
}

#[test]
fn non_uniform_sphere_scale() {
    assert_error_after_prelude(
        "[[shapes]]\ntype = \"sphere\"\ncenter = [0, 0, 0]\nradius = 1\nmaterial = \"white\"\n\
         transform = { translate = [1, 0, 0], scale = [1, 2, 1] }\n",
        6,
        46,
        "a sphere can only be transformed by rotation, translation and uniform scale",
    );
}

#[test]
fn unreadable_scene_file() {
    let path = scenes_dir().join("no-such-scene.toml");
    match load_scene_file(&path) {
        Err(e @ SceneFileError::Io { .. }) => {
            let shown = e.to_string();
            assert!(
                shown.contains("no-such-scene.toml: cannot read scene file"),
                "{shown}"
            );
        }
        Err(e) => panic!("expected an I/O error, got {e}"),
        Ok(_) => panic!("a missing file loaded"),
    }
}

#[test]
fn display_is_file_line_column_message() {
    let e = parse_scene(
        &format!("{PRELUDE}[render]\nspp = 0\n"),
        "scenes/x.toml",
        &scenes_dir(),
    )
    .err()
    .unwrap();
    assert_eq!(
        e.to_string(),
        "scenes/x.toml:10:7: `spp` must be at least 1"
    );
}

#[test]
fn every_scene_file_loads() {
    let mut loaded = 0;
    for entry in std::fs::read_dir(scenes_dir()).unwrap() {
        let path = entry.unwrap().path();
        let scene = if path.extension().is_some_and(|e| e == "toml") {
            load_scene_file(&path).unwrap_or_else(|e| panic!("{e}"))
        } else if path.extension().is_some_and(|e| e == "xml") {
            load_mitsuba_file(&path, &[])
                .unwrap_or_else(|e| panic!("{e}"))
                .scene
        } else {
            continue;
        };
        assert!(!scene.prims.is_empty(), "{} is empty", path.display());
        assert!(
            scene.features.has_emitters(),
            "{} has no light",
            path.display()
        );
        loaded += 1;
    }
    assert!(loaded >= 3, "found only {loaded} scene files");
}

/// A value cut off at the end of the file: the TOML parser gives no reason, so the loader
/// says what it can, at the place.
#[test]
fn value_missing_at_end_of_file() {
    assert_error_after_prelude("[[shapes]]\ntype = ", 2, 8, "malformed TOML");
}
