//! Border edges that two meshes share: the seams of scenes assembled from separate shapes (a
//! Cornell box of six `rectangle`s, a city whose walls and roofs are separate meshes).
//!
//! Each mesh's own adjacency (`geometry::adjacency`) sees such a seam as a mesh border. FSD
//! Alg. 1 welds across meshes by position, so a seam whose two triangles both lie in the search
//! region is interior — but when only one of them does (the hit is more than the search radius
//! from the other mesh, yet the seam is within the beam's reach on the screen), the seam looked
//! like a boundary: a false diffracting edge along every box corner, and a full construction at
//! every hit near one. Pairing the border edges across meshes lets the search region treat the
//! far side as a region cut (`CandidateTriangle::rim`), exactly as it does inside one mesh, and
//! lets the diffracting-edge index treat a seam as a crease instead of an "always" edge.
//!
//! Pairing uses exact position equality (±0 alike), like the per-mesh adjacency, so every pair
//! found here is also welded by FSD Alg. 1 (whose tolerance is > 0). A seam used by three or
//! more border edges (a T-junction of sheets) has no partner: it stays a border everywhere.
//!
//! **Overlaps.** Walls tessellated differently (a subdivided wall against a 2-triangle
//! `rectangle`) meet along borders that share a line but not their vertices: Alg. 1 cannot weld
//! them, and each side looked like a boundary — false diffraction along such a corner. Border
//! edges on one axis-parallel line (the other two coordinates bitwise equal, so collinearity is
//! exact, no tolerance) whose overlapping edges from other meshes cover them completely are
//! recorded as *overlaps* ([`BorderPartners::overlapping`]); the search region drops such an
//! edge when every overlapping partner faces the beam (`Scene::overlap_is_interior`), since the
//! obstacle then continues across it. Lines of any other direction keep exact matching only.
//!
//! **Contacts.** A border edge that lies on other meshes' triangles — a screen standing on an
//! unsplit floor (its foot inside a floor triangle), a wall whose border rests on a bigger
//! wall, a box corner of rotated walls tessellated differently, a building's open base on the
//! ground — is no free edge either: the obstacle continues across it wherever those triangles
//! face the beam. A border edge with neither a seam nor an overlap whose segment lies, within
//! the f32 rounding of its coordinates ([`CONTACT_TOLERANCE_UNITS`]), in the planes and inside
//! the (closed) triangles of other triangles that together cover it is recorded like an
//! overlap, with those triangles as its partners ([`BorderPartners::build_with_contacts`];
//! Alg. 1 cannot weld a T-junction: the other triangle has no edge there). A partner in the
//! edge's own plane counts only where it continues beyond the edge: a sheet lying flush on
//! another's border (both on the same side of it) leaves that border the obstacle's edge.
//! Partners that never face any beam (slivers, edge-on for every direction) do not count.

use super::render_scene::Scene;
use crate::geometry::adjacency::EdgeAdjacency;
use crate::geometry::TriangleMesh;
use crate::optics::fsd::ScreenFrame;
use glam::{DVec3, Vec3};

/// How far off another triangle — off its plane, or outside its sides — a border edge may lie
/// and still count as lying on it, in units of 2⁻²⁴·M (½ f32 ulp ≤ this unit), M the rounding
/// scale there: the larger of the edge's ends' max |coordinate| and the triangle's vertices'
/// max |coordinate| mixed by the ends' barycentric weights (`rounding_scale`). That covers the
/// rounding of transformed f32 vertices (½ ulp each) and of the plane through three of them.
/// It follows the coordinates, not the triangles' size: 8 units are 0.005 λ in the Fig. 8 box
/// (5.5 mm; its screens keep a 5 λ gap to the walls on purpose), and 0.048 (1.2 λ at λ = 0.04)
/// inside a floor triangle with corners 10⁵ from the origin, whose f32 corners are 0.008 apart.
pub const CONTACT_TOLERANCE_UNITS: f64 = 8.0;

/// Largest `axis_gap` between two triangles' unit normals for them to count as coplanar in a
/// contact (a partner in the edge's own plane must continue beyond the edge, not overlap it):
/// 10⁻³ ≈ 0.06°, as the edge index's `FLAT_BAND` — far above the f32 rounding of a small
/// triangle's normal far from the origin (2⁻²⁴·M / its size: 10⁻⁶ was exceeded by 80 × 80
/// quads 10³ from it, and their flush borders were cut), far below a real crease.
const COPLANAR_NORMAL_GAP: f64 = 1e-3;

/// A ball query around a piece of a border edge that finds more triangles than this stops, and
/// the piece is split in two (down to [`MAX_SPLIT_DEPTH`]): the candidates then follow the
/// segment, not the ball around it, whose area grows with the edge's square.
const SPLIT_CANDIDATES: usize = 64;
const MAX_SPLIT_DEPTH: u32 = 12;

/// No mesh edge: a contact's partner is a triangle of the other mesh, not one of its edges.
pub const CONTACT_EDGE: u32 = u32::MAX;

/// (shape, border edge) → (start, length) of its partners in a member list.
type EdgeRange = ((u32, u32), (u32, u32));

/// One border edge of a seam: edge `edge` of shape `shape`, used by triangle `triangle`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SeamPartner {
    pub shape: u32,
    pub triangle: u32,
    pub edge: u32,
}

/// The seams of a scene: groups of ≥ 2 border edges of different meshes at the same position
/// (2: two sheets meeting; ≥ 3: a T-junction, e.g. a screen standing on a floor split along
/// its foot). Sorted by (shape, edge id) for binary search; only seams are stored.
#[derive(Debug, Default)]
pub struct BorderPartners {
    /// (shape, edge) → range of its group in `members`.
    seams: Vec<((u32, u32), (u32, u32))>,
    members: Vec<SeamPartner>,
    /// (shape, edge) → range of its overlapping partners in `overlap_members` (edges with no
    /// exact seam whose overlaps cover them completely; see the module docs).
    overlaps: Vec<((u32, u32), (u32, u32))>,
    overlap_members: Vec<SeamPartner>,
}

/// Bits of a coordinate with −0 mapped to +0 (the adjacency welds them alike).
fn key_bits(x: f32) -> u32 {
    if x == 0.0 {
        0
    } else {
        x.to_bits()
    }
}

fn point_key(p: Vec3) -> [u32; 3] {
    [key_bits(p.x), key_bits(p.y), key_bits(p.z)]
}

impl BorderPartners {
    /// Groups the border edges of `shapes` (mesh and its adjacency). O(B log B) for B border
    /// edges in all. No contacts (see [`BorderPartners::build_with_contacts`]).
    pub fn build(shapes: &[(&TriangleMesh, &EdgeAdjacency)]) -> BorderPartners {
        Self::build_with_contacts(shapes, |_, _, _, _| true)
    }

    /// [`BorderPartners::build`] with the contacts of the module docs: `near(center, radius,
    /// limit, out)` appends (shape, triangle) for at least every triangle within `radius` of
    /// `center` (a BVH's ball query) and returns `true`, or may stop after more than `limit`
    /// and return `false`.
    pub fn build_with_contacts(
        shapes: &[(&TriangleMesh, &EdgeAdjacency)],
        near: impl FnMut(DVec3, f64, usize, &mut Vec<(u32, u32)>) -> bool,
    ) -> BorderPartners {
        let mut borders: Vec<([[u32; 3]; 2], SeamPartner)> = Vec::new();
        for (s, &(mesh, adjacency)) in shapes.iter().enumerate() {
            for e in adjacency.boundary_edges() {
                let t = adjacency.triangles_of_edge(e)[0];
                let idx = mesh.indices[t as usize];
                // The triangle's corners k, k + 1 on this edge.
                let k = adjacency
                    .edges_of_triangle(t)
                    .iter()
                    .position(|&x| x == e)
                    .expect("a boundary edge is an edge of its triangle");
                let [a, b] =
                    [idx[k], idx[(k + 1) % 3]].map(|v| point_key(mesh.positions[v as usize]));
                let key = if a <= b { [a, b] } else { [b, a] };
                let member = SeamPartner {
                    shape: s as u32,
                    triangle: t,
                    edge: e,
                };
                borders.push((key, member));
            }
        }
        borders.sort_unstable_by_key(|b| (b.0, b.1.shape, b.1.edge));
        let (mut seams, mut members) = (Vec::new(), Vec::new());
        let mut i = 0;
        while i < borders.len() {
            let mut j = i + 1;
            while j < borders.len() && borders[j].0 == borders[i].0 {
                j += 1;
            }
            // One mesh's adjacency welds its own coincident edges, so a group spans ≥ 2 meshes.
            if j - i >= 2 {
                let range = (members.len() as u32, (j - i) as u32);
                for b in &borders[i..j] {
                    seams.push(((b.1.shape, b.1.edge), range));
                    members.push(b.1);
                }
            }
            i = j;
        }
        seams.sort_unstable_by_key(|s| s.0);
        seams.shrink_to_fit();
        members.shrink_to_fit();
        let (mut overlaps, mut overlap_members) = collinear_overlaps(&borders, &seams, shapes);
        contacts(
            &borders,
            &seams,
            shapes,
            near,
            &mut overlaps,
            &mut overlap_members,
        );
        BorderPartners {
            seams,
            members,
            overlaps,
            overlap_members,
        }
    }

    /// The border edges of other meshes that overlap border edge `edge` of `shape` on its line
    /// and together cover it (empty if none do, or if the edge has an exact seam).
    pub fn overlapping(&self, shape: usize, edge: u32) -> &[SeamPartner] {
        match self
            .overlaps
            .binary_search_by_key(&(shape as u32, edge), |s| s.0)
        {
            Ok(i) => {
                let (start, len) = self.overlaps[i].1;
                &self.overlap_members[start as usize..(start + len) as usize]
            }
            Err(_) => &[],
        }
    }

    /// The other border edges at the position of border edge `edge` of shape `shape` (empty if
    /// it is no seam).
    pub fn partners(&self, shape: usize, edge: u32) -> impl Iterator<Item = SeamPartner> + '_ {
        let group = match self
            .seams
            .binary_search_by_key(&(shape as u32, edge), |s| s.0)
        {
            Ok(i) => {
                let (start, len) = self.seams[i].1;
                &self.members[start as usize..(start + len) as usize]
            }
            Err(_) => &[][..],
        };
        group
            .iter()
            .copied()
            .filter(move |m| (m.shape, m.edge) != (shape as u32, edge))
    }

    /// The partner of border edge `edge` of `shape` if exactly one other mesh's border edge
    /// shares it (a plain seam; `None` for T-junctions and non-seams).
    pub fn partner(&self, shape: usize, edge: u32) -> Option<SeamPartner> {
        let mut it = self.partners(shape, edge);
        let first = it.next()?;
        it.next().is_none().then_some(first)
    }

    /// Number of border edges that belong to a seam.
    pub fn len(&self) -> usize {
        self.seams.len()
    }

    pub fn is_empty(&self) -> bool {
        self.seams.is_empty()
    }
}

/// An axis-parallel border edge: (axis, the other two coordinates' keys), its interval along
/// the axis, and the edge.
type LineEdge = ((u8, [u32; 2]), (f32, f32), SeamPartner);

/// The overlaps of axis-parallel border edges (module docs): for each edge without an exact
/// seam, the edges of other meshes on its line that overlap it by a positive length, kept when
/// their union covers it.
fn collinear_overlaps(
    borders: &[([[u32; 3]; 2], SeamPartner)],
    seams: &[EdgeRange],
    shapes: &[(&TriangleMesh, &EdgeAdjacency)],
) -> (Vec<EdgeRange>, Vec<SeamPartner>) {
    let mut lines: Vec<LineEdge> = Vec::new();
    for &(key, m) in borders {
        let [a, b] = key;
        let differ: Vec<usize> = (0..3).filter(|&i| a[i] != b[i]).collect();
        let &[axis] = differ.as_slice() else {
            continue;
        };
        let (j, k) = ((axis + 1) % 3, (axis + 2) % 3);
        let [p, q] = border_corners(shapes, &m).map(|c| c[axis]);
        lines.push(((axis as u8, [a[j], a[k]]), (p.min(q), p.max(q)), m));
    }
    lines.sort_unstable_by(|x, y| {
        (x.0, x.1 .0.to_bits(), x.2.shape, x.2.edge).cmp(&(
            y.0,
            y.1 .0.to_bits(),
            y.2.shape,
            y.2.edge,
        ))
    });
    let has_seam = |m: &SeamPartner| {
        seams
            .binary_search_by_key(&(m.shape, m.edge), |s| s.0)
            .is_ok()
    };
    let (mut overlaps, mut members) = (Vec::new(), Vec::new());
    let mut i = 0;
    while i < lines.len() {
        let mut j = i + 1;
        while j < lines.len() && lines[j].0 == lines[i].0 {
            j += 1;
        }
        let line = &lines[i..j];
        for (n, &(_, (lo, hi), m)) in line.iter().enumerate() {
            if has_seam(&m) || lo >= hi || lo.is_nan() {
                continue;
            }
            // Partners: other meshes' edges overlapping (lo, hi) by a positive length.
            let start = members.len();
            let mut others: Vec<(f32, f32)> = Vec::new();
            for (o, &(_, (olo, ohi), om)) in line.iter().enumerate() {
                if o != n && om.shape != m.shape && olo < hi && ohi > lo {
                    members.push(om);
                    others.push((olo, ohi));
                }
            }
            // Covered: the partners' intervals, sorted by start, leave no gap in [lo, hi].
            others.sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
            let mut reached = lo;
            for &(olo, ohi) in &others {
                if olo > reached {
                    break;
                }
                reached = reached.max(ohi);
            }
            if others.is_empty() || reached < hi {
                members.truncate(start);
                continue;
            }
            overlaps.push((
                (m.shape, m.edge),
                (start as u32, (members.len() - start) as u32),
            ));
        }
        i = j;
    }
    overlaps.sort_unstable_by_key(|s| s.0);
    overlaps.shrink_to_fit();
    members.shrink_to_fit();
    (overlaps, members)
}

/// The endpoints of border edge `m` (as its triangle runs it).
fn border_corners(shapes: &[(&TriangleMesh, &EdgeAdjacency)], m: &SeamPartner) -> [Vec3; 2] {
    let (mesh, adjacency) = shapes[m.shape as usize];
    let idx = mesh.indices[m.triangle as usize];
    let k = adjacency
        .edges_of_triangle(m.triangle)
        .iter()
        .position(|&x| x == m.edge)
        .expect("a boundary edge is an edge of its triangle");
    [idx[k], idx[(k + 1) % 3]].map(|v| mesh.positions[v as usize])
}

/// The parameter interval of segment a + t(b − a), t ∈ [0, 1], that lies within `tol` of
/// triangle `v` — within `tol` of its plane and inside its sides widened by `tol` — or `None`.
/// The plane is a slab clipped like the sides: a long edge crossing many small triangles lies
/// within their planes only where it crosses them (their rounding tilt, extrapolated to its far
/// ends, would exceed the tolerance).
fn segment_on_triangle(a: DVec3, b: DVec3, v: [DVec3; 3], tol: f64) -> Option<(f64, f64)> {
    let n = (v[1] - v[0]).cross(v[2] - v[0]).try_normalize()?;
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    // Each constraint g(t) = g_a + t (g_b − g_a) ≥ 0 keeps the part of [t0, t1] where it holds.
    let mut keep = |ga: f64, gb: f64| match (ga >= 0.0, gb >= 0.0) {
        (true, true) => true,
        (false, false) => false,
        (false, true) => {
            t0 = t0.max(ga / (ga - gb));
            true
        }
        (true, false) => {
            t1 = t1.min(ga / (ga - gb));
            true
        }
    };
    let (ha, hb) = (n.dot(a - v[0]), n.dot(b - v[0]));
    if !(keep(tol - ha, tol - hb) && keep(tol + ha, tol + hb)) {
        return None;
    }
    for i in 0..3 {
        // Inward in-plane normal of side i (n × side points into the triangle).
        let inward = n.cross(v[(i + 1) % 3] - v[i]).try_normalize()?;
        if !keep(inward.dot(a - v[i]) + tol, inward.dot(b - v[i]) + tol) {
            return None;
        }
    }
    (t1 > t0).then_some((t0, t1))
}

/// The f32 rounding scale of triangle `v` at point `p` (near it): Σᵢ λᵢ·max|vᵢ| with p's
/// barycentric coordinates λ clamped to [0, 1] — the rounding of the plane through the
/// vertices, mixed as p mixes them (a point near a small-coordinate corner of a huge triangle
/// is not held to the far corners' rounding) — and at least p's own max|p|.
fn rounding_scale(v: [DVec3; 3], p: DVec3) -> f64 {
    let n = (v[1] - v[0]).cross(v[2] - v[0]);
    let n2 = n.length_squared();
    let m = v.map(|q| q.abs().max_element());
    let mix = if n2 > 0.0 && n2.is_finite() {
        (0..3)
            .map(|i| {
                let (b, c) = (v[(i + 1) % 3], v[(i + 2) % 3]);
                let lambda = (b - p).cross(c - p).dot(n) / n2;
                lambda.clamp(0.0, 1.0) * m[i]
            })
            .sum::<f64>()
    } else {
        m[0].max(m[1]).max(m[2])
    };
    mix.max(p.abs().max_element())
}

/// Appends (shape, triangle) for at least every triangle within `tol` of segment [a, b]: one
/// ball query around it, or where that finds more than [`SPLIT_CANDIDATES`] triangles, the two
/// halves' (recursively; `near(center, radius, limit, out)` may stop after `limit` and say so),
/// so that the work follows the segment rather than the ball around it.
fn gather_near(
    near: &mut impl FnMut(DVec3, f64, usize, &mut Vec<(u32, u32)>) -> bool,
    a: DVec3,
    b: DVec3,
    tol: f64,
    depth: u32,
    out: &mut Vec<(u32, u32)>,
) {
    let start = out.len();
    // A point within `tol` of the segment is within half its length + `tol` of its middle.
    let (center, radius) = (
        (a + b) * 0.5,
        0.5 * a.distance(b) * (1.0 + 1e-9) + 2.0 * tol,
    );
    if depth >= MAX_SPLIT_DEPTH {
        near(center, radius, usize::MAX, out);
    } else if !near(center, radius, SPLIT_CANDIDATES, out) {
        out.truncate(start);
        let m = (a + b) * 0.5;
        gather_near(near, a, m, tol, depth + 1, out);
        gather_near(near, m, b, tol, depth + 1, out);
    }
}

/// Can triangle `v` face some beam? Not if the FSD construction finds it edge-on for every
/// direction (aperture.rs `EDGE_ON_SINE`: |sin| of its corner angle ≤ 10⁻⁹), or degenerate.
fn can_face(v: [DVec3; 3]) -> bool {
    let (e1, e2) = (v[1] - v[0], v[2] - v[0]);
    let sine = e1.cross(e2).length() / (e1.length() * e2.length());
    sine > 1e-9 && sine.is_finite()
}

/// Adds the contacts of the module docs to the overlaps (`overlaps`, `members`: sorted by
/// (shape, edge) on return): border edges without a seam or an overlap, covered by other
/// triangles they lie on.
fn contacts(
    borders: &[([[u32; 3]; 2], SeamPartner)],
    seams: &[EdgeRange],
    shapes: &[(&TriangleMesh, &EdgeAdjacency)],
    mut near: impl FnMut(DVec3, f64, usize, &mut Vec<(u32, u32)>) -> bool,
    overlaps: &mut Vec<EdgeRange>,
    members: &mut Vec<SeamPartner>,
) {
    let known = |list: &[EdgeRange], m: &SeamPartner| {
        list.binary_search_by_key(&(m.shape, m.edge), |s| s.0)
            .is_ok()
    };
    let unit = 2f64.powi(-24);
    let max_abs = |p: &[DVec3]| p.iter().map(|q| q.abs().max_element()).fold(0.0, f64::max);
    let mut found = Vec::new();
    let mut candidates = Vec::new();
    let mut pieces: Vec<(f64, f64, SeamPartner)> = Vec::new();
    for (_, m) in borders {
        if known(seams, m) || known(overlaps, m) {
            continue;
        }
        let [a, b] = border_corners(shapes, m).map(|c| c.as_dvec3());
        let length = a.distance(b);
        let own = shapes[m.shape as usize].0.vertices(m.triangle as usize);
        let Some(own_normal) = (own[1] - own[0]).cross(own[2] - own[0]).try_normalize() else {
            continue;
        };
        if !(length > 0.0 && length.is_finite()) {
            continue;
        }
        // In the own plane, the unit direction across the edge away from the own triangle.
        let mut across = own_normal.cross(b - a).normalize();
        let third = own.iter().map(|&p| across.dot(p - a)).fold(0.0, |x, y| {
            if y.abs() > f64::abs(x) {
                y
            } else {
                x
            }
        });
        if third > 0.0 {
            across = -across;
        }
        candidates.clear();
        // Candidates within the largest tolerance any of them can have at these coordinates
        // (a triangle far out has larger coordinates, but then lies farther than that).
        let reach = CONTACT_TOLERANCE_UNITS * unit * 2.0 * max_abs(&[a, b]).max(length);
        gather_near(&mut near, a, b, reach, 0, &mut candidates);
        candidates.sort_unstable();
        candidates.dedup();
        pieces.clear();
        for &(s, t) in &candidates {
            if (s, t) == (m.shape, m.triangle) {
                continue;
            }
            let v = shapes[s as usize].0.vertices(t as usize);
            if !can_face(v) {
                continue;
            }
            let tol =
                CONTACT_TOLERANCE_UNITS * unit * rounding_scale(v, a).max(rounding_scale(v, b));
            let Some((t0, t1)) = segment_on_triangle(a, b, v, tol) else {
                continue;
            };
            // A partner in the own plane must reach beyond the edge (an abutting or underlying
            // sheet), not only overlap the own triangle's side of it.
            let n = (v[1] - v[0]).cross(v[2] - v[0]).normalize();
            let coplanar =
                (n - own_normal).length().min((n + own_normal).length()) <= COPLANAR_NORMAL_GAP;
            if coplanar && !v.iter().any(|&p| across.dot(p - a) > tol) {
                continue;
            }
            let partner = SeamPartner {
                shape: s,
                triangle: t,
                edge: CONTACT_EDGE,
            };
            pieces.push((t0, t1, partner));
        }
        // Covered: the pieces, by start, leave no gap wider than the tolerance in [0, 1].
        pieces.sort_unstable_by(|x, y| x.0.total_cmp(&y.0));
        let gap = CONTACT_TOLERANCE_UNITS * unit * max_abs(&[a, b]) / length;
        let mut reached = 0.0f64;
        for &(t0, t1, _) in &pieces {
            if t0 > reached + gap {
                break;
            }
            reached = reached.max(t1);
        }
        if pieces.is_empty() || reached < 1.0 - gap {
            continue;
        }
        let start = members.len();
        members.extend(pieces.iter().map(|p| p.2));
        found.push((
            (m.shape, m.edge),
            (start as u32, (members.len() - start) as u32),
        ));
    }
    overlaps.extend(found);
    overlaps.sort_unstable_by_key(|s| s.0);
}

impl Scene {
    /// The scene's seams between meshes (see [`BorderPartners`]), built once on first use,
    /// with their contacts found through the scene's BVH.
    pub fn border_partners(&self) -> &BorderPartners {
        self.border_partners_cell().get_or_init(|| {
            let shapes: Vec<_> = (0..self.shapes.len())
                .map(|s| (&self.shapes[s].mesh, self.adjacency(s)))
                .collect();
            let mut prims = Vec::new();
            BorderPartners::build_with_contacts(&shapes, |center, radius, limit, out| {
                prims.clear();
                // f32 ball query: widened by the f32 rounding of the centre and radius.
                let r = (radius * (1.0 + 1e-5) + center.abs().max_element() * 1e-6) as f32;
                let complete =
                    self.bvh()
                        .ball_query_at_most(center.as_vec3(), r, limit, &mut prims);
                out.extend(prims.iter().map(|&p| {
                    let (shape, tri) = self.locate_primitive(p);
                    (shape as u32, tri as u32)
                }));
                complete
            })
        })
    }
}

impl Scene {
    /// How many of the other border edges at the seam of border edge `edge` of `shape` belong
    /// to triangles facing the beam, and whether any of those lies outside the search region
    /// (`region`: sorted BVH primitive ids; `None` skips that test). (0, false) if no seam.
    fn seam_facing(
        &self,
        shape: usize,
        edge: u32,
        frame: &ScreenFrame,
        region: Option<&[u32]>,
    ) -> (usize, bool) {
        let (mut facing, mut outside) = (0, false);
        for p in self.border_partners().partners(shape, edge) {
            let s = p.shape as usize;
            if self.fsd_triangle(s, p.triangle).faces_beam(frame) {
                facing += 1;
                outside |= region.is_some_and(|r| {
                    r.binary_search(&(self.first_primitive(s) + p.triangle))
                        .is_err()
                });
            }
        }
        (facing, outside)
    }

    /// Is border edge `edge` of a beam-facing triangle of `shape` surely no boundary, because
    /// another mesh's beam-facing triangle shares it (so FSD Alg. 1 over the whole scene
    /// counts it at least twice)? `false` if no seam.
    pub(super) fn seam_is_interior(&self, shape: usize, edge: u32, frame: &ScreenFrame) -> bool {
        self.seam_facing(shape, edge, frame, None).0 >= 1
    }

    /// Is border edge `edge` of `shape` covered by overlapping border edges of other meshes
    /// ([`BorderPartners::overlapping`]) that all face the beam? Then the obstacle continues
    /// across it and it is no boundary: the search region drops it as a cut wherever the
    /// partners lie (Alg. 1 cannot weld them: their vertices differ).
    pub(super) fn overlap_is_interior(&self, shape: usize, edge: u32, frame: &ScreenFrame) -> bool {
        let partners = self.border_partners().overlapping(shape, edge);
        !partners.is_empty()
            && partners.iter().all(|p| {
                let s = p.shape as usize;
                self.fsd_triangle(s, p.triangle).faces_beam(frame)
            })
    }

    /// Region cut across a seam: should this use of border edge `edge` of `shape` be dropped
    /// from the search region's boundary test? Yes when other meshes' beam-facing triangles
    /// share it and one of them lies outside the region — Alg. 1 over the whole scene counts
    /// the edge at least twice, so it is no boundary, but the region would see fewer uses. (When
    /// they all lie inside, the region counts every use itself.)
    pub(super) fn seam_is_cut(
        &self,
        shape: usize,
        edge: u32,
        frame: &ScreenFrame,
        region: &[u32],
    ) -> bool {
        let (facing, outside) = self.seam_facing(shape, edge, frame, Some(region));
        facing >= 1 && outside
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn quad(corners: [Vec3; 4]) -> TriangleMesh {
        TriangleMesh {
            positions: corners.to_vec(),
            indices: vec![[0, 1, 2], [0, 2, 3]],
            ..Default::default()
        }
    }

    #[test]
    fn pairs_a_shared_border_only_between_two_meshes() {
        // Two unit squares meeting along x = 1 (one with −0 in a coordinate), and a third square
        // hanging off the same seam's first half only (not the same edge).
        let a = quad([
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(1.0, 1.0, 0.0),
            Vec3::new(0.0, 1.0, 0.0),
        ]);
        let b = quad([
            Vec3::new(1.0, -0.0, 0.0),
            Vec3::new(2.0, 0.0, 0.0),
            Vec3::new(2.0, 1.0, 0.0),
            Vec3::new(1.0, 1.0, 0.0),
        ]);
        let c = quad([
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(1.0, 0.5, 0.0),
            Vec3::new(1.0, 0.5, 1.0),
            Vec3::new(1.0, 0.0, 1.0),
        ]);
        let (ja, jb, jc) = (
            EdgeAdjacency::new(&a),
            EdgeAdjacency::new(&b),
            EdgeAdjacency::new(&c),
        );
        let p = BorderPartners::build(&[(&a, &ja), (&b, &jb), (&c, &jc)]);
        assert_eq!(p.len(), 2, "one seam, both sides");
        // a's edge 1–2 (triangle 0, corners 1 → 2) pairs with b's edge 3–0 (triangle 1).
        let ea = ja.edges_of_triangle(0)[1];
        let eb = jb.edges_of_triangle(1)[2];
        assert_eq!(
            p.partner(0, ea),
            Some(SeamPartner {
                shape: 1,
                triangle: 1,
                edge: eb
            })
        );
        assert_eq!(
            p.partner(1, eb),
            Some(SeamPartner {
                shape: 0,
                triangle: 0,
                edge: ea
            })
        );
        // Every other border (c's included) has none.
        for (s, j) in [(0usize, &ja), (1, &jb), (2, &jc)] {
            let paired = j.boundary_edges().filter(|&e| p.partner(s, e).is_some());
            assert_eq!(paired.count(), usize::from(s < 2));
        }
        // Three uses of one seam (a and two copies of b): a T-junction, no plain partner, two
        // partners each; the copies' other three borders coincide pairwise.
        let jb2 = EdgeAdjacency::new(&b);
        let t = BorderPartners::build(&[(&a, &ja), (&b, &jb), (&b, &jb2)]);
        assert_eq!(t.partner(0, ea), None);
        assert_eq!(t.partners(0, ea).count(), 2);
        assert_eq!(
            t.partners(2, eb).map(|m| m.shape).collect::<Vec<_>>(),
            [0, 1]
        );
        assert_eq!(t.len(), 3 + 2 * 3);
    }

    /// Border edges of the mesh's triangle on the line y = z = 0, as (edge, x interval).
    fn on_x_axis(m: &TriangleMesh, adj: &EdgeAdjacency) -> Vec<(u32, (f32, f32))> {
        let mut out: Vec<(u32, (f32, f32))> = adj
            .boundary_edges()
            .filter_map(|e| {
                let t = adj.triangles_of_edge(e)[0];
                let k = adj.edges_of_triangle(t).iter().position(|&x| x == e)?;
                let idx = m.indices[t as usize];
                let (a, b) = (
                    m.positions[idx[k] as usize],
                    m.positions[idx[(k + 1) % 3] as usize],
                );
                (a.y == 0.0 && b.y == 0.0 && a.z == 0.0 && b.z == 0.0)
                    .then_some((e, (a.x.min(b.x), a.x.max(b.x))))
            })
            .collect();
        out.sort_by(|a, b| a.1 .0.total_cmp(&b.1 .0));
        out
    }

    #[test]
    fn overlaps_need_an_axis_line_and_a_complete_cover() {
        // A: one long edge x ∈ [0, 4] on y = z = 0 (a square in z = 0 below it, y < 0).
        // B: a strip above the line (y > 0) split into quads at x = 0, 1, 2, 3 (covers [0, 3]).
        // C: a strip on the other half-line, x ∈ [3, 4] (with B, A's edge is covered).
        let a = quad([
            Vec3::new(0.0, -4.0, 0.0),
            Vec3::new(4.0, -4.0, 0.0),
            Vec3::new(4.0, 0.0, 0.0),
            Vec3::new(0.0, 0.0, 0.0),
        ]);
        let strip = |x0: u32, x1: u32| {
            let mut positions = Vec::new();
            let mut indices = Vec::new();
            for x in x0..=x1 {
                positions.push(Vec3::new(x as f32, 0.0, 0.0));
                positions.push(Vec3::new(x as f32, 1.0, 0.0));
            }
            for q in 0..(x1 - x0) {
                let v = 2 * q;
                indices.push([v, v + 2, v + 3]);
                indices.push([v, v + 3, v + 1]);
            }
            TriangleMesh {
                positions,
                indices,
                ..Default::default()
            }
        };
        let (b, c) = (strip(0, 3), strip(3, 4));
        let (ja, jb, jc) = (
            EdgeAdjacency::new(&a),
            EdgeAdjacency::new(&b),
            EdgeAdjacency::new(&c),
        );
        let long = on_x_axis(&a, &ja);
        let short = on_x_axis(&b, &jb);
        assert_eq!((long.len(), short.len()), (1, 3));
        // B alone covers [0, 3] of A's [0, 4]: A's edge keeps its border; B's edges lie on A's.
        let p = BorderPartners::build(&[(&a, &ja), (&b, &jb)]);
        assert!(p.overlapping(0, long[0].0).is_empty());
        for &(e, _) in &short {
            let o = p.overlapping(1, e);
            assert_eq!((o.len(), o[0].shape, o[0].edge), (1, 0, long[0].0));
        }
        // With C, A's edge is covered by all four short edges.
        let p = BorderPartners::build(&[(&a, &ja), (&b, &jb), (&c, &jc)]);
        let o = p.overlapping(0, long[0].0);
        assert_eq!(o.len(), 4);
        assert!(o.iter().all(|m| m.shape != 0));
        // C's edge [3, 4] lies on A's; B and C meet exactly along x = 3 (a seam, not an
        // overlap: that line is no border of A).
        let c_edge = on_x_axis(&c, &jc)[0].0;
        assert_eq!(p.overlapping(2, c_edge).len(), 1);
        assert_eq!(p.len(), 2, "the B–C seam at x = 3");
    }

    /// Brute-force `near` for the tests: every triangle of every mesh.
    fn all_triangles<'a>(
        meshes: &'a [&'a TriangleMesh],
    ) -> impl FnMut(DVec3, f64, usize, &mut Vec<(u32, u32)>) -> bool + 'a {
        move |_, _, _, out| {
            for (s, m) in meshes.iter().enumerate() {
                out.extend((0..m.triangle_count() as u32).map(|t| (s as u32, t)));
            }
            true
        }
    }

    #[test]
    fn contacts_need_the_plane_and_a_complete_cover() {
        // A floor of two triangles (diagonal from (−4, 0, −4) to (4, 0, 4)) and a screen whose
        // foot x = 0, z ∈ [−3, 3] crosses the diagonal: covered by both floor triangles.
        let floor = quad([
            Vec3::new(-4.0, 0.0, -4.0),
            Vec3::new(4.0, 0.0, -4.0),
            Vec3::new(4.0, 0.0, 4.0),
            Vec3::new(-4.0, 0.0, 4.0),
        ]);
        let screen = |y0: f32, z1: f32| {
            quad([
                Vec3::new(0.0, y0, -3.0),
                Vec3::new(0.0, 2.0, -3.0),
                Vec3::new(0.0, 2.0, z1),
                Vec3::new(0.0, y0, z1),
            ])
        };
        let foot = |m: &TriangleMesh, adj: &EdgeAdjacency| {
            adj.boundary_edges()
                .find(|&e| {
                    let t = adj.triangles_of_edge(e)[0];
                    let k = adj
                        .edges_of_triangle(t)
                        .iter()
                        .position(|&x| x == e)
                        .unwrap();
                    let idx = m.indices[t as usize];
                    let y0 = m.positions[idx[0] as usize]
                        .y
                        .min(m.positions[idx[1] as usize].y);
                    let (a, b) = (idx[k], idx[(k + 1) % 3]);
                    m.positions[a as usize].y == y0
                        && m.positions[b as usize].y == y0
                        && a != b
                        && m.positions[a as usize].z != m.positions[b as usize].z
                })
                .unwrap()
        };
        let jf = EdgeAdjacency::new(&floor);
        for (y0, z1, touching) in [
            (0.0, 3.0, true),
            // 10⁻⁷ of the scale off the floor: within the tolerance (f32 rounding).
            (5e-7, 3.0, true),
            // A real gap.
            (1e-3, 3.0, false),
            // Overhanging the floor's side z = 4: not covered.
            (0.0, 5.0, false),
        ] {
            let s = screen(y0, z1);
            let js = EdgeAdjacency::new(&s);
            let p = BorderPartners::build_with_contacts(
                &[(&floor, &jf), (&s, &js)],
                all_triangles(&[&floor, &s]),
            );
            let on = p.overlapping(1, foot(&s, &js));
            assert_eq!(!on.is_empty(), touching, "y0 {y0} z1 {z1}");
            if touching {
                assert_eq!(on.len(), 2, "both floor triangles");
                assert!(on.iter().all(|m| m.shape == 0 && m.edge == CONTACT_EDGE));
            }
            // The floor's own borders lie on nothing.
            assert!(jf.boundary_edges().all(|e| p.overlapping(0, e).is_empty()));
            // Without a `near`, no contacts.
            let plain = BorderPartners::build(&[(&floor, &jf), (&s, &js)]);
            assert!(plain.overlapping(1, foot(&s, &js)).is_empty());
        }
    }
}
