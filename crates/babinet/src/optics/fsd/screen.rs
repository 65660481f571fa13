//! The virtual screen (FSD Fig. 3): the plane through the hit point O orthogonal to the
//! propagation direction ẑ, with a right-handed frame (x̂, ŷ, ẑ).
//!
//! Directions map to the screen by their *direction sines*: ξ = (ω·x̂, ω·ŷ), the exact
//! far-field Fourier variable of Eq. 1 (docs/fsd.md §4). d²ξ = cos θ dω on the forward
//! hemisphere |ξ| < 1.

use glam::{DVec2, DVec3};

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScreenFrame {
    pub origin: DVec3,
    pub x: DVec3,
    pub y: DVec3,
    /// Propagation direction ẑ (the incident ray's direction).
    pub z: DVec3,
}

impl ScreenFrame {
    /// ẑ = `direction` normalised, ŷ = the normalised part of `up` orthogonal to ẑ, x̂ = ŷ × ẑ
    /// (the CLI's frame). Falls back to an arbitrary ŷ when `up` is parallel to ẑ.
    pub fn new(origin: DVec3, direction: DVec3, up: DVec3) -> Self {
        let z = direction.normalize();
        let y = (up - up.dot(z) * z)
            .try_normalize()
            .unwrap_or_else(|| z.any_orthonormal_vector());
        ScreenFrame {
            origin,
            x: y.cross(z),
            y,
            z,
        }
    }

    /// Screen coordinates q and depth z (positive behind the screen) of a world point.
    #[inline]
    pub fn project(&self, p: DVec3) -> (DVec2, f64) {
        let d = p - self.origin;
        (DVec2::new(d.dot(self.x), d.dot(self.y)), d.dot(self.z))
    }

    /// Direction sines of a world direction and its cos θ = ω·ẑ.
    #[inline]
    pub fn to_sines(&self, w: DVec3) -> (DVec2, f64) {
        (DVec2::new(w.dot(self.x), w.dot(self.y)), w.dot(self.z))
    }

    /// World direction for direction sines |ξ| < 1 on the forward hemisphere.
    #[inline]
    pub fn from_sines(&self, xi: DVec2) -> DVec3 {
        let cz = (1.0 - xi.length_squared()).max(0.0).sqrt();
        self.x * xi.x + self.y * xi.y + self.z * cz
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn right_handed_and_round_trips() {
        let f = ScreenFrame::new(
            DVec3::new(1.0, 2.0, 3.0),
            DVec3::new(0.2, -1.0, 0.3),
            DVec3::Z,
        );
        assert!((f.x.cross(f.y) - f.z).length() < 1e-12);
        assert!(f.y.dot(DVec3::Z) > 0.0);
        let w = DVec3::new(0.3, -0.8, 0.2).normalize();
        let w = if w.dot(f.z) < 0.0 { -w } else { w };
        let (xi, c) = f.to_sines(w);
        assert!((f.from_sines(xi) - w).length() < 1e-12 && c > 0.0);
        let (q, z) = f.project(f.origin + 2.0 * f.x - f.y + 0.5 * f.z);
        assert!((q - DVec2::new(2.0, -1.0)).length() < 1e-12 && (z - 0.5).abs() < 1e-12);
    }
}
