//! Sensor descriptions as loaded from a scene file.

use crate::geometry::Transform;
use crate::spectrum::SensorResponse;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum FovAxis {
    #[default]
    X,
    Y,
    Diagonal,
    Smaller,
    Larger,
}

/// What each pixel records.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Measure {
    /// Radiance along the camera ray (an ordinary image).
    #[default]
    Radiance,
    /// Irradiance arriving at the first surface the camera ray sees, on the side facing the camera
    /// (W/m², per unit wavelength for continuous spectra): a non-imaging render.
    Irradiance,
}

#[derive(Debug, Clone, PartialEq)]
pub struct FilmDesc {
    pub width: u32,
    pub height: u32,
    pub response: SensorResponse,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SamplerDesc {
    pub sample_count: u32,
    pub seed: u64,
}

#[derive(Debug, Clone, PartialEq)]
pub struct SensorDesc {
    pub id: Option<String>,
    /// Camera-to-world (Mitsuba: local +z forward, +y up, +x left).
    pub to_world: Transform,
    /// Field of view in degrees along `fov_axis`.
    pub fov_deg: f64,
    pub fov_axis: FovAxis,
    pub near_clip: f64,
    pub far_clip: f64,
    pub film: FilmDesc,
    pub sampler: SamplerDesc,
    pub measure: Measure,
}
