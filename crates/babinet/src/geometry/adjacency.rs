//! Mesh edge adjacency after welding coincident vertices.
//!
//! The free-space-diffraction BSDF needs to know which triangles share an edge (to find the
//! silhouette / boundary edges of the obstacle around a hit) and which edges of a triangle bound a
//! region of triangles. Meshes from PLY/OBJ files often duplicate vertices along seams (for normals
//! or uvs), so vertices are first *welded*: positions that are exactly equal (+0 = −0), or
//! optionally within a tolerance relative to the bounding-box diagonal, become one welded vertex.
//!
//! Conventions:
//! - Edge `k` of triangle `t` joins its corners `k` and `(k+1) % 3` (original winding).
//! - An edge is the *undirected* pair of welded vertices `(a, b)`, `a < b`; it lists every triangle
//!   using it: 1 = boundary, 2 = manifold interior, > 2 = non-manifold.
//! - A triangle corner pair that welds to one vertex (a collapsed, zero-length edge) has no edge:
//!   [`NO_EDGE`].
//!
//! Building is O(n log n) (hash map or hash grid for welding, one sort of the 3·F half-edges).

use super::mesh::TriangleMesh;
use glam::DVec3;
use std::collections::HashMap;

/// Marks a collapsed triangle edge (both corners welded to the same vertex).
pub const NO_EDGE: u32 = u32::MAX;

/// Edge ↔ triangle tables of one mesh, built once.
#[derive(Debug, Clone, Default)]
pub struct EdgeAdjacency {
    /// Welded vertex id of each original vertex.
    weld: Vec<u32>,
    /// Number of welded vertices (ids `0..welded_count`).
    welded_count: usize,
    /// Welded endpoints of each edge, smaller id first.
    edges: Vec<[u32; 2]>,
    /// CSR: triangles of edge `e` are `edge_tris[edge_start[e]..edge_start[e + 1]]`, ascending.
    edge_start: Vec<u32>,
    edge_tris: Vec<u32>,
    /// Edge ids of each triangle (edge k joins corners k and k+1), or [`NO_EDGE`].
    tri_edges: Vec<[u32; 3]>,
}

impl EdgeAdjacency {
    /// Welds exactly equal positions only.
    pub fn new(mesh: &TriangleMesh) -> EdgeAdjacency {
        Self::with_tolerance(mesh, 0.0)
    }

    /// Welds positions within `relative_tolerance × (bounding-box diagonal)` of each other.
    /// With a positive tolerance, welding is greedy in vertex order: a vertex joins the first
    /// earlier representative within the tolerance (found through a hash grid whose cells are one
    /// tolerance wide), else it becomes a representative. 0 (or a negative / NaN value) welds exact
    /// duplicates only.
    pub fn with_tolerance(mesh: &TriangleMesh, relative_tolerance: f64) -> EdgeAdjacency {
        let (weld, welded_count) = weld_vertices(&mesh.positions, relative_tolerance);
        let mut half: Vec<([u32; 2], u32, u8)> = Vec::with_capacity(mesh.indices.len() * 3);
        for (t, tri) in mesh.indices.iter().enumerate() {
            for k in 0..3 {
                let a = weld[tri[k] as usize];
                let b = weld[tri[(k + 1) % 3] as usize];
                if a != b {
                    half.push(([a.min(b), a.max(b)], t as u32, k as u8));
                }
            }
        }
        half.sort_unstable();
        let mut edges = Vec::new();
        let mut edge_start = vec![0u32];
        let mut edge_tris = Vec::with_capacity(half.len());
        let mut tri_edges = vec![[NO_EDGE; 3]; mesh.indices.len()];
        for (i, &(key, t, k)) in half.iter().enumerate() {
            if i == 0 || half[i - 1].0 != key {
                if i > 0 {
                    edge_start.push(edge_tris.len() as u32);
                }
                edges.push(key);
            }
            // A triangle can use one edge twice only if it is degenerate (a, b, a); list it once.
            if edge_tris.len() == *edge_start.last().unwrap_or(&0) as usize
                || edge_tris.last() != Some(&t)
            {
                edge_tris.push(t);
            }
            tri_edges[t as usize][k as usize] = (edges.len() - 1) as u32;
        }
        if !edges.is_empty() {
            edge_start.push(edge_tris.len() as u32);
        }
        EdgeAdjacency {
            weld,
            welded_count,
            edges,
            edge_start,
            edge_tris,
            tri_edges,
        }
    }

    /// Welded id of original vertex `v`.
    pub fn welded_vertex(&self, v: u32) -> u32 {
        self.weld[v as usize]
    }

    /// Welded ids of all original vertices, indexed by original vertex.
    pub fn welded_vertices(&self) -> &[u32] {
        &self.weld
    }

    pub fn welded_vertex_count(&self) -> usize {
        self.welded_count
    }

    pub fn edge_count(&self) -> usize {
        self.edges.len()
    }

    /// Welded endpoints of edge `e` (smaller id first).
    pub fn edge_vertices(&self, e: u32) -> [u32; 2] {
        self.edges[e as usize]
    }

    /// Triangles using edge `e`, ascending.
    pub fn triangles_of_edge(&self, e: u32) -> &[u32] {
        let e = e as usize;
        &self.edge_tris[self.edge_start[e] as usize..self.edge_start[e + 1] as usize]
    }

    /// Edge ids of triangle `t`: edge k joins corners k and (k+1) % 3; [`NO_EDGE`] if collapsed.
    pub fn edges_of_triangle(&self, t: u32) -> [u32; 3] {
        self.tri_edges[t as usize]
    }

    /// Triangles sharing edge `k` of triangle `t` (excluding `t`); empty for a boundary or
    /// collapsed edge.
    pub fn neighbours_across(&self, t: u32, k: usize) -> impl Iterator<Item = u32> + '_ {
        let e = self.tri_edges[t as usize][k];
        let tris = if e == NO_EDGE {
            &[][..]
        } else {
            self.triangles_of_edge(e)
        };
        tris.iter().copied().filter(move |&o| o != t)
    }

    /// Used by exactly one triangle.
    pub fn is_boundary(&self, e: u32) -> bool {
        self.triangles_of_edge(e).len() == 1
    }

    /// Used by more than two triangles.
    pub fn is_non_manifold(&self, e: u32) -> bool {
        self.triangles_of_edge(e).len() > 2
    }

    /// Ids of all boundary edges, ascending.
    pub fn boundary_edges(&self) -> impl Iterator<Item = u32> + '_ {
        (0..self.edges.len() as u32).filter(|&e| self.is_boundary(e))
    }

    /// Per triangle: does its connected component — the triangles joined to it through shared
    /// (welded) edges, non-manifold ones included — have a boundary edge? An open component is a
    /// sheet, two-sided for free-space diffraction; a closed one is a solid's surface, whose back
    /// faces FSD Alg. 1 culls. One mesh file may hold both (a closed screen and an open plate).
    /// Union–find over the edges, O(E α(F)).
    pub fn open_components(&self) -> Vec<bool> {
        let (root, open) = self.components();
        root.iter().map(|&r| open[r as usize]).collect()
    }

    /// Per triangle of `mesh` (the mesh this adjacency was built from): 0 where its connected
    /// component is open ([`EdgeAdjacency::open_components`]), +1 where it is closed and wound
    /// so that its geometric normals point out of the solid (positive enclosed volume), −1 where
    /// they point in (a mirroring transform, `flip_normals`, an inside-out file). FSD culls the
    /// back faces of closed components and needs to know which side is the outside.
    pub fn component_sides(&self, mesh: &TriangleMesh) -> Vec<i8> {
        let (root, open) = self.components();
        // Enclosed volume per closed component, Σ (a−o)·((b−o)×(c−o))/6 about a corner o of the
        // component (the sum is translation-invariant for a closed surface; a local origin keeps
        // it from cancelling for meshes far from the world origin).
        let mut origin: Vec<Option<DVec3>> = vec![None; root.len()];
        let mut volume = vec![0.0f64; root.len()];
        for (t, &r) in root.iter().enumerate() {
            if open[r as usize] {
                continue;
            }
            let [a, b, c] = mesh.vertices(t);
            let o = *origin[r as usize].get_or_insert(a);
            volume[r as usize] += (a - o).dot((b - o).cross(c - o)) / 6.0;
        }
        root.iter()
            .map(|&r| {
                if open[r as usize] {
                    0
                } else if volume[r as usize] < 0.0 {
                    -1
                } else {
                    1
                }
            })
            .collect()
    }

    /// Union–find over the edges: per triangle its component's root, and per root whether the
    /// component has a boundary edge.
    fn components(&self) -> (Vec<u32>, Vec<bool>) {
        let n = self.tri_edges.len();
        let mut parent: Vec<u32> = (0..n as u32).collect();
        fn root(parent: &mut [u32], mut x: u32) -> u32 {
            while parent[x as usize] != x {
                let up = parent[parent[x as usize] as usize];
                parent[x as usize] = up; // path halving
                x = up;
            }
            x
        }
        for e in 0..self.edges.len() as u32 {
            if let Some((&first, rest)) = self.triangles_of_edge(e).split_first() {
                for &t in rest {
                    let (a, b) = (root(&mut parent, first), root(&mut parent, t));
                    if a != b {
                        parent[a.max(b) as usize] = a.min(b);
                    }
                }
            }
        }
        let mut open = vec![false; n];
        for e in self.boundary_edges() {
            let r = root(&mut parent, self.triangles_of_edge(e)[0]);
            open[r as usize] = true;
        }
        let roots = (0..n as u32).map(|t| root(&mut parent, t)).collect();
        (roots, open)
    }

    /// Whether edge `e` lies on the boundary of the region `in_region` (a set of triangles): the
    /// number of region triangles using it is odd — the boundary operator of mod-2 chains, so a
    /// region's boundary is well defined on non-manifold meshes too and mesh boundaries count.
    pub fn is_region_boundary(&self, e: u32, in_region: impl Fn(u32) -> bool) -> bool {
        self.triangles_of_edge(e)
            .iter()
            .filter(|&&t| in_region(t))
            .count()
            % 2
            == 1
    }

    /// For each edge k of triangle `t`: is it on the boundary of region `in_region`?
    /// Collapsed edges are never.
    pub fn region_boundary_of_triangle(
        &self,
        t: u32,
        in_region: impl Fn(u32) -> bool,
    ) -> [bool; 3] {
        self.tri_edges[t as usize].map(|e| e != NO_EDGE && self.is_region_boundary(e, &in_region))
    }

    /// V − E + F over welded vertices used by some edge or triangle, the edges, and the
    /// triangles that have at least one edge (2 for a closed genus-0 surface, 1 for a disc).
    pub fn euler_characteristic(&self) -> i64 {
        let mut used = vec![false; self.welded_count];
        for e in &self.edges {
            used[e[0] as usize] = true;
            used[e[1] as usize] = true;
        }
        let v = used.iter().filter(|&&u| u).count() as i64;
        let f = self
            .tri_edges
            .iter()
            .filter(|t| t.iter().any(|&e| e != NO_EDGE))
            .count() as i64;
        v - self.edges.len() as i64 + f
    }
}

/// Returns (welded id per vertex, welded count); ids are assigned in order of first appearance.
fn weld_vertices(positions: &[glam::Vec3], relative_tolerance: f64) -> (Vec<u32>, usize) {
    // +0.0 and −0.0 compare equal, so normalise them before hashing the bits.
    let key = |p: &glam::Vec3| {
        p.to_array()
            .map(|c| if c == 0.0 { 0u32 } else { c.to_bits() })
    };
    let mut weld = Vec::with_capacity(positions.len());
    if relative_tolerance.is_nan() || relative_tolerance <= 0.0 {
        let mut map: HashMap<[u32; 3], u32> = HashMap::with_capacity(positions.len());
        for p in positions {
            let n = map.len() as u32;
            weld.push(*map.entry(key(p)).or_insert(n));
        }
        return (weld, map.len());
    }
    let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
    for p in positions.iter().filter(|p| p.is_finite()) {
        lo = lo.min(p.as_dvec3());
        hi = hi.max(p.as_dvec3());
    }
    let tol = relative_tolerance * (hi - lo).length();
    if !(tol > 0.0 && tol.is_finite()) {
        return weld_vertices(positions, 0.0);
    }
    // Hash grid of representatives; a vertex can only weld to representatives in the 27 cells
    // around its own because cells are `tol` wide.
    let cell = |p: DVec3| ((p - lo) / tol).floor().as_i64vec3();
    let mut grid: HashMap<glam::I64Vec3, Vec<u32>> = HashMap::new();
    let mut reps: Vec<DVec3> = Vec::new();
    for p in positions {
        let q = p.as_dvec3();
        if !q.is_finite() {
            // Non-finite positions weld only with identical bit patterns: give each its own id.
            weld.push(reps.len() as u32);
            reps.push(q);
            continue;
        }
        let c = cell(q);
        let mut found = None;
        'search: for dz in -1..=1 {
            for dy in -1..=1 {
                for dx in -1..=1 {
                    if let Some(list) = grid.get(&(c + glam::I64Vec3::new(dx, dy, dz))) {
                        if let Some(&r) =
                            list.iter().find(|&&r| reps[r as usize].distance(q) <= tol)
                        {
                            found = Some(r);
                            break 'search;
                        }
                    }
                }
            }
        }
        let id = found.unwrap_or_else(|| {
            let r = reps.len() as u32;
            reps.push(q);
            grid.entry(c).or_default().push(r);
            r
        });
        weld.push(id);
    }
    (weld, reps.len())
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    fn quad(split: bool) -> TriangleMesh {
        // Two triangles of a unit square; with `split` the diagonal's vertices are duplicated.
        let mut positions = vec![Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y];
        let indices = if split {
            positions.extend([Vec3::new(1.0, 1.0, 0.0), Vec3::new(-0.0, 0.0, 0.0)]);
            vec![[0, 1, 2], [5, 4, 3]]
        } else {
            vec![[0, 1, 2], [0, 2, 3]]
        };
        TriangleMesh {
            positions,
            indices,
            ..Default::default()
        }
    }

    #[test]
    fn welding_joins_duplicated_seam() {
        for split in [false, true] {
            let a = EdgeAdjacency::new(&quad(split));
            assert_eq!(a.welded_vertex_count(), 4);
            assert_eq!(a.edge_count(), 5);
            assert_eq!(a.boundary_edges().count(), 4);
            assert_eq!(a.euler_characteristic(), 1);
            let diag = a.edges_of_triangle(0)[2]; // corners 2 → 0
            assert_eq!(a.triangles_of_edge(diag), &[0, 1]);
            assert_eq!(a.neighbours_across(0, 2).collect::<Vec<_>>(), vec![1]);
            assert_eq!(
                a.region_boundary_of_triangle(0, |t| t == 0),
                [true, true, true]
            );
            assert_eq!(
                a.region_boundary_of_triangle(0, |_| true),
                [true, true, false]
            );
        }
    }

    #[test]
    fn tolerance_welds_nearby_and_collapses_edges() {
        let mut m = quad(true);
        m.positions[4] += Vec3::splat(1e-7);
        assert_eq!(EdgeAdjacency::new(&m).welded_vertex_count(), 5);
        let a = EdgeAdjacency::with_tolerance(&m, 1e-5);
        assert_eq!(a.welded_vertex_count(), 4);
        // A sliver whose two corners weld together has one collapsed edge.
        let sliver = TriangleMesh {
            positions: vec![Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1e-9, 0.0)],
            indices: vec![[0, 1, 2]],
            ..Default::default()
        };
        let a = EdgeAdjacency::with_tolerance(&sliver, 1e-6);
        assert_eq!(a.edges_of_triangle(0)[1], NO_EDGE);
        assert_eq!(a.edge_count(), 1);
        assert_eq!(a.triangles_of_edge(0), &[0]);
    }

    /// A closed cube, a square sheet beside it and a cube with one face removed, in one mesh:
    /// only the complete cube's triangles are closed; a non-manifold fin on a closed cube (an
    /// extra triangle on one of its edges) opens that whole component.
    #[test]
    fn open_components_per_connected_component() {
        use crate::geometry::shapes::cube;
        let mut mesh = cube();
        let n_cube = mesh.indices.len();
        let append = |mesh: &mut TriangleMesh, other: &TriangleMesh, offset: Vec3| {
            let base = mesh.positions.len() as u32;
            mesh.positions
                .extend(other.positions.iter().map(|&p| p + offset));
            mesh.indices
                .extend(other.indices.iter().map(|t| t.map(|i| i + base)));
        };
        append(&mut mesh, &quad(false), Vec3::new(5.0, 0.0, 0.0));
        let mut open_cube = cube();
        open_cube.indices.truncate(n_cube - 2); // one face (two triangles) removed
        append(&mut mesh, &open_cube, Vec3::new(0.0, 5.0, 0.0));
        let a = EdgeAdjacency::new(&mesh);
        let open = a.open_components();
        assert_eq!(open.len(), mesh.indices.len());
        assert!(open[..n_cube].iter().all(|&o| !o), "the closed cube");
        assert!(
            open[n_cube..].iter().all(|&o| o),
            "the sheet and the open cube"
        );
        // A fin on an edge of the closed cube: that edge becomes non-manifold, the fin's two
        // other edges are boundaries, and the cube's component with it is open.
        let [p, q] = a.edge_vertices(a.edges_of_triangle(0)[0]);
        let (p, q) = (
            mesh.positions[a.welded_vertices().iter().position(|&w| w == p).unwrap()],
            mesh.positions[a.welded_vertices().iter().position(|&w| w == q).unwrap()],
        );
        let base = mesh.positions.len() as u32;
        mesh.positions
            .extend([p, q, (p + q) * 0.5 + Vec3::new(0.0, 0.0, 3.0)]);
        mesh.indices.push([base, base + 1, base + 2]);
        let open = EdgeAdjacency::new(&mesh).open_components();
        assert!(open[..n_cube].iter().all(|&o| o), "the cube with a fin");
    }

    /// Closed components know their outside from their enclosed volume, whatever the winding
    /// and however far from the origin; open ones have no outside.
    #[test]
    fn closed_components_know_their_outside() {
        use crate::geometry::shapes::cube;
        for offset in [Vec3::ZERO, Vec3::splat(1e6)] {
            let mut mesh = cube();
            let n_cube = mesh.indices.len();
            for p in &mut mesh.positions {
                *p += offset;
            }
            // The same cube inside out (every triangle's winding reversed), beside it.
            let base = mesh.positions.len() as u32;
            let shifted: Vec<Vec3> = mesh.positions.iter().map(|&p| p + Vec3::X * 5.0).collect();
            mesh.positions.extend(shifted);
            let inside_out: Vec<[u32; 3]> = mesh
                .indices
                .iter()
                .map(|t| [t[0] + base, t[2] + base, t[1] + base])
                .collect();
            mesh.indices.extend(inside_out);
            // And an open sheet.
            let base = mesh.positions.len() as u32;
            let sheet = quad(false);
            mesh.positions
                .extend(sheet.positions.iter().map(|&p| p + offset + Vec3::Y * 5.0));
            mesh.indices
                .extend(sheet.indices.iter().map(|t| t.map(|i| i + base)));
            let sides = EdgeAdjacency::new(&mesh).component_sides(&mesh);
            assert!(sides[..n_cube].iter().all(|&s| s == 1), "outward cube");
            assert!(
                sides[n_cube..2 * n_cube].iter().all(|&s| s == -1),
                "inside-out cube"
            );
            assert!(sides[2 * n_cube..].iter().all(|&s| s == 0), "sheet");
        }
    }
}
