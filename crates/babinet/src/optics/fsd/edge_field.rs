//! The closed-form edge-diffracted wave ψ̄_j of one straight screen-space edge (FSD Eq. 23–27),
//! with the depth phase integrated exactly along the edge.
//!
//! Conventions (docs/fsd.md §2, design.md "Physics conventions"): ξ is the transverse part of
//! the outgoing direction (direction sines); the edge runs from vertex a = v − e/2 to
//! b = v + e/2; m̂ points out of the obstacle Ā (into the opening); R = 1, so
//! 1/(kR|Ξ_j|) = k e_j².

use super::complex::Complex;
use glam::DVec2;
use std::f64::consts::PI;

/// σ_ζ of the per-edge central-lobe Gaussian χ (FSD Eq. 29): χ(ζ) = exp(−|ζ|²/(2σ_ζ²)).
pub const SIGMA_ZETA: f64 = 1.732_050_807_568_877_2; // √3

/// Below this |x/2| the along-edge profiles use their Taylor series (the direct formula loses
/// ~ε/y² relative accuracy; the series truncated after y⁹ errs by < y¹¹/10⁹ ≈ 2·10⁻¹⁶ here).
pub(super) const SERIES_HALF_X: f64 = 0.25;

/// sinc(y) = sin(y)/y, sinc(0) = 1.
#[inline]
pub fn sinc(y: f64) -> f64 {
    if y == 0.0 {
        1.0
    } else {
        y.sin() / y
    }
}

/// A(x) = (cos(x/2) − sinc(x/2))/x: the along-edge profile of the linear part of the amplitude
/// (odd in x; A(x) ≈ −x/12 near 0). Series: cos y − sinc y = Σ_{n≥1} (−1)ⁿ 2n y²ⁿ/(2n+1)!.
#[inline]
pub fn linear_profile(x: f64) -> f64 {
    let y = 0.5 * x;
    if y.abs() < SERIES_HALF_X {
        let y2 = y * y;
        // Σ_{n=1..5} (−1)ⁿ n y^{2n−1}/(2n+1)!, Horner in y².
        const C1: f64 = -1.0 / 6.0; // −1/3!
        const C2: f64 = 2.0 / 120.0; // 2/5!
        const C3: f64 = -3.0 / 5040.0; // −3/7!
        const C4: f64 = 4.0 / 362_880.0; // 4/9!
        const C5: f64 = -5.0 / 39_916_800.0; // −5/11!
        y * (C1 + y2 * (C2 + y2 * (C3 + y2 * (C4 + y2 * C5))))
    } else {
        (y.cos() - y.sin() / y) / x
    }
}

/// (α₁(ζ), α₂(ζ)) of FSD Eq. 26–27. Both carry the factor ζ_y/(2π|ζ|²), singular at ζ = 0
/// (α₂ ~ 1/|ζ|); at ζ = 0 exactly this returns (0, 0).
#[inline]
pub fn alpha(zeta: DVec2) -> (f64, f64) {
    let z2 = zeta.length_squared();
    if z2 == 0.0 {
        return (0.0, 0.0);
    }
    let pre = zeta.y / (2.0 * PI * z2);
    (pre * linear_profile(zeta.x), pre * sinc(0.5 * zeta.x))
}

/// [`alpha`] with one `sin_cos` of y = ζ_x/2 shared by α₁ (cos y, sin y) and α₂ (sinc y).
/// Agrees with [`alpha`] to rounding (same series below |y| = 0.25).
#[inline]
pub fn alpha_shared(zeta: DVec2) -> (f64, f64) {
    let z2 = zeta.length_squared();
    if z2 == 0.0 {
        return (0.0, 0.0);
    }
    let pre = zeta.y / (2.0 * PI * z2);
    let y = 0.5 * zeta.x;
    if y.abs() < SERIES_HALF_X {
        return (pre * linear_profile(zeta.x), pre * sinc(y));
    }
    let (s, c) = y.sin_cos();
    let sinc_y = s / y;
    (pre * (c - sinc_y) / zeta.x, pre * sinc_y)
}

/// (1 − χ(ζ))/|ζ|², finite at ζ = 0 (limit 1/(2σ_ζ²) = 1/6).
#[inline]
fn one_minus_chi_over_z2(z2: f64) -> f64 {
    let s = 0.5 / (SIGMA_ZETA * SIGMA_ZETA);
    if z2 * s < 1e-8 {
        s * (1.0 - 0.5 * s * z2)
    } else {
        -(-s * z2).exp_m1() / z2
    }
}

/// The per-edge lobes with the per-edge central lobe removed, ((1−χ)α₁², (1−χ)α₂²)
/// (the integrands of FSD Eq. 33 and the sampling lobes of Alg. 3); finite and continuous at ζ = 0.
#[inline]
pub fn lobes(zeta: DVec2) -> (f64, f64) {
    let z2 = zeta.length_squared();
    // α_n² (1−χ) = ζ_y² P_n(ζ_x)² /(4π² |ζ|⁴) · (1−χ) = [ζ_y²/|ζ|²]·[(1−χ)/|ζ|²]·P_n²/(4π²).
    let dir = if z2 == 0.0 { 0.0 } else { zeta.y * zeta.y / z2 };
    let c = dir * one_minus_chi_over_z2(z2) / (4.0 * PI * PI);
    let p1 = linear_profile(zeta.x);
    let p2 = sinc(0.5 * zeta.x);
    (c * p1 * p1, c * p2 * p2)
}

/// One straight diffracting edge of the projected obstacle boundary δĀ (FSD Fig. 3b).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DiffractingEdge {
    /// Midpoint v_j on the virtual screen, relative to the hit point O.
    pub mid: DVec2,
    /// Edge vector e_j, from vertex a to vertex b.
    pub edge: DVec2,
    /// Unit normal m̂_j ⟂ e_j, pointing out of the obstacle into the opening.
    pub normal: DVec2,
    /// Beam amplitude φ at a = v − e/2 and b = v + e/2 (real: the depth phase is applied per
    /// direction, see [`DiffractingEdge::field`]).
    pub amp_a: f64,
    pub amp_b: f64,
    /// Depth z (along ẑ, behind the screen positive) of the edge midpoint before projection.
    pub depth_mid: f64,
    /// ∇z of the (planar) triangle the edge belongs to, on the screen: z(q) = z(v) + g·(q − v).
    pub depth_gradient: DVec2,
    /// A fold: one side of an interior edge between front-facing triangles of different slope
    /// (its partner, with the other triangle's slope and normal, is in the same aperture). The
    /// pair cancels in the forward direction and restores the exact per-triangle depth phase
    /// elsewhere (docs/fsd.md §3).
    pub fold: bool,
}

impl DiffractingEdge {
    /// Edge length e_j.
    #[inline]
    pub fn length(&self) -> f64 {
        self.edge.length()
    }

    /// ζ = Ξ_j⁻ᵀ ξ = k (ξ·e_j, e_j (ξ·m̂_j)) (FSD Eq. 25, design.md).
    #[inline]
    pub fn zeta(&self, k: f64, xi: DVec2) -> DVec2 {
        DVec2::new(
            k * xi.dot(self.edge),
            k * self.length() * xi.dot(self.normal),
        )
    }

    /// ψ̄_j at transverse direction `xi` (R = 1), with `one_minus_cos` = 1 − cos θ_o of that
    /// direction, and `gradient_weight` = w/σ² for the beam-gradient correction (0: Eq. 23).
    ///
    /// Depth (FSD Eq. 20/24, corrected; docs/fsd.md §3): over the edge's triangle the obstacle
    /// field is φ_PL(q)·e^{ikz(q)(1−cos θ_o)} with z linear, so the phase is exactly a shift of
    /// the Fourier variable, ξ_eff = ξ − (1−cos θ_o)∇z, times e^{ikz(v)(1−cos θ_o)}. Eq. 23 is then
    /// evaluated at ξ_eff; along the edge this integrates the depth phase exactly instead of
    /// interpolating per-vertex phases linearly, and for a planar tilted sheet it is the flat
    /// result in the sheet's own Fourier variable.
    ///
    /// Beam gradient (docs/fsd.md §4): Eq. 22 drops −∫_Ā ∇φ·V e^{−ikξ·q}, V = iξ/(kξ²), a relative
    /// error O(1/(kσ|ξ|)). One more application of the divergence theorem moves it to the
    /// boundary: the edge amplitude becomes φ − V·∇φ = φ(1 + i ξ·q/(kξ²σ²)) for the Gaussian beam,
    /// leaving O(1/(kσ|ξ|)²). The caller fades it in with w = 1 − χ_B outside the central lobe,
    /// where the series is valid.
    #[inline]
    pub fn field(&self, k: f64, xi: DVec2, one_minus_cos: f64, gradient_weight: f64) -> Complex {
        let xi_eff = xi - one_minus_cos * self.depth_gradient;
        let zeta = self.zeta(k, xi_eff);
        let (a1, a2) = alpha_shared(zeta);
        let e2 = self.edge.length_squared();
        let phase = k * (one_minus_cos * self.depth_mid - xi.dot(self.mid));
        let x2 = xi_eff.length_squared();
        let (a, b) = if gradient_weight != 0.0 && x2 > 0.0 {
            let c = gradient_weight / (k * x2);
            let (qa, qb) = (self.mid - 0.5 * self.edge, self.mid + 0.5 * self.edge);
            (
                Complex::new(self.amp_a, self.amp_a * c * xi_eff.dot(qa)),
                Complex::new(self.amp_b, self.amp_b * c * xi_eff.dot(qb)),
            )
        } else {
            (Complex::new(self.amp_a, 0.0), Complex::new(self.amp_b, 0.0))
        };
        // FSD Eq. 23: e^{−ikξ·v}·k e²·[(a−b)α₁ + i(a+b)/2·α₂].
        let bracket = (a - b).scale(a1) + Complex::I * (a + b).scale(0.5 * a2);
        Complex::cis(phase) * bracket.scale(k * e2)
    }

    /// The same edge traversed the other way with the obstacle on the other side (FSD remark
    /// after Eq. 27): its field is exactly −ψ̄_j.
    pub fn opposite(&self) -> Self {
        DiffractingEdge {
            edge: -self.edge,
            normal: -self.normal,
            amp_a: self.amp_b,
            amp_b: self.amp_a,
            ..*self
        }
    }
}

/// 1 − cos θ for a transverse direction of length² `xi2` < 1, without cancellation.
#[inline]
pub fn one_minus_cos_from_sin2(xi2: f64) -> f64 {
    xi2 / (1.0 + (1.0 - xi2).max(0.0).sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn edge() -> DiffractingEdge {
        DiffractingEdge {
            mid: DVec2::new(3.0, -1.5),
            edge: DVec2::new(1.2, 0.7),
            normal: DVec2::new(-0.7, 1.2).normalize(),
            amp_a: 0.8,
            amp_b: 0.35,
            depth_mid: 2.0,
            depth_gradient: DVec2::new(0.4, -0.1),
            fold: false,
        }
    }

    #[test]
    fn linear_profile_series_matches_exact_formula() {
        // Across the switch the two branches agree to rounding; deep inside, the series agrees
        // with the exact formula evaluated in extended care (direct formula is fine at y ≥ 0.05).
        for &x in &[0.1, 0.2, 0.3, 0.45, 0.499_999, 0.5, 0.500_001, 0.7] {
            let y: f64 = 0.5 * x;
            let exact = (y.cos() - y.sin() / y) / x;
            let got = linear_profile(x);
            assert!(
                (got - exact).abs() <= 1e-13 * exact.abs(),
                "x={x}: {got} vs {exact}"
            );
            assert_eq!(linear_profile(-x), -got, "odd");
        }
        // Limit: A(x) → −x/12.
        for &x in &[1e-3, 1e-6, 1e-12] {
            assert!((linear_profile(x) / (-x / 12.0) - 1.0).abs() < 1e-6);
        }
        assert_eq!(linear_profile(0.0), 0.0);
    }

    #[test]
    fn alpha_continuous_at_zeta_x_zero() {
        // ζ_x → 0 along a line of fixed ζ_y: both α converge to the analytic limits.
        let zy = 1.7;
        let lim2 = zy / (2.0 * PI * zy * zy);
        let mut prev = alpha(DVec2::new(1e-2, zy));
        for i in 3..15 {
            let zx = 10f64.powi(-i);
            let (a1, a2) = alpha(DVec2::new(zx, zy));
            assert!((a2 - lim2).abs() < 1e-2f64.powi(1) * zx.max(1e-14) + 1e-15);
            assert!((a1 - lim2 * (-zx / 12.0)).abs() < 1e-6 * zx);
            assert!((a1 - prev.0).abs() < 1e-2 && (a2 - prev.1).abs() < 1e-3);
            prev = (a1, a2);
        }
        assert_eq!(alpha(DVec2::new(0.0, zy)).0, 0.0);
        assert!((alpha(DVec2::new(0.0, zy)).1 - lim2).abs() < 1e-15);
    }

    #[test]
    fn lobes_stable_at_zeta_zero() {
        // (1−χ)α₂² → sin²(arg ζ)/(24π²) as ζ → 0; (1−χ)α₁² → 0.
        let dir = DVec2::new(0.6, 0.8);
        let lim = 0.64 / (24.0 * PI * PI);
        for i in 1..12 {
            let r = 10f64.powi(-i);
            let (l1, l2) = lobes(dir * r);
            assert!(
                (l2 / lim - 1.0).abs() < 1e-1 * r.max(1e-12) + 1e-12,
                "r={r} l2={l2}"
            );
            assert!(l1.is_finite() && l1 < 1e-4 * r);
        }
        assert_eq!(lobes(DVec2::ZERO), (0.0, 0.0));
        // Agrees with the direct definition away from 0.
        let z = DVec2::new(2.3, -1.1);
        let (a1, a2) = alpha(z);
        let chi = (-z.length_squared() / 6.0).exp();
        let (l1, l2) = lobes(z);
        assert!((l1 - (1.0 - chi) * a1 * a1).abs() < 1e-15);
        assert!((l2 - (1.0 - chi) * a2 * a2).abs() < 1e-15);
    }

    #[test]
    fn opposite_edges_cancel_exactly() {
        let e = edge();
        let o = e.opposite();
        let k = 2.0 * PI;
        for i in 0..50 {
            let xi = DVec2::new(0.013 * i as f64 - 0.3, 0.021 * (i % 7) as f64 - 0.05);
            let omc = one_minus_cos_from_sin2(xi.length_squared());
            let s = e.field(k, xi, omc, 0.0) + o.field(k, xi, omc, 0.0);
            assert!(
                s.abs() <= 1e-14 * e.field(k, xi, omc, 0.0).abs().max(1e-300),
                "i={i}"
            );
        }
    }

    /// Eq. 23 against direct quadrature of the Eq. 22 boundary integral for this edge, with the
    /// depth phase e^{ikz(1−cosθ)} taken exactly along the edge and the Eq. 22 prefactor at ξ_eff.
    #[test]
    fn closed_form_matches_line_integral() {
        let e = edge();
        let k = 2.0 * PI / 0.9;
        let n = 4000;
        for &xi in &[
            DVec2::new(0.11, 0.05),
            DVec2::new(-0.4, 0.3),
            DVec2::new(0.02, -0.6),
        ] {
            let omc = one_minus_cos_from_sin2(xi.length_squared());
            let xe = xi - omc * e.depth_gradient;
            let pre = Complex::new(0.0, xe.dot(e.normal) / (2.0 * PI * xe.length_squared()));
            let mut acc = Complex::ZERO;
            for i in 0..n {
                let t = (i as f64 + 0.5) / n as f64 - 0.5;
                let q = e.mid + t * e.edge;
                let amp = e.amp_a * (0.5 - t) + e.amp_b * (0.5 + t);
                let z = e.depth_mid + e.depth_gradient.dot(q - e.mid);
                acc += Complex::cis(k * (omc * z - xi.dot(q))).scale(amp * e.length() / n as f64);
            }
            let reference = pre * acc;
            let got = e.field(k, xi, omc, 0.0);
            assert!(
                (got - reference).abs() < 1e-6 * reference.abs(),
                "{got:?} vs {reference:?}"
            );
        }
    }
}
