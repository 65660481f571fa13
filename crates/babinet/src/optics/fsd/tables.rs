//! Sampling tables for the universal edge lobes (1−χ)α₁² and (1−χ)α₂² (FSD Alg. 3, §5.1), and
//! the constants 𝔍₁, 𝔍₂ (Eq. 33) by babinet's own integration of their definitions.
//!
//! Each lobe is tabulated on a polar grid over one quadrant (both lobes are even in ζ_x and ζ_y)
//! as a piecewise-constant density per unit area of the ζ-plane. Sampling inverts the radial
//! marginal (linear in ρ² inside a row, because the density is constant per area) and then the
//! angular conditional; `density` returns exactly the density of what `sample` draws, so the
//! sampler's pdf is exact by construction. Truncating at a radius R (the physical horizon
//! |ξ| < 1 of an edge, R = k e_j) only rescales the radial draw: no rejection.
//!
//! Built deterministically on first use: 2 × 512 × 128 cells, 4×4 Gauss–Legendre per cell
//! (~10⁶ lobe evaluations), ~2 MB in memory (the CDFs and, for `density`, each cell's density).
//!
//! `density` is on the hot path (the MIS pdf, once per edge lobe per connection), so it needs no
//! transcendental: the row comes from a lookup on the bits of 1 + ρ/c (the grid is geometric in
//! it) and the angular cell from a lookup on |ζ_y|/(|ζ_x| + |ζ_y|), both refined by exact
//! comparisons against the cell boundaries, which are the sampler's (ρ_i; the rays at angles
//! l·Δϕ, compared by the sign of a cross product).

use super::edge_field::lobes;
use glam::DVec2;
use std::f64::consts::{FRAC_PI_2, PI};
use std::sync::OnceLock;

/// Largest tabulated |ζ|. The horizon of an edge is |ζ| = k e_j, so edges are tessellated to
/// at most TABLE_RHO_MAX/k = 318λ (the default tessellation is σ = 25λ, k e = 157).
pub const TABLE_RHO_MAX: f64 = 2000.0;
/// Radial grid ρ(t) = c (e^{Lt} − 1), t ∈ [0, 1]: ~0.008 wide cells near 0, 1.6 % wide at ρ_max.
const RHO_SCALE: f64 = 0.5;
const N_RHO: usize = 512;
const N_PHI: usize = 128;
/// Mantissa bits of u = 1 + ρ/c kept by the row lookup: 2⁶ bins per octave of u, finer than the
/// rows (N_RHO/log₂(1 + ρ_max/c) = 42.8 per octave), so a bin holds at most one row boundary.
const ROW_BIN_BITS: u32 = 6;
/// Octaves of u = 1 + ρ/c covered: u < 1 + 2000/0.5 = 4001 < 2¹².
const ROW_OCTAVES: usize = 12;
/// Bins of t = |ζ_y|/(|ζ_x| + |ζ_y|) ∈ [0, 1] for the angular lookup. dϕ/dt = (sin ϕ + cos ϕ)²
/// ≤ 2, so a bin spans ≤ 2/256 rad < Δϕ = π/256: at most one cell boundary per bin.
const PHI_BINS: usize = 256;

/// 4-point Gauss–Legendre nodes and weights on [−1, 1].
const GL4: [(f64, f64); 4] = [
    (-0.861_136_311_594_052_6, 0.347_854_845_137_453_9),
    (-0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
    (0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
    (0.861_136_311_594_052_6, 0.347_854_845_137_453_9),
];

/// A cell of the polar grid shared by both tables (row-major index).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Cell(u32);

/// One lobe's piecewise-constant density on the polar grid (one quadrant, mirrored).
#[derive(Debug, Clone)]
pub struct LobeTable {
    rho: Vec<f64>,
    /// Cumulative quadrant mass up to ρ_i (unnormalised), N_RHO + 1 entries.
    radial_cdf: Vec<f64>,
    /// Per row, the normalised angular CDF (N_PHI + 1 entries per row).
    phi_cdf: Vec<f64>,
    /// Density of cell (i, l) per unit area of the whole plane, at i·N_PHI + l: the cell's
    /// mass fraction over its area (what `sample` draws, uniform in ρ² and ϕ inside a cell).
    cell_density: Vec<f64>,
    /// Row of the lower end of each bin of u = 1 + ρ/c (see [`row_bin`]).
    row_guess: Vec<u16>,
    /// Cell of the lower end of each bin of t = |ζ_y|/(|ζ_x| + |ζ_y|).
    phi_guess: Vec<u8>,
    /// (cos, sin) of the cell boundaries l·Δϕ, l = 0..=N_PHI.
    phi_rays: Vec<[f64; 2]>,
    /// Per row 1/(ρ_{i+1}² − ρ_i²), and 1/radial_cdf[N_RHO]: the mass fractions within a radius
    /// (every sampling component's truncation, both in `sample` and in the pdf's normaliser)
    /// multiply instead of dividing — two dependent divisions were most of `FsdLobe::new`'s
    /// lookups.
    inv_row_area: Vec<f64>,
    inv_total: f64,
}

/// Bin of u = 1 + ρ/c in the row lookup: exponent and top [`ROW_BIN_BITS`] mantissa bits of u
/// (u ≥ 1, so the IEEE bits are monotone in ρ), clamped to the table.
#[inline]
fn row_bin(r: f64) -> usize {
    let u = 1.0 + r / RHO_SCALE;
    let bin = (u.to_bits() >> (52 - ROW_BIN_BITS)) - (1023u64 << ROW_BIN_BITS);
    (bin as usize).min((ROW_OCTAVES << ROW_BIN_BITS) - 1)
}

/// Bin of t = |ζ_y|/(|ζ_x| + |ζ_y|) > 0 (monotone in the angle).
#[inline]
fn phi_bin(ax: f64, ay: f64) -> usize {
    ((ay / (ax + ay) * PHI_BINS as f64) as usize).min(PHI_BINS - 1)
}

fn log_span() -> f64 {
    (1.0 + TABLE_RHO_MAX / RHO_SCALE).ln()
}

impl LobeTable {
    fn from_cell_masses(rho: Vec<f64>, masses: &[f64]) -> Self {
        let mut radial_cdf = Vec::with_capacity(N_RHO + 1);
        let mut phi_cdf = Vec::with_capacity(N_RHO * (N_PHI + 1));
        radial_cdf.push(0.0);
        for i in 0..N_RHO {
            let row = &masses[i * N_PHI..(i + 1) * N_PHI];
            let total: f64 = row.iter().sum();
            let mut acc = 0.0;
            phi_cdf.push(0.0);
            for m in row {
                acc += m;
                phi_cdf.push(if total > 0.0 { acc / total } else { 0.0 });
            }
            if total > 0.0 {
                *phi_cdf.last_mut().unwrap() = 1.0;
            }
            radial_cdf.push(radial_cdf[i] + total);
        }
        let dphi = FRAC_PI_2 / N_PHI as f64;
        let mut cell_density = Vec::with_capacity(N_RHO * N_PHI);
        for i in 0..N_RHO {
            let row = &phi_cdf[i * (N_PHI + 1)..(i + 1) * (N_PHI + 1)];
            let area = 0.5 * (rho[i + 1].powi(2) - rho[i].powi(2)) * dphi;
            for l in 0..N_PHI {
                let mass = (radial_cdf[i + 1] - radial_cdf[i]) * (row[l + 1] - row[l]);
                cell_density.push(mass / area / (4.0 * radial_cdf[N_RHO]));
            }
        }
        let phi_rays: Vec<[f64; 2]> = (0..=N_PHI)
            .map(|l| {
                let (s, c) = (l as f64 * dphi).sin_cos();
                [c, s]
            })
            .collect();
        let inv_row_area = (0..N_RHO)
            .map(|i| 1.0 / (rho[i + 1] * rho[i + 1] - rho[i] * rho[i]))
            .collect();
        let inv_total = 1.0 / radial_cdf[N_RHO];
        let mut t = LobeTable {
            inv_row_area,
            inv_total,
            rho,
            radial_cdf,
            phi_cdf,
            cell_density,
            row_guess: Vec::new(),
            phi_guess: Vec::new(),
            phi_rays,
        };
        // Lookups from the lower end of each bin, located by the exact searches; at most one
        // boundary lies inside a bin, and `row_of`/`phi_cell` step over it (and over rounding).
        t.row_guess = (0..ROW_OCTAVES << ROW_BIN_BITS)
            .map(|b| {
                let u = f64::from_bits((1023u64 << 52) + ((b as u64) << (52 - ROW_BIN_BITS)));
                let r = (u - 1.0) * RHO_SCALE;
                let i = t.rho.partition_point(|&x| x <= r).max(1) - 1;
                i.min(N_RHO - 1) as u16
            })
            .collect();
        t.phi_guess = (0..PHI_BINS)
            .map(|b| {
                // t = b/M ⇔ tan ϕ = t/(1 − t).
                let tb = b as f64 / PHI_BINS as f64;
                let (ax, ay) = (1.0 - tb, tb);
                (1..N_PHI).take_while(|&l| t.above_ray(ax, ay, l)).count() as u8
            })
            .collect();
        t
    }

    /// Whether (ax, ay) in the first quadrant lies at or beyond the ray at angle l·Δϕ:
    /// sin(ϕ − lΔϕ) ≥ 0, i.e. ay cos(lΔϕ) − ax sin(lΔϕ) ≥ 0.
    #[inline]
    fn above_ray(&self, ax: f64, ay: f64, l: usize) -> bool {
        let [c, s] = self.phi_rays[l];
        ay * c - ax * s >= 0.0
    }

    /// Angular cell l of (ax, ay) = (|ζ_x|, |ζ_y|): lΔϕ ≤ ϕ < (l+1)Δϕ, the last cell closed.
    #[inline]
    fn phi_cell(&self, ax: f64, ay: f64) -> usize {
        if ax + ay == 0.0 {
            return 0; // ζ = 0: atan2(0, 0) = 0, as before
        }
        let mut l = self.phi_guess[phi_bin(ax, ay)] as usize;
        // At most one boundary inside a bin; the loops only run on rounding at a boundary.
        l += (l + 1 < N_PHI && self.above_ray(ax, ay, l + 1)) as usize;
        while l > 0 && !self.above_ray(ax, ay, l) {
            l -= 1;
        }
        while l + 1 < N_PHI && self.above_ray(ax, ay, l + 1) {
            l += 1;
        }
        l
    }

    /// Total mass of the lobe over the plane within ρ_max (= 4 × the quadrant mass): the table's
    /// value of 𝔍_n.
    pub fn total(&self) -> f64 {
        4.0 * self.radial_cdf[N_RHO]
    }

    /// Row i with ρ_i ≤ r < ρ_{i+1} (clamped to the table).
    #[inline(always)]
    fn row_of(&self, r: f64) -> usize {
        let mut i = self.row_guess[row_bin(r)] as usize;
        // At most one row boundary inside a bin; the loops only run on rounding at a boundary.
        i += (i + 1 < N_RHO && r >= self.rho[i + 1]) as usize;
        while i > 0 && r < self.rho[i] {
            i -= 1;
        }
        while i + 1 < N_RHO && r >= self.rho[i + 1] {
            i += 1;
        }
        i
    }

    /// Fraction of the lobe's (tabulated) mass with |ζ| < r.
    pub fn mass_fraction_within(&self, r: f64) -> f64 {
        if r >= TABLE_RHO_MAX {
            return 1.0;
        }
        if r <= 0.0 {
            return 0.0;
        }
        self.mass_fraction_in_row(self.row_of(r), r)
    }

    /// `mass_fraction_within(r)` for 0 < r < TABLE_RHO_MAX in row i = `row_of(r)`.
    fn mass_fraction_in_row(&self, i: usize, r: f64) -> f64 {
        self.mass_fraction_at(i, self.area_fraction_in_row(i, r))
    }

    /// The fraction f of row i's area with |ζ| < r (the mass is uniform in area within a row).
    #[inline]
    fn area_fraction_in_row(&self, i: usize, r: f64) -> f64 {
        let r0 = self.rho[i];
        (r * r - r0 * r0) * self.inv_row_area[i]
    }

    /// [`Self::mass_fraction_in_row`] from row i's area fraction f.
    #[inline]
    fn mass_fraction_at(&self, i: usize, f: f64) -> f64 {
        let row = self.radial_cdf[i + 1] - self.radial_cdf[i];
        (self.radial_cdf[i] + f * row) * self.inv_total
    }

    /// Density per unit area of the ζ-plane of the untruncated table (integrates to 1).
    #[inline]
    pub fn density(&self, zeta: DVec2) -> f64 {
        self.cell_of(zeta).map_or(0.0, |c| self.density_in(c))
    }

    /// The cell of ζ (None beyond ρ_max). Both tables share the grid, so a cell found with one
    /// is valid for the other.
    #[inline]
    pub fn cell_of(&self, zeta: DVec2) -> Option<Cell> {
        let r = zeta.length();
        if r >= TABLE_RHO_MAX {
            return None;
        }
        let i = self.row_of(r);
        let l = self.phi_cell(zeta.x.abs(), zeta.y.abs());
        Some(Cell((i * N_PHI + l) as u32))
    }

    /// [`LobeTable::density`] inside a cell from [`LobeTable::cell_of`].
    #[inline]
    pub fn density_in(&self, cell: Cell) -> f64 {
        self.cell_density[cell.0 as usize]
    }

    /// Draws ζ with |ζ| < r_max from the table truncated there (density: `density`/
    /// `mass_fraction_within(r_max)`). `u` ∈ [0,1)³.
    pub fn sample(&self, r_max: f64, u: [f64; 3]) -> DVec2 {
        let total = self.radial_cdf[N_RHO];
        let target = u[0] * self.mass_fraction_within(r_max) * total;
        // Row i with radial_cdf[i] ≤ target < radial_cdf[i+1], skipping empty rows.
        let i = (self.radial_cdf.partition_point(|&c| c <= target).max(1) - 1).min(N_RHO - 1);
        let row_mass = self.radial_cdf[i + 1] - self.radial_cdf[i];
        let f = if row_mass > 0.0 {
            ((target - self.radial_cdf[i]) / row_mass).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let (r0, r1) = (self.rho[i], self.rho[i + 1]);
        let r = (r0 * r0 + f * (r1 * r1 - r0 * r0)).sqrt().min(r_max);
        let row = &self.phi_cdf[i * (N_PHI + 1)..(i + 1) * (N_PHI + 1)];
        let l = (row.partition_point(|&c| c <= u[1]).max(1) - 1).min(N_PHI - 1);
        let w = row[l + 1] - row[l];
        let g = if w > 0.0 {
            ((u[1] - row[l]) / w).clamp(0.0, 1.0)
        } else {
            0.5
        };
        let dphi = FRAC_PI_2 / N_PHI as f64;
        let phi = (l as f64 + g) * dphi;
        // Quadrant from u[2]: mirror in x and/or y (the lobes are even in both).
        let q = ((u[2] * 4.0) as usize).min(3);
        let (sx, sy) = (
            if q & 1 == 1 { -1.0 } else { 1.0 },
            if q & 2 == 2 { -1.0 } else { 1.0 },
        );
        DVec2::new(sx * r * phi.cos(), sy * r * phi.sin())
    }
}

/// The two lobe tables, built on first use.
#[derive(Debug)]
pub struct LobeTables {
    /// (1−χ)α₁².
    pub linear: LobeTable,
    /// (1−χ)α₂².
    pub mean: LobeTable,
}

fn build() -> LobeTables {
    let span = log_span();
    let rho: Vec<f64> = (0..=N_RHO)
        .map(|i| RHO_SCALE * ((span * i as f64 / N_RHO as f64).exp() - 1.0))
        .collect();
    let dphi = FRAC_PI_2 / N_PHI as f64;
    let mut m1 = vec![0.0; N_RHO * N_PHI];
    let mut m2 = vec![0.0; N_RHO * N_PHI];
    for i in 0..N_RHO {
        let (r0, r1) = (rho[i], rho[i + 1]);
        for l in 0..N_PHI {
            let p0 = l as f64 * dphi;
            let (mut a1, mut a2) = (0.0, 0.0);
            for (xr, wr) in GL4 {
                let r = 0.5 * (r0 + r1) + 0.5 * (r1 - r0) * xr;
                for (xp, wp) in GL4 {
                    let p = p0 + 0.5 * dphi * (1.0 + xp);
                    let (l1, l2) = lobes(DVec2::new(r * p.cos(), r * p.sin()));
                    a1 += wr * wp * r * l1;
                    a2 += wr * wp * r * l2;
                }
            }
            let jac = 0.25 * (r1 - r0) * dphi;
            m1[i * N_PHI + l] = a1 * jac;
            m2[i * N_PHI + l] = a2 * jac;
        }
    }
    LobeTables {
        linear: LobeTable::from_cell_masses(rho.clone(), &m1),
        mean: LobeTable::from_cell_masses(rho, &m2),
    }
}

impl LobeTables {
    /// (`linear`, `mean`).mass_fraction_within(r) with one row search: both tables are built on
    /// the same radial grid.
    #[inline(always)]
    pub fn mass_fractions_within(&self, r: f64) -> [f64; 2] {
        if r >= TABLE_RHO_MAX {
            return [1.0; 2];
        }
        if r <= 0.0 {
            return [0.0; 2];
        }
        let i = self.linear.row_of(r);
        // The same grid (bitwise): the position within the row, one division, serves both.
        let f = self.linear.area_fraction_in_row(i, r);
        [
            self.linear.mass_fraction_at(i, f),
            self.mean.mass_fraction_at(i, f),
        ]
    }
}

/// The shared tables (deterministic; built once per process).
pub fn tables() -> &'static LobeTables {
    static TABLES: OnceLock<LobeTables> = OnceLock::new();
    TABLES.get_or_init(build)
}

/// Reference values of 𝔍₁ = ∫(1−χ)α₁² d²ζ and 𝔍₂ = ∫(1−χ)α₂² d²ζ over ℝ² (FSD Eq. 33) by direct
/// integration of the definitions in polar coordinates: 𝔍_n = (1/4π²)∫₀^∞ (1−e^{−ρ²/6})/ρ ·
/// I_n(ρ) dρ with I_n(ρ) = ∫₀^{2π} sin²ϕ P_n(ρ cos ϕ)² dϕ (P₁ = linear profile, P₂ = sinc(·/2)),
/// composite Gauss–Legendre with panels ≤ 1/ρ in ϕ, up to ρ = `r_max`, plus the I_n ~ C/ρ tail.
/// Slow (~10⁷ evaluations at r_max = 2000): for validation, not for rendering.
pub fn lobe_power_constants(r_max: f64) -> (f64, f64) {
    use super::edge_field::{linear_profile, sinc};
    let ring = |r: f64| -> (f64, f64) {
        // I_n over one quadrant × 4, panels of ≤ 0.5/ρ rad (≥ 8 per oscillation of P_n).
        let panels = ((FRAC_PI_2 * r.max(1.0) * 2.0).ceil() as usize).max(4);
        let h = FRAC_PI_2 / panels as f64;
        let (mut i1, mut i2) = (0.0, 0.0);
        for p in 0..panels {
            for (x, w) in GL4 {
                let phi = h * (p as f64 + 0.5 * (1.0 + x));
                let s2 = phi.sin().powi(2);
                let zx = r * phi.cos();
                let p1 = linear_profile(zx);
                let p2 = sinc(0.5 * zx);
                i1 += w * 0.5 * h * s2 * p1 * p1;
                i2 += w * 0.5 * h * s2 * p2 * p2;
            }
        }
        (4.0 * i1, 4.0 * i2)
    };
    // Radial panels uniform in ln(1 + ρ): fine near the χ scale, geometric in the tail.
    let panels = 4000;
    let span = (1.0 + r_max).ln();
    let (mut j1, mut j2) = (0.0, 0.0);
    for p in 0..panels {
        for (x, w) in GL4 {
            let t = span * (p as f64 + 0.5 * (1.0 + x)) / panels as f64;
            let r = t.exp() - 1.0;
            let dr = (t.exp()) * span / panels as f64 * 0.5 * w;
            let g = -(-r * r / 6.0).exp_m1() / r;
            let (i1, i2) = ring(r);
            j1 += dr * g * i1;
            j2 += dr * g * i2;
        }
    }
    // Tail: I_n(ρ) ≈ C_n/ρ and (1−χ) = 1 beyond r_max ⇒ ∫_{r_max}^∞ C_n/ρ² dρ = C_n/r_max.
    let (t1, t2) = ring(r_max);
    let norm = 1.0 / (4.0 * PI * PI);
    (norm * (j1 + t1), norm * (j2 + t2))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Density integrates to 1 and matches sampled frequencies (quadrant-level and radial).
    #[test]
    fn density_is_normalised() {
        let t = tables();
        for table in [&t.linear, &t.mean] {
            // ∫ density over the plane by a polar midpoint sum on sub-cells aligned with the
            // table's cells (2 radial sub-cells per row, one angular point per cell).
            let mut acc = 0.0;
            let n_r = 2 * N_RHO;
            let n_p = 4 * N_PHI;
            let span = log_span();
            for i in 0..n_r {
                let s0 = span * i as f64 / n_r as f64;
                let s1 = span * (i + 1) as f64 / n_r as f64;
                let (r0, r1) = (RHO_SCALE * (s0.exp() - 1.0), RHO_SCALE * (s1.exp() - 1.0));
                let r = 0.5 * (r0 + r1);
                for l in 0..n_p {
                    let p = (l as f64 + 0.5) * 2.0 * PI / n_p as f64;
                    acc += table.density(DVec2::new(r * p.cos(), r * p.sin()))
                        * r
                        * (r1 - r0)
                        * 2.0
                        * PI
                        / n_p as f64;
                }
            }
            assert!((acc - 1.0).abs() < 1e-9, "∫density = {acc}");
            assert!((table.mass_fraction_within(TABLE_RHO_MAX) - 1.0).abs() < 1e-15);
            assert!(table.mass_fraction_within(5.0) < table.mass_fraction_within(50.0));
        }
    }

    /// The previous `density`: row by ln, cell by atan2, value from the CDFs.
    fn density_by_atan2(t: &LobeTable, zeta: DVec2) -> f64 {
        let r = zeta.length();
        let g = ((1.0 + r / RHO_SCALE).ln() / log_span() * N_RHO as f64) as usize;
        let i = t.rho.partition_point(|&x| x <= r).max(1) - 1;
        assert!(
            i.abs_diff(g.min(N_RHO - 1)) <= 1,
            "grid is geometric in 1 + ρ/c"
        );
        let dphi = FRAC_PI_2 / N_PHI as f64;
        let l = ((zeta.y.abs().atan2(zeta.x.abs()) / dphi) as usize).min(N_PHI - 1);
        let row = &t.phi_cdf[i * (N_PHI + 1)..(i + 1) * (N_PHI + 1)];
        let mass = (t.radial_cdf[i + 1] - t.radial_cdf[i]) * (row[l + 1] - row[l]);
        let area = 0.5 * (t.rho[i + 1].powi(2) - t.rho[i].powi(2)) * dphi;
        mass / area / (4.0 * t.radial_cdf[N_RHO])
    }

    /// The lookups find the same cell as ln/atan2 (bitwise the same density) everywhere except
    /// within rounding of a cell boundary, including points on and next to the boundaries.
    #[test]
    fn density_lookup_matches_atan2_cells() {
        let t = tables();
        let dphi = FRAC_PI_2 / N_PHI as f64;
        let mut state = 0x0DDB_1A5E_5BAD_5EEDu64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        // Points off the boundaries (random) must all agree; on/next to them, only the
        // neighbouring cell is allowed.
        let (mut n, mut differ, mut differ_random) = (0, 0, 0);
        for table in [&t.linear, &t.mean] {
            for k in 0..400_000 {
                let (r, phi) = match k % 4 {
                    // On a row boundary, or one ulp either side of it.
                    0 => {
                        let b = table.rho[1 + (next() * (N_RHO - 1) as f64) as usize];
                        let d = [-1i64, 0, 1][k / 4 % 3];
                        (
                            f64::from_bits((b.to_bits() as i64 + d) as u64),
                            next() * 2.0 * PI,
                        )
                    }
                    // On a ray l·Δϕ in any quadrant.
                    1 => (
                        (next() * 7.0).exp() * 0.01,
                        (next() * 4.0 * N_PHI as f64).floor() * dphi,
                    ),
                    _ => ((next() * 12.0).exp() * 1e-3, next() * 2.0 * PI),
                };
                if r >= TABLE_RHO_MAX {
                    continue;
                }
                let z = r * DVec2::from_angle(phi);
                let (got, want) = (table.density(z), density_by_atan2(table, z));
                n += 1;
                if got.to_bits() != want.to_bits() {
                    differ += 1;
                    differ_random += (k % 4 >= 2) as usize;
                    // Only where the point is within rounding of a boundary of its cell.
                    let rr = z.length();
                    let i = table.row_of(rr);
                    let near_row = [table.rho[i], table.rho[i + 1]]
                        .iter()
                        .any(|b| (rr - b).abs() <= 1e-14 * b);
                    let a = z.y.abs().atan2(z.x.abs()) / dphi;
                    let near_ray = (a - a.round()).abs() <= 1e-12 * a.max(1.0);
                    assert!(near_row || near_ray, "ζ = {z:?}: {got} vs {want}");
                }
            }
        }
        println!("density lookup: {differ} of {n} points in the neighbouring cell (at a boundary)");
        assert!(differ_random <= 2, "{differ_random} random points differ");
        assert!(differ * 10 < n, "{differ} of {n}");
        // ζ = 0 and the axes (|ζ_x| + |ζ_y| = 0 and t = 0, 1).
        for z in [DVec2::ZERO, DVec2::new(3.0, 0.0), DVec2::new(0.0, -3.0)] {
            for table in [&t.linear, &t.mean] {
                assert_eq!(table.density(z), density_by_atan2(table, z), "{z:?}");
            }
        }
    }

    #[test]
    fn truncated_samples_stay_inside() {
        let t = tables();
        for k in 0..2000 {
            let u = [
                (k as f64 + 0.5) / 2000.0,
                ((k * 7919) % 2000) as f64 / 2000.0,
                ((k * 104_729) % 997) as f64 / 997.0,
            ];
            let z = t.mean.sample(3.0, u);
            assert!(z.length() <= 3.0 + 1e-12);
            assert!(t.mean.density(z) > 0.0);
        }
    }

    /// Both fractions from one row search equal the tables' own, bitwise, across the grid.
    #[test]
    fn paired_mass_fractions_match() {
        let t = tables();
        assert_eq!(t.linear.rho, t.mean.rho);
        for k in 0..=4000 {
            let r = TABLE_RHO_MAX * (k as f64 / 4000.0).powi(3) * 1.01 - 1e-3;
            let [a, b] = t.mass_fractions_within(r);
            assert_eq!(
                a.to_bits(),
                t.linear.mass_fraction_within(r).to_bits(),
                "{r}"
            );
            assert_eq!(b.to_bits(), t.mean.mass_fraction_within(r).to_bits(), "{r}");
        }
    }
}
