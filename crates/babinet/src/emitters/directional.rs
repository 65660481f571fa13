//! Distant directional light (Mitsuba 3 `directional`): irradiance E on surfaces facing it,
//! arriving from −`direction` (`direction` is the direction the light travels).

use super::{EmissionSample, EmitterSample, SceneSphere};
use crate::math::{warp, Frame};
use glam::{DVec2, DVec3};
use std::f64::consts::PI;

/// Direct sample: wi = −direction, value E (delta in direction, pdf 1).
pub fn sample_direct(direction: DVec3, irradiance: f64, reference: DVec3) -> Option<EmitterSample> {
    let wi = -direction.try_normalize()?;
    Some(EmitterSample {
        p: reference + wi,
        wi,
        dist: f64::INFINITY,
        value: irradiance,
        pdf: 1.0,
        delta: true,
    })
}

/// Emitted ray: uniform on the disk of the scene's bounding sphere perpendicular to the
/// direction, placed upstream (Mitsuba's `sample_ray`); pdf_pos = 1/(πR²), weight E·πR².
pub fn sample_emission(
    direction: DVec3,
    irradiance: f64,
    bounds: &SceneSphere,
    u_pos: DVec2,
) -> Option<EmissionSample> {
    let d = direction.try_normalize()?;
    let area = PI * bounds.radius * bounds.radius;
    if area <= 0.0 || !area.is_finite() {
        return None;
    }
    let frame = Frame::from_normal(d);
    let q = warp::square_to_disk_concentric(u_pos) * bounds.radius;
    let origin = bounds.center - d * bounds.radius + frame.s * q.x + frame.t * q.y;
    Some(EmissionSample {
        origin,
        direction: d,
        normal: d,
        pdf_pos: 1.0 / area,
        pdf_dir: 1.0,
        delta_pos: false,
        delta_dir: true,
        weight: irradiance * area,
    })
}

/// Power through the scene's bounding sphere: E·πR².
pub fn power(irradiance: f64, bounds: &SceneSphere) -> f64 {
    irradiance * PI * bounds.radius * bounds.radius
}
