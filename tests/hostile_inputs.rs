//! Hostile input files (issue 13, item 5): mutated scene files (TOML and Mitsuba XML) and
//! meshes (OBJ, ASCII and binary PLY) give a scene or an error, never a panic; and the
//! inputs that claim too much (a PLY header announcing 10^8 faces) or say nothing (an empty
//! scene file) are errors that say what is wrong.
//!
//! The mutations start from the shipped scene files and from small valid meshes and apply
//! one to four edits: a token (a run of letters, digits, `.`, `+`, `-`, `_`) replaced by a
//! hostile value (NaN, infinities, negative, zero, huge, subnormal and overflowing numbers,
//! wrong types, stray syntax), a line deleted, duplicated or swapped with another, a byte
//! inserted, or the text truncated; binary PLY payloads get bytes overwritten. A scene that
//! still loads is rendered (4 x 4 pixels, 1 sample, the default stage) to check that
//! whatever the loader accepted renders without a panic. Proptest draws the cases from the
//! workspace's fixed seed (`.cargo/config.toml`): 192 TOML, 192 XML, 128 OBJ, 128 ASCII PLY
//! and 96 binary PLY inputs, 736 in all.

use proptest::prelude::*;
use proptest::sample::Index;
use pt_core::mesh::TriangleMesh;
use pt_core::mitsuba::parse_mitsuba;
use pt_core::render::RenderSettings;
use pt_core::scene::Scene;
use pt_core::scene_file::{SceneFileError, parse_scene};
use std::path::{Path, PathBuf};

/// The repository's `scenes/` directory (mesh files of the scene files are found there).
fn scenes_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes")
}

/// Values a token is replaced by: numbers no scene should accept or that stress the
/// renderer, values of the wrong type, and stray syntax of TOML, XML, OBJ and PLY.
const HOSTILE: &[&str] = &[
    "nan",
    "NaN",
    "inf",
    "-inf",
    "-1",
    "0",
    "-0",
    "1e39",
    "1e-45",
    "1e300",
    "3.4e38",
    "4294967296",
    "100000000",
    "99999999999999999999",
    "-9",
    "255",
    "\"\"",
    "\"x\"",
    "[]",
    "[1, 2]",
    "[nan, 0, 0]",
    "{}",
    "true",
    "\n",
    "[",
    "]",
    "=",
    "\"",
    "#",
    "<",
    "/>",
    "&",
    "$x",
    "/",
    "//",
    "[[shapes]]",
    "file = \"missing.obj\"",
    "end_header",
    "list uchar int",
    "double",
    "f",
    "v",
];

/// One edit of a text.
#[derive(Clone, Debug)]
enum Edit {
    /// Replace a token by a [`HOSTILE`] value.
    Token(Index, Index),
    /// Delete a line.
    DeleteLine(Index),
    /// Duplicate a line.
    DuplicateLine(Index),
    /// Swap two lines.
    SwapLines(Index, Index),
    /// Insert a [`HOSTILE`] value at a byte position (moved to a character boundary).
    Insert(Index, Index),
    /// Cut the text at a byte position.
    Truncate(Index),
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        4 => (any::<Index>(), any::<Index>()).prop_map(|(a, b)| Edit::Token(a, b)),
        1 => any::<Index>().prop_map(Edit::DeleteLine),
        1 => any::<Index>().prop_map(Edit::DuplicateLine),
        1 => (any::<Index>(), any::<Index>()).prop_map(|(a, b)| Edit::SwapLines(a, b)),
        1 => (any::<Index>(), any::<Index>()).prop_map(|(a, b)| Edit::Insert(a, b)),
        1 => any::<Index>().prop_map(Edit::Truncate),
    ]
}

/// The byte ranges of the tokens of `text`.
fn tokens(text: &str) -> Vec<(usize, usize)> {
    let is_token = |c: char| c.is_ascii_alphanumeric() || "._+-".contains(c);
    let mut out = Vec::new();
    let mut start = None;
    for (i, c) in text.char_indices().chain([(text.len(), ' ')]) {
        match (start, is_token(c)) {
            (None, true) => start = Some(i),
            (Some(s), false) => {
                out.push((s, i));
                start = None;
            }
            _ => {}
        }
    }
    out
}

/// The largest character boundary of `text` at or below `i`.
fn boundary(text: &str, mut i: usize) -> usize {
    while !text.is_char_boundary(i) {
        i -= 1;
    }
    i
}

/// `text` with `edits` applied in order.
fn mutate(text: &str, edits: &[Edit]) -> String {
    let mut text = text.to_string();
    for e in edits {
        let lines: Vec<&str> = text.lines().collect();
        let joined = |lines: Vec<&str>| lines.join("\n");
        text = match e {
            Edit::Token(which, value) => {
                let t = tokens(&text);
                if t.is_empty() {
                    continue;
                }
                let (a, b) = t[which.index(t.len())];
                format!("{}{}{}", &text[..a], value.get(HOSTILE), &text[b..])
            }
            Edit::DeleteLine(i) if !lines.is_empty() => {
                let mut l = lines.clone();
                l.remove(i.index(l.len()));
                joined(l)
            }
            Edit::DuplicateLine(i) if !lines.is_empty() => {
                let mut l = lines.clone();
                let k = i.index(l.len());
                l.insert(k, lines[k]);
                joined(l)
            }
            Edit::SwapLines(i, j) if !lines.is_empty() => {
                let mut l = lines.clone();
                let (a, b) = (i.index(l.len()), j.index(l.len()));
                l.swap(a, b);
                joined(l)
            }
            Edit::Insert(at, value) => {
                let k = boundary(&text, at.index(text.len() + 1));
                format!("{}{}{}", &text[..k], value.get(HOSTILE), &text[k..])
            }
            Edit::Truncate(at) => {
                let k = boundary(&text, at.index(text.len() + 1));
                text[..k].to_string()
            }
            _ => continue,
        };
    }
    text
}

/// Renders a loaded scene at 4 x 4 pixels, 1 sample, with the default stage, unless the
/// stage refuses it (which it must say why).
fn renders(scene: &Scene) {
    let stage = pt_cli::stages::default_stage();
    match stage.technique(&[], scene) {
        Ok((mut t, _)) => {
            let r = t.render(scene, &RenderSettings::new(4, 4, 1), &|_| {});
            assert_eq!(r.stats.samples, 16);
        }
        Err(e) => assert!(!e.to_string().is_empty()),
    }
}

/// A shipped scene file's text.
fn shipped(name: &str) -> String {
    std::fs::read_to_string(scenes_dir().join(name)).expect("the shipped scene file reads")
}

/// A valid OBJ: a tetrahedron and a quad with normals and texture coordinates.
const OBJ: &str = "v 1 1 1\nv 1 -1 -1\nv -1 1 -1\nv -1 -1 1\nvn 0 0 1\nvt 0 0\nvt 1 0\n\
    vt 1 1\nf 1 2 3\nf 1 4 2\nf 1 3 4\nf 2 4 3\nv 0 0 2\nv 1 0 2\nv 1 1 2\nv 0 1 2\n\
    f 5/1/1 6/2/1 7/3/1 8/1/1\n";

/// A valid ASCII PLY: a unit square as one quad with normals.
const PLY_ASCII: &str = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\n\
    property float y\nproperty float z\nproperty float nx\nproperty float ny\n\
    property float nz\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n\
    0 0 0 0 0 1\n1 0 0 0 0 1\n1 1 0 0 0 1\n0 1 0 0 0 1\n4 0 1 2 3\n";

/// The header of a binary PLY of four vertices and two triangles.
const PLY_BINARY_HEADER: &str = "ply\nformat binary_little_endian 1.0\nelement vertex 4\n\
    property float x\nproperty float y\nproperty float z\nelement face 2\n\
    property list uchar int vertex_indices\nend_header\n";

/// [`PLY_BINARY_HEADER`] and its payload.
fn ply_binary() -> Vec<u8> {
    let mut bytes = PLY_BINARY_HEADER.as_bytes().to_vec();
    for v in [[0f32, 0., 0.], [1., 0., 0.], [1., 1., 0.], [0., 1., 0.]] {
        v.iter().for_each(|x| bytes.extend(x.to_le_bytes()));
    }
    for f in [[0i32, 1, 2], [0, 2, 3]] {
        bytes.push(3);
        f.iter().for_each(|k| bytes.extend(k.to_le_bytes()));
    }
    bytes
}

/// Loads mesh bytes written to a file with extension `ext`; a mesh that loads is valid
/// ([`TriangleMesh::check`]) and builds a scene.
fn load_mesh(bytes: &[u8], ext: &str) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join(format!("fuzz.{ext}"));
    std::fs::write(&path, bytes).unwrap();
    match TriangleMesh::load(&path) {
        Ok(mesh) => {
            mesh.check().expect("a loaded mesh is valid");
            let mut b =
                pt_core::scene::SceneBuilder::new("fuzz", pt_core::builtin::cornell().camera);
            let m = b.material(pt_core::material::Material::diffuse(pt_core::Rgb::splat(
                0.5,
            )));
            b.mesh(&mesh, m, None);
            renders(&b.build());
        }
        Err(e) => assert!(
            e.to_string().contains("fuzz."),
            "the error names the file: {e}"
        ),
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 192, ..ProptestConfig::default() })]

    /// Mutated TOML scene files load or fail with a located error, never panic.
    #[test]
    fn mutated_toml_scenes_load_or_fail_cleanly(
        file in prop::sample::select(vec!["cornell.toml", "spheres.toml"]),
        edits in prop::collection::vec(edit(), 1..=4),
    ) {
        let text = mutate(&shipped(file), &edits);
        match parse_scene(&text, "fuzz.toml", &scenes_dir()) {
            Ok(scene) => renders(&scene),
            Err(SceneFileError::Invalid { line, column, message, .. }) => {
                prop_assert!(
                    line >= 1 && column >= 1 && !message.is_empty(),
                    "{}:{}: {:?} for\n{}", line, column, message, text
                );
            }
            Err(e) => prop_assert!(!e.to_string().is_empty()),
        }
    }

    /// Mutated Mitsuba XML scenes load or fail with an error, never panic.
    #[test]
    fn mutated_mitsuba_scenes_load_or_fail_cleanly(
        edits in prop::collection::vec(edit(), 1..=4),
    ) {
        let text = mutate(&shipped("cornell.xml"), &edits);
        match parse_mitsuba(&text, "fuzz.xml", &scenes_dir(), &[]) {
            Ok(m) => renders(&m.scene),
            Err(e) => prop_assert!(e.to_string().contains("fuzz.xml"), "{}", e),
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 128, ..ProptestConfig::default() })]

    /// Mutated OBJ meshes load as valid meshes or fail naming the file, never panic.
    #[test]
    fn mutated_obj_meshes_load_or_fail_cleanly(edits in prop::collection::vec(edit(), 1..=4)) {
        load_mesh(mutate(OBJ, &edits).as_bytes(), "obj");
    }

    /// Mutated ASCII PLY meshes (header and payload) likewise.
    #[test]
    fn mutated_ascii_ply_meshes_load_or_fail_cleanly(
        edits in prop::collection::vec(edit(), 1..=4),
    ) {
        load_mesh(mutate(PLY_ASCII, &edits).as_bytes(), "ply");
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]

    /// Binary PLY meshes with one to four payload or header bytes overwritten.
    #[test]
    fn corrupted_binary_ply_meshes_load_or_fail_cleanly(
        writes in prop::collection::vec((any::<Index>(), any::<u8>()), 1..=4),
    ) {
        let mut bytes = ply_binary();
        for (at, byte) in writes {
            let k = at.index(bytes.len());
            bytes[k] = byte;
        }
        load_mesh(&bytes, "ply");
    }
}

/// The unmutated inputs load: the mutations start from valid files.
#[test]
fn the_inputs_before_mutation_are_valid() {
    for file in ["cornell.toml", "spheres.toml"] {
        parse_scene(&shipped(file), file, &scenes_dir()).expect("a shipped scene loads");
    }
    parse_mitsuba(&shipped("cornell.xml"), "cornell.xml", &scenes_dir(), &[])
        .expect("the shipped Mitsuba scene loads");
    for (bytes, ext, triangles) in [
        (OBJ.as_bytes().to_vec(), "obj", 6),
        (PLY_ASCII.as_bytes().to_vec(), "ply", 2),
        (ply_binary(), "ply", 2),
    ] {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join(format!("valid.{ext}"));
        std::fs::write(&path, bytes).unwrap();
        let mesh = TriangleMesh::load(&path).unwrap_or_else(|e| panic!("{ext}: {e}"));
        assert_eq!(mesh.indices.len(), triangles, "{ext}");
    }
}

/// A PLY header that announces 10^8 faces (two triangles each, if quads) is refused before
/// any payload is read, naming the file and the count; so is one that announces 2^64 - 1.
#[test]
fn a_ply_that_claims_too_many_faces_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    for count in ["100000000", "18446744073709551615"] {
        let path = dir.path().join("huge.ply");
        std::fs::write(
            &path,
            PLY_ASCII.replace("element face 1", &format!("element face {count}")),
        )
        .unwrap();
        let e = TriangleMesh::load(&path).unwrap_err().to_string();
        assert!(e.contains("huge.ply"), "{e}");
        assert!(
            e.contains(&format!("claims {count} faces")) || e.contains("cannot load PLY file"),
            "{e}"
        );
    }
    let path = dir.path().join("huge.ply");
    std::fs::write(
        &path,
        PLY_ASCII.replace("element face 1", "element face 100000000"),
    )
    .unwrap();
    let e = TriangleMesh::load(&path).unwrap_err().to_string();
    assert!(
        e.contains("claims 100000000 faces") && e.contains("at most 33554432"),
        "{e}"
    );
}

/// OBJ files whose faces name missing vertices (also by relative or zero indices), or whose
/// vertices are not finite, are errors naming the file and the first bad index or vertex.
#[test]
fn obj_files_with_bad_indices_or_numbers_are_errors() {
    let dir = tempfile::tempdir().unwrap();
    for (name, text, needle) in [
        (
            "nan.obj",
            "v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
            "vertex 0 has a non-finite position",
        ),
        (
            "inf.obj",
            "v 0 0 0\nv 1e39 0 0\nv 0 1 0\nf 1 2 3\n",
            "vertex 1 has a non-finite position",
        ),
        (
            "index.obj",
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n",
            "names vertex 9",
        ),
        // tobj 4.0.5 overflowed on a relative index before the start of the file.
        (
            "relative.obj",
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/-9 3/1\n",
            "line 5: `2/-9` names texture coordinate -9",
        ),
        (
            "zero.obj",
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n",
            "names vertex 0",
        ),
    ] {
        let path = dir.path().join(name);
        std::fs::write(&path, text).unwrap();
        let e = TriangleMesh::load(&path).unwrap_err().to_string();
        assert!(e.contains(needle) && e.contains(name), "{name}: {e}");
    }
}

/// An empty scene file, and one without a camera, say that the camera is missing, at the
/// start of the file.
#[test]
fn an_empty_scene_file_names_the_missing_camera() {
    for source in ["", "# nothing\n", "[render]\nspp = 4\n"] {
        match parse_scene(source, "empty.toml", &scenes_dir()) {
            Err(SceneFileError::Invalid { file, message, .. }) => {
                assert_eq!(file, "empty.toml");
                assert!(message.contains("camera"), "{source:?}: {message}");
            }
            other => panic!(
                "{source:?}: expected a located error, got {:?}",
                other.map(|s| s.name)
            ),
        }
    }
}
