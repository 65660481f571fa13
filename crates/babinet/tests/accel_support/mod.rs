//! Shared helpers of the accel_* integration tests: a tiny deterministic RNG, brute-force
//! references built on the very same per-triangle tests as the BVH, and test meshes.
#![allow(dead_code)]

use babinet::accel::triangle::{triangle_meets_ball, WatertightRay};
use babinet::accel::{Hit, Ray};
use glam::Vec3;

/// SplitMix64 (Steele, Lea, Flood 2014): deterministic test randomness without a dependency.
pub struct SplitMix(pub u64);

impl SplitMix {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    pub fn f32(&mut self) -> f32 {
        (self.next_u64() >> 40) as f32 / (1u64 << 24) as f32
    }
    pub fn range(&mut self, lo: f32, hi: f32) -> f32 {
        lo + (hi - lo) * self.f32()
    }
    pub fn unit_vector(&mut self) -> Vec3 {
        loop {
            let v = Vec3::new(
                self.range(-1.0, 1.0),
                self.range(-1.0, 1.0),
                self.range(-1.0, 1.0),
            );
            let l = v.length_squared();
            if l > 1e-4 && l <= 1.0 {
                return v / l.sqrt();
            }
        }
    }
}

pub fn brute_intersect(tris: &[[Vec3; 3]], ray: &Ray, t_max: f32) -> Option<Hit> {
    let w = WatertightRay::new(ray)?;
    let mut best: Option<Hit> = None;
    let mut tm = t_max;
    if t_max.is_nan() || t_max <= 0.0 {
        return None;
    }
    for (i, t) in tris.iter().enumerate() {
        if !t.iter().all(|v| v.is_finite()) {
            continue;
        }
        if let Some((tt, u, v)) = w.intersect(t, tm) {
            tm = tt;
            best = Some(Hit {
                prim: i as u32,
                t: tt,
                u,
                v,
            });
        }
    }
    best
}

pub fn brute_ball(tris: &[[Vec3; 3]], c: Vec3, r: f32) -> Vec<u32> {
    if r.is_nan() || r < 0.0 || !c.is_finite() {
        return vec![];
    }
    (0..tris.len() as u32)
        .filter(|&i| {
            let t = &tris[i as usize];
            t.iter().all(|v| v.is_finite()) && triangle_meets_ball(c, r, t)
        })
        .collect()
}

/// Indexed icosphere (radius 1, `level` 4:1 subdivisions), vertices shared exactly.
pub fn icosphere(level: u32) -> (Vec<Vec3>, Vec<[u32; 3]>) {
    let g = (1.0 + 5f32.sqrt()) / 2.0;
    let mut pos: Vec<Vec3> = [
        [-1.0, g, 0.0],
        [1.0, g, 0.0],
        [-1.0, -g, 0.0],
        [1.0, -g, 0.0],
        [0.0, -1.0, g],
        [0.0, 1.0, g],
        [0.0, -1.0, -g],
        [0.0, 1.0, -g],
        [g, 0.0, -1.0],
        [g, 0.0, 1.0],
        [-g, 0.0, -1.0],
        [-g, 0.0, 1.0],
    ]
    .iter()
    .map(|p| Vec3::from(*p).normalize())
    .collect();
    let mut idx: Vec<[u32; 3]> = vec![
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
    for _ in 0..level {
        let mut mid = std::collections::HashMap::new();
        let mut next = Vec::new();
        let mut m = |a: u32, b: u32, pos: &mut Vec<Vec3>| {
            *mid.entry((a.min(b), a.max(b))).or_insert_with(|| {
                pos.push(((pos[a as usize] + pos[b as usize]) * 0.5).normalize());
                pos.len() as u32 - 1
            })
        };
        for [a, b, c] in idx {
            let ab = m(a, b, &mut pos);
            let bc = m(b, c, &mut pos);
            let ca = m(c, a, &mut pos);
            next.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
        }
        idx = next;
    }
    (pos, idx)
}

/// Grid of n × m quads (2 triangles each) in the z = 0 plane over [0, n] × [0, m].
pub fn grid(n: u32, m: u32) -> (Vec<Vec3>, Vec<[u32; 3]>) {
    let mut pos = Vec::new();
    for j in 0..=m {
        for i in 0..=n {
            pos.push(Vec3::new(i as f32, j as f32, 0.0));
        }
    }
    let id = |i: u32, j: u32| j * (n + 1) + i;
    let mut idx = Vec::new();
    for j in 0..m {
        for i in 0..n {
            idx.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            idx.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    (pos, idx)
}

pub fn soup(pos: &[Vec3], idx: &[[u32; 3]]) -> Vec<[Vec3; 3]> {
    idx.iter().map(|t| t.map(|i| pos[i as usize])).collect()
}
