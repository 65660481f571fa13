//! Tessellation of Mitsuba's analytic shapes (rectangle, cube, sphere, disk) in their local frames,
//! plus the mesh utilities the scene loaders share (transforming to world space, Mitsuba's
//! vertex-normal recomputation).
//!
//! Local frames follow Mitsuba 3 (`src/shapes/{rectangle,cube,sphere,disk}.cpp`):
//! rectangle [-1, 1]² in z = 0 with normal +z, cube [-1, 1]³ with outward normals, unit sphere at
//! the origin, unit disk in z = 0 with normal +z. Mitsuba intersects the curved ones analytically;
//! babinet tessellates them with vertices exactly on the surface, so the polygonal area is slightly
//! smaller (see [`disk`] and [`sphere`] for the error).

use super::{Transform, TriangleMesh};
use glam::{DVec3, Vec2, Vec3};
use std::f64::consts::{PI, TAU};

/// Default number of segments around the circumference of a tessellated disk or sphere.
/// With 64 segments the polygonal disk lacks 0.16 % of the area (1 − sin(2π/N)/(2π/N) ≈
/// (2π/N)²/6), the sphere 0.20 % of the area and 0.40 % of the volume (measured in
/// `tests/scene_shapes.rs`); errors fall as 1/N².
pub const DEFAULT_SEGMENTS: u32 = 64;

/// Fewest segments that still give a closed, non-degenerate polygon / sphere.
pub const MIN_SEGMENTS: u32 = 3;

/// Most segments accepted: a sphere then has N² ≈ 4.2 M triangles, beyond any sensible use, and a
/// typo cannot exhaust memory.
pub const MAX_SEGMENTS: u32 = 2048;

fn v3(x: f64, y: f64, z: f64) -> Vec3 {
    Vec3::new(x as f32, y as f32, z as f32)
}

/// [-1, 1]² in the z = 0 plane, normal +z, uv (0,0) at (−1,−1) to (1,1) at (1,1). Area 4.
pub fn rectangle() -> TriangleMesh {
    let positions = vec![
        v3(-1.0, -1.0, 0.0),
        v3(1.0, -1.0, 0.0),
        v3(1.0, 1.0, 0.0),
        v3(-1.0, 1.0, 0.0),
    ];
    let uvs = vec![
        Vec2::new(0.0, 0.0),
        Vec2::new(1.0, 0.0),
        Vec2::new(1.0, 1.0),
        Vec2::new(0.0, 1.0),
    ];
    TriangleMesh {
        positions,
        normals: Some(vec![Vec3::Z; 4]),
        uvs: Some(uvs),
        indices: vec![[0, 1, 2], [0, 2, 3]],
    }
}

/// [-1, 1]³ with 4 vertices per face (so normals are per face) and outward counter-clockwise
/// winding. Area 24, volume 8.
pub fn cube() -> TriangleMesh {
    // Each face: outward normal n and two in-plane axes (a, b) with a × b = n, so the corners
    // n ± a ± b listed counter-clockwise around n wind outward.
    let faces = [
        (DVec3::X, DVec3::Y, DVec3::Z),
        (DVec3::NEG_X, DVec3::Z, DVec3::Y),
        (DVec3::Y, DVec3::Z, DVec3::X),
        (DVec3::NEG_Y, DVec3::X, DVec3::Z),
        (DVec3::Z, DVec3::X, DVec3::Y),
        (DVec3::NEG_Z, DVec3::Y, DVec3::X),
    ];
    let mut mesh = TriangleMesh {
        normals: Some(Vec::new()),
        uvs: Some(Vec::new()),
        ..Default::default()
    };
    for (n, a, b) in faces {
        let base = mesh.positions.len() as u32;
        for (s, t) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
            mesh.positions.push((n + a * s + b * t).as_vec3());
            if let Some(ns) = &mut mesh.normals {
                ns.push(n.as_vec3());
            }
            if let Some(uv) = &mut mesh.uvs {
                uv.push(Vec2::new(
                    (0.5 * (s + 1.0)) as f32,
                    (0.5 * (t + 1.0)) as f32,
                ));
            }
        }
        mesh.indices.push([base, base + 1, base + 2]);
        mesh.indices.push([base, base + 2, base + 3]);
    }
    mesh
}

/// Unit disk in z = 0, normal +z, as a fan of `segments` triangles around the centre. The area is
/// (N/2)·sin(2π/N), i.e. π·(1 − (2π/N)²/6 + …).
pub fn disk(segments: u32) -> TriangleMesh {
    let n = segments.clamp(MIN_SEGMENTS, MAX_SEGMENTS);
    let mut positions = vec![Vec3::ZERO];
    let mut uvs = vec![Vec2::new(0.0, 0.0)];
    for i in 0..n {
        let phi = TAU * f64::from(i) / f64::from(n);
        positions.push(v3(phi.cos(), phi.sin(), 0.0));
        // Mitsuba's disk uv: (radius, angle / 2π).
        uvs.push(Vec2::new(1.0, (f64::from(i) / f64::from(n)) as f32));
    }
    let indices = (0..n).map(|i| [0, 1 + i, 1 + (i + 1) % n]).collect();
    TriangleMesh {
        normals: Some(vec![Vec3::Z; positions.len()]),
        positions,
        uvs: Some(uvs),
        indices,
    }
}

/// Unit sphere at the origin as a latitude/longitude grid: `segments` around the equator,
/// `segments / 2` (at least 2) bands from pole to pole, triangle fans at the poles. Vertices lie on
/// the sphere and carry radial normals; the polygonal area and volume converge to 4π and 4π/3 from
/// below with an error ∝ 1/N².
pub fn sphere(segments: u32) -> TriangleMesh {
    let n_phi = segments.clamp(MIN_SEGMENTS, MAX_SEGMENTS);
    let n_theta = (n_phi / 2).max(2);
    let mut positions = vec![Vec3::Z];
    let mut uvs = vec![Vec2::new(0.0, 0.0)];
    for j in 1..n_theta {
        let theta = PI * f64::from(j) / f64::from(n_theta);
        for i in 0..n_phi {
            let phi = TAU * f64::from(i) / f64::from(n_phi);
            positions.push(v3(
                theta.sin() * phi.cos(),
                theta.sin() * phi.sin(),
                theta.cos(),
            ));
            // Mitsuba's sphere uv: (φ / 2π, θ / π).
            uvs.push(Vec2::new(
                (f64::from(i) / f64::from(n_phi)) as f32,
                (f64::from(j) / f64::from(n_theta)) as f32,
            ));
        }
    }
    positions.push(Vec3::NEG_Z);
    uvs.push(Vec2::new(0.0, 1.0));
    let south = positions.len() as u32 - 1;
    let ring = |j: u32, i: u32| 1 + (j - 1) * n_phi + i % n_phi;
    let mut indices = Vec::new();
    for i in 0..n_phi {
        indices.push([0, ring(1, i), ring(1, i + 1)]);
    }
    for j in 1..n_theta - 1 {
        for i in 0..n_phi {
            let (a, b, c, d) = (
                ring(j, i),
                ring(j, i + 1),
                ring(j + 1, i),
                ring(j + 1, i + 1),
            );
            indices.push([a, c, d]);
            indices.push([a, d, b]);
        }
    }
    for i in 0..n_phi {
        indices.push([south, ring(n_theta - 1, i + 1), ring(n_theta - 1, i)]);
    }
    let normals = positions.clone();
    TriangleMesh {
        positions,
        normals: Some(normals),
        uvs: Some(uvs),
        indices,
    }
}

/// Maps a local-frame mesh to world space: positions as points, normals with the inverse transpose
/// (renormalised). With `keep_orientation` the winding is reversed under a handedness-flipping
/// transform so that the geometric normal keeps agreeing with the transformed normals — how
/// Mitsuba's analytic shapes behave; its triangle meshes keep their winding instead.
pub fn transform_mesh(mesh: &mut TriangleMesh, to_world: &Transform, keep_orientation: bool) {
    for p in &mut mesh.positions {
        *p = to_world.point(p.as_dvec3()).as_vec3();
    }
    if let Some(ns) = &mut mesh.normals {
        for n in ns.iter_mut() {
            *n = to_world.normal(n.as_dvec3()).normalize_or_zero().as_vec3();
        }
    }
    if keep_orientation && to_world.flips_handedness() {
        for t in &mut mesh.indices {
            t.swap(1, 2);
        }
    }
}

/// Total surface area (sum of triangle areas, f64).
pub fn surface_area(mesh: &TriangleMesh) -> f64 {
    (0..mesh.triangle_count())
        .map(|t| mesh.triangle_area(t))
        .sum()
}

/// Signed enclosed volume by the divergence theorem (positive for a closed, outward-wound mesh).
pub fn signed_volume(mesh: &TriangleMesh) -> f64 {
    (0..mesh.triangle_count())
        .map(|t| {
            let [a, b, c] = mesh.vertices(t);
            a.dot(b.cross(c)) / 6.0
        })
        .sum()
}

/// Smooth per-vertex normals weighted by the angle each triangle subtends at the vertex — the
/// scheme of Mitsuba 3's `Mesh::recompute_vertex_normals` (Thürmer & Wüthrich 1998), which Mitsuba
/// applies to PLY/OBJ meshes without normals unless `face_normals` is set. Vertices touched only
/// by degenerate triangles get +z.
pub fn angle_weighted_normals(mesh: &TriangleMesh) -> Vec<Vec3> {
    let mut acc = vec![DVec3::ZERO; mesh.positions.len()];
    for (t, idx) in mesh.indices.iter().enumerate() {
        let p = mesh.vertices(t);
        let n = (p[1] - p[0]).cross(p[2] - p[0]);
        let Some(n) = n.try_normalize() else { continue };
        for k in 0..3 {
            let e1 = p[(k + 1) % 3] - p[k];
            let e2 = p[(k + 2) % 3] - p[k];
            let (Some(e1), Some(e2)) = (e1.try_normalize(), e2.try_normalize()) else {
                continue;
            };
            let angle = e1.dot(e2).clamp(-1.0, 1.0).acos();
            acc[idx[k] as usize] += n * angle;
        }
    }
    acc.into_iter()
        .map(|n| n.try_normalize().unwrap_or(DVec3::Z).as_vec3())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rectangle_and_cube_areas() {
        assert!((surface_area(&rectangle()) - 4.0).abs() < 1e-12);
        let c = cube();
        assert!((surface_area(&c) - 24.0).abs() < 1e-12);
        assert!((signed_volume(&c) - 8.0).abs() < 1e-12);
    }

    #[test]
    fn disk_area_matches_polygon_formula() {
        let n = 10;
        let expect = 0.5 * f64::from(n) * (TAU / f64::from(n)).sin();
        assert!((surface_area(&disk(n)) - expect).abs() < 1e-6);
    }

    #[test]
    fn mirror_transform_keeps_analytic_orientation() {
        let mut r = rectangle();
        transform_mesh(
            &mut r,
            &Transform::scale(DVec3::new(-1.0, 1.0, 1.0)).unwrap(),
            true,
        );
        let sp = r.surface_point(0, 0.3, 0.3);
        assert!(sp.ng.z > 0.99 && sp.ns.z > 0.99);
    }
}
