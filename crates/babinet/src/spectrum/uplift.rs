//! RGB → spectrum uplift after Jakob & Hanika 2019, "A Low-Dimensional Function Space for
//! Efficient Spectral Upsampling" (Computer Graphics Forum 38(2), Eurographics).
//!
//! A colour becomes s(λ) = S(c₀t² + c₁t + c₂) with the paper's sigmoid S(x) = ½ + x / (2√(1 + x²))
//! and t = (λ − 360 nm) / 470 nm the normalised wavelength (the paper's optimiser also works on a
//! normalised axis; it keeps the 3×3 normal equations well conditioned). The coefficients are
//! fitted per colour when the spectrum is built, as the paper's optimiser fits one entry of its
//! table: Gauss–Newton with Levenberg–Marquardt damping on the CIELAB difference between
//! the target colour and the reflectance seen under D65, started from a grey and walked to the
//! target in small steps (the paper fills its table the same way, warm-starting each entry from
//! its neighbour). Scenes hold few colours, so there is no precomputed 3-D table; fits are cached.

use std::collections::HashMap;
use std::sync::Mutex;

use super::cie::{d65_weights, CIE_SAMPLES, VISIBLE_MAX, VISIBLE_MIN};
use super::srgb::linear_srgb_to_xyz;

/// Normalised wavelength t ∈ [0, 1] over the CIE range 360–830 nm; outside it is clamped, so a
/// reflectance keeps its end values (an RGB colour says nothing about UV, IR or radio waves).
pub fn normalised_wavelength(lambda: f64) -> f64 {
    ((lambda - VISIBLE_MIN) / (VISIBLE_MAX - VISIBLE_MIN)).clamp(0.0, 1.0)
}

/// The sigmoid of Jakob & Hanika 2019: maps ℝ onto (0, 1) with algebraic (not exponential) tails.
pub fn sigmoid(x: f64) -> f64 {
    if x.is_infinite() {
        return if x > 0.0 { 1.0 } else { 0.0 };
    }
    0.5 + x / (2.0 * (1.0 + x * x).sqrt())
}

/// dS/dx = ½ (1 + x²)^(−3/2); `xyz_with_jacobian` inlines it, the tests check both.
#[cfg(test)]
fn sigmoid_derivative(x: f64) -> f64 {
    0.5 / (1.0 + x * x).powf(1.5)
}

/// Inverse of [`sigmoid`] for y ∈ (0, 1).
fn sigmoid_inverse(y: f64) -> f64 {
    let u = 2.0 * y - 1.0;
    u / (1.0 - u * u).sqrt()
}

/// s(t) for polynomial coefficients `c` (c₀ t² + c₁ t + c₂).
pub fn eval_sigmoid_polynomial(c: [f64; 3], t: f64) -> f64 {
    sigmoid((c[0] * t + c[1]) * t + c[2])
}

/// Result of a fit: coefficients and the remaining CIELAB error ΔE*ab of the reflectance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SigmoidFit {
    pub coeffs: [f64; 3],
    pub delta_e: f64,
}

/// CIELAB f(t) of CIE 015:2018 Eq. 8.8 with its linear segment below (6/29)³, and f'(t).
fn lab_f(t: f64) -> (f64, f64) {
    const DELTA: f64 = 6.0 / 29.0;
    if t > DELTA * DELTA * DELTA {
        let c = t.cbrt();
        (c, 1.0 / (3.0 * c * c))
    } else {
        (
            t / (3.0 * DELTA * DELTA) + 4.0 / 29.0,
            1.0 / (3.0 * DELTA * DELTA),
        )
    }
}

/// CIELAB of `xyz` relative to `white`, and the Jacobian d(L, a, b)/d(X, Y, Z).
fn lab_with_jacobian(xyz: [f64; 3], white: [f64; 3]) -> ([f64; 3], [[f64; 3]; 3]) {
    let (fx, dx) = lab_f(xyz[0] / white[0]);
    let (fy, dy) = lab_f(xyz[1] / white[1]);
    let (fz, dz) = lab_f(xyz[2] / white[2]);
    let (dx, dy, dz) = (dx / white[0], dy / white[1], dz / white[2]);
    let lab = [116.0 * fy - 16.0, 500.0 * (fx - fy), 200.0 * (fy - fz)];
    let jac = [
        [0.0, 116.0 * dy, 0.0],
        [500.0 * dx, -500.0 * dy, 0.0],
        [0.0, 200.0 * dy, -200.0 * dz],
    ];
    (lab, jac)
}

/// XYZ under D65 (white Y = 1) of the sigmoid reflectance and its derivative with respect to
/// the coefficients, by the 1 nm trapezoid rule of [`d65_weights`].
fn xyz_with_jacobian(c: [f64; 3]) -> ([f64; 3], [[f64; 3]; 3]) {
    let w = d65_weights();
    let mut xyz = [0.0; 3];
    let mut jac = [[0.0; 3]; 3];
    let n = (CIE_SAMPLES - 1) as f64;
    for (i, wi) in w.iter().enumerate() {
        let t = i as f64 / n;
        let x = (c[0] * t + c[1]) * t + c[2];
        // S and S' share √(1 + x²): S = ½ + x/(2r), S' = 1/(2r³).
        let q = 1.0 + x * x;
        let r = q.sqrt();
        let s = 0.5 + x / (2.0 * r);
        let ds = 0.5 / (q * r);
        let basis = [t * t, t, 1.0];
        for k in 0..3 {
            xyz[k] += wi[k] * s;
            for (j, b) in basis.iter().enumerate() {
                jac[k][j] += wi[k] * ds * b;
            }
        }
    }
    (xyz, jac)
}

fn mat_mul(a: &[[f64; 3]; 3], b: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let mut m = [[0.0; 3]; 3];
    for r in 0..3 {
        for c in 0..3 {
            m[r][c] = (0..3).map(|k| a[r][k] * b[k][c]).sum();
        }
    }
    m
}

/// Solves the 3×3 system `a x = b` by Cramer's rule; `None` if (numerically) singular.
fn solve3(a: &[[f64; 3]; 3], b: [f64; 3]) -> Option<[f64; 3]> {
    let det = |m: &[[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(a);
    if !d.is_finite() || d.abs() <= 1e-300 {
        return None;
    }
    let mut x = [0.0; 3];
    for (j, xj) in x.iter_mut().enumerate() {
        let mut m = *a;
        for r in 0..3 {
            m[r][j] = b[r];
        }
        *xj = det(&m) / d;
    }
    Some(x)
}

/// Residual (CIELAB difference) and its Jacobian with respect to the coefficients.
fn residual(c: [f64; 3], target_lab: [f64; 3], white: [f64; 3]) -> ([f64; 3], [[f64; 3]; 3]) {
    let (xyz, dxyz) = xyz_with_jacobian(c);
    let (lab, dlab) = lab_with_jacobian(xyz, white);
    let r = [
        lab[0] - target_lab[0],
        lab[1] - target_lab[1],
        lab[2] - target_lab[2],
    ];
    (r, mat_mul(&dlab, &dxyz))
}

fn norm2(r: [f64; 3]) -> f64 {
    r[0] * r[0] + r[1] * r[1] + r[2] * r[2]
}

/// Levenberg–Marquardt iterations from `c` toward `target_lab`; returns the coefficients and ΔE.
fn levenberg_marquardt(
    mut c: [f64; 3],
    target_lab: [f64; 3],
    white: [f64; 3],
    iterations: usize,
    tol: f64,
) -> ([f64; 3], f64) {
    let (mut r, mut j) = residual(c, target_lab, white);
    let mut cost = norm2(r);
    let mut mu = 1e-6;
    for _ in 0..iterations {
        if cost.sqrt() < tol {
            break;
        }
        // Normal equations (JᵀJ + μ diag(JᵀJ)) δ = −Jᵀr (Marquardt's scaling).
        let mut jtj = [[0.0; 3]; 3];
        let mut jtr = [0.0; 3];
        for a in 0..3 {
            for b in 0..3 {
                jtj[a][b] = (0..3).map(|k| j[k][a] * j[k][b]).sum();
            }
            jtr[a] = -(0..3).map(|k| j[k][a] * r[k]).sum::<f64>();
        }
        let mut improved = false;
        for _ in 0..16 {
            let mut m = jtj;
            for (a, row) in m.iter_mut().enumerate() {
                row[a] += mu * jtj[a][a].max(1e-12);
            }
            let Some(delta) = solve3(&m, jtr) else {
                mu *= 10.0;
                continue;
            };
            let trial = [c[0] + delta[0], c[1] + delta[1], c[2] + delta[2]];
            let (rt, jt) = residual(trial, target_lab, white);
            let ct = norm2(rt);
            if ct.is_finite() && ct < cost {
                c = trial;
                r = rt;
                j = jt;
                cost = ct;
                mu = (mu / 3.0).max(1e-12);
                improved = true;
                break;
            }
            mu *= 4.0;
        }
        if !improved {
            break;
        }
    }
    (c, cost.sqrt())
}

/// Continuation steps from grey to the target colour.
const CONTINUATION_STEPS: usize = 8;
/// Iteration limits of the intermediate and final LM solves.
const STEP_ITERATIONS: usize = 12;
const FINAL_ITERATIONS: usize = 100;
/// ΔE*ab at which the final solve stops: far below visibility (~1) and below 1e-5 in linear sRGB.
const FINAL_DELTA_E: f64 = 1e-7;
/// Greys stay strictly inside (0, 1) for the starting point's inverse sigmoid.
const GREY_LIMIT: f64 = 1e-4;

/// Fits the sigmoid polynomial to a linear-sRGB reflectance `rgb` (each in [0, 1]) under D65.
pub fn fit_reflectance(rgb: [f64; 3]) -> SigmoidFit {
    let key = rgb.map(f64::to_bits);
    if let Some(fit) = cache().lock().ok().and_then(|c| c.get(&key).copied()) {
        return fit;
    }
    let white = linear_srgb_to_xyz([1.0; 3]);
    let lab_of = |rgb: [f64; 3]| lab_with_jacobian(linear_srgb_to_xyz(rgb), white).0;
    // Start at the grey of the same luminance (Y row of the sRGB matrix), which the sigmoid
    // represents exactly as a constant.
    let y = linear_srgb_to_xyz(rgb)[1].clamp(GREY_LIMIT, 1.0 - GREY_LIMIT);
    let grey = [y; 3];
    let mut c = [0.0, 0.0, sigmoid_inverse(y)];
    for step in 1..CONTINUATION_STEPS {
        let f = step as f64 / CONTINUATION_STEPS as f64;
        let target = [0, 1, 2].map(|k| grey[k] + (rgb[k] - grey[k]) * f);
        c = levenberg_marquardt(c, lab_of(target), white, STEP_ITERATIONS, 1e-3).0;
    }
    let (coeffs, delta_e) =
        levenberg_marquardt(c, lab_of(rgb), white, FINAL_ITERATIONS, FINAL_DELTA_E);
    let fit = SigmoidFit { coeffs, delta_e };
    if let Ok(mut cache) = cache().lock() {
        if cache.len() >= CACHE_CAPACITY {
            cache.clear();
        }
        cache.insert(key, fit);
    }
    fit
}

/// Fits are cached by the exact bits of the colour; the cache is emptied when it reaches this
/// size (scenes hold few distinct colours, textures would use a table instead).
const CACHE_CAPACITY: usize = 4096;

fn cache() -> &'static Mutex<HashMap<[u64; 3], SigmoidFit>> {
    use std::sync::OnceLock;
    static CACHE: OnceLock<Mutex<HashMap<[u64; 3], SigmoidFit>>> = OnceLock::new();
    CACHE.get_or_init(|| Mutex::new(HashMap::new()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sigmoid_inverse_and_derivative() {
        for y in [1e-6, 0.1, 0.5, 0.9, 1.0 - 1e-6] {
            assert!((sigmoid(sigmoid_inverse(y)) - y).abs() < 1e-12);
        }
        for x in [-30.0, -1.0, 0.0, 0.7, 12.0] {
            let h = 1e-6;
            let fd = (sigmoid(x + h) - sigmoid(x - h)) / (2.0 * h);
            assert!((fd - sigmoid_derivative(x)).abs() < 1e-8);
        }
        assert_eq!(sigmoid(f64::INFINITY), 1.0);
        assert_eq!(sigmoid(f64::NEG_INFINITY), 0.0);
    }

    #[test]
    fn analytic_jacobian_matches_finite_differences() {
        let c = [3.0, -2.5, 0.4];
        let (_, j) = xyz_with_jacobian(c);
        for k in 0..3 {
            let h = 1e-6;
            let (mut cp, mut cm) = (c, c);
            cp[k] += h;
            cm[k] -= h;
            let (xp, _) = xyz_with_jacobian(cp);
            let (xm, _) = xyz_with_jacobian(cm);
            for r in 0..3 {
                assert!(((xp[r] - xm[r]) / (2.0 * h) - j[r][k]).abs() < 1e-7);
            }
        }
    }

    #[test]
    fn grey_fits_are_nearly_constant() {
        let fit = fit_reflectance([0.18; 3]);
        assert!(fit.delta_e < 1e-6);
        assert!(fit.coeffs[0].abs() < 0.05 && fit.coeffs[1].abs() < 0.05);
    }
}
