//! Unit tests of the Mitsuba loader: the cornell box against the built-in one, each
//! supported element, each unsupported one's error, and malformed input.

use super::*;
use crate::builtin;
use crate::color::Rgb;
use crate::filter::Filter;
use crate::light::{Environment, Light};
use crate::material::{Material, Texture};
use crate::params::UNLIMITED;
use crate::shape::Shape;
use glam::Vec3;
use proptest::prelude::*;

const CORNELL: &str = include_str!("../../../../scenes/cornell.xml");

fn scenes_dir() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenes"))
}

/// `body` inside a scene with a camera at `(0, 0, 5)` looking at the origin.
fn with_sensor(body: &str) -> String {
    format!(
        "<scene version=\"3.0.0\">\n<sensor type=\"perspective\"><float name=\"fov\" value=\"40\"/>\
         <transform name=\"to_world\"><lookat origin=\"0, 0, 5\" target=\"0, 0, 0\" up=\"0, 1, 0\"/></transform>\
         </sensor>\n{body}\n</scene>"
    )
}

/// Loads `source` (in `dir`) with `params`.
fn load_in(
    source: &str,
    dir: &Path,
    params: &[(&str, &str)],
) -> Result<MitsubaScene, MitsubaError> {
    let params: Vec<(String, String)> = params
        .iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect();
    parse_mitsuba(source, "test.xml", dir, &params)
}

/// Loads `source`, which must be valid.
fn load(source: &str) -> MitsubaScene {
    load_in(source, scenes_dir(), &[]).unwrap_or_else(|e| panic!("{e}\n{source}"))
}

/// The error of `source` as (line, column, message).
fn error(source: &str) -> (usize, usize, String) {
    match load_in(source, scenes_dir(), &[]) {
        Err(MitsubaError::Invalid {
            line,
            column,
            message,
            ..
        }) => (line, column, message),
        Err(e) => panic!("expected an invalid-scene error, got {e}"),
        Ok(_) => panic!("expected an error, but the scene loaded:\n{source}"),
    }
}

/// The corners and unit normal of a planar shape, for comparisons that do not depend on
/// where its parameterisation starts.
fn outline(s: &Shape) -> (Vec<Vec3>, Vec3) {
    match *s {
        Shape::Parallelogram { p0, e1, e2 } => (
            vec![p0, p0 + e1, p0 + e2, p0 + e1 + e2],
            e1.cross(e2).normalize(),
        ),
        Shape::Triangle { p0, e1, e2 } => (vec![p0, p0 + e1, p0 + e2], e1.cross(e2).normalize()),
        Shape::Sphere { center, radius } => (vec![center, Vec3::splat(radius)], Vec3::ZERO),
    }
}

/// The same corners (in any order) and normal, within `tol`.
fn same_shape(a: &Shape, b: &Shape, tol: f32) -> bool {
    let ((ca, na), (cb, nb)) = (outline(a), outline(b));
    ca.len() == cb.len()
        && (na - nb).abs().max_element() <= tol
        && ca
            .iter()
            .all(|p| cb.iter().any(|q| (*p - *q).abs().max_element() <= tol))
}

/// `scenes/cornell.xml` is Mitsuba's `cornell_box()`: the built-in `cornell`'s geometry
/// within 1e-5, the same materials on the same shapes, the same light and camera; its
/// render settings are the dict's (256 x 256, 64 spp, max_depth 8 = 7 bounces, the gaussian
/// filter), and what pt ignores is said.
#[test]
fn cornell_xml_is_the_builtin_cornell() {
    let loaded = load_in(CORNELL, scenes_dir(), &[]).unwrap();
    let (xml, builtin) = (&loaded.scene, builtin::cornell());
    assert_eq!(xml.prims.len(), builtin.prims.len());
    for q in &builtin.prims {
        let matching = xml.prims.iter().filter(|p| {
            same_shape(&p.shape, &q.shape, 1e-5)
                && xml.materials[p.material as usize] == builtin.materials[q.material as usize]
                && (p.light == crate::scene::NONE) == (q.light == crate::scene::NONE)
        });
        assert_eq!(matching.count(), 1, "{:?}", q.shape);
    }
    let mut a = xml.materials.clone();
    let mut b = builtin.materials.clone();
    let key = |m: &Material| format!("{m:?}");
    a.sort_by_key(key);
    b.sort_by_key(key);
    assert_eq!(a, b);
    let light = |s: &Scene| match s.lights[..] {
        [Light::Area { le, two_sided, .. }] => (le, two_sided),
        _ => panic!("cornell has one area light"),
    };
    assert_eq!(light(xml), light(&builtin));
    assert_eq!(xml.features, builtin.features);
    let (c, d) = (&xml.camera, &builtin.camera);
    assert!((c.from - d.from).length() < 1e-6 && (c.up - d.up).length() < 1e-6);
    assert!(((c.to - c.from).normalize() - (d.to - d.from).normalize()).length() < 1e-6);
    assert!((c.fov_deg - d.fov_deg).abs() < 1e-4 && c.lens_radius == 0.0);
    assert_eq!(xml.filter, Filter::Gaussian { stddev: 0.5 });
    let r = xml.defaults;
    assert_eq!((r.width, r.height, r.spp), (256, 256, 64));
    assert_eq!((r.max_depth, r.rr_min_depth), (Some(7), Some(4)));
    let ignored: Vec<&str> = loaded
        .warnings
        .iter()
        .map(|w| w.message.split('`').nth(1).unwrap_or_default())
        .collect();
    assert_eq!(
        ignored,
        [
            "pixel_format",
            "component_format",
            "near_clip",
            "far_clip",
            "focus_distance"
        ]
    );
    assert_eq!(xml.name, "test");
}

/// The prims of `body` in a scene.
fn prims(body: &str) -> Vec<Shape> {
    load(&with_sensor(body))
        .scene
        .prims
        .iter()
        .map(|p| p.shape)
        .collect()
}

/// The corners of the only (planar) shape of `body`, and its normal.
fn only_outline(body: &str) -> (Vec<Vec3>, Vec3) {
    match prims(body)[..] {
        [s] => outline(&s),
        ref v => panic!("expected one shape, got {}", v.len()),
    }
}

/// True if `corners` holds a point within 1e-5 of `p`.
fn has(corners: &[Vec3], p: [f32; 3]) -> bool {
    corners
        .iter()
        .any(|c| (*c - Vec3::from(p)).abs().max_element() < 1e-5)
}

/// `scale`, `rotate`, `translate` apply in the order written (each left-multiplied); `x`,
/// `y`, `z` attributes and `value` agree; 16- and 9-value matrices are row-major.
#[test]
fn transforms_compose_in_mitsuba_order() {
    let (c, n) = only_outline(
        "<shape type=\"rectangle\"><transform name=\"to_world\">\
         <scale x=\"2\"/><rotate z=\"1\" angle=\"90\"/><translate value=\"1, 0, 0\"/>\
         </transform></shape>",
    );
    // (+-2, +-1) turned a quarter to (-+1, +-2), then moved by +1 along x.
    for p in [
        [0.0, -2.0, 0.0],
        [2.0, -2.0, 0.0],
        [0.0, 2.0, 0.0],
        [2.0, 2.0, 0.0],
    ] {
        assert!(has(&c, p), "{c:?}");
    }
    assert!((n - Vec3::Z).length() < 1e-6);
    let (c, _) = only_outline(
        "<shape type=\"rectangle\"><transform name=\"to_world\">\
         <matrix value=\"0 -1 0  1 0 0  0 0 1\"/><matrix value=\"1 0 0 5 0 1 0 0 0 0 1 0 0 0 0 1\"/>\
         <rotate value=\"1, 0, 0\" angle=\"180\"/></transform></shape>",
    );
    for p in [[4.0, 1.0, 0.0], [6.0, -1.0, 0.0]] {
        assert!(has(&c, p), "{c:?}");
    }
}

/// `lookat` places the camera; `thinlens` has a lens; `fov_axis` is turned into a
/// horizontal field of view for the film's aspect ratio.
#[test]
fn sensors_place_the_camera() {
    let s = load(
        "<scene version=\"3.0.0\"><sensor type=\"thinlens\">\
         <float name=\"fov\" value=\"30\"/><string name=\"fov_axis\" value=\"y\"/>\
         <float name=\"aperture_radius\" value=\"0.1\"/><float name=\"focus_distance\" value=\"3\"/>\
         <transform name=\"to_world\"><lookat origin=\"1, 2, 3\" target=\"1, 2, 0\" up=\"0, 1, 0\"/></transform>\
         <film type=\"hdrfilm\"><integer name=\"width\" value=\"200\"/><integer name=\"height\" value=\"100\"/></film>\
         </sensor></scene>",
    )
    .scene;
    let c = s.camera;
    assert_eq!(c.from, Vec3::new(1.0, 2.0, 3.0));
    assert!(((c.to - c.from).normalize() - Vec3::NEG_Z).length() < 1e-6);
    assert!((c.up - Vec3::Y).length() < 1e-6);
    assert_eq!((c.lens_radius, c.focus_distance), (0.1, 3.0));
    let expected = (2.0 * (2.0 * 15f64.to_radians().tan()).atan()).to_degrees() as f32;
    assert!((c.fov_deg - expected).abs() < 1e-4, "{}", c.fov_deg);
    assert_eq!((s.defaults.width, s.defaults.height), (200, 100));
    // Without `up`, Mitsuba's choice: the first axis of its frame around the view direction.
    let no_up = with_sensor("").replace(" up=\"0, 1, 0\"", "");
    let c = load(&no_up).scene.camera;
    assert!((c.up - Vec3::X).length() < 1e-6, "{}", c.up);
}

/// Films, filters and samplers give the suggested image, pixel filter and samples; without
/// them Mitsuba's defaults apply (768 x 576, gaussian, 4 spp).
#[test]
fn films_filters_and_samplers() {
    let defaults = load(&with_sensor("")).scene;
    assert_eq!(
        (
            defaults.defaults.width,
            defaults.defaults.height,
            defaults.defaults.spp
        ),
        (768, 576, 4)
    );
    assert_eq!(defaults.filter, Filter::MITSUBA_DEFAULT);
    for (rfilter, expected) in [
        ("<rfilter type=\"box\"/>", Filter::Box),
        (
            "<rfilter type=\"tent\"><float name=\"radius\" value=\"1.5\"/></rfilter>",
            Filter::Tent { radius: 1.5 },
        ),
        (
            "<rfilter type=\"gaussian\"><float name=\"stddev\" value=\"0.3\"/></rfilter>",
            Filter::Gaussian { stddev: 0.3 },
        ),
    ] {
        let s = load(&format!(
            "<scene version=\"3.0.0\"><sensor type=\"perspective\"><float name=\"fov\" value=\"40\"/>\
             <film type=\"hdrfilm\">{rfilter}</film>\
             <sampler type=\"independent\"><integer name=\"sample_count\" value=\"16\"/></sampler>\
             </sensor></scene>"
        ))
        .scene;
        assert_eq!((s.filter, s.defaults.spp), (expected, 16));
    }
}

/// Integrators suggest depths in bounces: Mitsuba's max_depth less one, -1 (the default,
/// also without an integrator) unlimited, rr_depth less one; `direct` one bounce.
#[test]
fn integrators_suggest_depths() {
    for (integrator, max_depth, rr) in [
        ("", UNLIMITED, Some(4)),
        ("<integrator type=\"path\"/>", UNLIMITED, Some(4)),
        (
            "<integrator type=\"path\"><integer name=\"max_depth\" value=\"1\"/><integer name=\"rr_depth\" value=\"3\"/></integrator>",
            0,
            Some(2),
        ),
        ("<integrator type=\"direct\"/>", 1, None),
    ] {
        let d = load(&with_sensor(integrator)).scene.defaults;
        assert_eq!(
            (d.max_depth, d.rr_min_depth),
            (Some(max_depth), rr),
            "{integrator}"
        );
    }
}

/// Every shape: meshes from OBJ and PLY (with Mitsuba's vertex normals unless
/// `face_normals`), rectangles, cubes, spheres placed by `to_world`, disks as fans of
/// triangles; `flip_normals` turns the front side.
#[test]
fn shapes_of_every_kind() {
    let obj =
        "<shape type=\"obj\"><string name=\"filename\" value=\"meshes/tetrahedron.obj\"/></shape>";
    let s = load(&with_sensor(obj)).scene;
    assert_eq!((s.prims.len(), s.vertex_normals.len()), (4, 4));
    let flat = obj.replace(
        "</shape>",
        "<boolean name=\"face_normals\" value=\"true\"/></shape>",
    );
    assert!(load(&with_sensor(&flat)).scene.vertex_normals.is_empty());
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("quad.ply"),
        "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n\
         property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n\
         0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n",
    )
    .unwrap();
    let ply = with_sensor(
        "<shape type=\"ply\"><string name=\"filename\" value=\"quad.ply\"/>\
         <boolean name=\"flip_normals\" value=\"true\"/></shape>",
    );
    let s = load_in(&ply, dir.path(), &[]).unwrap().scene;
    assert_eq!(s.prims.len(), 2);
    assert!(s.vertex_normals.iter().flatten().all(|n| *n == Vec3::NEG_Z));
    assert_eq!(prims("<shape type=\"cube\"/>").len(), 6);
    let sphere = prims(
        "<shape type=\"sphere\"><point name=\"center\" value=\"1, 0, 0\"/><float name=\"radius\" value=\"0.5\"/>\
         <transform name=\"to_world\"><scale value=\"2\"/><translate y=\"1\"/></transform></shape>",
    );
    assert_eq!(
        sphere,
        [Shape::Sphere {
            center: Vec3::new(2.0, 1.0, 0.0),
            radius: 1.0
        }]
    );
    let disk = prims("<shape type=\"disk\"/>");
    assert_eq!(disk.len(), shapes::DISK_SEGMENTS);
    let area: f32 = disk.iter().map(Shape::area).sum();
    assert!(
        (area - std::f32::consts::PI).abs() < 2e-4 * std::f32::consts::PI,
        "{area}"
    );
    let (_, n) = only_outline(
        "<shape type=\"rectangle\"><boolean name=\"flip_normals\" value=\"true\"/></shape>",
    );
    assert!((n - Vec3::NEG_Z).length() < 1e-6);
}

/// The material of the only shape of `body` (whose BSDF is `bsdf`).
fn material_of(bsdf: &str) -> Material {
    let s = load(&with_sensor(&format!(
        "<shape type=\"sphere\">{bsdf}</shape>"
    )))
    .scene;
    s.materials[s.prims[0].material as usize]
}

/// Every BSDF, with colours as `rgb`, uniform `spectrum` or `float`, nested or referenced.
#[test]
fn bsdfs_of_every_kind() {
    let diffuse = |c: f32, two_sided| Material::Diffuse {
        albedo: Texture::Constant(Rgb::splat(c)),
        two_sided,
    };
    assert_eq!(material_of(""), diffuse(0.5, false));
    for colour in [
        "<rgb name=\"reflectance\" value=\"0.25\"/>",
        "<spectrum name=\"reflectance\" value=\"0.25\"/>",
        "<float name=\"reflectance\" value=\"0.25\"/>",
    ] {
        assert_eq!(
            material_of(&format!("<bsdf type=\"diffuse\">{colour}</bsdf>")),
            diffuse(0.25, false)
        );
    }
    assert_eq!(
        material_of("<bsdf type=\"twosided\"><bsdf type=\"diffuse\"/></bsdf>"),
        diffuse(0.5, true)
    );
    assert_eq!(
        material_of("<bsdf type=\"conductor\"/>"),
        Material::Mirror {
            reflectance: Rgb::WHITE
        }
    );
    assert_eq!(
        material_of(
            "<bsdf type=\"conductor\"><rgb name=\"specular_reflectance\" value=\"0.9\"/></bsdf>"
        ),
        Material::Mirror {
            reflectance: Rgb::splat(0.9)
        }
    );
    let (eta, k) = tables::conductor("Au").unwrap();
    assert_eq!(
        material_of("<bsdf type=\"conductor\"><string name=\"material\" value=\"Au\"/></bsdf>"),
        Material::Conductor {
            eta,
            k,
            alpha: bsdf::SMOOTH_ALPHA
        }
    );
    assert_eq!(
        material_of(
            "<bsdf type=\"roughconductor\"><string name=\"distribution\" value=\"ggx\"/>\
             <float name=\"alpha\" value=\"0.2\"/><rgb name=\"eta\" value=\"0.2, 0.9, 1.1\"/><rgb name=\"k\" value=\"3.9, 2.4, 2.1\"/></bsdf>"
        ),
        Material::Conductor {
            eta: Rgb::new(0.2, 0.9, 1.1),
            k: Rgb::new(3.9, 2.4, 2.1),
            alpha: 0.2
        }
    );
    let eta = |bsdf: &str| match material_of(bsdf) {
        Material::Dielectric { eta } => eta,
        m => panic!("{m:?}"),
    };
    assert_eq!(eta("<bsdf type=\"dielectric\"/>"), 1.5046 / 1.000277);
    assert_eq!(
        eta(
            "<bsdf type=\"dielectric\"><float name=\"int_ior\" value=\"1.5\"/><string name=\"ext_ior\" value=\"water\"/></bsdf>"
        ),
        1.5 / 1.333
    );
    let referenced = load(&with_sensor(
        "<bsdf type=\"diffuse\" id=\"grey\"><rgb name=\"reflectance\" value=\"0.3\"/></bsdf>\
         <alias id=\"grey\" as=\"gray\"/>\
         <shape type=\"cube\"><ref id=\"gray\"/></shape>\
         <shape type=\"sphere\"><bsdf type=\"twosided\"><ref id=\"grey\"/></bsdf></shape>",
    ))
    .scene;
    assert_eq!(
        referenced.materials,
        [diffuse(0.3, false), diffuse(0.3, true)]
    );
}

/// Every emitter: `area` in a shape, `point` by `position` or `to_world`, `spot` (Mitsuba's
/// default cone: beam 3/4 of the cutoff), `constant` and
/// `envmap` (scaled and turned; the translation of its transform is a warning).
#[test]
fn emitters_of_every_kind() {
    let s = load(&with_sensor(
        "<shape type=\"rectangle\"><emitter type=\"area\"><rgb name=\"radiance\" value=\"1, 2, 3\"/></emitter></shape>\
         <emitter type=\"point\"><point name=\"position\" value=\"0, 4, 0\"/><rgb name=\"intensity\" value=\"5\"/></emitter>\
         <emitter type=\"point\"><transform name=\"to_world\"><translate x=\"2\"/></transform></emitter>\
         <emitter type=\"constant\"><rgb name=\"radiance\" value=\"0.5\"/></emitter>\
         <emitter type=\"spot\"><float name=\"cutoff_angle\" value=\"30\"/><transform name=\"to_world\">\
         <lookat origin=\"0, 3, 0\" target=\"0, 0, 0\" up=\"1, 0, 0\"/></transform></emitter>",
    ))
    .scene;
    let Light::Spot(spot) = s.lights[3] else {
        panic!("{:?}", s.lights[3])
    };
    assert_eq!(spot.position, Vec3::new(0.0, 3.0, 0.0));
    assert!((spot.axis - Vec3::NEG_Y).length() < 1e-6);
    assert!(
        (spot.cutoff.to_degrees() - 30.0).abs() < 1e-4
            && (spot.beam.to_degrees() - 22.5).abs() < 1e-4
    );
    assert!(
        matches!(s.lights[0], Light::Area { le, two_sided: false, .. } if le == Rgb::new(1.0, 2.0, 3.0))
    );
    assert!(
        matches!(s.lights[1], Light::Point { position, intensity } if position == Vec3::new(0.0, 4.0, 0.0) && intensity == Rgb::splat(5.0))
    );
    assert!(
        matches!(s.lights[2], Light::Point { position, .. } if position == Vec3::new(2.0, 0.0, 0.0))
    );
    assert!(
        matches!(s.environment(), Some(Environment::Constant { le }) if *le == Rgb::splat(0.5))
    );
    let dir = tempfile::tempdir().unwrap();
    crate::image_io::RgbImage {
        width: 4,
        height: 2,
        data: (0..8)
            .flat_map(|k| [if k < 4 { 1.0 } else { 0.0 }; 3])
            .collect(),
    }
    .write(&dir.path().join("sky.exr"), 0.0)
    .unwrap();
    let loaded = load_in(
        &with_sensor(
            "<emitter type=\"envmap\"><string name=\"filename\" value=\"sky.exr\"/><float name=\"scale\" value=\"2\"/>\
             <transform name=\"to_world\"><rotate x=\"1\" angle=\"180\"/><translate x=\"3\"/></transform></emitter>",
        ),
        dir.path(),
        &[],
    )
    .unwrap();
    let env = loaded.scene.environment().expect("an environment");
    assert!((env.le(Vec3::NEG_Y).0.x - 2.0).abs() < 1e-6 && env.le(Vec3::Y).0.x == 0.0);
    assert!(
        loaded.warnings[0].message.contains("translation"),
        "{:?}",
        loaded.warnings
    );
}

/// `$parameters` from the caller beat `<default>`s; `\$` is a literal `$`; `<include>`d
/// scenes are spliced in (their file names may use parameters); unused parameters are
/// warnings; scenes of version 0.x have their camelCase names upgraded.
#[test]
fn parameters_includes_and_old_versions() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("part-a.xml"),
        "<scene version=\"3.0.0\"><shape type=\"cube\"/></scene>",
    )
    .unwrap();
    let main = with_sensor(
        "<default name=\"r\" value=\"2\"/><default name=\"part\" value=\"b\"/>\
         <include filename=\"part-$part.xml\"/>\
         <shape type=\"sphere\"><float name=\"radius\" value=\"$r\"/></shape>",
    )
    .replace(
        "</sensor>",
        "<film type=\"hdrfilm\"><string name=\"pixel_format\" value=\"\\$rgb\"/></film></sensor>",
    );
    let loaded = load_in(&main, dir.path(), &[("part", "a"), ("unused", "1")]).unwrap();
    let s = &loaded.scene;
    assert_eq!(s.prims.len(), 6 + 1);
    assert!(s.prims.iter().any(|p| p.shape
        == Shape::Sphere {
            center: Vec3::ZERO,
            radius: 2.0
        }));
    let messages: Vec<&str> = loaded.warnings.iter().map(|w| w.message.as_str()).collect();
    assert!(
        messages.iter().any(|m| m.contains("--param unused")),
        "{messages:?}"
    );
    let e = load_in(&main, dir.path(), &[]).err().unwrap().to_string();
    assert!(
        e.contains("cannot read included file") && e.contains("part-b.xml"),
        "{e}"
    );
    let old = "<scene version=\"0.6.0\"><integrator type=\"path\"><integer name=\"maxDepth\" value=\"5\"/></integrator>\
        <sensor type=\"perspective\"><float name=\"fov\" value=\"40\"/><transform name=\"toWorld\"><translate z=\"5\"/></transform>\
        <sampler type=\"independent\"><integer name=\"sampleCount\" value=\"8\"/></sampler></sensor></scene>";
    let old = old.replace(
        "</scene>",
        "<shape type=\"cube\"><bsdf type=\"diffuse\"><rgb name=\"diffuseReflectance\" value=\"0.2\"/></bsdf></shape></scene>",
    );
    let s = load(&old).scene;
    assert_eq!((s.defaults.max_depth, s.defaults.spp), (Some(4), 8));
    assert_eq!(s.materials, [Material::diffuse(Rgb::splat(0.2))]);
    assert_eq!(s.camera.from, Vec3::new(0.0, 0.0, 5.0));
}

/// Each unsupported element or property, and each wrong value, is an error at its place
/// (the body of [`with_sensor`] starts on line 3) naming it.
#[test]
fn unsupported_elements_are_located_errors() {
    let shape = |inner: &str| format!("<shape type=\"sphere\">{inner}</shape>");
    let cases: Vec<(String, &str)> = vec![
        ("<shape type=\"cylinder\"/>".into(), "unsupported shape `cylinder`; supported are `obj`, `ply`"),
        ("<bsdf type=\"plastic\"/>".into(), "unsupported BSDF `plastic`; supported are `diffuse`"),
        ("<bsdf type=\"thindielectric\"/>".into(), "unsupported BSDF `thindielectric`"),
        ("<emitter type=\"spot\"><float name=\"beam_width\" value=\"30\"/></emitter>".into(), "`beam_width` must lie in (0, 20] degrees"),
        ("<emitter type=\"directional\"/>".into(), "unsupported emitter `directional`"),
        ("<emitter type=\"area\"/>".into(), "belongs inside a <shape>"),
        ("<texture type=\"bitmap\"/>".into(), "<texture> is not supported"),
        ("<medium type=\"homogeneous\"/>".into(), "<medium> is not supported"),
        ("<integrator type=\"volpath\"/>".into(), "unsupported integrator `volpath`"),
        ("<integrator type=\"path\"><integer name=\"max_depth\" value=\"0\"/></integrator>".into(), "renders nothing"),
        ("<integrator type=\"path\"><boolean name=\"hide_emitters\" value=\"true\"/></integrator>".into(), "`hide_emitters` is not supported"),
        ("<foo/>".into(), "unexpected <foo> in <scene>"),
        (shape("<float name=\"radiu\" value=\"1\"/>"), "<shape type=\"sphere\"> does not take `radiu` (supported: "),
        (shape("<float name=\"radius\" value=\"-1\"/>"), "`radius` must be positive"),
        (shape("<float name=\"radius\" value=\"big\"/>"), "`big` is not a number"),
        (shape("<string name=\"radius\" value=\"1\"/>"), "must be a <float>, got a <string>"),
        (shape("<bsdf type=\"diffuse\"><texture type=\"bitmap\" name=\"reflectance\"/></bsdf>"), "textures are not supported"),
        (shape("<bsdf type=\"diffuse\"><spectrum name=\"reflectance\" value=\"400:0.5, 700:0.5\"/></bsdf>"), "spectra given by wavelength"),
        (shape("<bsdf type=\"diffuse\"><rgb name=\"reflectance\" value=\"0.5, 2, 0.5\"/></bsdf>"), "must lie in [0, 1]"),
        (shape("<bsdf type=\"diffuse\"><rgb name=\"reflectance\" value=\"0.5 0.5\"/></bsdf>"), "<rgb> takes one or three numbers, got 2"),
        (shape("<bsdf type=\"roughconductor\"/>"), "defaults to `beckmann`"),
        (shape("<bsdf type=\"roughconductor\"><string name=\"distribution\" value=\"ggx\"/><float name=\"alpha_u\" value=\"0.1\"/><float name=\"alpha_v\" value=\"0.2\"/></bsdf>"), "anisotropic"),
        (shape("<bsdf type=\"conductor\"><string name=\"material\" value=\"Zn\"/></bsdf>"), "unknown conductor `Zn`; supported are `none`, `Ag`, `Al`, `Au`, `Cu`"),
        (shape("<bsdf type=\"dielectric\"><string name=\"int_ior\" value=\"glas\"/></bsdf>"), "unknown index of refraction `glas`"),
        (shape("<bsdf type=\"twosided\"><bsdf type=\"dielectric\"/></bsdf>"), "cannot wrap a dielectric"),
        (shape("<ref id=\"nope\"/>"), "no object has id `nope`"),
        (shape("<boolean name=\"flip_normals\" value=\"yes\"/>"), "`yes` is not a boolean"),
        (shape("<boolean name=\"flip_normals\" value=\"true\"/>"), "`flip_normals` on a sphere"),
        (shape("<emitter type=\"point\"/>"), "a shape's emitter must be `area`"),
        (shape("<transform name=\"to_world\"><scale x=\"2\"/></transform>"), "uniform scale"),
        (shape("<transform name=\"to_world\"><rotate angle=\"5\"/></transform>"), "rotation axis must not be zero"),
        (shape("<transform name=\"to_world\"><translate value=\"1 2\"/></transform>"), "takes one or three numbers"),
        (shape("<transform name=\"to_world\"><matrix value=\"1 0 0 0 0 1 0 0 0 0 1 0 0 0 1 1\"/></transform>"), "projective"),
        (shape("<transform name=\"to_world\"><skew/></transform>"), "<skew> is not a transform operation"),
        (shape("<translate x=\"1\"/>"), "can only appear inside a <transform>"),
        ("<shape type=\"obj\"><string name=\"filename\" value=\"missing.obj\"/></shape>".into(), "cannot load OBJ file"),
        ("<shape type=\"obj\"/>".into(), "needs `filename`"),
        ("<emitter type=\"constant\"/><emitter type=\"constant\"/>".into(), "a second environment"),
        ("<emitter type=\"envmap\"><string name=\"filename\" value=\"none.exr\"/></emitter>".into(), "cannot read environment map"),
        ("<bsdf type=\"diffuse\" id=\"a\"/><bsdf type=\"diffuse\" id=\"a\"/>".into(), "duplicate id `a`"),
        ("<shape type=\"sphere\"><float name=\"radius\" value=\"$nope\"/></shape>".into(), "undefined parameter `$nope`"),
        ("<shape type=\"sphere\" typ=\"x\"/>".into(), "unexpected attribute `typ` in <shape>"),
        ("<shape/>".into(), "<shape> needs the attribute `type`"),
    ];
    for (body, needle) in &cases {
        let (line, _, message) = error(&with_sensor(body));
        assert!(
            message.contains(needle),
            "{body}: {message:?} lacks {needle:?}"
        );
        assert_eq!(line, 3, "{body}: {message}");
    }
    // Columns point at the offending element or value.
    assert_eq!(error(&with_sensor("<shape type=\"cylinder\"/>")).1, 1);
    assert_eq!(
        error(&with_sensor(&shape("<float name=\"radiu\" value=\"1\"/>"))).1,
        22
    );
    assert_eq!(
        error(&with_sensor(&shape(
            "<float name=\"radius\" value=\"big\"/>"
        )))
        .1,
        50
    );
    let sensor = |inner: &str| {
        format!(
            "<scene version=\"3.0.0\">\n<sensor type=\"perspective\"><float name=\"fov\" value=\"40\"/>{inner}</sensor></scene>"
        )
    };
    for (source, needle) in [
        (
            "<scene version=\"3.0.0\"></scene>".to_string(),
            "the scene needs a <sensor>",
        ),
        (
            "<scene></scene>".to_string(),
            "needs the attribute `version`",
        ),
        (
            "<foo version=\"3.0.0\"/>".to_string(),
            "the root element is <foo>",
        ),
        (
            sensor("").replace("perspective", "orthographic"),
            "unsupported sensor `orthographic`",
        ),
        (sensor("").replace("fov", "fv"), "the sensor needs `fov`"),
        (
            sensor("<film type=\"hdrfilm\"><integer name=\"crop_width\" value=\"3\"/></film>"),
            "does not take `crop_width`",
        ),
        (
            sensor("<film type=\"specfilm\"/>"),
            "unsupported film `specfilm`",
        ),
        (
            sensor("<film type=\"hdrfilm\"><rfilter type=\"mitchell\"/></film>"),
            "unsupported reconstruction filter `mitchell`",
        ),
        (
            sensor(
                "<sampler type=\"independent\"><integer name=\"sample_count\" value=\"0\"/></sampler>",
            ),
            "at least 1",
        ),
        (
            sensor("<transform name=\"to_world\"><scale x=\"-1\"/></transform>"),
            "mirrors the image",
        ),
        (
            sensor("<string name=\"fov_axis\" value=\"z\"/>"),
            "unknown fov_axis `z`",
        ),
    ] {
        let (_, _, message) = error(&source);
        assert!(
            message.contains(needle),
            "{source}: {message:?} lacks {needle:?}"
        );
    }
}

/// Malformed XML is an error at its line and column.
#[test]
fn malformed_xml_is_located() {
    let (line, column, message) =
        error("<scene version=\"3.0.0\">\n  <shape type=\"cube\">\n</scene>");
    assert_eq!((line, column), (3, 1), "{message}");
    assert!(
        message.contains("expected 'shape' tag, not 'scene'"),
        "{message}"
    );
    assert!(message.starts_with("malformed XML: "), "{message}");
    let e = parse_mitsuba("<scene", "dir/x.xml", scenes_dir(), &[])
        .err()
        .unwrap();
    assert!(e.to_string().starts_with("dir/x.xml:1:"), "{e}");
    // Deep nesting is refused before it can exhaust the stack.
    let deep = format!(
        "<scene version=\"3.0.0\">{}{}</scene>",
        "<a>".repeat(100_000),
        "</a>".repeat(100_000)
    );
    let (_, _, message) = error(&deep);
    assert!(message.contains("nested deeper than 64"), "{message}");
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    /// Any mangling of `cornell.xml` (a span replaced by XML-ish junk) loads or gives an
    /// error; it never panics. 256 cases.
    #[test]
    fn mangled_files_never_panic(start in 0usize..5000, len in 0usize..40, junk in "[<>/=\"' a-z0-9$\\\\.,\n-]{0,16}") {
        let start = start.min(CORNELL.len());
        let end = (start + len).min(CORNELL.len());
        if CORNELL.is_char_boundary(start) && CORNELL.is_char_boundary(end) {
            let mangled = format!("{}{junk}{}", &CORNELL[..start], &CORNELL[end..]);
            let _ = parse_mitsuba(&mangled, "m.xml", scenes_dir(), &[]);
        }
    }

    /// Any numbers in a scene's values load or give an error; they never panic.
    #[test]
    fn any_numbers_never_panic(v in proptest::collection::vec(
        prop_oneof![any::<f64>(), -3.0f64..3.0, Just(0.0), Just(1e38), Just(f64::NAN)],
        8,
    )) {
        let body = format!(
            "<shape type=\"sphere\"><float name=\"radius\" value=\"{}\"/>\
             <transform name=\"to_world\"><rotate x=\"{}\" angle=\"{}\"/><scale value=\"{}\"/><translate x=\"{}\"/></transform>\
             <bsdf type=\"roughconductor\"><string name=\"distribution\" value=\"ggx\"/><float name=\"alpha\" value=\"{}\"/></bsdf>\
             <emitter type=\"area\"><rgb name=\"radiance\" value=\"{}, 1, {}\"/></emitter></shape>",
            v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7]
        );
        let _ = parse_mitsuba(&with_sensor(&body), "n.xml", scenes_dir(), &[]);
    }
}
