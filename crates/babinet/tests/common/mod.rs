//! Mesh helpers for the renderer tests: Mitsuba's analytic shapes (the loader's tessellation)
//! placed by transforms, without going through XML.
#![allow(dead_code)]

use babinet::geometry::{shapes, Transform, TriangleMesh};
use glam::DVec3;

fn placed(mut mesh: TriangleMesh, to_world: Transform) -> TriangleMesh {
    shapes::transform_mesh(&mut mesh, &to_world, true);
    mesh
}

/// The faces of the unit cube as quads of corner indices, corner i = (i & 1, i >> 1 & 1,
/// i >> 2 & 1), each wound counter-clockwise seen from outside (outward normals).
pub const UNIT_CUBE_QUADS: [[u32; 4]; 6] = [
    [0, 2, 3, 1],
    [4, 5, 7, 6],
    [0, 1, 5, 4],
    [2, 6, 7, 3],
    [0, 4, 6, 2],
    [1, 3, 7, 5],
];

/// Square of half-side `half` in the plane z = `z`, centred on the z axis, normal +z.
pub fn rectangle(half: f64, z: f64) -> TriangleMesh {
    let t = Transform::scale(DVec3::new(half, half, 1.0))
        .unwrap()
        .followed_by(&Transform::translate(DVec3::new(0.0, 0.0, z)));
    placed(shapes::rectangle(), t)
}

/// Disk of radius `r` at height `z` facing −z (down toward the origin), as `segments` triangles.
pub fn disk_facing_down(r: f64, z: f64, segments: u32) -> TriangleMesh {
    let t = Transform::scale(DVec3::new(r, r, 1.0))
        .unwrap()
        .followed_by(&Transform::rotate(DVec3::X, 180.0).unwrap())
        .followed_by(&Transform::translate(DVec3::new(0.0, 0.0, z)));
    placed(shapes::disk(segments), t)
}

/// Closed sphere of radius `r` around the origin, outward normals.
pub fn sphere(r: f64, segments: u32) -> TriangleMesh {
    placed(
        shapes::sphere(segments),
        Transform::scale(DVec3::splat(r)).unwrap(),
    )
}

/// ASCII PLY of a sheet in z = 0 over the 3 × 3 grid of cells between the coordinates `c`
/// (the same on both axes, increasing, metres) with the centre cell left open: a square sheet
/// with a square hole, one welded mesh, wound with normals +z.
pub fn sheet_with_hole_ply(c: [f64; 4]) -> String {
    let mut v = Vec::new();
    for &y in &c {
        for &x in &c {
            v.push(format!("{x:e} {y:e} 0"));
        }
    }
    let mut f = Vec::new();
    for j in 0..3 {
        for i in 0..3 {
            if i == 1 && j == 1 {
                continue;
            }
            let (a, b, cc, d) = (
                j * 4 + i,
                j * 4 + i + 1,
                (j + 1) * 4 + i + 1,
                (j + 1) * 4 + i,
            );
            f.push(format!("3 {a} {b} {cc}"));
            f.push(format!("3 {a} {cc} {d}"));
        }
    }
    format!(
        "ply\nformat ascii 1.0\nelement vertex {}\nproperty float x\nproperty float y\nproperty float z\nelement face {}\nproperty list uchar int vertex_indices\nend_header\n{}\n{}\n",
        v.len(),
        f.len(),
        v.join("\n"),
        f.join("\n")
    )
}
