//! CIE tables and sRGB against published sums and the standards' own numbers.
#![allow(clippy::needless_range_loop)] // matrix products read best with explicit indices

use babinet::spectrum::cie::{self, CIE_Y_INTEGRAL};
use babinet::spectrum::srgb::{SRGB_TO_XYZ, XYZ_TO_SRGB};
use babinet::spectrum::{
    linear_srgb_to_xyz, spectrum_to_xyz, srgb_decode, srgb_encode, xyz_to_linear_srgb, Spectrum,
};

/// Trapezoid integral (nm) of `f` over 360–830 nm at `step` nm, f taking metres.
fn integrate(f: impl Fn(f64) -> f64, step: f64) -> f64 {
    let n = ((830.0 - 360.0) / step).round() as usize;
    (0..=n)
        .map(|i| {
            let w = if i == 0 || i == n { 0.5 } else { 1.0 };
            w * f((360.0 + i as f64 * step) * 1e-9)
        })
        .sum::<f64>()
        * step
}

#[test]
fn cmf_integrals_match_cie_sums() {
    // ∫ȳ = 106.856895 (Mitsuba 3's CIE_Y_integral, the CIE 1931 table's 1 nm sum).
    let y = integrate(|l| cie::cmf(l)[1], 1.0);
    assert!((y - 106.856895).abs() < 1e-4, "∫ȳ = {y}");
    assert!((CIE_Y_INTEGRAL - 106.856895).abs() < 1e-9);
    // ∫x̄ and ∫z̄ (sums of the CIE 015:2018 1 nm table over 360–830 nm: 106.865, 106.892); the
    // equal-energy white point x = y = 1/3 needs them equal to ∫ȳ within 0.04 %.
    let x = integrate(|l| cie::cmf(l)[0], 1.0);
    let z = integrate(|l| cie::cmf(l)[2], 1.0);
    assert!((x - 106.8654).abs() < 2e-3, "∫x̄ = {x}");
    assert!((z - 106.8922).abs() < 2e-3, "∫z̄ = {z}");
    // Published peak: ȳ(555 nm) = 1.0 exactly (photopic luminous efficiency V(λ)).
    assert!((cie::cmf(555e-9)[1] - 1.0).abs() < 1e-12);
    // Spot values of the CIE 1931 table (CIE 015:2018 Table 6 / ISO 11664-1).
    let close = |a: [f64; 3], b: [f64; 3]| (0..3).all(|k| (a[k] - b[k]).abs() < 1e-6);
    assert!(close(cie::cmf(450e-9), [0.33620, 0.038000, 1.77211]));
    assert!(close(cie::cmf(600e-9), [1.0622, 0.631000, 0.000800]));
    assert_eq!(cie::cmf(359e-9), [0.0; 3]);
    assert_eq!(cie::cmf(831e-9), [0.0; 3]);
}

#[test]
fn d65_table_values_and_white_point() {
    // CIE 015:2018 Table 5: D65 is normalised to 100 at 560 nm; 300 nm = 0.0341, 830 nm = 60.3125.
    assert!((cie::d65(560e-9) - 100.0).abs() < 1e-12);
    assert!((cie::d65(300e-9) - 0.0341).abs() < 1e-9);
    assert!((cie::d65(830e-9) - 60.3125).abs() < 1e-9);
    assert!((cie::d65(400e-9) - 82.7549).abs() < 1e-9);
    assert!((cie::d65(500e-9) - 109.354).abs() < 1e-9);
    assert!((cie::d65(700e-9) - 71.6091).abs() < 1e-9);
    // D65 chromaticity (x, y) = (0.31272, 0.32903) for the 2° observer (CIE 015:2018 Table 3).
    let d65 = Spectrum::piecewise_linear(
        (300..=830).step_by(5).map(|l| l as f64 * 1e-9).collect(),
        (300..=830)
            .step_by(5)
            .map(|l| cie::d65(l as f64 * 1e-9))
            .collect(),
    )
    .unwrap();
    let xyz = spectrum_to_xyz(&d65);
    let s = xyz[0] + xyz[1] + xyz[2];
    assert!((xyz[0] / s - 0.31272).abs() < 5e-5, "x = {}", xyz[0] / s);
    assert!((xyz[1] / s - 0.32903).abs() < 5e-5, "y = {}", xyz[1] / s);
}

#[test]
fn d65_white_maps_to_srgb_white() {
    // Spectrum → XYZ → sRGB through an independent quadrature at 0.1 nm.
    let y = integrate(|l| cie::d65(l) * cie::cmf(l)[1], 0.1);
    let xyz = [0, 1, 2].map(|k| integrate(|l| cie::d65(l) * cie::cmf(l)[k], 0.1) / y);
    let rgb = xyz_to_linear_srgb(xyz);
    for c in rgb {
        assert!((c - 1.0).abs() < 1e-3, "D65 → sRGB {rgb:?}");
    }
}

#[test]
fn srgb_matrices_are_inverse_and_match_iec_61966_2_1() {
    for r in 0..3 {
        for c in 0..3 {
            let v: f64 = (0..3).map(|k| XYZ_TO_SRGB[r][k] * SRGB_TO_XYZ[k][c]).sum();
            assert!((v - if r == c { 1.0 } else { 0.0 }).abs() < 2e-7);
        }
    }
    // IEC 61966-2-1 prints the RGB → XYZ matrix to 4 digits (its Z of blue, 0.9505, is rounded
    // from the white point's Z = 1.0890 rather than recomputed, hence 2.5e-4).
    #[rustfmt::skip]
    let iec = [[0.4124, 0.3576, 0.1805], [0.2126, 0.7152, 0.0722], [0.0193, 0.1192, 0.9505]];
    for r in 0..3 {
        for c in 0..3 {
            assert!((SRGB_TO_XYZ[r][c] - iec[r][c]).abs() < 2.5e-4);
        }
    }
    // White (1, 1, 1) is D65 (0.3127, 0.3290); these 7-digit matrices use the 5-digit white
    // (0.31271, 0.32902) of CIE 015, hence 5e-5.
    let w = linear_srgb_to_xyz([1.0; 3]);
    let s = w[0] + w[1] + w[2];
    assert!((w[0] / s - 0.3127).abs() < 5e-5 && (w[1] / s - 0.3290).abs() < 5e-5);
}

#[test]
fn srgb_transfer_function() {
    // Reference values of the IEC 61966-2-1 curve.
    assert_eq!(srgb_encode(0.0), 0.0);
    assert!((srgb_encode(1.0) - 1.0).abs() < 1e-12);
    assert!((srgb_encode(0.5) - 0.735_356_983).abs() < 1e-8);
    assert!((srgb_encode(0.001) - 0.012_92).abs() < 1e-12);
    assert!((srgb_decode(0.5) - 0.214_041_140).abs() < 1e-8);
    for i in 0..=1000 {
        let x = i as f64 / 1000.0;
        assert!((srgb_decode(srgb_encode(x)) - x).abs() < 1e-12);
    }
    assert!(srgb_encode(-0.25) < 0.0 && srgb_encode(2.0) > 1.0);
}
