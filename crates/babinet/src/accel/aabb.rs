//! Axis-aligned bounding boxes used by the builder (SIMD `Vec3A`: binning is dominated by box
//! unions).

use glam::{Vec3, Vec3A};

/// Closed box `[lo, hi]`; the empty box has `lo = +∞`, `hi = −∞` so that unions need no special case.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aabb {
    pub lo: Vec3A,
    pub hi: Vec3A,
}

impl Default for Aabb {
    fn default() -> Self {
        Self::EMPTY
    }
}

impl Aabb {
    pub const EMPTY: Aabb = Aabb {
        lo: Vec3A::splat(f32::INFINITY),
        hi: Vec3A::splat(f32::NEG_INFINITY),
    };

    pub fn of_triangle(t: &[Vec3; 3]) -> Aabb {
        let (a, b, c) = (Vec3A::from(t[0]), Vec3A::from(t[1]), Vec3A::from(t[2]));
        Aabb {
            lo: a.min(b).min(c),
            hi: a.max(b).max(c),
        }
    }

    pub fn is_empty(&self) -> bool {
        !(self.lo.cmple(self.hi).all())
    }

    pub fn union(self, o: Aabb) -> Aabb {
        Aabb {
            lo: self.lo.min(o.lo),
            hi: self.hi.max(o.hi),
        }
    }

    pub fn grow(&mut self, p: Vec3A) {
        self.lo = self.lo.min(p);
        self.hi = self.hi.max(p);
    }

    /// Half the surface area (the SAH only needs ratios). Computed from half-extents so that boxes
    /// spanning ±3·10³⁸ do not overflow in the subtraction; 0 for empty boxes.
    pub fn half_area(&self) -> f32 {
        if self.is_empty() {
            return 0.0;
        }
        let d = (self.hi * 0.5 - self.lo * 0.5) * 2.0;
        d.x * d.y + d.y * d.z + d.z * d.x
    }
}
