//! Aperture construction (FSD Alg. 1) from a given list of candidate triangles around a hit.
//!
//! Steps: cull back-facing triangles (two-sided sheets are kept whichever way wound); project
//! onto the virtual screen; weld vertices by position; boundary edges are the edges of exactly
//! one front-facing triangle; tessellate them to at most `max_edge_length`; a_j, b_j from the
//! Gaussian beam at the sub-vertices (Eq. 20, 24, depth phase per direction, see
//! [`DiffractingEdge::field`]); interior edges between front-facing triangles of different
//! slope become fold pairs (the depth phase is integrated per triangle); m̂ points away from
//! the edge's own triangle, which makes it independent of winding and right for open and closed
//! meshes alike. The obstacle power P_Ā (Eq. 31) and ψ̄(0) (Eq. 34) are accumulated over the
//! front-facing triangles, subdivided so the piecewise-linear beam is accurate (FSD
//! supplemental Fig. 3: edges ≤ σ).

use super::edge_field::DiffractingEdge;
use super::power::BeamPairs;
use super::screen::ScreenFrame;
use super::tables::TABLE_RHO_MAX;
use super::weld::{weld_into, WeldScratch};
use crate::math::isa::x86_64_v3_dispatch;
use glam::{DVec2, DVec3};
use std::f64::consts::PI;

/// Beam σ in wavelengths (FSD §6: "σ = 25λ"; amplitude profile exp(−|q|²/2σ²), design.md).
pub const DEFAULT_BEAM_SIGMA_WAVELENGTHS: f64 = 25.0;
/// Search radius in beam σ (FSD §6: 3σ = 75λ).
pub const DEFAULT_SEARCH_RADIUS_SIGMAS: f64 = 3.0;
/// Weld tolerance in wavelengths: far below any diffraction scale, far above f64 rounding.
pub const DEFAULT_WELD_TOLERANCE_WAVELENGTHS: f64 = 1e-3;
/// Default bound on the piecewise-linear beam's error along edges (absolute amplitude). Edges
/// ≤ σ (the paper's rule) err by up to σ²/8·φ''(0) = 1/8 = 12 % where they cross the beam
/// centre — 6.5 % L1 on a rotated cube (tests/fsd_thick.rs); 5·10⁻³ bisects there to ≈ 0.2σ.
pub const DEFAULT_PL_TOLERANCE: f64 = 5e-3;
/// Below this φ(t₀)·φ(t₁) a bisection midpoint's beam comes from its exp rather than from
/// √(φ₀φ₁) (the product keeps full precision above the smallest normal, 2.2·10⁻³⁰⁸).
const MIDPOINT_PRODUCT_MIN: f64 = 1e-300;
/// Bisection depth cap of the adaptive tessellation (2¹⁰ pieces per uniform piece).
const MAX_BISECTIONS: u32 = 10;
/// Relative margin of the analytic bound on |∂²φ/∂t²| along an edge over the rounding of the
/// sampled curvatures (a few ulps, ~10⁻¹⁵) in `push_boundary_edge`'s bisection.
const CURVATURE_BOUND_MARGIN: f64 = 1e-9;
/// Relative margin of the line-distance pre-test of `push_boundary_edge` over its rounding.
const LINE_REACH_MARGIN: f64 = 1e-6;
/// Relative margin on reach² below which an edge's end is surely within reach, whatever the
/// rounding (~10⁻¹⁶) of the exact segment distance (`segment_beyond_reach`).
const END_INSIDE_MARGIN: f64 = 1e-9;
/// Sub-edges whose beam amplitude is below this at both ends are dropped (intensity < 10⁻¹²
/// of the beam's peak: invisible next to any edge within the beam).
pub const AMPLITUDE_CUTOFF: f64 = 1e-6;
/// Screen distance (in σ) beyond which an edge cannot reach `AMPLITUDE_CUTOFF`:
/// exp(−r²/2) = 10⁻⁶ ⇒ r = √(2 ln 10⁶) ≈ 5.26. Such edges — the far border of a large wall
/// triangle, say — are skipped before tessellation, so a hit in the middle of a wall exits early.
pub const EDGE_REACH_SIGMAS: f64 = 5.257_1;

/// Closest distance from the screen origin (the hit point O) to the segment [a, b].
pub fn segment_distance_to_origin(a: DVec2, b: DVec2) -> f64 {
    let e = b - a;
    let len2 = e.length_squared();
    let t = if len2 > 0.0 {
        (-a.dot(e) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (a + e * t).length()
}

/// Interior edges whose two triangles' depth slopes differ by more than this are folds (kept
/// as edge pairs, see [`DiffractingEdge::fold`]); coplanar neighbours cancel exactly.
const FOLD_SLOPE_TOLERANCE: f64 = 1e-9;
/// Triangles whose projected doubled area is below this fraction of |e₁||e₂| are edge-on.
const EDGE_ON_SINE: f64 = 1e-9;

/// Parameters of one FSD aperture (lengths in scene units).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ApertureParams {
    pub wavelength: f64,
    /// Amplitude standard deviation σ of the Gaussian beam on the screen.
    pub beam_sigma: f64,
    /// Tessellation bound on boundary edges and on triangles for Eq. 31 (FSD §4.2: ≤ σ).
    pub max_edge_length: f64,
    pub weld_tolerance: f64,
    /// Edges are bisected until the piecewise-linear beam along them errs by at most this
    /// (absolute, φ(0) = 1); 0 disables it (uniform tessellation to `max_edge_length` only).
    pub pl_tolerance: f64,
}

impl ApertureParams {
    /// The paper's defaults for `wavelength`: σ = 25λ, edges ≤ σ.
    pub fn new(wavelength: f64) -> Self {
        let beam_sigma = DEFAULT_BEAM_SIGMA_WAVELENGTHS * wavelength;
        ApertureParams {
            wavelength,
            beam_sigma,
            max_edge_length: beam_sigma,
            weld_tolerance: DEFAULT_WELD_TOLERANCE_WAVELENGTHS * wavelength,
            pl_tolerance: DEFAULT_PL_TOLERANCE,
        }
    }

    pub fn wavenumber(&self) -> f64 {
        2.0 * PI / self.wavelength
    }

    /// Default search radius 3σ for the ball query.
    pub fn search_radius(&self) -> f64 {
        DEFAULT_SEARCH_RADIUS_SIGMAS * self.beam_sigma
    }

    /// Beam amplitude φ(q) = exp(−|q|²/(2σ²)) on the screen.
    #[inline]
    pub fn beam(&self, q: DVec2) -> f64 {
        (-q.length_squared() / (2.0 * self.beam_sigma * self.beam_sigma)).exp()
    }
}

/// A world-space triangle near the hit. `two_sided` marks open sheets (no inside), which
/// diffract whichever way they are wound; closed meshes cull back faces. `rim[k]` marks edge k
/// (corners k → k+1) as a cut made by the search region, not a real boundary: the mesh continues
/// across it with a front-facing triangle that lies outside the region. Alg. 1 as printed treats
/// such cuts as edges (a ring of fake edges at the search radius around every hit inside a
/// tessellated surface); with `rim` they are skipped, so the middle of a wall has no edge at all.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CandidateTriangle {
    pub vertices: [DVec3; 3],
    pub two_sided: bool,
    pub rim: [bool; 3],
}

impl CandidateTriangle {
    /// A triangle with no region cuts.
    pub fn new(vertices: [DVec3; 3], two_sided: bool) -> Self {
        CandidateTriangle {
            vertices,
            two_sided,
            rim: [false; 3],
        }
    }

    /// True if the triangle takes part in the aperture seen along `frame.z` (front-facing, or
    /// either side for open sheets; not edge-on).
    pub fn faces_beam(&self, frame: &ScreenFrame) -> bool {
        project_front_facing(frame, self).is_some()
    }
}

/// The constructed aperture: everything FSD evaluation and sampling need.
#[derive(Debug, Clone)]
pub struct Aperture {
    pub frame: ScreenFrame,
    pub params: ApertureParams,
    /// The diffracting edges for evaluation (adaptively tessellated, with fold pairs).
    pub edges: Vec<DiffractingEdge>,
    /// The boundary tessellated uniformly to ≤ `max_edge_length` (no bisection, no folds): the
    /// sampling mixture's edges. Pieces of ~σ match the beam-limited width of a long edge's
    /// pattern; the short bisected pieces would spread the proposal (their lobes are wider).
    pub proposal_edges: Vec<DiffractingEdge>,
    /// P_Ā, the beam power intercepted by the obstacle (FSD Eq. 31).
    pub obstacle_power: f64,
    /// ψ̄(0) with R = 1 (FSD Eq. 34); real because the depth phase is 1 at ξ = 0.
    pub field_at_zero: f64,
}

impl Drop for Aperture {
    fn drop(&mut self) {
        super::lobe::recycle_edge_vectors((
            std::mem::take(&mut self.edges),
            std::mem::take(&mut self.proposal_edges),
        ));
    }
}

/// A front-facing triangle projected on the screen.
#[derive(Debug, Clone, Copy)]
pub(super) struct ScreenTriangle {
    pub(super) q: [DVec2; 3],
    z: [f64; 3],
}

/// Inlined into the loop of [`Aperture::build_with`]: as a call, its 72-byte result went
/// through the stack in 8-byte stores read back as 16-byte loads (store-forwarding stalls,
/// ~15 % of the construction's own time on the Fig. 8 hit).
#[inline(always)]
pub(super) fn project_front_facing(
    frame: &ScreenFrame,
    t: &CandidateTriangle,
) -> Option<ScreenTriangle> {
    faces_front(frame, t).then(|| project_triangle(frame, t))
}

/// The facing test of [`project_front_facing`]: neither edge-on nor a back face.
#[inline]
fn faces_front(frame: &ScreenFrame, t: &CandidateTriangle) -> bool {
    FacingTest::new(t).faces_front(frame, t.two_sided)
}

/// The frame-independent part of [`faces_front`] for one candidate: its (unnormalised) normal
/// e₁ × e₂ and the edge-on bound on (n·ẑ)², kept with a topology so that re-projecting it for
/// another direction costs one dot product per candidate (bitwise the same decision).
#[derive(Debug, Clone, Copy)]
struct FacingTest {
    normal: DVec3,
    edge_on2: f64,
}

impl FacingTest {
    #[inline]
    fn new(t: &CandidateTriangle) -> Self {
        let (e1, e2) = (t.vertices[1] - t.vertices[0], t.vertices[2] - t.vertices[0]);
        // |n·ẑ| ≤ sin θ_edge-on·|e₁||e₂|, squared: no square roots (both sides are ≥ 0).
        let scale2 = e1.length_squared() * e2.length_squared();
        FacingTest {
            normal: e1.cross(e2),
            edge_on2: EDGE_ON_SINE * EDGE_ON_SINE * scale2,
        }
    }

    #[inline]
    fn faces_front(&self, frame: &ScreenFrame, two_sided: bool) -> bool {
        let facing = self.normal.dot(frame.z);
        if facing * facing <= self.edge_on2 || !facing.is_finite() {
            return false;
        }
        // Front-facing: the geometric normal faces the incoming ray (n·ẑ < 0).
        facing <= 0.0 || two_sided
    }
}

/// The triangle on the screen.
#[inline]
fn project_triangle(frame: &ScreenFrame, t: &CandidateTriangle) -> ScreenTriangle {
    // Corner by corner (`array::map` went through an unoptimised try-fold: ~8 % of a build).
    let (a, b, c) = (
        frame.project(t.vertices[0]),
        frame.project(t.vertices[1]),
        frame.project(t.vertices[2]),
    );
    ScreenTriangle {
        q: [a.0, b.0, c.0],
        z: [a.1, b.1, c.1],
    }
}

/// ∇z on the screen of the plane through the triangle's vertices.
fn depth_gradient(t: &ScreenTriangle) -> DVec2 {
    let d1 = t.q[1] - t.q[0];
    let d2 = t.q[2] - t.q[0];
    let det = d1.perp_dot(d2);
    let (z1, z2) = (t.z[1] - t.z[0], t.z[2] - t.z[0]);
    // Solve [d1ᵀ; d2ᵀ] g = (z1, z2) by Cramer's rule (one division per triangle).
    DVec2::new(z1 * d2.y - z2 * d1.y, d1.x * z2 - d2.x * z1) * (1.0 / det)
}

/// A front-facing triangle of the aperture: projected, welded, with its depth gradient.
#[derive(Debug, Clone, Copy)]
struct FrontTriangle {
    st: ScreenTriangle,
    ids: [u32; 3],
    rim: [bool; 3],
    gradient: DVec2,
    /// Counter-clockwise on the screen (the orientation the edge-use counts were made with).
    ccw: bool,
}

/// The uses of one welded edge by front-facing triangles (Alg. 1 line 10); uses are
/// (triangle << 2 | local edge).
#[derive(Debug, Clone, Copy)]
struct EdgeUses {
    key: u64,
    /// The first use (lowest triangle): the edge is integrated as that triangle runs it.
    first: u64,
    /// The first two uses that are not region cuts.
    real: [u64; 2],
    /// Orientation count: Σ ±1 over all uses (region cuts included).
    net: i32,
    /// Number of uses that are not region cuts.
    count: u32,
}

/// Reusable intermediates of [`Aperture::build_with`] (capacity kept between calls; the
/// aperture's own edge lists are allocated per call, since the lobe keeps them).
#[derive(Debug, Default, Clone)]
pub struct ApertureScratch {
    /// The front-facing candidates' corners, and their welded ids.
    points: Vec<DVec3>,
    welded: Vec<u32>,
    weld: WeldScratch,
    front: Vec<FrontTriangle>,
    /// Per welded edge, its uses (see `build_with`), and the hash table over them.
    uses: Vec<EdgeUses>,
    edge_table: Vec<u32>,
    /// (triangle << 2 | local edge) of the boundary edges and of the fold sides.
    boundary: Vec<u64>,
    folds: Vec<u64>,
    /// (first use as triangle << 2 | local edge, net orientation count) of edges with net ≠ 0.
    net_edges: Vec<(u64, i32)>,
    /// The two uses of every welded edge used exactly twice (fold candidates: whether they fold
    /// depends on the direction).
    pairs: Vec<(u64, u64)>,
    /// The net edges as positive-count directed segments linked into collinear runs, per welded
    /// id the first run starting there, and per run the next one with the same start; the runs
    /// they form (the obstacle integrals of `finish`). Topology: linked once per candidate set,
    /// in world space, where collinearity does not depend on the frame.
    runs: Vec<Run>,
    run_start: Vec<u32>,
    run_order: Vec<u32>,
    run_heads: Vec<RunHead>,
    /// Per front triangle, its candidate's index.
    front_source: Vec<u32>,
    /// Per candidate, its facing test; the front triangles' distinct corner positions (bitwise),
    /// per front triangle the index of each corner among them, and their projections (one per
    /// position, not one per corner, in [`reproject`]).
    facing: Vec<FacingTest>,
    positions: Vec<DVec3>,
    corner_position: Vec<[u32; 3]>,
    projected: Vec<(DVec2, f64)>,
    position_of_id: Vec<u32>,
    /// Whether `positions` and `corner_position` are this topology's (built on its first reuse:
    /// a region rebuilt at every hit never needs them).
    positions_ready: bool,
    /// The runs' obstacle integrals and orientation counts, in run order.
    beam_pairs: BeamPairs,
    counts: Vec<u32>,
    vertex_beam: VertexBeam,
    /// The candidates the topology above (weld, front set, uses) was built from, the weld
    /// tolerance it used, and per candidate its front index (`NOT_FRONT`: culled,
    /// `COLLAPSED`: front-facing but degenerate after welding); `topology` is false until a
    /// build completes it. [`Aperture::build_reusing`] keeps it while they are unchanged.
    last: Vec<CandidateTriangle>,
    last_weld_tolerance: f64,
    front_of: Vec<u32>,
    topology: bool,
    stack: Vec<Interval>,
    /// The aperture's edge lists, built here and copied out at their exact length.
    edges: Vec<DiffractingEdge>,
    proposal_edges: Vec<DiffractingEdge>,
}

impl ApertureScratch {
    /// Is this scratch's topology the one of exactly these candidates (so that
    /// [`Aperture::build_reusing`] can keep it, facing permitting)?
    pub fn holds(&self, triangles: &[CandidateTriangle]) -> bool {
        self.topology && same_candidates(&self.last, triangles)
    }

    /// Whether the last build completed its topology (of the candidates it was given).
    pub(crate) fn topology_complete(&self) -> bool {
        self.topology
    }

    /// The obstacle Ā of the last [`Aperture::build_with`] on its screen: the corners of every
    /// front-facing triangle (welded, non-degenerate). Valid until the next build with this
    /// scratch, whatever that build returned (it is complete before any early return).
    pub fn obstacle_triangles(&self) -> impl ExactSizeIterator<Item = [DVec2; 3]> + '_ {
        self.front.iter().map(|f| f.st.q)
    }

    /// The edges of the last build's obstacle across which its coverage changes: those with a
    /// nonzero net orientation count (region cuts included). Across every other edge the
    /// triangles on both sides cancel, so the coverage count is the same on both sides and
    /// the uncovered set (the opening 𝒜⊥) is bounded by these segments alone.
    pub fn obstacle_transitions(&self) -> impl Iterator<Item = (DVec2, DVec2)> + '_ {
        self.net_edges.iter().map(|&(tl, _)| {
            let q = &self.front[(tl >> 2) as usize].st.q;
            let l = (tl & 3) as usize;
            (q[l], q[(l + 1) % 3])
        })
    }
}

/// A net edge as a directed segment p → q (welded ids `from` → `to`, world positions `p`, `q`
/// of the corners `p_corner`, `q_corner` as (front triangle << 2 | corner)) of positive
/// orientation count, and the edge that continues it on the same line with the same count
/// (`NO_RUN`: none; `continues`: this one continues another).
#[derive(Debug, Clone, Copy)]
struct Run {
    from: u32,
    to: u32,
    p: DVec3,
    q: DVec3,
    p_corner: u64,
    q_corner: u64,
    count: u32,
    next: u32,
    continues: bool,
}

/// A maximal collinear run of net edges: its first edge's start and its last edge's end (as
/// (front triangle << 2 | corner)) and its orientation count. The obstacle integrals of
/// `finish` take one window per run from the screen positions of these corners.
#[derive(Debug, Clone, Copy)]
struct RunHead {
    from: u64,
    to: u64,
    count: u32,
}

const NO_RUN: u32 = u32::MAX;
/// Largest |sin| of the turn between two net edges merged into one run of the obstacle integrals.
const COLLINEAR_SINE: f64 = 1e-12;

/// A piece of an edge being tessellated: parameters, beam amplitude and |∂²φ/∂t²| at its ends.
#[derive(Debug, Clone, Copy)]
pub(super) struct Interval {
    t: [f64; 2],
    phi: [f64; 2],
    curvature: [f64; 2],
    depth: u32,
}

/// The beam amplitude at welded vertices already evaluated in this `finish` (an entry holds
/// when its stamp is the current one and its screen position is bitwise the asked one): a
/// polygon's corner ends two boundary edges, and its exp is paid once.
#[derive(Debug, Default, Clone)]
struct VertexBeam {
    entries: Vec<(u32, DVec2, f64)>,
    stamp: u32,
}

impl VertexBeam {
    /// Invalidates every entry and makes room for `n` welded ids.
    fn start(&mut self, n: usize) {
        if self.entries.len() < n {
            self.entries.resize(n, (0, DVec2::ZERO, 0.0));
        }
        self.stamp = self.stamp.wrapping_add(1);
        if self.stamp == 0 {
            self.entries.fill((0, DVec2::ZERO, 0.0));
            self.stamp = 1;
        }
    }

    /// φ(q) at welded vertex `id`.
    #[inline]
    fn at(&mut self, constants: &EdgeConstants, id: u32, q: DVec2) -> f64 {
        let e = &mut self.entries[id as usize];
        if e.0 == self.stamp && e.1.x.to_bits() == q.x.to_bits() && e.1.y.to_bits() == q.y.to_bits()
        {
            return e.2;
        }
        let phi = constants.beam(q);
        *e = (self.stamp, q, phi);
        phi
    }
}

/// The segment qa → qa + e (|e|² = `len2` > 0) is at least as far from O as its line,
/// |qa × e|/|e|: is that beyond `reach`? Squared, so most far edges leave without a square root
/// or a division. The margin keeps the test conservative (the rounding of the cross product
/// and the squares is ≲ 10⁻¹⁰ relative even 10⁶σ from O), so the edges kept by the exact
/// segment test after it are exactly those within reach.
#[inline]
fn beyond_line_reach(qa: DVec2, e: DVec2, len2: f64, reach: f64) -> bool {
    let (c, r) = (qa.perp_dot(e), reach * (1.0 + LINE_REACH_MARGIN));
    c * c > r * r * len2
}

/// `segment_distance_to_origin(qa, qb) > reach`, without its division and square root where an
/// end is well within reach (then the segment is, and the exact test agrees: its rounding is
/// ~10⁻¹⁶ relative, the margin 10⁻⁹) — most edges of an aperture inside the beam.
#[inline]
fn segment_beyond_reach(qa: DVec2, qb: DVec2, reach: f64) -> bool {
    let inside2 = reach * reach * (1.0 - END_INSIDE_MARGIN);
    qa.length_squared() > inside2
        && qb.length_squared() > inside2
        && segment_distance_to_origin(qa, qb) > reach
}

/// Share of the sampling tables' reach a tessellation piece may use: pieces of exactly
/// TABLE_RHO_MAX/k (σ beyond 318λ) came out a few ulps longer after the grid's divisions and
/// failed `FsdLobe::new`'s check.
const TABLE_REACH_SHARE: f64 = 1.0 - 1e-9;

/// What every boundary edge of one construction shares, computed once per `finish` (each was a
/// division per edge, several on the chain to its first piece).
#[derive(Debug, Clone, Copy)]
struct EdgeConstants {
    /// Longest uniform piece: the configured length, capped by the sampling tables' reach
    /// (TABLE_RHO_MAX/k = 318λ).
    max_len: f64,
    sigma2: f64,
    /// 1/σ⁴ (curvatures are only compared) and 1/(2σ²) (the beam's exponent).
    inv_sigma4: f64,
    inv_2s2: f64,
    /// The analytic curvature bound's unit, (1 + margin)/σ².
    unit_bound: f64,
}

impl EdgeConstants {
    fn new(params: &ApertureParams) -> Self {
        let sigma2 = params.beam_sigma * params.beam_sigma;
        EdgeConstants {
            max_len: params
                .max_edge_length
                .min(TABLE_RHO_MAX / params.wavenumber() * TABLE_REACH_SHARE),
            sigma2,
            inv_sigma4: 1.0 / (sigma2 * sigma2),
            inv_2s2: 0.5 / sigma2,
            unit_bound: (1.0 + CURVATURE_BOUND_MARGIN) / sigma2,
        }
    }

    /// φ(q) = exp(−|q|²/2σ²) (within an ulp or two of [`ApertureParams::beam`]).
    #[inline]
    fn beam(&self, q: DVec2) -> f64 {
        (-q.length_squared() * self.inv_2s2).exp()
    }
}

/// Appends the tessellated sub-edges of a boundary edge (qa→qb of triangle `t`, third vertex qc;
/// welded ids `ends`).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn push_boundary_edge(
    params: &ApertureParams,
    constants: &EdgeConstants,
    t: &ScreenTriangle,
    i: usize,
    ends: [u32; 2],
    gradient: DVec2,
    fold: bool,
    edges: &mut Vec<DiffractingEdge>,
    proposal: &mut Vec<DiffractingEdge>,
    stack: &mut Vec<Interval>,
    vertex_beam: &mut VertexBeam,
) {
    let (ia, ib, ic) = (i, (i + 1) % 3, (i + 2) % 3);
    let (qa, qb) = (t.q[ia], t.q[ib]);
    let e = qb - qa;
    let len2 = e.length_squared();
    let reach = EDGE_REACH_SIGMAS * params.beam_sigma;
    if len2 == 0.0 || beyond_line_reach(qa, e, len2, reach) || segment_beyond_reach(qa, qb, reach) {
        return;
    }
    let len = len2.sqrt(); // = e.length()
    let inv_len = 1.0 / len;
    let mut normal = e.perp() * inv_len;
    if normal.dot(t.q[ic] - qa) > 0.0 {
        normal = -normal; // out of the obstacle: away from the triangle's own interior.
    }
    // The sampling tables cover edges up to TABLE_RHO_MAX/k (318λ): never tessellate coarser.
    let EdgeConstants {
        max_len,
        sigma2,
        inv_sigma4,
        unit_bound,
        ..
    } = *constants;
    let n = (len / max_len).ceil().max(1.0) as usize;
    let dir = e * inv_len;
    // One exp and one curvature per tessellation point: both are carried with the interval
    // ends (the bisection used to re-evaluate the beam five times per interval, and the
    // curvature at both ends of every interval).
    // |∂²φ/∂t²| along the edge: φ(q)·|(ê·q)² − σ²|/σ⁴.

    // Along the line at distance d from O, |∂²φ/∂t²| = φ(d)·e^{−s²/2σ²}|s² − σ²|/σ⁴ ≤ φ(d)/σ²
    // (s = ê·q; the maximum is at the foot s = 0). A piece whose PL error bound h²/8 stays
    // below `pl_tolerance` with this bound is split by no sampled curvature either, so its
    // midpoint beam is not evaluated: the same decisions (rounding is monotonic and the bound
    // carries a margin far above the few ulps of the sampled values), one exp per edge instead
    // of one per final piece — none where φ(d) ≤ 1 already rules out every split (short edges).
    let h0 = len / n as f64;
    let curvature_bound = if h0 * h0 / 8.0 * unit_bound <= params.pl_tolerance {
        unit_bound
    } else {
        let d = qa.perp_dot(dir);
        (-d * d * constants.inv_2s2).exp() * unit_bound
    };
    let point = |t: f64| {
        let q = qa + e * t;
        let phi = constants.beam(q);
        (
            phi,
            phi * ((dir.dot(q)).powi(2) - sigma2).abs() * inv_sigma4,
        )
    };
    // Uniform pieces ≤ max_len, then bisection until the PL interpolation error of the beam,
    // h²/8·max|φ''| (sampled at the ends and the middle), is below `pl_tolerance`.
    let piece = |t0: f64, t1: f64, amp_a: f64, amp_b: f64| {
        let (a, b) = (qa + e * t0, qa + e * t1);
        DiffractingEdge {
            mid: (a + b) * 0.5,
            edge: b - a,
            normal,
            amp_a,
            amp_b,
            depth_mid: t.z[ia] + (t.z[ib] - t.z[ia]) * 0.5 * (t0 + t1),
            depth_gradient: gradient,
            fold,
        }
    };
    // Only uniform pieces that meet the disc |q| ≤ reach can keep a sub-piece: outside it
    // φ < AMPLITUDE_CUTOFF (EDGE_REACH_SIGMAS), and a (sub-)piece is kept only where an end
    // reaches the cutoff. The grid t = s/n stays the whole edge's, so the pieces kept are
    // bitwise those of the whole edge — a wall's 800σ-long border costs the dozen pieces near O,
    // not 800 exps. The disc holds t ∈ [t_f − w, t_f + w] (t_f the foot of O, w the half chord);
    // piece s spans [s/n, (s+1)/n]; one piece of padding each side covers the rounding. Edges
    // no longer than the disc's diameter and a few pieces (most) skip the clip: it would keep
    // all or nearly all.
    let (s_lo, s_hi) = if len <= 2.0 * reach + 4.0 * max_len {
        (0, n - 1)
    } else {
        let foot = -qa.dot(e) / (len * len);
        let d = qa.perp_dot(dir);
        let r = reach * (1.0 + LINE_REACH_MARGIN);
        let w = (r * r - d * d).max(0.0).sqrt() / len;
        let last = (n - 1) as f64;
        let lo = ((foot - w) * n as f64).floor() - 2.0;
        let hi = ((foot + w) * n as f64).floor() + 1.0;
        (lo.clamp(0.0, last) as usize, hi.clamp(0.0, last) as usize)
    };
    // The edge's own corners from the vertex cache: the beam at qb itself (not at qa + e·1,
    // which may round differently), at qa bitwise as point(0).
    let mut corner = |id: u32, q: DVec2| {
        let phi = vertex_beam.at(constants, id, q);
        (
            phi,
            phi * ((dir.dot(q)).powi(2) - sigma2).abs() * inv_sigma4,
        )
    };
    stack.clear();
    let mut t1 = (s_hi + 1) as f64 / n as f64;
    let (mut phi1, mut c1) = if s_hi + 1 == n {
        corner(ends[1], qb)
    } else {
        point(t1)
    };
    for s in (s_lo..=s_hi).rev() {
        let t0 = s as f64 / n as f64;
        let (phi0, c0) = if s == 0 {
            corner(ends[0], qa)
        } else {
            point(t0)
        };
        stack.push(Interval {
            t: [t0, t1],
            phi: [phi0, phi1],
            curvature: [c0, c1],
            depth: 0,
        });
        (t1, phi1, c1) = (t0, phi0, c0);
    }
    if !fold {
        // One edge vector for all uniform pieces (e/n, not each piece's b − a, which differ in
        // their last bits): the pieces' sampling lobes are then bitwise one shape, and
        // `FsdLobe::new` merges their terms of the mixture density (one table lookup per
        // straight side instead of one per piece). The sampler and its pdf both use this vector.
        let shared = e / n as f64;
        for v in stack.iter().rev() {
            if v.phi[0] >= AMPLITUDE_CUTOFF || v.phi[1] >= AMPLITUDE_CUTOFF {
                proposal.push(DiffractingEdge {
                    edge: shared,
                    ..piece(v.t[0], v.t[1], v.phi[0], v.phi[1])
                });
            }
        }
    }
    // Depth first, left to right (the former stack order): a split goes on with its left half
    // in registers and stacks only the right one (pushing both and popping the left at once
    // read it back through a store-forwarding stall). Maxima by comparisons: the same decisions
    // as f64::max (rounding is monotonic; a NaN compares false as max ignores it), without its
    // NaN handling.
    let split_test = params.pl_tolerance > 0.0;
    // Midpoints without an exp: ln φ is quadratic along the edge with leading coefficient
    // −|e|²/2σ² (in t), so φ(t_m) = √(φ(t₀)φ(t₁))·e^{h²/8σ²} for a piece of length h; every
    // piece of bisection depth k has h = h₀/2ᵏ, and e^{h²/8σ²} at depth k + 1 is the fourth
    // root of the one at depth k (two square roots). Equal to the direct exp to a few ulps;
    // where √(φ₀φ₁) would lose precision (the product near underflow) the exp is used.
    let mut growth = [0.0f64; MAX_BISECTIONS as usize + 1];
    let mut midpoint = |tm: f64, pa: f64, pb: f64, depth: u32| {
        let prod = pa * pb;
        if prod < MIDPOINT_PRODUCT_MIN {
            return point(tm);
        }
        let d = depth as usize;
        if growth[d] == 0.0 {
            growth[d] = if d == 0 {
                (h0 * h0 / (8.0 * sigma2)).exp()
            } else {
                growth[d - 1].sqrt().sqrt()
            };
        }
        let phi = prod.sqrt() * growth[d];
        let q = qa + e * tm;
        (
            phi,
            phi * ((dir.dot(q)).powi(2) - sigma2).abs() * inv_sigma4,
        )
    };
    while let Some(mut v) = stack.pop() {
        loop {
            let ([t0, t1], [pa, pb]) = (v.t, v.phi);
            let h = (t1 - t0) * len;
            let h2_8 = h * h / 8.0;
            if split_test
                && v.depth < MAX_BISECTIONS
                && h2_8 * curvature_bound > params.pl_tolerance
            {
                let tm = 0.5 * (t0 + t1);
                let (pm, cm) = midpoint(tm, pa, pb, v.depth);
                let [ca, cb] = v.curvature;
                let tol = params.pl_tolerance;
                if h2_8 * ca > tol || h2_8 * cb > tol || h2_8 * cm > tol {
                    stack.push(Interval {
                        t: [tm, t1],
                        phi: [pm, pb],
                        curvature: [cm, cb],
                        depth: v.depth + 1,
                    });
                    v = Interval {
                        t: [t0, tm],
                        phi: [pa, pm],
                        curvature: [ca, cm],
                        depth: v.depth + 1,
                    };
                    continue;
                }
            }
            if pa >= AMPLITUDE_CUTOFF || pb >= AMPLITUDE_CUTOFF {
                edges.push(piece(t0, t1, pa, pb));
            }
            break;
        }
    }
}

impl Aperture {
    /// FSD Alg. 1 over the given candidates. Returns `None` when no diffracting edge is found.
    /// Allocates its intermediates; [`Aperture::build_with`] reuses them.
    pub fn build(
        frame: ScreenFrame,
        params: ApertureParams,
        triangles: &[CandidateTriangle],
    ) -> Option<Aperture> {
        Self::build_with(frame, params, triangles, &mut ApertureScratch::default())
    }

    x86_64_v3_dispatch! {
        /// [`Aperture::build`] with reusable intermediates (bitwise the same result). `None` exactly
        /// when no boundary edge reaches the beam (folds alone do not diffract); that is decided
        /// before the obstacle integrals, so a region without edges costs the projection, the weld
        /// and one sort.
        pub fn build_with(
            frame: ScreenFrame,
            params: ApertureParams,
            triangles: &[CandidateTriangle],
            scratch: &mut ApertureScratch,
        ) -> Option<Aperture> {
            check_params(&params);
            build_topology(&frame, &params, triangles, scratch);
            finish(frame, params, scratch)
        }
    }

    /// [`Aperture::build_with`] that keeps the last build's topology — the weld, the front set
    /// and the edge uses, a third of a construction at a Fig. 8 hit — when `triangles` are
    /// bitwise the candidates it was built from, the weld tolerance is the same, and every
    /// candidate has the same facing and screen orientation for this frame (checked by the
    /// projection, which runs anyway). Consecutive hits of a render on one screen region
    /// qualify. Bitwise the same result as `build_with` (tests/fsd_reuse.rs).
    pub fn build_reusing(
        frame: ScreenFrame,
        params: ApertureParams,
        triangles: &[CandidateTriangle],
        scratch: &mut ApertureScratch,
    ) -> Option<Aperture> {
        let holds = scratch.holds(triangles);
        Self::build_keeping(frame, params, triangles, scratch, holds)
    }

    x86_64_v3_dispatch! {
        /// [`Aperture::build_reusing`] where the caller has just checked
        /// `holds = scratch.holds(triangles)`.
        pub(crate) fn build_keeping(
            frame: ScreenFrame,
            params: ApertureParams,
            triangles: &[CandidateTriangle],
            scratch: &mut ApertureScratch,
            holds: bool,
        ) -> Option<Aperture> {
            check_params(&params);
            debug_assert_eq!(holds, scratch.holds(triangles));
            if !(holds
                && scratch.last_weld_tolerance.to_bits() == params.weld_tolerance.to_bits()
                && reproject(&frame, triangles, scratch))
            {
                build_topology(&frame, &params, triangles, scratch);
            }
            finish(frame, params, scratch)
        }
    }

    /// Number of diffracting boundary (sub-)edges, fold sides excluded.
    pub fn diffracting_edge_count(&self) -> usize {
        self.edges.iter().filter(|e| !e.fold).count()
    }

    /// Longest diffracting (sub-)edge, e_max of FSD Eq. 35 (folds excluded).
    pub fn max_edge_length(&self) -> f64 {
        self.edges
            .iter()
            .filter(|e| !e.fold)
            .map(|e| e.length())
            .fold(0.0, f64::max)
    }

    /// ψ̄(ξ) = Σ_j ψ̄_j(ξ) (FSD Eq. 22–23, R = 1) for direction sines |ξ| < 1, with the
    /// beam-gradient correction faded in by `gradient_fade` ∈ [0, 1] (0: the paper's Eq. 23).
    /// Scalar reference sum over `edges`; [`super::FsdLobe`] evaluates the same sum vectorised
    /// (`batch::EdgeBatch`, equal to rounding).
    pub fn field(&self, xi: DVec2, gradient_fade: f64) -> super::Complex {
        let k = self.params.wavenumber();
        let omc = super::edge_field::one_minus_cos_from_sin2(xi.length_squared());
        let gw = gradient_fade / (self.params.beam_sigma * self.params.beam_sigma);
        let mut acc = super::Complex::ZERO;
        for e in &self.edges {
            acc += e.field(k, xi, omc, gw);
        }
        acc
    }
}

fn check_params(params: &ApertureParams) {
    assert!(
        params.wavelength > 0.0
            && params.beam_sigma > 0.0
            && params.max_edge_length > 0.0
            && params.weld_tolerance > 0.0
            && params.pl_tolerance >= 0.0,
        "invalid FSD aperture parameters {params:?}"
    );
}

/// Candidate index not front-facing / front-facing but collapsed by the weld (`front_of`).
const NOT_FRONT: u32 = u32::MAX;
const COLLAPSED: u32 = u32::MAX - 1;

/// Bitwise equality of two candidate lists (−0 ≠ +0: the weld hashes bits).
fn same_candidates(a: &[CandidateTriangle], b: &[CandidateTriangle]) -> bool {
    a.len() == b.len()
        && a.iter().zip(b).all(|(x, y)| {
            x.two_sided == y.two_sided
                && x.rim == y.rim
                && x.vertices
                    .iter()
                    .zip(&y.vertices)
                    .all(|(p, q)| p.to_array().map(f64::to_bits) == q.to_array().map(f64::to_bits))
        })
}

/// The front triangles' distinct corner positions (`ApertureScratch::positions`): a welded id's
/// first position, and any corner of it that differs in a bit (welded within the tolerance) gets
/// its own; per front triangle the index of each corner's.
fn build_positions(triangles: &[CandidateTriangle], s: &mut ApertureScratch) {
    let ApertureScratch {
        front,
        front_source,
        welded,
        positions,
        corner_position,
        position_of_id,
        positions_ready,
        ..
    } = s;
    positions.clear();
    corner_position.clear();
    position_of_id.clear();
    position_of_id.resize(
        welded.iter().map(|&i| i as usize + 1).max().unwrap_or(0),
        u32::MAX,
    );
    let bits = |v: DVec3| v.to_array().map(f64::to_bits);
    for (f, &src) in front.iter().zip(front_source.iter()) {
        let world = &triangles[src as usize].vertices;
        let mut corners = [0u32; 3];
        for (k, out) in corners.iter_mut().enumerate() {
            let (id, p) = (f.ids[k] as usize, world[k]);
            let known = position_of_id[id];
            *out = if known != u32::MAX && bits(positions[known as usize]) == bits(p) {
                known
            } else {
                positions.push(p);
                let new = (positions.len() - 1) as u32;
                if known == u32::MAX {
                    position_of_id[id] = new;
                }
                new
            };
        }
        corner_position.push(corners);
    }
    *positions_ready = true;
}

/// Re-projects the kept topology's candidates onto `frame`: `false` (topology to rebuild) as
/// soon as one changes facing or a front one changes orientation on the screen. Bitwise what
/// [`project_front_facing`] gives: the same operations on the same corners, each distinct
/// position projected once.
#[inline(always)]
fn reproject(
    frame: &ScreenFrame,
    triangles: &[CandidateTriangle],
    s: &mut ApertureScratch,
) -> bool {
    if !s.positions_ready {
        build_positions(triangles, s);
    }
    s.projected.clear();
    s.projected
        .extend(s.positions.iter().map(|&p| frame.project(p)));
    for ((t, &fi), facing) in triangles.iter().zip(&s.front_of).zip(&s.facing) {
        match (facing.faces_front(frame, t.two_sided), fi) {
            (false, NOT_FRONT) => {}
            (true, COLLAPSED) => {}
            (true, fi) if fi < COLLAPSED => {
                let c = s.corner_position[fi as usize];
                let [a, b, d] = c.map(|k| s.projected[k as usize]);
                let st = ScreenTriangle {
                    q: [a.0, b.0, d.0],
                    z: [a.1, b.1, d.1],
                };
                let f = &mut s.front[fi as usize];
                if f.ccw != is_ccw(&st) {
                    return false;
                }
                f.st = st;
                f.gradient = depth_gradient(&st);
            }
            _ => return false,
        }
    }
    true
}

/// Counter-clockwise on the screen (edge-on triangles were dropped).
#[inline]
fn is_ccw(st: &ScreenTriangle) -> bool {
    let q = &st.q;
    (q[1] - q[0]).perp_dot(q[2] - q[0]) > 0.0
}

/// FSD Alg. 1's topology: projection and facing, the weld, and every welded edge's uses —
/// boundary edges, fold candidates and net orientation counts (kept in `scratch`).
#[inline(always)]
fn build_topology(
    frame: &ScreenFrame,
    params: &ApertureParams,
    triangles: &[CandidateTriangle],
    scratch: &mut ApertureScratch,
) {
    let ApertureScratch {
        points,
        welded,
        weld,
        front,
        uses,
        edge_table,
        boundary,
        net_edges,
        pairs,
        last,
        last_weld_tolerance,
        front_of,
        topology,
        runs,
        run_start,
        run_order,
        run_heads,
        front_source,
        facing: facing_tests,
        positions_ready,
        ..
    } = scratch;
    *topology = false;
    // Exact bounds up front: a fresh scratch ([`Aperture::build`]) allocates each buffer
    // once instead of growing it by doubling (reallocation and copies); a warm one has
    // the capacity already.
    // The facing test first: only front-facing candidates' corners are welded, and only
    // those that survive the weld are projected, straight into `front`.
    points.clear();
    points.reserve(3 * triangles.len());
    front_of.clear();
    front_of.reserve(triangles.len());
    let mut facing = 0u32;
    facing_tests.clear();
    facing_tests.extend(triangles.iter().map(FacingTest::new));
    for (t, test) in triangles.iter().zip(facing_tests.iter()) {
        if test.faces_front(frame, t.two_sided) {
            front_of.push(facing); // provisional: index among the front-facing candidates
            facing += 1;
            points.extend_from_slice(&t.vertices);
        } else {
            front_of.push(NOT_FRONT);
        }
    }
    weld_into(points, params.weld_tolerance, weld, welded);
    front.clear();
    front.reserve(facing as usize);
    front_source.clear();
    for (ci, (t, fi)) in triangles.iter().zip(front_of.iter_mut()).enumerate() {
        if *fi == NOT_FRONT {
            continue;
        }
        let w = 3 * *fi as usize;
        let ids = [welded[w], welded[w + 1], welded[w + 2]];
        if ids[0] == ids[1] || ids[1] == ids[2] || ids[2] == ids[0] {
            *fi = COLLAPSED;
            continue; // collapsed by welding: degenerate
        }
        let st = project_triangle(frame, t);
        *fi = front.len() as u32;
        front_source.push(ci as u32);
        front.push(FrontTriangle {
            st,
            ids,
            rim: t.rim,
            gradient: depth_gradient(&st),
            ccw: is_ccw(&st),
        });
    }
    assert!(
        front.len() < 1 << 28,
        "FSD region of {} triangles",
        front.len()
    );
    *positions_ready = false;
    // Every edge use (Alg. 1 line 10), gathered per welded edge (key.0 < key.1) by a small
    // open-addressing table, edges in order of first use — deterministic, and no sort of the
    // uses (a sort of packed keys cost ~5 % of a construction). Per edge: the net
    // orientation count (+1: the triangle lies to the left of key.0 → key.1 on the screen),
    // the uses that are not region cuts, and the first use (lowest triangle).
    let bits = (2 * 3 * front.len())
        .next_power_of_two()
        .max(16)
        .trailing_zeros();
    let mask = (1usize << bits) - 1;
    edge_table.clear();
    edge_table.resize(1 << bits, u32::MAX);
    uses.clear();
    uses.reserve(3 * front.len());
    for (ti, f) in front.iter().enumerate() {
        let ccw = f.ccw;
        for i in 0..3 {
            let (a, b) = (f.ids[i], f.ids[(i + 1) % 3]);
            let key = (a.min(b) as u64) << 32 | a.max(b) as u64;
            let tl = (ti as u64) << 2 | i as u64;
            // Multiplicative hash (Knuth's 2⁶⁴/φ), top bits.
            let mut h = (key.wrapping_mul(0x9E37_79B9_7F4A_7C15) >> (64 - bits)) as usize;
            let u = loop {
                let k = edge_table[h];
                if k == u32::MAX {
                    edge_table[h] = uses.len() as u32;
                    uses.push(EdgeUses {
                        key,
                        first: tl,
                        real: [0; 2],
                        net: 0,
                        count: 0,
                    });
                    break uses.last_mut().unwrap();
                }
                if uses[k as usize].key == key {
                    break &mut uses[k as usize];
                }
                h = (h + 1) & mask;
            };
            u.net += if ccw == (a < b) { 1 } else { -1 };
            if !f.rim[i] {
                // Not a cut by the search region: a use of an obstacle edge (Alg. 1).
                u.real[(u.count as usize).min(1)] = tl;
                u.count += 1;
            }
        }
    }
    boundary.clear();
    pairs.clear();
    net_edges.clear();
    for u in uses.iter() {
        if u.net != 0 {
            net_edges.push((u.first, u.net));
        }
        match u.count {
            1 => boundary.push(u.real[0]),
            2 => pairs.push((u.real[0], u.real[1])),
            _ => {}
        }
    }
    // Edge order by (triangle, local edge), as before.
    boundary.sort_unstable();
    link_runs(
        triangles,
        front,
        front_source,
        net_edges,
        runs,
        run_start,
        run_order,
        run_heads,
    );
    last.clear();
    last.extend_from_slice(triangles);
    *last_weld_tolerance = params.weld_tolerance;
    *topology = true;
}

/// The net edges as directed segments of positive orientation count, linked into maximal
/// collinear runs (`run_heads`, in the order of their first edges) — topology, decided once
/// per candidate set in world space: the screen is an orthographic projection, which keeps
/// points on a line on its image, in order, and never enlarges the sliver a near-collinear
/// link drops (≤ 10⁻¹²|PQ||QR|/2 in world area, far below the integrals' 4·10⁻¹² relative
/// accuracy; relative to the projected lengths it grows as the screen foreshortens the line,
/// by 1/f² for a factor f). Pieces that line up only on the screen (a boundary seen in its own
/// plane across a fold) stay apart; P_Ā still equals the per-triangle sum to 10⁻¹¹
/// (`fold_seen_in_its_boundary_plane_matches_per_triangle_power`). Against the former decision
/// on the screen, both cases change P_Ā and ψ̄(0) in the last bits only (docs/performance.md,
/// fifteenth pass, for the shipped scenes' films, bitwise the same).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn link_runs(
    triangles: &[CandidateTriangle],
    front: &[FrontTriangle],
    front_source: &[u32],
    net_edges: &[(u64, i32)],
    runs: &mut Vec<Run>,
    run_start: &mut Vec<u32>,
    run_order: &mut Vec<u32>,
    run_heads: &mut Vec<RunHead>,
) {
    runs.clear();
    for &(tl, net) in net_edges {
        let fi = (tl >> 2) as usize;
        let (f, l) = (&front[fi], (tl & 3) as usize);
        let corners = [l, (l + 1) % 3];
        let ends = corners.map(|c| f.ids[c]);
        let world = &triangles[front_source[fi] as usize].vertices;
        // The edge from key.0 (lower id) to key.1 carries `net`; reversed, −net.
        let forward = (ends[0] < ends[1]) == (net > 0);
        let (i, j) = if forward { (0, 1) } else { (1, 0) };
        let corner = |k: usize| (fi as u64) << 2 | corners[k] as u64;
        runs.push(Run {
            from: ends[i],
            to: ends[j],
            p: world[corners[i]],
            q: world[corners[j]],
            p_corner: corner(i),
            q_corner: corner(j),
            count: net.unsigned_abs(),
            next: NO_RUN,
            continues: false,
        });
    }
    // Runs by start vertex, without a sort: per welded id the first run starting there, then a
    // chain through the others (in run order).
    let ids = runs
        .iter()
        .map(|r| r.from.max(r.to) as usize + 1)
        .max()
        .unwrap_or(0);
    run_start.clear();
    run_start.resize(ids, NO_RUN);
    run_order.clear();
    run_order.resize(runs.len(), NO_RUN);
    for r in (0..runs.len()).rev() {
        let from = runs[r].from as usize;
        run_order[r] = run_start[from];
        run_start[from] = r as u32;
    }
    for r in 0..runs.len() {
        let (to, count, d) = (runs[r].to, runs[r].count, runs[r].q - runs[r].p);
        let mut s = run_start[to as usize];
        while s != NO_RUN {
            let n = &runs[s as usize];
            let e = n.q - n.p;
            if n.count == count
                && !n.continues
                && d.dot(e) > 0.0
                && d.cross(e).length_squared()
                    <= COLLINEAR_SINE * COLLINEAR_SINE * d.length_squared() * e.length_squared()
            {
                runs[r].next = s;
                runs[s as usize].continues = true;
                break;
            }
            s = run_order[s as usize];
        }
    }
    run_heads.clear();
    let mut walked = 0;
    for r in 0..runs.len() {
        if runs[r].continues {
            continue; // inside a run: integrated from the run's first edge
        }
        let mut last = r;
        while runs[last].next != NO_RUN {
            last = runs[last].next as usize;
            walked += 1;
        }
        run_heads.push(RunHead {
            from: runs[r].p_corner,
            to: runs[last].q_corner,
            count: runs[r].count,
        });
        walked += 1;
    }
    // Links only go forward along a line (d·e > 0, zero-length edges never link), so they form
    // paths, never loops: every edge is integrated once, in the path from its run's head.
    debug_assert_eq!(walked, runs.len());
}

/// The per-direction rest of FSD Alg. 1 over the topology in `scratch`: folds, the boundary's
/// reach test, tessellation and the obstacle integrals.
#[inline(always)]
fn finish(
    frame: ScreenFrame,
    params: ApertureParams,
    scratch: &mut ApertureScratch,
) -> Option<Aperture> {
    let ApertureScratch {
        front,
        boundary,
        folds,
        pairs,
        run_heads,
        stack,
        edges,
        proposal_edges,
        beam_pairs,
        counts,
        vertex_beam,
        welded,
        ..
    } = scratch;
    // No boundary edge within the beam's reach (the test of `push_boundary_edge`): no FSD,
    // decided before any allocation.
    let reach = EDGE_REACH_SIGMAS * params.beam_sigma;
    let in_reach = |tl: u64| {
        let (q, l) = (&front[(tl >> 2) as usize].st.q, (tl & 3) as usize);
        let (qa, qb) = (q[l], q[(l + 1) % 3]);
        let len2 = (qb - qa).length_squared();
        len2 != 0.0
            && !beyond_line_reach(qa, qb - qa, len2, reach)
            && !segment_beyond_reach(qa, qb, reach)
    };
    if !boundary.iter().any(|&tl| in_reach(tl)) {
        return None;
    }
    // Folds: edges used by two front-facing triangles of different depth slopes.
    folds.clear();
    for &(a, b) in pairs.iter() {
        if front[(a >> 2) as usize]
            .gradient
            .distance_squared(front[(b >> 2) as usize].gradient)
            > FOLD_SLOPE_TOLERANCE * FOLD_SLOPE_TOLERANCE
        {
            folds.push(a);
            folds.push(b);
        }
    }
    folds.sort_unstable();
    vertex_beam.start(welded.len());
    edges.clear();
    proposal_edges.clear();
    // Boundary edges, then fold sides — unless no boundary edge is in reach (folds alone do not
    // diffract).
    let constants = EdgeConstants::new(&params);
    for (uses, fold) in [(&*boundary, false), (&*folds, true)] {
        if fold && edges.is_empty() {
            return None;
        }
        for &tl in uses {
            let f = &front[(tl >> 2) as usize];
            let l = (tl & 3) as usize;
            push_boundary_edge(
                &params,
                &constants,
                &f.st,
                l,
                [f.ids[l], f.ids[(l + 1) % 3]],
                f.gradient,
                fold,
                edges,
                proposal_edges,
                stack,
                vertex_beam,
            );
        }
    }
    // P_Ā (FSD Eq. 31) and ∫φ (FSD Eq. 34) of the exact Gaussian over the front-facing
    // triangles, from their edges (power.rs): Σ_T ∫_T g = Σ_edges net·I(key.0 → key.1), where
    // net is the edge's orientation count over all its uses (region cuts included: they
    // bound the triangles as much as real edges). An interior edge of a non-overlapping
    // projection has net 0 and costs nothing; where projected triangles overlap (a sheet
    // folded over itself, a non-convex closed mesh) the folded-over edge keeps net ±2 and
    // the overlap is counted once per triangle, exactly like the per-triangle sum — so no
    // overlap detection or fallback is needed for this sum.
    //
    // Collinear runs integrate as one segment: I(P, Q) + I(Q, R) = I(P, R) for Q on PR (the
    // origin triangles OPQ and OQR tile OPR), so a slit side split at every row of a tessellated
    // wall costs one window, not one per piece. Each net edge is directed so that its count is
    // positive, and followed by an edge of the same count that starts where it ends and runs on
    // in its direction (within 10⁻¹² rad: the triangle dropped or added is ≤ 10⁻¹²|PQ||QR|/2 in
    // area, far below the integrals' 4·10⁻¹² relative accuracy).
    beam_pairs.clear(params.beam_sigma);
    counts.clear();
    for h in run_heads.iter() {
        let corner = |c: u64| front[(c >> 2) as usize].st.q[(c & 3) as usize];
        beam_pairs.push(corner(h.from), corner(h.to));
        counts.push(h.count);
    }
    beam_pairs.resolve();
    let (mut power, mut integral) = (0.0, 0.0);
    for (i, &count) in counts.iter().enumerate() {
        let (pw, a) = beam_pairs.get(i);
        power += count as f64 * pw;
        integral += count as f64 * a;
    }
    let k = params.wavenumber();
    // The filled vectors go to the aperture and the scratch keeps a dropped aperture's empty
    // ones (lobe.rs's pool): neither a copy nor, once warm, an allocation. Without any, a copy
    // (the scratch keeps its capacity).
    let (out_edges, out_proposal) = match super::lobe::recycled_edge_vectors() {
        Some((mut e, mut p)) => {
            std::mem::swap(edges, &mut e);
            std::mem::swap(proposal_edges, &mut p);
            (e, p)
        }
        None => (edges.to_vec(), proposal_edges.to_vec()),
    };
    Some(Aperture {
        frame,
        params,
        edges: out_edges,
        proposal_edges: out_proposal,
        obstacle_power: power,
        field_at_zero: k / (2.0 * PI) * integral,
    })
}

/// Early exit (issue 3 §4): does any front-facing candidate have an edge shared with no other
/// front-facing candidate? O(n²) in the candidates and free of heap allocation; exact-position
/// matching within the weld tolerance, like [`Aperture::build`].
pub fn has_diffracting_edge(
    frame: &ScreenFrame,
    params: &ApertureParams,
    triangles: &[CandidateTriangle],
) -> bool {
    let t2 = params.weld_tolerance * params.weld_tolerance;
    let same = |a: DVec3, b: DVec3| a.distance_squared(b) <= t2;
    for (ti, t) in triangles.iter().enumerate() {
        if project_front_facing(frame, t).is_none() {
            continue;
        }
        'edges: for i in 0..3 {
            let (a, b) = (t.vertices[i], t.vertices[(i + 1) % 3]);
            for (si, s) in triangles.iter().enumerate() {
                if si == ti || project_front_facing(frame, s).is_none() {
                    continue;
                }
                for j in 0..3 {
                    let (c, d) = (s.vertices[j], s.vertices[(j + 1) % 3]);
                    if (same(a, c) && same(b, d)) || (same(a, d) && same(b, c)) {
                        continue 'edges;
                    }
                }
            }
            return true;
        }
    }
    false
}

/// The previous P_Ā / ∫φ: per-triangle bisection of the piecewise-linear beam (kept as a test
/// reference for the boundary integrals of power.rs).
#[cfg(test)]
pub(super) mod bisection_reference {
    use super::ApertureParams;
    use glam::DVec2;

    /// Triangles farther than this many σ from O carry |φ|² < e⁻²⁵ ≈ 10⁻¹¹ and are skipped in P_Ā.
    const POWER_CUTOFF_SIGMAS: f64 = 5.0;
    /// Eq. 31 is exact for the piecewise-linear beam φ_PL, but φ_PL on triangles with edges ≤ σ
    /// underestimates ∫|φ|² of the Gaussian by ~3 % (measured: square of side 3.2σ). P_Ā normalises
    /// the BSDF, so triangles are bisected until the PL error bound h²/8·max|∇²φ| is below this
    /// (absolute amplitude; 0.19 % of P_Ā on that square), which refines only near the beam centre.
    const POWER_PL_TOLERANCE: f64 = 4e-3;
    /// Distance from the origin to a screen triangle (0 if it contains the origin).
    fn distance_to_origin(q: &[DVec2; 3]) -> f64 {
        let s = (q[1] - q[0]).perp_dot(q[2] - q[0]).signum();
        let inside = (0..3).all(|i| s * (q[(i + 1) % 3] - q[i]).perp_dot(-q[i]) >= 0.0);
        if inside {
            return 0.0;
        }
        (0..3)
            .map(|i| {
                let (a, b) = (q[i], q[(i + 1) % 3]);
                let e = b - a;
                let t = (-a.dot(e) / e.length_squared()).clamp(0.0, 1.0);
                (a + t * e).length()
            })
            .fold(f64::INFINITY, f64::min)
    }

    /// Adds ∫_T |φ_PL|² (Eq. 31, Σ_{j≤l}: |S|/12·(Σφ_j² + (Σφ_j)²)) and ∫_T φ_PL (Eq. 34: |S|/3·Σφ_j)
    /// over the triangle, bisected until the PL beam is accurate (POWER_PL_TOLERANCE).
    pub(in super::super) fn accumulate_power(
        params: &ApertureParams,
        q: [DVec2; 3],
        power: &mut f64,
        integral: &mut f64,
    ) {
        let cutoff = POWER_CUTOFF_SIGMAS * params.beam_sigma;
        let d = distance_to_origin(&q);
        if d > cutoff {
            return;
        }
        // Longest-edge bisection (1 → 2): skinny triangles (strips reaching far out) need
        // O(length/h) pieces instead of the O((length/h)²) of a 1 → 4 split.
        let lens = [
            q[0].distance(q[1]),
            q[1].distance(q[2]),
            q[2].distance(q[0]),
        ];
        let i = (0..3)
            .max_by(|&a, &b| lens[a].total_cmp(&lens[b]))
            .unwrap_or(0);
        // |∂²φ| ≤ φ(d)·(r_max²/σ⁴ + 1/σ²) over the triangle (d: nearest, r_max: farthest point).
        let s2 = params.beam_sigma * params.beam_sigma;
        let r_max = q.iter().map(|p| p.length()).fold(0.0, f64::max);
        let curvature = (-d * d / (2.0 * s2)).exp() * (r_max * r_max / (s2 * s2) + 1.0 / s2);
        let h = lens[i];
        if h > params.max_edge_length || h * h / 8.0 * curvature > POWER_PL_TOLERANCE {
            let (a, b, c) = (q[i], q[(i + 1) % 3], q[(i + 2) % 3]);
            let m = (a + b) * 0.5;
            accumulate_power(params, [a, m, c], power, integral);
            accumulate_power(params, [m, b, c], power, integral);
            return;
        }
        let area = 0.5 * (q[1] - q[0]).perp_dot(q[2] - q[0]).abs();
        let phi = q.map(|p| params.beam(p));
        let sum = phi[0] + phi[1] + phi[2];
        let sum_sq = phi[0] * phi[0] + phi[1] * phi[1] + phi[2] * phi[2];
        *power += area / 12.0 * (sum_sq + sum * sum);
        *integral += area / 3.0 * sum;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn quad(c: [DVec3; 4], two_sided: bool) -> [CandidateTriangle; 2] {
        [
            CandidateTriangle {
                vertices: [c[0], c[1], c[2]],
                two_sided,
                rim: [false; 3],
            },
            CandidateTriangle {
                vertices: [c[0], c[2], c[3]],
                two_sided,
                rim: [false; 3],
            },
        ]
    }

    fn frame() -> ScreenFrame {
        ScreenFrame::new(DVec3::ZERO, DVec3::Z, DVec3::Y)
    }

    /// A square sheet in z = 0 centred on O: four boundary sides, each tessellated to ≤ σ, with
    /// m̂ pointing outward; P_Ā equals ∫|φ|² over the square to PL accuracy.
    #[test]
    fn square_sheet_boundary_normals_and_power() {
        let mut params = ApertureParams::new(1.0);
        params.pl_tolerance = 0.0; // uniform tessellation only, for the count below
        let h = 40.0; // half side, 1.6 σ
        let c = [
            DVec3::new(-h, -h, 0.0),
            DVec3::new(-h, h, 0.0),
            DVec3::new(h, h, 0.0),
            DVec3::new(h, -h, 0.0),
        ];
        for wound in [false, true] {
            let mut tris = quad(c, true);
            if wound {
                for t in &mut tris {
                    t.vertices.swap(1, 2);
                }
            }
            let ap = Aperture::build(frame(), params, &tris).unwrap();
            assert_eq!(ap.edges.len(), 4 * 4); // 80/25 → 4 pieces a side
            for e in &ap.edges {
                assert!(e.length() <= params.max_edge_length + 1e-12);
                assert!(e.normal.dot(e.mid) > 0.0, "outward normal");
                assert!(e.depth_gradient.length() < 1e-12);
            }
            // ∫_{[−h,h]²} e^{−|q|²/σ²} = π σ² erf(h/σ)²; erf(1.6) = 0.976348...
            let erf = 0.976_348_383_344_644;
            let exact = PI * 625.0 * erf * erf;
            // Boundary integrals (power.rs): exact for the Gaussian, not only to PL accuracy.
            assert!(
                (ap.obstacle_power / exact - 1.0).abs() < 1e-12,
                "{} vs {exact}",
                ap.obstacle_power
            );
        }
    }

    #[test]
    fn back_faces_of_closed_meshes_are_culled() {
        let params = ApertureParams::new(1.0);
        let c = [
            DVec3::new(-5.0, -5.0, 0.0),
            DVec3::new(5.0, -5.0, 0.0),
            DVec3::new(5.0, 5.0, 0.0),
            DVec3::new(-5.0, 5.0, 0.0),
        ];
        // Counter-clockwise seen from +z: normal +z, facing along the ray → back-facing.
        let back = quad(c, false);
        assert!(Aperture::build(frame(), params, &back).is_none());
        assert!(!has_diffracting_edge(&frame(), &params, &back));
        assert!(has_diffracting_edge(&frame(), &params, &quad(c, true)));
    }

    /// Two meshes sharing an edge through duplicated (welded) vertices: the shared edge is interior.
    #[test]
    fn welded_duplicates_and_neighbouring_meshes_share_edges() {
        let params = ApertureParams::new(1.0);
        let eps = 1e-5;
        let left = quad(
            [
                DVec3::new(-10.0, -5.0, 0.0),
                DVec3::new(-10.0, 5.0, 0.0),
                DVec3::new(0.0, 5.0, 0.0),
                DVec3::new(0.0, -5.0, 0.0),
            ],
            true,
        );
        let right = quad(
            [
                DVec3::new(eps, -5.0, 0.0),
                DVec3::new(eps, 5.0, 0.0),
                DVec3::new(10.0, 5.0, 0.0),
                DVec3::new(10.0, -5.0, 0.0),
            ],
            true,
        );
        let tris: Vec<_> = left.iter().chain(right.iter()).copied().collect();
        let ap = Aperture::build(frame(), params, &tris).unwrap();
        // Outer boundary of the 20×10 rectangle only: no edge lies on x = 0.
        assert!(ap
            .edges
            .iter()
            .all(|e| e.mid.x.abs() > 1.0 || e.edge.x.abs() > 1e-9));
        let perimeter: f64 = ap.edges.iter().map(|e| e.length()).sum();
        assert!((perimeter - 60.0).abs() < 1e-3);
        // The early exit agrees that the outer boundary diffracts.
        assert!(has_diffracting_edge(&frame(), &params, &tris));
    }

    /// The boundary integrals agree with the previous per-triangle bisection of the PL beam
    /// within that method's own accuracy (its bound leaves ~0.2 % on P_Ā), on sheets with
    /// interior edges, a tilt and a fold.
    /// The bisection's midpoint amplitudes (√(φ₀φ₁)·e^{h²/8σ²}, no exp) are the beam at the
    /// pieces' ends: a long slit through the beam centre, bisected 3 levels deep, and a
    /// tilted one far out, where φ is ~10⁻⁶.
    #[test]
    fn bisected_pieces_carry_the_beam_at_their_ends() {
        let params = ApertureParams::new(1.0);
        for (x0, tilt) in [(-3.0, 0.0), (60.0, 0.4)] {
            let (x1, h) = (x0 + 10.0, 300.0);
            let mut tris = quad(
                [(-h, -h), (x0, -h + tilt * h), (x0, h - tilt * h), (-h, h)]
                    .map(|(x, y)| DVec3::new(x, y, 0.0)),
                true,
            )
            .to_vec();
            tris.extend(quad(
                [(x1, -h), (h, -h), (h, h), (x1, h)].map(|(x, y)| DVec3::new(x, y, 0.0)),
                true,
            ));
            let frame = ScreenFrame::new(DVec3::ZERO, DVec3::NEG_Z, DVec3::Y);
            let a = Aperture::build(frame, params, &tris).expect("the slit diffracts");
            let shortest = a
                .edges
                .iter()
                .map(|e| e.length())
                .fold(f64::INFINITY, f64::min);
            if x0 < 0.0 {
                assert!(shortest < 0.15 * params.beam_sigma, "bisected: {shortest}");
            }
            for e in &a.edges {
                let (qa, qb) = (e.mid - 0.5 * e.edge, e.mid + 0.5 * e.edge);
                for (amp, q) in [(e.amp_a, qa), (e.amp_b, qb)] {
                    let want = params.beam(q);
                    assert!((amp - want).abs() <= 1e-14 * want, "{amp} vs {want} at {q}");
                }
            }
        }
    }

    /// A slit whose sides are split at every row of the screen's quads (collinear net edges,
    /// merged into runs for the obstacle integrals) has the obstacle integrals of the same slit
    /// in one piece per side, and of a tilted view of it (runs on oblique lines).
    #[test]
    fn collinear_runs_integrate_like_one_segment() {
        let params = ApertureParams::new(1.0);
        let h = 300.0;
        let screen = |rows: usize| {
            let mut tris = Vec::new();
            for (x0, x1) in [(-h, -2.0), (8.0, h)] {
                for r in 0..rows {
                    let y0 = -h + 2.0 * h * r as f64 / rows as f64;
                    let y1 = -h + 2.0 * h * (r + 1) as f64 / rows as f64;
                    tris.extend(quad(
                        [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]
                            .map(|(x, y)| DVec3::new(x, y, 0.0)),
                        true,
                    ));
                }
            }
            tris
        };
        for z in [DVec3::NEG_Z, DVec3::new(0.3, -0.2, -1.0).normalize()] {
            let frame = ScreenFrame::new(DVec3::new(1.0, 4.0, 0.0), z, DVec3::Y);
            let one = Aperture::build(frame, params, &screen(1)).unwrap();
            for rows in [3, 16, 64] {
                let split = Aperture::build(frame, params, &screen(rows)).unwrap();
                let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
                assert!(
                    rel(split.obstacle_power, one.obstacle_power) < 1e-12
                        && rel(split.field_at_zero, one.field_at_zero) < 1e-12,
                    "{rows} rows: {} vs {}, {} vs {}",
                    split.obstacle_power,
                    one.obstacle_power,
                    split.field_at_zero,
                    one.field_at_zero
                );
            }
        }
    }

    #[test]
    fn boundary_power_matches_bisection_reference() {
        let params = ApertureParams::new(1.0);
        let t = 20f64.to_radians().tan();
        let mut tris: Vec<CandidateTriangle> = Vec::new();
        // A 3 × 3 grid of quads with a missing middle-right cell, tilted beyond x = 10.
        for i in 0..3 {
            for j in 0..3 {
                if (i, j) == (2, 1) {
                    continue;
                }
                let (x0, y0) = (-45.0 + 30.0 * i as f64, -45.0 + 30.0 * j as f64);
                let p =
                    |x: f64, y: f64| DVec3::new(x, y, if x > 10.0 { (x - 10.0) * t } else { 0.0 });
                tris.extend(quad(
                    [
                        p(x0, y0),
                        p(x0, y0 + 30.0),
                        p(x0 + 30.0, y0 + 30.0),
                        p(x0 + 30.0, y0),
                    ],
                    true,
                ));
            }
        }
        let ap = Aperture::build(frame(), params, &tris).unwrap();
        let (mut power, mut integral) = (0.0, 0.0);
        for tri in &tris {
            let st = project_front_facing(&frame(), tri).unwrap();
            bisection_reference::accumulate_power(&params, st.q, &mut power, &mut integral);
        }
        let k = params.wavenumber();
        let (ep, ea) = (
            ap.obstacle_power / power - 1.0,
            ap.field_at_zero / (k / (2.0 * PI) * integral) - 1.0,
        );
        assert!(ep.abs() < 3e-3 && ea.abs() < 3e-3, "{ep:e} {ea:e}");
    }

    /// Runs are linked in world space (`link_runs`): boundary pieces that only line up on the
    /// screen — the two sides of a fold, seen in the plane of its crossing boundary — stay two
    /// windows, pieces across a kink that shows on the screen are never merged, and P_Ā equals
    /// the per-triangle sum of exact origin-triangle integrals; reuse gives the fresh build's
    /// bits.
    #[test]
    fn fold_seen_in_its_boundary_plane_matches_per_triangle_power() {
        use super::super::power::origin_triangle_gaussian;
        let params = ApertureParams::new(1.0);
        // y ≥ 5; z = 0 for x < 0, z = x/2 for x > 0: the border y = 5 kinks at x = 0.
        let p = |x: f64, y: f64| DVec3::new(x, y, if x > 0.0 { 0.5 * x } else { 0.0 });
        let mut tris = Vec::new();
        for (x0, x1) in [(-40.0, -20.0), (-20.0, 0.0), (0.0, 20.0), (20.0, 40.0)] {
            tris.extend(quad(
                [p(x0, 5.0), p(x1, 5.0), p(x1, 45.0), p(x0, 45.0)],
                true,
            ));
        }
        // Two views in that plane (the pieces line up on the screen), two where the kink shows.
        let views = [
            DVec3::new(0.0, 0.0, -1.0),
            DVec3::new(0.287, 0.0, -0.958),
            DVec3::new(0.0, 0.3, -1.0),
            DVec3::new(0.3, 0.3, -1.0),
        ];
        for z in views.map(DVec3::normalize) {
            let frame = ScreenFrame::new(DVec3::new(0.0, 1.0, 0.0), z, DVec3::Y);
            let ap = Aperture::build(frame, params, &tris).unwrap();
            let mut reference = 0.0;
            for t in &tris {
                let Some(st) = project_front_facing(&frame, t) else {
                    continue;
                };
                let sign = if is_ccw(&st) { 1.0 } else { -1.0 };
                for i in 0..3 {
                    reference += sign
                        * origin_triangle_gaussian(st.q[i], st.q[(i + 1) % 3], params.beam_sigma);
                }
            }
            let err = ap.obstacle_power / reference - 1.0;
            assert!(err.abs() < 1e-11, "{z}: {err:e}");
            let mut scratch = ApertureScratch::default();
            let _ = Aperture::build_with(frame, params, &tris, &mut scratch);
            let kept = Aperture::build_reusing(frame, params, &tris, &mut scratch).unwrap();
            // Ten net edges (four pieces each along y = 5 and y = 45, the two ends x = ±40) in
            // six runs: each border's two pieces on one side of the fold merge, the two halves
            // across it do not (they kink in 3-D), whether or not the screen shows the kink.
            assert_eq!((scratch.runs.len(), scratch.run_heads.len()), (10, 6));
            assert_eq!(kept.obstacle_power.to_bits(), ap.obstacle_power.to_bits());
            assert_eq!(kept.field_at_zero.to_bits(), ap.field_at_zero.to_bits());
        }
    }

    /// Same input ⇒ bitwise-identical aperture (the edge order does not follow hash order).
    #[test]
    fn construction_is_deterministic() {
        let params = ApertureParams::new(1.0);
        let c = [
            DVec3::new(-30.0, -20.0, 1.0),
            DVec3::new(-30.0, 20.0, 0.0),
            DVec3::new(30.0, 25.0, 3.0),
            DVec3::new(35.0, -20.0, 0.5),
        ];
        let tris: Vec<_> = quad(c, true).into_iter().collect();
        let a = Aperture::build(frame(), params, &tris).unwrap();
        for _ in 0..5 {
            let b = Aperture::build(frame(), params, &tris).unwrap();
            assert_eq!(a.edges, b.edges);
            assert_eq!(a.obstacle_power.to_bits(), b.obstacle_power.to_bits());
        }
    }

    /// One scratch reused across different apertures (and a `None` in between) gives bitwise
    /// the apertures of fresh buffers.
    #[test]
    fn warm_scratch_builds_bitwise_identical_apertures() {
        let params = ApertureParams::new(1.0);
        let sheet = |h: f64, z: f64| {
            quad(
                [
                    DVec3::new(-h, -h, 0.0),
                    DVec3::new(-h, h, z),
                    DVec3::new(h, h, 0.0),
                    DVec3::new(h, -h, -z),
                ],
                true,
            )
        };
        let far: Vec<_> = sheet(5.0, 0.0)
            .iter()
            .map(|t| CandidateTriangle::new(t.vertices.map(|v| v + DVec3::X * 500.0), true))
            .collect();
        let cases: Vec<Vec<CandidateTriangle>> = vec![
            sheet(40.0, 3.0).to_vec(),
            far,
            sheet(10.0, 0.0).to_vec(),
            [sheet(40.0, 3.0), sheet(10.0, 1.0)].concat(),
        ];
        let mut scratch = ApertureScratch::default();
        for _ in 0..2 {
            for tris in &cases {
                let warm = Aperture::build_with(frame(), params, tris, &mut scratch);
                let fresh = Aperture::build(frame(), params, tris);
                assert_eq!(warm.is_some(), fresh.is_some());
                if let (Some(a), Some(b)) = (warm, fresh) {
                    assert_eq!(a.edges, b.edges);
                    assert_eq!(a.proposal_edges, b.proposal_edges);
                    assert_eq!(a.obstacle_power.to_bits(), b.obstacle_power.to_bits());
                    assert_eq!(a.field_at_zero.to_bits(), b.field_at_zero.to_bits());
                }
            }
        }
    }

    /// A tilted sheet: depths and the triangle's depth gradient are those of the plane.
    #[test]
    fn depth_gradient_of_tilted_sheet() {
        let params = ApertureParams::new(1.0);
        let t = 30f64.to_radians().tan();
        let c = [
            DVec3::new(-10.0, -5.0, -10.0 * t),
            DVec3::new(-10.0, 5.0, -10.0 * t),
            DVec3::new(10.0, 5.0, 10.0 * t),
            DVec3::new(10.0, -5.0, 10.0 * t),
        ];
        let ap = Aperture::build(frame(), params, &quad(c, true)).unwrap();
        for e in &ap.edges {
            assert!((e.depth_gradient - DVec2::new(t, 0.0)).length() < 1e-12);
            assert!((e.depth_mid - t * e.mid.x).abs() < 1e-9);
        }
    }
}
