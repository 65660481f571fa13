//! Jakob–Hanika RGB uplift: round trips through an independent quadrature, bounds, smoothness.

use babinet::spectrum::cie;
use babinet::spectrum::{xyz_to_linear_srgb, Spectrum};

/// sRGB round-trip tolerance (linear units): 2e-3, well under one 8-bit step at mid grey.
const TOL: f64 = 2e-3;

/// Trapezoid integral (nm) of `f` over 360–830 nm at 0.25 nm (independent of the library's
/// 1 nm rule), f taking metres.
fn integrate(f: impl Fn(f64) -> f64) -> f64 {
    let step = 0.25;
    let n = ((830.0 - 360.0) / step) as usize;
    (0..=n)
        .map(|i| {
            let w = if i == 0 || i == n { 0.5 } else { 1.0 };
            w * f((360.0 + i as f64 * step) * 1e-9)
        })
        .sum::<f64>()
        * step
}

/// Linear sRGB of a reflectance under D65, white normalised to Y = 1.
fn reflectance_rgb(s: &Spectrum) -> [f64; 3] {
    let y = integrate(|l| cie::d65(l) * cie::cmf(l)[1]);
    xyz_to_linear_srgb(
        [0, 1, 2].map(|k| integrate(|l| s.eval(l) * cie::d65(l) * cie::cmf(l)[k]) / y),
    )
}

/// Linear sRGB of an emission in the film convention ∫ L cmf / ∫ȳ.
fn emission_rgb(s: &Spectrum) -> [f64; 3] {
    let y = integrate(|l| cie::cmf(l)[1]);
    xyz_to_linear_srgb([0, 1, 2].map(|k| integrate(|l| s.eval(l) * cie::cmf(l)[k]) / y))
}

fn colours() -> Vec<[f64; 3]> {
    let mut c = vec![
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, 0.0, 1.0],
        [1.0, 1.0, 0.0],
        [0.0, 1.0, 1.0],
        [1.0, 0.0, 1.0],
        [0.8, 0.1, 0.1],
        [0.1, 0.7, 0.1],
        [0.05, 0.1, 0.9],
        [0.9, 0.6, 0.1],
        [0.2, 0.5, 0.8],
        [0.6, 0.2, 0.7],
        [0.01, 0.02, 0.03],
        [0.3, 0.25, 0.2],
        [0.95, 0.9, 0.85],
        [0.5, 0.9, 0.3],
        [0.7, 0.7, 0.2],
        [0.15, 0.35, 0.35],
        [0.4, 0.1, 0.05],
        [0.99, 0.01, 0.5],
    ];
    for g in [0.001, 0.02, 0.18, 0.5, 0.75, 0.999] {
        c.push([g; 3]);
    }
    // Macbeth ColorChecker-like linear values.
    c.extend([
        [0.17, 0.08, 0.05],
        [0.55, 0.3, 0.22],
        [0.11, 0.19, 0.34],
        [0.1, 0.15, 0.06],
        [0.24, 0.22, 0.44],
    ]);
    c
}

#[test]
fn reflectance_round_trip_under_d65() {
    let list = colours();
    assert!(list.len() >= 30);
    let mut worst: f64 = 0.0;
    for rgb in list {
        let s = Spectrum::rgb_reflectance(rgb).unwrap();
        let back = reflectance_rgb(&s);
        let err = (0..3).map(|k| (back[k] - rgb[k]).abs()).fold(0.0, f64::max);
        worst = worst.max(err);
        assert!(err < TOL, "{rgb:?} → {back:?} (error {err})");
    }
    eprintln!("worst reflectance round-trip error {worst:e}");
}

#[test]
fn reflectance_is_bounded_and_smooth() {
    for rgb in colours() {
        let s = Spectrum::rgb_reflectance(rgb).unwrap();
        let mut prev = s.eval(360e-9);
        let mut sign_changes = 0;
        let mut prev_slope = 0.0;
        for i in 1..=470 {
            let v = s.eval((360.0 + i as f64) * 1e-9);
            assert!((0.0..=1.0).contains(&v), "{rgb:?}: s = {v}");
            // A sigmoid of a quadratic has at most one extremum: the slope changes sign once.
            let slope = v - prev;
            if slope * prev_slope < 0.0 && slope.abs() > 1e-12 {
                sign_changes += 1;
            }
            if slope.abs() > 1e-12 {
                prev_slope = slope;
            }
            prev = v;
        }
        assert!(
            sign_changes <= 1,
            "{rgb:?}: {sign_changes} slope sign changes"
        );
        // Outside the visible the end values are held (no extrapolated polynomial).
        assert!((s.eval(100e-9) - s.eval(360e-9)).abs() < 1e-12);
        assert!((s.eval(0.1) - s.eval(830e-9)).abs() < 1e-12);
    }
}

#[test]
fn black_white_and_clamping_are_exact() {
    assert_eq!(
        Spectrum::rgb_reflectance([0.0; 3]).unwrap(),
        Spectrum::Uniform(0.0)
    );
    assert_eq!(
        Spectrum::rgb_reflectance([1.0; 3]).unwrap(),
        Spectrum::Uniform(1.0)
    );
    // Out-of-range components are clamped into [0, 1].
    assert_eq!(
        Spectrum::rgb_reflectance([1.5, 2.0, 9.0]).unwrap(),
        Spectrum::Uniform(1.0)
    );
    assert_eq!(
        Spectrum::rgb_reflectance([-1.0, 0.0, -0.5]).unwrap(),
        Spectrum::Uniform(0.0)
    );
    assert_eq!(
        Spectrum::rgb_reflectance([1.3, -0.2, 0.4]).unwrap(),
        Spectrum::rgb_reflectance([1.0, 0.0, 0.4]).unwrap()
    );
    assert!(Spectrum::rgb_reflectance([f64::NAN, 0.0, 0.0]).is_err());
    assert!(Spectrum::rgb_illuminant([0.0, f64::INFINITY, 0.0]).is_err());
    assert_eq!(
        Spectrum::rgb_illuminant([0.0; 3]).unwrap(),
        Spectrum::Uniform(0.0)
    );
}

#[test]
fn illuminant_round_trip_including_values_above_one() {
    // White (1, 1, 1) has Y = 1 and is D65-shaped.
    let white = Spectrum::rgb_illuminant([1.0; 3]).unwrap();
    let w = emission_rgb(&white);
    for c in w {
        assert!((c - 1.0).abs() < TOL, "white → {w:?}");
    }
    let ratio = white.eval(450e-9) / white.eval(600e-9);
    assert!((ratio - cie::d65(450e-9) / cie::d65(600e-9)).abs() < 1e-3);
    let list = [
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, 0.0, 1.0],
        [10.0, 10.0, 10.0],
        [17.0, 12.0, 4.0],
        [0.3, 2.5, 0.7],
        [100.0, 0.0, 50.0],
        [0.002, 0.001, 0.003],
        [1.0, 0.5, 0.25],
    ];
    for rgb in list {
        let s = Spectrum::rgb_illuminant(rgb).unwrap();
        let back = emission_rgb(&s);
        let m = rgb[0].max(rgb[1]).max(rgb[2]);
        for k in 0..3 {
            assert!((back[k] - rgb[k]).abs() < TOL * m, "{rgb:?} → {back:?}");
        }
        for i in 0..=470 {
            assert!(s.eval((360.0 + i as f64) * 1e-9) >= 0.0);
        }
    }
    // scaled() scales the colour.
    let s = Spectrum::rgb_illuminant([0.2, 0.4, 0.1])
        .unwrap()
        .scaled(5.0);
    let back = emission_rgb(&s);
    for (k, t) in [1.0, 2.0, 0.5].iter().enumerate() {
        assert!((back[k] - t).abs() < 5.0 * TOL, "{back:?}");
    }
}

#[test]
fn reflectance_round_trip_on_the_whole_cube() {
    // 6³ colours covering the cube's faces, edges and corners (the hardest, most saturated
    // targets), through the library's 1 nm D65 integration.
    let n = 6;
    for i in 0..n {
        for j in 0..n {
            for k in 0..n {
                let rgb = [i, j, k].map(|v| v as f64 / (n - 1) as f64);
                let s = Spectrum::rgb_reflectance(rgb).unwrap();
                let back = xyz_to_linear_srgb(cie::reflectance_to_xyz_d65(&s));
                for c in 0..3 {
                    assert!((back[c] - rgb[c]).abs() < TOL, "{rgb:?} → {back:?}");
                }
            }
        }
    }
}
