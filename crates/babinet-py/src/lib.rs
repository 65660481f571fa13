//! Python bindings of the babinet engine: the native module `babinet._babinet`. The public,
//! typed API is the pure-Python package `babinet` (python/babinet) on top of it.

mod bsdfs;
mod builder;
mod errors;
mod film;
mod fsd;
mod meshes;
mod render;
mod scene;
mod spectra;

use pyo3::prelude::*;

#[pymodule]
fn _babinet(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("SceneError", m.py().get_type::<errors::SceneError>())?;
    m.add_class::<scene::Scene>()?;
    m.add_class::<builder::SceneBuilder>()?;
    m.add_class::<spectra::Spectrum>()?;
    m.add_class::<bsdfs::Bsdf>()?;
    m.add_function(wrap_pyfunction!(spectra::spectrum_uniform, m)?)?;
    m.add_function(wrap_pyfunction!(spectra::spectrum_rgb, m)?)?;
    m.add_function(wrap_pyfunction!(spectra::spectrum_piecewise, m)?)?;
    m.add_function(wrap_pyfunction!(spectra::spectrum_blackbody, m)?)?;
    m.add_function(wrap_pyfunction!(spectra::spectrum_lines, m)?)?;
    m.add_function(wrap_pyfunction!(bsdfs::bsdf_diffuse, m)?)?;
    m.add_function(wrap_pyfunction!(bsdfs::bsdf_conductor, m)?)?;
    m.add_function(wrap_pyfunction!(bsdfs::bsdf_dielectric, m)?)?;
    m.add_function(wrap_pyfunction!(bsdfs::bsdf_twosided, m)?)?;
    m.add_function(wrap_pyfunction!(render::render, m)?)?;
    m.add_function(wrap_pyfunction!(film::resolve_rgb, m)?)?;
    m.add_function(wrap_pyfunction!(film::resolve_mono, m)?)?;
    m.add_function(wrap_pyfunction!(meshes::load_mesh, m)?)?;
    m.add_function(wrap_pyfunction!(fsd::fsd_probe_mesh, m)?)?;
    Ok(())
}
