//! Spectra and wavelengths. Internally every wavelength is in **metres** (f64); tables indexed in
//! nanometres convert at the boundary. One wavelength is carried per path.
//!
//! Owned by the spectrum work: CIE 1931 observer, sRGB, RGB uplift, blackbody, named materials,
//! unit parsing and wavelength sampling live in submodules.

pub mod sampling;
pub mod units;

pub use sampling::{SensorResponse, SpectralMeasure, WavelengthSample, WavelengthSampler};

use crate::error::{Error, Result};

/// A spectral distribution. Construct through the associated functions (they validate input);
/// variants may grow.
#[derive(Debug, Clone, PartialEq)]
pub enum Spectrum {
    /// The same value at every wavelength.
    Uniform(f64),
    /// Piecewise linear over increasing wavelengths (metres); zero outside the range.
    PiecewiseLinear { wavelengths: Vec<f64>, values: Vec<f64> },
    /// Dirac lines: (wavelength in metres, integrated weight).
    Lines(Vec<(f64, f64)>),
}

impl Spectrum {
    pub fn uniform(value: f64) -> Result<Self> {
        if !value.is_finite() {
            return Err(Error::invalid("spectrum", format!("non-finite value {value}")));
        }
        Ok(Spectrum::Uniform(value))
    }

    /// Value of the continuous part at `lambda` (metres). Dirac lines contribute nothing here.
    pub fn eval(&self, lambda: f64) -> f64 {
        match self {
            Spectrum::Uniform(v) => *v,
            Spectrum::PiecewiseLinear { wavelengths, values } => {
                if wavelengths.is_empty() || lambda < wavelengths[0] || lambda > *wavelengths.last().unwrap() {
                    return 0.0;
                }
                let i = wavelengths.partition_point(|&w| w <= lambda).clamp(1, wavelengths.len() - 1);
                let (w0, w1) = (wavelengths[i - 1], wavelengths[i]);
                let t = if w1 > w0 { (lambda - w0) / (w1 - w0) } else { 0.0 };
                values[i - 1] * (1.0 - t) + values[i] * t
            }
            Spectrum::Lines(_) => 0.0,
        }
    }

    /// Emitted quantity at a sampled wavelength, according to how it was sampled.
    pub fn eval_emission(&self, lambda: f64, measure: SpectralMeasure) -> f64 {
        let _ = measure;
        self.eval(lambda)
    }
}
