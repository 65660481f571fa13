//! Exact per-triangle tests: the watertight ray–triangle intersection and the triangle–sphere test.
//!
//! Both are used by the BVH kernels *and* by the brute-force references in the tests, so a BVH
//! query must reproduce brute force bit for bit.

use super::Ray;
use glam::{DVec3, Vec3};

/// Per-ray constants of the watertight test (Woop, Benthin, Wald 2013, "Watertight Ray/Triangle
/// Intersection", JCGT 2(1), §3): the dominant axis `kz` of the direction, the other two axes
/// `kx`, `ky` (swapped when `d[kz] < 0` to preserve the winding), and the shear `S` that maps the
/// ray onto the +z axis of a unit-length ray space.
#[derive(Debug, Clone, Copy)]
pub struct WatertightRay {
    pub origin: Vec3,
    pub kx: usize,
    pub ky: usize,
    pub kz: usize,
    pub sx: f32,
    pub sy: f32,
    pub sz: f32,
}

impl WatertightRay {
    /// `None` for a zero or non-finite direction, which can hit nothing.
    pub fn new(ray: &Ray) -> Option<WatertightRay> {
        let d = ray.dir;
        if !d.is_finite() || d == Vec3::ZERO || !ray.origin.is_finite() {
            return None;
        }
        let a = d.abs();
        let kz = if a.x >= a.y && a.x >= a.z {
            0
        } else if a.y >= a.z {
            1
        } else {
            2
        };
        let mut kx = (kz + 1) % 3;
        let mut ky = (kx + 1) % 3;
        let da = d.to_array();
        if da[kz] < 0.0 {
            std::mem::swap(&mut kx, &mut ky);
        }
        Some(WatertightRay {
            origin: ray.origin,
            kx,
            ky,
            kz,
            sx: da[kx] / da[kz],
            sy: da[ky] / da[kz],
            sz: 1.0 / da[kz],
        })
    }

    /// Intersection with triangle `p` at `t ∈ (0, t_max)`: `(t, u, v)` with
    /// `p = (1−u−v)·p0 + u·p1 + v·p2`. Edges and vertices shared by two triangles are hit by at
    /// least one of them (the edge functions are evaluated identically for both; when one rounds
    /// to exactly 0 it is recomputed in f64, §3.3 of the paper).
    #[inline(always)]
    pub fn intersect(&self, p: &[Vec3; 3], t_max: f32) -> Option<(f32, f32, f32)> {
        let a = (p[0] - self.origin).to_array();
        let b = (p[1] - self.origin).to_array();
        let c = (p[2] - self.origin).to_array();
        let (kx, ky, kz) = (self.kx, self.ky, self.kz);
        // Shear and scale the vertices into ray space (Eq. 3 of the paper).
        let ax = a[kx] - self.sx * a[kz];
        let ay = a[ky] - self.sy * a[kz];
        let bx = b[kx] - self.sx * b[kz];
        let by = b[ky] - self.sy * b[kz];
        let cx = c[kx] - self.sx * c[kz];
        let cy = c[ky] - self.sy * c[kz];
        // Scaled barycentrics: 2-D edge functions.
        let mut u = cx * by - cy * bx;
        let mut v = ax * cy - ay * cx;
        let mut w = bx * ay - by * ax;
        if u == 0.0 || v == 0.0 || w == 0.0 {
            let (ax, ay, bx, by, cx, cy) = (
                ax as f64, ay as f64, bx as f64, by as f64, cx as f64, cy as f64,
            );
            u = (cx * by - cy * bx) as f32;
            v = (ax * cy - ay * cx) as f32;
            w = (bx * ay - by * ax) as f32;
        }
        // Inside test with backface culling disabled: all three of one sign (zeros allowed).
        if (u < 0.0 || v < 0.0 || w < 0.0) && (u > 0.0 || v > 0.0 || w > 0.0) {
            return None;
        }
        let det = u + v + w;
        if det == 0.0 {
            return None;
        }
        let az = self.sz * a[kz];
        let bz = self.sz * b[kz];
        let cz = self.sz * c[kz];
        let t_scaled = u * az + v * bz + w * cz;
        let inv_det = 1.0 / det;
        let t = t_scaled * inv_det;
        // NaN fails both comparisons; t must be strictly inside (0, t_max).
        if t > 0.0 && t < t_max {
            Some((t, v * inv_det, w * inv_det))
        } else {
            None
        }
    }
}

/// Squared distance from `q` to the closest point of triangle `t`, in f64 (Ericson, Real-Time
/// Collision Detection, §5.1.5, `ClosestPtPointTriangle`: Voronoi regions of the vertices, edges
/// and face). Degenerate (zero-area) triangles fall back to the closest of the three edges.
pub fn distance_sq_point_triangle(q: Vec3, t: &[Vec3; 3]) -> f64 {
    let p = q.as_dvec3();
    let (a, b, c) = (t[0].as_dvec3(), t[1].as_dvec3(), t[2].as_dvec3());
    let ab = b - a;
    let ac = c - a;
    let ap = p - a;
    let d1 = ab.dot(ap);
    let d2 = ac.dot(ap);
    if d1 <= 0.0 && d2 <= 0.0 {
        return ap.length_squared(); // vertex region A
    }
    let bp = p - b;
    let d3 = ab.dot(bp);
    let d4 = ac.dot(bp);
    if d3 >= 0.0 && d4 <= d3 {
        return bp.length_squared(); // vertex region B
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        let s = d1 / (d1 - d3);
        return (p - (a + ab * s)).length_squared(); // edge AB
    }
    let cp = p - c;
    let d5 = ab.dot(cp);
    let d6 = ac.dot(cp);
    if d6 >= 0.0 && d5 <= d6 {
        return cp.length_squared(); // vertex region C
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        let s = d2 / (d2 - d6);
        return (p - (a + ac * s)).length_squared(); // edge AC
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        let s = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return (p - (b + (c - b) * s)).length_squared(); // edge BC
    }
    let denom = va + vb + vc;
    if denom.is_finite() && denom > 0.0 {
        let v = vb / denom;
        let w = vc / denom;
        return (p - (a + ab * v + ac * w)).length_squared(); // face
    }
    segment_distance_sq(p, a, b)
        .min(segment_distance_sq(p, b, c))
        .min(segment_distance_sq(p, c, a))
}

fn segment_distance_sq(p: DVec3, a: DVec3, b: DVec3) -> f64 {
    let ab = b - a;
    let l2 = ab.length_squared();
    let s = if l2 > 0.0 {
        ((p - a).dot(ab) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p - (a + ab * s)).length_squared()
}

/// The exact test of `Bvh::ball_query`: does triangle `t` meet the closed ball (centre, radius)?
pub fn triangle_meets_ball(center: Vec3, radius: f32, t: &[Vec3; 3]) -> bool {
    let r = radius as f64;
    distance_sq_point_triangle(center, t) <= r * r
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ray(o: [f32; 3], d: [f32; 3]) -> Ray {
        Ray {
            origin: Vec3::from(o),
            dir: Vec3::from(d),
        }
    }

    const TRI: [Vec3; 3] = [
        Vec3::new(0.0, 0.0, 0.0),
        Vec3::new(1.0, 0.0, 0.0),
        Vec3::new(0.0, 1.0, 0.0),
    ];

    #[test]
    fn watertight_hit_returns_t_and_barycentrics() {
        let w = WatertightRay::new(&ray([0.25, 0.5, 2.0], [0.0, 0.0, -1.0])).unwrap();
        let (t, u, v) = w.intersect(&TRI, f32::INFINITY).unwrap();
        assert!((t - 2.0).abs() < 1e-6 && (u - 0.25).abs() < 1e-6 && (v - 0.5).abs() < 1e-6);
        // Back side hits too (no culling); behind the origin and beyond t_max do not.
        let w = WatertightRay::new(&ray([0.25, 0.5, -2.0], [0.0, 0.0, 1.0])).unwrap();
        assert!(w.intersect(&TRI, f32::INFINITY).is_some());
        assert!(w.intersect(&TRI, 2.0).is_none());
        let w = WatertightRay::new(&ray([0.25, 0.5, 2.0], [0.0, 0.0, 1.0])).unwrap();
        assert!(w.intersect(&TRI, f32::INFINITY).is_none());
    }

    #[test]
    fn degenerate_inputs_never_hit() {
        assert!(WatertightRay::new(&ray([0.0; 3], [0.0; 3])).is_none());
        let w = WatertightRay::new(&ray([0.2, 0.2, 1.0], [0.0, 0.0, -1.0])).unwrap();
        let flat = [Vec3::ZERO, Vec3::X, Vec3::X * 2.0];
        assert!(w.intersect(&flat, f32::INFINITY).is_none());
    }

    #[test]
    fn closest_point_regions() {
        let d = |p: [f32; 3]| distance_sq_point_triangle(Vec3::from(p), &TRI);
        assert!((d([0.2, 0.2, 3.0]) - 9.0).abs() < 1e-12); // face
        assert!((d([-1.0, -1.0, 0.0]) - 2.0).abs() < 1e-12); // vertex A
        assert!((d([0.5, -2.0, 0.0]) - 4.0).abs() < 1e-12); // edge AB
        assert!((d([1.0, 1.0, 0.0]) - 0.5).abs() < 1e-12); // edge BC
        let point = [Vec3::ONE; 3];
        assert!((distance_sq_point_triangle(Vec3::ZERO, &point) - 3.0).abs() < 1e-12);
        let seg = [Vec3::ZERO, Vec3::X, Vec3::X * 2.0];
        assert!((distance_sq_point_triangle(Vec3::new(1.5, 1.0, 0.0), &seg) - 1.0).abs() < 1e-12);
    }
}
