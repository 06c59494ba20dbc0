//! Shapes: the `[[shapes]]` tables with their transforms, boxes and meshes, checked and
//! placed in world space.

use super::error::{Check, Located, fail};
use super::materials::MaterialIds;
use super::values::{
    Kind, MAX_MAGNITUDE, NumberOrTriple, PresentKey, Triple, direction, number, only_own_keys,
    positive, present, radiance, required, vector,
};
use crate::mesh::{TransformError, TriangleMesh, transform_shape, unit_cube_faces};
use crate::scene::{Emission, SceneBuilder};
use crate::shape::Shape;
use glam::{Affine3A, Vec3};
use serde::Deserialize;
use std::ops::Range;
use std::path::Path;
use toml::Spanned;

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
pub(super) struct ShapeDef {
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
pub(super) struct RotateDef {
    pub(super) axis: Spanned<Triple>,
    degrees: Spanned<f32>,
}

impl RotateDef {
    /// The rotation it describes.
    pub(super) fn affine(&self) -> Check<Affine3A> {
        Ok(Affine3A::from_axis_angle(
            direction(&self.axis, "axis")?,
            number(&self.degrees, "degrees")?.to_radians(),
        ))
    }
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
        (None, Some(r)) => r.affine(),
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
pub(super) fn add_shape(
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

/// Loads and places a mesh's OBJ or PLY file.
fn mesh(def: &ShapeDef, base_dir: &Path, placement: Option<&Placement>) -> Check<TriangleMesh> {
    let file = required(&def.file, "file", &def.kind)?;
    let mesh = TriangleMesh::load(&base_dir.join(file.get_ref()))
        .or_else(|e| fail(file, e.to_string()))?;
    Ok(match placement {
        Some(p) => mesh.transformed(&p.affine),
        None => mesh,
    })
}
