//! Collimated beam of finite cross-section (Mitsuba 3 `directionalarea`): a flat shape that emits
//! only along its normal. The emitted radiance is a Dirac delta in direction, so the spectrum
//! given as `radiance` is the exitance M (W/m² per unit wavelength, or W/m² in a line), which is
//! also the irradiance E⊥ on a surface perpendicular to the beam.
//!
//! babinet requires the shape to be flat (all triangles share one normal, e.g. a `disk` or a
//! `rectangle`): the beam is then a prism of the shape's cross-section, and whether a point lies
//! inside it is decided exactly from the emitter's own triangles (the point is projected onto the
//! emitter plane against the normal and tested against each triangle). Mitsuba 3 accepts any shape
//! (it emits along the shading normal at each point); a curved `directionalarea` is an error here.
//!
//! The emitter is never hit by chance (`eval_area` = 0, `pdf_direct` = 0): every contribution comes
//! from `sample_direct` (a delta) or from emitted rays (position uniform by area, direction a delta).

use super::area::AreaEmitter;
use super::{EmissionSample, EmitterSample};
use crate::geometry::TriangleMesh;
use crate::math::Frame;
use crate::spectrum::Spectrum;
use glam::{DVec2, DVec3};

/// Largest 1 − cos of the angle between a triangle's normal and the emitter normal (f32 vertex
/// storage of a rotated flat shape leaves ~1e-7 of noise; 1e-6 is 1.4 mrad).
const FLATNESS_COS_TOLERANCE: f64 = 1e-6;
/// Largest distance of a vertex from the emitter plane, relative to the emitter's extent.
const FLATNESS_DISTANCE_TOLERANCE: f64 = 1e-5;

/// Why a shape cannot carry a `directionalarea` emitter.
#[derive(Debug, Clone, PartialEq)]
pub enum DirectionalAreaError {
    /// No triangle has a positive area.
    ZeroArea,
    /// The triangles do not share one plane and normal.
    NotFlat { max_angle_deg: f64 },
}

impl std::fmt::Display for DirectionalAreaError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            DirectionalAreaError::ZeroArea => write!(f, "the shape has zero area"),
            DirectionalAreaError::NotFlat { max_angle_deg } => write!(
                f,
                "the shape is not flat (normals differ by up to {max_angle_deg:.3}°, or vertices \
                 leave the plane); babinet's directionalarea needs a flat shape such as a disk or \
                 a rectangle"
            ),
        }
    }
}

/// A triangle of the emitter in the plane frame, with its bounding box, for the footprint test.
#[derive(Debug, Clone, Copy, PartialEq)]
struct PlaneTriangle {
    v: [DVec2; 3],
    lo: DVec2,
    hi: DVec2,
}

impl PlaneTriangle {
    /// Inside or on the boundary (edge functions of the triangle's own orientation); false for a
    /// degenerate triangle.
    fn contains(&self, q: DVec2) -> bool {
        if q.x < self.lo.x || q.y < self.lo.y || q.x > self.hi.x || q.y > self.hi.y {
            return false;
        }
        let [a, b, c] = self.v;
        let cross = |o: DVec2, p: DVec2, r: DVec2| (p - o).perp_dot(r - o);
        let d = cross(a, b, c);
        if d == 0.0 {
            return false;
        }
        let (w0, w1, w2) = (cross(a, b, q), cross(b, c, q), cross(c, a, q));
        if d > 0.0 {
            w0 >= 0.0 && w1 >= 0.0 && w2 >= 0.0
        } else {
            w0 <= 0.0 && w1 <= 0.0 && w2 <= 0.0
        }
    }
}

/// Directional area light on one flat shape: exitance `exitance` leaving along `normal`.
#[derive(Debug, Clone, PartialEq)]
pub struct DirectionalAreaEmitter {
    /// The shape's triangles and their area CDF (uniform position sampling); its `radiance`
    /// field holds the exitance.
    pub surface: AreaEmitter,
    /// Unit emission direction: the shape's (geometric) normal, from the winding.
    pub normal: DVec3,
    /// A point of the emitter plane.
    origin: DVec3,
    /// In-plane axes (`frame.n` = `normal`).
    frame: Frame,
    plane_triangles: Vec<PlaneTriangle>,
}

impl DirectionalAreaEmitter {
    /// From the world-space mesh of shape `shape`; `exitance` is the Mitsuba `radiance`
    /// parameter (W/m² per unit wavelength).
    pub fn new(
        shape: usize,
        mesh: &TriangleMesh,
        exitance: Spectrum,
    ) -> Result<Self, DirectionalAreaError> {
        let surface = AreaEmitter::new(shape, mesh, exitance);
        if !(surface.total_area > 0.0 && surface.total_area.is_finite()) {
            return Err(DirectionalAreaError::ZeroArea);
        }
        // Area-weighted normal (the sum of the triangles' doubled area vectors).
        let sum: DVec3 = surface
            .triangles
            .iter()
            .map(|[a, b, c]| (*b - *a).cross(*c - *a))
            .sum();
        let normal = sum.try_normalize().ok_or(DirectionalAreaError::ZeroArea)?;
        let origin = surface.triangles[0][0];
        let mut min_cos: f64 = 1.0;
        let mut max_dist: f64 = 0.0;
        let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
        for t in &surface.triangles {
            if let Some(n) = (t[1] - t[0]).cross(t[2] - t[0]).try_normalize() {
                min_cos = min_cos.min(n.dot(normal));
            }
            for v in t {
                max_dist = max_dist.max((*v - origin).dot(normal).abs());
                lo = lo.min(*v);
                hi = hi.max(*v);
            }
        }
        let extent = (hi - lo).length();
        if 1.0 - min_cos > FLATNESS_COS_TOLERANCE || max_dist > FLATNESS_DISTANCE_TOLERANCE * extent
        {
            return Err(DirectionalAreaError::NotFlat {
                max_angle_deg: min_cos.clamp(-1.0, 1.0).acos().to_degrees(),
            });
        }
        let frame = Frame::from_normal(normal);
        let to_plane = |p: DVec3| {
            let d = p - origin;
            DVec2::new(d.dot(frame.s), d.dot(frame.t))
        };
        let plane_triangles = surface
            .triangles
            .iter()
            .map(|t| {
                let v = [to_plane(t[0]), to_plane(t[1]), to_plane(t[2])];
                PlaneTriangle {
                    v,
                    lo: v[0].min(v[1]).min(v[2]),
                    hi: v[0].max(v[1]).max(v[2]),
                }
            })
            .collect();
        Ok(DirectionalAreaEmitter {
            surface,
            normal,
            origin,
            frame,
            plane_triangles,
        })
    }

    /// The exitance spectrum (Mitsuba's `radiance`).
    pub fn exitance(&self) -> &Spectrum {
        &self.surface.radiance
    }

    /// Area of the emitting shape (m²).
    pub fn area(&self) -> f64 {
        self.surface.total_area
    }

    /// Where the ray from `reference` against the beam (along −normal) meets the emitter, and the
    /// distance to it; `None` when `reference` is behind or in the emitter plane or outside the
    /// beam's cross-section.
    pub fn footprint(&self, reference: DVec3) -> Option<(DVec3, f64)> {
        let dist = (reference - self.origin).dot(self.normal);
        if !(dist > 0.0 && dist.is_finite()) {
            return None;
        }
        let d = reference - self.origin;
        let q = DVec2::new(d.dot(self.frame.s), d.dot(self.frame.t));
        if self.plane_triangles.iter().any(|t| t.contains(q)) {
            Some((reference - self.normal * dist, dist))
        } else {
            None
        }
    }

    /// Direct sample: wi = −normal (toward the emitter, against the beam), value E⊥ = exitance,
    /// a delta (pdf 1); `p` is the point of the emitter the light left from. `None` outside the
    /// beam.
    pub fn sample_direct(&self, exitance: f64, reference: DVec3) -> Option<EmitterSample> {
        let (p, dist) = self.footprint(reference)?;
        Some(EmitterSample {
            p,
            wi: -self.normal,
            dist,
            value: exitance,
            pdf: 1.0,
            delta: true,
        })
    }

    /// Emitted ray: uniform point by area (pdf 1/A), direction the normal (a delta, pdf 1);
    /// weight M·A = Φ.
    pub fn sample_emission(&self, exitance: f64, u_pos: DVec2) -> Option<EmissionSample> {
        let ps = self.surface.sample_position(u_pos)?;
        Some(EmissionSample {
            origin: ps.p,
            direction: self.normal,
            normal: self.normal,
            pdf_pos: ps.pdf,
            pdf_dir: 1.0,
            delta_pos: false,
            delta_dir: true,
            weight: exitance / ps.pdf,
        })
    }

    /// (pdf_pos, pdf_dir) of `sample_emission`: 1/A and 1 (the direction is a delta).
    pub fn pdf_emission(&self) -> (f64, f64) {
        (1.0 / self.surface.total_area, 1.0)
    }

    /// Φ = M·A.
    pub fn power(&self, exitance: f64) -> f64 {
        exitance * self.surface.total_area
    }
}
