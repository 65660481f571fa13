//! Spot light (Mitsuba 3 `spot`): a point light whose intensity I·falloff(θ) is restricted to a
//! cone about the local +z axis of `to_world`.
//!
//! Mitsuba 3's profile (src/emitters/spot.cpp, `falloff_curve`): 1 for θ ≤ beam_width, then
//! linear in the angle, (cutoff − θ)/(cutoff − beam_width), down to 0 at θ = cutoff_angle.
//! Mitsuba's default beam_width is ¾ of cutoff_angle (default 20°); the scene loader applies
//! the defaults.

use super::{EmissionSample, EmitterSample};
use crate::geometry::Transform;
use crate::math::warp;
use glam::{DVec2, DVec3};
use std::f64::consts::PI;

/// A spot light's cone, in radians, with `beam ≤ cutoff` enforced.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpotProfile {
    pub cutoff: f64,
    pub beam: f64,
}

impl SpotProfile {
    /// From Mitsuba's parameters in degrees (a beam wider than the cutoff is clamped to it;
    /// Mitsuba asserts instead).
    pub fn from_degrees(cutoff_angle_deg: f64, beam_width_deg: f64) -> Self {
        let cutoff = cutoff_angle_deg.to_radians();
        SpotProfile {
            cutoff,
            beam: beam_width_deg.to_radians().min(cutoff),
        }
    }

    /// Falloff in [0, 1] toward a local direction `d` (need not be unit length).
    pub fn falloff(&self, d: DVec3) -> f64 {
        let len = d.length();
        if len <= 0.0 {
            return 0.0;
        }
        let cos_t = (d.z / len).clamp(-1.0, 1.0);
        if cos_t <= self.cutoff.cos() {
            0.0
        } else if cos_t >= self.beam.cos() || self.cutoff <= self.beam {
            1.0
        } else {
            ((self.cutoff - cos_t.acos()) / (self.cutoff - self.beam)).clamp(0.0, 1.0)
        }
    }

    /// ∮ falloff dω = 2π ∫₀^c falloff(θ) sin θ dθ = 2π [1 − (sin c − sin b)/(c − b)] for b < c
    /// (integrating (c − θ) sin θ by parts over [b, c] gives (c − b) cos b − (sin c − sin b));
    /// 2π (1 − cos c) for a hard-edged cone b = c.
    pub fn solid_angle(&self) -> f64 {
        let (c, b) = (self.cutoff, self.beam);
        if c - b <= 1e-12 * c.max(1.0) {
            2.0 * PI * (1.0 - c.cos())
        } else {
            2.0 * PI * (1.0 - (c.sin() - b.sin()) / (c - b))
        }
    }
}

/// Direct sample: I·falloff/r² toward the light's origin.
pub fn sample_direct(
    to_world: &Transform,
    intensity: f64,
    profile: SpotProfile,
    reference: DVec3,
) -> Option<EmitterSample> {
    let position = to_world.point(DVec3::ZERO);
    let d = position - reference;
    let dist2 = d.length_squared();
    if dist2 <= 0.0 || !dist2.is_finite() {
        return None;
    }
    let dist = dist2.sqrt();
    let wi = d / dist;
    let local = to_world.inverse.transform_vector3(-wi);
    let value = intensity * profile.falloff(local) / dist2;
    Some(EmitterSample {
        p: position,
        wi,
        dist,
        value,
        pdf: 1.0,
        delta: true,
    })
}

/// Unit world direction of a local direction (to_world may scale; rigid motion assumed for the
/// solid-angle densities, as in Mitsuba).
fn world_dir(to_world: &Transform, local: DVec3) -> DVec3 {
    to_world.vector(local).normalize_or_zero()
}

/// Emitted ray: uniform in the cutoff cone like Mitsuba's `sample_ray`, pdf 1/(2π(1 − cos c));
/// weight I·falloff/pdf.
pub fn sample_emission(
    to_world: &Transform,
    intensity: f64,
    profile: SpotProfile,
    u_dir: DVec2,
) -> Option<EmissionSample> {
    let cos_max = profile.cutoff.cos();
    let pdf_dir = cone_pdf(cos_max);
    if !pdf_dir.is_finite() {
        return None;
    }
    let local = warp::square_to_uniform_cone(u_dir, cos_max);
    Some(EmissionSample {
        origin: to_world.point(DVec3::ZERO),
        direction: world_dir(to_world, local),
        normal: DVec3::ZERO,
        pdf_pos: 1.0,
        pdf_dir,
        delta_pos: true,
        delta_dir: false,
        weight: intensity * profile.falloff(local) / pdf_dir,
    })
}

fn cone_pdf(cos_max: f64) -> f64 {
    1.0 / (2.0 * PI * (1.0 - cos_max))
}

/// Solid-angle density of `sample_emission` producing world direction `w`.
pub fn pdf_emission_direction(to_world: &Transform, profile: SpotProfile, w: DVec3) -> f64 {
    let local = to_world.inverse.transform_vector3(w).normalize_or_zero();
    let cos_max = profile.cutoff.cos();
    if local.z > cos_max {
        cone_pdf(cos_max)
    } else {
        0.0
    }
}

/// Radiant power I ∮ falloff dω.
pub fn power(intensity: f64, profile: SpotProfile) -> f64 {
    intensity * profile.solid_angle()
}
