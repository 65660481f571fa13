//! Surface BSDFs in Mitsuba 3's conventions, evaluated at one wavelength.
//!
//! Directions are in the local shading frame (z = shading normal). `wo` points toward the previous
//! path vertex (the camera side), `wi` toward the next one (the light side); both unit length.

pub mod conductor;
pub mod dielectric;
pub mod diffuse;
pub mod fresnel;
pub mod twosided;

use crate::spectrum::Spectrum;
use glam::{DVec2, DVec3};

/// Which quantity a path carries; among these BSDFs only dielectric refraction tells them apart
/// (radiance picks up η_ti², importance does not). Light paths with shading normals also need
/// Veach's adjoint correction |wo·n_s||wi·n_g| / (|wo·n_g||wi·n_s|), wo toward the previous
/// vertex (Veach 1997, §5.3; pbrt-v3 `CorrectShadingNormal`); it needs the geometric normal, so
/// the integrator applies it (`integrators::bdpt`), not the local-frame BSDF.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum TransportMode {
    /// Camera paths (path tracer, camera subpaths of BDPT): radiance.
    #[default]
    Radiance,
    /// Light paths (light tracer, light subpaths of BDPT): importance, the adjoint quantity.
    Importance,
}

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
    Conductor {
        eta: Spectrum,
        k: Spectrum,
        specular_reflectance: Spectrum,
    },
    /// Smooth dielectric interface (Mitsuba `dielectric`) with reflection and transmission.
    Dielectric {
        int_ior: f64,
        ext_ior: f64,
        specular_reflectance: Spectrum,
        specular_transmittance: Spectrum,
    },
    /// Different BSDFs on the two sides (Mitsuba `twosided`; with one child, both sides use it).
    TwoSided { front: Box<Bsdf>, back: Box<Bsdf> },
}

impl Bsdf {
    /// Mitsuba 3's `twosided` with one child: the same BSDF on both sides.
    pub fn two_sided(child: Bsdf) -> Bsdf {
        Bsdf::TwoSided {
            front: Box::new(child.clone()),
            back: Box::new(child),
        }
    }

    /// f(wo, wi)·|cos θi| at wavelength `lambda` (metres); zero for delta lobes.
    pub fn eval(&self, lambda: f64, wo: DVec3, wi: DVec3) -> f64 {
        match self {
            Bsdf::Diffuse { reflectance } => diffuse::eval(albedo(reflectance, lambda), wo, wi),
            Bsdf::Conductor { .. } | Bsdf::Dielectric { .. } => 0.0,
            Bsdf::TwoSided { front, back } => {
                if wo.z > 0.0 {
                    front.eval(lambda, wo, wi)
                } else if wo.z < 0.0 {
                    back.eval(lambda, twosided::flip(wo), twosided::flip(wi))
                } else {
                    0.0
                }
            }
        }
    }

    /// Solid-angle density with which `sample` produces `wi`; zero for delta lobes.
    // No current lobe's density depends on λ; the parameter is part of the interface.
    #[allow(clippy::only_used_in_recursion)]
    pub fn pdf(&self, lambda: f64, wo: DVec3, wi: DVec3) -> f64 {
        match self {
            Bsdf::Diffuse { .. } => diffuse::pdf(wo, wi),
            Bsdf::Conductor { .. } | Bsdf::Dielectric { .. } => 0.0,
            Bsdf::TwoSided { front, back } => {
                if wo.z > 0.0 {
                    front.pdf(lambda, wo, wi)
                } else if wo.z < 0.0 {
                    back.pdf(lambda, twosided::flip(wo), twosided::flip(wi))
                } else {
                    0.0
                }
            }
        }
    }

    /// Samples `wi` given `wo` for a camera path ([`TransportMode::Radiance`]); `u_lobe` chooses
    /// among lobes, `u` the direction.
    pub fn sample(&self, lambda: f64, wo: DVec3, u_lobe: f64, u: DVec2) -> Option<BsdfSample> {
        self.sample_mode(lambda, wo, u_lobe, u, TransportMode::Radiance)
    }

    /// Like [`Bsdf::sample`] for either transport direction. Only dielectric refraction depends
    /// on `mode` (radiance carries the 1/η² solid-angle compression, importance does not; see
    /// [`dielectric::Dielectric::sample`]).
    pub fn sample_mode(
        &self,
        lambda: f64,
        wo: DVec3,
        u_lobe: f64,
        u: DVec2,
        mode: TransportMode,
    ) -> Option<BsdfSample> {
        match self {
            Bsdf::Diffuse { reflectance } => diffuse::sample(albedo(reflectance, lambda), wo, u),
            Bsdf::Conductor {
                eta,
                k,
                specular_reflectance,
            } => conductor::sample(
                eta.eval(lambda),
                k.eval(lambda),
                specular_reflectance.eval(lambda).max(0.0),
                wo,
            ),
            Bsdf::Dielectric {
                int_ior,
                ext_ior,
                specular_reflectance,
                specular_transmittance,
            } => {
                let d = dielectric::Dielectric {
                    eta: int_ior / ext_ior,
                    specular_reflectance: specular_reflectance.eval(lambda).max(0.0),
                    specular_transmittance: specular_transmittance.eval(lambda).max(0.0),
                };
                d.sample(wo, u_lobe, mode)
            }
            Bsdf::TwoSided { front, back } => {
                if wo.z > 0.0 {
                    front.sample_mode(lambda, wo, u_lobe, u, mode)
                } else if wo.z < 0.0 {
                    let mut s = back.sample_mode(lambda, twosided::flip(wo), u_lobe, u, mode)?;
                    s.wi = twosided::flip(s.wi);
                    Some(s)
                } else {
                    None
                }
            }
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

    /// True if some side scatters by a Dirac delta (a mirror or glass face).
    pub fn has_delta_lobe(&self) -> bool {
        match self {
            Bsdf::TwoSided { front, back } => front.has_delta_lobe() || back.has_delta_lobe(),
            b => b.is_delta(),
        }
    }
}

/// Diffuse reflectance at λ, clamped to [0, 1] so that no spectrum can create energy.
fn albedo(reflectance: &Spectrum, lambda: f64) -> f64 {
    reflectance.eval(lambda).clamp(0.0, 1.0)
}

impl Default for Bsdf {
    /// Mitsuba 3's default for a shape without a BSDF: diffuse with reflectance 0.5.
    fn default() -> Self {
        Bsdf::Diffuse {
            reflectance: Spectrum::Uniform(0.5),
        }
    }
}
