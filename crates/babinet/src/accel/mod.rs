//! Ray acceleration: a triangle BVH with closest-hit, any-hit and ball (sphere) queries.
//!
//! Interface contract (kept stable for the rest of the engine):
//! - `Bvh::build(&[[Vec3; 3]])` over world-space triangles, primitive ids = slice indices;
//! - `intersect(&Ray, t_max)` → closest `Hit` with t in (0, t_max), barycentrics (u, v) such that
//!   p = (1−u−v)·p0 + u·p1 + v·p2;
//! - `occluded(&Ray, t_max)` → any hit in (0, t_max);
//! - `ball_query(center, radius, &mut out)` → every triangle intersecting the closed ball.
//!
//! Beyond the contract: `Bvh::build_with(tris, parallel)` (serial or rayon build), `stats()`
//! ([`BvhStats`]: nodes, leaves, depth, SAH cost, memory), `bounds()`, `is_empty()`, and the
//! reference per-triangle tests in [`triangle`] (`WatertightRay`, `distance_sq_point_triangle`,
//! `triangle_meets_ball`). Guarantees: closest hits are bit-identical to a brute-force loop over
//! `triangle::WatertightRay::intersect` (same t, u, v; on exact ties either triangle); shared
//! edges and vertices of a closed mesh never let a ray through; `ball_query` returns exactly the
//! triangles with `distance_sq_point_triangle ≤ r²` (computed in f64); queries allocate nothing
//! (the traversal stack lives on the call stack) except growth of the caller's `out`.
//! Triangles with a non-finite coordinate are ignored. Rays with a zero or non-finite direction
//! hit nothing.
//!
//! Layout: `build` (binned SAH, rayon) → `wide` (collapse to 8-wide SoA nodes, leaves as
//! `packet`s of four triangles) → queries in `traverse` (rays) and `ball` (spheres); the exact
//! per-triangle reference tests are in `triangle`
//! (watertight ray test, closest point) and are public so that tests and other modules can use
//! the very same arithmetic as brute-force references.

mod aabb;
mod ball;
mod build;
mod bvh;
mod packet;
pub(crate) mod simd;
mod stack;
mod traverse;
pub mod triangle;
mod wide;

pub use ball::MAX_BALL_RADIUS;
pub use build::{BIN_COUNT, MAX_LEAF_SIZE, TRAVERSAL_COST};
pub use bvh::{Bvh, BvhStats};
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

#[cfg(test)]
mod tests {
    use super::*;

    fn assert_traits<T: Send + Sync + Clone + std::fmt::Debug + Default>() {}

    #[test]
    fn bvh_has_contract_traits() {
        assert_traits::<Bvh>();
    }

    #[test]
    fn empty_and_single_triangle() {
        let ray = Ray {
            origin: Vec3::new(0.2, 0.2, 1.0),
            dir: Vec3::NEG_Z,
        };
        let empty = Bvh::default();
        assert!(empty.intersect(&ray, f32::INFINITY).is_none());
        assert!(!empty.occluded(&ray, f32::INFINITY));
        let mut out = vec![];
        empty.ball_query(Vec3::ZERO, 1.0, &mut out);
        assert!(out.is_empty());
        assert!(Bvh::build(&[]).is_empty());

        let bvh = Bvh::build(&[[Vec3::ZERO, Vec3::X, Vec3::Y]]);
        let h = bvh.intersect(&ray, f32::INFINITY).unwrap();
        assert_eq!(h.prim, 0);
        assert!((h.t - 1.0).abs() < 1e-6 && (h.u - 0.2).abs() < 1e-6 && (h.v - 0.2).abs() < 1e-6);
        assert!(bvh.occluded(&ray, 1.5) && !bvh.occluded(&ray, 0.5));
        bvh.ball_query(Vec3::new(0.0, 0.0, 0.9), 1.0, &mut out);
        assert_eq!(out, vec![0]);
    }

    #[test]
    fn non_finite_triangles_are_dropped() {
        let bvh = Bvh::build(&[
            [Vec3::NAN, Vec3::X, Vec3::Y],
            [Vec3::ZERO, Vec3::X, Vec3::Y],
        ]);
        assert_eq!(bvh.stats().triangles, 1);
        let h = bvh
            .intersect(
                &Ray {
                    origin: Vec3::new(0.2, 0.2, 1.0),
                    dir: Vec3::NEG_Z,
                },
                10.0,
            )
            .unwrap();
        assert_eq!(h.prim, 1);
    }
}
