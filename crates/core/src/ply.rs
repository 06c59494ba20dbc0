//! PLY meshes (ASCII, binary little and big endian) through `ply-rs-bw`: vertex positions
//! (`x`, `y`, `z`), optional normals (`nx`, `ny`, `nz`) and texture coordinates (`u`, `v`,
//! or `s`, `t`, or `texture_u`, `texture_v`, or `texture_s`, `texture_t`), and faces
//! (`vertex_indices` or `vertex_index`) of three or four vertices, quads split into two
//! triangles along their first diagonal. Other elements and properties (colours) are
//! ignored.

use crate::mesh::{TriangleMesh, check_triangle_count};
use glam::{Vec2, Vec3};
use ply_rs_bw::parser::{Parser, Reader};
use ply_rs_bw::ply::{DefaultElement, Ply, Property};
use std::path::Path;

/// Why a PLY file could not be used.
#[derive(Debug, thiserror::Error)]
pub enum PlyError {
    /// The file could not be read or its header or payload is malformed.
    #[error("cannot load PLY file {path}: {reason}")]
    Read {
        /// The file.
        path: String,
        /// The reader's reason.
        reason: String,
    },
    /// The file is well-formed but not a mesh this loader takes.
    #[error("PLY file {path}: {reason}")]
    Invalid {
        /// The file.
        path: String,
        /// What is wrong.
        reason: String,
    },
}

/// Reads the triangle mesh in the PLY file at `path`.
pub fn load_ply(path: &Path) -> Result<TriangleMesh, PlyError> {
    let p = || path.display().to_string();
    let file = std::fs::File::open(path).map_err(|e| PlyError::Read {
        path: p(),
        reason: e.to_string(),
    })?;
    let read = |e: ply_rs_bw::parser::ParseError| PlyError::Read {
        path: p(),
        reason: e.to_string(),
    };
    let invalid = |reason: String| PlyError::Invalid { path: p(), reason };
    let parser = Parser::<DefaultElement>::new();
    let mut reader = Reader::new(std::io::BufReader::new(file));
    let header = parser.read_header(&mut reader).map_err(read)?;
    // Quads count twice: refuse a file that claims too many before reading its faces.
    let claimed = header.elements.get("face").map_or(0, |f| f.count as u64);
    check_triangle_count(claimed.saturating_mul(2))
        .map_err(|e| invalid(format!("its header claims {claimed} faces: {e}")))?;
    let mut ply = Ply::<DefaultElement>::new();
    ply.payload = parser.read_payload(&mut reader, &header).map_err(read)?;
    ply.header = header;
    let vertices = ply
        .payload
        .get("vertex")
        .ok_or_else(|| invalid("no `vertex` element".into()))?;
    let faces = ply
        .payload
        .get("face")
        .ok_or_else(|| invalid("no `face` element".into()))?;
    mesh(vertices, faces).map_err(invalid)
}

/// The mesh of the `vertex` and `face` elements.
fn mesh(vertices: &[DefaultElement], faces: &[DefaultElement]) -> Result<TriangleMesh, String> {
    let mut mesh = TriangleMesh::default();
    let has = |keys: &[&str]| {
        vertices
            .first()
            .is_some_and(|v| keys.iter().all(|k| v.contains_key(*k)))
    };
    let has_normals = has(&["nx", "ny", "nz"]);
    let uv_keys = [
        ["u", "v"],
        ["s", "t"],
        ["texture_u", "texture_v"],
        ["texture_s", "texture_t"],
    ]
    .into_iter()
    .find(|k| has(k));
    for (i, v) in vertices.iter().enumerate() {
        let get = |key: &str| {
            v.get(key)
                .and_then(Property::to_f32_lossy)
                .ok_or_else(|| format!("vertex {i} has no number `{key}`"))
        };
        mesh.positions
            .push(Vec3::new(get("x")?, get("y")?, get("z")?));
        if has_normals {
            mesh.normals
                .push(Vec3::new(get("nx")?, get("ny")?, get("nz")?));
        }
        if let Some([u, v]) = uv_keys {
            mesh.uvs.push(Vec2::new(get(u)?, get(v)?));
        }
    }
    let n = mesh.positions.len() as u32;
    for (i, f) in faces.iter().enumerate() {
        let indices = f
            .get("vertex_indices")
            .or_else(|| f.get("vertex_index"))
            .and_then(Property::to_u32_list)
            .ok_or_else(|| format!("face {i} has no list of non-negative `vertex_indices`"))?;
        if let Some(&bad) = indices.iter().find(|&&k| k >= n) {
            return Err(format!("face {i} names vertex {bad}, but there are {n}"));
        }
        match indices[..] {
            [a, b, c] => mesh.indices.push([a, b, c]),
            [a, b, c, d] => mesh.indices.extend([[a, b, c], [a, c, d]]),
            _ => {
                return Err(format!(
                    "face {i} has {} vertices: only triangles and quads are supported",
                    indices.len()
                ));
            }
        }
    }
    if mesh.indices.is_empty() {
        return Err("the file contains no faces".into());
    }
    mesh.check()?;
    Ok(mesh)
}

#[cfg(test)]
mod tests {
    use super::*;

    const HEADER: &str = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\n\
        property float y\nproperty float z\nproperty float nx\nproperty float ny\n\
        property float nz\nproperty float s\nproperty float t\nelement face 1\n\
        property list uchar int vertex_indices\nend_header\n";
    const VERTICES: [[f32; 8]; 4] = [
        [0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0],
        [1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.5, 0.0],
        [1.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.5, 0.5],
        [0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.5],
    ];

    /// The unit square as one quad, in the given encoding.
    fn quad_file(format: &str) -> Vec<u8> {
        let mut bytes = HEADER.replace("ascii", format).into_bytes();
        let floats = |b: &mut Vec<u8>, x: f32| match format {
            "binary_little_endian" => b.extend(x.to_le_bytes()),
            _ => b.extend(x.to_be_bytes()),
        };
        let ints = |b: &mut Vec<u8>, x: i32| match format {
            "binary_little_endian" => b.extend(x.to_le_bytes()),
            _ => b.extend(x.to_be_bytes()),
        };
        if format == "ascii" {
            for v in VERTICES {
                let line: Vec<String> = v.iter().map(|x| x.to_string()).collect();
                bytes.extend(format!("{}\n", line.join(" ")).bytes());
            }
            bytes.extend(b"4 0 1 2 3\n");
        } else {
            for v in VERTICES {
                v.iter().for_each(|&x| floats(&mut bytes, x));
            }
            bytes.push(4);
            (0..4).for_each(|k| ints(&mut bytes, k));
        }
        bytes
    }

    /// Every encoding gives the same two triangles with their normals and texture
    /// coordinates.
    #[test]
    fn ascii_and_binary_quads_load_alike() {
        let dir = tempfile::tempdir().unwrap();
        for format in ["ascii", "binary_little_endian", "binary_big_endian"] {
            let path = dir.path().join(format!("{format}.ply"));
            std::fs::write(&path, quad_file(format)).unwrap();
            let mesh = load_ply(&path).unwrap_or_else(|e| panic!("{format}: {e}"));
            assert_eq!(mesh.indices, [[0, 1, 2], [0, 2, 3]], "{format}");
            assert_eq!(mesh.positions[2], Vec3::new(1.0, 1.0, 0.0), "{format}");
            assert_eq!(mesh.normals, [Vec3::Z; 4], "{format}");
            assert_eq!(mesh.uvs[2], Vec2::splat(0.5), "{format}");
        }
    }

    /// Bad files are errors naming the file and the problem, never a panic.
    #[test]
    fn malformed_files_are_errors() {
        let dir = tempfile::tempdir().unwrap();
        let ascii = String::from_utf8(quad_file("ascii")).unwrap();
        for (name, text, needle) in [
            (
                "index",
                ascii.replace("4 0 1 2 3", "4 0 1 2 9"),
                "names vertex 9",
            ),
            (
                "pentagon",
                ascii.replace("4 0 1 2 3", "5 0 1 2 3 0"),
                "only triangles and quads",
            ),
            (
                "truncated",
                ascii[..ascii.len() - 8].to_string(),
                "cannot load PLY file",
            ),
            ("garbage", "plx\n".to_string(), "cannot load PLY file"),
        ] {
            let path = dir.path().join(format!("{name}.ply"));
            std::fs::write(&path, text).unwrap();
            let e = load_ply(&path).unwrap_err().to_string();
            assert!(e.contains(needle) && e.contains(name), "{name}: {e}");
        }
    }
}
