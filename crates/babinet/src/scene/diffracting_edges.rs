//! Index of the only mesh edges that can ever diffract, for the FSD early exit
//! (issue 3 item 4, docs/performance.md "FSD BSDF", lever 3).
//!
//! FSD Alg. 1 (as run by `Aperture::build`) reports an edge when exactly one
//! beam-facing triangle of the search region uses it. An edge whose two welded triangles (same
//! mesh) *agree* on facing the beam is used 0 or 2 times — both in the region and facing (2),
//! the far one outside the region (a cut: `rim`, 0), neither facing (0) — so it never counts,
//! whatever other meshes add (a count of exactly one is needed). Only these can count:
//!
//! - **always**: mesh borders, non-manifold edges, edges of degenerate triangles;
//! - **creases**: the two neighbours' normals differ, so for *some* beam directions one faces
//!   the beam and the other does not (a silhouette). Pooled like flat edges (below) into
//!   patches along a crease line whose normal pairs agree within [`FLAT_BAND`], with both
//!   representative normals and widened margins: the leaf test decides "surely agree" (both
//!   face the beam, or both do not) for the query direction;
//! - **flat edges** (neighbours coplanar within [`FLAT_BAND`]): they disagree only for beams
//!   grazing the plane, |n̂·ẑ| ≤ band. They are not stored one by one but pooled into patches of
//!   up to [`PATCH_EDGES`] with one bound, one axis and one band (a normal cone), so a finely
//!   tessellated wall costs a few bytes per edge and is culled in one test per node.
//!
//! Per edge the stored box is the bound of its adjacent triangles: the full path counts an
//! edge only through a triangle that meets the search ball, so "an edge of a triangle that
//! touches the ball" is found conservatively. Nodes of a binary BVH (median split) carry the
//! union box and a normal cone (axis a, band s: every entry that may disagree has |a·ẑ| ≤ s),
//! so both far and beam-agreeing subtrees are skipped. Queries allocate nothing.
//!
//! The index is conservative only: edges shared by different meshes (two sheets with a
//! coincident border) stay "always" edges here and are resolved by the full construction.
//!
//! Small indices (≤ [`FLAT_ENTRIES`] entries: a Cornell box of a few huge triangles, whose boxes
//! each span a wall, so the tree culls little) are also stored in lanes of four and scanned
//! whole: box, cone, crease-facing and line tests four at a time in f32, each widened by a
//! bound on its rounding so it keeps every entry the f64 tests keep (the Fig. 8 box: 2× faster
//! per query), or sixteen at a time where the CPU has AVX-512F (`diffracting_edges_wide.rs`,
//! deciding exactly as four; −40 % per query again). The lanes hold the largest boxes first, so
//! a query's ball misses whole later groups (`lane_order`).

use super::border_partners::{BorderPartners, SeamPartner};
use crate::accel::simd::F4;
use crate::geometry::adjacency::{EdgeAdjacency, NO_EDGE};
use crate::geometry::TriangleMesh;
use crate::optics::fsd::{segment_distance_to_origin, ScreenFrame};
use glam::{DVec3, Vec3};

/// Margin on |n̂·ẑ|·sin θ₀ for "edge-on": 10³ × aperture.rs `EDGE_ON_SINE` (10⁻⁹, a triangle is
/// edge-on when |n·ẑ| ≤ 10⁻⁹·|e₁||e₂|), so a triangle outside the margin is surely front- or
/// back-facing (guarded by the test `margin_covers_the_edge_on_threshold`).
pub const EDGE_ON_MARGIN: f64 = 1e-6;
/// Absolute slack on every |n̂·ẑ| bound: unit normals are stored in f32 (error ≤ √3·2⁻²⁴ ≈
/// 1.0·10⁻⁷ per vector) and `project_front_facing` computes n·ẑ in f64 (≈ 10⁻¹⁵ relative).
const NORMAL_SLACK: f64 = 1e-6;
/// Edges whose silhouette band (|n̂·ẑ| below which the two neighbours may disagree) is at most
/// this are flat and pooled into patches: 10⁻³ ≈ a dihedral of 0.06°, far above f32 noise of
/// rotated walls (≈ 10⁻⁷), far below real tessellated curvature (a 64-gon cylinder: 0.1).
pub const FLAT_BAND: f64 = 1e-3;
/// Flat edges per patch: ≈ a 6×6-quad tile (32–64 B of index per 64 edges).
pub const PATCH_EDGES: usize = 64;
/// Crease edges per patch: short enough that the patch's bounding sphere still cuts far crease
/// pieces by the beam's reach (16 σ-sized edges ≈ 3 reaches), long enough to cover a 3σ ball
/// on a σ-tessellated crease with one or two patches.
pub const CREASE_PATCH_EDGES: usize = 16;
/// Crease patches take edges whose ends are within this fraction of the first edge's length
/// of its line: straight creases (box edges) pool, curved ones fall back to short patches.
const CAPSULE_TOLERANCE: f64 = 1e-3;
/// Entries per BVH leaf.
const LEAF_ENTRIES: usize = 4;
/// Relative widening of r² in the box test (f64 rounding of the box distance, ≤ 10⁻¹⁵, and of
/// the BVH's own f64 closest-point test).
const BALL_SLACK: f64 = 1e-6;
/// Relative widening of the edge reach (same `segment_distance_to_origin`, endpoints possibly
/// swapped: ≤ 10⁻¹⁵ relative).
const REACH_SLACK: f64 = 1e-9;
/// Added to node / entry bands at query time (f64 rounding of a·ẑ, ≈ 10⁻¹⁶).
const DOT_SLACK: f64 = 1e-12;
/// Traversal stack: a median-split binary tree over n ≤ 2³² entries is at most 32 deep.
const STACK_DEPTH: usize = 64;

/// How the leaf test decides an individually stored edge.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum EdgeKind {
    /// Border, non-manifold or next to a degenerate triangle: may diffract for any direction.
    Always,
    /// Crease of a closed mesh (back faces culled): facing is the sign of n·ẑ.
    OneSided,
    /// Crease of an open, two-sided sheet: facing is |n·ẑ| > 0.
    TwoSided,
}

/// An always edge (`ends`: its segment, `radius` 0) or a crease patch (a capsule around its
/// collinear edges for the reach test; normals and margins covering all its edges).
#[derive(Debug, Clone, Copy)]
struct EdgeRecord {
    ends: [Vec3; 2],
    radius: f32,
    /// Unit normals of the two triangles (winding order as in `project_front_facing`).
    normals: [Vec3; 2],
    /// Per triangle: |n̂·ẑ| beyond this is surely not edge-on (EDGE_ON_MARGIN / sin θ₀ + slack).
    margins: [f32; 2],
    kind: EdgeKind,
}

/// A BVH entry: one edge (`edge` < `NO_RECORD`) or a patch of flat edges.
#[derive(Debug, Clone, Copy)]
struct Entry {
    lo: Vec3,
    hi: Vec3,
    axis: Vec3,
    /// Every edge of the entry that may diffract along ẑ has |axis·ẑ| ≤ band (∞: any ẑ).
    band: f32,
    edge: u32,
}

const NO_RECORD: u32 = u32::MAX;

/// Binary BVH node; `count > 0`: leaf of entries `first..first + count`; else the left child
/// is the next node and the right child is node `first`.
#[derive(Debug, Clone, Copy)]
struct Node {
    lo: Vec3,
    hi: Vec3,
    axis: Vec3,
    band: f32,
    first: u32,
    count: u32,
}

/// Sizes of a built index (for the one-off cost report).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct DiffractingEdgeStats {
    /// Borders, non-manifold and degenerate-neighbour edges.
    pub always_edges: usize,
    pub crease_edges: usize,
    pub flat_edges: usize,
    pub patches: usize,
    pub nodes: usize,
    /// Heap bytes of the index.
    pub bytes: usize,
}

/// The diffracting-edge index of a set of meshes (a scene's shapes).
#[derive(Debug, Default)]
pub struct DiffractingEdges {
    nodes: Vec<Node>,
    entries: Vec<Entry>,
    edges: Vec<EdgeRecord>,
    /// Small indices (≤ [`FLAT_ENTRIES`] entries, a Cornell box): every entry in groups of four
    /// lanes, tested all at once instead of through the tree (whose nodes cull little when a
    /// few huge triangles bound every entry: the Fig. 8 box's queries visited 19 of 31 nodes).
    flat: Vec<FlatGroup>,
    /// `flat` by sixteen lanes, for CPUs with AVX-512F.
    #[cfg(target_arch = "x86_64")]
    wide: Vec<wide::WideGroup>,
    /// Use `wide` where the CPU can (off: the four-lane scan, for the tests that compare them).
    #[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
    wide_lanes: bool,
    /// Largest |coordinate| of any entry box (the f32 lanes' rounding bound).
    max_abs: f64,
    stats: DiffractingEdgeStats,
}

#[cfg(target_arch = "x86_64")]
#[path = "diffracting_edges_wide.rs"]
mod wide;

/// Entries up to which queries scan `FlatGroup`s instead of the tree.
pub const FLAT_ENTRIES: usize = 64;
/// Absolute slack of the f32 lanes' |n̂·ẑ| tests: f32 unit vectors and a 3-term f32 dot product
/// err by ≤ 4·2⁻²⁴ ≈ 2.4·10⁻⁷ relative to |n̂||ẑ| = 1.
const LANE_DOT_SLACK: f32 = 1e-6;

/// Four entries in lanes (SoA, f32 as stored): box, normal cone, and for crease records their
/// two normals and margins (`kind` 0: no facing test — patches, always edges, padding). Padding
/// lanes have an empty box (lo = +∞, hi = −∞), which every ball misses.
#[derive(Debug, Clone, Copy)]
struct FlatGroup {
    lo: [[f32; 4]; 3],
    hi: [[f32; 4]; 3],
    axis: [[f32; 4]; 3],
    band: [f32; 4],
    normals: [[[f32; 4]; 3]; 2],
    margins: [[f32; 4]; 2],
    kind: [u8; 4],
    /// Records' segment ends and radii (patches: radius +∞), for the lanes' line test.
    ends: [[[f32; 4]; 3]; 2],
    radius: [f32; 4],
    entry: [u32; 4],
}

const LANE_NO_FACING: u8 = 0;
const LANE_ONE_SIDED: u8 = 1;
const LANE_TWO_SIDED: u8 = 2;

impl FlatGroup {
    fn empty() -> FlatGroup {
        FlatGroup {
            lo: [[f32::INFINITY; 4]; 3],
            hi: [[f32::NEG_INFINITY; 4]; 3],
            axis: [[0.0; 4]; 3],
            band: [f32::INFINITY; 4],
            normals: [[[0.0; 4]; 3]; 2],
            margins: [[f32::INFINITY; 4]; 2],
            kind: [LANE_NO_FACING; 4],
            ends: [[[0.0; 4]; 3]; 2],
            radius: [f32::INFINITY; 4],
            entry: [u32::MAX; 4],
        }
    }
}

/// The entries in lanes of four, with each crease record's facing data (see [`FlatGroup`]), in
/// [`lane_order`].
fn flat_groups(entries: &[Entry], edges: &[EdgeRecord]) -> Vec<FlatGroup> {
    let order = lane_order(entries);
    let mut out = Vec::with_capacity(entries.len().div_ceil(4));
    for chunk in order.chunks(4) {
        let mut f = FlatGroup::empty();
        for (l, &index) in chunk.iter().enumerate() {
            let e = &entries[index as usize];
            for a in 0..3 {
                f.lo[a][l] = e.lo[a];
                f.hi[a][l] = e.hi[a];
                f.axis[a][l] = e.axis[a];
            }
            f.band[l] = e.band;
            f.entry[l] = index;
            if e.edge != NO_RECORD {
                let r = &edges[e.edge as usize];
                for (k, p) in r.ends.iter().enumerate() {
                    for a in 0..3 {
                        f.ends[k][a][l] = p[a];
                    }
                }
                f.radius[l] = r.radius;
                f.kind[l] = match r.kind {
                    EdgeKind::Always => LANE_NO_FACING,
                    EdgeKind::OneSided => LANE_ONE_SIDED,
                    EdgeKind::TwoSided => LANE_TWO_SIDED,
                };
                for (s, n) in r.normals.iter().enumerate() {
                    for a in 0..3 {
                        f.normals[s][a][l] = n[a];
                    }
                    f.margins[s][l] = r.margins[s];
                }
            }
        }
        out.push(f);
    }
    out
}

/// The order in which the scan packs entries into lanes: by box diagonal, largest first (ties
/// in storage order). The entries whose boxes span a wall or the whole room, which nearly every
/// query's ball meets, then share the first groups, and the later groups hold the local boxes
/// that only queries near them meet: a group whose lanes all miss the ball costs its box test
/// alone. The order changes no decision ("any within reach" over the same entries). The Fig. 8
/// box: 1.5 of its 3 sixteen-lane groups pass the box test per query, 2.5 in storage order.
fn lane_order(entries: &[Entry]) -> Vec<u32> {
    let diagonal = |e: &Entry| (e.hi - e.lo).max(Vec3::ZERO).length();
    let mut order: Vec<u32> = (0..entries.len() as u32).collect();
    order.sort_by(|&a, &b| {
        diagonal(&entries[b as usize]).total_cmp(&diagonal(&entries[a as usize]))
    });
    order
}

/// Rounds up to f32 (bands and margins must never shrink).
fn up(x: f64) -> f32 {
    let f = x as f32;
    if (f as f64) < x {
        f.next_up()
    } else {
        f
    }
}

/// min |a ∓ b|: the angle-like distance of two axes up to sign (|a·ẑ| ≤ |b·ẑ| + this).
fn axis_gap(a: DVec3, b: DVec3) -> f64 {
    (a - b).length().min((a + b).length())
}

/// Unit normal (corners 0, 1, 2 as in `project_front_facing`) and the edge-on margin on |n̂·ẑ|;
/// `None` for a degenerate or non-finite triangle (its edges are always kept).
fn normal_and_margin(v: [DVec3; 3]) -> Option<(DVec3, f64)> {
    let (e1, e2) = (v[1] - v[0], v[2] - v[0]);
    let n = e1.cross(e2);
    let sine = n.length() / (e1.length() * e2.length());
    if !(sine > 0.0 && sine.is_finite()) {
        return None;
    }
    let margin = EDGE_ON_MARGIN / sine + NORMAL_SLACK;
    (margin < 1.0).then(|| (n.normalize(), margin))
}

/// Largest angle-like gap (`axis_gap`) between the normals of the triangles a contact or
/// overlap partners, for them to count as one plane: 10⁻⁶, above the f32 rounding of a
/// transformed sheet's normals (≈ 10⁻⁷), and added to the record's edge-on margin.
const PARTNER_PLANE_GAP: f64 = 1e-6;

/// The triangles that border edge `edge` of `shape` lies on ([`BorderPartners::overlapping`]),
/// if they are all open (two-sided) and coplanar: one normal with an edge-on margin covering
/// all of them. (The entry's box stays the own triangle's: the edge is counted only through it.)
fn coplanar_open_partners(
    shapes: &[(&TriangleMesh, &EdgeAdjacency, &[bool])],
    seams: &BorderPartners,
    shape: usize,
    edge: u32,
) -> Option<(DVec3, f64)> {
    let partners = seams.overlapping(shape, edge);
    let first = partners.first()?;
    let normal_of = |p: &SeamPartner| {
        let (mesh, _, sidedness) = shapes[p.shape as usize];
        sidedness[p.triangle as usize]
            .then(|| normal_and_margin(mesh.vertices(p.triangle as usize)))
            .flatten()
    };
    let (n, mut margin) = normal_of(first)?;
    let mut spread = 0.0f64;
    for p in partners {
        let (ni, mi) = normal_of(p)?;
        spread = spread.max(axis_gap(n, ni));
        margin = margin.max(mi);
    }
    (spread <= PARTNER_PLANE_GAP).then_some((n, margin + spread))
}

fn union(a: (Vec3, Vec3), b: (Vec3, Vec3)) -> (Vec3, Vec3) {
    (a.0.min(b.0), a.1.max(b.1))
}

/// Per triangle: its box and (unit normal, edge-on margin), `None` if degenerate.
type TriangleInfo = ((Vec3, Vec3), Option<(DVec3, f64)>);

/// A flat or crease edge before pooling: bound, the two triangles' normals and edge-on margins
/// (creases: in canonical order, see [`canonical_pair`]), silhouette band.
struct PendingEdge {
    lo: Vec3,
    hi: Vec3,
    ends: [Vec3; 2],
    normals: [DVec3; 2],
    margins: [f64; 2],
    band: f64,
    kind: EdgeKind,
}

/// Orders a crease's two normals lexicographically, so all edges along one crease line list
/// them alike and pool into one patch (any order is correct; this one is only faster).
fn canonical_pair(n: [DVec3; 2], m: [f64; 2]) -> ([DVec3; 2], [f64; 2]) {
    if n[1].to_array() < n[0].to_array() {
        ([n[1], n[0]], [m[1], m[0]])
    } else {
        (n, m)
    }
}

impl DiffractingEdges {
    /// Builds the index over `shapes`: (mesh, its welded adjacency, per triangle two-sided =
    /// in an open component, [`EdgeAdjacency::open_components`]). O(E log E) for E edges;
    /// allocates the index once.
    pub fn build(shapes: &[(&TriangleMesh, &EdgeAdjacency, &[bool])]) -> DiffractingEdges {
        Self::build_with_seams(shapes, &BorderPartners::default())
    }

    /// [`DiffractingEdges::build`] with the seams between meshes: a border edge that one
    /// border edge of another mesh of the same sidedness shares is indexed once, as a crease
    /// (or flat edge) between the two meshes' triangles, not as an "always" edge. FSD Alg. 1
    /// welds the two (exact positions), and `Scene::fsd_lobe` treats the far side as a region
    /// cut, so such a seam diffracts only where the two triangles disagree on facing the beam.
    pub fn build_with_seams(
        shapes: &[(&TriangleMesh, &EdgeAdjacency, &[bool])],
        seams: &BorderPartners,
    ) -> DiffractingEdges {
        let mut entries = Vec::new();
        let mut edges = Vec::new();
        let (mut flat, mut creases) = (Vec::new(), Vec::new());
        let mut stats = DiffractingEdgeStats::default();
        for (shape, &(mesh, adjacency, sidedness)) in shapes.iter().enumerate() {
            assert_eq!(
                sidedness.len(),
                mesh.triangle_count(),
                "sidedness per triangle"
            );
            // Per triangle once: its box and (normal, margin).
            let tri: Vec<TriangleInfo> = (0..mesh.triangle_count())
                .map(|t| {
                    let [a, b, c] = mesh.indices[t].map(|i| mesh.positions[i as usize]);
                    (
                        (a.min(b).min(c), a.max(b).max(c)),
                        normal_and_margin(mesh.vertices(t)),
                    )
                })
                .collect();
            let mut seen = vec![false; adjacency.edge_count()];
            for (t0, idx) in mesh.indices.iter().enumerate() {
                for (k, &e) in adjacency.edges_of_triangle(t0 as u32).iter().enumerate() {
                    if e == NO_EDGE || std::mem::replace(&mut seen[e as usize], true) {
                        continue;
                    }
                    let tris = adjacency.triangles_of_edge(e);
                    // The triangles of one edge are in one connected component: one sidedness.
                    let two_sided = sidedness[tris[0] as usize];
                    let (mut lo, mut hi) = tris.iter().map(|&t| tri[t as usize].0).fold(
                        (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
                        union,
                    );
                    let mut pair = match tris {
                        &[a, b] => tri[a as usize].1.zip(tri[b as usize].1),
                        _ => None,
                    };
                    // A seam: the partner mesh's triangle stands in for the missing neighbour.
                    if let (&[a], Some(p)) = (tris, seams.partner(shape, e)) {
                        let (other, _, other_sidedness) = shapes[p.shape as usize];
                        let other_two_sided = other_sidedness[p.triangle as usize];
                        if (p.shape as usize) < shape && other_two_sided == two_sided {
                            continue; // indexed from the partner's side
                        }
                        if other_two_sided == two_sided {
                            let v = other.vertices(p.triangle as usize);
                            let corners = v.map(|x| x.as_vec3());
                            (lo, hi) = union(
                                (lo, hi),
                                (
                                    corners[0].min(corners[1]).min(corners[2]),
                                    corners[0].max(corners[1]).max(corners[2]),
                                ),
                            );
                            pair = tri[a as usize].1.zip(normal_and_margin(v));
                        }
                    }
                    // A contact or overlap (`border_partners`): the other meshes' triangles the
                    // edge lies on stand in for the missing neighbour — the search region cuts
                    // the edge where they all face the beam — when they are open sheets like
                    // this one (facing without orientation) and share one plane.
                    if let (&[a], None, true) = (tris, pair, two_sided) {
                        if let Some(n) = coplanar_open_partners(shapes, seams, shape, e) {
                            pair = tri[a as usize].1.zip(Some(n));
                        }
                    }
                    let Some(((n0, m0), (n1, m1))) = pair else {
                        stats.always_edges += 1;
                        entries.push(Entry {
                            lo,
                            hi,
                            axis: Vec3::ZERO,
                            band: f32::INFINITY,
                            edge: edges.len() as u32,
                        });
                        edges.push(EdgeRecord {
                            ends: [
                                mesh.positions[idx[k] as usize],
                                mesh.positions[idx[(k + 1) % 3] as usize],
                            ],
                            radius: 0.0,
                            normals: [Vec3::ZERO; 2],
                            margins: [f32::INFINITY; 2],
                            kind: EdgeKind::Always,
                        });
                        continue;
                    };
                    // Disagreement on facing needs |n̂ᵢ·ẑ| ≤ |n̂₀ − n̂₁| + max mᵢ for both i (one
                    // of them edge-on, or n·ẑ of opposite signs); two-sided sheets ignore the sign.
                    let (kind, gap) = if two_sided {
                        (EdgeKind::TwoSided, axis_gap(n0, n1))
                    } else {
                        (EdgeKind::OneSided, (n0 - n1).length())
                    };
                    let (normals, margins) = canonical_pair([n0, n1], [m0, m1]);
                    let pending = PendingEdge {
                        lo,
                        hi,
                        ends: [
                            mesh.positions[idx[k] as usize],
                            mesh.positions[idx[(k + 1) % 3] as usize],
                        ],
                        normals,
                        margins,
                        band: gap + m0.max(m1) + NORMAL_SLACK,
                        kind,
                    };
                    if pending.band <= FLAT_BAND {
                        flat.push(pending);
                    } else {
                        creases.push(pending);
                    }
                }
            }
        }
        stats.flat_edges = flat.len();
        stats.crease_edges = creases.len();
        stats.patches = pool(&mut flat, false, &mut entries, &mut edges)
            + pool(&mut creases, true, &mut entries, &mut edges);
        let mut nodes = Vec::with_capacity(2 * entries.len().div_ceil(LEAF_ENTRIES));
        // Top levels by orientation class (entries no direction culls; the others by the
        // dominant component of their axis, sign-agnostic): a box's faces then sit in
        // subtrees with tight normal cones, culled whole next to a crease.
        let class = |e: &Entry| {
            // |axis·ẑ| ≤ 1 < band: never culled by direction (borders, sharp creases).
            if e.band.partial_cmp(&1.0) != Some(std::cmp::Ordering::Less) {
                return 0u8;
            }
            let a = e.axis.abs();
            1 + u8::from(a.y > a.x && a.y >= a.z) + 2 * u8::from(a.z > a.x && a.z > a.y)
        };
        entries.sort_by_key(class);
        let mut groups: Vec<usize> = Vec::new();
        for (i, e) in entries.iter().enumerate() {
            if i == 0 || class(e) != class(&entries[i - 1]) {
                groups.push(0);
            }
            *groups.last_mut().unwrap_or(&mut 0) += 1;
        }
        if !entries.is_empty() {
            build_groups(&mut entries, 0, &groups, &mut nodes);
        }
        nodes.shrink_to_fit();
        entries.shrink_to_fit();
        edges.shrink_to_fit();
        stats.nodes = nodes.len();
        let flat = if entries.len() <= FLAT_ENTRIES {
            flat_groups(&entries, &edges)
        } else {
            Vec::new()
        };
        #[cfg(target_arch = "x86_64")]
        let wide = wide::wide_groups(&flat);
        let max_abs = entries
            .iter()
            .flat_map(|e| [e.lo, e.hi])
            .map(|v| v.abs().max_element() as f64)
            .filter(|m| m.is_finite())
            .fold(0.0, f64::max);
        stats.bytes = nodes.capacity() * size_of::<Node>()
            + entries.capacity() * size_of::<Entry>()
            + edges.capacity() * size_of::<EdgeRecord>()
            + flat.capacity() * size_of::<FlatGroup>();
        #[cfg(target_arch = "x86_64")]
        let bytes_wide = wide.capacity() * size_of::<wide::WideGroup>();
        #[cfg(not(target_arch = "x86_64"))]
        let bytes_wide = 0;
        stats.bytes += bytes_wide;
        DiffractingEdges {
            nodes,
            entries,
            edges,
            flat,
            #[cfg(target_arch = "x86_64")]
            wide,
            wide_lanes: true,
            max_abs,
            stats,
        }
    }

    pub fn stats(&self) -> DiffractingEdgeStats {
        self.stats
    }

    /// Could an edge of a triangle meeting the ball (`center`, `radius`) diffract for light
    /// along `frame.z`, within `reach` of `frame.origin` on the screen? `false` guarantees that
    /// FSD Alg. 1 over the triangles meeting the ball finds no boundary edge. No allocation.
    pub fn any_within_reach(
        &self,
        frame: &ScreenFrame,
        center: DVec3,
        radius: f64,
        reach: f64,
    ) -> bool {
        // Like the BVH's ball query: a negative or NaN radius selects nothing.
        if self.nodes.is_empty() || radius.is_nan() || radius < 0.0 {
            return false;
        }
        // As the BVH's ball query: a radius beyond any scene is the whole scene, and its f32
        // square must stay finite for the lanes' tests (padding lanes carry an infinite gap).
        let radius = radius.min(crate::accel::MAX_BALL_RADIUS as f64);
        let z = frame.z;
        // The bands assume a unit ẑ (ScreenFrame::new normalises); otherwise cull by position only.
        let unit = (z.length_squared() - 1.0).abs() <= 1e-12;
        if !self.flat.is_empty() {
            return self.scan_flat(frame, center, radius, reach, unit);
        }
        self.traverse(frame, center, radius, reach, unit)
    }

    /// [`Self::any_within_reach`] through the tree (any index size; the reference for
    /// [`Self::scan_flat`]).
    fn traverse(
        &self,
        frame: &ScreenFrame,
        center: DVec3,
        radius: f64,
        reach: f64,
        unit: bool,
    ) -> bool {
        let r2 = radius * radius * (1.0 + BALL_SLACK);
        let reach = reach * (1.0 + REACH_SLACK);
        let z = frame.z;
        let outside = |lo: Vec3, hi: Vec3| {
            let gap = (lo.as_dvec3() - center)
                .max(center - hi.as_dvec3())
                .max(DVec3::ZERO);
            // A NaN centre gives a NaN distance: culled, like the BVH's ball query.
            let d2 = gap.length_squared();
            d2.is_nan() || d2 > r2
        };
        let agrees =
            |axis: Vec3, band: f32| unit && axis.as_dvec3().dot(z).abs() > band as f64 + DOT_SLACK;
        let mut stack = [0u32; STACK_DEPTH];
        let mut top = 1usize;
        while top > 0 {
            top -= 1;
            let n = &self.nodes[stack[top] as usize];
            if outside(n.lo, n.hi) || agrees(n.axis, n.band) {
                continue;
            }
            if n.count == 0 {
                let index = stack[top];
                stack[top] = index + 1;
                stack[top + 1] = n.first;
                top += 2;
                continue;
            }
            let range = n.first as usize..(n.first + n.count) as usize;
            for en in &self.entries[range] {
                if outside(en.lo, en.hi) || agrees(en.axis, en.band) {
                    continue;
                }
                if en.edge == NO_RECORD {
                    return true; // a flat patch grazed by the beam
                }
                let rec = &self.edges[en.edge as usize];
                // The facing test first: it is cheaper than the projection.
                if rec.kind != EdgeKind::Always && unit && rec.surely_agrees(z) {
                    continue;
                }
                // Projection on the screen is 1-Lipschitz: every point of the record's edges is
                // within `radius` of its segment, on the screen too.
                let [a, b] = rec.ends.map(|p| frame.project(p.as_dvec3()).0);
                if segment_distance_to_origin(a, b) - rec.radius as f64 <= reach {
                    return true;
                }
            }
        }
        false
    }
}

impl DiffractingEdges {
    /// [`Self::any_within_reach`] over the [`FlatGroup`]s: the box, cone and crease-facing tests
    /// of four entries at once in f32, each widened by a bound on its f32 rounding (so it keeps
    /// every entry the tree's f64 tests keep), then the tree's exact reach test per survivor.
    fn scan_flat(
        &self,
        frame: &ScreenFrame,
        center: DVec3,
        radius: f64,
        reach: f64,
        unit: bool,
    ) -> bool {
        if !center.is_finite() {
            return false; // the tree's NaN distance culls every entry
        }
        let reach = reach * (1.0 + REACH_SLACK);
        // Per axis, the f32 gap max(lo − c, c − hi, 0) errs by ≤ |c − c₃₂| + one rounding of
        // the difference ≤ 3·M·2⁻²⁴ (M bounds |c|, |lo|, |hi|); over three axes ≤ √3 times
        // that < M·2⁻²¹. Squares and sum add ≤ 3·2⁻²⁴ relative: the threshold covers both.
        let m = center.abs().max_element().max(self.max_abs);
        let padded = radius * (1.0 + BALL_SLACK) + m * 2f64.powi(-21);
        let r2s = up(padded * padded * (1.0 + 2f64.powi(-20)));
        let r2 = F4::splat(r2s);
        let c = center.as_vec3().to_array().map(F4::splat);
        let zero = F4::splat(0.0);
        let zf = frame.z.as_vec3().to_array().map(F4::splat);
        let dot = |v: &[[f32; 4]; 3]| {
            F4::load(&v[0])
                .mul(zf[0])
                .add(F4::load(&v[1]).mul(zf[1]))
                .add(F4::load(&v[2]).mul(zf[2]))
        };
        let abs = |x: F4| F4::max_keep(x, zero.sub(x));
        let slack = F4::splat(LANE_DOT_SLACK);
        // The lanes' line test in f32, on the screen axes and the ends relative to the f32
        // centre (the exact test projects on the f64 origin). Ends and centre are within 2√3·m
        // of each other, so each projected end errs by < 2⁷·2⁻²⁴·m (the centre's rounding, the
        // difference, the axis, the dot product). If the true segment is within T of O, the
        // computed one is within T + that, so is its line, and the computed |a × e|/|e| exceeds
        // the line's distance by < 2⁵·2⁻²⁴·m: a margin m·2⁻¹⁶ on T keeps every such lane, and
        // 2⁻¹⁰ on the squared bound covers the rounding of |e|²T².
        let xf = frame.x.as_vec3().to_array().map(F4::splat);
        let yf = frame.y.as_vec3().to_array().map(F4::splat);
        let line_reach_s = up(reach + m * 2f64.powi(-16));
        let line_rel_s = 1.0 + 2f32.powi(-10);
        // Bounds this small may have lost their value to underflow: no line test there.
        let tiny_s = 1e-30f32;
        let (line_reach, line_rel, tiny) = (
            F4::splat(line_reach_s),
            F4::splat(line_rel_s),
            F4::splat(tiny_s),
        );
        // The exact f64 test of a lane that survived: true if it decides "within reach".
        // Padding lanes (entry u32::MAX) fail the box test by their infinite gap —
        // unless the squared radius itself overflowed f32 (coordinates ≳ 4·10²⁵, which the
        // loaders refuse, but the index must not read out of bounds for them).
        let exact = |entry: u32| {
            let Some(en) = self.entries.get(entry as usize) else {
                return false;
            };
            if en.edge == NO_RECORD {
                return true; // a flat patch grazed by the beam
            }
            let rec = &self.edges[en.edge as usize];
            let [a, b] = rec.ends.map(|p| frame.project(p.as_dvec3()).0);
            segment_distance_to_origin(a, b) - rec.radius as f64 <= reach
        };
        #[cfg(target_arch = "x86_64")]
        if self.wide_lanes && wide::available() {
            let q = wide::LaneQuery {
                center: center.as_vec3().to_array(),
                r2: r2s,
                unit,
                z: frame.z.as_vec3().to_array(),
                x: frame.x.as_vec3().to_array(),
                y: frame.y.as_vec3().to_array(),
                dot_slack: LANE_DOT_SLACK,
                line_reach: line_reach_s,
                line_rel: line_rel_s,
                tiny: tiny_s,
            };
            // SAFETY: the CPU supports AVX-512F (checked at run time).
            return unsafe { wide::scan(&self.wide, &q, exact) };
        }
        for g in &self.flat {
            let mut d2 = zero;
            for (a, &ca) in c.iter().enumerate() {
                let gap = F4::max_keep(
                    F4::max_keep(F4::load(&g.lo[a]).sub(ca), ca.sub(F4::load(&g.hi[a]))),
                    zero,
                );
                d2 = d2.add(gap.mul(gap));
            }
            // Lanes whose box meets the ball (padding lanes never do: their gap is +∞).
            let mut live = d2.le_mask(r2);
            if live == 0 {
                continue;
            }
            if unit {
                // Cone: every edge that may disagree has |axis·ẑ| ≤ band.
                live &= abs(dot(&g.axis)).le_mask(F4::load(&g.band).add(slack));
                // Crease records whose two triangles surely agree on facing the beam.
                let u = [dot(&g.normals[0]), dot(&g.normals[1])];
                let m = [0, 1].map(|s| F4::load(&g.margins[s]).add(slack));
                let both_far = abs(u[0]).le_mask(m[0]) | abs(u[1]).le_mask(m[1]);
                let neg_m = [zero.sub(m[0]), zero.sub(m[1])];
                let both_back = u[0].lt_mask(neg_m[0]) & u[1].lt_mask(neg_m[1]);
                let both_front = m[0].lt_mask(u[0]) & m[1].lt_mask(u[1]);
                for l in 0..4 {
                    let agree = match g.kind[l] {
                        LANE_TWO_SIDED => both_far >> l & 1 == 0,
                        LANE_ONE_SIDED => (both_back | both_front) >> l & 1 == 1,
                        _ => false,
                    };
                    if agree {
                        live &= !(1 << l);
                    }
                }
            }
            if live != 0 {
                // The record's segment is at least as far from O on the screen as its line:
                // lanes whose line is surely beyond reach + radius leave before the exact f64
                // test (2-D cross product against the length, squared: no division or root).
                let end = |k: usize, a: usize| F4::load(&g.ends[k][a]).sub(c[a]);
                let on = |k: usize, axis: &[F4; 3]| {
                    end(k, 0)
                        .mul(axis[0])
                        .add(end(k, 1).mul(axis[1]))
                        .add(end(k, 2).mul(axis[2]))
                };
                let (ax, ay, bx, by) = (on(0, &xf), on(0, &yf), on(1, &xf), on(1, &yf));
                let (ex, ey) = (bx.sub(ax), by.sub(ay));
                let cross = ax.mul(ey).sub(ay.mul(ex));
                let t = F4::load(&g.radius).add(line_reach);
                let bound = ex.mul(ex).add(ey.mul(ey)).mul(t).mul(t).mul(line_rel);
                live &= !(bound.lt_mask(cross.mul(cross)) & tiny.le_mask(bound));
            }
            while live != 0 {
                let l = live.trailing_zeros() as usize;
                live &= live - 1;
                if exact(g.entry[l]) {
                    return true;
                }
            }
        }
        false
    }
}

impl EdgeRecord {
    /// Both triangles of every edge of the record surely face the beam, or surely both do not
    /// (margins cover the edge-on threshold, the patch's spread of normals and rounding).
    fn surely_agrees(&self, z: DVec3) -> bool {
        let u = self.normals.map(|n| n.as_dvec3().dot(z));
        let m = self.margins.map(f64::from);
        match self.kind {
            EdgeKind::Always => false,
            EdgeKind::TwoSided => u[0].abs() > m[0] && u[1].abs() > m[1],
            EdgeKind::OneSided => (u[0] < -m[0] && u[1] < -m[1]) || (u[0] > m[0] && u[1] > m[1]),
        }
    }
}

/// Distance from `p` to the segment [a, b].
fn point_segment_distance(p: DVec3, a: DVec3, b: DVec3) -> f64 {
    let e = b - a;
    let len2 = e.length_squared();
    let t = if len2 > 0.0 {
        ((p - a).dot(e) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    p.distance(a + e * t)
}

/// Pools edges into patches of up to PATCH_EDGES, in Morton order of their box centres; a new
/// patch starts when a normal leaves the patch's first normals by more than FLAT_BAND (or the
/// sidedness changes). Flat patches are entries with a normal cone only; crease patches also
/// get a record with the first edge's normals and margins widened by the patch's spread.
/// Returns the patch count.
fn pool(
    list: &mut [PendingEdge],
    crease: bool,
    entries: &mut Vec<Entry>,
    records: &mut Vec<EdgeRecord>,
) -> usize {
    if list.is_empty() {
        return 0;
    }
    let (lo, hi) = list.iter().fold(
        (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
        |acc, f| union(acc, (f.lo, f.hi)),
    );
    let scale = (hi - lo).max(Vec3::splat(f32::MIN_POSITIVE));
    let morton = |f: &PendingEdge| {
        let c = (((f.lo + f.hi) * 0.5 - lo) / scale).clamp(Vec3::ZERO, Vec3::ONE) * 1023.0;
        let spread = |x: f32| {
            let mut v = x as u32 & 0x3ff;
            v = (v | (v << 16)) & 0x0300_00ff;
            v = (v | (v << 8)) & 0x0300_f00f;
            v = (v | (v << 4)) & 0x030c_30c3;
            (v | (v << 2)) & 0x0924_9249
        };
        spread(c.x) | (spread(c.y) << 1) | (spread(c.z) << 2)
    };
    list.sort_by_cached_key(morton);
    let mut patches = 0;
    let mut i = 0;
    while i < list.len() {
        let first = &list[i];
        let reps = first.normals.map(|n| n.as_vec3());
        let r = reps.map(|n| n.as_dvec3());
        let kind = first.kind;
        let signed = crease && kind == EdgeKind::OneSided;
        let gap = |a: DVec3, b: DVec3| {
            if signed {
                (a - b).length()
            } else {
                axis_gap(a, b)
            }
        };
        let mut bound = (first.lo, first.hi);
        // Crease patches stay (nearly) collinear: a capsule around the first edge's line.
        let p0 = first.ends[0].as_dvec3();
        let dir = (first.ends[1].as_dvec3() - p0).normalize_or_zero();
        let off_line = |p: Vec3| {
            let d = p.as_dvec3() - p0;
            (d - dir * d.dot(dir)).length()
        };
        let line_tolerance = CAPSULE_TOLERANCE * first.ends[0].distance(first.ends[1]) as f64;
        let (mut s_min, mut s_max) = (f64::INFINITY, f64::NEG_INFINITY);
        let max_edges = if crease {
            CREASE_PATCH_EDGES
        } else {
            PATCH_EDGES
        };
        let (mut band, mut spread, mut margin) = (0.0f64, [0.0f64; 2], [0.0f64; 2]);
        let mut j = i;
        while j < list.len() && j - i < max_edges {
            let e = &list[j];
            let g = [gap(r[0], e.normals[0]), gap(r[1], e.normals[1])];
            // The first edge always joins its own patch: its tests against itself can fail in
            // rounding (an edge of denormal length has no direction, so its own ends lie "off"
            // its line), and a patch without it would never advance `i`.
            if j > i
                && (e.kind != kind
                    || g[0] > FLAT_BAND
                    || (crease && g[1] > FLAT_BAND)
                    || (crease && e.ends.iter().any(|&p| off_line(p) > line_tolerance)))
            {
                break;
            }
            bound = union(bound, (e.lo, e.hi));
            for p in e.ends {
                let t = (p.as_dvec3() - p0).dot(dir);
                (s_min, s_max) = (s_min.min(t), s_max.max(t));
            }
            band = band.max(e.band + axis_gap(r[0], e.normals[0]));
            for s in 0..2 {
                spread[s] = spread[s].max(g[s]);
                margin[s] = margin[s].max(e.margins[s]);
            }
            j += 1;
        }
        let edge = if crease {
            let ends = [s_min, s_max].map(|t| (p0 + dir * t).as_vec3());
            let (a, b) = (ends[0].as_dvec3(), ends[1].as_dvec3());
            let radius = list[i..j]
                .iter()
                .flat_map(|e| e.ends)
                .map(|p| point_segment_distance(p.as_dvec3(), a, b))
                .fold(0.0, f64::max);
            records.push(EdgeRecord {
                ends,
                radius: up(radius * (1.0 + 1e-9) + 1e-30),
                normals: reps,
                margins: [0, 1].map(|s| up(margin[s] + spread[s] + NORMAL_SLACK)),
                kind,
            });
            (records.len() - 1) as u32
        } else {
            NO_RECORD
        };
        entries.push(Entry {
            lo: bound.0,
            hi: bound.1,
            axis: reps[0],
            band: up(band + NORMAL_SLACK),
            edge,
        });
        patches += 1;
        i = j;
    }
    patches
}

/// Builds the subtree over `entries` (whose first entry has global index `offset`), depth
/// first; returns nothing, the node is `nodes[len before the call]`.
fn build_node(entries: &mut [Entry], offset: usize, nodes: &mut Vec<Node>) {
    let me = push_node(entries, offset, nodes);
    if entries.len() <= LEAF_ENTRIES {
        return;
    }
    let mid = match sah_split(entries) {
        Some((dim, plane)) => partition(entries, |e| centre2(e, dim) < plane),
        None => 0,
    };
    // No useful plane (all centres equal, or one side empty): halve by count.
    let mid = if mid == 0 || mid == entries.len() {
        let dim = widest_centre_axis(entries);
        let mid = entries.len() / 2;
        entries.select_nth_unstable_by(mid, |a, b| centre2(a, dim).total_cmp(&centre2(b, dim)));
        mid
    } else {
        mid
    };
    let (left, right) = entries.split_at_mut(mid);
    build_node(left, offset, nodes);
    let right_index = nodes.len() as u32;
    build_node(right, offset + mid, nodes);
    nodes[me].first = right_index;
    nodes[me].count = 0;
}

/// Twice the centre of an entry's box along `dim`.
fn centre2(e: &Entry, dim: usize) -> f32 {
    e.lo[dim] + e.hi[dim]
}

/// Bounds of the entries' (doubled) centres.
fn centre_bounds(entries: &[Entry]) -> (Vec3, Vec3) {
    entries.iter().fold(
        (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
        |acc, e| {
            let c = e.lo + e.hi;
            (acc.0.min(c), acc.1.max(c))
        },
    )
}

fn widest_centre_axis(entries: &[Entry]) -> usize {
    let (lo, hi) = centre_bounds(entries);
    let ext = hi - lo;
    if ext.x >= ext.y && ext.x >= ext.z {
        0
    } else if ext.y >= ext.z {
        1
    } else {
        2
    }
}

/// Moves the entries with `left` true to the front (order otherwise arbitrary but
/// deterministic); returns how many.
fn partition(entries: &mut [Entry], left: impl Fn(&Entry) -> bool) -> usize {
    let mut i = 0;
    for j in 0..entries.len() {
        if left(&entries[j]) {
            entries.swap(i, j);
            i += 1;
        }
    }
    i
}

/// Surface area of a box (0 for an empty one).
fn area(b: (Vec3, Vec3)) -> f64 {
    let d = (b.1 - b.0).max(Vec3::ZERO).as_dvec3();
    2.0 * (d.x * d.y + d.y * d.z + d.z * d.x)
}

/// Bins per axis of the split search.
const SAH_BINS: usize = 16;

/// The plane (axis, doubled centre coordinate) with the least surface-area cost
/// A_left·n_left + A_right·n_right over [`SAH_BINS`] bins of box centres per axis (binned SAH,
/// Wald 2007), `None` if the centres do not spread. Entry boxes are the boxes of the triangles
/// next to an edge: a 2-triangle wall's edges all have the wall's box, so a median split would
/// pair perpendicular walls into nodes as large as the room, which no ball query culls; the
/// area cost keeps each wall's entries together.
fn sah_split(entries: &[Entry]) -> Option<(usize, f32)> {
    let (clo, chi) = centre_bounds(entries);
    let empty = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
    let mut best: Option<(f64, usize, f32)> = None;
    for dim in 0..3 {
        let (lo, ext) = (clo[dim], chi[dim] - clo[dim]);
        if ext.is_nan() || ext <= 0.0 {
            continue;
        }
        let bin_of = |e: &Entry| {
            (((centre2(e, dim) - lo) / ext * SAH_BINS as f32) as usize).min(SAH_BINS - 1)
        };
        let mut boxes = [empty; SAH_BINS];
        let mut counts = [0usize; SAH_BINS];
        for e in entries {
            let b = bin_of(e);
            boxes[b] = union(boxes[b], (e.lo, e.hi));
            counts[b] += 1;
        }
        let mut suffix = [(0.0f64, 0usize); SAH_BINS];
        let (mut acc, mut n) = (empty, 0);
        for b in (1..SAH_BINS).rev() {
            acc = union(acc, boxes[b]);
            n += counts[b];
            suffix[b] = (area(acc), n);
        }
        let (mut acc, mut n) = (empty, 0);
        for b in 0..SAH_BINS - 1 {
            acc = union(acc, boxes[b]);
            n += counts[b];
            let (ar, nr) = suffix[b + 1];
            if n == 0 || nr == 0 {
                continue;
            }
            let cost = area(acc) * n as f64 + ar * nr as f64;
            if best.is_none_or(|(c, _, _)| cost < c) {
                let plane = lo + ext * (b + 1) as f32 / SAH_BINS as f32;
                best = Some((cost, dim, plane));
            }
        }
    }
    best.map(|(_, dim, plane)| (dim, plane))
}

/// Pushes the node over `entries` (a leaf until children are attached); returns its index.
fn push_node(entries: &[Entry], offset: usize, nodes: &mut Vec<Node>) -> usize {
    let (lo, hi) = entries.iter().fold(
        (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
        |acc, e| union(acc, (e.lo, e.hi)),
    );
    let (axis, band) = cone(entries);
    nodes.push(Node {
        lo,
        hi,
        axis,
        band,
        first: offset as u32,
        count: entries.len() as u32,
    });
    nodes.len() - 1
}

/// Builds a tree whose top levels separate consecutive `groups` (their sizes), each group a
/// spatial subtree of [`build_node`].
fn build_groups(entries: &mut [Entry], offset: usize, groups: &[usize], nodes: &mut Vec<Node>) {
    if groups.len() <= 1 {
        return build_node(entries, offset, nodes);
    }
    let me = push_node(entries, offset, nodes);
    let h = groups.len() / 2;
    let mid: usize = groups[..h].iter().sum();
    let (left, right) = entries.split_at_mut(mid);
    build_groups(left, offset, &groups[..h], nodes);
    let right_index = nodes.len() as u32;
    build_groups(right, offset + mid, &groups[h..], nodes);
    nodes[me].first = right_index;
    nodes[me].count = 0;
}

/// Normal cone of entries: axis = sign-aligned mean of their axes, band = max(band + gap).
fn cone(entries: &[Entry]) -> (Vec3, f32) {
    if entries.iter().any(|e| !e.band.is_finite()) {
        return (Vec3::ZERO, f32::INFINITY);
    }
    let a0 = entries[0].axis.as_dvec3();
    let sum: DVec3 = entries
        .iter()
        .map(|e| {
            let a = e.axis.as_dvec3();
            if a.dot(a0) < 0.0 {
                -a
            } else {
                a
            }
        })
        .sum();
    let axis = sum.try_normalize().unwrap_or(a0).as_vec3();
    let a = axis.as_dvec3();
    let band = entries
        .iter()
        .map(|e| e.band as f64 + axis_gap(a, e.axis.as_dvec3()))
        .fold(0.0, f64::max);
    (axis, up(band + DOT_SLACK))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::optics::fsd::CandidateTriangle;

    fn grid(n: u32, h: f32) -> TriangleMesh {
        let mut positions = Vec::new();
        for j in 0..=n {
            for i in 0..=n {
                let (u, v) = (i as f32 / n as f32, j as f32 / n as f32);
                positions.push(Vec3::new(-h + 2.0 * h * u, -h + 2.0 * h * v, 0.0));
            }
        }
        let id = |i: u32, j: u32| j * (n + 1) + i;
        let mut indices = Vec::new();
        for j in 0..n {
            for i in 0..n {
                indices.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
                indices.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
            }
        }
        TriangleMesh {
            positions,
            indices,
            ..Default::default()
        }
    }

    /// A closed box (creases of a one-sided mesh, flat faces), a tessellated open sheet
    /// (borders, flat patches) and an open tent (a two-sided crease): the lane scan keeps every
    /// entry the tree keeps (its f32 tests are widened), and answers the same on all but a few
    /// of 20 000 random queries, grazing and axis-aligned directions included.
    #[test]
    fn lane_scan_agrees_with_the_tree() {
        let cube = {
            let v: Vec<Vec3> = (0..8)
                .map(|i| Vec3::new((i & 1) as f32, (i >> 1 & 1) as f32, (i >> 2 & 1) as f32) * 40.0)
                .collect();
            let q = |a: u32, b: u32, c: u32, d: u32| [[a, b, c], [a, c, d]];
            let indices = [
                q(0, 2, 3, 1),
                q(4, 5, 7, 6),
                q(0, 1, 5, 4),
                q(2, 6, 7, 3),
                q(0, 4, 6, 2),
                q(1, 3, 7, 5),
            ]
            .concat();
            TriangleMesh {
                positions: v,
                indices,
                ..Default::default()
            }
        };
        let mut sheet = grid(4, 30.0);
        for p in &mut sheet.positions {
            *p += Vec3::new(100.0, 0.0, 10.0);
        }
        let tent = TriangleMesh {
            positions: vec![
                Vec3::new(-60.0, 0.0, 0.0),
                Vec3::new(-60.0, 30.0, 0.0),
                Vec3::new(-40.0, 0.0, 20.0),
                Vec3::new(-40.0, 30.0, 20.0),
                Vec3::new(-20.0, 0.0, 0.0),
                Vec3::new(-20.0, 30.0, 0.0),
            ],
            indices: vec![[0, 2, 3], [0, 3, 1], [2, 4, 5], [2, 5, 3]],
            ..Default::default()
        };
        let adj: Vec<EdgeAdjacency> = [&cube, &sheet, &tent]
            .iter()
            .map(|m| EdgeAdjacency::new(m))
            .collect();
        // Sidedness per triangle from the components: the cube closed, sheet and tent open.
        let sides: Vec<Vec<bool>> = adj.iter().map(|a| a.open_components()).collect();
        assert!(!sides[0].iter().any(|&o| o) && sides[1..].iter().flatten().all(|&o| o));
        let shapes = [
            (&cube, &adj[0], sides[0].as_slice()),
            (&sheet, &adj[1], sides[1].as_slice()),
            (&tent, &adj[2], sides[2].as_slice()),
        ];
        let idx = DiffractingEdges::build(&shapes);
        assert!(!idx.flat.is_empty() && idx.entries.len() <= FLAT_ENTRIES);
        let mut idx4 = DiffractingEdges::build(&shapes);
        idx4.wide_lanes = false;
        let mut state = 7u64;
        let mut u = || {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let (mut agree, mut n) = (0, 0);
        for i in 0..20_000 {
            let o = DVec3::new(200.0 * u() - 80.0, 100.0 * u() - 30.0, 100.0 * u() - 30.0);
            let mut z = DVec3::new(2.0 * u() - 1.0, 2.0 * u() - 1.0, 2.0 * u() - 1.0);
            match i % 4 {
                // Axis-aligned and grazing: the facing and cone tests at their margins.
                0 => z = [DVec3::X, DVec3::NEG_Y, DVec3::Z][i / 4 % 3],
                1 => z = DVec3::new(z.x, z.y, 1e-7 * z.z),
                _ => {}
            }
            let Some(z) = z.try_normalize() else { continue };
            let frame = ScreenFrame::new(o, z, any_up(z));
            let (radius, reach) = (40.0 * u(), 60.0 * u());
            let tree = idx.traverse(&frame, o, radius, reach, true);
            let lanes = idx.scan_flat(&frame, o, radius, reach, true);
            // Sixteen lanes (where the CPU has AVX-512F) decide exactly as four.
            let four = idx4.scan_flat(&frame, o, radius, reach, true);
            assert_eq!(lanes, four, "16 and 4 lanes differ at {o} {z}");
            assert!(
                lanes || !tree,
                "the lanes dropped an entry the tree keeps at {o} {z}"
            );
            if lanes != tree {
                eprintln!(
                    "differ: case {} o {o} z {z} r {radius} reach {reach}",
                    i % 4
                );
            }
            agree += usize::from(lanes == tree);
            n += 1;
        }
        // Only where the f32 widening (10⁻⁶ on |n̂·ẑ|, vs the tree's 10⁻¹²) keeps a grazing
        // entry the f64 test just culls: both answers are valid early exits ("maybe").
        assert!(n - agree <= n / 1000, "{} of {n} queries differ", n - agree);
    }

    fn any_up(z: DVec3) -> DVec3 {
        if z.x.abs() < 0.9 {
            DVec3::X
        } else {
            DVec3::Y
        }
    }

    #[test]
    fn margin_covers_the_edge_on_threshold() {
        // A right triangle (sin θ₀ = 1) tilted so |n̂·ẑ| = EDGE_ON_MARGIN still faces the beam:
        // aperture.rs's edge-on threshold is below the margin.
        let c = EDGE_ON_MARGIN;
        let z = DVec3::new(0.0, -(1.0 - c * c).sqrt(), -c);
        let frame = ScreenFrame::new(DVec3::ZERO, z, DVec3::X);
        let t = CandidateTriangle::new([DVec3::ZERO, DVec3::X, DVec3::Y], false);
        assert!((z.dot(DVec3::Z) + c).abs() < 1e-15);
        assert!(t.faces_beam(&frame));
    }

    #[test]
    fn wall_pools_interior_edges_and_keeps_borders() {
        let m = grid(20, 100.0);
        let a = EdgeAdjacency::new(&m);
        let idx = DiffractingEdges::build(&[(&m, &a, &vec![true; m.triangle_count()])]);
        let s = idx.stats();
        assert_eq!(s.always_edges, 80);
        assert_eq!(s.crease_edges, 0);
        assert_eq!(s.flat_edges, a.edge_count() - 80);
        assert!(s.patches <= s.flat_edges.div_ceil(PATCH_EDGES) * 2, "{s:?}");
        let frame = |x: f64, z: DVec3| ScreenFrame::new(DVec3::new(x, 0.0, 0.0), z, DVec3::Y);
        let down = DVec3::NEG_Z;
        assert!(!idx.any_within_reach(&frame(0.0, down), DVec3::ZERO, 30.0, 50.0));
        let near = DVec3::new(95.0, 0.0, 0.0);
        assert!(idx.any_within_reach(&frame(95.0, down), near, 30.0, 50.0));
        // Grazing the wall: flat edges may become silhouettes (edge-on neighbours).
        let graze = DVec3::new(1.0, 0.0, -1e-7).normalize();
        assert!(idx.any_within_reach(&frame(0.0, graze), DVec3::ZERO, 30.0, 50.0));
        assert!(DiffractingEdges::default().stats() == DiffractingEdgeStats::default());
    }
}
