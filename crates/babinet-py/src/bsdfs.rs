//! BSDFs from Python (Mitsuba 3's `diffuse`, `conductor`, `dielectric`, `twosided`).

use crate::spectra::Spectrum;
use babinet::optics::bsdf::Bsdf as EngineBsdf;
use babinet::spectrum::materials::{conductor_names, dielectric_names, named_conductor, named_ior};
use babinet::spectrum::Spectrum as EngineSpectrum;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// An engine BSDF (build it with the `bsdf_*` functions; `babinet.Bsdf` does that for you).
#[pyclass(frozen, module = "babinet._babinet")]
#[derive(Clone)]
pub struct Bsdf(pub EngineBsdf);

#[pymethods]
impl Bsdf {
    fn __repr__(&self) -> String {
        format!("{:?}", self.0)
    }
}

/// Lambertian reflector.
#[pyfunction]
pub fn bsdf_diffuse(reflectance: &Spectrum) -> Bsdf {
    Bsdf(EngineBsdf::Diffuse {
        reflectance: reflectance.0.clone(),
    })
}

/// Smooth conductor: a named `material` (e.g. "Cu", "Au", "Al") or `eta` and `k`; neither is a
/// perfect mirror (η = 0, κ = 1).
#[pyfunction]
#[pyo3(signature = (material, eta, k, specular_reflectance))]
pub fn bsdf_conductor(
    material: Option<&str>,
    eta: Option<&Spectrum>,
    k: Option<&Spectrum>,
    specular_reflectance: &Spectrum,
) -> PyResult<Bsdf> {
    let (eta, k) = match material {
        Some(name) if name != "none" => {
            if eta.is_some() || k.is_some() {
                return Err(PyValueError::new_err(
                    "conductor: give either material or eta/k, not both",
                ));
            }
            named_conductor(name).ok_or_else(|| {
                PyValueError::new_err(format!(
                    "conductor: unknown material '{name}' (known: {})",
                    conductor_names().collect::<Vec<_>>().join(", ")
                ))
            })?
        }
        _ => (
            eta.map_or(EngineSpectrum::Uniform(0.0), |s| s.0.clone()),
            k.map_or(EngineSpectrum::Uniform(1.0), |s| s.0.clone()),
        ),
    };
    Ok(Bsdf(EngineBsdf::Conductor {
        eta,
        k,
        specular_reflectance: specular_reflectance.0.clone(),
    }))
}

/// An index of refraction given as a number or a Mitsuba material name ("bk7", "air", "water"…).
#[derive(FromPyObject)]
pub enum Ior {
    Value(f64),
    Name(String),
}

fn resolve_ior(what: &str, ior: Ior) -> PyResult<f64> {
    let v = match ior {
        Ior::Value(v) => v,
        Ior::Name(n) => named_ior(&n).ok_or_else(|| {
            PyValueError::new_err(format!(
                "dielectric: unknown {what} '{n}' (known: {})",
                dielectric_names().collect::<Vec<_>>().join(", ")
            ))
        })?,
    };
    if !(v.is_finite() && v > 0.0) {
        return Err(PyValueError::new_err(format!(
            "dielectric: {what} {v} must be positive and finite"
        )));
    }
    Ok(v)
}

/// Smooth dielectric interface (reflection and refraction).
#[pyfunction]
pub fn bsdf_dielectric(
    int_ior: Ior,
    ext_ior: Ior,
    specular_reflectance: &Spectrum,
    specular_transmittance: &Spectrum,
) -> PyResult<Bsdf> {
    Ok(Bsdf(EngineBsdf::Dielectric {
        int_ior: resolve_ior("int_ior", int_ior)?,
        ext_ior: resolve_ior("ext_ior", ext_ior)?,
        specular_reflectance: specular_reflectance.0.clone(),
        specular_transmittance: specular_transmittance.0.clone(),
    }))
}

/// `front` on the side of the geometric normal, `back` (default: `front`) on the other.
#[pyfunction]
#[pyo3(signature = (front, back=None))]
pub fn bsdf_twosided(front: &Bsdf, back: Option<&Bsdf>) -> Bsdf {
    match back {
        None => Bsdf(EngineBsdf::two_sided(front.0.clone())),
        Some(b) => Bsdf(EngineBsdf::TwoSided {
            front: Box::new(front.0.clone()),
            back: Box::new(b.0.clone()),
        }),
    }
}
