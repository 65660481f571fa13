//! Emitters in Mitsuba 3's conventions: point, spot, directional, area and directional-area
//! (collimated beam) lights.
//! Quantities are spectral (per unit wavelength for continuous spectra, integrated for lines).

pub mod area;
pub mod directional;
pub mod directional_area;
pub mod point;
pub mod spot;

pub use area::AreaEmitter;
pub use directional_area::DirectionalAreaEmitter;
pub use spot::SpotProfile;

use crate::geometry::Transform;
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

/// A ray leaving an emitter, for light tracing and BDPT light subpaths.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EmissionSample {
    pub origin: DVec3,
    /// Unit direction of travel.
    pub direction: DVec3,
    /// Unit surface normal at `origin` for area lights, the travel direction for directional
    /// lights, zero for point and spot lights.
    pub normal: DVec3,
    /// Area density of `origin` (1 when the position is a delta: point, spot).
    pub pdf_pos: f64,
    /// Solid-angle density of `direction` (1 when the direction is a delta: directional).
    pub pdf_dir: f64,
    pub delta_pos: bool,
    pub delta_dir: bool,
    /// Emitted quantity · cos θ / (pdf_pos · pdf_dir): the power this ray carries (its mean
    /// over samples is the emitter's power).
    pub weight: f64,
}

/// Bounding sphere of the scene; directional lights emit through its cross-section.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SceneSphere {
    pub center: DVec3,
    pub radius: f64,
}

// `Spot` carries its 4×4 transform and inverse inline; emitters are few, so boxing buys nothing.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq)]
pub enum Emitter {
    /// Isotropic point light (Mitsuba `point`), intensity in W/(sr·m) per wavelength.
    Point {
        position: DVec3,
        intensity: Spectrum,
    },
    /// Spot light (Mitsuba `spot`): local +z is the axis; linear falloff in angle between
    /// `beam_width` and `cutoff_angle` (degrees).
    Spot {
        to_world: Transform,
        intensity: Spectrum,
        cutoff_angle_deg: f64,
        beam_width_deg: f64,
    },
    /// Distant light (Mitsuba `directional`): `direction` is where the light travels.
    Directional {
        direction: DVec3,
        irradiance: Spectrum,
    },
    Area(AreaEmitter),
    /// Collimated beam leaving a flat shape along its normal (Mitsuba `directionalarea`); the
    /// spectrum is the exitance (W/m² per unit wavelength).
    DirectionalArea(DirectionalAreaEmitter),
}

impl Emitter {
    /// The emission spectrum (for wavelength sampling).
    pub fn spectrum(&self) -> &Spectrum {
        match self {
            Emitter::Point { intensity, .. } | Emitter::Spot { intensity, .. } => intensity,
            Emitter::Directional { irradiance, .. } => irradiance,
            Emitter::Area(a) => &a.radiance,
            Emitter::DirectionalArea(d) => d.exitance(),
        }
    }

    pub fn is_delta(&self) -> bool {
        !matches!(self, Emitter::Area(_))
    }

    /// Samples direct illumination at `reference` (world space): `value` is the incident
    /// radiance over the solid-angle pdf for area lights, I·falloff/r² for point and spot
    /// lights, E for directional and directional-area lights (those four are deltas, pdf 1). Area
    /// lights return `None` when the sampled point faces away from `reference`, directional-area
    /// lights when `reference` is outside the beam.
    pub fn sample_direct(
        &self,
        reference: DVec3,
        lambda: f64,
        measure: SpectralMeasure,
        u: DVec2,
    ) -> Option<EmitterSample> {
        let q = self.spectrum().eval_emission(lambda, measure);
        match self {
            Emitter::Point { position, .. } => point::sample_direct(*position, q, reference),
            Emitter::Spot {
                to_world,
                cutoff_angle_deg,
                beam_width_deg,
                ..
            } => spot::sample_direct(
                to_world,
                q,
                SpotProfile::from_degrees(*cutoff_angle_deg, *beam_width_deg),
                reference,
            ),
            Emitter::Directional { direction, .. } => {
                directional::sample_direct(*direction, q, reference)
            }
            Emitter::Area(a) => a.sample_direct(q, reference, u),
            Emitter::DirectionalArea(d) => d.sample_direct(q, reference),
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

    /// Solid-angle density with which `sample_direct` from `reference` picks point `p`
    /// (geometric normal `ng`) on this area emitter; zero when the emitter faces away from
    /// `reference`, and for delta lights.
    pub fn pdf_direct(&self, reference: DVec3, p: DVec3, ng: DVec3) -> f64 {
        match self {
            Emitter::Area(a) => a.pdf_direct(reference, p, ng),
            _ => 0.0,
        }
    }

    /// Samples a ray leaving the emitter (position from `u_pos`, direction from `u_dir`) for
    /// light tracing. `bounds` is only used by directional lights.
    pub fn sample_emission(
        &self,
        u_pos: DVec2,
        u_dir: DVec2,
        lambda: f64,
        measure: SpectralMeasure,
        bounds: &SceneSphere,
    ) -> Option<EmissionSample> {
        let q = self.spectrum().eval_emission(lambda, measure);
        match self {
            Emitter::Point { position, .. } => Some(point::sample_emission(*position, q, u_dir)),
            Emitter::Spot {
                to_world,
                cutoff_angle_deg,
                beam_width_deg,
                ..
            } => spot::sample_emission(
                to_world,
                q,
                SpotProfile::from_degrees(*cutoff_angle_deg, *beam_width_deg),
                u_dir,
            ),
            Emitter::Directional { direction, .. } => {
                directional::sample_emission(*direction, q, bounds, u_pos)
            }
            Emitter::Area(a) => a.sample_emission(q, u_pos, u_dir),
            Emitter::DirectionalArea(d) => d.sample_emission(q, u_pos),
        }
    }

    /// Densities (pdf_pos, pdf_dir) with which `sample_emission` produces a ray from `origin`
    /// (surface normal `normal` for area lights) along unit `direction`: the reverse-path
    /// densities BDPT needs. Delta components report 1, like [`EmissionSample`].
    pub fn pdf_emission(
        &self,
        origin: DVec3,
        normal: DVec3,
        direction: DVec3,
        bounds: &SceneSphere,
    ) -> (f64, f64) {
        let _ = origin;
        match self {
            Emitter::Point { .. } => (1.0, crate::math::warp::UNIFORM_SPHERE_PDF),
            Emitter::Spot {
                to_world,
                cutoff_angle_deg,
                beam_width_deg,
                ..
            } => {
                let profile = SpotProfile::from_degrees(*cutoff_angle_deg, *beam_width_deg);
                (
                    1.0,
                    spot::pdf_emission_direction(to_world, profile, direction),
                )
            }
            Emitter::Directional { .. } => {
                let area = std::f64::consts::PI * bounds.radius * bounds.radius;
                (if area > 0.0 { 1.0 / area } else { 0.0 }, 1.0)
            }
            Emitter::Area(a) => {
                let pos = if a.total_area > 0.0 {
                    1.0 / a.total_area
                } else {
                    0.0
                };
                (
                    pos,
                    crate::math::warp::cosine_hemisphere_pdf(normal.dot(direction)),
                )
            }
            Emitter::DirectionalArea(d) => d.pdf_emission(),
        }
    }

    /// Emitted power at λ (W per unit wavelength, or W in a line): the weight for
    /// power-proportional light selection. Directional lights count the power crossing the
    /// scene's bounding sphere.
    pub fn power(&self, lambda: f64, measure: SpectralMeasure, bounds: &SceneSphere) -> f64 {
        let q = self.spectrum().eval_emission(lambda, measure);
        match self {
            Emitter::Point { .. } => point::power(q),
            Emitter::Spot {
                cutoff_angle_deg,
                beam_width_deg,
                ..
            } => spot::power(
                q,
                SpotProfile::from_degrees(*cutoff_angle_deg, *beam_width_deg),
            ),
            Emitter::Directional { .. } => directional::power(q, bounds),
            Emitter::Area(a) => a.power(q),
            Emitter::DirectionalArea(d) => d.power(q),
        }
    }
}
