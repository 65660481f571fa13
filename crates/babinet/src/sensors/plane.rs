//! Non-imaging plane sensors: a planar parallelogram (in practice a rectangle) split into W×H
//! pixels, each recording the mean irradiance over its area on the side of `normal`.
//!
//! Layout: pixel (x, y) covers `corner + a·edge_u + b·edge_v` for a ∈ [x/W, (x+1)/W),
//! b ∈ [y/H, (y+1)/H). For Mitsuba's `rectangle` (local square [−1, 1]² at z = 0, normal +z) the
//! corner is local (−1, +1), `edge_u` runs to local +x and `edge_v` to local −y: the image is the
//! rectangle seen from its front (normal) side, column 0 at local x = −1, row 0 at local y = +1.
//!
//! Frame rule for meshes (`PlaneSensor::on_shape`): the mesh must be planar (every vertex within
//! `PLANAR_TOLERANCE` × its bounding-box diagonal of the plane, every triangle facing the same
//! way) and must exactly fill a rectangle (area equal to the rectangle's within
//! `AREA_TOLERANCE`), the rectangle being
//! 1. if the mesh has texture coordinates that are an affine function of position: the image of
//!    the UV bounding box (columns follow +u, rows follow −v, i.e. the texture seen upright); this
//!    is what Mitsuba's `rectangle` gives (u = (x+1)/2, v = (y+1)/2);
//! 2. otherwise the minimum-area bounding rectangle in the plane (one side along a convex-hull
//!    edge), oriented so that image "up" is the side direction closest to world +y (ties: to
//!    world −z, then +x) and image "right" = up × normal.
//!
//! The measured side is the geometric normal's side (the winding): `flip_normals` changes the
//! measured side, not the pixel layout.

use crate::geometry::{Transform, TriangleMesh};
use crate::math::Frame;
use glam::{DVec2, DVec3};

/// Largest distance of a vertex from the plane, relative to the mesh's bounding-box diagonal
/// (vertices are stored in f32: ~6e-8 relative).
pub const PLANAR_TOLERANCE: f64 = 1e-5;
/// Largest relative difference between the mesh area and its rectangle's area.
pub const AREA_TOLERANCE: f64 = 1e-4;

/// A planar rectangle split into W×H pixels measuring irradiance on its normal side.
#[derive(Debug, Clone, PartialEq)]
pub struct PlaneSensor {
    /// Top-left corner of pixel (0, 0).
    corner: DVec3,
    /// Full image width (along columns) and height (along rows, downward).
    edge_u: DVec3,
    edge_v: DVec3,
    normal: DVec3,
    width: u32,
    height: u32,
    shape: Option<usize>,
    /// Dual basis: (p − corner)·dual_u = a, (p − corner)·dual_v = b.
    dual_u: DVec3,
    dual_v: DVec3,
    area: f64,
}

impl PlaneSensor {
    /// A sensor over `corner + [0,1)·edge_u + [0,1)·edge_v`, measuring on the side of `normal`
    /// (normalised here; it must be perpendicular to both edges).
    pub fn new(
        corner: DVec3,
        edge_u: DVec3,
        edge_v: DVec3,
        normal: DVec3,
        (width, height): (u32, u32),
        shape: Option<usize>,
    ) -> std::result::Result<Self, String> {
        if width == 0 || height == 0 {
            return Err(format!("film size {width}×{height} must be at least 1×1"));
        }
        let cross = edge_u.cross(edge_v);
        let area = cross.length();
        let scale = edge_u.length() * edge_v.length();
        if !(area > 1e-12 * scale && area.is_finite() && area > 0.0) {
            return Err("the plane is degenerate (zero area)".into());
        }
        let normal = normal.normalize_or_zero();
        if normal == DVec3::ZERO
            || normal.dot(edge_u).abs() > 1e-6 * edge_u.length()
            || normal.dot(edge_v).abs() > 1e-6 * edge_v.length()
        {
            return Err("the normal is not perpendicular to the plane".into());
        }
        let (uu, uv, vv) = (edge_u.dot(edge_u), edge_u.dot(edge_v), edge_v.dot(edge_v));
        let det = uu * vv - uv * uv;
        Ok(PlaneSensor {
            corner,
            edge_u,
            edge_v,
            normal,
            width,
            height,
            shape,
            dual_u: (edge_u * vv - edge_v * uv) / det,
            dual_v: (edge_v * uu - edge_u * uv) / det,
            area,
        })
    }

    /// The virtual plane: local square [−1, 1]² at z = 0 under `to_world`, normal = the
    /// transformed +z (like Mitsuba's `rectangle`), same layout as a rectangle shape.
    pub fn virtual_plane(
        to_world: &Transform,
        width: u32,
        height: u32,
    ) -> std::result::Result<Self, String> {
        let corner = to_world.point(DVec3::new(-1.0, 1.0, 0.0));
        let edge_u = to_world.vector(DVec3::new(2.0, 0.0, 0.0));
        let edge_v = to_world.vector(DVec3::new(0.0, -2.0, 0.0));
        let normal = to_world.normal(DVec3::Z);
        Self::new(corner, edge_u, edge_v, normal, (width, height), None)
    }

    /// The sensor over shape `shape` with world-space mesh `mesh` (see the module's frame rule);
    /// the message says why the mesh is not a planar rectangle.
    pub fn on_shape(
        shape: usize,
        mesh: &TriangleMesh,
        width: u32,
        height: u32,
    ) -> std::result::Result<Self, String> {
        let (corner, edge_u, edge_v, normal) = rectangle_of(mesh)?;
        Self::new(corner, edge_u, edge_v, normal, (width, height), Some(shape))
    }

    /// Unit normal: the measured side.
    pub fn normal(&self) -> DVec3 {
        self.normal
    }
    /// The scene shape the sensor lies on; `None` for a virtual plane.
    pub fn shape(&self) -> Option<usize> {
        self.shape
    }
    pub fn area(&self) -> f64 {
        self.area
    }
    pub fn pixel_area(&self) -> f64 {
        self.area / (self.width as f64 * self.height as f64)
    }
    pub fn resolution(&self) -> (u32, u32) {
        (self.width, self.height)
    }
    /// Top-left corner (of pixel (0, 0)).
    pub fn corner(&self) -> DVec3 {
        self.corner
    }
    /// Full edge along image columns (x).
    pub fn edge_u(&self) -> DVec3 {
        self.edge_u
    }
    /// Full edge along image rows (y, downward).
    pub fn edge_v(&self) -> DVec3 {
        self.edge_v
    }

    /// The point at image coordinates (a, b) ∈ [0, 1]² (a along columns, b along rows).
    pub fn point_at(&self, a: f64, b: f64) -> DVec3 {
        self.corner + a * self.edge_u + b * self.edge_v
    }

    /// Uniform point in pixel (x, y), u ∈ [0,1)²: area pdf 1/pixel_area.
    pub fn sample_in_pixel(&self, x: u32, y: u32, u: DVec2) -> DVec3 {
        let a = (x as f64 + u.x) / self.width as f64;
        let b = (y as f64 + u.y) / self.height as f64;
        self.point_at(a, b)
    }

    /// Uniform point over the whole rectangle (area pdf 1/area) and its pixel index y*W+x.
    pub fn sample_point(&self, u: DVec2) -> (DVec3, usize) {
        let x = ((u.x * self.width as f64) as u32).min(self.width - 1);
        let y = ((u.y * self.height as f64) as u32).min(self.height - 1);
        (
            self.point_at(u.x, u.y),
            y as usize * self.width as usize + x as usize,
        )
    }

    /// Pixel index containing world point p (assumed on the plane), None outside.
    pub fn pixel_of(&self, p: DVec3) -> Option<usize> {
        let d = p - self.corner;
        let (a, b) = (d.dot(self.dual_u), d.dot(self.dual_v));
        if !((0.0..1.0).contains(&a) && (0.0..1.0).contains(&b)) {
            return None;
        }
        let x = ((a * self.width as f64) as u32).min(self.width - 1);
        let y = ((b * self.height as f64) as u32).min(self.height - 1);
        Some(y as usize * self.width as usize + x as usize)
    }
}

/// (corner, edge_u, edge_v, normal) of the rectangle a planar mesh fills (module docs).
fn rectangle_of(mesh: &TriangleMesh) -> std::result::Result<(DVec3, DVec3, DVec3, DVec3), String> {
    let n_tri = mesh.triangle_count();
    if n_tri == 0 || mesh.positions.is_empty() {
        return Err("it has no triangles".into());
    }
    let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
    for p in &mesh.positions {
        lo = lo.min(p.as_dvec3());
        hi = hi.max(p.as_dvec3());
    }
    let diag = (hi - lo).length();
    let mut sum = DVec3::ZERO;
    let mut area = 0.0;
    for t in 0..n_tri {
        let [a, b, c] = mesh.vertices(t);
        let c2 = (b - a).cross(c - a);
        sum += c2;
        area += 0.5 * c2.length();
    }
    if area.is_nan() || area <= 0.0 {
        return Err("it has zero area".into());
    }
    if 0.5 * sum.length() < area * (1.0 - AREA_TOLERANCE) {
        return Err("it is not planar (its triangles do not all face the same way)".into());
    }
    let normal = sum.normalize();
    let origin = mesh.positions[0].as_dvec3();
    let tol = PLANAR_TOLERANCE * diag;
    for (k, p) in mesh.positions.iter().enumerate() {
        let off = (p.as_dvec3() - origin).dot(normal).abs();
        if off > tol {
            return Err(format!(
                "it is not planar (vertex {k} lies {off:.3e} m off the plane; tolerance {tol:.3e} m)"
            ));
        }
    }
    let (corner, edge_u, edge_v) = match uv_rectangle(mesh, normal, tol) {
        Some(r) => r,
        None => hull_rectangle(mesh, normal, origin),
    };
    let rect = edge_u.cross(edge_v).length();
    if (rect - area).abs() > AREA_TOLERANCE * rect {
        return Err(format!(
            "it does not fill a rectangle (mesh area {area:.6e} m², its bounding rectangle {rect:.6e} m²)"
        ));
    }
    Ok((corner, edge_u, edge_v, normal))
}

/// Rule 1: the UV bounding box mapped by the affine UV → position map, if the UVs are affine.
fn uv_rectangle(mesh: &TriangleMesh, normal: DVec3, tol: f64) -> Option<(DVec3, DVec3, DVec3)> {
    let uvs = mesh.uvs.as_ref()?;
    if uvs.len() != mesh.positions.len() {
        return None;
    }
    // The triangle with the largest UV area fixes the map p = o + u·eu + v·ev.
    let (mut best, mut best_area) = (0, 0.0);
    for (t, idx) in mesh.indices.iter().enumerate() {
        let [a, b, c] = idx.map(|i| uvs[i as usize].as_dvec2());
        let ar = (b - a).perp_dot(c - a).abs();
        if ar > best_area {
            best = t;
            best_area = ar;
        }
    }
    if best_area <= 0.0 {
        return None;
    }
    let idx = mesh.indices[best];
    let [ta, tb, tc] = idx.map(|i| uvs[i as usize].as_dvec2());
    let [pa, pb, pc] = mesh.vertices(best);
    let (d1, d2) = (tb - ta, tc - ta);
    let det = d1.perp_dot(d2);
    let (q1, q2) = (pb - pa, pc - pa);
    // [q1 q2] = [eu ev]·[[d1.x d2.x],[d1.y d2.y]] ⇒ [eu ev] = [q1 q2]·inverse.
    let eu = (q1 * d2.y - q2 * d1.y) / det;
    let ev = (q2 * d1.x - q1 * d2.x) / det;
    let o = pa - ta.x * eu - ta.y * ev;
    let (mut umin, mut umax, mut vmin, mut vmax) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for (p, t) in mesh.positions.iter().zip(uvs) {
        let t = t.as_dvec2();
        if (o + t.x * eu + t.y * ev - p.as_dvec3()).length() > tol.max(1e-30) * 10.0 {
            return None;
        }
        umin = umin.min(t.x);
        umax = umax.max(t.x);
        vmin = vmin.min(t.y);
        vmax = vmax.max(t.y);
    }
    let corner = o + umin * eu + vmax * ev;
    let (edge_u, edge_v) = ((umax - umin) * eu, -(vmax - vmin) * ev);
    // Keep the exact in-plane directions (remove any f32 out-of-plane tilt).
    let flat = |e: DVec3| e - normal * e.dot(normal);
    Some((corner, flat(edge_u), flat(edge_v)))
}

/// Rule 2: the minimum-area bounding rectangle, "up" closest to world +y (then −z, then +x).
fn hull_rectangle(mesh: &TriangleMesh, normal: DVec3, origin: DVec3) -> (DVec3, DVec3, DVec3) {
    let f = Frame::from_normal(normal);
    let mut pts: Vec<DVec2> = mesh
        .positions
        .iter()
        .map(|p| {
            let d = p.as_dvec3() - origin;
            DVec2::new(d.dot(f.s), d.dot(f.t))
        })
        .collect();
    let hull = convex_hull(&mut pts);
    let extents = |dir: DVec2| {
        let perp = dir.perp();
        let (mut a0, mut a1, mut b0, mut b1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        for q in &hull {
            a0 = a0.min(q.dot(dir));
            a1 = a1.max(q.dot(dir));
            b0 = b0.min(q.dot(perp));
            b1 = b1.max(q.dot(perp));
        }
        (a1 - a0) * (b1 - b0)
    };
    let mut best_dir = DVec2::X;
    let mut best = f64::INFINITY;
    for i in 0..hull.len() {
        let e = hull[(i + 1) % hull.len()] - hull[i];
        if e.length() == 0.0 {
            continue;
        }
        let d = e.normalize();
        let a = extents(d);
        if a < best * (1.0 - 1e-12) {
            best = a;
            best_dir = d;
        }
    }
    let side_a = best_dir.x * f.s + best_dir.y * f.t;
    let side_b = normal.cross(side_a);
    let key = |d: DVec3| (d.y, -d.z, d.x);
    let mut up = side_a;
    for c in [side_a, -side_a, side_b, -side_b] {
        let (k, ku) = (key(c), key(up));
        let better = if (k.0 - ku.0).abs() > 1e-9 {
            k.0 > ku.0
        } else if (k.1 - ku.1).abs() > 1e-9 {
            k.1 > ku.1
        } else {
            k.2 > ku.2 + 1e-9
        };
        if better {
            up = c;
        }
    }
    let right = up.cross(normal);
    let (mut r0, mut r1, mut u0, mut u1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for p in &mesh.positions {
        let d = p.as_dvec3() - origin;
        r0 = r0.min(d.dot(right));
        r1 = r1.max(d.dot(right));
        u0 = u0.min(d.dot(up));
        u1 = u1.max(d.dot(up));
    }
    let corner = origin + r0 * right + u1 * up;
    (corner, (r1 - r0) * right, -(u1 - u0) * up)
}

/// Andrew's monotone chain; counter-clockwise, no repeated or collinear points.
fn convex_hull(pts: &mut [DVec2]) -> Vec<DVec2> {
    pts.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    let mut hull: Vec<DVec2> = Vec::with_capacity(pts.len() + 1);
    let cross = |o: DVec2, a: DVec2, b: DVec2| (a - o).perp_dot(b - o);
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &DVec2>> = if pass == 0 {
            Box::new(pts.iter())
        } else {
            Box::new(pts.iter().rev())
        };
        for &p in iter {
            while hull.len() >= start + 2
                && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0
            {
                hull.pop();
            }
            hull.push(p);
        }
        hull.pop();
    }
    hull
}
