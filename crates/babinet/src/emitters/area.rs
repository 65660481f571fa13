//! Diffuse area light (Mitsuba 3 `area`) on a triangle mesh: uniform radiance L leaving the
//! front side of every triangle.
//!
//! Side convention: Mitsuba 3 emits where the surface normal faces (`area.cpp` tests
//! cos θ > 0 in the shading frame; its mesh `sample_position` reports the interpolated normal
//! when the mesh has vertex normals). babinet judges the side, and takes the area-to-solid-angle
//! Jacobian, with the *geometric* normal (the triangle winding, (p1−p0)×(p2−p0)): the density is
//! then exact, and it agrees with Mitsuba for every flat emitter (rectangle, disk, cube and any
//! mesh without vertex normals). Integrators must pass the geometric normal to `eval_area` and
//! `pdf_direct`.

use super::{EmissionSample, EmitterSample};
use crate::geometry::TriangleMesh;
use crate::math::{warp, Frame};
use crate::spectrum::Spectrum;
use glam::{DVec2, DVec3};
use std::f64::consts::PI;

/// Area emitter on one shape: uniform radiance on the front side (where the normal points).
#[derive(Debug, Clone, PartialEq)]
pub struct AreaEmitter {
    /// Index of the shape in the scene.
    pub shape: usize,
    pub radiance: Spectrum,
    /// World-space triangles of the emitting shape.
    pub triangles: Vec<[DVec3; 3]>,
    /// Running sums of the triangle areas (unnormalised CDF; the last entry is `total_area`).
    pub triangle_cdf: Vec<f64>,
    pub total_area: f64,
}

/// A uniformly sampled point on the emitter's surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AreaPoint {
    pub p: DVec3,
    /// Unit geometric normal (front side).
    pub n: DVec3,
    /// Area density 1/A.
    pub pdf: f64,
}

impl AreaEmitter {
    pub fn new(shape: usize, mesh: &TriangleMesh, radiance: Spectrum) -> Self {
        let triangles: Vec<[DVec3; 3]> = (0..mesh.triangle_count())
            .map(|t| mesh.vertices(t))
            .collect();
        let mut acc = 0.0;
        let mut triangle_cdf = Vec::with_capacity(triangles.len());
        for t in &triangles {
            acc += 0.5 * (t[1] - t[0]).cross(t[2] - t[0]).length();
            triangle_cdf.push(acc);
        }
        AreaEmitter {
            shape,
            radiance,
            triangles,
            triangle_cdf,
            total_area: acc,
        }
    }

    /// Uniform point on the surface: a triangle with probability ∝ area (inverse CDF on
    /// `u.x`, reused after rescaling), then a uniform point in it (Heitz's square-to-triangle
    /// map on (u.x', u.y)).
    pub fn sample_position(&self, u: DVec2) -> Option<AreaPoint> {
        if self.total_area <= 0.0 || !self.total_area.is_finite() {
            return None;
        }
        let target = u.x * self.total_area;
        let i = self
            .triangle_cdf
            .partition_point(|&c| c <= target)
            .min(self.triangles.len() - 1);
        let lo = if i == 0 {
            0.0
        } else {
            self.triangle_cdf[i - 1]
        };
        let width = self.triangle_cdf[i] - lo;
        if width <= 0.0 {
            return None;
        }
        let ux = ((target - lo) / width).clamp(0.0, 1.0 - f64::EPSILON);
        let [a, b, c] = self.triangles[i];
        let bary = warp::square_to_triangle(DVec2::new(ux, u.y));
        let p = a * (1.0 - bary.x - bary.y) + b * bary.x + c * bary.y;
        let n = (b - a).cross(c - a).try_normalize()?;
        Some(AreaPoint {
            p,
            n,
            pdf: 1.0 / self.total_area,
        })
    }

    /// Solid-angle density of seeing point `p` (normal `n`) from `reference` when points are
    /// drawn uniformly by area: p_ω = r² / (|cos θ_e| A) (pbrt-v4 §4.6 / Veach Eq. 8.10);
    /// zero when the emitter faces away from `reference`.
    pub fn pdf_direct(&self, reference: DVec3, p: DVec3, n: DVec3) -> f64 {
        let d = p - reference;
        let dist2 = d.length_squared();
        if dist2 <= 0.0 || self.total_area <= 0.0 {
            return 0.0;
        }
        let cos_e = -n.dot(d) / dist2.sqrt();
        if cos_e <= 0.0 {
            0.0
        } else {
            dist2 / (cos_e * self.total_area)
        }
    }

    /// Direct sample from `reference`: value L/p_ω, `None` on the back side.
    pub fn sample_direct(
        &self,
        radiance: f64,
        reference: DVec3,
        u: DVec2,
    ) -> Option<EmitterSample> {
        let ps = self.sample_position(u)?;
        let d = ps.p - reference;
        let dist = d.length();
        if dist <= 0.0 {
            return None;
        }
        let wi = d / dist;
        let pdf = self.pdf_direct(reference, ps.p, ps.n);
        if pdf <= 0.0 || !pdf.is_finite() {
            return None;
        }
        Some(EmitterSample {
            p: ps.p,
            wi,
            dist,
            value: radiance / pdf,
            pdf,
            delta: false,
        })
    }

    /// Emitted ray: uniform point (pdf 1/A), cosine-weighted direction about the normal
    /// (pdf cos/π); weight L cos/(pdf_pos pdf_dir) = π L A = Φ.
    pub fn sample_emission(
        &self,
        radiance: f64,
        u_pos: DVec2,
        u_dir: DVec2,
    ) -> Option<EmissionSample> {
        let ps = self.sample_position(u_pos)?;
        let local = warp::square_to_cosine_hemisphere(u_dir);
        let pdf_dir = warp::cosine_hemisphere_pdf(local.z);
        if pdf_dir <= 0.0 {
            return None;
        }
        Some(EmissionSample {
            origin: ps.p,
            direction: Frame::from_normal(ps.n).to_world(local),
            normal: ps.n,
            pdf_pos: ps.pdf,
            pdf_dir,
            delta_pos: false,
            delta_dir: false,
            weight: radiance * local.z / (ps.pdf * pdf_dir),
        })
    }

    /// Φ = π L A for a Lambertian emitter.
    pub fn power(&self, radiance: f64) -> f64 {
        PI * radiance * self.total_area
    }
}
