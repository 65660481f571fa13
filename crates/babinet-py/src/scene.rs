//! The render-ready scene as a Python object (shared, immutable), loaded from Mitsuba 3 XML or
//! built by `SceneBuilder`.

use crate::errors::{catch, convert};
use babinet::scene::{mitsuba, Scene as EngineScene};
use babinet::sensors::{Measure, SensorKind};
use babinet::spectrum::SensorResponse;
use pyo3::exceptions::PyFileNotFoundError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;
use std::sync::Arc;

/// A render-ready scene (BVH built). Immutable; safe to render from several threads.
#[pyclass(frozen, module = "babinet._babinet")]
pub struct Scene {
    pub inner: Arc<EngineScene>,
}

impl Scene {
    pub fn new(inner: Arc<EngineScene>) -> Self {
        Scene { inner }
    }
}

fn prepare(
    py: Python<'_>,
    load: impl FnOnce() -> babinet::Result<babinet::scene::SceneDescription> + Send,
) -> PyResult<Scene> {
    let scene = py.detach(|| catch(|| load().and_then(EngineScene::new)));
    Ok(Scene::new(Arc::new(convert(py, scene)?)))
}

#[pymethods]
impl Scene {
    /// Loads a Mitsuba 3 XML file; `defines` override its `<default>`s (like `-D name=value`).
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf, defines: Vec<(String, String)>) -> PyResult<Scene> {
        if !path.is_file() {
            return Err(PyFileNotFoundError::new_err(format!(
                "{}: no such scene file",
                path.display()
            )));
        }
        prepare(py, || mitsuba::load_scene(&path, &defines))
    }

    /// Loads Mitsuba 3 XML text as if it were the file `virtual_path` (relative mesh paths
    /// resolve against its directory; errors name it).
    #[staticmethod]
    fn load_string(
        py: Python<'_>,
        xml: String,
        virtual_path: PathBuf,
        defines: Vec<(String, String)>,
    ) -> PyResult<Scene> {
        prepare(py, || {
            mitsuba::load_scene_str(&xml, &virtual_path, &defines)
        })
    }

    #[getter]
    fn shape_count(&self) -> usize {
        self.inner.shapes.len()
    }

    #[getter]
    fn triangle_count(&self) -> usize {
        self.inner.triangle_count()
    }

    #[getter]
    fn emitter_count(&self) -> usize {
        self.inner.emitters.len()
    }

    /// Consecutive samples of a pixel that share one light subpath (BDPT's `light_reuse`; 1 for
    /// every other integrator): sample ranges that start and end on its multiples keep the reuse.
    #[getter]
    fn light_reuse(&self) -> u32 {
        match self.inner.integrator.kind {
            babinet::scene::IntegratorKind::Bdpt => self.inner.integrator.light_reuse.max(1),
            _ => 1,
        }
    }

    /// What the scene's integrator cannot render here (e.g. caveats of the path tracer with
    /// point lights and mirrors), one sentence each; empty when nothing is known to be missing.
    #[getter]
    fn caveats(&self) -> Vec<String> {
        babinet::render::caveats(&self.inner)
    }

    /// One dict per sensor: id, kind ("perspective" | "irradiancemeter" | "irradianceplane"),
    /// width, height, wavelength_nm (None for RGB), measure ("radiance" | "irradiance"), spp, seed.
    fn sensors<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        self.inner
            .sensors
            .iter()
            .map(|s| {
                let d = PyDict::new(py);
                d.set_item("id", s.id.clone())?;
                let kind = match s.kind {
                    SensorKind::Perspective { .. } => "perspective",
                    SensorKind::ShapeIrradiance { .. } => "irradiancemeter",
                    SensorKind::VirtualPlane { .. } => "irradianceplane",
                };
                d.set_item("kind", kind)?;
                d.set_item("width", s.film.width)?;
                d.set_item("height", s.film.height)?;
                let wl = match s.film.response {
                    SensorResponse::Rgb => None,
                    SensorResponse::Monochrome { wavelength } => Some(wavelength * 1e9),
                };
                d.set_item("wavelength_nm", wl)?;
                let measure = match s.measure {
                    Measure::Radiance => "radiance",
                    Measure::Irradiance => "irradiance",
                };
                d.set_item("measure", measure)?;
                d.set_item("spp", s.sampler.sample_count)?;
                d.set_item("seed", s.sampler.seed)?;
                Ok(d)
            })
            .collect()
    }

    fn __repr__(&self) -> String {
        format!(
            "Scene({} shapes, {} triangles, {} emitters, {} sensors)",
            self.inner.shapes.len(),
            self.inner.triangle_count(),
            self.inner.emitters.len(),
            self.inner.sensors.len()
        )
    }
}
