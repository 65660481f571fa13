//! Two-sided adapter (Mitsuba 3 `twosided`): the front BSDF for wo.z > 0, the back BSDF mirrored
//! through the surface for wo.z < 0 (z components negated on the way in and out), so a one-sided
//! child is seen from both sides. With a single child Mitsuba uses it for both sides: build that
//! case with [`super::Bsdf::two_sided`].

use glam::DVec3;

/// Mirrors a direction through the tangent plane.
pub fn flip(w: DVec3) -> DVec3 {
    DVec3::new(w.x, w.y, -w.z)
}
