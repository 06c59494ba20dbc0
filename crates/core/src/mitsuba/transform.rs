//! `<transform>`: `translate`, `rotate`, `scale`, `matrix` and `lookat`, each left-multiplied
//! onto the transform so far (Mitsuba's order: the first one written is applied first), in
//! double precision; and the checks that turn one into an affine map.

use super::error::{Check, Loc};
use super::props::{numbers, xyz};
use super::tree::Element;
use glam::{Affine3A, DMat4, DVec3, DVec4};

/// The transform of a `<transform>` element.
pub(super) fn transform(el: &Element) -> Check<DMat4> {
    let mut m = DMat4::IDENTITY;
    for op in &el.children {
        m = step(op)? * m;
    }
    Ok(m)
}

/// One operation.
fn step(op: &Element) -> Check<DMat4> {
    let v = |a: [f64; 3]| DVec3::from_array(a);
    match op.tag.as_str() {
        "translate" => {
            op.check_attrs(&["value", "x", "y", "z"], &[])?;
            Ok(DMat4::from_translation(v(xyz(op, 0.0)?)))
        }
        "scale" => {
            op.check_attrs(&["value", "x", "y", "z"], &[])?;
            Ok(DMat4::from_scale(v(xyz(op, 1.0)?)))
        }
        "rotate" => {
            op.check_attrs(&["value", "x", "y", "z", "angle"], &["angle"])?;
            let axis = v(xyz(op, 0.0)?);
            if axis == DVec3::ZERO {
                return Err(op.at.error("the rotation axis must not be zero"));
            }
            let angle = op.attr("angle").expect("checked");
            let degrees = match numbers(&angle.value, &angle.at)?[..] {
                [d] => d,
                _ => return Err(angle.at.error("`angle` is one number (degrees)")),
            };
            Ok(DMat4::from_axis_angle(axis.normalize(), degrees.to_radians()))
        }
        "matrix" => {
            op.check_attrs(&["value"], &["value"])?;
            let a = op.attr("value").expect("checked");
            let m = numbers(&a.value, &a.at)?;
            let n = match m.len() {
                16 => 4,
                9 => 3,
                k => {
                    return Err(a
                        .at
                        .error(format!("a <matrix> has 9 or 16 values, got {k}")));
                }
            };
            // Row-major in the file; glam's matrices are built from columns.
            let mut out = DMat4::IDENTITY;
            for i in 0..n {
                for j in 0..n {
                    out.col_mut(j)[i] = m[i * n + j];
                }
            }
            Ok(out)
        }
        "lookat" => {
            op.check_attrs(&["origin", "target", "up"], &["origin", "target"])?;
            let point = |name: &str| -> Check<DVec3> {
                let a = op.attr(name).expect("checked");
                match numbers(&a.value, &a.at)?[..] {
                    [x, y, z] => Ok(DVec3::new(x, y, z)),
                    _ => Err(a.at.error(format!("`{name}` takes three numbers"))),
                }
            };
            let (origin, target) = (point("origin")?, point("target")?);
            let dir = (target - origin).normalize_or_zero();
            if dir == DVec3::ZERO {
                return Err(op.at.error("`target` must differ from `origin`"));
            }
            let up = match op.attr("up") {
                Some(_) => point("up")?,
                // Mitsuba's choice: the first vector of its `coordinate_system(dir)` (Duff
                // et al.'s frame, which glam's pair is).
                None => dir.any_orthonormal_pair().0,
            };
            let left = up.cross(dir).normalize_or_zero();
            if left == DVec3::ZERO {
                return Err(op
                    .at
                    .error("`up` must not be zero or parallel to `target - origin`"));
            }
            let new_up = dir.cross(left);
            Ok(DMat4::from_cols(
                left.extend(0.0),
                new_up.extend(0.0),
                dir.extend(0.0),
                origin.extend(1.0),
            ))
        }
        tag => Err(op.at.error(format!(
            "<{tag}> is not a transform operation; a <transform> holds <translate>, <rotate>, <scale>, <matrix> and <lookat>"
        ))),
    }
}

/// `m` as an affine map, if its last row is `0 0 0 1` (no projection).
pub(super) fn affine(m: &DMat4, at: &Loc) -> Check<Affine3A> {
    if m.row(3) != DVec4::W {
        return Err(at.error(
            "the transform is projective (its last row is not 0 0 0 1): only affine transforms are supported",
        ));
    }
    Ok(Affine3A::from_mat4(m.as_mat4()))
}
