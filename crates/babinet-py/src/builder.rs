//! `SceneBuilder` from Python: NumPy meshes, BSDFs, emitters and perspective sensors, replayed into
//! the engine's `scene::SceneBuilder` on `build` (so one builder can build several scenes).

use crate::bsdfs::Bsdf;
use crate::errors::{catch, convert, guarded};
use crate::scene::Scene;
use crate::spectra::Spectrum;
use babinet::emitters::Emitter;
use babinet::geometry::{Transform, TriangleMesh};
use babinet::integrators::FsdSettings;
use babinet::optics::bsdf::Bsdf as EngineBsdf;
use babinet::scene::IntegratorKind;
use babinet::scene::{IntegratorDesc, Scene as EngineScene, SceneBuilder as EngineBuilder};
use babinet::sensors::{
    FilmDesc, Measure, PlaneSensor, ReconstructionFilter, SamplerDesc, SensorDesc, SensorKind,
};
use babinet::spectrum::{SensorResponse, Spectrum as EngineSpectrum};
use glam::{DVec3, Vec2, Vec3};
use numpy::{PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use std::sync::Arc;

#[derive(Clone)]
struct Perspective {
    origin: DVec3,
    target: DVec3,
    up: DVec3,
    fov_deg: f64,
    size: (u32, u32),
    response: SensorResponse,
    measure: Measure,
    sampler: SamplerDesc,
    filter: ReconstructionFilter,
}

/// One builder call, kept in call order (emitter indices depend on it).
#[derive(Clone)]
enum Op {
    Mesh {
        id: String,
        mesh: TriangleMesh,
        bsdf: EngineBsdf,
        radiance: Option<EngineSpectrum>,
    },
    Emitter(Emitter),
    Perspective(Perspective),
    Sensor(SensorDesc),
}

/// Programmatic scene: add meshes, emitters and sensors, then `build()` a render-ready `Scene`.
#[pyclass(module = "babinet._babinet")]
#[derive(Default)]
pub struct SceneBuilder {
    ops: Vec<Op>,
    integrator: IntegratorDesc,
    shapes: usize,
}

/// Mitsuba 3's reconstruction filters by name: `box` (no width), `tent` (`width` = radius,
/// default 1), `gaussian` (`width` = stddev, default 0.5); widths in [10⁻³, 64] pixels.
fn reconstruction_filter(name: &str, width: Option<f64>) -> PyResult<ReconstructionFilter> {
    use babinet::sensors::filter::{
        DEFAULT_GAUSSIAN_STDDEV, DEFAULT_TENT_RADIUS, FILTER_WIDTH_RANGE,
    };
    let check = |default: f64| {
        let w = width.unwrap_or(default);
        let (lo, hi) = FILTER_WIDTH_RANGE;
        if (lo..=hi).contains(&w) {
            Ok(w)
        } else {
            // Exponent form far from 1 (1e-300 would print 300 digits).
            let shown = if w.is_finite() && w != 0.0 && !(1e-3..1e6).contains(&w.abs()) {
                format!("{w:e}")
            } else {
                format!("{w}")
            };
            Err(value_error(format!(
                "perspective: rfilter_width {shown} must be in [{lo}, {hi}] pixels"
            )))
        }
    };
    match name {
        "box" if width.is_none() => Ok(ReconstructionFilter::Box),
        "box" => Err(value_error(
            "perspective: the box filter takes no rfilter_width",
        )),
        "tent" => Ok(ReconstructionFilter::Tent {
            radius: check(DEFAULT_TENT_RADIUS)?,
        }),
        "gaussian" => Ok(ReconstructionFilter::Gaussian {
            stddev: check(DEFAULT_GAUSSIAN_STDDEV)?,
        }),
        other => Err(value_error(format!(
            "perspective: rfilter must be 'box', 'tent' or 'gaussian', got '{other}'"
        ))),
    }
}

/// A W×H film, RGB or monochrome at `wavelength_nm`.
fn film(what: &str, width: u32, height: u32, wavelength_nm: Option<f64>) -> PyResult<FilmDesc> {
    if width == 0 || height == 0 {
        return Err(value_error(format!(
            "{what}: film size {width}×{height} must be at least 1×1"
        )));
    }
    let response = match wavelength_nm {
        None => SensorResponse::Rgb,
        Some(w) if w.is_finite() && w > 0.0 => SensorResponse::Monochrome {
            wavelength: w * 1e-9,
        },
        Some(w) => {
            return Err(value_error(format!(
                "{what}: wavelength_nm {w} must be positive and finite"
            )))
        }
    };
    Ok(FilmDesc {
        width,
        height,
        response,
        filter: Default::default(),
        source: Default::default(),
    })
}

impl SceneBuilder {
    fn push_sensor(
        &mut self,
        kind: SensorKind,
        film: FilmDesc,
        spp: u32,
        seed: u64,
    ) -> PyResult<()> {
        if spp == 0 {
            return Err(value_error("spp must be at least 1"));
        }
        self.ops.push(Op::Sensor(SensorDesc {
            id: None,
            kind,
            film,
            sampler: SamplerDesc {
                sample_count: spp,
                seed,
            },
            measure: Measure::Irradiance,
        }));
        Ok(())
    }
}

fn value_error(msg: impl Into<String>) -> PyErr {
    PyValueError::new_err(msg.into())
}

fn vec3(what: &str, v: [f64; 3]) -> PyResult<DVec3> {
    let v = DVec3::from_array(v);
    if !v.is_finite() {
        return Err(value_error(format!("{what} {v} must be finite")));
    }
    Ok(v)
}

fn rows<const N: usize>(what: &str, a: &PyReadonlyArray2<'_, f32>) -> PyResult<Vec<[f32; N]>> {
    if a.shape()[1] != N {
        return Err(value_error(format!(
            "{what} must have shape [n, {N}], got {:?}",
            a.shape()
        )));
    }
    Ok(a.as_array()
        .rows()
        .into_iter()
        .map(|r| std::array::from_fn(|k| r[k]))
        .collect())
}

#[pymethods]
impl SceneBuilder {
    #[new]
    fn new() -> Self {
        Self::default()
    }

    /// Adds a triangle mesh (`positions` float32 [n, 3] in metres, `indices` uint32 [m, 3]
    /// counter-clockwise, optional `normals` [n, 3] and `uvs` [n, 2]) with its BSDF and, if
    /// `radiance` is given, an area emitter on the side of the winding normal. Returns the shape
    /// index.
    #[pyo3(signature = (id, positions, indices, bsdf, radiance=None, normals=None, uvs=None))]
    #[allow(clippy::too_many_arguments)]
    fn add_mesh(
        &mut self,
        py: Python<'_>,
        id: String,
        positions: PyReadonlyArray2<'_, f32>,
        indices: PyReadonlyArray2<'_, u32>,
        bsdf: &Bsdf,
        radiance: Option<&Spectrum>,
        normals: Option<PyReadonlyArray2<'_, f32>>,
        uvs: Option<PyReadonlyArray2<'_, f32>>,
    ) -> PyResult<usize> {
        let mesh = TriangleMesh {
            positions: rows::<3>("positions", &positions)?
                .into_iter()
                .map(Vec3::from_array)
                .collect(),
            normals: normals
                .map(|n| rows::<3>("normals", &n))
                .transpose()?
                .map(|n| n.into_iter().map(Vec3::from_array).collect()),
            uvs: uvs
                .map(|n| rows::<2>("uvs", &n))
                .transpose()?
                .map(|n| n.into_iter().map(Vec2::from_array).collect()),
            indices: {
                if indices.shape()[1] != 3 {
                    return Err(value_error(format!(
                        "indices must have shape [m, 3], got {:?}",
                        indices.shape()
                    )));
                }
                indices
                    .as_array()
                    .rows()
                    .into_iter()
                    .map(|r| [r[0], r[1], r[2]])
                    .collect()
            },
        };
        if mesh.indices.is_empty() {
            return Err(value_error(format!("mesh '{id}' has no triangles")));
        }
        guarded(py, || mesh.validate(&format!("mesh '{id}'")))?;
        self.ops.push(Op::Mesh {
            id,
            mesh,
            bsdf: bsdf.0.clone(),
            radiance: radiance.map(|r| r.0.clone()),
        });
        self.shapes += 1;
        Ok(self.shapes - 1)
    }

    /// Isotropic point light: `intensity` in W/(sr·nm).
    fn add_point(&mut self, position: [f64; 3], intensity: &Spectrum) -> PyResult<()> {
        self.ops.push(Op::Emitter(Emitter::Point {
            position: vec3("position", position)?,
            intensity: intensity.0.clone(),
        }));
        Ok(())
    }

    /// Spot light at `origin` aimed at `target`; full intensity inside `beam_width_deg`, falling
    /// linearly to zero at `cutoff_deg` (0° < beam ≤ cutoff ≤ 90°).
    fn add_spot(
        &mut self,
        origin: [f64; 3],
        target: [f64; 3],
        intensity: &Spectrum,
        cutoff_deg: f64,
        beam_width_deg: f64,
    ) -> PyResult<()> {
        let (o, t) = (vec3("origin", origin)?, vec3("target", target)?);
        let dir = (t - o)
            .try_normalize()
            .ok_or_else(|| value_error("spot: origin and target coincide"))?;
        let up = if dir.x.abs() < 0.9 {
            DVec3::X
        } else {
            DVec3::Y
        };
        let to_world = Transform::look_at(o, t, up)
            .ok_or_else(|| value_error("spot: origin and target coincide"))?;
        if !(cutoff_deg > 0.0 && cutoff_deg <= 90.0) {
            return Err(value_error(format!(
                "spot: cutoff_deg {cutoff_deg} must be in (0, 90]"
            )));
        }
        if !(beam_width_deg > 0.0 && beam_width_deg <= cutoff_deg) {
            return Err(value_error(format!(
                "spot: beam_width_deg {beam_width_deg} must be in (0, cutoff_deg = {cutoff_deg}]"
            )));
        }
        self.ops.push(Op::Emitter(Emitter::Spot {
            to_world,
            intensity: intensity.0.clone(),
            cutoff_angle_deg: cutoff_deg,
            beam_width_deg,
        }));
        Ok(())
    }

    /// Distant light travelling along `direction`, `irradiance` in W/(m²·nm).
    fn add_directional(&mut self, direction: [f64; 3], irradiance: &Spectrum) -> PyResult<()> {
        let direction = vec3("direction", direction)?
            .try_normalize()
            .ok_or_else(|| value_error("directional: direction must be non-zero"))?;
        self.ops.push(Op::Emitter(Emitter::Directional {
            direction,
            irradiance: irradiance.0.clone(),
        }));
        Ok(())
    }

    /// Perspective camera from `origin` toward `target` (horizontal `fov_deg`), `width`×`height`
    /// pixels; RGB film when `wavelength_nm` is None, else monochrome at that wavelength;
    /// measures radiance, or irradiance at the first surface hit when `irradiance`.
    #[pyo3(signature = (origin, target, up, fov_deg, width, height, wavelength_nm, irradiance, spp, seed, rfilter="box", rfilter_width=None))]
    #[allow(clippy::too_many_arguments)]
    fn add_perspective(
        &mut self,
        origin: [f64; 3],
        target: [f64; 3],
        up: [f64; 3],
        fov_deg: f64,
        width: u32,
        height: u32,
        wavelength_nm: Option<f64>,
        irradiance: bool,
        spp: u32,
        seed: u64,
        rfilter: &str,
        rfilter_width: Option<f64>,
    ) -> PyResult<()> {
        let (origin, target, up) = (
            vec3("origin", origin)?,
            vec3("target", target)?,
            vec3("up", up)?,
        );
        if Transform::look_at(origin, target, up).is_none() {
            return Err(value_error(
                "perspective: origin equals target, or up is parallel to the view direction",
            ));
        }
        if !(fov_deg > 0.0 && fov_deg < 180.0) {
            return Err(value_error(format!(
                "perspective: fov_deg {fov_deg} must be in (0, 180)"
            )));
        }
        let response = film("perspective", width, height, wavelength_nm)?.response;
        if spp == 0 {
            return Err(value_error("perspective: spp must be at least 1"));
        }
        self.ops.push(Op::Perspective(Perspective {
            origin,
            target,
            up,
            fov_deg,
            size: (width, height),
            response,
            measure: if irradiance {
                Measure::Irradiance
            } else {
                Measure::Radiance
            },
            sampler: SamplerDesc {
                sample_count: spp,
                seed,
            },
            filter: reconstruction_filter(rfilter, rfilter_width)?,
        }));
        Ok(())
    }

    /// Virtual irradiance plane (not geometry) centred at `center`, measuring light arriving from
    /// the side `normal` points to, `size` = (extent along the columns, along `up`) in metres;
    /// film rows run along `up` (top row at +up), columns along up × normal (Mitsuba's "left").
    #[pyo3(signature = (center, normal, up, size, width, height, wavelength_nm, spp, seed))]
    #[allow(clippy::too_many_arguments)]
    fn add_irradiance_plane(
        &mut self,
        center: [f64; 3],
        normal: [f64; 3],
        up: [f64; 3],
        size: (f64, f64),
        width: u32,
        height: u32,
        wavelength_nm: Option<f64>,
        spp: u32,
        seed: u64,
    ) -> PyResult<()> {
        let (center, normal, up) = (
            vec3("center", center)?,
            vec3("normal", normal)?,
            vec3("up", up)?,
        );
        let frame = Transform::look_at(center, center + normal, up)
            .ok_or_else(|| value_error("irradiance plane: normal is zero or parallel to up"))?;
        let scale = Transform::scale(DVec3::new(0.5 * size.0, 0.5 * size.1, 1.0))
            .filter(|_| size.0 > 0.0 && size.1 > 0.0 && size.0.is_finite() && size.1.is_finite())
            .ok_or_else(|| {
                value_error(format!(
                    "irradiance plane: size {size:?} must be positive and finite"
                ))
            })?;
        let to_world = frame.then_after(&scale);
        let film = film("irradiance plane", width, height, wavelength_nm)?;
        PlaneSensor::virtual_plane(&to_world, width, height)
            .map_err(|m| value_error(format!("irradiance plane: {m}")))?;
        self.push_sensor(SensorKind::VirtualPlane { to_world }, film, spp, seed)
    }

    /// Irradiance meter on shape `shape` (the index `add_mesh` returned), which must be a planar
    /// rectangle (checked when rendering); it measures on the side of its geometric normal.
    #[pyo3(signature = (shape, width, height, wavelength_nm, spp, seed))]
    fn add_irradiance_meter(
        &mut self,
        shape: usize,
        width: u32,
        height: u32,
        wavelength_nm: Option<f64>,
        spp: u32,
        seed: u64,
    ) -> PyResult<()> {
        if shape >= self.shapes {
            return Err(value_error(format!(
                "irradiance meter: shape {shape} does not exist ({} shapes added)",
                self.shapes
            )));
        }
        let film = film("irradiance meter", width, height, wavelength_nm)?;
        self.push_sensor(SensorKind::ShapeIrradiance { shape }, film, spp, seed)
    }

    /// Integrator settings. `kind`: "path" (ray optics), "ptracer" (light tracer) or "bdpt";
    /// `max_depth` (−1 unbounded), Russian roulette from `rr_depth`, `hide_emitters` (path
    /// only). Free-space diffraction (`fsd`, ptracer and bdpt only) with its probability, beam
    /// σ in wavelengths and search radius in σ (FSD §6 defaults 0.9, 25, 3). `light_reuse`
    /// (bdpt only): consecutive samples of a pixel that share one light subpath.
    #[pyo3(signature = (max_depth, rr_depth, hide_emitters, kind, fsd, fsd_probability, fsd_beam_sigma, fsd_search_radius, light_reuse=1))]
    #[allow(clippy::too_many_arguments)]
    fn set_integrator(
        &mut self,
        max_depth: i32,
        rr_depth: u32,
        hide_emitters: bool,
        kind: &str,
        fsd: bool,
        fsd_probability: f64,
        fsd_beam_sigma: f64,
        fsd_search_radius: f64,
        light_reuse: u32,
    ) -> PyResult<()> {
        if max_depth < -1 {
            return Err(value_error(format!(
                "max_depth {max_depth} must be -1 (unbounded) or ≥ 0"
            )));
        }
        let kind = match kind {
            "path" => IntegratorKind::Path,
            "ptracer" => IntegratorKind::LightTracer,
            "bdpt" => IntegratorKind::Bdpt,
            other => {
                return Err(value_error(format!(
                    "integrator kind {other:?}: expected 'path', 'ptracer' or 'bdpt'"
                )))
            }
        };
        if fsd && kind == IntegratorKind::Path {
            return Err(value_error(
                "fsd: free-space diffraction needs kind 'ptracer' or 'bdpt' ('path' is ray optics)",
            ));
        }
        if !(fsd_probability > 0.0 && fsd_probability < 1.0) {
            return Err(value_error(format!(
                "fsd_probability {fsd_probability} must be in (0, 1)"
            )));
        }
        if let Err(why) = babinet::integrators::check_beam_sigma(fsd_beam_sigma) {
            return Err(value_error(format!("fsd_beam_sigma {why}")));
        }
        if let Err(why) = babinet::integrators::check_search_radius(fsd_search_radius) {
            return Err(value_error(format!("fsd_search_radius {why}")));
        }
        let max_reuse = babinet::integrators::bdpt::MAX_LIGHT_REUSE;
        if !(1..=max_reuse).contains(&light_reuse)
            || (light_reuse > 1 && kind != IntegratorKind::Bdpt)
        {
            return Err(value_error(format!(
                "light_reuse {light_reuse}: must lie in [1, {max_reuse}], and exceed 1 only for \
                 kind 'bdpt'"
            )));
        }
        self.integrator = IntegratorDesc {
            kind,
            max_depth,
            rr_depth,
            hide_emitters,
            fsd: FsdSettings {
                enabled: fsd,
                probability: fsd_probability,
                beam_sigma_wavelengths: fsd_beam_sigma,
                search_radius_sigmas: fsd_search_radius,
            },
            light_reuse,
        };
        Ok(())
    }

    /// A render-ready scene (BVH built here, with the GIL released).
    fn build(&self, py: Python<'_>) -> PyResult<Scene> {
        let mut b = EngineBuilder::new();
        for op in self.ops.iter().cloned() {
            match op {
                Op::Mesh {
                    id,
                    mesh,
                    bsdf,
                    radiance,
                } => {
                    b.add_mesh(&id, mesh, bsdf, radiance);
                }
                Op::Emitter(e) => {
                    b.add_emitter(e);
                }
                Op::Sensor(d) => {
                    b.add_sensor(d);
                }
                Op::Perspective(p) => {
                    b.add_perspective(
                        p.origin, p.target, p.up, p.fov_deg, p.size, p.response, p.measure,
                        p.sampler,
                    )
                    .reconstruction_filter(p.filter);
                }
            }
        }
        b.integrator(self.integrator);
        let desc = b.build();
        let scene = py.detach(|| catch(move || EngineScene::new(desc)));
        Ok(Scene::new(Arc::new(convert(py, scene)?)))
    }
}
