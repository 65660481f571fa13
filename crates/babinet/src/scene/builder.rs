//! Programmatic scene construction (tests, the Python API): the same `SceneDescription` the XML
//! loader produces, assembled from meshes, BSDFs, emitters and sensors.

use super::{IntegratorDesc, NamedBsdf, SceneDescription, Shape};
use crate::emitters::{AreaEmitter, Emitter};
use crate::error::Location;
use crate::geometry::{Transform, TriangleMesh};
use crate::optics::bsdf::Bsdf;
use crate::sensors::{FilmDesc, FovAxis, Measure, SamplerDesc, SensorDesc, SensorKind};
use crate::spectrum::{SensorResponse, Spectrum};
use glam::DVec3;

#[derive(Debug, Default)]
pub struct SceneBuilder {
    desc: SceneDescription,
}

impl SceneBuilder {
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a shape with its BSDF and, if `radiance` is given, an area emitter on it; returns the
    /// shape index.
    pub fn add_mesh(
        &mut self,
        id: &str,
        mesh: TriangleMesh,
        bsdf: Bsdf,
        radiance: Option<Spectrum>,
    ) -> usize {
        let index = self.desc.shapes.len();
        self.desc.bsdfs.push(NamedBsdf { id: None, bsdf });
        let emitter = radiance.map(|r| {
            self.desc
                .emitters
                .push(Emitter::Area(AreaEmitter::new(index, &mesh, r)));
            self.desc.emitters.len() - 1
        });
        self.desc.shapes.push(Shape {
            id: id.to_string(),
            mesh,
            bsdf: self.desc.bsdfs.len() - 1,
            emitter,
            source: Location {
                element: format!("SceneBuilder shape '{id}'"),
                ..Location::default()
            },
        });
        index
    }

    pub fn add_emitter(&mut self, emitter: Emitter) -> &mut Self {
        self.desc.emitters.push(emitter);
        self
    }

    /// Sets the reconstruction filter of the most recently added sensor's film (see
    /// [`crate::sensors::filter`]). Panics if no sensor was added.
    pub fn reconstruction_filter(
        &mut self,
        filter: crate::sensors::ReconstructionFilter,
    ) -> &mut Self {
        self.desc
            .sensors
            .last_mut()
            .expect("reconstruction_filter: no sensor added yet")
            .film
            .filter = filter;
        self
    }

    /// Adds a perspective sensor looking from `origin` at `target`.
    #[allow(clippy::too_many_arguments)]
    pub fn add_perspective(
        &mut self,
        origin: DVec3,
        target: DVec3,
        up: DVec3,
        fov_deg: f64,
        (width, height): (u32, u32),
        response: SensorResponse,
        measure: Measure,
        sampler: SamplerDesc,
    ) -> &mut Self {
        let to_world = Transform::look_at(origin, target, up)
            .expect("look_at: up parallel to the view direction");
        self.desc.sensors.push(SensorDesc {
            id: None,
            kind: SensorKind::Perspective {
                to_world,
                fov_deg,
                fov_axis: FovAxis::X,
                near_clip: 1e-4,
                far_clip: 1e4,
            },
            film: FilmDesc {
                width,
                height,
                response,
                filter: Default::default(),
                source: Location::default(),
            },
            sampler,
            measure,
        });
        self
    }

    /// Adds any sensor (e.g. an irradiance plane or a meter on a shape added before).
    pub fn add_sensor(&mut self, sensor: SensorDesc) -> &mut Self {
        self.desc.sensors.push(sensor);
        self
    }

    pub fn integrator(&mut self, integrator: IntegratorDesc) -> &mut Self {
        self.desc.integrator = integrator;
        self
    }

    pub fn build(self) -> SceneDescription {
        self.desc
    }
}
