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
//! - Where d² + w² ≥ [`TAIL_X`] = 30, h = (1 − e^{−x})/x is 1/x within a relative
//!   e^{−x}/(1 − e^{−x}) ≤ 9.4·10⁻¹⁴, so that part is the closed form ∫ dw/(d² + w²) (an
//!   arctangent) with that relative error — far below the window's bound below. This is not a
//!   cut-off: no area is dropped, the far part of every edge is integrated in closed form. (It was
//!   40, where 1/x is exact to rounding; 30 shortens every window by ≥ 13 % and puts an edge
//!   8σ from O, such as a screen's outer rim in the benchmarks, entirely in the tails.)
//! - The window |w| < √(30 − d²) (at most 2√30 ≈ 11 units of s) is integrated by
//!   Gauss–Legendre panels with a proven bound: for w = a + ib, |h(d² + w²)| =
//!   |∫₀¹ e^{−(d²+w²)t} dt| ≤ max(1, e^{b²}), so on a panel of half-width H mapped to [−1, 1]
//!   the integrand is analytic in every Bernstein ellipse E_ρ with |f| ≤ exp(H²(ρ − 1/ρ)²/4),
//!   and the n-point rule errs by at most H·(64/15)·M ρ^{−2(n−1)}/(ρ² − 1) (Trefethen,
//!   "Approximation Theory and Approximation Practice", Thm 19.3, whose I_n is the (n+1)-point
//!   rule; the half-widths used to follow ρ^{−2n}, which let the 3-point rule err by 10⁻¹¹).
//!   `RULES` lists, per n, the largest H for which the best ρ gives ≤ 10⁻¹³·H (checked by
//!   `rule_half_widths_meet_bound`, and against a fine reference by `rules_meet_bound_on_h`);
//!   a window is one panel of the smallest rule that covers it, or panels of the 32-point rule.
//!   Since h ≥ h(30) = 1/30 on the window, each I(A, B) has relative error ≤ 4·10⁻¹² plus
//!   rounding; over a boundary the absolute error is ≤ 4·10⁻¹²·Σ|I_e|.
//! - **An edge that spans the whole window** (the side of a long slit, a wall's border crossing
//!   the beam) needs no quadrature: over all w, ∫ h(d² + w²) dw = ∫₀¹ e^{−d²t} √(π/t) dt =
//!   π·erf(|d|)/|d|, and the parts beyond ±half are tails, where h is 1/x as above, so the window
//!   is (in units of s) π·erf(|d|)/|d| − 2·atan(|d|/half)/|d| — two erfs (libm's, < 1 ulp) and
//!   one arctangent for both integrals of [`origin_triangle_beam_pair`], instead of two 32-point
//!   panels. The difference loses digits as the window shrinks (both terms → π); from
//!   half-windows of 2σ its rounding (a few ulps of π) and the tails' 1/x error (9.4·10⁻¹⁴ of
//!   ≤ 2·atan(|d|/half)) stay below 1.5·10⁻¹² of the window part |d|/2·∫ h ≥ |d|·half/60σ²,
//!   inside the windows' 4·10⁻¹² bound (against compensated Simpson quadrature it is within
//!   2·10⁻¹⁴: `full_windows_match_quadrature`). It is used where the window needs more than one
//!   panel (half > 4.99σ, |d| < 5.9σ); shorter windows are cheaper in the lanes below.
//!
//! **Both integrals of one edge at once** ([`origin_triangle_beam_pair`], what
//! [`super::Aperture::build`] uses): s = σ and s = √2σ share the nodes of one set of panels,
//! sized for s = σ (the stricter, in scene units) over the window of s = √2σ (the wider,
//! r² < 2·30σ²). With x = r²/2σ², e^{−r²/σ²} = (e^{−x})², so one exp serves both; below
//! x = 1/2 the series of h replaces expm1. On that window h(r²/σ²) ≥ h(60) = 1/60 and its panels
//! meet the bound (smaller panels only lower it, since M grows with H), so the relative error
//! stays ≤ 4·10⁻¹²; the two tails subtend the same angle, so one arctangent serves both.
//!
//! **In vector lanes.** [`super::Aperture::build`] integrates all its boundary runs through
//! [`BeamPairs`]: windows that fit one panel are evaluated eight edges at a time, one edge per
//! lane; longer ones with a whole panel's nodes in the lanes. h's series and its exp form
//! (a branch-free e^{−x}, 2 ulp of libm) run the same IEEE operations in every lane width as in
//! the scalar `h_pair`, and each window's sums keep the node order, so every path gives
//! bitwise the edge-by-edge result (the tests compare them).

use glam::DVec2;

/// d² + w² above which h(x) = (1 − e^{−x})/x is taken as 1/x (relative error ≤ e^{−30} = 9.4·10⁻¹⁴,
/// below the windows' 4·10⁻¹² bound): the closed form takes over there.
pub const TAIL_X: f64 = 30.0;

/// A Gauss–Legendre rule on [−1, 1] and the largest panel half-width (in units of s) for which
/// its error bound (module docs) is ≤ 10⁻¹³ per unit half-width.
struct Rule {
    half_width: f64,
    nodes: &'static [(f64, f64)],
    /// The abscissae alone, padded with zeros to [`MAX_NODES`] (for [`panel_lanes`]).
    abscissae: &'static [f64; MAX_NODES],
}

/// Most nodes of one panel (the 32-point rule's).
const MAX_NODES: usize = 32;

/// The abscissae of `nodes`, zero-padded.
const fn abscissae(nodes: &[(f64, f64)]) -> [f64; MAX_NODES] {
    let mut t = [0.0; MAX_NODES];
    let mut i = 0;
    while i < nodes.len() {
        t[i] = nodes[i].0;
        i += 1;
    }
    t
}

/// Gauss–Legendre nodes and weights (computed with 40-digit arithmetic, rounded to f64).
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

const GL24: [(f64, f64); 24] = [
    (-0.9951872199970213, 0.0123412297999872),
    (-0.9747285559713095, 0.028531388628933663),
    (-0.9382745520027328, 0.04427743881741981),
    (-0.8864155270044011, 0.05929858491543678),
    (-0.820001985973903, 0.0733464814110803),
    (-0.7401241915785544, 0.08619016153195327),
    (-0.6480936519369755, 0.09761865210411388),
    (-0.5454214713888396, 0.10744427011596563),
    (-0.4337935076260451, 0.1155056680537256),
    (-0.3150426796961634, 0.12167047292780339),
    (-0.1911188674736163, 0.1258374563468283),
    (-0.06405689286260563, 0.12793819534675216),
    (0.06405689286260563, 0.12793819534675216),
    (0.1911188674736163, 0.1258374563468283),
    (0.3150426796961634, 0.12167047292780339),
    (0.4337935076260451, 0.1155056680537256),
    (0.5454214713888396, 0.10744427011596563),
    (0.6480936519369755, 0.09761865210411388),
    (0.7401241915785544, 0.08619016153195327),
    (0.820001985973903, 0.0733464814110803),
    (0.8864155270044011, 0.05929858491543678),
    (0.9382745520027328, 0.04427743881741981),
    (0.9747285559713095, 0.028531388628933663),
    (0.9951872199970213, 0.0123412297999872),
];
const GL32: [(f64, f64); 32] = [
    (-0.9972638618494816, 0.007018610009470096),
    (-0.9856115115452684, 0.01627439473090567),
    (-0.9647622555875064, 0.02539206530926206),
    (-0.9349060759377397, 0.03427386291302143),
    (-0.8963211557660521, 0.04283589802222668),
    (-0.84936761373257, 0.050998059262376175),
    (-0.7944837959679424, 0.058684093478535544),
    (-0.7321821187402897, 0.06582222277636185),
    (-0.6630442669302152, 0.0723457941088485),
    (-0.5877157572407623, 0.07819389578707031),
    (-0.5068999089322294, 0.08331192422694675),
    (-0.42135127613063533, 0.08765209300440381),
    (-0.33186860228212767, 0.09117387869576389),
    (-0.23928736225213706, 0.09384439908080457),
    (-0.1444719615827965, 0.09563872007927486),
    (-0.04830766568773832, 0.0965400885147278),
    (0.04830766568773832, 0.0965400885147278),
    (0.1444719615827965, 0.09563872007927486),
    (0.23928736225213706, 0.09384439908080457),
    (0.33186860228212767, 0.09117387869576389),
    (0.42135127613063533, 0.08765209300440381),
    (0.5068999089322294, 0.08331192422694675),
    (0.5877157572407623, 0.07819389578707031),
    (0.6630442669302152, 0.0723457941088485),
    (0.7321821187402897, 0.06582222277636185),
    (0.7944837959679424, 0.058684093478535544),
    (0.84936761373257, 0.050998059262376175),
    (0.8963211557660521, 0.04283589802222668),
    (0.9349060759377397, 0.03427386291302143),
    (0.9647622555875064, 0.02539206530926206),
    (0.9856115115452684, 0.01627439473090567),
    (0.9972638618494816, 0.007018610009470096),
];

/// Rules by increasing cost; half-widths from the bound of the module docs (ρ optimised per
/// rule, rounded down; `rule_half_widths_meet_bound` re-checks them).
const RULES: [Rule; 8] = [
    Rule {
        half_width: 0.0112,
        nodes: &GL3,
        abscissae: &abscissae(&GL3),
    },
    Rule {
        half_width: 0.0479,
        nodes: &GL4,
        abscissae: &abscissae(&GL4),
    },
    Rule {
        half_width: 0.217,
        nodes: &GL6,
        abscissae: &abscissae(&GL6),
    },
    Rule {
        half_width: 0.485,
        nodes: &GL8,
        abscissae: &abscissae(&GL8),
    },
    Rule {
        half_width: 1.167,
        nodes: &GL12,
        abscissae: &abscissae(&GL12),
    },
    Rule {
        half_width: 1.92,
        nodes: &GL16,
        abscissae: &abscissae(&GL16),
    },
    Rule {
        half_width: 3.46,
        nodes: &GL24,
        abscissae: &abscissae(&GL24),
    },
    Rule {
        half_width: 4.99,
        nodes: &GL32,
        abscissae: &abscissae(&GL32),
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

/// Coefficients of h(x) = Σ_k (−x)^k/(k+1)! (k < 16: the first omitted term is
/// 2⁻¹⁶/17! = 4·10⁻²⁰ at x = 1/2, far below an ulp of h ≥ 0.78).
const H_SERIES: [f64; 16] = {
    let mut c = [1.0; 16];
    let mut k = 1;
    while k < 16 {
        c[k] = -c[k - 1] / (k + 1) as f64;
        k += 1;
    }
    c
};

/// Below this x, h comes from its series (alternating, no cancellation); above, from exp.
const H_SERIES_MAX: f64 = 0.5;

/// ln 2 in two parts, by their bits (fdlibm e_exp.c: ln2HI[0] = 0x3fe62e42 fee00000,
/// ln2LO[0] = 0x3dea39ef 35793c76; k·LN2_HI is exact for |k| < 2²⁰).
const LN2_HI: f64 = f64::from_bits(0x3fe6_2e42_fee0_0000);
const LN2_LO: f64 = f64::from_bits(0x3dea_39ef_3579_3c76);
/// 1.5·2⁵²: adding it rounds an f64 below 2⁵¹ to an integer and leaves that integer in the low
/// mantissa bits.
const EXP_ROUND: f64 = 6_755_399_441_055_744.0;
/// Above this x, e^{−x} is taken as e^{−700} ≈ 10⁻³⁰⁴ (only ever beside 1 in h).
const EXP_NEG_MAX: f64 = 700.0;
/// 1/n! for n = 0 … 13: e^t on |t| ≤ ln 2/2 to a truncation of 0.35¹⁴/14! = 4·10⁻¹⁸.
const EXP_TAYLOR: [f64; 14] = {
    let mut c = [1.0; 14];
    let mut n = 1;
    while n < 14 {
        c[n] = c[n - 1] / n as f64;
        n += 1;
    }
    c
};

/// e^{−x} for x ≥ 0 without a branch or a libm call, so the same operations run in every vector
/// lane (`window_lanes`, `panel_lanes`) and in the scalar `h_pair`: x = k·ln 2 + r
/// (Cody–Waite, |r| ≤ ln 2/2), e^{−r} by its Taylor series (Estrin), 2^{−k} from the bits.
/// Within 5·10⁻¹⁶ relative (2 ulp) of libm on [0, 700] (`exp_neg_matches_libm`).
#[inline(always)]
fn exp_neg(x: f64) -> f64 {
    let x = x.min(EXP_NEG_MAX);
    let kr = x * std::f64::consts::LOG2_E + EXP_ROUND;
    let k = kr - EXP_ROUND;
    let t = k * LN2_HI - x + k * LN2_LO; // −r
    let c = &EXP_TAYLOR;
    let (t2, t4) = (t * t, (t * t) * (t * t));
    let p = |i: usize| c[i] + c[i + 1] * t;
    let q = |i: usize| p(i) + p(i + 2) * t2;
    let lo = q(0) + q(4) * t4; // degrees 0–7
    let hi = q(8) + (c[12] + c[13] * t) * t4; // degrees 8–13, over t⁸
    let e = lo + hi * (t4 * t4);
    // 0 ≤ k ≤ 1010: 2^{−k} is a normal number.
    e * f64::from_bits((1023 - (kr.to_bits() & 0xFFFF_FFFF)) << 52)
}

/// (h(2x), h(x)) for 0 ≤ x < [`H_SERIES_MAX`] from the series of h by Estrin's scheme (depth 4
/// instead of Horner's 15 dependent steps, which were ~40 % of `window_pair` on the Fig. 8 hit)
/// and h(2x) = h(x)·(1 − x·h(x)/2).
#[inline(always)]
fn h_pair_series(x: f64) -> (f64, f64) {
    let c = &H_SERIES;
    let (x2, x4) = (x * x, (x * x) * (x * x));
    let p = |i: usize| c[i] + c[i + 1] * x;
    let q = |i: usize| p(i) + p(i + 2) * x2;
    let o = |i: usize| q(i) + q(i + 4) * x4;
    let h = o(0) + o(8) * (x4 * x4);
    (h * (1.0 - 0.5 * x * h), h)
}

/// (h(2x), h(x)) for x ≥ [`H_SERIES_MAX`] from one exp (e^{−2x} = (e^{−x})²) and one division.
#[inline(always)]
fn h_pair_exp(x: f64) -> (f64, f64) {
    let (e, r) = (exp_neg(x), 1.0 / x);
    ((1.0 - e * e) * (0.5 * r), (1.0 - e) * r)
}

/// (h(2x), h(x)) for x ≥ 0, from one exp (e^{−2x} = (e^{−x})²) or, below [`H_SERIES_MAX`], the
/// series and h(2x) = h(x)·(1 − x·h(x)/2) (from e^{−2x} − 1 = m(m + 2), m = e^{−x} − 1 = −x·h(x)).
/// The series by Estrin's scheme: depth 4 instead of Horner's 15 dependent steps (Horner was
/// ~40 % of `window_pair` on the Fig. 8 hit).
/// (The lanes run the same operations; this scalar form is their reference in the tests.)
#[cfg(test)]
fn h_pair(x: f64) -> (f64, f64) {
    if x < H_SERIES_MAX {
        h_pair_series(x)
    } else {
        h_pair_exp(x)
    }
}

/// (atan(q/a) − atan(p/a)) for a > 0 and p ≤ q, the angle [p, q] subtends at distance a; scale
/// invariant. Without cancellation when p, q are on one side of 0.
#[inline]
fn angle(a: f64, p: f64, q: f64) -> f64 {
    if p * q >= 0.0 {
        (a * (q - p) / (a * a + p * q)).atan()
    } else {
        (q / a).atan() - (p / a).atan()
    }
}

/// One panel's nodes t (zero-padded) at w = c + hp·t, n of them rounded up to whole groups of 8:
/// x = (d² + w²)/2σ² into `x` and the series branch of `h_pair` into `h2x`, `hx` — the same
/// IEEE operations per lane as the scalar code (Rust never contracts into FMAs), in fixed-size
/// groups the compiler vectorises. Lanes with x ≥ [`H_SERIES_MAX`] get finite values that the
/// caller replaces.
#[inline(always)]
fn panel_lanes(
    t: &[f64; MAX_NODES],
    n: usize,
    (c, hp, d2, inv_2s2): (f64, f64, f64, f64),
    x: &mut [f64; MAX_NODES],
    h2x: &mut [f64; MAX_NODES],
    hx: &mut [f64; MAX_NODES],
) {
    let groups = t
        .chunks_exact(8)
        .zip(x.chunks_exact_mut(8))
        .zip(h2x.chunks_exact_mut(8).zip(hx.chunks_exact_mut(8)))
        .take(n.div_ceil(8));
    for ((t, x), (h2x, hx)) in groups {
        // Fixed-size groups: no bounds checks, one vector operation per step.
        let (t, x, h2x, hx): (&[f64; 8], &mut [f64; 8], &mut [f64; 8], &mut [f64; 8]) = (
            t.try_into().unwrap(),
            x.try_into().unwrap(),
            h2x.try_into().unwrap(),
            hx.try_into().unwrap(),
        );
        for l in 0..8 {
            let w = c + hp * t[l];
            let x0 = (d2 + w * w) * inv_2s2;
            x[l] = x0;
            (h2x[l], hx[l]) = h_pair_series(x0);
        }
        exp_branch_lanes(x, h2x, hx);
    }
}

/// `h_pair`'s branch per lane: where x ≥ [`H_SERIES_MAX`] (or NaN), the exp form replaces the
/// series; computed for the whole group, in the lanes, only if some lane needs it.
#[inline(always)]
fn exp_branch_lanes(x: &[f64; 8], h2x: &mut [f64; 8], hx: &mut [f64; 8]) {
    let series = |v: f64| v < H_SERIES_MAX;
    if x.iter().all(|&v| series(v)) {
        return;
    }
    for l in 0..8 {
        let (a, b) = h_pair_exp(x[l]);
        if !series(x[l]) {
            (h2x[l], hx[l]) = (a, b);
        }
    }
}

/// Defines `fn $name(args…) -> $ret` that runs `$kernel(args…)` compiled for AVX-512F or AVX2
/// where the CPU has them, else as it is: the kernels run the same IEEE operations per lane in
/// any width, so the result is bitwise the same on every x86-64 CPU (and the portable build
/// elsewhere).
macro_rules! in_widest_lanes {
    ($(#[$m:meta])* fn $name:ident($($arg:ident: $ty:ty),*) -> $ret:ty = $kernel:ident;) => {
        $(#[$m])*
        fn $name($($arg: $ty),*) -> $ret {
            #[cfg(target_arch = "x86_64")]
            {
                #[target_feature(enable = "avx512f")]
                unsafe fn wide($($arg: $ty),*) -> $ret {
                    $kernel($($arg),*)
                }
                #[target_feature(enable = "avx2")]
                unsafe fn mid($($arg: $ty),*) -> $ret {
                    $kernel($($arg),*)
                }
                if std::arch::is_x86_feature_detected!("avx512f") {
                    // SAFETY: the CPU has AVX-512F (checked just above).
                    return unsafe { wide($($arg),*) };
                }
                if std::arch::is_x86_feature_detected!("avx2") {
                    // SAFETY: the CPU has AVX2 (checked just above).
                    return unsafe { mid($($arg),*) };
                }
            }
            $kernel($($arg),*)
        }
    };
}

in_widest_lanes! {
    /// [`panel_lanes`] in the widest lanes the CPU has.
    fn panel(t: &[f64; MAX_NODES], n: usize, a: (f64, f64, f64, f64), x: &mut [f64; MAX_NODES], h2x: &mut [f64; MAX_NODES], hx: &mut [f64; MAX_NODES]) -> () = panel_lanes;
}

/// The rule of a window [c0, c1] (scene units) and its number of panels: one panel of the
/// cheapest rule whose half-width covers it (in units of σ), or panels of the last rule.
#[inline]
fn panels_for(c0: f64, c1: f64, sigma: f64) -> (&'static Rule, usize) {
    let hs = 0.5 * (c1 - c0) / sigma;
    let last = &RULES[RULES.len() - 1];
    match RULES.iter().find(|r| r.half_width >= hs) {
        Some(r) => (r, 1),
        None => (last, (hs / last.half_width).ceil() as usize),
    }
}

/// (∫ h(r²/σ²), ∫ h(r²/2σ²)) dw over [c0, c1] (scene units), r² = d2 + w², by Gauss–Legendre
/// panels sized for σ (module docs). Per panel, x and h of every node at once in vector lanes
/// ([`panel`]: the series, and the exp form where a node needs it), then the weighted sums in
/// node order: bitwise the node-by-node `h_pair` sum.
fn window_pair(d2: f64, c0: f64, c1: f64, sigma: f64) -> (f64, f64) {
    let (rule, panels) = panels_for(c0, c1, sigma);
    let hp = 0.5 * (c1 - c0) / panels as f64;
    let inv_2s2 = 0.5 / (sigma * sigma);
    let n = rule.nodes.len();
    let (mut x, mut h2x, mut hx) = ([0.0; MAX_NODES], [0.0; MAX_NODES], [0.0; MAX_NODES]);
    let (mut acc1, mut acc2) = (0.0, 0.0);
    for p in 0..panels {
        let c = c0 + (2 * p + 1) as f64 * hp;
        panel(
            rule.abscissae,
            n,
            (c, hp, d2, inv_2s2),
            &mut x,
            &mut h2x,
            &mut hx,
        );
        let (mut sum1, mut sum2) = (0.0, 0.0);
        for (k, &(_, wgt)) in rule.nodes.iter().enumerate() {
            sum1 += wgt * h2x[k];
            sum2 += wgt * hx[k];
        }
        acc1 += hp * sum1;
        acc2 += hp * sum2;
    }
    (acc1, acc2)
}

/// (I_σ(A, B), I_√2σ(A, B)): the origin-triangle integrals of |φ|² = e^{−|q|²/σ²} (Eq. 31) and
/// φ = e^{−|q|²/2σ²} (Eq. 34) at once, sharing nodes (module docs); each equal to
/// [`origin_triangle_gaussian`] within the documented accuracy. Antisymmetric bitwise.
pub fn origin_triangle_beam_pair(a: DVec2, b: DVec2, sigma: f64) -> (f64, f64) {
    let (mut parts, window) = pair_parts(a, b, sigma);
    if let Some((d2, c0, c1)) = window {
        parts.win = window_pair(d2, c0, c1, sigma);
    }
    parts.value()
}

/// The parts of [`origin_triangle_beam_pair`] but the window integral: the orientation, d,
/// s²·sign(d)·(tail angle), and the window (d², c₀, c₁) if there is one.
#[derive(Debug, Clone, Copy, Default)]
struct PairParts {
    /// A and B were swapped to put A first (lexicographically): the value is negated.
    swapped: bool,
    d: f64,
    s2: f64,
    st: f64,
    win: (f64, f64),
}

impl PairParts {
    #[inline]
    fn value(&self) -> (f64, f64) {
        // I_s = (s²/2)·sign(d)·(tail angle) + (d/2)·∫_window h(r²/s²) dw (scene units).
        let (s2, st, d, win) = (self.s2, self.st, self.d, self.win);
        let v = (
            0.5 * (s2 * st + d * win.0),
            0.5 * (2.0 * s2 * st + d * win.1),
        );
        if self.swapped {
            (-v.0, -v.1)
        } else {
            v
        }
    }
}

#[inline(always)]
fn pair_parts(a: DVec2, b: DVec2, sigma: f64) -> (PairParts, Option<(f64, f64, f64)>) {
    let (a, b, swapped) = if (b.x, b.y) < (a.x, a.y) {
        (b, a, true)
    } else {
        (a, b, false)
    };
    let s2 = sigma * sigma;
    let zero = PairParts {
        swapped,
        s2,
        ..PairParts::default()
    };
    let e = b - a;
    let len = e.length();
    if len == 0.0 {
        return (zero, None);
    }
    let u = e / len;
    let d = a.perp_dot(u); // signed distance of the line AB from O (scene units)
    if d == 0.0 {
        return (zero, None); // O on the line: the triangle OAB is degenerate
    }
    let w0 = a.dot(u);
    let w1 = w0 + len;
    let (d2, ad) = (d * d, d.abs());
    // The window of s = √2σ: r²/(2σ²) < TAIL_X.
    let r2_tail = 2.0 * TAIL_X * s2;
    let (mut tail, mut window, mut win) = (0.0, None, (0.0, 0.0));
    if d2 >= r2_tail {
        tail = angle(ad, w0, w1);
    } else {
        let half = (r2_tail - d2).sqrt();
        if w0 < -half {
            tail += angle(ad, w0, w1.min(-half));
        }
        let (c0, c1) = (w0.max(-half), w1.min(half));
        if c1 > c0 {
            // Longer than one panel (rare) and the whole window: the closed form — not for
            // lines through O to within 10⁻¹⁰⁰σ, where its 1/|d| would overflow while the
            // window's share d·∫h is 0 to rounding anyway (the panels give exactly that).
            if c1 - c0 > 2.0 * FULL_WINDOW_MIN_SIGMAS * sigma
                && c0 == -half
                && c1 == half
                && ad > CLOSED_FORM_MIN_DISTANCE * sigma
            {
                win = full_window_pair(ad, half, sigma);
            } else {
                window = Some((d2, c0, c1));
            }
        }
        if w1 > half {
            tail += angle(ad, w0.max(half), w1);
        }
    }
    let parts = PairParts {
        swapped,
        d,
        s2,
        st: d.signum() * tail,
        win,
    };
    (parts, window)
}

/// Lines closer to O than this (in σ) keep the panels: [`full_window_pair`] divides by |d|.
const CLOSED_FORM_MIN_DISTANCE: f64 = 1e-100;

/// Shortest half-window (in σ) integrated by [`full_window_pair`]'s closed form rather than by
/// quadrature: the longest that one panel covers (the 32-point rule's). Shorter windows cost
/// less in the vector lanes of [`BeamPairs`] (one edge per lane) than two erfs and an
/// arctangent, and the closed form's difference π·erf − 2·atan loses digits as the window
/// shrinks (module docs: accurate from 2σ).
const FULL_WINDOW_MIN_SIGMAS: f64 = RULES[RULES.len() - 1].half_width;

/// The window integrals (∫ h(r²/σ²) dw, ∫ h(r²/2σ²) dw) over the whole window
/// [−`half`, `half`] (scene units, r² = d² + w², `ad` = |d| > 0) in closed form: the line's
/// integral over all w, s·π·erf(|d|/s)/(|d|/s), less its two tails beyond ±half in the 1/x form
/// the tails of every edge use, s²·atan(|d|/half)/|d| each (module docs). Not inlined: it is
/// rare beside `pair_parts`'s other paths, and inline it cost them ~20 instructions per call.
#[inline(never)]
fn full_window_pair(ad: f64, half: f64, sigma: f64) -> (f64, f64) {
    let tails = 2.0 * (ad / half).atan();
    let s2 = sigma * sigma;
    let inv_ad = 1.0 / ad;
    (
        s2 * inv_ad * (std::f64::consts::PI * libm::erf(ad / sigma) - tails),
        2.0 * s2
            * inv_ad
            * (std::f64::consts::PI * libm::erf(ad * (std::f64::consts::FRAC_1_SQRT_2 / sigma))
                - tails),
    )
}

/// A one-panel window waiting for [`BeamPairs::resolve`]: its pair's index, d², the panel's
/// centre c and half-width hp.
#[derive(Debug, Clone, Copy)]
struct Deferred {
    pair: u32,
    d2: f64,
    c: f64,
    hp: f64,
}

/// [`origin_triangle_beam_pair`] of many edges, bitwise: the windows that fit one panel (short
/// edges: most of a tessellated or polygonal boundary) are integrated eight edges at a time,
/// one edge per vector lane and the nodes in the scalar order, instead of one edge's nodes
/// across the lanes; longer windows as before. Buffers are kept between uses.
#[derive(Debug, Clone, Default)]
pub struct BeamPairs {
    sigma: f64,
    parts: Vec<PairParts>,
    deferred: [Vec<Deferred>; RULES.len()],
}

impl BeamPairs {
    /// Empties the batch for beam width `sigma`.
    pub fn clear(&mut self, sigma: f64) {
        self.sigma = sigma;
        self.parts.clear();
        for d in &mut self.deferred {
            d.clear();
        }
    }

    /// Queues the pair of A → B; its value is `get(i)` after [`BeamPairs::resolve`], for the
    /// i-th push since `clear`.
    #[inline(always)]
    pub fn push(&mut self, a: DVec2, b: DVec2) {
        let (mut parts, window) = pair_parts(a, b, self.sigma);
        if let Some((d2, c0, c1)) = window {
            // The rule choice and panel of `window_pair`, the same operations.
            let hs = 0.5 * (c1 - c0) / self.sigma;
            match RULES.iter().position(|r| r.half_width >= hs) {
                Some(r) => self.deferred[r].push(Deferred {
                    pair: self.parts.len() as u32,
                    d2,
                    c: c0 + 0.5 * (c1 - c0),
                    hp: 0.5 * (c1 - c0),
                }),
                None => parts.win = window_pair(d2, c0, c1, self.sigma),
            }
        }
        self.parts.push(parts);
    }

    /// Integrates the queued windows.
    #[inline(always)]
    pub fn resolve(&mut self) {
        let inv_2s2 = 0.5 / (self.sigma * self.sigma);
        for (rule, queue) in RULES.iter().zip(&self.deferred) {
            for group in queue.chunks(8) {
                let lane = |f: &dyn Fn(&Deferred) -> f64| -> [f64; 8] {
                    std::array::from_fn(|l| group.get(l).map_or(0.0, f))
                };
                let (d2, c, hp) = (lane(&|w| w.d2), lane(&|w| w.c), lane(&|w| w.hp));
                let (s1, s2) = windows(rule, inv_2s2, &d2, &c, &hp);
                for (l, w) in group.iter().enumerate() {
                    // `window_pair`'s accumulators start at 0 (one panel).
                    self.parts[w.pair as usize].win = (0.0 + hp[l] * s1[l], 0.0 + hp[l] * s2[l]);
                }
            }
        }
    }

    /// The i-th pair (after [`BeamPairs::resolve`]).
    #[inline]
    pub fn get(&self, i: usize) -> (f64, f64) {
        self.parts[i].value()
    }
}

/// Eight one-panel windows of `rule` (d², centre, half-width per lane): per lane the sums
/// Σ w_k·h(2x_k) and Σ w_k·h(x_k) of `window_pair`, node by node in its order and with its
/// operations, the series in the lanes and the exp branch per lane where a node needs it.
#[inline(always)]
fn window_lanes(
    rule: &Rule,
    inv_2s2: f64,
    d2: &[f64; 8],
    c: &[f64; 8],
    hp: &[f64; 8],
) -> ([f64; 8], [f64; 8]) {
    let (mut s1, mut s2) = ([0.0f64; 8], [0.0f64; 8]);
    for &(t, wgt) in rule.nodes {
        let (mut x, mut h2x, mut hx) = ([0.0f64; 8], [0.0f64; 8], [0.0f64; 8]);
        for l in 0..8 {
            let w = c[l] + hp[l] * t;
            let x0 = (d2[l] + w * w) * inv_2s2;
            x[l] = x0;
            (h2x[l], hx[l]) = h_pair_series(x0);
        }
        exp_branch_lanes(&x, &mut h2x, &mut hx);
        for l in 0..8 {
            s1[l] += wgt * h2x[l];
            s2[l] += wgt * hx[l];
        }
    }
    (s1, s2)
}

in_widest_lanes! {
    /// [`window_lanes`] in the widest lanes the CPU has.
    fn windows(rule: &Rule, inv_2s2: f64, d2: &[f64; 8], c: &[f64; 8], hp: &[f64; 8]) -> ([f64; 8], [f64; 8]) = window_lanes;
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

    /// The half-widths in RULES satisfy the Bernstein-ellipse bound H·(64/15)·M ρ^{−2(n−1)}/(ρ²−1)
    /// ≤ 10⁻¹³·H for some ρ, with M = exp(H²(ρ − 1/ρ)²/4), and every rule integrates
    /// polynomials of degree 2n − 1 exactly.
    #[test]
    fn rule_half_widths_meet_bound() {
        for r in &RULES {
            let n = r.nodes.len() as i32;
            let mut best = f64::INFINITY;
            let mut rho: f64 = 1.001;
            while rho < 2000.0 {
                let b = 0.5 * r.half_width * (rho - 1.0 / rho);
                let bound =
                    64.0 / 15.0 * (b * b).exp() * rho.powi(-2 * (n - 1)) / (rho * rho - 1.0);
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

    /// Every rule on one panel of its half-width errs by ≤ 10⁻¹³·H on ∫ h(d² + w²) dw, for lines
    /// through and away from O and panels across and beside its foot (reference: the 32-point
    /// rule on 64 sub-panels). With the former half-widths the 3-point rule erred by 2·10⁻¹¹·H.
    #[test]
    fn rules_meet_bound_on_h() {
        let gl = |rule: &[(f64, f64)], d2: f64, c: f64, hw: f64| -> f64 {
            rule.iter()
                .map(|&(x, w)| w * hw * h(d2 + (c + hw * x).powi(2)))
                .sum()
        };
        for r in &RULES {
            let hw = r.half_width;
            for d2 in [0.0, 1e-4, 0.01, 0.3, 1.0, 4.0, 12.0, 29.0, 39.0] {
                for c in [0.0, 0.5 * hw, hw, 0.5, 1.0, 2.0, 4.0] {
                    let got = gl(r.nodes, d2, c, hw);
                    let sub = hw / 64.0;
                    let want: f64 = (0..64)
                        .map(|k| gl(&GL32, d2, c - hw + (2 * k + 1) as f64 * sub, sub))
                        .sum();
                    assert!(
                        (got - want).abs() <= 1e-13 * hw,
                        "n = {}, d² = {d2}, c = {c}: {:e}",
                        r.nodes.len(),
                        (got - want).abs() / hw
                    );
                }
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

    /// The batch gives bitwise the pair integrals one edge at a time, in any order of pushes
    /// and batch sizes: short and long windows, edges near and far (nodes on both sides of the
    /// series' range in one lane group), swapped ends, zero length, O on the line.
    #[test]
    fn batched_pairs_equal_single_pairs() {
        let sigma = 25.0;
        let mut stream = crate::rng::SampleStream::new(11, 0, 0);
        let mut uniform = || stream.next_f64();
        let mut batch = BeamPairs::default();
        for round in 0..40 {
            let n = 1 + round * 3 % 29;
            let mut edges = Vec::new();
            for i in 0..n {
                let a = DVec2::new(uniform() - 0.5, uniform() - 0.5) * sigma * 12.0;
                let len = sigma * [0.01, 0.1, 0.5, 2.0, 30.0][i % 5] * uniform();
                let dir = DVec2::from_angle(uniform() * 7.0);
                let b = match i % 11 {
                    3 => a,                     // zero length
                    7 => a * (1.0 + uniform()), // O on the line
                    _ => a + dir * len,
                };
                edges.push((a, b));
            }
            batch.clear(sigma);
            for &(a, b) in &edges {
                batch.push(a, b);
            }
            batch.resolve();
            for (i, &(a, b)) in edges.iter().enumerate() {
                let (got, want) = (batch.get(i), origin_triangle_beam_pair(a, b, sigma));
                assert_eq!(
                    (got.0.to_bits(), got.1.to_bits()),
                    (want.0.to_bits(), want.1.to_bits()),
                    "round {round} edge {i}: {a} → {b}"
                );
            }
        }
    }

    /// The lane panels give bitwise the node-by-node sum of `h_pair` over every rule (1 to 4
    /// groups of 8, padded), in and beyond the series' range and across it within one panel,
    /// in whatever vector width this CPU runs them.
    #[test]
    fn window_lanes_equal_node_by_node_sum() {
        let node_by_node = |d2: f64, c0: f64, c1: f64, sigma: f64| {
            let (rule, panels) = panels_for(c0, c1, sigma);
            let hp = 0.5 * (c1 - c0) / panels as f64;
            let inv_2s2 = 0.5 / (sigma * sigma);
            let (mut acc1, mut acc2) = (0.0, 0.0);
            for p in 0..panels {
                let c = c0 + (2 * p + 1) as f64 * hp;
                let (mut sum1, mut sum2) = (0.0, 0.0);
                for &(x, wgt) in rule.nodes {
                    let w = c + hp * x;
                    let (h1, h2) = h_pair((d2 + w * w) * inv_2s2);
                    sum1 += wgt * h1;
                    sum2 += wgt * h2;
                }
                acc1 += hp * sum1;
                acc2 += hp * sum2;
            }
            (acc1, acc2)
        };
        let sigma = 25.0;
        let mut rules_seen = [false; RULES.len()];
        for i in 0..400 {
            let d = sigma * 0.02 * i as f64;
            let c0 = -sigma * (0.001 + 0.05 * (i % 37) as f64);
            let c1 = c0 + sigma * 0.0005 * (1.0 + (i * i % 97) as f64).powi(2) * (1 + i % 3) as f64;
            let hs = 0.5 * (c1 - c0) / sigma;
            let k = RULES.iter().position(|r| r.half_width >= hs);
            rules_seen[k.unwrap_or(RULES.len() - 1)] = true; // beyond: panels of the last
            let (a, b) = (
                window_pair(d * d, c0, c1, sigma),
                node_by_node(d * d, c0, c1, sigma),
            );
            assert_eq!(
                (a.0.to_bits(), a.1.to_bits()),
                (b.0.to_bits(), b.1.to_bits()),
                "{i}"
            );
        }
        assert!(rules_seen.iter().all(|&s| s), "{rules_seen:?}");
    }

    /// The lanes' exp agrees with libm's to 5·10⁻¹⁶ relative (2 ulp) over [0, 700] (every reduction
    /// interval, both ends of each), and saturates beyond.
    #[test]
    fn exp_neg_matches_libm() {
        let mut worst = 0.0f64;
        for i in 0..=200_000 {
            let x = 700.0 * i as f64 / 200_000.0;
            for x in [x, (x + 1e-9).min(EXP_NEG_MAX), (x - 1e-9).max(0.0)] {
                let (got, want) = (exp_neg(x), (-x).exp());
                worst = worst.max((got / want - 1.0).abs());
            }
        }
        for k in 0..1010 {
            let x = (k as f64 + 0.5) * std::f64::consts::LN_2; // reduction boundaries
            for x in [x * (1.0 - 1e-15), x * (1.0 + 1e-15)] {
                worst = worst.max((exp_neg(x) / (-x).exp() - 1.0).abs());
            }
        }
        assert!(worst < 5e-16, "max relative error {worst:e}");
        assert_eq!(exp_neg(0.0), 1.0);
        assert_eq!(exp_neg(1e6), exp_neg(EXP_NEG_MAX));
    }

    /// The series of h agrees with expm1 below H_SERIES_MAX, and h(2x) from h(x) with h(2x).
    #[test]
    fn h_series_matches_expm1() {
        for i in 0..=1000 {
            let x = H_SERIES_MAX * i as f64 / 1000.0;
            let (h2x, hx) = h_pair(x);
            assert!((hx / h(x) - 1.0).abs() < 4e-16, "{x}: {hx} vs {}", h(x));
            assert!((h2x / h(2.0 * x) - 1.0).abs() < 6e-16, "{x}: {h2x}");
        }
        for x in [0.5, 0.7, 3.0, 39.0, 41.0] {
            let (h2x, hx) = h_pair(x);
            assert!((hx / h(x) - 1.0).abs() < 1e-15 && (h2x / h(2.0 * x) - 1.0).abs() < 1e-15);
        }
    }

    /// The shared-node pair equals the single integrals within their bound (4·10⁻¹² relative,
    /// plus rounding) on edges near, across and far from O, at both scales; antisymmetric.
    #[test]
    fn beam_pair_matches_single_integrals() {
        let sigma = 25.0;
        let mut state = 7u64;
        let mut uniform = || {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut cases = vec![
            (DVec2::new(3.0, -40.0), DVec2::new(5.0, 60.0)),
            (DVec2::new(-1e-3, -400.0), DVec2::new(1e-3, 400.0)),
            (DVec2::new(100.0, 10.0), DVec2::new(-80.0, 190.0)),
            (DVec2::new(200.0, -200.0), DVec2::new(200.0, 200.0)),
            (DVec2::new(12.0, 3.0), DVec2::new(12.5, 4.4)),
            (DVec2::new(0.1, 0.0), DVec2::new(0.1, 1e-4)),
            (DVec2::new(-150.0, -149.0), DVec2::new(160.0, 158.0)),
            (DVec2::new(180.0, -1e4), DVec2::new(190.0, 1e4)), // between the two windows
        ];
        for _ in 0..500 {
            let scale = [2.0, 30.0, 300.0][(uniform() * 3.0) as usize];
            let mut p = || DVec2::new(uniform() - 0.5, uniform() - 0.5) * 2.0 * scale;
            cases.push((p(), p()));
        }
        for (a, b) in cases {
            let (p, q) = origin_triangle_beam_pair(a, b, sigma);
            let (ep, eq) = (
                origin_triangle_gaussian(a, b, sigma),
                origin_triangle_gaussian(a, b, std::f64::consts::SQRT_2 * sigma),
            );
            assert!(
                (p - ep).abs() <= 4e-12 * ep.abs() + 1e-14 * sigma * sigma,
                "{a} {b}: {p} vs {ep}"
            );
            assert!(
                (q - eq).abs() <= 4e-12 * eq.abs() + 1e-14 * sigma * sigma,
                "{a} {b}: {q} vs {eq}"
            );
            assert_eq!(origin_triangle_beam_pair(b, a, sigma), (-p, -q));
        }
    }

    /// The closed form of windows spanned by an edge against compensated Simpson quadrature of
    /// h over the same window (4·10⁵ intervals: truncation ~10⁻¹⁸, Kahan-summed), from lines
    /// through O to the shortest window it takes (one panel's, 4.99σ) and on to half = 2σ, and
    /// beyond, where the Gauss–Legendre panels take over: the closed form within 10⁻¹³ of the window part (its bound is
    /// 1.5·10⁻¹²; 2·10⁻¹⁴ is what it does, at the shortest window), and whole edges within the
    /// documented 4·10⁻¹² of the quadrature path.
    #[test]
    fn full_windows_match_quadrature() {
        let sigma = 25.0;
        let simpson = |d2: f64, half: f64, s: f64| {
            let n = 400_000;
            let (mut acc, mut comp) = (0.0f64, 0.0f64);
            for i in 0..=n {
                let w = -half + 2.0 * half * i as f64 / n as f64;
                let c = if i == 0 || i == n {
                    1.0
                } else if i % 2 == 1 {
                    4.0
                } else {
                    2.0
                };
                let y = c * h((d2 + w * w) / (s * s)) - comp;
                let t = acc + y;
                comp = (t - acc) - y;
                acc = t;
            }
            acc * 2.0 * half / (3.0 * n as f64)
        };
        let r2_tail = 2.0 * TAIL_X * sigma * sigma;
        let d_max = (r2_tail - (FULL_WINDOW_MIN_SIGMAS * sigma).powi(2)).sqrt() / sigma;
        let mut closed_cases = 0;
        for d_sigmas in [
            1e-9, 1e-3, 0.1, 0.5, 1.0, 2.0, 3.0, 4.5, d_max, 6.0, 7.0, 7.48, 7.7,
        ] {
            let d = d_sigmas * sigma;
            let half = (r2_tail - d * d).sqrt();
            let want = (
                simpson(d * d, half, sigma),
                simpson(d * d, half, std::f64::consts::SQRT_2 * sigma),
            );
            // The closed form itself, also on windows it is not used for (down to half = 2σ).
            if half >= 2.0 * sigma {
                closed_cases += 1;
                let got = full_window_pair(d, half, sigma);
                for (g, w) in [(got.0, want.0), (got.1, want.1)] {
                    assert!(
                        (g - w).abs() <= 1e-13 * w,
                        "d = {d_sigmas}σ: {g} vs {w} ({:e})",
                        (g / w - 1.0).abs()
                    );
                }
            }
            // `pair_parts` takes the closed form exactly where the window needs more than one
            // panel (no window left for the panels, a nonzero closed-form part).
            let (edge_a, edge_b) = (DVec2::new(d, -9.0 * sigma), DVec2::new(d, 8.5 * sigma));
            let (parts, window) = pair_parts(edge_a, edge_b, sigma);
            let multi_panel = half > FULL_WINDOW_MIN_SIGMAS * sigma;
            assert_eq!(window.is_none(), multi_panel, "d = {d_sigmas}σ");
            assert_eq!(parts.win != (0.0, 0.0), multi_panel, "d = {d_sigmas}σ");
            // Whole edges across the window, turned: the pair (closed form or panels) against
            // the quadrature of `origin_triangle_gaussian` and the Simpson reference.
            for (k, turn) in [0.0, 0.7, 2.9].into_iter().enumerate() {
                let r = DVec2::from_angle(turn);
                let (a, b) = (
                    r.rotate(DVec2::new(d, -9.0 * sigma - 40.0 * k as f64)),
                    r.rotate(DVec2::new(d, 8.5 * sigma + 300.0 * k as f64)),
                );
                let (p, q) = origin_triangle_beam_pair(a, b, sigma);
                let root2 = std::f64::consts::SQRT_2 * sigma;
                for (got, s) in [(p, sigma), (q, root2)] {
                    let quad = origin_triangle_gaussian(a, b, s);
                    assert!(
                        (got - quad).abs() <= 4e-12 * quad.abs() + 1e-14 * sigma * sigma,
                        "d = {d_sigmas}σ turn {turn}: {got} vs {quad}"
                    );
                    let simpson_edge = reference(a, b, s);
                    assert!(
                        (got - simpson_edge).abs() <= 1e-10 * simpson_edge.abs() + 1e-13 * s * s,
                        "d = {d_sigmas}σ turn {turn}: {got} vs Simpson {simpson_edge}"
                    );
                }
            }
        }
        assert_eq!(closed_cases, 12);
        // A line through O to within a subnormal distance: finite, and (anti)symmetric.
        for d in [1e-310, -1e-310, 1e-200] {
            let (a, b) = (DVec2::new(-20.0 * sigma, d), DVec2::new(20.0 * sigma, d));
            let (p, q) = origin_triangle_beam_pair(a, b, sigma);
            assert!(
                p.is_finite() && q.is_finite() && p.abs() < 1e-100,
                "{d:e}: {p} {q}"
            );
        }
        assert!((5.8..5.95).contains(&d_max), "{d_max}");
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
            // The pair at σ = s: its first integral is the same square.
            let pair: f64 = (0..4)
                .map(|i| origin_triangle_beam_pair(c[i], c[(i + 1) % 4], s).0)
                .sum();
            assert!(
                (pair / (PI * s * s * e * e) - 1.0).abs() < 1e-12,
                "{x}: {pair}"
            );
        }
    }
}
