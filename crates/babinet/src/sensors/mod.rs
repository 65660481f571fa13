//! Sensors: Mitsuba's `perspective` camera, measuring radiance or irradiance at the first hit.

mod desc;
mod perspective;

pub use desc::{FilmDesc, FovAxis, Measure, SamplerDesc, SensorDesc};
pub use perspective::{CameraRay, PerspectiveCamera};
