//! Mesh files (PLY, OBJ) to NumPy arrays, for `SceneBuilder` or for analysis.

use crate::errors::{catch, convert};
use babinet::scene::meshio;
use numpy::{PyArray1, PyArrayMethods};
use pyo3::exceptions::PyFileNotFoundError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;

/// Reads a `.ply` or `.obj` mesh as stored (file frame): a dict with `positions` float32
/// [n, 3], `indices` uint32 [m, 3], and `normals` float32 [n, 3] / `uvs` float32 [n, 2] or None.
#[pyfunction]
pub fn load_mesh(py: Python<'_>, path: PathBuf) -> PyResult<Bound<'_, PyDict>> {
    if !path.is_file() {
        return Err(PyFileNotFoundError::new_err(format!(
            "{}: no such mesh file",
            path.display()
        )));
    }
    let mesh = convert(py, py.detach(|| catch(|| meshio::load_mesh(&path))))?;
    let n = mesh.positions.len();
    let flat3 = |v: &[glam::Vec3]| -> Vec<f32> { v.iter().flat_map(|p| p.to_array()).collect() };
    let d = PyDict::new(py);
    d.set_item(
        "positions",
        PyArray1::from_vec(py, flat3(&mesh.positions)).reshape([n, 3])?,
    )?;
    let idx: Vec<u32> = mesh.indices.iter().flatten().copied().collect();
    d.set_item(
        "indices",
        PyArray1::from_vec(py, idx).reshape([mesh.indices.len(), 3])?,
    )?;
    let normals = match &mesh.normals {
        Some(v) => Some(PyArray1::from_vec(py, flat3(v)).reshape([n, 3])?),
        None => None,
    };
    d.set_item("normals", normals)?;
    let uvs = match &mesh.uvs {
        Some(v) => {
            let flat: Vec<f32> = v.iter().flat_map(|p| p.to_array()).collect();
            Some(PyArray1::from_vec(py, flat).reshape([n, 2])?)
        }
        None => None,
    };
    d.set_item("uvs", uvs)?;
    Ok(d)
}
