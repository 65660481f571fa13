//! Lambertian reflector (Mitsuba 3 `diffuse`): f = ρ/π on the front side only.

use super::BsdfSample;
use crate::math::warp;
use glam::{DVec2, DVec3};
use std::f64::consts::FRAC_1_PI;

/// Mitsuba 3's diffuse BSDF is one-sided: nothing when either direction is below the surface.
fn active(wo: DVec3, wi: DVec3) -> bool {
    wo.z > 0.0 && wi.z > 0.0
}

/// f·cos θ_i = ρ cos θ_i / π.
pub fn eval(rho: f64, wo: DVec3, wi: DVec3) -> f64 {
    if active(wo, wi) {
        rho * FRAC_1_PI * wi.z
    } else {
        0.0
    }
}

/// Cosine-weighted density cos θ_i / π (zero when `eval` is zero).
pub fn pdf(wo: DVec3, wi: DVec3) -> f64 {
    if active(wo, wi) {
        warp::cosine_hemisphere_pdf(wi.z)
    } else {
        0.0
    }
}

/// Cosine sampling: the weight f cos/pdf is exactly ρ.
pub fn sample(rho: f64, wo: DVec3, u: DVec2) -> Option<BsdfSample> {
    if wo.z <= 0.0 {
        return None;
    }
    let wi = warp::square_to_cosine_hemisphere(u);
    let pdf = warp::cosine_hemisphere_pdf(wi.z);
    if pdf <= 0.0 {
        return None;
    }
    Some(BsdfSample {
        wi,
        weight: rho,
        pdf,
        delta: false,
    })
}
