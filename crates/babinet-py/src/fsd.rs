//! The FSD BSDF at one hit of a mesh (`babinet.fsd.lobe` / `babinet.fsd.sample`): the same
//! engine function as `babinet fsd-lobe` (`scene::fsd_probe`), so the numbers are identical.

use crate::errors::{catch, convert};
use babinet::scene::{fsd_probe, meshio, FsdProbeSettings};
use babinet::spectrum::units::parse_wavelength;
use glam::DVec3;
use numpy::{PyArray1, PyArrayMethods};
use pyo3::exceptions::{PyFileNotFoundError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;

/// Wavelength from a string with a unit ("500nm", "3.5GHz") or a number of metres.
fn wavelength(value: &Bound<'_, PyAny>) -> PyResult<f64> {
    if let Ok(s) = value.extract::<String>() {
        return parse_wavelength(&s).map_err(|e| PyValueError::new_err(format!("wavelength: {e}")));
    }
    let w: f64 = value
        .extract()
        .map_err(|_| PyValueError::new_err("wavelength: a string with a unit or metres"))?;
    Ok(w)
}

/// Probes the FSD BSDF of `mesh_path` at `origin` for light along `direction`; returns a dict:
/// `lobe` float64 [N, N] (ŵ(ξ)/P_Ā, row = y), `samples` float64 [M, 5], and the CLI JSON's
/// scalar fields (`edge_count`, `P_obstacle`, `P_diffracted`, `P_central`, `surface_fraction`,
/// `frame` {origin, x, y, z}, `direction_map`, `wavelength_m`, `beam_sigma_m`, `search_radius_m`).
#[pyfunction]
#[pyo3(signature = (mesh_path, origin, direction, up, wavelength_value, beam_sigma, search_radius, extent, resolution, samples, seed))]
#[allow(clippy::too_many_arguments)]
pub fn fsd_probe_mesh<'py>(
    py: Python<'py>,
    mesh_path: PathBuf,
    origin: [f64; 3],
    direction: [f64; 3],
    up: [f64; 3],
    wavelength_value: &Bound<'py, PyAny>,
    beam_sigma: f64,
    search_radius: f64,
    extent: f64,
    resolution: usize,
    samples: usize,
    seed: u64,
) -> PyResult<Bound<'py, PyDict>> {
    if !mesh_path.is_file() {
        return Err(PyFileNotFoundError::new_err(format!(
            "{}: no such mesh file",
            mesh_path.display()
        )));
    }
    let settings = FsdProbeSettings {
        beam_sigma_wavelengths: beam_sigma,
        search_radius_sigmas: search_radius,
        extent,
        resolution,
        samples,
        seed,
        ..FsdProbeSettings::new(
            DVec3::from_array(origin),
            DVec3::from_array(direction),
            DVec3::from_array(up),
            wavelength(wavelength_value)?,
        )
    };
    let mut probe = convert(
        py,
        py.detach(|| catch(|| fsd_probe(meshio::load_mesh(&mesh_path)?, &settings))),
    )?;
    let d = PyDict::new(py);
    let n = resolution;
    // Moved into NumPy, not copied (a large grid would need its memory twice).
    let grid = std::mem::take(&mut probe.grid);
    d.set_item("lobe", PyArray1::from_vec(py, grid).reshape([n, n])?)?;
    let rows = std::mem::take(&mut probe.samples).into_flattened();
    d.set_item(
        "samples",
        PyArray1::from_vec(py, rows).reshape([samples, 5])?,
    )?;
    d.set_item("fsd", probe.lobe.is_some())?;
    d.set_item("edge_count", probe.edge_count())?;
    let p = probe.powers;
    d.set_item("P_obstacle", p.map_or(0.0, |q| q.obstacle))?;
    d.set_item("P_diffracted", p.map_or(0.0, |q| q.diffracted))?;
    d.set_item("P_central", p.map_or(0.0, |q| q.central))?;
    d.set_item("surface_fraction", p.map_or(1.0, |q| q.surface_fraction))?;
    let f = probe.frame;
    let frame = PyDict::new(py);
    for (k, v) in [("origin", f.origin), ("x", f.x), ("y", f.y), ("z", f.z)] {
        frame.set_item(k, v.to_array())?;
    }
    d.set_item("frame", frame)?;
    d.set_item("direction_map", babinet::optics::fsd::DIRECTION_MAP)?;
    d.set_item("wavelength_m", probe.params.wavelength)?;
    d.set_item("beam_sigma_m", probe.params.beam_sigma)?;
    d.set_item("search_radius_m", probe.search_radius)?;
    Ok(d)
}
