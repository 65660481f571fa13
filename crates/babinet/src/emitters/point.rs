//! Isotropic point light (Mitsuba 3 `point`): intensity I [W sr⁻¹ (per unit wavelength)].

use super::{EmissionSample, EmitterSample};
use crate::math::warp;
use glam::{DVec2, DVec3};
use std::f64::consts::PI;

/// Incident irradiance at `reference` is I/r² along the unit direction toward the light.
pub fn sample_direct(position: DVec3, intensity: f64, reference: DVec3) -> Option<EmitterSample> {
    let d = position - reference;
    let dist2 = d.length_squared();
    if dist2 <= 0.0 || !dist2.is_finite() {
        return None;
    }
    let dist = dist2.sqrt();
    Some(EmitterSample {
        p: position,
        wi: d / dist,
        dist,
        value: intensity / dist2,
        pdf: 1.0,
        delta: true,
    })
}

/// Emitted ray: uniform direction on the sphere, pdf 1/(4π); weight I/pdf = 4πI = Φ.
pub fn sample_emission(position: DVec3, intensity: f64, u_dir: DVec2) -> EmissionSample {
    let direction = warp::square_to_uniform_sphere(u_dir);
    EmissionSample {
        origin: position,
        direction,
        normal: DVec3::ZERO,
        pdf_pos: 1.0,
        pdf_dir: warp::UNIFORM_SPHERE_PDF,
        delta_pos: true,
        delta_dir: false,
        weight: intensity / warp::UNIFORM_SPHERE_PDF,
    }
}

/// Radiant power Φ = ∮ I dω = 4πI.
pub fn power(intensity: f64) -> f64 {
    4.0 * PI * intensity
}
