//! Interim brute-force implementation of the `Bvh` interface (replaced by the SAH BVH).

use super::{Hit, Ray};
use glam::Vec3;

#[derive(Debug, Clone, Default)]
pub struct Bvh {
    tris: Vec<[Vec3; 3]>,
}

/// Möller–Trumbore, for the interim implementation only.
fn hit_triangle(ray: &Ray, t: &[Vec3; 3], t_max: f32) -> Option<(f32, f32, f32)> {
    let e1 = t[1] - t[0];
    let e2 = t[2] - t[0];
    let p = ray.dir.cross(e2);
    let det = e1.dot(p);
    if det.abs() < 1e-20 {
        return None;
    }
    let inv = 1.0 / det;
    let s = ray.origin - t[0];
    let u = s.dot(p) * inv;
    if !(0.0..=1.0).contains(&u) {
        return None;
    }
    let q = s.cross(e1);
    let v = ray.dir.dot(q) * inv;
    if v < 0.0 || u + v > 1.0 {
        return None;
    }
    let tt = e2.dot(q) * inv;
    (tt > 0.0 && tt < t_max).then_some((tt, u, v))
}

impl Bvh {
    pub fn build(triangles: &[[Vec3; 3]]) -> Self {
        Bvh { tris: triangles.to_vec() }
    }

    pub fn intersect(&self, ray: &Ray, t_max: f32) -> Option<Hit> {
        let mut best: Option<Hit> = None;
        let mut tm = t_max;
        for (i, t) in self.tris.iter().enumerate() {
            if let Some((tt, u, v)) = hit_triangle(ray, t, tm) {
                tm = tt;
                best = Some(Hit { prim: i as u32, t: tt, u, v });
            }
        }
        best
    }

    pub fn occluded(&self, ray: &Ray, t_max: f32) -> bool {
        self.tris.iter().any(|t| hit_triangle(ray, t, t_max).is_some())
    }

    pub fn ball_query(&self, center: Vec3, radius: f32, out: &mut Vec<u32>) {
        let _ = (center, radius, out);
    }
}
