//! Beam integrals over the projected obstacle from its boundary alone: P_Ā = ∫_Ā |φ|² (FSD
//! Eq. 31) and ∫_Ā φ (the integral of FSD Eq. 34), for the exact Gaussian beam
//! φ(q) = exp(−|q|²/2σ²) (docs/fsd.md §8).
//!
//! Both integrands are g_s(q) = exp(−|q|²/s²), radially symmetric about the hit O (s = σ for
//! |φ|², s = √2σ for φ). For a triangle T with corners P₀P₁P₂ counter-clockwise,
//! ∫_T g_s = Σ_i I(P_i, P_{i+1}) with the signed "origin triangle" integral
//!
//!   I(A, B) = ∫_{OAB} g_s d²q  (positive when O, A, B turn counter-clockwise),
//!
//! so over a set of triangles every edge used twice with opposite orientations (an interior
//! edge of a non-overlapping triangulation) cancels exactly and only the rest — the boundary —
//! is integrated ([`super::Aperture::build`] keeps the net orientation count of every edge, so
//! overlapping or folded-over projections are summed exactly like the triangles, see there).
//!
//! **I(A, B) in closed form up to one smooth 1-D integral.** With q = r·(A + t(B−A)),
//! r, t ∈ [0, 1] (Jacobian r·(A×B)) and ∫₀¹ e^{−r²x} r dr = h(x)/2, h(x) = (1 − e^{−x})/x:
//!
//!   I(A, B) = (d s²/2) ∫_{w_A}^{w_B} h(d² + w²) dw,
//!
//! where d = (A×B)/(|B−A| s) is the signed distance of the line AB from O and w the coordinate
//! along it, both in units of s. (This is the lever's (s²/2)∫(1 − e^{−ρ(φ)²/s²}) dφ with
//! dφ = d dw/(d² + w²), written without the 1/ρ² singularity of the angle form: h is entire,
//! 0 < h ≤ 1, and d → 0 gives I → 0 smoothly.)
//!
//! - Where d² + w² ≥ [`TAIL_X`] = 40, e^{−x} < 4.3·10⁻¹⁸ is below half an ulp of 1, so h = 1/x
//!   to rounding and that part is the closed form ∫ dw/(d² + w²) (an arctangent). This is not a
//!   cut-off: no area is dropped, the far part of every edge is integrated exactly.
//! - The window |w| < √(40 − d²) (at most 2√40 ≈ 12.6 units of s) is integrated by
//!   Gauss–Legendre panels with a proven bound: for w = a + ib, |h(d² + w²)| =
//!   |∫₀¹ e^{−(d²+w²)t} dt| ≤ max(1, e^{b²}), so on a panel of half-width H mapped to [−1, 1]
//!   the integrand is analytic in every Bernstein ellipse E_ρ with |f| ≤ exp(H²(ρ − 1/ρ)²/4),
//!   and the n-point rule errs by at most H·(64/15)·M ρ^{−2n}/(ρ² − 1) (Trefethen,
//!   "Approximation Theory and Approximation Practice", Thm 19.3). [`RULES`] lists, per n, the
//!   largest H for which the best ρ gives ≤ 10⁻¹³·H (checked by `rule_half_widths_meet_bound`);
//!   a window is one panel of the smallest rule that covers it, or panels of the 16-point rule.
//!   Since h ≥ h(40) = 0.025 on the window, each I(A, B) has relative error ≤ 4·10⁻¹² plus
//!   rounding; over a boundary the absolute error is ≤ 4·10⁻¹²·Σ|I_e|.

use glam::DVec2;

/// d² + w² above which h(x) = (1 − e^{−x})/x equals 1/x to double rounding (e^{−40} = 4.2·10⁻¹⁸
/// < 2⁻⁵⁴): the exact closed form takes over there.
pub const TAIL_X: f64 = 40.0;

/// A Gauss–Legendre rule on [−1, 1] and the largest panel half-width (in units of s) for which
/// its error bound (module docs) is ≤ 10⁻¹³ per unit half-width.
struct Rule {
    half_width: f64,
    nodes: &'static [(f64, f64)],
}

/// Gauss–Legendre nodes and weights (computed with 40-digit arithmetic, rounded to f64).
const GL2: [(f64, f64); 2] = [(-0.5773502691896257, 1.0), (0.5773502691896257, 1.0)];
const GL3: [(f64, f64); 3] = [
    (-0.7745966692414834, 0.5555555555555556),
    (0.0, 0.8888888888888888),
    (0.7745966692414834, 0.5555555555555556),
];
const GL4: [(f64, f64); 4] = [
    (-0.8611363115940526, 0.34785484513745385),
    (-0.33998104358485626, 0.6521451548625461),
    (0.33998104358485626, 0.6521451548625461),
    (0.8611363115940526, 0.34785484513745385),
];
const GL6: [(f64, f64); 6] = [
    (-0.932469514203152, 0.17132449237917036),
    (-0.6612093864662645, 0.3607615730481386),
    (-0.2386191860831969, 0.46791393457269104),
    (0.2386191860831969, 0.46791393457269104),
    (0.6612093864662645, 0.3607615730481386),
    (0.932469514203152, 0.17132449237917036),
];
const GL8: [(f64, f64); 8] = [
    (-0.9602898564975363, 0.10122853629037626),
    (-0.7966664774136267, 0.22238103445337448),
    (-0.525532409916329, 0.31370664587788727),
    (-0.1834346424956498, 0.362683783378362),
    (0.1834346424956498, 0.362683783378362),
    (0.525532409916329, 0.31370664587788727),
    (0.7966664774136267, 0.22238103445337448),
    (0.9602898564975363, 0.10122853629037626),
];
const GL12: [(f64, f64); 12] = [
    (-0.9815606342467192, 0.04717533638651183),
    (-0.9041172563704749, 0.10693932599531843),
    (-0.7699026741943047, 0.16007832854334622),
    (-0.5873179542866175, 0.20316742672306592),
    (-0.3678314989981802, 0.2334925365383548),
    (-0.1252334085114689, 0.24914704581340277),
    (0.1252334085114689, 0.24914704581340277),
    (0.3678314989981802, 0.2334925365383548),
    (0.5873179542866175, 0.20316742672306592),
    (0.7699026741943047, 0.16007832854334622),
    (0.9041172563704749, 0.10693932599531843),
    (0.9815606342467192, 0.04717533638651183),
];
const GL16: [(f64, f64); 16] = [
    (-0.9894009349916499, 0.027152459411754096),
    (-0.9445750230732326, 0.062253523938647894),
    (-0.8656312023878318, 0.09515851168249279),
    (-0.755404408355003, 0.12462897125553388),
    (-0.6178762444026438, 0.14959598881657674),
    (-0.45801677765722737, 0.16915651939500254),
    (-0.2816035507792589, 0.18260341504492358),
    (-0.09501250983763744, 0.1894506104550685),
    (0.09501250983763744, 0.1894506104550685),
    (0.2816035507792589, 0.18260341504492358),
    (0.45801677765722737, 0.16915651939500254),
    (0.6178762444026438, 0.14959598881657674),
    (0.755404408355003, 0.12462897125553388),
    (0.8656312023878318, 0.09515851168249279),
    (0.9445750230732326, 0.062253523938647894),
    (0.9894009349916499, 0.027152459411754096),
];

/// Rules by increasing cost; half-widths from the bound of the module docs (ρ optimised per
/// rule, rounded down; `rule_half_widths_meet_bound` re-checks them).
const RULES: [Rule; 7] = [
    Rule {
        half_width: 0.0061,
        nodes: &GL2,
    },
    Rule {
        half_width: 0.047,
        nodes: &GL3,
    },
    Rule {
        half_width: 0.117,
        nodes: &GL4,
    },
    Rule {
        half_width: 0.342,
        nodes: &GL6,
    },
    Rule {
        half_width: 0.643,
        nodes: &GL8,
    },
    Rule {
        half_width: 1.352,
        nodes: &GL12,
    },
    Rule {
        half_width: 2.113,
        nodes: &GL16,
    },
];

/// h(x) = (1 − e^{−x})/x = ∫₀¹ e^{−xt} dt for x ≥ 0 (h(0) = 1), without cancellation: expm1
/// below x = 1/2, the cheaper exp above (1 − e^{−x} ≥ 0.39 there, so its rounding costs at most
/// 6·10⁻¹⁶ relative).
#[inline]
fn h(x: f64) -> f64 {
    if x == 0.0 {
        1.0
    } else if x < 0.5 {
        -(-x).exp_m1() / x
    } else {
        (1.0 - (-x).exp()) / x
    }
}

/// ∫_{p}^{q} dw/(a² + w²) for a > 0 and p ≤ q on one side of 0 or with a² ≥ TAIL_X.
#[inline]
fn lorentz(a: f64, p: f64, q: f64) -> f64 {
    if p * q >= 0.0 {
        // atan(q/a) − atan(p/a) without cancellation when both are near ±π/2.
        (a * (q - p) / (a * a + p * q)).atan() / a
    } else {
        ((q / a).atan() - (p / a).atan()) / a
    }
}

/// ∫_{c0}^{c1} h(d2 + w²) dw by Gauss–Legendre panels (error bound in the module docs).
fn window(d2: f64, c0: f64, c1: f64) -> f64 {
    let hs = 0.5 * (c1 - c0);
    let last = &RULES[RULES.len() - 1];
    let (rule, panels) = match RULES.iter().find(|r| r.half_width >= hs) {
        Some(r) => (r, 1),
        None => (last, (hs / last.half_width).ceil() as usize),
    };
    let hp = hs / panels as f64;
    let mut acc = 0.0;
    for p in 0..panels {
        let c = c0 + (2 * p + 1) as f64 * hp;
        let mut sum = 0.0;
        for &(x, wgt) in rule.nodes {
            let w = c + hp * x;
            sum += wgt * h(d2 + w * w);
        }
        acc += hp * sum;
    }
    acc
}

/// I(A, B) = ∫_{OAB} exp(−|q|²/s²) d²q, signed (positive when O, A, B turn counter-clockwise).
/// Exact to a relative 4·10⁻¹² plus rounding (module docs); I(B, A) = −I(A, B).
pub fn origin_triangle_gaussian(a: DVec2, b: DVec2, s: f64) -> f64 {
    // One traversal direction per segment, so that I(B, A) = −I(A, B) bitwise.
    if (b.x, b.y) < (a.x, a.y) {
        return -origin_triangle_gaussian(b, a, s);
    }
    let e = b - a;
    let len = e.length();
    if len == 0.0 {
        return 0.0;
    }
    let u = e / len;
    let inv_s = 1.0 / s;
    let d = a.perp_dot(u) * inv_s; // signed distance of the line AB from O
    if d == 0.0 {
        return 0.0; // O on the line: the triangle OAB is degenerate
    }
    let w0 = a.dot(u) * inv_s;
    let w1 = w0 + len * inv_s;
    let (d2, ad) = (d * d, d.abs());
    let integral = if d2 >= TAIL_X {
        lorentz(ad, w0, w1)
    } else {
        let half = (TAIL_X - d2).sqrt();
        let mut acc = 0.0;
        if w0 < -half {
            acc += lorentz(ad, w0, w1.min(-half));
        }
        let (c0, c1) = (w0.max(-half), w1.min(half));
        if c1 > c0 {
            acc += window(d2, c0, c1);
        }
        if w1 > half {
            acc += lorentz(ad, w0.max(half), w1);
        }
        acc
    };
    0.5 * d * s * s * integral
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// The half-widths in RULES satisfy the Bernstein-ellipse bound H·(64/15)·M ρ^{−2n}/(ρ²−1)
    /// ≤ 10⁻¹³·H for some ρ, with M = exp(H²(ρ − 1/ρ)²/4), and every rule integrates
    /// polynomials of degree 2n − 1 exactly.
    #[test]
    fn rule_half_widths_meet_bound() {
        for r in &RULES {
            let n = r.nodes.len() as i32;
            let mut best = f64::INFINITY;
            let mut rho: f64 = 1.001;
            while rho < 200.0 {
                let b = 0.5 * r.half_width * (rho - 1.0 / rho);
                let bound = 64.0 / 15.0 * (b * b).exp() * rho.powi(-2 * n) / (rho * rho - 1.0);
                best = best.min(bound);
                rho *= 1.001;
            }
            assert!(best <= 1e-13, "n = {n}: bound {best:e}");
            for deg in 0..2 * n {
                let q: f64 = r.nodes.iter().map(|&(x, w)| w * x.powi(deg)).sum();
                let exact = if deg % 2 == 0 {
                    2.0 / (deg + 1) as f64
                } else {
                    0.0
                };
                assert!((q - exact).abs() < 1e-15, "n = {n}, degree {deg}: {q}");
            }
        }
    }

    /// Reference: ∫ h(d² + w²) dw by composite Simpson with 2·10⁵ intervals.
    fn reference(a: DVec2, b: DVec2, s: f64) -> f64 {
        let n = 200_000;
        let mut acc = 0.0;
        for i in 0..=n {
            let t = i as f64 / n as f64;
            let p = a + (b - a) * t;
            let w = if i == 0 || i == n {
                1.0
            } else if i % 2 == 1 {
                4.0
            } else {
                2.0
            };
            acc += w * h(p.length_squared() / (s * s));
        }
        0.5 * a.perp_dot(b) * acc / (3.0 * n as f64)
    }

    #[test]
    fn origin_triangle_matches_reference_and_is_antisymmetric() {
        let s = 25.0;
        let cases = [
            (DVec2::new(3.0, -40.0), DVec2::new(5.0, 60.0)),
            (DVec2::new(-1e-3, -400.0), DVec2::new(1e-3, 400.0)),
            (DVec2::new(100.0, 10.0), DVec2::new(-80.0, 190.0)),
            (DVec2::new(200.0, -200.0), DVec2::new(200.0, 200.0)),
            (DVec2::new(12.0, 3.0), DVec2::new(12.5, 4.4)),
            (DVec2::new(0.1, 0.0), DVec2::new(0.1, 1e-4)),
            (DVec2::new(-150.0, -149.0), DVec2::new(160.0, 158.0)),
        ];
        for (a, b) in cases {
            let got = origin_triangle_gaussian(a, b, s);
            let want = reference(a, b, s);
            assert!(
                (got - want).abs() <= 1e-10 * want.abs() + 1e-13 * s * s,
                "{a} {b}: {got} vs {want}"
            );
            assert_eq!(origin_triangle_gaussian(b, a, s), -got);
        }
        assert_eq!(
            origin_triangle_gaussian(DVec2::new(-3.0, 0.0), DVec2::new(5.0, 0.0), s),
            0.0
        );
    }

    /// Closed forms: a line at distance d, infinite both ways, gives (s²/2)π erf(d/s); a square
    /// of half-side c centred on O gives π s² erf(c/s)².
    #[test]
    fn closed_forms() {
        // erf(0.4), erf(1.6), erf(3.0) (Abramowitz & Stegun Table 7.1 / 40-digit mpmath).
        let erf = [
            (0.4, 0.428_392_355_046_668_45),
            (1.6, 0.976_348_383_344_644),
            (3.0, 0.999_977_909_503_001_4),
        ];
        let s = 7.0;
        for (x, e) in erf {
            let d = x * s;
            let far = 1e13 * s; // the finite line misses d·s²/far: 10⁻¹³ relative
            let line = origin_triangle_gaussian(DVec2::new(d, -far), DVec2::new(d, far), s);
            assert!(
                (line / (0.5 * s * s * PI * e) - 1.0).abs() < 1e-12,
                "{x}: {line} vs {}",
                0.5 * s * s * PI * e
            );
            let c = [
                DVec2::new(-d, -d),
                DVec2::new(d, -d),
                DVec2::new(d, d),
                DVec2::new(-d, d),
            ];
            let sq: f64 = (0..4)
                .map(|i| origin_triangle_gaussian(c[i], c[(i + 1) % 4], s))
                .sum();
            assert!((sq / (PI * s * s * e * e) - 1.0).abs() < 1e-12, "{x}: {sq}");
        }
    }
}
