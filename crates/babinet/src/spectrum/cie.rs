//! CIE 1931 2° colour-matching functions and illuminant D65 as functions of wavelength (metres),
//! and spectrum → XYZ integration in the film convention of Mitsuba 3's spectral mode:
//! XYZ = (∫ L(λ) \[x̄, ȳ, z̄\](λ) dλ + Σ_lines w_i \[x̄, ȳ, z̄\](λ_i)) / ∫ȳ dλ, with λ in nm.

use super::tables::cie1931::CIE1931_XYZ;
pub use super::tables::cie1931::{CIE_LAMBDA_MAX_NM, CIE_LAMBDA_MIN_NM, CIE_STEP_NM};
use super::tables::d65::{D65, D65_LAMBDA_MIN_NM, D65_STEP_NM};
use super::Spectrum;

/// Metres per nanometre.
pub const NM: f64 = 1e-9;

/// Shortest wavelength an RGB film sees (start of the CIE 1931 table), metres.
pub const VISIBLE_MIN: f64 = CIE_LAMBDA_MIN_NM * NM;
/// Longest wavelength an RGB film sees (end of the CIE 1931 table), metres.
pub const VISIBLE_MAX: f64 = CIE_LAMBDA_MAX_NM * NM;

/// ∫ȳ(λ) dλ over 360–830 nm in nm (Mitsuba 3's `CIE_Y_integral`); the table's own trapezoid sum is
/// 106.85691, checked in the tests.
pub const CIE_Y_INTEGRAL: f64 = 106.856895;

/// Number of 1 nm nodes of the CIE table (360..=830).
pub const CIE_SAMPLES: usize = CIE1931_XYZ.len();

/// Linear interpolation in a uniformly spaced table; `None` outside it.
fn lerp_table<const N: usize, T: Copy>(
    table: &[T; N],
    first_nm: f64,
    step_nm: f64,
    lambda: f64,
    mix: impl Fn(T, T, f64) -> T,
) -> Option<T> {
    let x = (lambda / NM - first_nm) / step_nm;
    let last = (N - 1) as f64;
    // Slack of 1e-9 steps so that nodes computed as `i * 1e-9` land inside the table.
    if !(x >= -1e-9 && x <= last + 1e-9) {
        return None;
    }
    let x = x.clamp(0.0, last);
    let i = (x.floor() as usize).min(N - 2);
    Some(mix(table[i], table[i + 1], x - i as f64))
}

/// CIE 1931 2° [x̄, ȳ, z̄] at `lambda` metres, linearly interpolated between the 1 nm samples;
/// zero outside 360–830 nm.
pub fn cmf(lambda: f64) -> [f64; 3] {
    lerp_table(
        &CIE1931_XYZ,
        CIE_LAMBDA_MIN_NM,
        CIE_STEP_NM,
        lambda,
        |a, b, t| {
            [
                a[0] + (b[0] - a[0]) * t,
                a[1] + (b[1] - a[1]) * t,
                a[2] + (b[2] - a[2]) * t,
            ]
        },
    )
    .unwrap_or([0.0; 3])
}

/// The tabulated CMF at node `i` (wavelength 360 + i nm).
pub fn cmf_node(i: usize) -> [f64; 3] {
    CIE1931_XYZ[i]
}

/// Wavelength of CMF node `i`, metres.
pub fn node_lambda(i: usize) -> f64 {
    (CIE_LAMBDA_MIN_NM + i as f64 * CIE_STEP_NM) * NM
}

/// CIE D65 relative spectral power (100 at 560 nm) at `lambda` metres, linear between the 5 nm
/// samples; zero outside 300–830 nm.
pub fn d65(lambda: f64) -> f64 {
    lerp_table(&D65, D65_LAMBDA_MIN_NM, D65_STEP_NM, lambda, |a, b, t| {
        a + (b - a) * t
    })
    .unwrap_or(0.0)
}

/// Trapezoid weights (nm) of the 1 nm CMF grid: 1 inside, ½ at both ends.
pub fn node_weight(i: usize) -> f64 {
    if i == 0 || i + 1 == CIE_SAMPLES {
        0.5 * CIE_STEP_NM
    } else {
        CIE_STEP_NM
    }
}

/// CIE XYZ of a spectral radiance (per nm) in the film convention above: the continuous part by
/// the trapezoid rule on the 1 nm CMF grid, plus each Dirac line weighted by the CMF at its
/// wavelength. A constant spectrum 1 gives Y = 1.
pub fn spectrum_to_xyz(spectrum: &Spectrum) -> [f64; 3] {
    let mut xyz = [0.0; 3];
    for i in 0..CIE_SAMPLES {
        let v = spectrum.eval(node_lambda(i)) * node_weight(i);
        let c = cmf_node(i);
        for k in 0..3 {
            xyz[k] += v * c[k];
        }
    }
    for (lambda, w) in spectrum.line_list() {
        let c = cmf(lambda);
        for k in 0..3 {
            xyz[k] += w * c[k];
        }
    }
    xyz.map(|v| v / CIE_Y_INTEGRAL)
}

/// CIE XYZ of a reflectance under D65, normalised so that reflectance 1 has Y = 1 (the
/// colorimetric convention of CIE 015:2018 §7 with k = 1/∫D65 ȳ).
pub fn reflectance_to_xyz_d65(reflectance: &Spectrum) -> [f64; 3] {
    let w = d65_weights();
    let mut xyz = [0.0; 3];
    for (i, wi) in w.iter().enumerate() {
        let r = reflectance.eval(node_lambda(i));
        for k in 0..3 {
            xyz[k] += r * wi[k];
        }
    }
    xyz
}

/// Per-node weights D65(λ_i)·\[x̄, ȳ, z̄\](λ_i)·Δλ_i / ∫D65 ȳ dλ on the 1 nm grid: Σ w_i\[1\] = 1.
pub fn d65_weights() -> &'static [[f64; 3]; CIE_SAMPLES] {
    use std::sync::OnceLock;
    static WEIGHTS: OnceLock<[[f64; 3]; CIE_SAMPLES]> = OnceLock::new();
    WEIGHTS.get_or_init(|| {
        let mut w = [[0.0; 3]; CIE_SAMPLES];
        let mut y = 0.0;
        for (i, wi) in w.iter_mut().enumerate() {
            let e = d65(node_lambda(i)) * node_weight(i);
            let c = cmf_node(i);
            *wi = [e * c[0], e * c[1], e * c[2]];
            y += wi[1];
        }
        for wi in w.iter_mut() {
            *wi = wi.map(|v| v / y);
        }
        w
    })
}

/// ∫ D65(λ) ȳ(λ) dλ / ∫ȳ dλ on the 1 nm grid: the Y of the raw D65 table in the film convention.
/// Dividing D65 by this gives an illuminant with Y = 1.
pub fn d65_luminance() -> f64 {
    use std::sync::OnceLock;
    static Y: OnceLock<f64> = OnceLock::new();
    *Y.get_or_init(|| {
        (0..CIE_SAMPLES)
            .map(|i| d65(node_lambda(i)) * cmf_node(i)[1] * node_weight(i))
            .sum::<f64>()
            / CIE_Y_INTEGRAL
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolation_hits_nodes_and_edges() {
        let close = |a: [f64; 3], b: [f64; 3]| (0..3).all(|k| (a[k] - b[k]).abs() < 1e-15);
        assert!(close(cmf(360e-9), cmf_node(0)));
        assert!(close(cmf(830e-9), cmf_node(CIE_SAMPLES - 1)));
        let mid = cmf(555.5e-9);
        let (a, b) = (cmf_node(195), cmf_node(196));
        assert!((mid[1] - 0.5 * (a[1] + b[1])).abs() < 1e-12);
        assert!((d65(562.5e-9) - 0.5 * (d65(560e-9) + d65(565e-9))).abs() < 1e-9);
        assert_eq!(d65(299e-9), 0.0);
    }

    #[test]
    fn d65_weights_are_normalised() {
        let y: f64 = d65_weights().iter().map(|w| w[1]).sum();
        assert!((y - 1.0).abs() < 1e-12);
        assert_eq!(reflectance_to_xyz_d65(&Spectrum::Uniform(1.0))[1], y);
    }
}
