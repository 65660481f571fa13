//! Sensors: Mitsuba's `perspective` camera (measuring radiance, or irradiance at the first hit),
//! and the non-imaging plane sensors (irradiance over a planar scene shape or a virtual plane).

mod desc;
pub mod filter;
mod perspective;
mod plane;

pub use desc::{FilmDesc, FovAxis, Measure, SamplerDesc, SensorDesc, SensorKind};
pub use filter::ReconstructionFilter;
pub use perspective::{CameraConnection, CameraRay, PerspectiveCamera};
pub use plane::PlaneSensor;

use crate::error::{Error, Result};
use crate::scene::Scene;

/// A render-ready sensor.
#[derive(Debug, Clone)]
pub enum Sensor {
    Perspective(PerspectiveCamera),
    Plane(PlaneSensor),
}

impl Sensor {
    /// Builds the sensor `desc` describes; shape sensors resolve (and check) their geometry here.
    pub fn new(desc: &SensorDesc, scene: &Scene) -> Result<Sensor> {
        let (w, h) = (desc.film.width, desc.film.height);
        match &desc.kind {
            SensorKind::Perspective { .. } => {
                Ok(Sensor::Perspective(PerspectiveCamera::new(desc)?))
            }
            SensorKind::ShapeIrradiance { shape } => {
                let s = scene.shapes.get(*shape).ok_or_else(|| {
                    Error::invalid(
                        "sensor",
                        format!(
                            "irradiance sensor on shape index {shape}, the scene has {}",
                            scene.shapes.len()
                        ),
                    )
                })?;
                PlaneSensor::on_shape(*shape, &s.mesh, w, h)
                    .map(Sensor::Plane)
                    .map_err(|m| {
                        Error::parse(
                            s.source.clone(),
                            format!(
                                "an irradiance sensor cannot measure on shape '{}': {m}",
                                s.id
                            ),
                        )
                    })
            }
            SensorKind::VirtualPlane { to_world } => PlaneSensor::virtual_plane(to_world, w, h)
                .map(Sensor::Plane)
                .map_err(|m| Error::invalid("sensor", m)),
        }
    }

    /// Film size (width, height) in pixels.
    pub fn resolution(&self) -> (u32, u32) {
        match self {
            Sensor::Perspective(c) => c.resolution(),
            Sensor::Plane(p) => p.resolution(),
        }
    }
}
