//! Planck's law against Wien's displacement law and the Stefan–Boltzmann law.

use babinet::spectrum::Spectrum;

/// Wien's displacement constant b, m·K (CODATA 2018).
const WIEN_B: f64 = 2.897_771_955e-3;
/// Stefan–Boltzmann constant σ, W·m⁻²·K⁻⁴ (CODATA 2018).
const STEFAN_BOLTZMANN: f64 = 5.670_374_419e-8;

#[test]
fn peak_follows_wien_displacement_law() {
    for t in [300.0, 1000.0, 2856.0, 5778.0, 6504.0, 10_000.0, 30_000.0] {
        let s = Spectrum::blackbody(t).unwrap();
        let peak = WIEN_B / t;
        // Golden-section search for the maximum on a log-wavelength bracket around the peak.
        let (mut a, mut b) = ((0.2 * peak).ln(), (5.0 * peak).ln());
        let g = (5f64.sqrt() - 1.0) / 2.0;
        for _ in 0..200 {
            let c = b - g * (b - a);
            let d = a + g * (b - a);
            if s.eval(c.exp()) > s.eval(d.exp()) {
                b = d;
            } else {
                a = c;
            }
        }
        let found = (0.5 * (a + b)).exp();
        assert!(
            (found / peak - 1.0).abs() < 1e-6,
            "T = {t}: peak {found} vs b/T = {peak}"
        );
    }
}

#[test]
fn radiant_exitance_follows_stefan_boltzmann() {
    for t in [50.0, 300.0, 1000.0, 2856.0, 5778.0, 20_000.0, 1e5] {
        let s = Spectrum::blackbody(t).unwrap();
        // ∫ B dλ by the trapezoid rule in x = ln λ (dλ = λ dx) from 0.01·b/T to 1e4·b/T, which
        // holds all but ~1e-9 of the power. B is per nm, so × 1e9 nm/m.
        let (lo, hi) = ((1e-2 * WIEN_B / t).ln(), (1e4 * WIEN_B / t).ln());
        let n = 20_000;
        let h = (hi - lo) / n as f64;
        let integral: f64 = (0..=n)
            .map(|i| {
                let l = (lo + i as f64 * h).exp();
                let w = if i == 0 || i == n { 0.5 } else { 1.0 };
                w * s.eval(l) * l * 1e9
            })
            .sum::<f64>()
            * h;
        let exitance = std::f64::consts::PI * integral;
        let expected = STEFAN_BOLTZMANN * t.powi(4);
        assert!(
            (exitance / expected - 1.0).abs() < 5e-3,
            "T = {t}: πB = {exitance}, σT⁴ = {expected}"
        );
    }
}

#[test]
fn units_limits_and_validation() {
    // Rayleigh–Jeans limit at radio wavelengths: B ≈ 2 c k T / λ⁴ (per m), here per nm.
    let t = 290.0;
    let l: f64 = 0.1; // 3 GHz
    let rj = 2.0 * 299_792_458.0 * 1.380_649e-23 * t / l.powi(4) * 1e-9;
    let s = Spectrum::blackbody(t).unwrap();
    assert!((s.eval(l) / rj - 1.0).abs() < 1e-3);
    // Deep Wien tail underflows to 0, never NaN.
    assert_eq!(Spectrum::blackbody(10.0).unwrap().eval(100e-9), 0.0);
    assert!(Spectrum::blackbody(0.0).is_err());
    assert!(Spectrum::blackbody(-5.0).is_err());
    assert!(Spectrum::blackbody(f64::NAN).is_err());
    assert!(Spectrum::blackbody(f64::INFINITY).is_err());
    // scaled() multiplies.
    let a = Spectrum::blackbody(3000.0).unwrap();
    assert!((a.clone().scaled(2.5).eval(600e-9) / a.eval(600e-9) - 2.5).abs() < 1e-12);
}
