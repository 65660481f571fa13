//! Scenes: the loaded description (shapes, BSDFs, emitters, sensors, integrator settings) and the
//! render-ready `Scene` with its acceleration structure.

pub mod meshio;
pub mod mitsuba;

use crate::emitters::Emitter;
use crate::error::Location;
use crate::geometry::TriangleMesh;
use crate::optics::bsdf::Bsdf;
use crate::sensors::SensorDesc;
use std::path::PathBuf;

/// One shape, already tessellated and in world space.
#[derive(Debug, Clone)]
pub struct Shape {
    /// The XML `id` (or a generated `"shape_<n>"` when absent); later issues attach sensors and
    /// materials by id.
    pub id: String,
    pub mesh: TriangleMesh,
    /// Index into `SceneDescription::bsdfs`.
    pub bsdf: usize,
    /// Index into `SceneDescription::emitters` if the shape is an area light.
    pub emitter: Option<usize>,
    /// Where the shape was declared.
    pub source: Location,
}

#[derive(Debug, Clone)]
pub struct NamedBsdf {
    pub id: Option<String>,
    pub bsdf: Bsdf,
}

/// Which light-transport algorithm renders the scene.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum IntegratorKind {
    /// Backward path tracing with NEE and MIS (Mitsuba `path`); ray optics only.
    #[default]
    Path,
    /// Forward light tracing, splatting into the sensor (Mitsuba `ptracer`).
    LightTracer,
    /// Bidirectional path tracing with MIS (Veach 1997 ch. 10), the FSD paper's choice.
    Bdpt,
}

/// Integrator settings (Mitsuba `path`, `ptracer`, babinet `bdpt`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IntegratorDesc {
    pub kind: IntegratorKind,
    /// Longest path in segments; −1 = unbounded (Mitsuba's convention; 1 = emitters seen directly).
    pub max_depth: i32,
    /// Depth from which Russian roulette starts (Mitsuba default 5).
    pub rr_depth: u32,
    pub hide_emitters: bool,
    /// Free-space diffraction (FSD paper) at light-subpath vertices; `ptracer` and `bdpt` only.
    pub fsd: crate::integrators::FsdSettings,
    /// `bdpt`: consecutive samples of a pixel that share one light subpath (≥ 1; 1 = each
    /// sample traces its own). docs/transport.md §3, "Light-subpath reuse".
    pub light_reuse: u32,
}

impl Default for IntegratorDesc {
    fn default() -> Self {
        IntegratorDesc {
            kind: IntegratorKind::Path,
            max_depth: -1,
            rr_depth: 5,
            hide_emitters: false,
            fsd: crate::integrators::FsdSettings::disabled(),
            light_reuse: 1,
        }
    }
}

/// Everything a scene file declares.
#[derive(Debug, Clone, Default)]
pub struct SceneDescription {
    pub shapes: Vec<Shape>,
    pub bsdfs: Vec<NamedBsdf>,
    pub emitters: Vec<Emitter>,
    pub sensors: Vec<SensorDesc>,
    pub integrator: IntegratorDesc,
    /// The top-level scene file.
    pub source: PathBuf,
}

mod render_scene;
pub use render_scene::{Scene, SurfaceInteraction};
mod builder;
pub use builder::SceneBuilder;
pub mod border_partners;
pub mod diffracting_edges;
pub use diffracting_edges::DiffractingEdges;
mod fsd_opening;
pub use fsd_opening::{
    box_covered as fsd_box_covered, covered as fsd_opening_covered,
    last_opening as fsd_last_opening, opening_box as fsd_opening_box, BoxAxes as FsdBoxAxes,
    ScreenObstacle,
};
mod fsd_region;
pub use fsd_region::{FsdEarlyExit, FsdRegionScratch};
mod fsd_probe;
pub use fsd_probe::{fsd_probe, FsdProbe, FsdProbeSettings, POWER_QUADRATURE_RESOLUTION};
