//! Spectra from Python: wavelengths in nanometres at this boundary, metres inside the engine.

use crate::errors::guarded;
use babinet::spectrum::Spectrum as EngineSpectrum;
use numpy::PyReadonlyArray1;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

const NM: f64 = 1e-9;

/// An engine spectrum (build it with the `spectrum_*` functions; the Python layer's
/// `babinet.Spectrum` does that for you).
#[pyclass(frozen, module = "babinet._babinet")]
#[derive(Clone)]
pub struct Spectrum(pub EngineSpectrum);

#[pymethods]
impl Spectrum {
    fn __repr__(&self) -> String {
        format!("{:?}", self.0)
    }
}

fn wrap(py: Python<'_>, f: impl FnOnce() -> babinet::Result<EngineSpectrum>) -> PyResult<Spectrum> {
    guarded(py, f).map(Spectrum)
}

/// Copies a 1-D float64 array (any stride) to a Vec.
fn to_vec(a: &PyReadonlyArray1<'_, f64>) -> Vec<f64> {
    a.as_array().iter().copied().collect()
}

/// The same value at every wavelength.
#[pyfunction]
pub fn spectrum_uniform(py: Python<'_>, value: f64) -> PyResult<Spectrum> {
    wrap(py, || EngineSpectrum::uniform(value))
}

/// A linear-sRGB colour uplifted to a smooth spectrum: as an emission (× D65, unbounded) when
/// `illuminant`, else as a reflectance (clamped to [0, 1]).
#[pyfunction]
pub fn spectrum_rgb(py: Python<'_>, rgb: [f64; 3], illuminant: bool) -> PyResult<Spectrum> {
    wrap(py, || {
        if illuminant {
            EngineSpectrum::rgb_illuminant(rgb)
        } else {
            EngineSpectrum::rgb_reflectance(rgb)
        }
    })
}

/// Piecewise linear over strictly increasing wavelengths in nm; zero outside the range.
#[pyfunction]
pub fn spectrum_piecewise(
    py: Python<'_>,
    wavelengths_nm: PyReadonlyArray1<'_, f64>,
    values: PyReadonlyArray1<'_, f64>,
) -> PyResult<Spectrum> {
    let w: Vec<f64> = to_vec(&wavelengths_nm)
        .into_iter()
        .map(|x| x * NM)
        .collect();
    let v = to_vec(&values);
    wrap(py, || EngineSpectrum::piecewise_linear(w, v))
}

/// Planck's law at `temperature` kelvin (W·m⁻²·sr⁻¹·nm⁻¹) times `scale`.
#[pyfunction]
pub fn spectrum_blackbody(py: Python<'_>, temperature: f64, scale: f64) -> PyResult<Spectrum> {
    if !scale.is_finite() {
        return Err(PyValueError::new_err(format!(
            "invalid blackbody: scale {scale} must be finite"
        )));
    }
    wrap(py, || {
        EngineSpectrum::blackbody(temperature).map(|s| s.scaled(scale))
    })
}

/// Dirac lines at `wavelengths_nm` with integrated `weights` (≥ 0).
#[pyfunction]
pub fn spectrum_lines(
    py: Python<'_>,
    wavelengths_nm: PyReadonlyArray1<'_, f64>,
    weights: PyReadonlyArray1<'_, f64>,
) -> PyResult<Spectrum> {
    let w = to_vec(&wavelengths_nm);
    let v = to_vec(&weights);
    if w.len() != v.len() {
        return Err(PyValueError::new_err(format!(
            "invalid spectrum: {} line wavelengths and {} weights",
            w.len(),
            v.len()
        )));
    }
    let lines = w.into_iter().map(|x| x * NM).zip(v).collect();
    wrap(py, || EngineSpectrum::lines(lines))
}
