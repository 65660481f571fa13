//! Surface BSDFs in Mitsuba 3's conventions, evaluated at one wavelength.
//!
//! Directions are in the local shading frame (z = shading normal). `wo` points toward the previous
//! path vertex (the camera side), `wi` toward the next one (the light side); both unit length.

use crate::spectrum::Spectrum;
use glam::{DVec2, DVec3};

/// A sampled continuation direction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BsdfSample {
    /// Local direction toward the next vertex.
    pub wi: DVec3,
    /// f(wo, wi)·|cos θi| / pdf (for delta lobes: the lobe's weight, e.g. Fresnel-weighted).
    pub weight: f64,
    /// Solid-angle density (for delta lobes: the discrete probability of the chosen lobe).
    pub pdf: f64,
    /// True when the sampled lobe is a Dirac delta (no MIS, no NEE through it).
    pub delta: bool,
}

#[derive(Debug, Clone, PartialEq)]
pub enum Bsdf {
    /// Lambertian reflector (Mitsuba `diffuse`), one-sided.
    Diffuse { reflectance: Spectrum },
    /// Smooth conductor (Mitsuba `conductor`) with complex IOR η + iκ relative to the exterior.
    Conductor { eta: Spectrum, k: Spectrum, specular_reflectance: Spectrum },
    /// Smooth dielectric interface (Mitsuba `dielectric`) with reflection and transmission.
    Dielectric { int_ior: f64, ext_ior: f64, specular_reflectance: Spectrum, specular_transmittance: Spectrum },
    /// Different BSDFs on the two sides (Mitsuba `twosided`; with one child, both sides use it).
    TwoSided { front: Box<Bsdf>, back: Box<Bsdf> },
}

impl Bsdf {
    /// f(wo, wi)·|cos θi| at wavelength `lambda` (metres); zero for delta lobes.
    pub fn eval(&self, lambda: f64, wo: DVec3, wi: DVec3) -> f64 {
        match self {
            Bsdf::Diffuse { reflectance } => {
                if wo.z <= 0.0 || wi.z <= 0.0 {
                    0.0
                } else {
                    reflectance.eval(lambda).clamp(0.0, 1.0) * std::f64::consts::FRAC_1_PI * wi.z
                }
            }
            _ => 0.0,
        }
    }

    /// Solid-angle density with which `sample` produces `wi`; zero for delta lobes.
    pub fn pdf(&self, lambda: f64, wo: DVec3, wi: DVec3) -> f64 {
        let _ = lambda;
        match self {
            Bsdf::Diffuse { .. } => {
                if wo.z <= 0.0 {
                    0.0
                } else {
                    crate::math::warp::cosine_hemisphere_pdf(wi.z)
                }
            }
            _ => 0.0,
        }
    }

    /// Samples `wi` given `wo`; `u_lobe` chooses among lobes, `u` the direction.
    pub fn sample(&self, lambda: f64, wo: DVec3, u_lobe: f64, u: DVec2) -> Option<BsdfSample> {
        let _ = u_lobe;
        match self {
            Bsdf::Diffuse { reflectance } => {
                if wo.z <= 0.0 {
                    return None;
                }
                let wi = crate::math::warp::square_to_cosine_hemisphere(u);
                let pdf = crate::math::warp::cosine_hemisphere_pdf(wi.z);
                if pdf <= 0.0 {
                    return None;
                }
                Some(BsdfSample { wi, weight: reflectance.eval(lambda).clamp(0.0, 1.0), pdf, delta: false })
            }
            _ => None,
        }
    }

    /// True if every lobe is a Dirac delta (NEE is pointless there).
    pub fn is_delta(&self) -> bool {
        match self {
            Bsdf::Diffuse { .. } => false,
            Bsdf::Conductor { .. } | Bsdf::Dielectric { .. } => true,
            Bsdf::TwoSided { front, back } => front.is_delta() && back.is_delta(),
        }
    }
}

impl Default for Bsdf {
    /// Mitsuba 3's default for a shape without a BSDF: diffuse with reflectance 0.5.
    fn default() -> Self {
        Bsdf::Diffuse { reflectance: Spectrum::Uniform(0.5) }
    }
}
