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

    /// The frame for a unit `z` (a normalised ray direction) from glam's branch-free
    /// orthonormal pair (Duff et al. 2017, "Building an Orthonormal Basis, Revisited": one
    /// division, no square root): x̂ × ŷ = ẑ. The FSD BSDF does not depend on the screen's
    /// rotation about ẑ, and a render builds a frame at every hit that asks for FSD (before,
    /// two normalisations were 3 % of a Fig. 8 render).
    pub fn from_unit_direction(origin: DVec3, z: DVec3) -> Self {
        let (x, y) = z.any_orthonormal_pair();
        ScreenFrame { origin, x, y, z }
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

    #[test]
    fn frames_from_unit_directions_are_right_handed_and_orthonormal() {
        // Directions all over the sphere, the poles and the z = 0 seam of the basis included.
        let mut dirs = vec![DVec3::Z, DVec3::NEG_Z, DVec3::X, DVec3::NEG_Y];
        for i in 0..2000 {
            let (u, v) = (
                (i as f64 + 0.5) / 2000.0,
                (i as f64 * 0.618_033_988_75).fract(),
            );
            let (c, phi) = (1.0 - 2.0 * u, 2.0 * std::f64::consts::PI * v);
            let s = (1.0 - c * c).sqrt();
            dirs.push(DVec3::new(s * phi.cos(), s * phi.sin(), c));
        }
        dirs.push(DVec3::new(1.0, 0.0, -1e-300).normalize());
        for z in dirs {
            let f = ScreenFrame::from_unit_direction(DVec3::ONE, z);
            assert_eq!(f.z, z);
            for (a, b) in [(f.x, f.y), (f.y, f.z), (f.z, f.x)] {
                assert!(a.dot(b).abs() < 1e-15, "{z}");
            }
            assert!((f.x.length() - 1.0).abs() < 1e-15 && (f.y.length() - 1.0).abs() < 1e-15);
            assert!((f.x.cross(f.y) - f.z).length() < 1e-15, "{z}: left-handed");
        }
    }
}
