//! Smooth conductor (Mitsuba 3 `conductor`): a mirror weighted by the exact complex Fresnel term.

use super::{fresnel, BsdfSample};
use glam::DVec3;

/// Mirror direction about the local normal z.
pub fn reflect(w: DVec3) -> DVec3 {
    DVec3::new(-w.x, -w.y, w.z)
}

/// Samples the single delta lobe: weight = F(η + iκ, cos θ_o) · specular_reflectance. One-sided
/// like Mitsuba 3 (no reflection from below the surface).
pub fn sample(eta: f64, k: f64, specular_reflectance: f64, wo: DVec3) -> Option<BsdfSample> {
    if wo.z <= 0.0 {
        return None;
    }
    let weight = fresnel::conductor(wo.z, eta, k) * specular_reflectance;
    Some(BsdfSample {
        wi: reflect(wo),
        weight,
        pdf: 1.0,
        delta: true,
    })
}
