//! Mesh helpers for the renderer tests (independent of the XML loader).
#![allow(dead_code)]

use babinet::geometry::TriangleMesh;
use glam::Vec3;

/// Axis-aligned rectangle in the plane z = `z`, centred on the origin, normal +z.
pub fn rectangle(half: f32, z: f32) -> TriangleMesh {
    TriangleMesh {
        positions: vec![
            Vec3::new(-half, -half, z),
            Vec3::new(half, -half, z),
            Vec3::new(half, half, z),
            Vec3::new(-half, half, z),
        ],
        indices: vec![[0, 1, 2], [0, 2, 3]],
        ..Default::default()
    }
}

/// Disk of radius `r` at height `z` facing −z (toward the origin from above), as a fan of `n`.
pub fn disk_facing_down(r: f32, z: f32, n: u32) -> TriangleMesh {
    let mut positions = vec![Vec3::new(0.0, 0.0, z)];
    for i in 0..n {
        let a = i as f32 / n as f32 * std::f32::consts::TAU;
        positions.push(Vec3::new(r * a.cos(), r * a.sin(), z));
    }
    // Clockwise seen from above ⇒ normal −z.
    let indices = (0..n).map(|i| [0, 1 + (i + 1) % n, 1 + i]).collect();
    TriangleMesh {
        positions,
        indices,
        ..Default::default()
    }
}

/// Closed icosphere of radius `r` (outward normals), `levels` subdivisions.
pub fn icosphere(r: f32, levels: u32) -> TriangleMesh {
    let t = (1.0 + 5f32.sqrt()) / 2.0;
    let mut p: Vec<Vec3> = [
        (-1.0, t, 0.0),
        (1.0, t, 0.0),
        (-1.0, -t, 0.0),
        (1.0, -t, 0.0),
        (0.0, -1.0, t),
        (0.0, 1.0, t),
        (0.0, -1.0, -t),
        (0.0, 1.0, -t),
        (t, 0.0, -1.0),
        (t, 0.0, 1.0),
        (-t, 0.0, -1.0),
        (-t, 0.0, 1.0),
    ]
    .iter()
    .map(|&(x, y, z)| Vec3::new(x, y, z).normalize())
    .collect();
    let mut f: Vec<[u32; 3]> = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    for _ in 0..levels {
        let mut cache = std::collections::HashMap::new();
        let mut mid = |a: u32, b: u32, p: &mut Vec<Vec3>| -> u32 {
            *cache.entry((a.min(b), a.max(b))).or_insert_with(|| {
                p.push(((p[a as usize] + p[b as usize]) * 0.5).normalize());
                p.len() as u32 - 1
            })
        };
        let mut nf = Vec::with_capacity(f.len() * 4);
        for [a, b, c] in f {
            let (ab, bc, ca) = (mid(a, b, &mut p), mid(b, c, &mut p), mid(c, a, &mut p));
            nf.extend_from_slice(&[[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
        }
        f = nf;
    }
    TriangleMesh {
        positions: p.into_iter().map(|v| v * r).collect(),
        indices: f,
        ..Default::default()
    }
}
