//! The loader's unit tests; the errors of whole files are tested in `tests/scene_errors.rs`.

use super::error::line_column;
use super::*;
use crate::builtin;
use crate::light::{Environment, Light};
use crate::material::{Material, Texture};
use crate::mesh::TriangleMesh;
use crate::shape::Shape;
use glam::Vec3;
use proptest::prelude::*;

const CORNELL: &str = include_str!("../../../../scenes/cornell.toml");
const SPHERES: &str = include_str!("../../../../scenes/spheres.toml");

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
    // The mesh's own check names the vertex; the error is located at the `file` key.
    let e = parse_scene(source, "nan.toml", dir.path()).err().unwrap();
    let e = e.to_string();
    assert!(e.starts_with("nan.toml:11:20: OBJ file "), "{e}");
    assert!(
        e.ends_with("nan.obj: vertex 0 has a non-finite position"),
        "{e}"
    );
    // A finite vertex beyond the scene file's range is the scene file's error.
    std::fs::write(
        dir.path().join("nan.obj"),
        "v 1e10 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
    )
    .unwrap();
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

/// `type = "envmap"` reads an EXR or Radiance HDR file beside the scene, scales and rotates
/// it; a missing file is an error at `file`.
#[test]
fn envmap_lights_load_exr_and_hdr() {
    use crate::image_io::RgbImage;
    let dir = tempfile::tempdir().unwrap();
    // 4 x 2: the top row bright, the bottom dark.
    let data: Vec<f32> = (0..8)
        .flat_map(|k| [if k < 4 { 2.0 } else { 0.5 }; 3])
        .collect();
    RgbImage {
        width: 4,
        height: 2,
        data: data.clone(),
    }
    .write(&dir.path().join("sky.exr"), 0.0)
    .unwrap();
    let hdr = image::Rgb32FImage::from_raw(4, 2, data).unwrap();
    hdr.save(dir.path().join("sky.hdr")).unwrap();
    for file in ["sky.exr", "sky.hdr"] {
        let source = format!(
            "[camera]\nfrom = [0, 0, 5]\nto = [0, 0, 0]\nfov = 40\n\
             [[lights]]\ntype = \"envmap\"\nfile = \"{file}\"\nscale = 3\n\
             rotate = {{ axis = [1, 0, 0], degrees = 180 }}\n"
        );
        let s = parse_scene(&source, "env.toml", dir.path()).unwrap();
        let env = s.environment().expect("an environment");
        assert!(matches!(env, Environment::Map(_)));
        // Turned upside down: the bright half is below.
        assert!((env.le(Vec3::NEG_Y).0.x - 6.0).abs() < 1e-2, "{file}");
        assert!((env.le(Vec3::Y).0.x - 1.5).abs() < 1e-2, "{file}");
    }
    let missing = "[camera]\nfrom = [0, 0, 5]\nto = [0, 0, 0]\nfov = 40\n\
                   [[lights]]\ntype = \"envmap\"\nfile = \"none.exr\"\n";
    let e = parse_scene(missing, "env.toml", dir.path()).err().unwrap();
    assert!(
        e.to_string()
            .starts_with("env.toml:7:8: cannot read environment map"),
        "{e}"
    );
}

/// A mesh file ending in `.ply` is read as PLY; its texture coordinates are the hits' `uv`.
#[test]
fn ply_meshes_load_beside_obj() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("quad.ply"),
        "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n\
         property float z\nproperty float u\nproperty float v\nelement face 1\n\
         property list uchar int vertex_indices\nend_header\n\
         0 0 0 0 0\n1 0 0 2 0\n1 1 0 2 3\n0 1 0 0 3\n4 0 1 2 3\n",
    )
    .unwrap();
    let source = "[camera]\nfrom = [0, 0, 5]\nto = [0, 0, 0]\nfov = 40\n\
                  [materials.m]\ntype = \"diffuse\"\nalbedo = [0.5, 0.5, 0.5]\n\
                  [[shapes]]\ntype = \"mesh\"\nfile = \"quad.ply\"\nmaterial = \"m\"\n";
    let s = parse_scene(source, "ply.toml", dir.path()).unwrap();
    assert_eq!(s.prims.len(), 2);
    let ray = crate::Ray::new(Vec3::new(0.25, 0.5, 5.0), Vec3::NEG_Z);
    let hit = s.intersect(&ray).expect("the quad");
    assert!(
        (hit.uv - glam::Vec2::new(0.5, 1.5)).length() < 1e-5,
        "{}",
        hit.uv
    );
}
