//! Spectra and wavelengths. Internally every wavelength is in **metres** (f64); tables indexed in
//! nanometres convert at the boundary. Spectral densities (emission) are **per nanometre**, as in
//! Mitsuba 3, and film XYZ = ∫ L(λ) \[x̄, ȳ, z̄\](λ) dλ / ∫ȳ dλ with λ in nm (see [`cie`]). One
//! wavelength is carried per path.
//!
//! Submodules: [`cie`] (CIE 1931 observer, D65), [`srgb`], [`uplift`] (Jakob–Hanika RGB → spectrum),
//! [`blackbody`], [`units`] (wavelength/frequency parsing), [`materials`] (named IORs and
//! conductors), [`sampling`] (wavelength sampling for the film).

pub mod blackbody;
pub mod cie;
pub mod materials;
pub mod sampling;
pub mod srgb;
mod tables;
pub mod units;
pub mod uplift;

pub use cie::{spectrum_to_xyz, CIE_Y_INTEGRAL};
pub use sampling::{SensorResponse, SpectralMeasure, WavelengthSample, WavelengthSampler};
pub use srgb::{linear_srgb_to_xyz, srgb_decode, srgb_encode, xyz_to_linear_srgb};

use crate::error::{Error, Result};

/// Relative tolerance under which two wavelengths are "the same" for Dirac lines: a line at λᵢ
/// counts at λ when |λ − λᵢ| ≤ LINE_MATCH_REL_TOL · λᵢ. Far below any physical line width, far
/// above f64 round-off of unit conversions (≈1e-16).
pub const LINE_MATCH_REL_TOL: f64 = 1e-9;

/// A spectral distribution. Construct through the associated functions (they validate input);
/// variants may grow.
#[derive(Debug, Clone, PartialEq)]
pub enum Spectrum {
    /// The same value at every wavelength.
    Uniform(f64),
    /// Piecewise linear over increasing wavelengths (metres); zero outside the range.
    PiecewiseLinear {
        wavelengths: Vec<f64>,
        values: Vec<f64>,
    },
    /// Dirac lines: (wavelength in metres, integrated weight).
    Lines(Vec<(f64, f64)>),
    /// Piecewise linear like `PiecewiseLinear`, but holding the end values outside the range
    /// (material constants such as η and κ, which do not vanish outside a measurement).
    Tabulated {
        wavelengths: Vec<f64>,
        values: Vec<f64>,
    },
    /// Planck's law at `temperature` kelvin times `scale` (W·m⁻²·sr⁻¹·nm⁻¹ for scale 1).
    Blackbody { temperature: f64, scale: f64 },
    /// Jakob–Hanika sigmoid `scale · S(c₀t² + c₁t + c₂)` in the normalised wavelength t of
    /// [`uplift::normalised_wavelength`]; for an illuminant additionally × D65(λ) / Y(D65).
    Sigmoid {
        coeffs: [f64; 3],
        scale: f64,
        illuminant: bool,
    },
}

fn invalid(message: impl Into<String>) -> Error {
    Error::invalid("spectrum", message)
}

/// Hottest blackbody accepted (K): Planck's law in f64 stays finite far beyond it at every
/// wavelength babinet samples, and no physical source comes near.
pub const MAX_BLACKBODY_TEMPERATURE: f64 = 1e12;

impl Spectrum {
    /// Why this spectrum cannot be an emission — a negative or non-finite value anywhere, an
    /// overflowing scale, a blackbody beyond [`MAX_BLACKBODY_TEMPERATURE`] — or `None`.
    /// (Emission spectra that break these render black or are discarded as invalid samples.)
    pub fn emission_problem(&self) -> Option<String> {
        let bad = |v: f64| !(v.is_finite() && v >= 0.0);
        match self {
            Spectrum::Uniform(v) if bad(*v) => {
                Some(format!("emission {v} is negative or not finite"))
            }
            Spectrum::PiecewiseLinear { values, .. } | Spectrum::Tabulated { values, .. } => values
                .iter()
                .find(|&&v| bad(v))
                .map(|v| format!("emission sample {v} is negative or not finite")),
            Spectrum::Lines(lines) => lines
                .iter()
                .find(|l| bad(l.1))
                .map(|l| format!("emission line weight {} is negative or not finite", l.1)),
            Spectrum::Blackbody { temperature, scale } => {
                if !(*temperature > 0.0 && *temperature <= MAX_BLACKBODY_TEMPERATURE) {
                    Some(format!(
                        "blackbody temperature {temperature:e} K must be in (0, {MAX_BLACKBODY_TEMPERATURE:e}] K"
                    ))
                } else if bad(*scale) {
                    Some(format!("blackbody scale {scale} is negative or not finite"))
                } else {
                    None
                }
            }
            Spectrum::Sigmoid { scale, .. } if bad(*scale) || *scale > f64::MAX / 4.0 => {
                Some(format!("emission scale {scale} overflows"))
            }
            _ => None,
        }
    }

    pub fn uniform(value: f64) -> Result<Self> {
        if !value.is_finite() {
            return Err(invalid(format!("non-finite value {value}")));
        }
        Ok(Spectrum::Uniform(value))
    }

    /// Piecewise-linear spectrum over strictly increasing, positive wavelengths in metres with
    /// finite values.
    pub fn piecewise_linear(wavelengths: Vec<f64>, values: Vec<f64>) -> Result<Self> {
        if wavelengths.len() != values.len() || wavelengths.is_empty() {
            return Err(invalid(format!(
                "{} wavelengths and {} values: the lists must be non-empty and of equal length",
                wavelengths.len(),
                values.len()
            )));
        }
        if let Some(w) = wavelengths.iter().find(|w| !(w.is_finite() && **w > 0.0)) {
            return Err(invalid(format!(
                "wavelength {w} m is not positive and finite"
            )));
        }
        if let Some(i) = wavelengths.windows(2).position(|p| p[1] <= p[0]) {
            return Err(invalid(format!(
                "wavelengths must increase strictly: {} m is followed by {} m",
                wavelengths[i],
                wavelengths[i + 1]
            )));
        }
        if let Some(v) = values.iter().find(|v| !v.is_finite()) {
            return Err(invalid(format!("non-finite value {v}")));
        }
        Ok(Spectrum::PiecewiseLinear {
            wavelengths,
            values,
        })
    }

    /// Like [`Spectrum::piecewise_linear`] but constant beyond the first and last wavelength.
    pub fn tabulated(wavelengths: Vec<f64>, values: Vec<f64>) -> Result<Self> {
        match Spectrum::piecewise_linear(wavelengths, values)? {
            Spectrum::PiecewiseLinear {
                wavelengths,
                values,
            } => Ok(Spectrum::Tabulated {
                wavelengths,
                values,
            }),
            other => Ok(other),
        }
    }

    /// Dirac lines: (wavelength in metres, integrated weight ≥ 0, per unit of the emitted quantity
    /// rather than per nm).
    pub fn lines(lines: Vec<(f64, f64)>) -> Result<Self> {
        for &(w, v) in &lines {
            if !(w.is_finite() && w > 0.0) {
                return Err(invalid(format!(
                    "line wavelength {w} m is not positive and finite"
                )));
            }
            if !(v.is_finite() && v >= 0.0) {
                return Err(invalid(format!(
                    "line at {w} m has weight {v}; weights must be finite and ≥ 0"
                )));
            }
        }
        Ok(Spectrum::Lines(lines))
    }

    /// Planck's law at `temperature` kelvin, in Mitsuba 3's units (W·m⁻²·sr⁻¹·nm⁻¹).
    pub fn blackbody(temperature: f64) -> Result<Self> {
        if !(temperature.is_finite() && temperature > 0.0) {
            return Err(Error::invalid(
                "blackbody",
                format!("temperature {temperature} K must be positive and finite"),
            ));
        }
        Ok(Spectrum::Blackbody {
            temperature,
            scale: 1.0,
        })
    }

    /// An sRGB reflectance uplifted to a smooth spectrum that maps back to the same colour under
    /// D65 (Jakob & Hanika 2019, see [`uplift`]). Components are linear sRGB; finite values are
    /// clamped to [0, 1] (a reflectance cannot leave it), non-finite ones are an error. Black
    /// gives exactly 0 and white exactly 1.
    pub fn rgb_reflectance(rgb: [f64; 3]) -> Result<Self> {
        check_rgb(rgb)?;
        let rgb = rgb.map(|v| v.clamp(0.0, 1.0));
        if rgb.iter().all(|&v| v == 0.0) {
            return Ok(Spectrum::Uniform(0.0));
        }
        if rgb.iter().all(|&v| v == 1.0) {
            return Ok(Spectrum::Uniform(1.0));
        }
        let fit = uplift::fit_reflectance(rgb);
        Ok(Spectrum::Sigmoid {
            coeffs: fit.coeffs,
            scale: 1.0,
            illuminant: false,
        })
    }

    /// An sRGB emission (linear components ≥ 0, unbounded; negative ones are clamped to 0) uplifted
    /// and multiplied by D65, normalised so that rgb (1, 1, 1) has luminance Y = 1 and every
    /// colour maps back to itself. As Jakob & Hanika do for emission: scale = 2·max(rgb), the
    /// reflectance fit of rgb/scale (inside the gamut, max component ½), times scale·D65/Y(D65).
    pub fn rgb_illuminant(rgb: [f64; 3]) -> Result<Self> {
        check_rgb(rgb)?;
        let rgb = rgb.map(|v| v.max(0.0));
        let max = rgb[0].max(rgb[1]).max(rgb[2]);
        if max == 0.0 {
            return Ok(Spectrum::Uniform(0.0));
        }
        let scale = 2.0 * max;
        let fit = uplift::fit_reflectance(rgb.map(|v| v / scale));
        Ok(Spectrum::Sigmoid {
            coeffs: fit.coeffs,
            scale,
            illuminant: true,
        })
    }

    /// This spectrum multiplied by `factor`.
    pub fn scaled(self, factor: f64) -> Self {
        match self {
            Spectrum::Uniform(v) => Spectrum::Uniform(v * factor),
            Spectrum::PiecewiseLinear {
                wavelengths,
                values,
            } => Spectrum::PiecewiseLinear {
                wavelengths,
                values: values.into_iter().map(|v| v * factor).collect(),
            },
            Spectrum::Lines(l) => {
                Spectrum::Lines(l.into_iter().map(|(w, v)| (w, v * factor)).collect())
            }
            Spectrum::Tabulated {
                wavelengths,
                values,
            } => Spectrum::Tabulated {
                wavelengths,
                values: values.into_iter().map(|v| v * factor).collect(),
            },
            Spectrum::Blackbody { temperature, scale } => Spectrum::Blackbody {
                temperature,
                scale: scale * factor,
            },
            Spectrum::Sigmoid {
                coeffs,
                scale,
                illuminant,
            } => Spectrum::Sigmoid {
                coeffs,
                scale: scale * factor,
                illuminant,
            },
        }
    }

    /// Value of the continuous part at `lambda` (metres). Dirac lines contribute nothing here.
    pub fn eval(&self, lambda: f64) -> f64 {
        match self {
            Spectrum::Uniform(v) => *v,
            Spectrum::PiecewiseLinear {
                wavelengths,
                values,
            } => interpolate(wavelengths, values, lambda, false),
            Spectrum::Tabulated {
                wavelengths,
                values,
            } => interpolate(wavelengths, values, lambda, true),
            Spectrum::Lines(_) => 0.0,
            Spectrum::Blackbody { temperature, scale } => {
                scale * blackbody::planck(lambda, *temperature)
            }
            Spectrum::Sigmoid {
                coeffs,
                scale,
                illuminant,
            } => {
                let s = scale
                    * uplift::eval_sigmoid_polynomial(
                        *coeffs,
                        uplift::normalised_wavelength(lambda),
                    );
                if *illuminant {
                    s * cie::d65(lambda) / cie::d65_luminance()
                } else {
                    s
                }
            }
        }
    }

    /// Sum of the weights of the Dirac lines at `lambda` (within [`LINE_MATCH_REL_TOL`]).
    pub fn eval_lines(&self, lambda: f64) -> f64 {
        match self {
            Spectrum::Lines(lines) => lines
                .iter()
                .filter(|(w, _)| (lambda - w).abs() <= LINE_MATCH_REL_TOL * w)
                .map(|(_, v)| v)
                .sum(),
            _ => 0.0,
        }
    }

    /// The Dirac lines (wavelength in metres, weight); empty for continuous spectra.
    pub fn line_list(&self) -> Vec<(f64, f64)> {
        match self {
            Spectrum::Lines(lines) => lines.clone(),
            _ => Vec::new(),
        }
    }

    /// Whether this spectrum has a continuous part (everything except `Lines`).
    pub fn has_continuous_part(&self) -> bool {
        !matches!(self, Spectrum::Lines(_))
    }

    /// Emitted quantity at a sampled wavelength, according to how it was sampled (see
    /// [`SpectralMeasure`]): `Continuous` → the continuous part (a density per nm); `Line` → the
    /// weights of the lines at λ (continuous parts have zero mass at a point); `Monochromatic` →
    /// both, the sensor integrating over nothing but λ.
    pub fn eval_emission(&self, lambda: f64, measure: SpectralMeasure) -> f64 {
        match measure {
            SpectralMeasure::Continuous => self.eval(lambda),
            SpectralMeasure::Line => self.eval_lines(lambda),
            SpectralMeasure::Monochromatic => self.eval(lambda) + self.eval_lines(lambda),
        }
    }
}

/// Linear interpolation in increasing `wavelengths`; outside the range 0 or (with `clamp`) the
/// end value.
fn interpolate(wavelengths: &[f64], values: &[f64], lambda: f64, clamp: bool) -> f64 {
    let (Some(&first), Some(&last)) = (wavelengths.first(), wavelengths.last()) else {
        return 0.0;
    };
    if !(lambda >= first && lambda <= last) {
        return match (clamp, lambda < first) {
            (false, _) => 0.0,
            (true, true) => values[0],
            (true, false) => values[values.len() - 1],
        };
    }
    if wavelengths.len() == 1 {
        return values[0];
    }
    let i = wavelengths
        .partition_point(|&w| w <= lambda)
        .clamp(1, wavelengths.len() - 1);
    let (w0, w1) = (wavelengths[i - 1], wavelengths[i]);
    let t = (lambda - w0) / (w1 - w0);
    values[i - 1] * (1.0 - t) + values[i] * t
}

fn check_rgb(rgb: [f64; 3]) -> Result<()> {
    if rgb.iter().any(|v| !v.is_finite()) {
        return Err(Error::invalid(
            "rgb",
            format!("non-finite component in {rgb:?}"),
        ));
    }
    Ok(())
}
