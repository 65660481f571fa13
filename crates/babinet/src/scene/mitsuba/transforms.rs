//! `<transform name="…">` blocks: `translate`, `rotate`, `scale`, `matrix`, `lookat`, applied in
//! document order, each left-multiplying the accumulated matrix (Mitsuba 3 `xml.cpp`), so the first
//! operation written is applied to the object first.

use super::element::Element;
use super::properties::xyz;
use super::values;
use crate::error::Result;
use crate::geometry::Transform;
use glam::{DMat4, DVec3};

pub(crate) fn parse_transform(el: &Element) -> Result<Transform> {
    let mut acc = Transform::IDENTITY;
    for op in &el.children {
        let t = parse_op(op)?;
        if !op.children.is_empty() {
            return Err(op.err("transform operations have no children"));
        }
        acc = t.then_after(&acc);
    }
    if !(acc.matrix.is_finite() && acc.inverse.is_finite()) {
        return Err(el.err("the transform is not finite"));
    }
    Ok(acc)
}

fn parse_op(op: &Element) -> Result<Transform> {
    match op.tag.as_str() {
        "translate" => Ok(Transform::translate(xyz(op, 0.0)?)),
        "scale" => {
            let s = xyz(op, 1.0)?;
            Transform::scale(s).ok_or_else(|| {
                op.err(format!(
                    "scale ({:e}, {:e}, {:e}) has no usable inverse: a factor is zero, or the \
                     factors' product is not finite or below 1e-300",
                    s.x, s.y, s.z
                ))
            })
        }
        "rotate" => {
            let angle = op.ok(values::float(op.required("angle")?))?;
            let axis = xyz(op, 0.0)?;
            Transform::rotate(axis, angle).ok_or_else(|| op.err("rotation axis must be non-zero"))
        }
        "matrix" => {
            op.check_attrs(&["value"], &["value"])?;
            let v = op.ok(values::floats(op.required("value")?))?;
            // Row-major in the file; glam matrices are built from columns.
            // Row-major: the last row must be (0 0 0 1) — a projective matrix would map points
            // through a division babinet's transforms do not make (and rendered black).
            if v.len() == 16 && v[12..] != [0.0, 0.0, 0.0, 1.0] {
                return Err(op.err(format!(
                    "the last row ({} {} {} {}) must be 0 0 0 1: only affine transforms are \
                     supported",
                    v[12], v[13], v[14], v[15]
                )));
            }
            let m = match v.len() {
                16 => DMat4::from_cols_array(&[
                    v[0], v[4], v[8], v[12], v[1], v[5], v[9], v[13], v[2], v[6], v[10], v[14], v[3], v[7], v[11], v[15],
                ]),
                9 => DMat4::from_cols_array(&[
                    v[0], v[3], v[6], 0.0, v[1], v[4], v[7], 0.0, v[2], v[5], v[8], 0.0, 0.0, 0.0, 0.0, 1.0,
                ]),
                n => return Err(op.err(format!("<matrix> needs 16 (or 9) values, found {n}"))),
            };
            Transform::from_matrix(m).ok_or_else(|| {
                op.err("singular matrix (its determinant is not finite or below 1e-300)")
            })
        }
        "lookat" => {
            op.check_attrs(&["origin", "target", "up"], &["origin", "target"])?;
            let origin = op.ok(values::vec3(op.required("origin")?))?;
            let target = op.ok(values::vec3(op.required("target")?))?;
            let d = target - origin;
            if !d.is_finite() {
                return Err(op.err("origin and target are too far apart: their difference overflows"));
            }
            let dir = d.try_normalize().ok_or_else(|| op.err("origin and target coincide"))?;
            let up = match op.attr("up") {
                Some(u) => op.ok(values::vec3(u))?,
                None => coordinate_system(dir).0,
            };
            let up = if up == DVec3::ZERO { coordinate_system(dir).0 } else { up };
            Transform::look_at(origin, target, up).ok_or_else(|| op.err("'up' is parallel to the viewing direction"))
        }
        other => Err(op.err(format!(
            "<{other}> cannot appear in a <transform> (expected translate, rotate, scale, matrix or lookat)"
        ))),
    }
}

/// Two unit vectors completing `n` to an orthonormal basis — Duff et al., "Building an Orthonormal
/// Basis, Revisited" (JCGT 2017), the construction Mitsuba's `coordinate_system` uses; its first
/// vector is Mitsuba's implicit `up` for a `<lookat>` without one.
fn coordinate_system(n: DVec3) -> (DVec3, DVec3) {
    let sign = 1f64.copysign(n.z);
    let a = -1.0 / (sign + n.z);
    let b = n.x * n.y * a;
    (
        DVec3::new(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x),
        DVec3::new(b, sign + n.y * n.y * a, -n.y),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn coordinate_system_is_orthonormal() {
        for n in [
            DVec3::X,
            DVec3::NEG_Z,
            DVec3::new(0.3, -0.4, 0.2).normalize(),
            DVec3::new(-1e-9, 1.0, 0.0).normalize(),
        ] {
            let (s, t) = coordinate_system(n);
            assert!((s.length() - 1.0).abs() < 1e-12 && (t.length() - 1.0).abs() < 1e-12);
            assert!(s.dot(t).abs() < 1e-12 && s.dot(n).abs() < 1e-12 && t.dot(n).abs() < 1e-12);
            assert!((s.cross(t) - n).length() < 1e-12, "right-handed");
        }
    }
}
