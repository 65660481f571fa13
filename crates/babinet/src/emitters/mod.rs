//! Emitters in Mitsuba 3's conventions: point, spot, directional and area lights.
//! Quantities are spectral (per unit wavelength for continuous spectra, integrated for lines).

use crate::geometry::{Transform, TriangleMesh};
use crate::spectrum::{SpectralMeasure, Spectrum};
use glam::{DVec2, DVec3};

/// A direct-lighting sample toward an emitter, seen from a reference point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EmitterSample {
    /// Point on the emitter (for directional lights: `ref + wi·dist` with `dist` = ∞ is not
    /// representable, so `p` is unused there).
    pub p: DVec3,
    /// Unit direction from the reference point toward the emitter.
    pub wi: DVec3,
    /// Distance to `p` (f64::INFINITY for directional lights).
    pub dist: f64,
    /// Incident radiance (or intensity/r², irradiance for delta lights) divided by `pdf`
    /// (pdf = 1 for delta lights): the contribution before the BSDF.
    pub value: f64,
    /// Solid-angle density of this sample; 1 for delta lights.
    pub pdf: f64,
    pub delta: bool,
}

/// Area emitter on one shape: uniform radiance on the front side (where the normal points).
#[derive(Debug, Clone, PartialEq)]
pub struct AreaEmitter {
    /// Index of the shape in the scene.
    pub shape: usize,
    pub radiance: Spectrum,
    /// World-space triangles of the emitting shape.
    pub triangles: Vec<[DVec3; 3]>,
    pub triangle_cdf: Vec<f64>,
    pub total_area: f64,
}

#[derive(Debug, Clone, PartialEq)]
pub enum Emitter {
    /// Isotropic point light (Mitsuba `point`), intensity in W/(sr·m) per wavelength.
    Point { position: DVec3, intensity: Spectrum },
    /// Spot light (Mitsuba `spot`): local +z is the axis; linear falloff in angle between
    /// `beam_width` and `cutoff_angle` (degrees).
    Spot { to_world: Transform, intensity: Spectrum, cutoff_angle_deg: f64, beam_width_deg: f64 },
    /// Distant light (Mitsuba `directional`): `direction` is where the light travels.
    Directional { direction: DVec3, irradiance: Spectrum },
    Area(AreaEmitter),
}

impl AreaEmitter {
    pub fn new(shape: usize, mesh: &TriangleMesh, radiance: Spectrum) -> Self {
        let triangles: Vec<[DVec3; 3]> = (0..mesh.triangle_count()).map(|t| mesh.vertices(t)).collect();
        let mut acc = 0.0;
        let mut triangle_cdf = Vec::with_capacity(triangles.len());
        for t in &triangles {
            acc += 0.5 * (t[1] - t[0]).cross(t[2] - t[0]).length();
            triangle_cdf.push(acc);
        }
        AreaEmitter { shape, radiance, triangles, triangle_cdf, total_area: acc }
    }
}

impl Emitter {
    /// The emission spectrum (for wavelength sampling).
    pub fn spectrum(&self) -> &Spectrum {
        match self {
            Emitter::Point { intensity, .. } | Emitter::Spot { intensity, .. } => intensity,
            Emitter::Directional { irradiance, .. } => irradiance,
            Emitter::Area(a) => &a.radiance,
        }
    }

    pub fn is_delta(&self) -> bool {
        !matches!(self, Emitter::Area(_))
    }

    /// Samples direct illumination at `reference` (world space).
    pub fn sample_direct(&self, reference: DVec3, lambda: f64, measure: SpectralMeasure, u: DVec2) -> Option<EmitterSample> {
        let _ = u;
        match self {
            Emitter::Point { position, intensity } => {
                let d = *position - reference;
                let dist2 = d.length_squared();
                if dist2 <= 0.0 {
                    return None;
                }
                let dist = dist2.sqrt();
                Some(EmitterSample {
                    p: *position,
                    wi: d / dist,
                    dist,
                    value: intensity.eval_emission(lambda, measure) / dist2,
                    pdf: 1.0,
                    delta: true,
                })
            }
            _ => None,
        }
    }

    /// Radiance leaving an area emitter at a point with geometric normal `ng` toward `w` (unit,
    /// world space, pointing away from the emitter). Zero on the back side and for delta lights.
    pub fn eval_area(&self, lambda: f64, measure: SpectralMeasure, ng: DVec3, w: DVec3) -> f64 {
        match self {
            Emitter::Area(a) if ng.dot(w) > 0.0 => a.radiance.eval_emission(lambda, measure),
            _ => 0.0,
        }
    }

    /// Solid-angle density with which `sample_direct` from `reference` picks point `p` (normal
    /// `ng`) on this area emitter.
    pub fn pdf_direct(&self, reference: DVec3, p: DVec3, ng: DVec3) -> f64 {
        match self {
            Emitter::Area(a) => {
                let d = p - reference;
                let dist2 = d.length_squared();
                let cos = (ng.dot(d) / dist2.sqrt()).abs();
                if cos <= 0.0 || a.total_area <= 0.0 {
                    0.0
                } else {
                    dist2 / (cos * a.total_area)
                }
            }
            _ => 0.0,
        }
    }
}
