//! Ray acceleration: a triangle BVH with closest-hit, any-hit and ball (sphere) queries.
//!
//! Interface contract (kept stable for the rest of the engine):
//! - `Bvh::build(&[[Vec3; 3]])` over world-space triangles, primitive ids = slice indices;
//! - `intersect(&Ray, t_max)` → closest `Hit` with t in (0, t_max), barycentrics (u, v) such that
//!   p = (1−u−v)·p0 + u·p1 + v·p2;
//! - `occluded(&Ray, t_max)` → any hit in (0, t_max);
//! - `ball_query(center, radius, &mut out)` → every triangle intersecting the closed ball.

mod bvh;

pub use bvh::Bvh;
use glam::Vec3;

/// A ray in f32 for traversal. `dir` need not be normalised; `t` is in units of `dir`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ray {
    pub origin: Vec3,
    pub dir: Vec3,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hit {
    pub prim: u32,
    pub t: f32,
    pub u: f32,
    pub v: f32,
}
