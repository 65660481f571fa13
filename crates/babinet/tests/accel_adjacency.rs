//! Edge adjacency against brute-force edge enumeration, with welding of duplicated vertices, and
//! topological invariants of known meshes.

mod accel_support;
mod common;

use accel_support::*;
use babinet::geometry::adjacency::{EdgeAdjacency, NO_EDGE};
use babinet::geometry::TriangleMesh;
use glam::Vec3;
use proptest::prelude::*;

/// Case count: `default`, or PROPTEST_CASES when set (for longer stress runs).
fn cases(default: u32) -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}
use std::collections::{BTreeMap, BTreeSet};

fn mesh(pos: Vec<Vec3>, idx: Vec<[u32; 3]>) -> TriangleMesh {
    TriangleMesh {
        positions: pos,
        indices: idx,
        ..Default::default()
    }
}

/// Un-indexes a mesh: every triangle gets its own three vertices (as an STL file would).
fn explode(m: &TriangleMesh) -> TriangleMesh {
    let mut pos = Vec::new();
    let mut idx = Vec::new();
    for t in &m.indices {
        let b = pos.len() as u32;
        pos.extend(t.map(|i| m.positions[i as usize]));
        idx.push([b, b + 1, b + 2]);
    }
    mesh(pos, idx)
}

/// Brute-force reference: edges keyed by their two endpoint positions (bit patterns), O(F²)-free
/// but built without any welding ids: the set of triangles touching each geometric edge.
fn brute_edges(m: &TriangleMesh) -> BTreeMap<[[u32; 3]; 2], BTreeSet<u32>> {
    let key = |v: u32| {
        m.positions[v as usize]
            .to_array()
            .map(|c| if c == 0.0 { 0 } else { c.to_bits() })
    };
    let mut map: BTreeMap<[[u32; 3]; 2], BTreeSet<u32>> = BTreeMap::new();
    for (t, tri) in m.indices.iter().enumerate() {
        for k in 0..3 {
            let (a, b) = (key(tri[k]), key(tri[(k + 1) % 3]));
            if a != b {
                map.entry([a.min(b), a.max(b)])
                    .or_default()
                    .insert(t as u32);
            }
        }
    }
    map
}

fn check_against_brute(m: &TriangleMesh) -> Result<(), TestCaseError> {
    let adj = EdgeAdjacency::new(m);
    let want = brute_edges(m);
    prop_assert_eq!(adj.edge_count(), want.len());
    let pos_key = |w: u32| {
        // Any original vertex with this welded id has the same position.
        let v = adj.welded_vertices().iter().position(|&x| x == w).unwrap();
        m.positions[v]
            .to_array()
            .map(|c| if c == 0.0 { 0 } else { c.to_bits() })
    };
    for e in 0..adj.edge_count() as u32 {
        let [a, b] = adj.edge_vertices(e);
        prop_assert!(a < b);
        let (ka, kb) = (pos_key(a), pos_key(b));
        let got: BTreeSet<u32> = adj.triangles_of_edge(e).iter().copied().collect();
        prop_assert_eq!(Some(&got), want.get(&[ka.min(kb), ka.max(kb)]));
    }
    for (t, tri) in m.indices.iter().enumerate() {
        for (k, &e) in adj.edges_of_triangle(t as u32).iter().enumerate() {
            let (va, vb) = (tri[k], tri[(k + 1) % 3]);
            if m.positions[va as usize] == m.positions[vb as usize] {
                prop_assert_eq!(e, NO_EDGE);
            } else {
                let mut ends = [adj.welded_vertex(va), adj.welded_vertex(vb)];
                ends.sort_unstable();
                prop_assert_eq!(adj.edge_vertices(e), ends);
                prop_assert!(adj.triangles_of_edge(e).contains(&(t as u32)));
            }
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(128)))]

    /// Random meshes on a coarse lattice (so vertices coincide often), duplicated vertices,
    /// degenerate and non-manifold triangles included.
    #[test]
    fn adjacency_matches_brute_force(
        lattice in prop::collection::vec((0u8..4, 0u8..4, 0u8..2), 3..40),
        tris in prop::collection::vec((any::<prop::sample::Index>(), any::<prop::sample::Index>(), any::<prop::sample::Index>()), 1..60),
    ) {
        let pos: Vec<Vec3> = lattice.iter().map(|&(x, y, z)| Vec3::new(x as f32, y as f32, z as f32 * -0.0)).collect();
        let idx: Vec<[u32; 3]> = tris.iter().map(|(a, b, c)| [a, b, c].map(|i| i.index(pos.len()) as u32)).collect();
        let m = mesh(pos, idx);
        check_against_brute(&m)?;
        check_against_brute(&explode(&m))?;
    }
}

#[test]
fn grid_boundary_edges_are_two_n_plus_m() {
    for (n, m) in [(1, 1), (3, 5), (16, 9)] {
        let (pos, idx) = grid(n, m);
        let g = mesh(pos, idx);
        for adj in [EdgeAdjacency::new(&g), EdgeAdjacency::new(&explode(&g))] {
            assert_eq!(adj.welded_vertex_count() as u32, (n + 1) * (m + 1));
            assert_eq!(adj.boundary_edges().count() as u32, 2 * (n + m));
            assert_eq!(adj.edge_count() as u32, n * (m + 1) + m * (n + 1) + n * m);
            assert_eq!(adj.euler_characteristic(), 1);
            assert!((0..adj.edge_count() as u32).all(|e| !adj.is_non_manifold(e)));
        }
    }
}

fn cube() -> TriangleMesh {
    let pos: Vec<Vec3> = (0..8)
        .map(|i| Vec3::new((i & 1) as f32, ((i >> 1) & 1) as f32, ((i >> 2) & 1) as f32))
        .collect();
    let idx = common::UNIT_CUBE_QUADS
        .iter()
        .flat_map(|q: &[u32; 4]| [[q[0], q[1], q[2]], [q[0], q[2], q[3]]])
        .collect();
    mesh(pos, idx)
}

#[test]
fn closed_meshes_have_no_boundary_and_euler_two() {
    let (pos, idx) = icosphere(3);
    for m in [
        cube(),
        explode(&cube()),
        mesh(pos.clone(), idx.clone()),
        explode(&mesh(pos, idx)),
    ] {
        let adj = EdgeAdjacency::new(&m);
        assert_eq!(adj.boundary_edges().count(), 0);
        assert_eq!(adj.euler_characteristic(), 2);
        assert_eq!(2 * adj.edge_count(), 3 * m.indices.len());
    }
}

#[test]
fn region_boundary_of_one_cube_face() {
    let m = cube();
    let adj = EdgeAdjacency::new(&m);
    // Region = the two triangles of face 0: its boundary is the square's 4 edges, the diagonal is
    // interior.
    let in_face = |t: u32| t < 2;
    let boundary: usize = (0..adj.edge_count() as u32)
        .filter(|&e| adj.is_region_boundary(e, in_face))
        .count();
    assert_eq!(boundary, 4);
    let per_tri = adj.region_boundary_of_triangle(0, in_face);
    assert_eq!(per_tri.iter().filter(|&&b| b).count(), 2);
}

#[test]
fn non_manifold_fin_and_tolerance_weld() {
    // Three triangles sharing one edge (a "book" with three pages).
    let pos = vec![
        Vec3::ZERO,
        Vec3::Z,
        Vec3::X,
        Vec3::Y,
        Vec3::new(-1.0, -1.0, 0.0),
    ];
    let m = mesh(pos, vec![[0, 1, 2], [1, 0, 3], [0, 1, 4]]);
    let adj = EdgeAdjacency::new(&m);
    let spine = adj.edges_of_triangle(0)[0];
    assert_eq!(adj.triangles_of_edge(spine), &[0, 1, 2]);
    assert!(adj.is_non_manifold(spine));
    assert_eq!(adj.boundary_edges().count(), 6);

    // A grid whose copies are perturbed by less than the tolerance welds back to the grid.
    let (pos, idx) = grid(10, 10);
    let mut rng = SplitMix(5);
    let mut e = explode(&mesh(pos, idx));
    for p in &mut e.positions {
        *p += Vec3::new(rng.range(-1e-6, 1e-6), rng.range(-1e-6, 1e-6), 0.0);
    }
    assert_eq!(
        EdgeAdjacency::new(&e).boundary_edges().count(),
        e.indices.len() * 3
    );
    let adj = EdgeAdjacency::with_tolerance(&e, 1e-6);
    assert_eq!(adj.welded_vertex_count(), 121);
    assert_eq!(adj.boundary_edges().count(), 40);
}
