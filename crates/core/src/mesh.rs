//! Triangle meshes (Wavefront OBJ, PLY or generated), boxes, and transforms of shapes.

use crate::ply::{PlyError, load_ply};
use crate::shape::Shape;
use glam::{Affine3A, Mat3, Vec2, Vec3};
use std::f32::consts::PI;
use std::path::Path;

/// The most triangles one mesh file may hold: a triangle costs the scene about 150 bytes
/// (its shape, normals, texture coordinates and BVH share), so this bounds one mesh at about
/// 5 GB. A file that claims more (a PLY header can claim anything in a few bytes) is refused
/// before its payload is read.
pub const MAX_TRIANGLES: u64 = 1 << 25;

/// Refuses a mesh of more than [`MAX_TRIANGLES`] triangles, saying how many it has.
pub fn check_triangle_count(triangles: u64) -> Result<(), String> {
    if triangles > MAX_TRIANGLES {
        Err(format!(
            "{triangles} triangles; a mesh may have at most {MAX_TRIANGLES}"
        ))
    } else {
        Ok(())
    }
}

/// Checks that every index of the faces, lines and points of an OBJ file names an element
/// it has: from 1 to the number of positions, texture coordinates or normals in the file,
/// or, if negative, back at most as many as precede the line. tobj (4.0.5) takes indices
/// unchecked: one that reaches before the start of the file wraps to a huge number, whose
/// product with the element size overflows (a panic, or a wrong vertex in a release build).
fn check_obj_indices(source: &str) -> Result<(), String> {
    const KINDS: [&str; 3] = ["v", "vt", "vn"];
    const NAMES: [&str; 3] = ["vertex", "texture coordinate", "normal"];
    let kind = |word: Option<&str>| KINDS.iter().position(|k| word == Some(*k));
    let mut totals = [0usize; 3];
    for line in source.lines() {
        if let Some(k) = kind(line.split_whitespace().next()) {
            totals[k] += 1;
        }
    }
    let mut before = [0usize; 3];
    for (n, line) in source.lines().enumerate() {
        let mut words = line.split_whitespace();
        let first = words.next();
        if let Some(k) = kind(first) {
            before[k] += 1;
            continue;
        }
        if !matches!(first, Some("f" | "l" | "p")) {
            continue;
        }
        for word in words {
            for (k, part) in word.split('/').enumerate().take(3) {
                let Ok(x) = part.parse::<i64>() else {
                    continue; // empty (`1//3`) or not a number: tobj reports the latter
                };
                let ok = if x < 0 {
                    x.unsigned_abs() <= before[k] as u64
                } else {
                    x >= 1 && x as u64 <= totals[k] as u64
                };
                if !ok {
                    return Err(format!(
                        "line {}: `{word}` names {} {x}, but the file has {} (indices count from 1, negative ones back from the line)",
                        n + 1,
                        NAMES[k],
                        totals[k]
                    ));
                }
            }
        }
    }
    Ok(())
}

/// An indexed triangle mesh with optional per-vertex normals.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TriangleMesh {
    /// Vertex positions.
    pub positions: Vec<Vec3>,
    /// Per-vertex shading normals: empty, or one per position.
    pub normals: Vec<Vec3>,
    /// Per-vertex texture coordinates: empty, or one per position.
    pub uvs: Vec<Vec2>,
    /// Vertex indices of each triangle, counter-clockwise seen from the front.
    pub indices: Vec<[u32; 3]>,
}

/// Why an OBJ file could not be used.
#[derive(Debug, thiserror::Error)]
pub enum MeshError {
    /// `tobj` could not read or parse the file.
    #[error("cannot load OBJ file {path}: {source}")]
    Load {
        /// The file.
        path: String,
        /// The parser's reason.
        source: tobj::LoadError,
    },
    /// The file parsed but holds no triangles.
    #[error("OBJ file {path} contains no triangles")]
    Empty {
        /// The file.
        path: String,
    },
    /// The file parsed, but its mesh is not one this renderer can use.
    #[error("OBJ file {path}: {reason}")]
    Invalid {
        /// The file.
        path: String,
        /// What is wrong ([`TriangleMesh::check`]).
        reason: String,
    },
    /// A PLY file could not be used.
    #[error(transparent)]
    Ply(#[from] PlyError),
}

impl TriangleMesh {
    /// Loads a mesh file: PLY if its name ends in `.ply`, else Wavefront OBJ.
    pub fn load(path: &Path) -> Result<Self, MeshError> {
        if path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("ply"))
        {
            Ok(load_ply(path)?)
        } else {
            Self::load_obj(path)
        }
    }

    /// Loads every model of an OBJ file into one mesh (faces are triangulated).
    pub fn load_obj(path: &Path) -> Result<Self, MeshError> {
        let opts = tobj::LoadOptions {
            triangulate: true,
            single_index: true,
            ..Default::default()
        };
        if let Ok(bytes) = std::fs::read(path) {
            check_obj_indices(&String::from_utf8_lossy(&bytes)).map_err(|reason| {
                MeshError::Invalid {
                    path: path.display().to_string(),
                    reason,
                }
            })?;
        }
        let (models, _) = tobj::load_obj(path, &opts).map_err(|source| MeshError::Load {
            path: path.display().to_string(),
            source,
        })?;
        let mut mesh = TriangleMesh::default();
        let mut all_have_normals = true;
        let mut all_have_uvs = true;
        for m in &models {
            let base = mesh.positions.len() as u32;
            let m = &m.mesh;
            mesh.positions.extend(
                m.positions
                    .chunks_exact(3)
                    .map(|p| Vec3::new(p[0], p[1], p[2])),
            );
            if m.normals.len() == m.positions.len() {
                mesh.normals.extend(
                    m.normals
                        .chunks_exact(3)
                        .map(|n| Vec3::new(n[0], n[1], n[2])),
                );
            } else {
                all_have_normals = false;
            }
            if m.texcoords.len() * 3 == m.positions.len() * 2 {
                mesh.uvs
                    .extend(m.texcoords.chunks_exact(2).map(|t| Vec2::new(t[0], t[1])));
            } else {
                all_have_uvs = false;
            }
            mesh.indices.extend(
                m.indices
                    .chunks_exact(3)
                    .map(|t| [base + t[0], base + t[1], base + t[2]]),
            );
        }
        if !all_have_normals {
            mesh.normals.clear();
        }
        if !all_have_uvs {
            mesh.uvs.clear();
        }
        if mesh.indices.is_empty() {
            return Err(MeshError::Empty {
                path: path.display().to_string(),
            });
        }
        mesh.check().map_err(|reason| MeshError::Invalid {
            path: path.display().to_string(),
            reason,
        })?;
        Ok(mesh)
    }

    /// Checks a mesh read from a file before it is used: at most [`MAX_TRIANGLES`]
    /// triangles, every index naming a vertex, normals and texture coordinates absent or
    /// one per vertex, every number finite. `Err` says what is wrong and where (the first
    /// offending triangle or vertex), so that a malformed file is an error rather than a
    /// panic or a non-finite bounding box.
    pub fn check(&self) -> Result<(), String> {
        check_triangle_count(self.indices.len() as u64)?;
        let n = self.positions.len();
        if let Some((i, t)) = self
            .indices
            .iter()
            .enumerate()
            .find(|(_, t)| t.iter().any(|&k| k as usize >= n))
        {
            return Err(format!(
                "triangle {i} names vertices {t:?}, but there are {n}"
            ));
        }
        for (what, len) in [
            ("normals", self.normals.len()),
            ("texture coordinates", self.uvs.len()),
        ] {
            if len != 0 && len != n {
                return Err(format!("{len} {what} for {n} vertices"));
            }
        }
        let finite = |what: &str, bad: Option<usize>| match bad {
            Some(i) => Err(format!("vertex {i} has a non-finite {what}")),
            None => Ok(()),
        };
        finite(
            "position",
            self.positions.iter().position(|p| !p.is_finite()),
        )?;
        finite("normal", self.normals.iter().position(|n| !n.is_finite()))?;
        finite(
            "texture coordinate",
            self.uvs.iter().position(|t| !t.is_finite()),
        )
    }

    /// A unit sphere tessellated into `rings` x `segments` quads (two triangles each), with
    /// radial bumps of relative height `bumps` (0 for a smooth sphere) and smooth normals.
    ///
    /// Used for benchmarks: `uv_sphere(256, 256, 0.05)` has 130k triangles.
    pub fn uv_sphere(rings: u32, segments: u32, bumps: f32) -> Self {
        let mut mesh = TriangleMesh::default();
        for r in 0..=rings {
            let theta = PI * r as f32 / rings as f32;
            for s in 0..=segments {
                let phi = 2.0 * PI * s as f32 / segments as f32;
                let n = Vec3::new(
                    theta.sin() * phi.cos(),
                    theta.cos(),
                    theta.sin() * phi.sin(),
                );
                let h = 1.0 + bumps * (7.0 * theta).sin() * (11.0 * phi).sin();
                mesh.positions.push(n * h);
                mesh.normals.push(n);
            }
        }
        let row = segments + 1;
        for r in 0..rings {
            for s in 0..segments {
                let (a, b) = (r * row + s, r * row + s + 1);
                let (c, d) = (a + row, b + row);
                if r != 0 {
                    mesh.indices.push([a, b, c]);
                }
                if r != rings - 1 {
                    mesh.indices.push([b, d, c]);
                }
            }
        }
        mesh
    }

    /// The mesh with smooth vertex normals if it has none, as Mitsuba computes them: at each
    /// vertex, the mean of its triangles' normals weighted by the triangle's angle there.
    /// Vertices of degenerate triangles only may keep a zero normal (shading then falls back
    /// to the geometric normal).
    pub fn with_vertex_normals(mut self) -> Self {
        if !self.normals.is_empty() {
            return self;
        }
        let mut normals = vec![Vec3::ZERO; self.positions.len()];
        for &[a, b, c] in &self.indices {
            let p = [a, b, c].map(|i| self.positions[i as usize]);
            let n = (p[1] - p[0]).cross(p[2] - p[0]).normalize_or_zero();
            for k in 0..3 {
                let (e1, e2) = (p[(k + 1) % 3] - p[k], p[(k + 2) % 3] - p[k]);
                let angle = e1.angle_between(e2);
                if angle.is_finite() {
                    normals[[a, b, c][k] as usize] += n * angle;
                }
            }
        }
        self.normals = normals.into_iter().map(Vec3::normalize_or_zero).collect();
        self
    }

    /// The mesh with its front side turned: windings reversed, normals negated.
    pub fn flipped(mut self) -> Self {
        for t in &mut self.indices {
            t.swap(1, 2);
        }
        for n in &mut self.normals {
            *n = -*n;
        }
        self
    }

    /// The mesh with `t` applied to positions (and its inverse transpose to normals).
    pub fn transformed(&self, t: &Affine3A) -> Self {
        let normal_matrix = Mat3::from(t.matrix3).inverse().transpose();
        let flip = t.matrix3.determinant() < 0.0;
        TriangleMesh {
            positions: self
                .positions
                .iter()
                .map(|p| t.transform_point3(*p))
                .collect(),
            normals: self
                .normals
                .iter()
                .map(|n| (normal_matrix * *n).normalize_or_zero())
                .collect(),
            uvs: self.uvs.clone(),
            indices: self
                .indices
                .iter()
                .map(|&[a, b, c]| if flip { [a, c, b] } else { [a, b, c] })
                .collect(),
        }
    }

    /// Each triangle's three texture coordinates (if the mesh has them), in the order of
    /// [`TriangleMesh::triangles`].
    pub fn triangle_uvs(&self) -> impl Iterator<Item = Option<[Vec2; 3]>> + '_ {
        self.indices
            .iter()
            .map(|t| (!self.uvs.is_empty()).then(|| t.map(|i| self.uvs[i as usize])))
    }

    /// The triangles as shapes, with each triangle's three vertex normals (if any).
    pub fn triangles(&self) -> impl Iterator<Item = (Shape, Option<[Vec3; 3]>)> + '_ {
        self.indices.iter().map(|&[a, b, c]| {
            let (pa, pb, pc) = (
                self.positions[a as usize],
                self.positions[b as usize],
                self.positions[c as usize],
            );
            let normals = (!self.normals.is_empty()).then(|| {
                [
                    self.normals[a as usize],
                    self.normals[b as usize],
                    self.normals[c as usize],
                ]
            });
            (
                Shape::Triangle {
                    p0: pa,
                    e1: pb - pa,
                    e2: pc - pa,
                },
                normals,
            )
        })
    }
}

/// The six faces of the cube `[-1, 1]^3` as parallelograms with outward normals.
pub fn unit_cube_faces() -> [Shape; 6] {
    let face = |p0: [f32; 3], e1: [f32; 3], e2: [f32; 3]| Shape::Parallelogram {
        p0: Vec3::from(p0),
        e1: Vec3::from(e1),
        e2: Vec3::from(e2),
    };
    [
        face([1.0, -1.0, -1.0], [0.0, 2.0, 0.0], [0.0, 0.0, 2.0]),
        face([-1.0, -1.0, -1.0], [0.0, 0.0, 2.0], [0.0, 2.0, 0.0]),
        face([-1.0, 1.0, -1.0], [0.0, 0.0, 2.0], [2.0, 0.0, 0.0]),
        face([-1.0, -1.0, -1.0], [2.0, 0.0, 0.0], [0.0, 0.0, 2.0]),
        face([-1.0, -1.0, 1.0], [2.0, 0.0, 0.0], [0.0, 2.0, 0.0]),
        face([-1.0, -1.0, -1.0], [0.0, 2.0, 0.0], [2.0, 0.0, 0.0]),
    ]
}

/// Why a transform cannot be applied to a shape.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum TransformError {
    /// Spheres stay spheres only under rotation, translation and uniform scale.
    #[error("a sphere can only be transformed by rotation, translation and uniform scale")]
    NonUniformSphere,
    /// The transform collapses the shape (zero determinant).
    #[error("the transform is singular (it flattens the shape)")]
    Singular,
}

/// `shape` mapped by the affine transform `t`, keeping its front side.
pub fn transform_shape(shape: &Shape, t: &Affine3A) -> Result<Shape, TransformError> {
    // In f64: the determinant of a uniform scale by 1e14 (1e42) or 1e-15 (1e-45) is not a
    // normal f32, though the transform is fine.
    let det = glam::DMat3::from_cols(
        t.matrix3.x_axis.as_dvec3(),
        t.matrix3.y_axis.as_dvec3(),
        t.matrix3.z_axis.as_dvec3(),
    )
    .determinant();
    if det == 0.0 || !det.is_finite() {
        return Err(TransformError::Singular);
    }
    let v = |e: Vec3| t.transform_vector3(e);
    Ok(match *shape {
        Shape::Triangle { p0, e1, e2 } | Shape::Parallelogram { p0, e1, e2 } => {
            let (p0, mut e1, mut e2) = (t.transform_point3(p0), v(e1), v(e2));
            if det < 0.0 {
                std::mem::swap(&mut e1, &mut e2);
            }
            match shape {
                Shape::Triangle { .. } => Shape::Triangle { p0, e1, e2 },
                _ => Shape::Parallelogram { p0, e1, e2 },
            }
        }
        Shape::Sphere { center, radius } => {
            let (sx, sy, sz) = (
                v(Vec3::X).length(),
                v(Vec3::Y).length(),
                v(Vec3::Z).length(),
            );
            let orthogonal = v(Vec3::X).dot(v(Vec3::Y)).abs() <= 1e-5 * sx * sy
                && v(Vec3::Y).dot(v(Vec3::Z)).abs() <= 1e-5 * sy * sz;
            if !orthogonal || (sx - sy).abs() > 1e-5 * sx || (sx - sz).abs() > 1e-5 * sx {
                return Err(TransformError::NonUniformSphere);
            }
            Shape::Sphere {
                center: t.transform_point3(center),
                radius: radius * sx,
            }
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cube_faces_point_outwards() {
        for f in unit_cube_faces() {
            if let Shape::Parallelogram { p0, e1, e2 } = f {
                let c = p0 + 0.5 * (e1 + e2);
                assert!(e1.cross(e2).normalize().dot(c) > 0.99);
            }
        }
    }

    /// A square of two triangles folded along its diagonal gets, at the fold, the
    /// angle-weighted mean of both faces' normals; flipping negates them and the windings.
    #[test]
    fn vertex_normals_weigh_faces_by_angle() {
        let mesh = TriangleMesh {
            positions: vec![
                Vec3::ZERO,
                Vec3::X,
                Vec3::new(1.0, 1.0, 0.0),
                Vec3::new(0.0, 1.0, 1.0),
            ],
            normals: Vec::new(),
            uvs: Vec::new(),
            indices: vec![[0, 1, 2], [0, 2, 3]],
        }
        .with_vertex_normals();
        assert_eq!(mesh.normals[1], Vec3::Z);
        let n3 = Vec3::new(1.0, -1.0, 1.0).normalize();
        assert!(
            (mesh.normals[3] - n3).length() < 1e-6,
            "{}",
            mesh.normals[3]
        );
        // At vertex 0 both faces meet at 45 and 60 degrees (approximately): a mix of both.
        assert!(mesh.normals[0].z > n3.z && mesh.normals[0].x > 0.0);
        let flipped = mesh.clone().flipped();
        assert_eq!(flipped.indices, [[0, 2, 1], [0, 3, 2]]);
        assert_eq!(flipped.normals[1], -Vec3::Z);
    }

    #[test]
    fn generated_sphere_is_large_and_closed_ish() {
        let m = TriangleMesh::uv_sphere(256, 256, 0.05);
        assert!(m.indices.len() >= 100_000);
        assert_eq!(m.normals.len(), m.positions.len());
    }

    #[test]
    fn mirrored_transform_keeps_front_side() {
        let t = Affine3A::from_scale(Vec3::new(-1.0, 1.0, 1.0));
        let s = transform_shape(&unit_cube_faces()[0], &t).unwrap();
        if let Shape::Parallelogram { p0, e1, e2 } = s {
            let c = p0 + 0.5 * (e1 + e2);
            assert!(e1.cross(e2).normalize().dot(c) > 0.99);
        }
    }
}
