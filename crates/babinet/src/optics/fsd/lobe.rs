//! The FSD BSDF of one aperture: evaluation of the clamped diffracted term, exact importance
//! sampling, and the power bookkeeping (FSD §4.2 "clamped diffracted term", §5, Alg. 2–3).
//!
//! Departures from the paper (docs/fsd.md §5–7):
//! - **Central-lobe removal follows the beam.** ŵ(ξ) = (1 − χ_B(ξ))·|Σ_j ψ̄_j(ξ)|² with
//!   χ_B(ξ) = χ(kσξ) (Eq. 29's Gaussian at the beam's scale, equal to the paper's per-edge χ for
//!   an edge of the default tessellation length σ). The paper's per-edge χ(Ξ_j⁻ᵀξ) scales with
//!   each edge length and wipes out the pattern of short edges (design.md: a 64-gon keeps 10 % of
//!   the true intensity at 5°); this one leaves everything outside the beam's central lobe
//!   (> ~2° for σ = 25λ) intact whatever the tessellation.
//! - **Directions are direction sines** ξ = (ω·x̂, ω·ŷ), the exact Fourier variable of Eq. 1, so
//!   d²ξ = cos θ dω and f(ω) = ŵ(ξ)/P_Ā (no 1/cos θ: Eq. 38 and its pdf Eq. 40 lack the
//!   Jacobian). The pdf is a true density over solid angle: p_ω = p_ξ cos θ.
//! - **The sampler is the paper's edge-lobe mixture (Alg. 3) restricted to the horizon |ξ| < 1
//!   exactly** (per edge |ζ| < k e_j: a radial rescale of the table draw), plus a small
//!   defensive mixture (uniform disc; log-uniform radius down to the beam scale) that bounds the
//!   weight where the edge lobes are thin — short edges near the axis, zero lines of α₂ shifted
//!   by depth. Eq. 42's cross term is absent here because a_j, b_j are real (the depth phase
//!   enters through ξ_eff, see [`DiffractingEdge::field`]).

use super::aperture::Aperture;
use super::batch::EdgeBatch;
use super::complex::Complex;
use super::edge_field::{one_minus_cos_from_sin2, DiffractingEdge, SIGMA_ZETA};
use super::tables::{tables, LobeTable, TABLE_RHO_MAX};
use crate::math::isa::x86_64_v3_dispatch;
use crate::math::Distribution1D;
use glam::{DVec2, DVec3};
use std::cell::RefCell;
use std::f64::consts::{FRAC_1_PI, PI};

/// The ξ ↔ direction map, for reports (the CLI's JSON "direction_map").
pub const DIRECTION_MAP: &str = "sine";

/// Probability of the uniform-disc defensive component (bounds the weight by π·max ŵ/(ε P_Ā)).
pub const DEFENSIVE_UNIFORM: f64 = 0.02;
/// Probability of the log-uniform-radius defensive component on r ∈ [1/(kσ), 1].
pub const DEFENSIVE_LOG_RADIAL: f64 = 0.08;

/// Share of an edge's proposal weight moved to the log-radial component: 1 − e/σ, clamped.
///
/// The edge lobes remove each edge's own central lobe, |ξ| ≲ √3/(k e), while the target only
/// loses the beam's, |ξ| ≲ √3/(kσ); for e < σ the edge lobe misses the region between, where a
/// curve of short edges (a polygonal circle) puts most of its pattern. The log-radial component
/// (density ∝ 1/|ξ|² above 1/(kσ)) covers it; an edge of length σ keeps all its weight.
fn short_edge_transfer(length: f64, inv_sigma: f64) -> f64 {
    (1.0 - length * inv_sigma).clamp(0.0, 1.0)
}

/// Lobe shapes that proposal sides may share (`FsdLobe::new`): each new side is compared with
/// those found so far; the first that matches none once this many are taken ends the matching
/// and the rest keep their own geometry, so the Fig. 8 ring's 256 sides (two 128-gons) cost
/// ≤ 16 × 16 comparisons. (Matching the later sides against the full slots would merge a
/// polygon's late partners too, at 16 comparisons per side: ≈ +8 % on that ring's
/// construction, estimated.)
const SHAPE_SLOTS: usize = 16;
/// No shape slot (a component that keeps its own side's geometry).
const NO_SLOT: u8 = u8::MAX;
/// Relative difference (up to sign) of two sides' piece vectors e/n below which they share one
/// lobe shape. The pdf is the sampler's density whatever it is (both use the representative's
/// geometry); it only decides which sides propose with one shape, and a proposal 10⁻³ off in
/// width or direction is as good. f32 mesh corners round at ≈ 6·10⁻⁸ of their coordinates and
/// an edge vector, their difference, at up to twice that, relative to the edge: sides longer
/// than ≈ 10⁻⁴ of their coordinates match (a 1λ slit within ≈ 10³λ of the origin); shorter
/// ones may stay apart, which loses only the saving, not exactness.
const SHAPE_TOLERANCE: f64 = 1e-3;

/// Key of the fixed Cranley–Patterson rotations of [`FsdLobe::powers`].
const POWERS_SEED: u64 = 0x5EED_F5D0;

/// One sampling component: lobe `lobe` (0: (1−χ)α₁², 1: (1−χ)α₂²) of a proposal edge, drawn in
/// the geometry of proposal edge `edge`: the piece itself ([`NO_SLOT`]), or the first piece of
/// the side that represents its lobe shape (shape slot `slot`).
#[derive(Debug, Clone, Copy)]
struct Component {
    edge: u32,
    lobe: u8,
    slot: u8,
    /// 1/(tabulated mass fraction inside the horizon |ζ| < k e_j), e_j the geometry's.
    inv_horizon_fraction: f64,
    /// The geometry's length e_j (one square root per side for the weights and the pdf table).
    length: f64,
}

/// A sampled outgoing direction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FsdSample {
    /// World direction.
    pub direction: DVec3,
    /// Its direction sines on the screen.
    pub xi: DVec2,
    /// Density with respect to solid angle.
    pub pdf: f64,
    /// f·cos θ/pdf; its expectation is the diffracted albedo ∫ŵ d²ξ / P_Ā.
    pub weight: f64,
}

/// Power bookkeeping of one FSD interaction (scene units of the beam power, φ(0) = 1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FsdPowers {
    /// P_obstacle = P_Ā (Eq. 31).
    pub obstacle: f64,
    /// P_diffracted = ∫ ŵ d²ξ over |ξ| < 1, the power the FSD lobe carries.
    pub diffracted: f64,
    /// P_central = P_obstacle − P_diffracted: intercepted power not diffracted by the lobe.
    pub central: f64,
    /// Fraction of the intercepted power left to the surface material, max(0, 1 − P_d/P_Ā).
    pub surface_fraction: f64,
}

/// The FSD BSDF built from an aperture.
#[derive(Debug, Clone)]
pub struct FsdLobe {
    aperture: Aperture,
    k: f64,
    /// kσ/σ_ζ: χ_B(ξ) = exp(−|ξ|²(kσ)²/(2σ_ζ²)).
    chi_scale: f64,
    components: Vec<Component>,
    selection: Distribution1D,
    /// Σ_j P̂_j (Eq. 32) with the table's 𝔍_n, over the whole ζ-plane.
    edge_power_sum: f64,
    /// The evaluation edges as a struct of arrays for the vectorised field sum (batch.rs).
    batch: EdgeBatch,
    /// Per lobe shape (one geometry: the uniform pieces of a straight side, or the sides of a
    /// shape slot, [`SHAPE_SLOTS`]), what [`FsdLobe::pdf_sines`] needs:
    /// ζ = (ξ·z_x, ξ·z_y) and each lobe's weight in the density (Σ over its components of
    /// selection probability × Jacobian (k e)² ÷ mass inside the horizon; 0 without that lobe).
    pdf_edges: Vec<PdfEdge>,
    /// The construction's selection weights, kept only to recycle their vector.
    weights: Vec<f64>,
    /// The log-radial component's inner radius r_min and ln(1/r_min) (per pdf evaluation
    /// otherwise).
    log_radial: (f64, f64),
}

/// One lobe shape's terms of the mixture density (see `FsdLobe::pdf_edges`).
#[derive(Debug, Clone, Copy)]
struct PdfEdge {
    /// k·e_j and k·e_j·m̂_j: ζ = k (ξ·e, e ξ·m̂) (FSD Eq. 38's map Ξ_j⁻ᵀ).
    zeta_x: DVec2,
    zeta_y: DVec2,
    /// [linear, mean] lobe weights.
    weight: [f64; 2],
}

/// The vectors of dropped lobes, for the next constructions on the same thread: a render
/// builds about one lobe per sample, and each would otherwise allocate (and free) eight. Two
/// pools, each given one entry per aperture or lobe dropped and taken one per one built: the
/// aperture's edge vectors (aperture.rs) and the lobe's own.
#[derive(Debug, Default)]
struct Buffers {
    components: Vec<Component>,
    weights: Vec<f64>,
    pdf_edges: Vec<PdfEdge>,
    cdf: Vec<f64>,
    pmf: Vec<f64>,
    batch: Vec<f64>,
}

type EdgeVectors = (Vec<DiffractingEdge>, Vec<DiffractingEdge>);

/// Lobes alive at once per thread in a render: a light subpath's few, plus connections'.
const POOL_SIZE: usize = 8;

thread_local! {
    static LOBE_POOL: RefCell<Vec<Buffers>> = const { RefCell::new(Vec::new()) };
    static EDGE_POOL: RefCell<Vec<EdgeVectors>> = const { RefCell::new(Vec::new()) };
}

fn take<T: Default>(pool: &'static std::thread::LocalKey<RefCell<Vec<T>>>) -> T {
    pool.try_with(|p| p.try_borrow_mut().ok().and_then(|mut p| p.pop()))
        .ok()
        .flatten()
        .unwrap_or_default()
}

fn give<T>(pool: &'static std::thread::LocalKey<RefCell<Vec<T>>>, item: T) {
    // During thread teardown the pool may be gone: the vectors are then just freed.
    let _ = pool.try_with(|p| {
        if let Ok(mut p) = p.try_borrow_mut() {
            if p.len() < POOL_SIZE {
                p.push(item);
            }
        }
    });
}

/// Two empty edge vectors of a dropped [`Aperture`] (with their capacity), if the pool has any.
pub(super) fn recycled_edge_vectors() -> Option<EdgeVectors> {
    let (mut edges, mut proposal) = EDGE_POOL
        .try_with(|p| p.try_borrow_mut().ok().and_then(|mut p| p.pop()))
        .ok()
        .flatten()?;
    edges.clear();
    proposal.clear();
    Some((edges, proposal))
}

/// An aperture's edge vectors back to the pool (from `Aperture`'s drop).
pub(super) fn recycle_edge_vectors(v: EdgeVectors) {
    if v.0.capacity() > 0 || v.1.capacity() > 0 {
        give(&EDGE_POOL, v);
    }
}

impl Drop for FsdLobe {
    fn drop(&mut self) {
        // (The aperture returns its edge vectors itself.)
        let (cdf, pmf) = self.selection.take_storage();
        give(
            &LOBE_POOL,
            Buffers {
                components: std::mem::take(&mut self.components),
                weights: std::mem::take(&mut self.weights),
                pdf_edges: std::mem::take(&mut self.pdf_edges),
                cdf,
                pmf,
                batch: self.batch.take_storage(),
            },
        );
    }
}

fn table(lobe: u8) -> &'static LobeTable {
    let t = tables();
    if lobe == 0 {
        &t.linear
    } else {
        &t.mean
    }
}

impl FsdLobe {
    x86_64_v3_dispatch! {
        /// Builds the BSDF (Alg. 1 lines 14–16 and the sampling mixture). Panics if an edge is
        /// longer than the tables cover (TABLE_RHO_MAX/k = 318λ), which [`Aperture::build`]
        /// never produces.
        pub fn new(aperture: Aperture) -> FsdLobe {
            let k = aperture.params.wavenumber();
            let t = tables();
            let (j1, j2) = (t.linear.total(), t.mean.total());
            let inv_sigma = 1.0 / aperture.params.beam_sigma;
            let mut buffers: Buffers = take(&LOBE_POOL);
            let mut components = std::mem::take(&mut buffers.components);
            components.clear();
            // [uniform, log-radial, then per component its power inside the horizon]; rescaled and
            // split below (no second buffer: the transfer share is recomputed from the edge).
            let mut weights = std::mem::take(&mut buffers.weights);
            weights.clear();
            weights.extend([DEFENSIVE_UNIFORM, DEFENSIVE_LOG_RADIAL]);
            let mut edge_power_sum = 0.0;
            let (mut last_horizon, mut fractions, mut inverses) = (f64::NAN, [0.0; 2], [0.0; 2]);
            // The proposal uses the uniformly tessellated boundary (no folds: fold pairs cancel near
            // the axis and the defensive components cover them).
            // The uniform pieces of a straight side share their edge vector and normal
            // (aperture.rs), bitwise one geometry. Sides of one lobe
            // shape up to rounding and sign — piece vectors parallel and of one length, like the
            // two sides of a slit — share one representative's geometry (a shape slot), so the
            // density looks the shape up once: at the Fig. 8 double slit's hits 6.1 lookups per
            // pdf on average become 2. The lobes are even in ζₓ and ζ_y, so a side turned by
            // 180° proposes alike; the sampler and the pdf both use the representative's
            // geometry, so the pdf stays exactly the sampler's density.
            let mut shapes = [(DVec2::NAN, 0u32, 0.0f64); SHAPE_SLOTS];
            let mut n_shapes = 0;
            // Sides are matched against the shape slots up to the first one that finds neither
            // a shape nor a free slot; from there on (a polygonal curve's many directions) each
            // piece keeps its own geometry.
            let mut merging = true;
            let (mut last_edge, mut length, mut shape, mut slot) = (DVec2::NAN, 0.0, 0u32, NO_SLOT);
            for (j, e) in aperture.proposal_edges.iter().enumerate() {
                if e.edge != last_edge {
                    (last_edge, length, slot) = (e.edge, e.length(), NO_SLOT);
                    if merging {
                        let tol2 = SHAPE_TOLERANCE * SHAPE_TOLERANCE * length * length;
                        let same = |&(r, _, _): &(DVec2, u32, f64)| {
                            (e.edge - r).length_squared() <= tol2
                                || (e.edge + r).length_squared() <= tol2
                        };
                        if !tol2.is_finite() {
                            // (an infinite edge: the horizon check below refuses it)
                        } else if let Some(i) = shapes[..n_shapes].iter().position(same) {
                            (_, shape, length) = shapes[i];
                            slot = i as u8;
                        } else if n_shapes < SHAPE_SLOTS {
                            shapes[n_shapes] = (e.edge, j as u32, length);
                            (shape, slot) = (j as u32, n_shapes as u8);
                            n_shapes += 1;
                        } else {
                            merging = false;
                        }
                    }
                }
                // Outside a slot each piece keeps its own geometry (the pdf merges consecutive
                // pieces of bitwise one geometry: a side's).
                if slot == NO_SLOT {
                    shape = j as u32;
                }
                let horizon = k * length;
                assert!(
                    horizon <= TABLE_RHO_MAX,
                    "FSD edge of {} wavelengths exceeds the sampling tables",
                    e.length() / aperture.params.wavelength
                );
                let e2 = e.edge.length_squared();
                // FSD Eq. 32 (cross term exactly 0: a_j, b_j are real here).
                let p = [
                    e2 * (e.amp_a - e.amp_b).powi(2) * j1,
                    e2 * (0.5 * (e.amp_a + e.amp_b)).powi(2) * j2,
                ];
                edge_power_sum += p[0] + p[1];
                // The pieces of a uniformly tessellated edge share one length: look up once.
                if horizon != last_horizon {
                    (last_horizon, fractions) = (horizon, t.mass_fractions_within(horizon));
                    inverses = fractions.map(|f| 1.0 / f);
                }
                for (lobe, (&pw, &frac)) in p.iter().zip(&fractions).enumerate() {
                    if pw > 0.0 && frac > 0.0 {
                        components.push(Component {
                            edge: shape,
                            lobe: lobe as u8,
                            slot,
                            inv_horizon_fraction: inverses[lobe],
                            length,
                        });
                        // Select ∝ the power of the lobe inside the horizon.
                        weights.push(pw * frac);
                    }
                }
            }
            // Components of one geometry are mostly consecutive: the transfer share (a function of
            // the geometry's length) is recomputed only where it changes.
            let (mut last, mut share) = (u32::MAX, 0.0);
            let mut transfer = |c: &Component| {
                if c.edge != last {
                    last = c.edge;
                    share = short_edge_transfer(c.length, inv_sigma);
                }
                share
            };
            let lobe_total: f64 = weights[2..].iter().sum();
            let scale = (1.0 - DEFENSIVE_UNIFORM - DEFENSIVE_LOG_RADIAL) / lobe_total;
            weights[1] += scale
                * weights[2..]
                    .iter()
                    .zip(&components)
                    .map(|(w, c)| w * transfer(c))
                    .sum::<f64>();
            for (w, c) in weights[2..].iter_mut().zip(&components) {
                *w = *w * (1.0 - transfer(c)) * scale; // the former order of rounding
            }
            let selection = Distribution1D::new_in(
                &weights,
                std::mem::take(&mut buffers.cdf),
                std::mem::take(&mut buffers.pmf),
            )
            .expect("FSD aperture without diffracting power");
            let chi_scale = k * aperture.params.beam_sigma / SIGMA_ZETA;
            let batch = EdgeBatch::new_in(k, &aperture.edges, std::mem::take(&mut buffers.batch));
            let mut pdf_edges = std::mem::take(&mut buffers.pdf_edges);
            pdf_edges.clear();
            // One term per lobe shape: the sides of a shape slot (anywhere; bitwise one geometry,
            // the representative's), and consecutive pieces of bitwise one geometry (a side).
            let mut slot_terms = [usize::MAX; SHAPE_SLOTS];
            let (mut last, mut s, mut term) = (u32::MAX, 0.0, 0);
            for (c, comp) in components.iter().enumerate() {
                if comp.edge != last {
                    last = comp.edge;
                    let e = &aperture.proposal_edges[comp.edge as usize];
                    s = k * comp.length;
                    let (zeta_x, zeta_y) = (e.edge * k, e.normal * s);
                    let new = PdfEdge {
                        zeta_x,
                        zeta_y,
                        weight: [0.0; 2],
                    };
                    if let Some(t) = slot_terms.get_mut(comp.slot as usize) {
                        if *t == usize::MAX {
                            pdf_edges.push(new);
                            *t = pdf_edges.len() - 1;
                        }
                        term = *t;
                    } else {
                        let same = pdf_edges
                            .last()
                            .is_some_and(|p| p.zeta_x == zeta_x && p.zeta_y == zeta_y);
                        if !same {
                            pdf_edges.push(new);
                        }
                        term = pdf_edges.len() - 1;
                    }
                }
                if let Some(pe) = pdf_edges.get_mut(term) {
                    pe.weight[comp.lobe as usize] +=
                        selection.pmf(c + 2) * s * s * comp.inv_horizon_fraction;
                }
            }
            let r_min = (1.0 / (k * aperture.params.beam_sigma)).min(0.5);
            FsdLobe {
                log_radial: (r_min, (1.0 / r_min).ln()),
                batch,
                pdf_edges,
                weights,
                aperture,
                k,
                chi_scale,
                components,
                selection,
                edge_power_sum,
            }
        }
    }

    pub fn aperture(&self) -> &Aperture {
        &self.aperture
    }

    /// Σ_j P̂_j (FSD Eq. 32): the normaliser of the paper's proposal (not a physical power: it
    /// grows as the tessellation is refined).
    pub fn edge_power_sum(&self) -> f64 {
        self.edge_power_sum
    }

    /// The beam-scale central-lobe Gaussian χ_B(ξ).
    #[inline]
    pub fn central_lobe_chi(&self, xi: DVec2) -> f64 {
        (-0.5 * (self.chi_scale * self.chi_scale) * xi.length_squared()).exp()
    }

    /// ψ̄(ξ) = Σ_j ψ̄_j(ξ) at direction sines ξ (R = 1), with the beam-gradient correction faded
    /// in by 1 − χ_B (see [`DiffractingEdge::field`]).
    pub fn field(&self, xi: DVec2) -> Complex {
        let omc = one_minus_cos_from_sin2(xi.length_squared());
        let sigma = self.aperture.params.beam_sigma;
        let gw = (1.0 - self.central_lobe_chi(xi)) / (sigma * sigma);
        self.batch.field([xi.x, xi.y], omc, gw)
    }

    /// The clamped diffracted term ŵ(ξ) = (1 − χ_B(ξ))|ψ̄(ξ)|² (R = 1), 0 outside |ξ| < 1.
    pub fn clamped_intensity(&self, xi: DVec2) -> f64 {
        let s2 = xi.length_squared();
        if s2 >= 1.0 || s2 == 0.0 {
            return 0.0;
        }
        let one_minus_chi = -(-0.5 * self.chi_scale * self.chi_scale * s2).exp_m1();
        // Gradient correction faded in by 1 − χ_B (docs/fsd.md §4), weight w/σ².
        let sigma = self.aperture.params.beam_sigma;
        let omc = one_minus_cos_from_sin2(s2);
        let psi = self
            .batch
            .field([xi.x, xi.y], omc, one_minus_chi / (sigma * sigma));
        one_minus_chi * psi.norm_sqr()
    }

    /// ŵ(ξ)/P_Ā: the BSDF's value per unit area of the ξ-plane (the CLI's lobe image).
    pub fn normalised_intensity(&self, xi: DVec2) -> f64 {
        self.clamped_intensity(xi) / self.aperture.obstacle_power
    }

    /// Evaluates ŵ(ξ)/P_Ā on the N×N grid ξ = −T + (i+½)·2T/N, row-major with rows along y.
    pub fn intensity_grid(&self, extent: f64, n: usize) -> Vec<f64> {
        let mut out = vec![0.0; n.checked_mul(n).expect("grid size overflows usize")];
        self.intensity_grid_into(extent, n, &mut out);
        out
    }

    /// [`FsdLobe::intensity_grid`] into `out` (n² values, row-major).
    pub fn intensity_grid_into(&self, extent: f64, n: usize, out: &mut [f64]) {
        assert_eq!(out.len(), n * n, "grid buffer");
        let h = 2.0 * extent / n as f64;
        for (iy, row) in out.chunks_exact_mut(n).enumerate() {
            for (ix, v) in row.iter_mut().enumerate() {
                let xi = DVec2::new(
                    -extent + (ix as f64 + 0.5) * h,
                    -extent + (iy as f64 + 0.5) * h,
                );
                *v = self.normalised_intensity(xi);
            }
        }
    }

    /// BSDF value f(ω) = ŵ(ξ)/P_Ā for a world direction ω (the direction of incidence is
    /// implicit in the screen, FSD §5); 0 behind the screen.
    pub fn eval(&self, w: DVec3) -> f64 {
        let (xi, c) = self.aperture.frame.to_sines(w);
        if c <= 0.0 {
            return 0.0;
        }
        self.normalised_intensity(xi)
    }

    /// Density of [`FsdLobe::sample`] per unit area of the ξ-plane (|ξ| < 1).
    pub fn pdf_sines(&self, xi: DVec2) -> f64 {
        let s2 = xi.length_squared();
        if s2 >= 1.0 {
            return 0.0;
        }
        let mut p = self.selection.pmf(0) * FRAC_1_PI;
        let r = s2.sqrt();
        let (r_min, log_span) = self.log_radial;
        if r >= r_min {
            p += self.selection.pmf(1) / (2.0 * PI * r * r * log_span);
        }
        let t = tables();
        // An edge's two lobes share the tables' grid: ζ's cell is found once per edge.
        for e in &self.pdf_edges {
            let zeta = DVec2::new(xi.dot(e.zeta_x), xi.dot(e.zeta_y));
            if let Some(cell) = t.linear.cell_of(zeta) {
                p +=
                    e.weight[0] * t.linear.density_in(cell) + e.weight[1] * t.mean.density_in(cell);
            }
        }
        p
    }

    /// Solid-angle density of [`FsdLobe::sample`] for a world direction: p_ξ·cos θ.
    pub fn pdf(&self, w: DVec3) -> f64 {
        let (xi, c) = self.aperture.frame.to_sines(w);
        if c <= 0.0 {
            return 0.0;
        }
        self.pdf_sines(xi) * c
    }

    /// Importance-samples a direction (FSD Alg. 3, exact): component by the selection
    /// distribution, then the table draw restricted to the horizon, mapped to ξ by the
    /// component's Ξ_j (a rotation to (ê_j, m̂_j) and a scale 1/(k e_j): its side's, or its
    /// shape's representative's). `u` ∈ [0,1)³. `None` only for the measure-zero draw ξ = 0.
    pub fn sample(&self, u: [f64; 3]) -> Option<FsdSample> {
        let (c, _, u0) = self.selection.sample(u[0]);
        let xi = self.sample_component(c, [u0, u[1], u[2]]);
        let s2 = xi.length_squared();
        if s2 >= 1.0 || s2 == 0.0 {
            return None;
        }
        let pdf_xi = self.pdf_sines(xi);
        let cos = (1.0 - s2).sqrt();
        let f = self.normalised_intensity(xi);
        Some(FsdSample {
            direction: self.aperture.frame.from_sines(xi),
            xi,
            pdf: pdf_xi * cos,
            // f cos θ/p_ω = ŵ/(P_Ā p_ξ).
            weight: if pdf_xi > 0.0 { f / pdf_xi } else { 0.0 },
        })
    }

    /// Draws ξ from mixture component `c` (0: uniform disc, 1: log-uniform radius, 2..: edge
    /// lobes) with `u` ∈ [0,1)³.
    fn sample_component(&self, c: usize, u: [f64; 3]) -> DVec2 {
        match c {
            0 => u[0].sqrt() * DVec2::from_angle(2.0 * PI * u[1]),
            1 => {
                let r_min = self.log_radial.0;
                r_min * (1.0 / r_min).powf(u[0]) * DVec2::from_angle(2.0 * PI * u[1])
            }
            _ => {
                let comp = self.components[c - 2];
                let e = &self.aperture.proposal_edges[comp.edge as usize];
                // (`comp.length` is that geometry's e.length(), kept with the component.)
                let s = self.k * comp.length;
                let zeta = table(comp.lobe).sample(s, u);
                // ζ = k (ξ·e, e ξ·m̂) ⇒ ξ = (ζ_x ê + ζ_y m̂)/(k e).
                (zeta.x * e.edge / comp.length + zeta.y * e.normal) / s
            }
        }
    }

    /// Deterministic estimate of P_diffracted = ∫ŵ d²ξ by the mixture identity
    /// ∫ŵ = Σ_c π_c E_{q_c}[ŵ/q]: each component c gets max(1, ⌊nπ_c⌉) points of the R₃
    /// low-discrepancy sequence (Roberts 2018) in its own sampling space — stratified by
    /// component, so no lattice coordinate is reused after rescaling, each component's points
    /// rotated by a fixed hash (deterministic). Measured 0.3–2.2 % from quadrature at n = 4096
    /// on the validation apertures (tests/fsd_sampling.rs); cost n evaluations of ŵ and pdf.
    pub fn powers(&self, n: usize) -> FsdPowers {
        // g: the real root of x⁴ = x + 1; α_i = g^{−i}.
        const G: f64 = 1.220_744_084_605_759_5;
        let alpha = [1.0 / G, 1.0 / (G * G), 1.0 / (G * G * G)];
        let mut acc = 0.0;
        for c in 0..self.selection.len() {
            let pc = self.selection.pmf(c);
            if pc == 0.0 {
                continue;
            }
            let m = ((n as f64 * pc).round() as usize).max(1);
            // Cranley–Patterson rotation per component: components with few points must not
            // all see the same first lattice points.
            let shift = [0u64, 1, 2]
                .map(|d| crate::rng::to_unit_f64(crate::rng::hash3(POWERS_SEED, c as u64, d)));
            let mut sum = 0.0;
            for i in 0..m {
                let u = [0, 1, 2].map(|d| (shift[d] + alpha[d] * (i + 1) as f64).fract());
                let xi = self.sample_component(c, u);
                let s2 = xi.length_squared();
                if s2 < 1.0 && s2 > 0.0 {
                    let p = self.pdf_sines(xi);
                    if p > 0.0 {
                        sum += self.normalised_intensity(xi) / p;
                    }
                }
            }
            acc += pc * sum / m as f64;
        }
        let obstacle = self.aperture.obstacle_power;
        let diffracted = obstacle * acc;
        FsdPowers {
            obstacle,
            diffracted,
            central: obstacle - diffracted,
            surface_fraction: (1.0 - diffracted / obstacle).max(0.0),
        }
    }

    /// The paper's central-lobe power estimate (FSD Eq. 35) for comparison: 2π(3/(√2 k e_max))²
    /// |ψ̄(0)|² with ψ̄(0) from Eq. 34.
    pub fn paper_central_lobe_power(&self) -> f64 {
        let s = 3.0 / (std::f64::consts::SQRT_2 * self.k * self.aperture.max_edge_length());
        2.0 * PI * s * s * self.aperture.field_at_zero.powi(2)
    }

    /// 1 − cos θ helper for callers evaluating edge fields directly.
    pub fn one_minus_cos(xi: DVec2) -> f64 {
        one_minus_cos_from_sin2(xi.length_squared())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::optics::fsd::{Aperture, ApertureParams, CandidateTriangle, ScreenFrame};

    /// A screen with a 10λ slit 5λ from the hit (sheet to ±200λ).
    fn slit() -> FsdLobe {
        slit_in_rows(1)
    }

    /// A 10λ slit 5λ from the hit in a sheet of `rows` quads along y (sheet to ±200λ).
    fn slit_in_rows(rows: usize) -> FsdLobe {
        let m = 200.0;
        let quad = |x0: f64, x1: f64, y0: f64, y1: f64| {
            let c = [
                DVec3::new(x0, y0, 0.0),
                DVec3::new(x1, y0, 0.0),
                DVec3::new(x1, y1, 0.0),
                DVec3::new(x0, y1, 0.0),
            ];
            [[c[0], c[1], c[2]], [c[0], c[2], c[3]]].map(|v| CandidateTriangle {
                vertices: v,
                two_sided: true,
                rim: [false; 3],
            })
        };
        let row = |i: usize| -m + 2.0 * m * i as f64 / rows as f64;
        let tris: Vec<_> = (0..rows)
            .flat_map(|i| {
                let (y0, y1) = (row(i), row(i + 1));
                quad(-m, 5.0, y0, y1)
                    .into_iter()
                    .chain(quad(15.0, m, y0, y1))
            })
            .collect();
        let frame = ScreenFrame::new(DVec3::ZERO, DVec3::Z, DVec3::Y);
        FsdLobe::new(Aperture::build(frame, ApertureParams::new(1.0), &tris).unwrap())
    }

    /// The two sides of a slit are parallel, of one length and opposite: one lobe shape, so
    /// the density has one term — also where a tessellated wall splits each side at every row
    /// into dozens of runs. A 64-gon's many directions stop the matching after 16 shapes.
    /// (fsd_sampling.rs checks the density of such lobes against quadrature and χ².)
    #[test]
    fn parallel_equal_sides_share_one_shape() {
        for l in [slit(), slit_in_rows(50)] {
            let runs = l
                .aperture
                .proposal_edges
                .windows(2)
                .filter(|w| w[0].edge != w[1].edge)
                .count()
                + 1;
            assert_eq!(l.pdf_edges.len(), 1, "{runs} runs");
            let rep = l.components[0].edge;
            assert!(l.components.iter().all(|c| c.edge == rep && c.slot == 0));
        }
        assert!(slit_in_rows(50).aperture.proposal_edges.len() > 2 * SHAPE_SLOTS);
        let n = 64;
        let ring: Vec<_> = (0..n)
            .map(|i| {
                let a = std::f64::consts::TAU * i as f64 / n as f64;
                DVec3::new(10.0 * a.cos(), 10.0 * a.sin(), 0.0)
            })
            .collect();
        let mut tris = Vec::new();
        for i in 0..n {
            let (p, q) = (ring[i], ring[(i + 1) % n]);
            let far = |v: DVec3| v * 20.0;
            for t in [[p, far(p), far(q)], [p, far(q), q]] {
                tris.push(CandidateTriangle {
                    vertices: t,
                    two_sided: true,
                    rim: [false; 3],
                });
            }
        }
        let frame = ScreenFrame::new(DVec3::ZERO, DVec3::Z, DVec3::Y);
        let l = FsdLobe::new(Aperture::build(frame, ApertureParams::new(1.0), &tris).unwrap());
        // Its first 16 sides take the slots, the 17th finds none free and the matching stops
        // there (the partner of side i, i + 32, comes too late): every side keeps its own term.
        assert_eq!(l.pdf_edges.len(), n);
        assert!(l.components.iter().any(|c| c.slot == NO_SLOT));
    }

    #[test]
    fn finite_near_the_axis_and_zero_behind_the_screen() {
        let l = slit();
        let mut prev = f64::INFINITY;
        for i in 2..12 {
            let xi = DVec2::new(10f64.powi(-i), 0.0);
            let w = l.clamped_intensity(xi);
            assert!(w.is_finite() && w >= 0.0);
            // Inside the beam's central lobe the removal drives ŵ down with |ξ|.
            assert!(w <= prev * 1.0001, "ŵ({xi:?}) = {w} after {prev}");
            prev = w;
        }
        assert_eq!(l.clamped_intensity(DVec2::ZERO), 0.0);
        assert_eq!(l.eval(-DVec3::Z), 0.0);
        assert_eq!(l.pdf(-DVec3::Z), 0.0);
        assert_eq!(l.clamped_intensity(DVec2::new(0.8, 0.7)), 0.0, "evanescent");
        assert!(l.pdf_sines(DVec2::new(0.3, 0.1)) > 0.0);
        assert_eq!(
            l.aperture().diffracting_edge_count(),
            l.aperture().edges.len()
        );
    }

    #[test]
    fn grid_layout_rows_along_y() {
        let l = slit();
        let n = 8;
        let g = l.intensity_grid(0.2, n);
        assert_eq!(g.len(), n * n);
        let h = 0.4 / n as f64;
        let (ix, iy) = (6, 3);
        let xi = DVec2::new(-0.2 + (ix as f64 + 0.5) * h, -0.2 + (iy as f64 + 0.5) * h);
        assert_eq!(g[iy * n + ix], l.normalised_intensity(xi));
    }
}
