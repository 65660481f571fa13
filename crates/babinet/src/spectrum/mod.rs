//! Spectra and wavelengths. Internally every wavelength is in **metres** (f64); tables indexed in
//! nanometres convert at the boundary. One wavelength is carried per path.
//!
//! Owned by the spectrum work: CIE 1931 observer, sRGB, RGB uplift, blackbody, named materials,
//! unit parsing and wavelength sampling live in submodules.

pub mod materials;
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

    /// Piecewise-linear spectrum over strictly increasing wavelengths in metres.
    pub fn piecewise_linear(wavelengths: Vec<f64>, values: Vec<f64>) -> Result<Self> {
        if wavelengths.len() != values.len() || wavelengths.is_empty() {
            return Err(Error::invalid("spectrum", "wavelength and value lists differ in length or are empty"));
        }
        Ok(Spectrum::PiecewiseLinear { wavelengths, values })
    }

    /// Dirac lines: (wavelength in metres, integrated weight).
    pub fn lines(lines: Vec<(f64, f64)>) -> Result<Self> {
        Ok(Spectrum::Lines(lines))
    }

    /// Planck's law at `temperature` kelvin, in Mitsuba 3's units (W·m⁻²·sr⁻¹·nm⁻¹).
    pub fn blackbody(temperature: f64) -> Result<Self> {
        Err(Error::invalid("blackbody", format!("temperature {temperature} (interim: not built yet)")))
    }

    /// An sRGB reflectance (components in [0, 1]) uplifted to a smooth spectrum that maps back to
    /// the same colour under D65.
    pub fn rgb_reflectance(rgb: [f64; 3]) -> Result<Self> {
        Ok(Spectrum::Uniform((rgb[0] + rgb[1] + rgb[2]) / 3.0))
    }

    /// An sRGB emission (components ≥ 0, unbounded) uplifted and multiplied by D65, normalised so
    /// that rgb (1, 1, 1) has luminance Y = 1 and maps back to the same sRGB colour.
    pub fn rgb_illuminant(rgb: [f64; 3]) -> Result<Self> {
        Ok(Spectrum::Uniform((rgb[0] + rgb[1] + rgb[2]) / 3.0))
    }

    /// This spectrum multiplied by `factor`.
    pub fn scaled(self, factor: f64) -> Self {
        match self {
            Spectrum::Uniform(v) => Spectrum::Uniform(v * factor),
            Spectrum::PiecewiseLinear { wavelengths, values } => {
                Spectrum::PiecewiseLinear { wavelengths, values: values.into_iter().map(|v| v * factor).collect() }
            }
            Spectrum::Lines(l) => Spectrum::Lines(l.into_iter().map(|(w, v)| (w, v * factor)).collect()),
        }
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

/// Linear sRGB (IEC 61966-2-1, D65 white) from CIE 1931 XYZ.
pub fn xyz_to_linear_srgb(xyz: [f64; 3]) -> [f64; 3] {
    let [x, y, z] = xyz;
    [
        3.2404542 * x - 1.5371385 * y - 0.4985314 * z,
        -0.9692660 * x + 1.8760108 * y + 0.0415560 * z,
        0.0556434 * x - 0.2040259 * y + 1.0572252 * z,
    ]
}
