//! Indexed triangle meshes in world space (f32 storage like Mitsuba; shading recomputes in f64).

use crate::error::{Error, Result};
use glam::{DVec2, DVec3, Vec2, Vec3};

#[derive(Debug, Clone, Default)]
pub struct TriangleMesh {
    /// Vertex positions in world space, metres.
    pub positions: Vec<Vec3>,
    /// Optional per-vertex shading normals (world space, unit length).
    pub normals: Option<Vec<Vec3>>,
    /// Optional per-vertex texture coordinates.
    pub uvs: Option<Vec<Vec2>>,
    /// Counter-clockwise triangles (the geometric normal is (p1−p0)×(p2−p0)).
    pub indices: Vec<[u32; 3]>,
}

/// Surface data at a point of a triangle, recomputed in f64 from barycentrics.
#[derive(Debug, Clone, Copy)]
pub struct SurfacePoint {
    pub p: DVec3,
    /// Unit geometric normal (from the winding).
    pub ng: DVec3,
    /// Unit shading normal (interpolated if the mesh has normals, else `ng`), same side as `ng`
    /// is not guaranteed.
    pub ns: DVec3,
    pub uv: DVec2,
}

impl TriangleMesh {
    pub fn triangle_count(&self) -> usize {
        self.indices.len()
    }

    pub fn vertices(&self, tri: usize) -> [DVec3; 3] {
        let [a, b, c] = self.indices[tri];
        [
            self.positions[a as usize].as_dvec3(),
            self.positions[b as usize].as_dvec3(),
            self.positions[c as usize].as_dvec3(),
        ]
    }

    pub fn triangle_area(&self, tri: usize) -> f64 {
        let [a, b, c] = self.vertices(tri);
        0.5 * (b - a).cross(c - a).length()
    }

    /// Surface point at barycentrics (b1, b2): p = (1−b1−b2)·p0 + b1·p1 + b2·p2.
    pub fn surface_point(&self, tri: usize, b1: f64, b2: f64) -> SurfacePoint {
        let [a, b, c] = self.vertices(tri);
        let b0 = 1.0 - b1 - b2;
        let p = a * b0 + b * b1 + c * b2;
        let ng = (b - a).cross(c - a).normalize_or_zero();
        let idx = self.indices[tri];
        let ns = match &self.normals {
            Some(n) => {
                let v = n[idx[0] as usize].as_dvec3() * b0
                    + n[idx[1] as usize].as_dvec3() * b1
                    + n[idx[2] as usize].as_dvec3() * b2;
                v.try_normalize().unwrap_or(ng)
            }
            None => ng,
        };
        let uv = match &self.uvs {
            Some(t) => {
                t[idx[0] as usize].as_dvec2() * b0
                    + t[idx[1] as usize].as_dvec2() * b1
                    + t[idx[2] as usize].as_dvec2() * b2
            }
            None => DVec2::new(b1, b2),
        };
        SurfacePoint { p, ng, ns, uv }
    }

    /// Reverses the winding of every triangle (and the shading normals): Mitsuba's `flip_normals`.
    pub fn flip(&mut self) {
        for t in &mut self.indices {
            t.swap(1, 2);
        }
        if let Some(n) = &mut self.normals {
            for v in n.iter_mut() {
                *v = -*v;
            }
        }
    }

    /// Checks invariants: finite positions, indices in range, consistent attribute lengths.
    /// `what` names the mesh in the error (e.g. "mesh 'wall' (scenes/box.ply)").
    pub fn validate(&self, what: &str) -> Result<()> {
        let n = self.positions.len();
        if let Some(i) = self.positions.iter().position(|p| !p.is_finite()) {
            return Err(Error::invalid(
                what,
                format!(
                    "vertex {i} has a non-finite position {:?}",
                    self.positions[i]
                ),
            ));
        }
        if let Some(nrm) = &self.normals {
            if nrm.len() != n {
                return Err(Error::invalid(
                    what,
                    format!("{} normals for {n} vertices", nrm.len()),
                ));
            }
            if let Some(i) = nrm.iter().position(|p| !p.is_finite()) {
                return Err(Error::invalid(
                    what,
                    format!("vertex {i} has a non-finite normal"),
                ));
            }
        }
        if let Some(uv) = &self.uvs {
            if uv.len() != n {
                return Err(Error::invalid(
                    what,
                    format!("{} uvs for {n} vertices", uv.len()),
                ));
            }
            if let Some(i) = uv.iter().position(|t| !t.is_finite()) {
                return Err(Error::invalid(
                    what,
                    format!("vertex {i} has a non-finite texture coordinate"),
                ));
            }
        }
        for (t, tri) in self.indices.iter().enumerate() {
            if let Some(v) = tri.iter().find(|&&v| v as usize >= n) {
                return Err(Error::invalid(
                    what,
                    format!("triangle {t} references vertex {v} but there are {n}"),
                ));
            }
        }
        Ok(())
    }
}
