//! Raw film sums → images, with exactly the engine's arithmetic (`Film::means`, `linear_rgb`), so
//! an image resolved here equals the CLI's `.npy` bit for bit.

use babinet::spectrum::xyz_to_linear_srgb;
use numpy::{IntoPyArray, PyArray2, PyArray3, PyReadonlyArray2, PyReadonlyArray3};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

fn check_shape(sums: &[usize], counts: &[usize]) -> PyResult<()> {
    if sums[..2] != counts[..2] {
        return Err(PyValueError::new_err(format!(
            "film sums {sums:?} and counts {counts:?} differ in size"
        )));
    }
    Ok(())
}

/// Linear sRGB [H, W, 3] from CIE XYZ sums [H, W, 3] and sample counts [H, W] (0 where empty).
#[pyfunction]
pub fn resolve_rgb<'py>(
    py: Python<'py>,
    sums: PyReadonlyArray3<'py, f64>,
    counts: PyReadonlyArray2<'py, u32>,
) -> PyResult<Bound<'py, PyArray3<f64>>> {
    let (s, c) = (sums.as_array(), counts.as_array());
    check_shape(s.shape(), c.shape())?;
    if s.shape()[2] != 3 {
        return Err(PyValueError::new_err("RGB film sums need 3 channels (XYZ)"));
    }
    let mut out = numpy::ndarray::Array3::<f64>::zeros(s.raw_dim());
    for ((y, x), &n) in c.indexed_iter() {
        if n > 0 {
            let xyz = [0, 1, 2].map(|k| s[[y, x, k]] / n as f64);
            let rgb = xyz_to_linear_srgb(xyz);
            for k in 0..3 {
                out[[y, x, k]] = rgb[k];
            }
        }
    }
    Ok(out.into_pyarray(py))
}

/// Monochrome means [H, W] from sums [H, W] and sample counts [H, W] (0 where empty).
#[pyfunction]
pub fn resolve_mono<'py>(
    py: Python<'py>,
    sums: PyReadonlyArray2<'py, f64>,
    counts: PyReadonlyArray2<'py, u32>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let (s, c) = (sums.as_array(), counts.as_array());
    check_shape(s.shape(), c.shape())?;
    let mut out = numpy::ndarray::Array2::<f64>::zeros(s.raw_dim());
    for ((y, x), &n) in c.indexed_iter() {
        if n > 0 {
            out[[y, x]] = s[[y, x]] / n as f64;
        }
    }
    Ok(out.into_pyarray(py))
}
