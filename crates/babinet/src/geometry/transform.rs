//! Affine transforms (4×4, f64) with cached inverse, in Mitsuba 3's conventions.

use glam::{DMat4, DVec3, DVec4};

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transform {
    pub matrix: DMat4,
    pub inverse: DMat4,
}

impl Default for Transform {
    fn default() -> Self {
        Self::IDENTITY
    }
}

impl Transform {
    pub const IDENTITY: Transform = Transform {
        matrix: DMat4::IDENTITY,
        inverse: DMat4::IDENTITY,
    };

    /// From a matrix; `None` if it is singular or not finite.
    pub fn from_matrix(m: DMat4) -> Option<Self> {
        let det = m.determinant();
        if !det.is_finite() || det.abs() < 1e-300 {
            return None;
        }
        Some(Transform {
            matrix: m,
            inverse: m.inverse(),
        })
    }

    pub fn translate(v: DVec3) -> Self {
        Transform {
            matrix: DMat4::from_translation(v),
            inverse: DMat4::from_translation(-v),
        }
    }

    /// Non-uniform scale; `None` if a factor is zero.
    pub fn scale(v: DVec3) -> Option<Self> {
        Self::from_matrix(DMat4::from_scale(v))
    }

    /// Right-handed rotation by `angle_deg` degrees about `axis` (Mitsuba `<rotate>`).
    pub fn rotate(axis: DVec3, angle_deg: f64) -> Option<Self> {
        let a = axis.try_normalize()?;
        let m = DMat4::from_axis_angle(a, angle_deg.to_radians());
        Some(Transform {
            matrix: m,
            inverse: m.transpose(),
        })
    }

    /// Mitsuba's `<lookat>`: local +z toward `target`, local +y toward `up`, local +x = up × dir
    /// ("left" in image space). Returns `None` when `up` is parallel to the view direction.
    pub fn look_at(origin: DVec3, target: DVec3, up: DVec3) -> Option<Self> {
        let dir = (target - origin).try_normalize()?;
        let left = up.cross(dir).try_normalize()?;
        let new_up = dir.cross(left);
        let m = DMat4::from_cols(
            left.extend(0.0),
            new_up.extend(0.0),
            dir.extend(0.0),
            origin.extend(1.0),
        );
        Self::from_matrix(m)
    }

    /// `self ∘ other`: apply `other` first, then `self`.
    pub fn then_after(&self, other: &Transform) -> Transform {
        Transform {
            matrix: self.matrix * other.matrix,
            inverse: other.inverse * self.inverse,
        }
    }

    /// `other ∘ self`: apply `self` first, then `other` (how nested XML transform ops accumulate).
    pub fn followed_by(&self, other: &Transform) -> Transform {
        other.then_after(self)
    }

    pub fn point(&self, p: DVec3) -> DVec3 {
        let r = self.matrix * DVec4::new(p.x, p.y, p.z, 1.0);
        r.truncate() / r.w
    }

    pub fn vector(&self, v: DVec3) -> DVec3 {
        self.matrix.transform_vector3(v)
    }

    /// Normals transform with the inverse transpose.
    pub fn normal(&self, n: DVec3) -> DVec3 {
        self.inverse.transpose().transform_vector3(n)
    }

    /// True if the transform flips orientation (negative determinant): triangle winding reverses.
    pub fn flips_handedness(&self) -> bool {
        self.matrix.determinant() < 0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rotate_is_right_handed() {
        let r = Transform::rotate(DVec3::Z, 90.0).unwrap();
        assert!((r.vector(DVec3::X) - DVec3::Y).length() < 1e-12);
    }

    #[test]
    fn look_at_axes() {
        let t = Transform::look_at(DVec3::new(0.0, 0.0, 5.0), DVec3::ZERO, DVec3::Y).unwrap();
        assert!((t.vector(DVec3::Z) - DVec3::new(0.0, 0.0, -1.0)).length() < 1e-12);
        assert!((t.vector(DVec3::Y) - DVec3::Y).length() < 1e-12);
        // left = up × dir = Y × (−Z) = −X
        assert!((t.vector(DVec3::X) - DVec3::new(-1.0, 0.0, 0.0)).length() < 1e-12);
        assert!((t.point(DVec3::ZERO) - DVec3::new(0.0, 0.0, 5.0)).length() < 1e-12);
    }

    #[test]
    fn composition_order() {
        let t = Transform::translate(DVec3::X);
        let s = Transform::scale(DVec3::splat(2.0)).unwrap();
        // scale first, then translate
        let st = s.followed_by(&t);
        assert!((st.point(DVec3::ONE) - DVec3::new(3.0, 2.0, 2.0)).length() < 1e-12);
        assert!((st.inverse * st.matrix - DMat4::IDENTITY).abs_diff_eq(DMat4::ZERO, 1e-12));
    }
}
