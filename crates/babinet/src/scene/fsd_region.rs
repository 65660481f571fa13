//! Free-space diffraction at a scene hit (FSD Alg. 1 on real geometry): the BVH's ball query
//! gathers the triangles around O, the meshes' welded edge adjacency marks the cuts the search
//! region makes through continuing surfaces (so they are not mistaken for edges), and
//! `optics::fsd` builds the BSDF. Open meshes are thin sheets (both sides diffract); closed
//! meshes cull back faces.
//!
//! Before any of that, the scene's diffracting-edge index (`scene::diffracting_edges`) is asked
//! whether any edge that can diffract for this beam is near: on a wall, however finely
//! tessellated, the answer far from its borders is one small tree query (issue 3 item 4:
//! ≤ 1 µs, no allocation).

use super::Scene;
use crate::accel::triangle::distance_sq_point_triangle;
use crate::geometry::adjacency::NO_EDGE;
use crate::optics::fsd::aperture::ApertureScratch;
use crate::optics::fsd::{
    construct_at_hit, construct_from_candidates, segment_distance_to_origin, ApertureParams,
    CandidateTriangle, FsdLobe, FsdScratch, ScreenFrame, EDGE_REACH_SIGMAS,
};
use glam::{DVec3, Vec3};

/// Reusable per-thread buffers: once warm, a hit without diffracting edges allocates nothing.
#[derive(Debug)]
pub struct FsdRegionScratch {
    region: Vec<u32>,
    /// [`REGION_SLOTS`] regions' candidates and constructions, so that the regions a render
    /// alternates between (the light's hit at a screen, connection ends at its back and at the
    /// box's corners) keep them; `recent` lists the slots from the latest construction's on.
    slots: [RegionSlot; REGION_SLOTS],
    recent: [u8; REGION_SLOTS],
    /// The obstacle of the last construction on its screen, for the exit-point sampler
    /// (`scene::fsd_opening`).
    obstacle: Vec<super::ScreenObstacle>,
    /// The wider ball query of [`Scene::region_stability`].
    wide: Vec<u32>,
    /// Hits whose ball query a region's stability radius made unnecessary.
    skipped_queries: u64,
}

/// One region's construction buffers and what its candidates were gathered for: this scene
/// (uid, 0: none), this region, and the facing of every triangle their region cuts could depend
/// on (neighbours outside the region, seam and overlap partners) as (shape, triangle, faces the
/// beam). While all three hold, the candidates are those `fsd_candidate` would give again.
#[derive(Debug, Default)]
struct RegionSlot {
    fsd: FsdScratch,
    scene: u64,
    region: Vec<u32>,
    consulted: Vec<(u32, u32, bool)>,
    /// The ball query (f32 centre, padded f32 radius) gives exactly `region` for every centre
    /// within `stable` of `center`: the region's stability radius, found once the slot is
    /// reused (NaN: not yet; negative: none). See [`Scene::region_stability`].
    center: DVec3,
    radius: f32,
    stable: f64,
    /// Whether the slot's last construction found diffracting edges, and for which direction
    /// (the edge index is skipped for hits in its stable radius at nearly that direction).
    built: bool,
    built_z: DVec3,
    /// Per part of the disc beyond the exit point's opening box, the obstacle triangle that
    /// covered it last (a hint: the next hit on this region is usually covered there by the
    /// same one; `scene::fsd_opening`).
    part_hints: [usize; 4],
    /// Hits that skipped the query since `stable` was found: a kept hit beyond it finds a new
    /// one around itself only if the last one paid (regions of fine tessellations, whose
    /// stability radii are tiny, do not pay twice for their ball queries).
    skips: u32,
}

impl Default for FsdRegionScratch {
    fn default() -> Self {
        FsdRegionScratch {
            region: Vec::new(),
            slots: Default::default(),
            recent: std::array::from_fn(|k| k as u8),
            obstacle: Vec::new(),
            wide: Vec::new(),
            skipped_queries: 0,
        }
    }
}

/// Regions whose candidates a thread keeps. In the Fig. 8 box a render alternates between the
/// screen's region and the box's corners (camera vertices there); with two slots 7.5 % of the
/// screen's constructions were cold (1.4× the cost of a kept one), with four 2.3 %.
const REGION_SLOTS: usize = 4;

impl FsdRegionScratch {
    pub fn new() -> Self {
        Self::default()
    }

    /// Hits so far whose ball query was skipped because a kept region provably holds there
    /// (for tests and profiling).
    pub fn skipped_ball_queries(&self) -> u64 {
        self.skipped_queries
    }

    pub(super) fn aperture_and_obstacle(
        &mut self,
    ) -> (
        &ApertureScratch,
        &mut Vec<super::ScreenObstacle>,
        &mut [usize; 4],
    ) {
        let slot = &mut self.slots[self.recent[0] as usize];
        (
            slot.fsd.aperture(),
            &mut self.obstacle,
            &mut slot.part_hints,
        )
    }
}

/// The ball query runs in f32: pad its radius so no triangle the f64 region touches is missed.
const BALL_RADIUS_PADDING: f64 = 1.0 + 1e-5;
/// cos of the largest turn of the beam from a stable slot's last construction with edges for
/// which the edge index is not asked first (≈ 2.6°: the spread of a spot's rays at a screen).
/// Only the cost depends on it: Alg. 1 decides every hit the index would pass.
const SAME_DIRECTION_COS: f64 = 0.999;
/// Reach of the stability radius's wider query, in ball radii (so the stability radius is at
/// most half the ball's).
const STABILITY_REACH: f64 = 1.5;
/// Rounding margin of the stability radius, relative to the ball's radius: the exact test's
/// f64 distance from f32 inputs errs by ~10⁻¹⁶ of the coordinates; 10⁻⁶ leaves room for any
/// scene whose extent is below 10⁹ ball radii.
const STABILITY_MARGIN: f64 = 1e-6;

/// Which early exits run before FSD Alg. 1. Each only skips hits where Alg. 1's boundary test
/// finds no edge, so all three give the same result (tested in tests/fsd_early_exit.rs); the
/// others exist for that test and for the benchmarks.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum FsdEarlyExit {
    /// The diffracting-edge index, then the adjacency pre-check ([`Scene::fsd_lobe`]).
    #[default]
    EdgeIndex,
    /// Ball query and the adjacency pre-check only (the path before the index).
    Adjacency,
    /// None: ball query, region cuts and Alg. 1's boundary test (the reference).
    Off,
}

impl Scene {
    /// The FSD BSDF at `frame.origin` for light travelling along `frame.z`, from every triangle
    /// within `search_radius`; `None` when no diffracting edge is within reach of the beam (the
    /// surface material then takes all the light).
    pub fn fsd_lobe(
        &self,
        frame: ScreenFrame,
        params: ApertureParams,
        search_radius: f64,
        scratch: &mut FsdRegionScratch,
    ) -> Option<FsdLobe> {
        self.fsd_lobe_with(
            frame,
            params,
            search_radius,
            scratch,
            FsdEarlyExit::EdgeIndex,
        )
    }

    /// [`Scene::fsd_lobe`] with a chosen early exit (same result for every choice).
    pub fn fsd_lobe_with(
        &self,
        frame: ScreenFrame,
        params: ApertureParams,
        search_radius: f64,
        scratch: &mut FsdRegionScratch,
        early_exit: FsdEarlyExit,
    ) -> Option<FsdLobe> {
        let (center, radius) = (
            frame.origin.as_vec3(),
            (search_radius * BALL_RADIUS_PADDING) as f32,
        );
        let c = center.as_dvec3();
        // Within a kept region's stability radius the ball query is known to give that region
        // (the Fig. 8 spot's hits on the screen all are): it is not run.
        let stable_in = |s: &RegionSlot| {
            s.scene == self.uid()
                && s.radius == radius
                && s.stable >= 0.0
                && c.distance_squared(s.center) <= s.stable * s.stable
        };
        // The edge index only skips hits where Alg. 1 finds no edge, so where it would say
        // "maybe" anyway — in a stable region whose last construction, for nearly this
        // direction, found edges (the light's hits at a screen) — it is not asked: Alg. 1
        // decides alike. (The cheap flag first: most hits are far from every kept region.)
        let diffracted_here = scratch
            .slots
            .iter()
            .any(|s| s.built && s.built_z.dot(frame.z) >= SAME_DIRECTION_COS && stable_in(s));
        if early_exit == FsdEarlyExit::EdgeIndex
            && !diffracted_here
            && !self.fsd_edges_within_reach(&frame, &params, search_radius)
        {
            return None;
        }
        let stable = (0..REGION_SLOTS)
            .map(|i| scratch.recent[i] as usize)
            .find(|&k| stable_in(&scratch.slots[k]));
        let FsdRegionScratch {
            region,
            slots,
            recent,
            ..
        } = scratch;
        region.clear();
        if let Some(k) = stable {
            region.extend_from_slice(&slots[k].region);
            slots[k].skips += 1;
            scratch.skipped_queries += 1;
        } else {
            self.bvh().ball_query(center, radius, region);
            if region.is_empty() {
                return None;
            }
            region.sort_unstable();
        }
        let region: &[u32] = region;
        // Consecutive hits of a render on one screen region: the candidates (and their region
        // cuts) are unchanged unless a triangle the cuts depend on turned. Then Alg. 1 decides
        // directly (the pre-check below only ever skips hits Alg. 1 finds no edge at).
        let unchanged = |slot: &RegionSlot| {
            slot.scene == self.uid()
                && slot.region.as_slice() == region
                && slot.consulted.iter().all(|&(s, t, facing)| {
                    self.triangle_faces_beam(s as usize, t, &frame) == facing
                })
        };
        // The matching slot (most recent first), else the least recently used one.
        let (at, kept) = match (0..REGION_SLOTS).find(|&i| unchanged(&slots[recent[i] as usize])) {
            Some(i) => (i, true),
            None => (REGION_SLOTS - 1, false),
        };
        let k = recent[at];
        recent.copy_within(0..at, 1);
        recent[0] = k;
        let slot = &mut slots[k as usize];
        if kept {
            // Reused from a ball query: worth the wider one that bounds where the region holds
            // (found again here if the last bound paid off).
            if stable.is_none() && (slot.stable.is_nan() || slot.skips > 0) {
                slot.center = c;
                slot.radius = radius;
                slot.stable = self.region_stability(center, radius, &mut scratch.wide);
                slot.skips = 0;
            }
            let lobe = construct_from_candidates(frame, params, &mut slot.fsd);
            (slot.built, slot.built_z) = (lobe.is_some(), frame.z);
            return lobe;
        }
        slot.scene = 0;
        slot.stable = f64::NAN;
        if early_exit != FsdEarlyExit::Off && !self.region_may_diffract(&frame, &params, region) {
            return None;
        }
        let lobe = construct_at_hit(
            frame,
            params,
            search_radius,
            |_, _, out| out.extend_from_slice(region),
            |prim| self.fsd_candidate(prim, &frame, region),
            &mut slot.fsd,
        );
        self.cuts_depend_on(region, &mut slot.consulted);
        for c in slot.consulted.iter_mut() {
            c.2 = self.triangle_faces_beam(c.0 as usize, c.1, &frame);
        }
        slot.region.clear();
        slot.region.extend_from_slice(region);
        slot.scene = self.uid();
        (slot.built, slot.built_z) = (lobe.is_some(), frame.z);
        lobe
    }

    /// How far the ball query's centre can move from `center` before its result — the triangles
    /// whose exact (f64) distance from the f32 centre is ≤ `radius` — can change: the smallest
    /// gap |d − r| between a triangle's distance and the radius, over every triangle within
    /// [`STABILITY_REACH`]·r (those farther are at least that far off), less a margin of
    /// [`STABILITY_MARGIN`]·r for rounding. The distance to a triangle is 1-Lipschitz in the
    /// centre, so within that radius every triangle stays on its side. Negative: none.
    fn region_stability(&self, center: Vec3, radius: f32, wide: &mut Vec<u32>) -> f64 {
        let r = radius as f64;
        let r_wide = radius * STABILITY_REACH as f32;
        wide.clear();
        self.bvh().ball_query(center, r_wide, wide);
        let gap = wide.iter().fold(r_wide as f64 - r, |gap, &prim| {
            let (shape, tri) = self.locate_primitive(prim);
            let [a, b, c] = self.shapes[shape].mesh.indices[tri];
            let p = &self.shapes[shape].mesh.positions;
            let t = [p[a as usize], p[b as usize], p[c as usize]];
            gap.min((distance_sq_point_triangle(center, &t).sqrt() - r).abs())
        });
        gap - STABILITY_MARGIN * r
    }

    /// Does triangle `tri` of `shape` face the beam (as [`CandidateTriangle::faces_beam`]
    /// decides for the region cuts)?
    fn triangle_faces_beam(&self, shape: usize, tri: u32, frame: &ScreenFrame) -> bool {
        self.fsd_triangle(shape, tri).faces_beam(frame)
    }

    /// Every triangle whose facing [`Scene::fsd_candidate`] may consult for the triangles of
    /// `region` (a superset of what it reads: the neighbours across its edges that lie outside
    /// the region, and the seam and overlap partners of its border edges); their facing field is
    /// filled in by the caller.
    fn cuts_depend_on(&self, region: &[u32], out: &mut Vec<(u32, u32, bool)>) {
        out.clear();
        for &prim in region {
            let (shape, tri) = self.locate_primitive(prim);
            let adjacency = self.adjacency(shape);
            let first = self.first_primitive(shape);
            for edge in adjacency.edges_of_triangle(tri as u32) {
                if edge == NO_EDGE {
                    continue;
                }
                let across = adjacency.triangles_of_edge(edge);
                if across.len() == 1 {
                    let partners = self.border_partners();
                    for p in partners.partners(shape, edge) {
                        out.push((p.shape, p.triangle, false));
                    }
                    for p in partners.overlapping(shape, edge) {
                        out.push((p.shape, p.triangle, false));
                    }
                } else {
                    for &n in across {
                        if n as usize != tri && region.binary_search(&(first + n)).is_err() {
                            out.push((shape as u32, n, false));
                        }
                    }
                }
            }
        }
    }

    /// The index early exit: could any edge of a triangle in the ball query's region (same f32
    /// centre and padded radius) diffract for this beam within reach? `false` ⇒ Alg. 1's
    /// boundary test over that region finds nothing, so `fsd_lobe` is `None`. Builds the index
    /// on first use; allocation-free afterwards.
    pub fn fsd_edges_within_reach(
        &self,
        frame: &ScreenFrame,
        params: &ApertureParams,
        search_radius: f64,
    ) -> bool {
        let radius = (search_radius * BALL_RADIUS_PADDING) as f32;
        self.diffracting_edges().any_within_reach(
            frame,
            frame.origin.as_vec3().as_dvec3(),
            radius as f64,
            EDGE_REACH_SIGMAS * params.beam_sigma,
        )
    }

    /// Fast, conservative early exit from the meshes' adjacency: `false` only if every edge of
    /// every beam-facing region triangle is out of the beam's reach, or joins two beam-facing
    /// triangles of the same mesh (an interior edge, or a cut if the neighbour is outside the
    /// region) — then Alg. 1 finds no boundary either. Mesh borders, silhouettes (the neighbour
    /// faces away) and non-manifold edges defer to the full construction, which also welds
    /// across meshes.
    fn region_may_diffract(
        &self,
        frame: &ScreenFrame,
        params: &ApertureParams,
        region: &[u32],
    ) -> bool {
        let reach = EDGE_REACH_SIGMAS * params.beam_sigma;
        for &prim in region {
            let (shape, tri) = self.locate_primitive(prim);
            let vertices = self.shapes[shape].mesh.vertices(tri);
            if !self.fsd_triangle(shape, tri as u32).faces_beam(frame) {
                continue;
            }
            let adjacency = self.adjacency(shape);
            let screen = vertices.map(|v| frame.project(v).0);
            for (k, &edge) in adjacency.edges_of_triangle(tri as u32).iter().enumerate() {
                if edge == NO_EDGE
                    || segment_distance_to_origin(screen[k], screen[(k + 1) % 3]) > reach
                {
                    continue;
                }
                let &[a, b] = adjacency.triangles_of_edge(edge) else {
                    // A seam with another mesh whose side faces the beam is interior (or a cut);
                    // any other border or non-manifold edge may diffract.
                    if self.seam_is_interior(shape, edge, frame)
                        || self.overlap_is_interior(shape, edge, frame)
                    {
                        continue;
                    }
                    return true;
                };
                let other = if a as usize == tri { b } else { a };
                if !self.fsd_triangle(shape, other).faces_beam(frame) {
                    return true; // a silhouette
                }
            }
        }
        false
    }

    /// Triangle `prim` with its region cuts: an edge whose neighbour across it (same mesh,
    /// welded) faces the beam but lies outside the region is a cut, not an edge.
    fn fsd_candidate(&self, prim: u32, frame: &ScreenFrame, region: &[u32]) -> CandidateTriangle {
        let (shape, tri) = self.locate_primitive(prim);
        let adjacency = self.adjacency(shape);
        let first = self.first_primitive(shape);
        let mut c = self.fsd_triangle(shape, tri as u32);
        // An inside-out solid's candidate has corners 1 and 2 swapped: its edges are the mesh
        // triangle's in reverse order (edge j joins candidate corners j, j + 1).
        let inside_out = self.outside_sign(shape, tri as u32) < 0;
        for (k, &edge) in adjacency.edges_of_triangle(tri as u32).iter().enumerate() {
            if edge == NO_EDGE {
                continue;
            }
            let across = adjacency.triangles_of_edge(edge);
            let j = if inside_out { 2 - k } else { k };
            c.rim[j] = if across.len() == 1 {
                self.seam_is_cut(shape, edge, frame, region)
                    || self.overlap_is_interior(shape, edge, frame)
            } else {
                across.iter().any(|&n| {
                    n as usize != tri
                        && region.binary_search(&(first + n)).is_err()
                        && self.fsd_triangle(shape, n).faces_beam(frame)
                })
            };
        }
        c
    }
}
