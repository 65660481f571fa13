//! Pearson χ² goodness-of-fit test for direction samplers on the unit sphere.
//!
//! Modelled on Mitsuba 3's `chi2.py` (`ChiSquareTest` with `SphericalDomain`): the sphere is cut
//! into a grid of cells in (cos θ, φ) or (θ, φ); N samples from the sampler under test are
//! histogrammed; the sampler's *declared* density is integrated over every cell by composite 2-D
//! Simpson quadrature to get expected counts; cells with low expected counts are pooled; the χ²
//! statistic is turned into a p-value with the regularised upper incomplete gamma function, and
//! the null hypothesis "the samples follow the declared pdf" is rejected below a significance
//! level (Šidák-corrected when several tests run in one suite).
//!
//! Usage (a sampler returns `None` or a non-positive weight for a failed sample; failed samples
//! are simply missing from the histogram, so the declared pdf must integrate to the success
//! probability, not to one):
//!
//! ```
//! use babinet::math::chi2::{Chi2Test, Chi2Config};
//! use babinet::math::warp;
//! use glam::DVec2;
//! let cfg = Chi2Config { sample_count: 200_000, ..Chi2Config::default() };
//! let r = Chi2Test::new(cfg).run(
//!     |u: &[f64]| Some((warp::square_to_cosine_hemisphere(DVec2::new(u[0], u[1])), 1.0)),
//!     |w| warp::cosine_hemisphere_pdf(w.z),
//! );
//! assert!(r.passed, "{}", r.message);
//! ```

use glam::DVec3;
use std::f64::consts::PI;

/// Mitsuba 3 `chi2.py` pools cells whose expected count is below 5 (the classical rule of thumb
/// for Pearson's test: the χ² approximation of the multinomial needs E ≥ 5 per cell).
pub const MIN_EXPECTED_COUNT: f64 = 5.0;

/// Default significance level of one test (Mitsuba's BSDF tests use 0.01).
pub const DEFAULT_SIGNIFICANCE: f64 = 0.01;

/// Default quadrature error per cell: 5 % of its Poisson standard deviation √E, so the
/// quadrature adds < 0.25 % to the variance of the statistic.
pub const QUAD_TOLERANCE: f64 = 0.05;

/// Default adaptive depth: 2⁸ refinement per axis resolves a discontinuity line to well under a
/// count for cells of ~10³ expected samples.
pub const QUAD_MAX_DEPTH: u32 = 8;

/// How the polar coordinate of the grid is parameterised.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PolarParam {
    /// Uniform in cos θ ∈ [−1, 1]: equal-solid-angle cells (Mitsuba's `SphericalDomain`).
    CosTheta,
    /// Uniform in θ ∈ [0, π]: finer solid-angle cells near the poles (good for peaked lobes
    /// around ±z); dω = sin θ dθ dφ.
    Theta,
}

/// Parameters of one test.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Chi2Config {
    /// Number of polar cells (odd, like Mitsuba's default 101, so that no cell boundary falls on
    /// the equator where many densities are discontinuous).
    pub res_polar: usize,
    /// Number of azimuthal cells.
    pub res_azimuth: usize,
    /// Simpson sub-intervals per cell and axis before adaptive refinement (rounded up to even).
    pub quad_res: usize,
    /// Adaptive quadrature tolerance, in units of a cell's Poisson noise √E.
    pub quad_tol: f64,
    /// Maximum number of adaptive subdivision levels per panel.
    pub max_depth: u32,
    pub sample_count: usize,
    /// Uniform variates consumed per sample (the length of the slice given to the sampler).
    pub sample_dim: usize,
    pub polar: PolarParam,
    /// Significance level of the whole suite before the Šidák correction.
    pub significance: f64,
    /// Number of tests in the suite for the Šidák correction α₁ = 1 − (1 − α)^(1/m).
    pub test_count: usize,
    /// Seed of the internal random number generator (tests are deterministic).
    pub seed: u64,
}

impl Default for Chi2Config {
    fn default() -> Self {
        Chi2Config {
            res_polar: 51,
            res_azimuth: 102,
            quad_res: 4,
            quad_tol: QUAD_TOLERANCE,
            max_depth: QUAD_MAX_DEPTH,
            sample_count: 1_000_000,
            sample_dim: 3,
            polar: PolarParam::CosTheta,
            significance: DEFAULT_SIGNIFICANCE,
            test_count: 1,
            seed: 0x5EED_CAFE,
        }
    }
}

/// Outcome of a test: the statistic, its p-value and the tables (row-major, polar rows).
#[derive(Debug, Clone)]
pub struct Chi2Result {
    pub passed: bool,
    pub statistic: f64,
    pub dof: usize,
    pub p_value: f64,
    /// Šidák-corrected per-test significance level that `p_value` was compared with.
    pub threshold: f64,
    /// ∫ pdf dω over the sphere by the same quadrature (should be the success probability).
    pub pdf_integral: f64,
    /// Fraction of samples that failed (None, non-positive or non-finite weight).
    pub failed_fraction: f64,
    pub observed: Vec<f64>,
    pub expected: Vec<f64>,
    /// Human-readable explanation (why it failed, or the statistic).
    pub message: String,
}

/// A χ² test configured once, run on a (sampler, pdf) pair.
#[derive(Debug, Clone)]
pub struct Chi2Test {
    pub config: Chi2Config,
}

impl Chi2Test {
    pub fn new(config: Chi2Config) -> Self {
        Chi2Test { config }
    }

    /// Cell index of a unit direction, or `None` if it is not finite.
    fn cell_of(&self, d: DVec3) -> Option<usize> {
        let c = &self.config;
        if !d.is_finite() {
            return None;
        }
        let d = d.normalize_or_zero();
        if d == DVec3::ZERO {
            return None;
        }
        let t = match c.polar {
            PolarParam::CosTheta => (1.0 - d.z.clamp(-1.0, 1.0)) * 0.5,
            PolarParam::Theta => d.z.clamp(-1.0, 1.0).acos() / PI,
        };
        let phi = d.y.atan2(d.x); // (−π, π]
        let s = (phi + PI) / (2.0 * PI);
        let i = ((t * c.res_polar as f64) as usize).min(c.res_polar - 1);
        let j = ((s * c.res_azimuth as f64) as usize).min(c.res_azimuth - 1);
        Some(i * c.res_azimuth + j)
    }

    /// Direction and the solid-angle Jacobian |dω / (dt ds)| at normalised grid coordinates
    /// (t, s) ∈ [0, 1]², t along the polar axis from +z, s along φ from −π.
    fn direction_at(&self, t: f64, s: f64) -> (DVec3, f64) {
        let phi = -PI + 2.0 * PI * s;
        let (cos_t, sin_t, jac) = match self.config.polar {
            // z = 1 − 2t, dω = dz dφ = 2 dt · 2π ds.
            PolarParam::CosTheta => {
                let z = 1.0 - 2.0 * t;
                (z, (1.0 - z * z).max(0.0).sqrt(), 4.0 * PI)
            }
            // θ = π t, dω = sin θ dθ dφ = sin θ · π dt · 2π ds.
            PolarParam::Theta => {
                let th = PI * t;
                (th.cos(), th.sin(), 2.0 * PI * PI * th.sin())
            }
        };
        (DVec3::new(sin_t * phi.cos(), sin_t * phi.sin(), cos_t), jac)
    }

    /// Expected probability of each cell, ∫_cell pdf dω, by adaptive 2-D Simpson quadrature on
    /// the (t, s) grid: every cell starts as (`quad_res`/2)² Simpson panels, and a panel is split
    /// into four while the split changes its value by more than its share of the cell's
    /// tolerance (classical adaptive Simpson, e.g. Lyness 1969), down to `max_depth` levels.
    /// The tolerance is `quad_tol`·√E counts for a cell with E expected samples, i.e. a small
    /// fraction of the cell's Poisson noise, so discontinuous densities (the edges of a light
    /// source seen from a point, a hemisphere's rim) do not bias the test.
    pub fn integrate_pdf(&self, pdf: &impl Fn(DVec3) -> f64) -> Vec<f64> {
        let c = &self.config;
        let panels = c.quad_res.max(2).div_ceil(2);
        let (nt, ns) = (c.res_polar, c.res_azimuth);
        let n = c.sample_count.max(1) as f64;
        let f = |t: f64, s: f64| {
            let (d, jac) = self.direction_at(t, s);
            let p = pdf(d);
            if p.is_finite() {
                p * jac
            } else {
                0.0
            }
        };
        let mut out = vec![0.0; nt * ns];
        for i in 0..nt {
            for j in 0..ns {
                let (t0, s0) = (i as f64 / nt as f64, j as f64 / ns as f64);
                let (dt, ds) = (1.0 / (nt * panels) as f64, 1.0 / (ns * panels) as f64);
                let rect = |a: usize, b: usize| {
                    let (ta, sb) = (t0 + a as f64 * dt, s0 + b as f64 * ds);
                    (ta, ta + dt, sb, sb + ds)
                };
                let coarse: Vec<f64> = (0..panels * panels)
                    .map(|k| {
                        let (ta, tb, sa, sb) = rect(k / panels, k % panels);
                        simpson9(&f, ta, tb, sa, sb)
                    })
                    .collect();
                let estimate: f64 = coarse.iter().sum();
                let tol = c.quad_tol * (estimate.abs() * n).max(1.0).sqrt()
                    / n
                    / (panels * panels) as f64;
                out[i * ns + j] = coarse
                    .iter()
                    .enumerate()
                    .map(|(k, &whole)| {
                        let (ta, tb, sa, sb) = rect(k / panels, k % panels);
                        adaptive_simpson(&f, ta, tb, sa, sb, whole, tol, c.max_depth)
                    })
                    .sum();
            }
        }
        out
    }

    /// Draws the samples, histograms them, and tests them against the declared pdf.
    pub fn run(
        &self,
        mut sampler: impl FnMut(&[f64]) -> Option<(DVec3, f64)>,
        pdf: impl Fn(DVec3) -> f64,
    ) -> Chi2Result {
        let c = self.config;
        let n_cells = c.res_polar * c.res_azimuth;
        let mut observed = vec![0.0; n_cells];
        let mut rng = SplitMix64::new(c.seed);
        let mut u = vec![0.0; c.sample_dim];
        let mut failed = 0usize;
        for _ in 0..c.sample_count {
            for x in u.iter_mut() {
                *x = rng.next_f64();
            }
            match sampler(&u) {
                Some((d, w)) if w > 0.0 && w.is_finite() => match self.cell_of(d) {
                    Some(k) => observed[k] += 1.0,
                    None => failed += 1,
                },
                _ => failed += 1,
            }
        }
        let probs = self.integrate_pdf(&pdf);
        let pdf_integral: f64 = probs.iter().sum();
        let n = c.sample_count as f64;
        let expected: Vec<f64> = probs.iter().map(|p| p * n).collect();
        let threshold = sidak_threshold(c.significance, c.test_count);
        let failed_fraction = failed as f64 / n;
        let (statistic, dof, zero_cell_hits) =
            pearson_pooled(&observed, &expected, MIN_EXPECTED_COUNT);

        let mut result = Chi2Result {
            passed: false,
            statistic,
            dof,
            p_value: 0.0,
            threshold,
            pdf_integral,
            failed_fraction,
            observed,
            expected,
            message: String::new(),
        };
        // Samples where the declared pdf is zero are proof of a mismatch on their own (Mitsuba
        // flags them the same way); allow a tiny count for cells that the pdf only grazes.
        if zero_cell_hits > (n * 1e-5).max(1.0) {
            result.message =
                format!("{zero_cell_hits} samples fell in cells with zero expected count");
            return result;
        }
        if dof == 0 {
            result.message = "fewer than two pooled cells: nothing to test".into();
            return result;
        }
        result.p_value = chi2_survival(dof as f64, statistic);
        result.passed = result.p_value >= threshold;
        result.message = format!(
            "chi2 = {statistic:.2}, dof = {dof}, p = {:.4e} (threshold {threshold:.3e}), ∫pdf = {pdf_integral:.6}, \
             failed = {failed_fraction:.4}",
            result.p_value
        );
        result
    }
}

/// Simpson's rule on one panel [t0, t1] × [s0, s1] with 3 × 3 nodes (weights 1-4-1 ⊗ 1-4-1).
fn simpson9(f: &impl Fn(f64, f64) -> f64, t0: f64, t1: f64, s0: f64, s1: f64) -> f64 {
    const W: [f64; 3] = [1.0, 4.0, 1.0];
    let (tm, sm) = (0.5 * (t0 + t1), 0.5 * (s0 + s1));
    let (ts, ss) = ([t0, tm, t1], [s0, sm, s1]);
    let mut acc = 0.0;
    for (a, &t) in ts.iter().enumerate() {
        for (b, &s) in ss.iter().enumerate() {
            acc += W[a] * W[b] * f(t, s);
        }
    }
    acc * (t1 - t0) * (s1 - s0) / 36.0
}

/// Recursive refinement of one panel whose single-panel estimate is `whole`.
#[allow(clippy::too_many_arguments)]
fn adaptive_simpson(
    f: &impl Fn(f64, f64) -> f64,
    t0: f64,
    t1: f64,
    s0: f64,
    s1: f64,
    whole: f64,
    tol: f64,
    depth: u32,
) -> f64 {
    let (tm, sm) = (0.5 * (t0 + t1), 0.5 * (s0 + s1));
    let quads = [
        (t0, tm, s0, sm),
        (tm, t1, s0, sm),
        (t0, tm, sm, s1),
        (tm, t1, sm, s1),
    ];
    let parts = quads.map(|(a, b, c, d)| simpson9(f, a, b, c, d));
    let sum: f64 = parts.iter().sum();
    if depth == 0 || (sum - whole).abs() <= tol {
        return sum;
    }
    // Children share the parent's tolerance (τ/2 each: errors of a discontinuity's strip halve
    // per level, so τ/4 would never be met along a line).
    quads
        .iter()
        .zip(parts)
        .map(|(&(a, b, c, d), p)| adaptive_simpson(f, a, b, c, d, p, 0.5 * tol, depth - 1))
        .sum()
}

/// Šidák correction: the per-test level that keeps the family-wise rejection rate at `alpha`
/// over `m` independent tests, α₁ = 1 − (1 − α)^(1/m).
pub fn sidak_threshold(alpha: f64, m: usize) -> f64 {
    1.0 - (1.0 - alpha).powf(1.0 / m.max(1) as f64)
}

/// Pearson's statistic Σ (O − E)²/E with low-E cells pooled as in Mitsuba's chi2.py: cells are
/// visited by increasing expected count and merged until the pool reaches `min_expected`; each
/// full pool counts as one cell. Cells with E = 0 are skipped (samples there are reported).
/// Returns (statistic, degrees of freedom, observed samples in
/// cells with E = 0).
pub fn pearson_pooled(observed: &[f64], expected: &[f64], min_expected: f64) -> (f64, usize, f64) {
    let mut idx: Vec<usize> = (0..expected.len()).collect();
    idx.sort_by(|&a, &b| expected[a].total_cmp(&expected[b]));
    let (mut pool_o, mut pool_e) = (0.0, 0.0);
    let mut stat = 0.0;
    let mut cells = 0usize;
    let mut zero_hits = 0.0;
    for &k in &idx {
        let (o, e) = (observed[k], expected[k]);
        if e <= 0.0 {
            zero_hits += o;
            continue;
        }
        if e < min_expected || pool_e > 0.0 {
            pool_o += o;
            pool_e += e;
            if pool_e >= min_expected {
                stat += (pool_o - pool_e).powi(2) / pool_e;
                cells += 1;
                pool_o = 0.0;
                pool_e = 0.0;
            }
        } else {
            stat += (o - e).powi(2) / e;
            cells += 1;
        }
    }
    if pool_e > 0.0 {
        // Leftover pool below the threshold (only possible if every cell is small): keep it as
        // one cell so its mass is not silently dropped.
        stat += (pool_o - pool_e).powi(2) / pool_e;
        cells += 1;
    }
    (stat, cells.saturating_sub(1), zero_hits)
}

/// Survival function of the χ² distribution with `dof` degrees of freedom:
/// P[X ≥ x] = Q(dof/2, x/2).
pub fn chi2_survival(dof: f64, x: f64) -> f64 {
    if x <= 0.0 {
        return 1.0;
    }
    gamma_q(0.5 * dof, 0.5 * x)
}

/// Lanczos approximation of ln Γ(x) for x > 0 (g = 7, n = 9; coefficients by P. Godfrey, as
/// tabulated in Numerical Recipes 3rd ed. §6.1 and widely reproduced); relative error ≈ 1e-15.
pub fn ln_gamma(x: f64) -> f64 {
    const G: f64 = 7.0;
    // Published digits kept verbatim (more than f64 holds) so the provenance can be checked.
    #[allow(clippy::excessive_precision)]
    const C: [f64; 9] = [
        0.999_999_999_999_809_93,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_13,
        -176.615_029_162_140_59,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_571_6e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        // Reflection: Γ(x)Γ(1−x) = π / sin(πx).
        return (PI / (PI * x).sin()).ln() - ln_gamma(1.0 - x);
    }
    let x = x - 1.0;
    let mut a = C[0];
    let t = x + G + 0.5;
    for (i, c) in C.iter().enumerate().skip(1) {
        a += c / (x + i as f64);
    }
    0.5 * (2.0 * PI).ln() + (x + 0.5) * t.ln() - t + a.ln()
}

/// Relative tolerance and iteration cap of the series / continued fraction below.
const GAMMA_EPS: f64 = 1e-15;
const GAMMA_MAX_ITER: usize = 10_000;

/// Regularised lower incomplete gamma P(a, x) = γ(a, x)/Γ(a).
pub fn gamma_p(a: f64, x: f64) -> f64 {
    if x <= 0.0 {
        0.0
    } else if x < a + 1.0 {
        gamma_series(a, x)
    } else {
        1.0 - gamma_cont_frac(a, x)
    }
}

/// Regularised upper incomplete gamma Q(a, x) = 1 − P(a, x), accurate in the far tail.
pub fn gamma_q(a: f64, x: f64) -> f64 {
    if x <= 0.0 {
        1.0
    } else if x < a + 1.0 {
        1.0 - gamma_series(a, x)
    } else {
        gamma_cont_frac(a, x)
    }
}

/// P(a, x) by its power series γ(a,x) = e^{−x} x^a Σ_n x^n / (a(a+1)…(a+n)) (Abramowitz &
/// Stegun 6.5.29), converging fast for x < a + 1.
fn gamma_series(a: f64, x: f64) -> f64 {
    let mut term = 1.0 / a;
    let mut sum = term;
    let mut ap = a;
    for _ in 0..GAMMA_MAX_ITER {
        ap += 1.0;
        term *= x / ap;
        sum += term;
        if term.abs() < sum.abs() * GAMMA_EPS {
            break;
        }
    }
    sum * (-x + a * x.ln() - ln_gamma(a)).exp()
}

/// Q(a, x) by the continued fraction Γ(a,x) = e^{−x} x^a (1/(x+1−a−) 1·(1−a)/(x+3−a−) …)
/// (A&S 6.5.31), evaluated with the modified Lentz method; converges fast for x > a + 1.
fn gamma_cont_frac(a: f64, x: f64) -> f64 {
    const TINY: f64 = 1e-300;
    let mut b = x + 1.0 - a;
    let mut c = 1.0 / TINY;
    let mut d = 1.0 / b;
    let mut h = d;
    for i in 1..GAMMA_MAX_ITER {
        let an = -(i as f64) * (i as f64 - a);
        b += 2.0;
        d = an * d + b;
        if d.abs() < TINY {
            d = TINY;
        }
        c = b + an / c;
        if c.abs() < TINY {
            c = TINY;
        }
        d = 1.0 / d;
        let del = d * c;
        h *= del;
        if (del - 1.0).abs() < GAMMA_EPS {
            break;
        }
    }
    (-x + a * x.ln() - ln_gamma(a)).exp() * h
}

/// SplitMix64 (Steele, Lea & Flood 2014): a tiny, statistically solid generator; the test only
/// needs independent uniforms, not the renderer's counter-based streams.
#[derive(Debug, Clone)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    /// Seeds through the output mix, so that nearby seeds (1, 2, … or multiples of the
    /// increment) do not give shifted copies of one stream.
    pub fn new(seed: u64) -> Self {
        let mut g = SplitMix64(seed);
        SplitMix64(g.next_u64())
    }
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1) with 53 random bits.
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::warp;
    use glam::DVec2;

    fn close(a: f64, b: f64, rel: f64) -> bool {
        (a - b).abs() <= rel * b.abs().max(1e-300)
    }

    #[test]
    fn ln_gamma_known_values() {
        // Γ(n) = (n−1)!, Γ(1/2) = √π.
        assert!(ln_gamma(1.0).abs() < 1e-14 && ln_gamma(2.0).abs() < 1e-14);
        assert!(close(ln_gamma(5.0), 24.0f64.ln(), 1e-14));
        assert!(close(ln_gamma(0.5), PI.sqrt().ln(), 1e-13));
        assert!(close(
            ln_gamma(20.0),
            121_645_100_408_832_000.0f64.ln(),
            1e-14
        ));
        assert!(close(ln_gamma(0.1), 9.513_507_698_668_732f64.ln(), 1e-13));
    }

    #[test]
    fn incomplete_gamma_closed_forms() {
        // Q(1, x) = e^{−x}; P(1/2, x) = erf(√x); erf(1) = 0.8427007929497149 (A&S Table 7.1).
        for &x in &[0.01, 0.5, 1.0, 2.0, 10.0, 50.0] {
            assert!(close(gamma_q(1.0, x), (-x).exp(), 1e-12), "Q(1,{x})");
        }
        assert!(close(gamma_p(0.5, 1.0), 0.842_700_792_949_714_9, 1e-12));
        // Q(n, x) = e^{−x} Σ_{k<n} x^k/k! for integer n.
        let (n, x) = (4.0, 3.0f64);
        let reference = (-x).exp() * (1.0 + x + x * x / 2.0 + x * x * x / 6.0);
        assert!(close(gamma_q(n, x), reference, 1e-12));
        assert!(close(gamma_p(3.0, 7.5) + gamma_q(3.0, 7.5), 1.0, 1e-14));
    }

    #[test]
    fn chi2_critical_values() {
        // Upper critical values from standard χ² tables (NIST/SEMATECH e-Handbook §1.3.6.7.4).
        let table = [
            (1.0, 3.841, 0.05),
            (1.0, 6.635, 0.01),
            (10.0, 18.307, 0.05),
            (10.0, 23.209, 0.01),
            (100.0, 124.342, 0.05),
            (100.0, 135.807, 0.01),
        ];
        for (dof, x, p) in table {
            assert!(
                close(chi2_survival(dof, x), p, 2e-3),
                "dof {dof}: {} vs {p}",
                chi2_survival(dof, x)
            );
        }
    }

    #[test]
    fn sidak_is_exact_for_one_test() {
        assert!(close(sidak_threshold(0.01, 1), 0.01, 1e-12));
        let t = sidak_threshold(0.01, 10);
        assert!(close(1.0 - (1.0 - t).powi(10), 0.01, 1e-12));
    }

    #[test]
    fn quadrature_integrates_densities_to_one() {
        for polar in [PolarParam::CosTheta, PolarParam::Theta] {
            let t = Chi2Test::new(Chi2Config {
                polar,
                ..Chi2Config::default()
            });
            let total: f64 = t.integrate_pdf(&|_| warp::UNIFORM_SPHERE_PDF).iter().sum();
            assert!(close(total, 1.0, 1e-6), "{polar:?} uniform: {total}");
            let total: f64 = t
                .integrate_pdf(&|w| warp::cosine_hemisphere_pdf(w.z))
                .iter()
                .sum();
            assert!(close(total, 1.0, 1e-6), "{polar:?} cosine: {total}");
        }
    }

    #[test]
    fn accepts_correct_pdf() {
        for polar in [PolarParam::CosTheta, PolarParam::Theta] {
            let cfg = Chi2Config {
                polar,
                sample_count: 300_000,
                test_count: 2,
                ..Chi2Config::default()
            };
            let r = Chi2Test::new(cfg).run(
                |u| {
                    Some((
                        warp::square_to_cosine_hemisphere(DVec2::new(u[0], u[1])),
                        1.0,
                    ))
                },
                |w| warp::cosine_hemisphere_pdf(w.z),
            );
            assert!(r.passed, "{polar:?}: {}", r.message);
        }
    }

    #[test]
    fn rejects_wrong_pdf() {
        // Cosine-distributed samples against a uniform-hemisphere density: must fail.
        let cfg = Chi2Config {
            sample_count: 300_000,
            ..Chi2Config::default()
        };
        let r = Chi2Test::new(cfg).run(
            |u| {
                Some((
                    warp::square_to_cosine_hemisphere(DVec2::new(u[0], u[1])),
                    1.0,
                ))
            },
            |w| if w.z > 0.0 { 0.5 / PI } else { 0.0 },
        );
        assert!(!r.passed, "{}", r.message);
        assert!(r.p_value < 1e-10);
        // A subtly wrong density (cos^1.1 instead of cos) must fail as well.
        let norm = 2.1 / (2.0 * PI);
        let r = Chi2Test::new(cfg).run(
            |u| {
                Some((
                    warp::square_to_cosine_hemisphere(DVec2::new(u[0], u[1])),
                    1.0,
                ))
            },
            |w| if w.z > 0.0 { norm * w.z.powf(1.1) } else { 0.0 },
        );
        assert!(!r.passed, "{}", r.message);
    }

    #[test]
    fn rejects_samples_outside_the_support() {
        let cfg = Chi2Config {
            sample_count: 100_000,
            ..Chi2Config::default()
        };
        let r = Chi2Test::new(cfg).run(
            |u| Some((warp::square_to_uniform_sphere(DVec2::new(u[0], u[1])), 1.0)),
            |w| warp::cosine_hemisphere_pdf(w.z),
        );
        assert!(!r.passed, "{}", r.message);
    }
}
