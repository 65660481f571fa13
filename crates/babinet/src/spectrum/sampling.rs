//! Wavelength sampling from emission × sensor sensitivity.
//!
//! For an RGB film the path wavelength is drawn from a mixture of
//! - a **continuous branch**: a piecewise-linear density on the 1 nm CIE grid (360–830 nm)
//!   proportional to s(λ) · Σₖ eₖ(λ)/Tₖ, with s = x̄ + ȳ + z̄ the sensor sensitivity and eₖ the
//!   continuous part of emitter k, mixed with a defensive fraction [`DEFENSIVE_FRACTION`] of s
//!   alone (keeps the density positive wherever the film sees, so narrow features between grid
//!   nodes and emitters not listed stay unbiased);
//! - one **line branch** per distinct Dirac line λⱼ (coincident lines merged), with mass
//!   Σ wⱼ s(λⱼ)/Tₖ.
//!
//! Tₖ = ∫ eₖ s dλ + Σ wₗ s(λₗ) is emitter k's whole sensor-weighted output, so every emitter gets
//! the same share of samples however bright it is (a dim coloured lamp is not starved by a bright
//! white one), spread over its own spectral shape. Branch probabilities are the masses' shares.
//! Lines outside 360–830 nm are invisible to an RGB film and get no samples. With no (visible)
//! emission the density is s alone.
//!
//! The film weight is \[x̄, ȳ, z̄\](λ) / (P · p(λ) · ∫ȳ) for the continuous branch and
//! \[x̄, ȳ, z̄\](λⱼ) / (Pⱼ · ∫ȳ) for a line, so that weight × `eval_emission(λ, measure)` is an
//! unbiased estimate of the film XYZ ∫ L [x̄, ȳ, z̄] dλ / ∫ȳ (Mitsuba 3's convention). Sampling is
//! a binary search in a CDF (O(log n)); building costs one evaluation per emitter and grid node.

use super::cie::{self, CIE_SAMPLES, CIE_Y_INTEGRAL, VISIBLE_MAX, VISIBLE_MIN};
use super::{Spectrum, LINE_MATCH_REL_TOL};
use crate::error::{Error, Result};

/// Share of the continuous density that follows the sensor sensitivity alone.
pub const DEFENSIVE_FRACTION: f64 = 0.05;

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
    /// Probability of the continuous branch.
    continuous_probability: f64,
    /// Continuous density (per nm, integrating to 1) at the CIE grid nodes.
    density: Vec<f64>,
    /// CDF of `density` at the nodes: cdf[0] = 0, cdf[last] = 1.
    cdf: Vec<f64>,
    /// Distinct visible lines: (wavelength in metres, probability).
    lines: Vec<(f64, f64)>,
    /// `continuous_probability` + cumulative line probabilities, one per line.
    line_cdf: Vec<f64>,
}

/// Sensor sensitivity x̄ + ȳ + z̄.
fn sensitivity(xyz: [f64; 3]) -> f64 {
    xyz[0] + xyz[1] + xyz[2]
}

impl WavelengthSampler {
    /// Builds the sampler for `response` from the scene's emission spectra, one per emitter (all
    /// of them: an emitter left out is still unbiased through the defensive fraction if
    /// continuous, but its lines are never sampled). Repeated spectra count once per occurrence.
    pub fn new(response: SensorResponse, emission: &[&Spectrum]) -> Result<Self> {
        if let SensorResponse::Monochrome { wavelength } = response {
            if !(wavelength.is_finite() && wavelength > 0.0) {
                return Err(Error::invalid(
                    "sensor",
                    format!("monochrome wavelength {wavelength} m"),
                ));
            }
        }
        let sens: Vec<f64> = (0..CIE_SAMPLES)
            .map(|i| sensitivity(cie::cmf_node(i)))
            .collect();
        let sens_total: f64 = (0..CIE_SAMPLES)
            .map(|i| sens[i] * cie::node_weight(i))
            .sum();

        let mut shaped = vec![0.0; CIE_SAMPLES];
        let mut continuous_mass = 0.0;
        let mut line_masses: Vec<(f64, f64)> = Vec::new();
        // Identical spectra (many lamps of one kind) are tabulated once and weighted by their count.
        let mut unique: Vec<(&Spectrum, f64)> = Vec::new();
        for &e in emission {
            match unique.iter_mut().find(|(u, _)| *u == e) {
                Some((_, count)) => *count += 1.0,
                None => unique.push((e, 1.0)),
            }
        }
        for (e, count) in unique {
            let values: Vec<f64> = if e.has_continuous_part() {
                (0..CIE_SAMPLES)
                    .map(|i| sanitize(e.eval(cie::node_lambda(i))) * sens[i])
                    .collect()
            } else {
                Vec::new()
            };
            let c_mass: f64 = values
                .iter()
                .enumerate()
                .map(|(i, v)| v * cie::node_weight(i))
                .sum();
            let lines: Vec<(f64, f64)> = e
                .line_list()
                .into_iter()
                .filter(|&(l, _)| (VISIBLE_MIN..=VISIBLE_MAX).contains(&l))
                .map(|(l, w)| (l, sanitize(w) * sensitivity(cie::cmf(l))))
                .filter(|&(_, m)| m > 0.0)
                .collect();
            let total = c_mass + lines.iter().map(|l| l.1).sum::<f64>();
            if !(total.is_finite() && total > 0.0) {
                continue;
            }
            let share = count / total;
            for (s, v) in shaped.iter_mut().zip(&values) {
                *s += v * share;
            }
            continuous_mass += c_mass * share;
            line_masses.extend(lines.into_iter().map(|(l, m)| (l, m * share)));
        }

        let line_mass: f64 = line_masses.iter().map(|l| l.1).sum();
        let density: Vec<f64> = if continuous_mass > 0.0 {
            (0..CIE_SAMPLES)
                .map(|i| {
                    (1.0 - DEFENSIVE_FRACTION) * shaped[i] / continuous_mass
                        + DEFENSIVE_FRACTION * sens[i] / sens_total
                })
                .collect()
        } else {
            sens.iter().map(|s| s / sens_total).collect()
        };
        let mut cdf = Vec::with_capacity(CIE_SAMPLES);
        cdf.push(0.0);
        for i in 1..CIE_SAMPLES {
            let bin = 0.5 * (density[i - 1] + density[i]) * cie::CIE_STEP_NM;
            cdf.push(cdf[i - 1] + bin);
        }
        // The trapezoid sum is exactly the integral of the piecewise-linear density; renormalise
        // away the rounding.
        let norm = cdf[CIE_SAMPLES - 1];
        let density: Vec<f64> = density.iter().map(|d| d / norm).collect();
        let cdf: Vec<f64> = cdf.iter().map(|c| c / norm).collect();

        let total = continuous_mass + line_mass;
        let continuous_probability = if total > 0.0 && line_mass > 0.0 {
            continuous_mass / total
        } else {
            1.0
        };
        let lines = merge_lines(line_masses, total);
        let mut line_cdf = Vec::with_capacity(lines.len());
        let mut acc = continuous_probability;
        for &(_, p) in &lines {
            acc += p;
            line_cdf.push(acc);
        }
        Ok(WavelengthSampler {
            response,
            continuous_probability,
            density,
            cdf,
            lines,
            line_cdf,
        })
    }

    pub fn response(&self) -> SensorResponse {
        self.response
    }

    /// Probability that [`Self::sample`] takes the continuous branch (RGB films).
    pub fn continuous_probability(&self) -> f64 {
        self.continuous_probability
    }

    /// Density (per nm) of the continuous branch at `lambda`, including the branch probability;
    /// 0 outside 360–830 nm.
    pub fn continuous_pdf(&self, lambda: f64) -> f64 {
        let x = (lambda / cie::NM - cie::CIE_LAMBDA_MIN_NM) / cie::CIE_STEP_NM;
        if !(x >= 0.0 && x <= (CIE_SAMPLES - 1) as f64) {
            return 0.0;
        }
        let i = (x.floor() as usize).min(CIE_SAMPLES - 2);
        let t = x - i as f64;
        self.continuous_probability * (self.density[i] * (1.0 - t) + self.density[i + 1] * t)
    }

    /// The distinct visible lines and their probabilities.
    pub fn lines(&self) -> &[(f64, f64)] {
        &self.lines
    }

    /// Draws a wavelength from `u` ∈ [0, 1) (values outside are clamped; NaN counts as 0).
    pub fn sample(&self, u: f64) -> WavelengthSample {
        if let SensorResponse::Monochrome { wavelength } = self.response {
            return WavelengthSample {
                lambda: wavelength,
                measure: SpectralMeasure::Monochromatic,
                weight: [1.0, 0.0, 0.0],
            };
        }
        let u = if u.is_nan() {
            0.0
        } else {
            u.clamp(0.0, 1.0 - f64::EPSILON / 2.0)
        };
        if u < self.continuous_probability || self.lines.is_empty() {
            let v = (u / self.continuous_probability).min(1.0 - f64::EPSILON / 2.0);
            let lambda = self.sample_continuous(v);
            let pdf = self.continuous_pdf(lambda);
            let weight = if pdf > 0.0 {
                cie::cmf(lambda).map(|c| c / (pdf * CIE_Y_INTEGRAL))
            } else {
                [0.0; 3]
            };
            return WavelengthSample {
                lambda,
                measure: SpectralMeasure::Continuous,
                weight,
            };
        }
        let j = self
            .line_cdf
            .partition_point(|&c| c <= u)
            .min(self.lines.len() - 1);
        let (lambda, p) = self.lines[j];
        let weight = cie::cmf(lambda).map(|c| c / (p * CIE_Y_INTEGRAL));
        WavelengthSample {
            lambda,
            measure: SpectralMeasure::Line,
            weight,
        }
    }

    /// Inverts the piecewise-linear CDF: bin by binary search, then the quadratic within it.
    fn sample_continuous(&self, v: f64) -> f64 {
        let n = CIE_SAMPLES - 1;
        let i = (self.cdf.partition_point(|&c| c <= v).max(1) - 1).min(n - 1);
        let (f0, f1) = (self.density[i], self.density[i + 1]);
        let h = cie::CIE_STEP_NM;
        // Mass left within the bin, in units of the bin width: f0 x + (f1 − f0) x²/2 = r.
        let r = ((v - self.cdf[i]) / h).max(0.0);
        let disc = (f0 * f0 + 2.0 * (f1 - f0) * r).max(0.0);
        let denom = f0 + disc.sqrt();
        let x = if denom > 0.0 {
            (2.0 * r / denom).clamp(0.0, 1.0)
        } else {
            0.0
        };
        cie::node_lambda(i) + x * h * cie::NM
    }
}

/// Negative and non-finite emission does not attract samples.
fn sanitize(v: f64) -> f64 {
    if v.is_finite() && v > 0.0 {
        v
    } else {
        0.0
    }
}

/// Sorts lines by wavelength, merges those within [`LINE_MATCH_REL_TOL`] and turns masses into
/// probabilities (divided by `total`).
fn merge_lines(mut lines: Vec<(f64, f64)>, total: f64) -> Vec<(f64, f64)> {
    lines.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut merged: Vec<(f64, f64)> = Vec::with_capacity(lines.len());
    for (l, m) in lines {
        match merged.last_mut() {
            Some(last) if (l - last.0).abs() <= LINE_MATCH_REL_TOL * last.0 => last.1 += m,
            _ => merged.push((l, m)),
        }
    }
    merged.into_iter().map(|(l, m)| (l, m / total)).collect()
}
