//! Spectrum constructors, evaluation and the emission-measure rules.

use babinet::spectrum::cie::{self, CIE_Y_INTEGRAL};
use babinet::spectrum::{spectrum_to_xyz, SpectralMeasure, Spectrum, LINE_MATCH_REL_TOL};

#[test]
fn constructors_validate() {
    assert!(Spectrum::uniform(f64::NAN).is_err());
    assert!(Spectrum::piecewise_linear(vec![], vec![]).is_err());
    assert!(Spectrum::piecewise_linear(vec![1e-7, 2e-7], vec![1.0]).is_err());
    assert!(Spectrum::piecewise_linear(vec![2e-7, 1e-7], vec![1.0, 1.0]).is_err());
    assert!(Spectrum::piecewise_linear(vec![1e-7, 1e-7], vec![1.0, 1.0]).is_err());
    assert!(Spectrum::piecewise_linear(vec![-1e-7, 1e-7], vec![1.0, 1.0]).is_err());
    assert!(Spectrum::piecewise_linear(vec![1e-7, 2e-7], vec![1.0, f64::INFINITY]).is_err());
    assert!(Spectrum::lines(vec![(0.0, 1.0)]).is_err());
    assert!(Spectrum::lines(vec![(5e-7, -1.0)]).is_err());
    assert!(Spectrum::lines(vec![(5e-7, f64::NAN)]).is_err());
    assert!(Spectrum::lines(vec![]).is_ok());
}

#[test]
fn piecewise_linear_and_tabulated_evaluation() {
    let w = vec![400e-9, 500e-9, 600e-9];
    let v = vec![1.0, 3.0, 2.0];
    let p = Spectrum::piecewise_linear(w.clone(), v.clone()).unwrap();
    let t = Spectrum::tabulated(w, v).unwrap();
    for s in [&p, &t] {
        assert_eq!(s.eval(400e-9), 1.0);
        assert!((s.eval(450e-9) - 2.0).abs() < 1e-12);
        assert!((s.eval(550e-9) - 2.5).abs() < 1e-12);
        assert_eq!(s.eval(600e-9), 2.0);
    }
    assert_eq!(p.eval(399e-9), 0.0);
    assert_eq!(p.eval(601e-9), 0.0);
    assert_eq!(t.eval(1e-9), 1.0);
    assert_eq!(t.eval(1.0), 2.0);
    let s = t.scaled(2.0);
    assert!((s.eval(450e-9) - 4.0).abs() < 1e-12);
}

#[test]
fn emission_measures() {
    let lines = Spectrum::lines(vec![(500e-9, 2.0), (600e-9, 3.0)]).unwrap();
    let flat = Spectrum::uniform(0.5).unwrap();
    // Continuous: lines give nothing, continuous spectra their density.
    assert_eq!(
        lines.eval_emission(500e-9, SpectralMeasure::Continuous),
        0.0
    );
    assert_eq!(flat.eval_emission(500e-9, SpectralMeasure::Continuous), 0.5);
    // Line: only lines at exactly that wavelength (within the relative tolerance).
    assert_eq!(lines.eval_emission(500e-9, SpectralMeasure::Line), 2.0);
    let near = 500e-9 * (1.0 + 0.5 * LINE_MATCH_REL_TOL);
    let far = 500e-9 * (1.0 + 10.0 * LINE_MATCH_REL_TOL);
    assert_eq!(lines.eval_emission(near, SpectralMeasure::Line), 2.0);
    assert_eq!(lines.eval_emission(far, SpectralMeasure::Line), 0.0);
    assert_eq!(flat.eval_emission(500e-9, SpectralMeasure::Line), 0.0);
    // Monochromatic: both.
    assert_eq!(
        lines.eval_emission(600e-9, SpectralMeasure::Monochromatic),
        3.0
    );
    assert_eq!(
        flat.eval_emission(600e-9, SpectralMeasure::Monochromatic),
        0.5
    );
}

#[test]
fn xyz_follows_the_film_convention() {
    // Equal-energy spectrum 1 per nm has Y = 1 (Mitsuba 3's normalisation by ∫ȳ).
    let xyz = spectrum_to_xyz(&Spectrum::uniform(1.0).unwrap());
    assert!((xyz[1] - 1.0).abs() < 1e-6, "{xyz:?}");
    // A line of weight w at 555 nm gives Y = w ȳ(555) / ∫ȳ = w / 106.856895.
    let xyz = spectrum_to_xyz(&Spectrum::lines(vec![(555e-9, 106.856895)]).unwrap());
    assert!((xyz[1] - 1.0).abs() < 1e-9);
    // A line outside 360–830 nm is invisible.
    assert_eq!(
        spectrum_to_xyz(&Spectrum::lines(vec![(1e-6, 1.0)]).unwrap()),
        [0.0; 3]
    );
    // Blackbody Y against an independent 0.1 nm trapezoid.
    let bb = Spectrum::blackbody(2856.0).unwrap();
    let mut y = 0.0;
    for i in 0..=4700 {
        let l = (360.0 + 0.1 * i as f64) * 1e-9;
        let w = if i == 0 || i == 4700 { 0.05 } else { 0.1 };
        y += w * bb.eval(l) * cie::cmf(l)[1];
    }
    let xyz = spectrum_to_xyz(&bb);
    assert!((xyz[1] / (y / CIE_Y_INTEGRAL) - 1.0).abs() < 1e-5);
    // CIE illuminant A (2856 K Planckian) chromaticity: (0.44757, 0.40745), CIE 015:2018 Table 3.
    let s = xyz[0] + xyz[1] + xyz[2];
    assert!((xyz[0] / s - 0.44757).abs() < 2e-4 && (xyz[1] / s - 0.40745).abs() < 2e-4);
}
