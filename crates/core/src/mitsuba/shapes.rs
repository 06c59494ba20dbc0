//! Shapes: `obj`, `ply`, `rectangle`, `cube`, `sphere` and `disk`, with `to_world`,
//! `flip_normals`, a BSDF and an `area` emitter.

use super::bsdf::resolve;
use super::build::Build;
use super::error::{Check, Loc};
use super::props::Props;
use super::transform::affine;
use super::tree::Element;
use crate::color::Rgb;
use crate::mesh::{TriangleMesh, transform_shape, unit_cube_faces};
use crate::ply::load_ply;
use crate::scene::{Emission, MaterialId};
use crate::shape::Shape;
use glam::{Affine3A, Vec3};
use std::f32::consts::TAU;

/// Triangles of a tessellated `disk` (its area is within `2e-4` of the disk's).
pub(super) const DISK_SEGMENTS: usize = 256;

/// The shape plugins the loader takes.
const SUPPORTED: &[&str] = &["obj", "ply", "rectangle", "cube", "sphere", "disk"];

/// Largest coordinate of a placed shape, as in TOML scene files.
const MAX_COORDINATE: f32 = 1e9;

/// Adds `<shape>` element `el` to the scene.
pub(super) fn shape(el: &Element, ctx: &mut Build<'_>) -> Check<()> {
    let p = Props::of(el)?;
    if !SUPPORTED.contains(&p.plugin) {
        return Err(p.el.at.error(format!(
            "unsupported shape `{}`; supported are {}",
            p.plugin,
            super::error::list(SUPPORTED.iter().copied())
        )));
    }
    let placement = match p.transform("to_world")? {
        Some(m) => Some(affine(&m, p.at("to_world"))?),
        None => None,
    };
    let blame = p.at("to_world").clone();
    let flip = p.boolean("flip_normals")?.unwrap_or(false);
    let material = shape_material(&p, ctx)?;
    let emission = area_emitter(&p, ctx)?;
    let mut takes = vec!["to_world", "flip_normals"];
    let mut harmless = Vec::new();
    match p.plugin {
        "obj" | "ply" => {
            let Some(file) = p.string("filename")? else {
                return Err(p.el.at.error(format!("{} needs `filename`", p.what())));
            };
            let path = el.dir.join(file);
            let file_at = p.at("filename");
            let mesh = if p.plugin == "ply" {
                load_ply(&path).map_err(|e| file_at.error(e.to_string()))?
            } else {
                TriangleMesh::load_obj(&path).map_err(|e| file_at.error(e.to_string()))?
            };
            let mut mesh = if p.boolean("face_normals")? == Some(true) {
                TriangleMesh {
                    normals: Vec::new(),
                    ..mesh
                }
            } else {
                mesh.with_vertex_normals()
            };
            if flip {
                mesh = mesh.flipped();
            }
            if let Some(t) = &placement {
                mesh = mesh.transformed(t);
            }
            for (t, _) in mesh.triangles() {
                within_limits(&t, &blame)?;
            }
            ctx.b.mesh(&mesh, material, emission);
            takes.extend(["filename", "face_normals", "flip_tex_coords"]);
            harmless.push((
                "flip_tex_coords",
                "textures are not supported, so texture coordinates do not change the image",
            ));
        }
        "sphere" => {
            if flip {
                return Err(p.at("flip_normals").error(
                    "`flip_normals` on a sphere is not supported (pt's spheres face outwards)",
                ));
            }
            let center = p.vector("center")?.unwrap_or(Vec3::ZERO);
            let radius = match p.float("radius")?.unwrap_or(1.0) {
                r if r > 0.0 => r as f32,
                r => {
                    return Err(p
                        .at("radius")
                        .error(format!("`radius` must be positive, got {r}")));
                }
            };
            add(
                ctx,
                Shape::Sphere { center, radius },
                placement.as_ref(),
                &blame,
                material,
                emission,
            )?;
            takes.extend(["center", "radius"]);
        }
        local => {
            let shapes: Vec<Shape> = match local {
                "rectangle" => vec![Shape::Parallelogram {
                    p0: Vec3::new(-1.0, -1.0, 0.0),
                    e1: Vec3::new(2.0, 0.0, 0.0),
                    e2: Vec3::new(0.0, 2.0, 0.0),
                }],
                "cube" => unit_cube_faces().to_vec(),
                _ => disk(),
            };
            for s in shapes {
                let s = if flip { flipped(s) } else { s };
                add(ctx, s, placement.as_ref(), &blame, material, emission)?;
            }
        }
    }
    p.finish(&takes, &harmless, &mut ctx.warnings)
}

/// Places `shape` by `placement` and adds it.
fn add(
    ctx: &mut Build<'_>,
    shape: Shape,
    placement: Option<&Affine3A>,
    blame: &Loc,
    material: MaterialId,
    emission: Option<Emission>,
) -> Check<()> {
    let shape = match placement {
        Some(t) => transform_shape(&shape, t).map_err(|e| blame.error(e.to_string()))?,
        None => shape,
    };
    within_limits(&shape, blame)?;
    ctx.b.shape(shape, material, emission);
    Ok(())
}

/// The unit disk in the `z = 0` plane facing `+z`, as a fan of [`DISK_SEGMENTS`] triangles.
fn disk() -> Vec<Shape> {
    let at = |k: usize| {
        let a = TAU * k as f32 / DISK_SEGMENTS as f32;
        Vec3::new(a.cos(), a.sin(), 0.0)
    };
    (0..DISK_SEGMENTS)
        .map(|k| Shape::Triangle {
            p0: Vec3::ZERO,
            e1: at(k),
            e2: at(k + 1),
        })
        .collect()
}

/// `shape` with its front side turned (its edges swapped).
fn flipped(shape: Shape) -> Shape {
    match shape {
        Shape::Triangle { p0, e1, e2 } => Shape::Triangle { p0, e1: e2, e2: e1 },
        Shape::Parallelogram { p0, e1, e2 } => Shape::Parallelogram { p0, e1: e2, e2: e1 },
        sphere => sphere,
    }
}

/// Rejects a placed shape that is not finite or reaches beyond [`MAX_COORDINATE`].
fn within_limits(shape: &Shape, blame: &Loc) -> Check<()> {
    let b = shape.bounds();
    if b.min.is_finite() && b.max.is_finite() && b.max_abs() <= MAX_COORDINATE {
        Ok(())
    } else {
        Err(blame.error("the shape is not finite or reaches farther than 1e9 from the origin"))
    }
}

/// The material of a shape: its nested or referenced BSDF, else Mitsuba's default (diffuse,
/// reflectance 0.5).
fn shape_material(p: &Props<'_>, ctx: &mut Build<'_>) -> Check<MaterialId> {
    match p.nested("bsdf")[..] {
        [] => Ok(ctx.default_material()),
        [n] => {
            let el = resolve(n, &ctx.ids)?;
            ctx.material(el)
        }
        [_, second, ..] => Err(second.element().at.error("a shape has at most one BSDF")),
    }
}

/// A shape's `area` emitter, if it has one.
fn area_emitter(p: &Props<'_>, ctx: &mut Build<'_>) -> Check<Option<Emission>> {
    let emitters = p.nested_objects("emitter");
    let el = match emitters[..] {
        [] => return Ok(None),
        [e] => e,
        [_, second, ..] => return Err(second.at.error("a shape has at most one emitter")),
    };
    let e = Props::of(el)?;
    if e.plugin != "area" {
        return Err(e.el.at.error(format!(
            "a shape's emitter must be `area`, got `{}`",
            e.plugin
        )));
    }
    let le = e.color("radiance")?.unwrap_or(Rgb::WHITE);
    if le.0.min_element() < 0.0 {
        return Err(e.at("radiance").error("`radiance` must not be negative"));
    }
    e.finish(&["radiance"], &[], &mut ctx.warnings)?;
    Ok(Some(Emission {
        le,
        two_sided: false,
    }))
}
