//! Sensor descriptions as loaded from a scene file.

use crate::error::Location;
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
    /// Reconstruction filter of camera images (perspective sensors; plane sensors record each
    /// sample in its own cell of the surface's parameterisation).
    pub filter: super::ReconstructionFilter,
    /// Where the film was declared (its `<film>` element, else the sensor's; empty for films
    /// built in code): errors about the film — one too large to allocate — name it.
    pub source: Location,
}

impl FilmDesc {
    /// The zeroed film of a render at `width`×`height`; where it cannot be allocated, an error
    /// naming where it was declared and the memory it needs.
    pub fn allocate(&self, width: u32, height: u32) -> crate::error::Result<crate::film::Film> {
        crate::film::Film::try_new(width, height, self.response).map_err(|e| {
            if self.source.file.as_os_str().is_empty() {
                e
            } else {
                crate::error::Error::parse(self.source.clone(), e.to_string())
            }
        })
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SamplerDesc {
    pub sample_count: u32,
    pub seed: u64,
}

/// What kind of sensor, with its geometry.
#[derive(Debug, Clone, PartialEq)]
pub enum SensorKind {
    /// Mitsuba's `perspective` pinhole camera.
    Perspective {
        /// Camera-to-world (Mitsuba: local +z forward, +y up, +x left).
        to_world: Transform,
        /// Field of view in degrees along `fov_axis`.
        fov_deg: f64,
        fov_axis: FovAxis,
        near_clip: f64,
        far_clip: f64,
    },
    /// Irradiance over a planar rectangular scene shape (index into `Scene::shapes`), on the side
    /// of its geometric normal; the film is mapped over the rectangle (see [`super::PlaneSensor`]).
    ShapeIrradiance { shape: usize },
    /// Irradiance over the local square [−1, 1]² at z = 0 mapped by `to_world`, on its +z side;
    /// not geometry (light passes through it).
    VirtualPlane { to_world: Transform },
}

#[derive(Debug, Clone, PartialEq)]
pub struct SensorDesc {
    pub id: Option<String>,
    pub kind: SensorKind,
    pub film: FilmDesc,
    pub sampler: SamplerDesc,
    /// What each pixel records; always `Irradiance` for the plane sensors.
    pub measure: Measure,
}
