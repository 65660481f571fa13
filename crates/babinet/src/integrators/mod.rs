//! Light-transport integrators. A path vertex carries the wavelength and a footprint so that
//! wave interactions (free-space diffraction, later Gaussian beams) can be added as interactions
//! rather than as new integrators.

pub mod bdpt;
pub mod fsd_event;
pub mod path;

pub use bdpt::BidirIntegrator;
pub use fsd_event::{check_beam_sigma, check_search_radius, FsdEvent, FsdSettings};
pub use path::PathIntegrator;

/// Default beam footprint of a ray: the FSD paper's fixed Gaussian σ = 25 λ (FSD §6; amplitude
/// standard deviation, design.md "Physics conventions").
pub const DEFAULT_FOOTPRINT_SIGMA_WAVELENGTHS: f64 = 25.0;

/// The transverse extent over which a ray is coherent (the region in which diffraction can happen).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Footprint {
    /// A Gaussian beam of fixed amplitude σ (metres), as in the FSD paper.
    FixedSigma(f64),
}

/// What travels along a path: its wavelength and footprint (rays are degenerate beams).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathVertex {
    pub wavelength: f64,
    pub footprint: Footprint,
}

impl PathVertex {
    pub fn new(wavelength: f64) -> Self {
        PathVertex {
            wavelength,
            footprint: Footprint::FixedSigma(DEFAULT_FOOTPRINT_SIGMA_WAVELENGTHS * wavelength),
        }
    }
}
