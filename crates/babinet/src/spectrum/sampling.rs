//! Wavelength sampling from emission × sensor sensitivity.

use super::Spectrum;
use crate::error::Result;

/// What a film measures spectrally.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SensorResponse {
    /// CIE 1931 XYZ, written out as linear sRGB.
    Rgb,
    /// One wavelength (metres).
    Monochrome { wavelength: f64 },
}

/// How the path's wavelength was drawn; decides which parts of an emission spectrum count.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SpectralMeasure {
    /// Drawn from a density: continuous spectra count, Dirac lines do not.
    Continuous,
    /// A Dirac line was chosen: only lines at this wavelength count.
    Line,
    /// A monochromatic sensor: continuous spectra give their value at λ, lines at λ their weight.
    Monochromatic,
}

/// One sampled wavelength and the film weight that goes with it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WavelengthSample {
    /// Wavelength in metres.
    pub lambda: f64,
    pub measure: SpectralMeasure,
    /// Film weight per unit emitted quantity: for RGB, the CIE XYZ response at λ divided by the
    /// sampling probability (density or line probability) and by ∫ȳ; for monochrome, `[1, 0, 0]`.
    pub weight: [f64; 3],
}

#[derive(Debug, Clone)]
pub struct WavelengthSampler {
    response: SensorResponse,
}

impl WavelengthSampler {
    pub fn new(response: SensorResponse, emission: &[&Spectrum]) -> Result<Self> {
        let _ = emission;
        Ok(WavelengthSampler { response })
    }

    pub fn response(&self) -> SensorResponse {
        self.response
    }

    pub fn sample(&self, u: f64) -> WavelengthSample {
        let _ = u;
        match self.response {
            SensorResponse::Monochrome { wavelength } => {
                WavelengthSample { lambda: wavelength, measure: SpectralMeasure::Monochromatic, weight: [1.0, 0.0, 0.0] }
            }
            SensorResponse::Rgb => {
                WavelengthSample { lambda: 550e-9, measure: SpectralMeasure::Continuous, weight: [1.0, 1.0, 1.0] }
            }
        }
    }
}
