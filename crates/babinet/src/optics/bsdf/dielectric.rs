//! Smooth dielectric interface (Mitsuba 3 `dielectric`): specular reflection and refraction,
//! chosen in proportion to the Fresnel reflectance R and transmittance T = 1 − R.

use super::{conductor::reflect, fresnel, BsdfSample, TransportMode};
use glam::DVec3;

/// Snell refraction of `wo` (local frame, z = normal) given the signed cosine of the refracted
/// direction and the ratio η_ti = n_i/n_t: w_t = −η_ti (wo_x, wo_y) + cos θ_t z.
pub fn refract(wo: DVec3, cos_theta_t: f64, eta_ti: f64) -> DVec3 {
    DVec3::new(-eta_ti * wo.x, -eta_ti * wo.y, cos_theta_t)
}

/// Transport parameters of one dielectric interface (factors already evaluated at λ).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dielectric {
    /// η = int_ior / ext_ior.
    pub eta: f64,
    pub specular_reflectance: f64,
    pub specular_transmittance: f64,
}

impl Dielectric {
    /// Samples reflection with probability R and refraction with probability T (Mitsuba 3 with
    /// both lobes enabled). `wo.z < 0` means `wo` is inside (on the int_ior side).
    ///
    /// Weights (pdf = discrete lobe probability):
    /// - reflection: R / R · specular_reflectance;
    /// - refraction: T / T · specular_transmittance · s, where s is the radiance scaling of the
    ///   refracted solid angle. Radiance L/n² is invariant along a ray (Veach 1997, §5.2), so a
    ///   camera path crossing from n_i to n_t carries L_i = L_t (n_i/n_t)² = L_t η_ti²: s = η_ti²
    ///   for [`TransportMode::Radiance`]. Importance is not scaled (s = 1 for
    ///   [`TransportMode::Importance`]): the adjoint BSDF of a refraction lacks the η² factor
    ///   (Veach 1997, §5.2, Eq. 5.12), which is what a light tracer needs.
    pub fn sample(&self, wo: DVec3, u_lobe: f64, mode: TransportMode) -> Option<BsdfSample> {
        if wo.z == 0.0 || !self.eta.is_finite() || self.eta <= 0.0 {
            return None;
        }
        let f = fresnel::dielectric(wo.z, self.eta);
        if u_lobe < f.r {
            return Some(BsdfSample {
                wi: reflect(wo),
                weight: self.specular_reflectance,
                pdf: f.r,
                delta: true,
            });
        }
        let t = 1.0 - f.r;
        if t <= 0.0 {
            return None;
        }
        let scale = match mode {
            TransportMode::Radiance => f.eta_ti * f.eta_ti,
            TransportMode::Importance => 1.0,
        };
        let wi = refract(wo, f.cos_theta_t, f.eta_ti);
        Some(BsdfSample {
            wi,
            weight: self.specular_transmittance * scale,
            pdf: t,
            delta: true,
        })
    }
}
