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
