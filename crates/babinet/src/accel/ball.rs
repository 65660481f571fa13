//! Ball (sphere) query: every triangle meeting a closed ball.
//!
//! Traversal prunes by the squared distance from the centre to each child box (Arvo 1990, "A
//! simple method for box-sphere intersection testing", Graphics Gems), then prunes each leaf
//! lane by its triangle's box (4-wide) and applies the exact closest-point test of triangle.rs. The box test runs in f32 and the exact test in f64, so the
//! box radius is widened by [`BOX_SLACK`] to stay conservative: a box can only be culled when
//! its triangles are provably outside. The only allocation is growth of `out`.

use super::bvh::Bvh;
use super::packet::NO_PRIM;
use super::simd::F4;
use super::stack::Stack;
use super::triangle::triangle_meets_ball;
use super::wide::{GROUP, GROUPS};
use glam::Vec3;

/// Relative widening of r² in the f32 box test: the computed squared box distance has a relative
/// error below 5ε (three subtractions/products and two sums, ε = 2⁻²⁴); 16ε leaves margin.
const BOX_SLACK: f32 = 16.0 * f32::EPSILON;
/// Absolute widening of r² for radii whose square is subnormal in f32: eight of the smallest
/// subnormal steps cover the absolute rounding of the box distance (≤ one step per operation).
const BOX_SLACK_ABS: f32 = 8.0 * f32::from_bits(1);
/// Radii beyond this select the whole scene anyway (f32 geometry stays far below 10¹⁸ m) and
/// are clamped to it, so that the squared radius stays finite in f32: an infinite r² would let
/// the +∞ gap of empty lanes pass and reach their sentinel children.
pub const MAX_BALL_RADIUS: f32 = 1e18;

impl Bvh {
    /// Appends to `out` the id of every triangle whose closest point to `center` is at distance
    /// ≤ `radius` (in no particular order, each once). Negative or NaN radii select nothing.
    pub fn ball_query(&self, center: Vec3, radius: f32, out: &mut Vec<u32>) {
        self.ball_visit(center, radius, |id| {
            out.push(id);
            false
        });
    }

    /// [`Bvh::ball_query`] that stops once more than `limit` triangles are found: `true` if
    /// `out` received every triangle meeting the ball, `false` (and some of them) if it stopped.
    pub fn ball_query_at_most(
        &self,
        center: Vec3,
        radius: f32,
        limit: usize,
        out: &mut Vec<u32>,
    ) -> bool {
        let start = out.len();
        !self.ball_visit(center, radius, |id| {
            out.push(id);
            out.len() - start > limit
        })
    }

    /// Whether any triangle meets the closed ball; stops at the first one found. The cheap
    /// "nothing near this hit" test (same predicate as [`Bvh::ball_query`]).
    pub fn ball_intersects_any(&self, center: Vec3, radius: f32) -> bool {
        self.ball_visit(center, radius, |_| true)
    }

    /// Calls `found(id)` for each triangle meeting the ball until it returns true; returns
    /// whether it did.
    #[inline(always)]
    fn ball_visit(&self, center: Vec3, radius: f32, mut found: impl FnMut(u32) -> bool) -> bool {
        if self.nodes.is_empty() || radius.is_nan() || radius < 0.0 || !center.is_finite() {
            return false;
        }
        let radius = radius.min(MAX_BALL_RADIUS);
        let c = center.to_array();
        let c4 = [F4::splat(c[0]), F4::splat(c[1]), F4::splat(c[2])];
        let r2 = F4::splat(radius * radius * (1.0 + BOX_SLACK) + BOX_SLACK_ABS);
        let zero = F4::splat(0.0);
        let mut stack = Stack::new();
        stack.push((0u32, 0u32));
        while let Some((child, count)) = stack.pop() {
            if count > 0 {
                let start = child as usize;
                for pk in &self.packets[start..start + count as usize] {
                    // Per-lane triangle boxes first (cheap, 4-wide), the exact f64 test only for
                    // lanes whose box meets the ball. Unused (NaN) lanes fail the comparison.
                    let mut d2 = zero;
                    for (a, c) in c4.iter().enumerate() {
                        let (p0, p1, p2) = (
                            F4::load(&pk.p[0][a]),
                            F4::load(&pk.p[1][a]),
                            F4::load(&pk.p[2][a]),
                        );
                        let lo = F4::min_keep(p0, F4::min_keep(p1, p2));
                        let hi = F4::max_keep(p0, F4::max_keep(p1, p2));
                        let gap = F4::max_keep(F4::max_keep(lo.sub(*c), c.sub(hi)), zero);
                        d2 = d2.add(gap.mul(gap));
                    }
                    let mut mask = d2.le_mask(r2);
                    while mask != 0 {
                        let lane = mask.trailing_zeros() as usize;
                        mask &= mask - 1;
                        if pk.id[lane] != NO_PRIM
                            && triangle_meets_ball(center, radius, &pk.triangle(lane))
                            && found(pk.id[lane])
                        {
                            return true;
                        }
                    }
                }
                continue;
            }
            let n = &self.nodes[child as usize];
            let mut mask = 0;
            for g in 0..GROUPS {
                let mut d2 = zero;
                for ((lo, hi), c) in n.lo.iter().zip(&n.hi).zip(&c4) {
                    // Per-axis gap to the slab, 0 inside; +∞ for empty lanes.
                    let below = F4::load(&lo[g]).sub(*c);
                    let above = c.sub(F4::load(&hi[g]));
                    let gap = F4::max_keep(F4::max_keep(below, above), zero);
                    d2 = d2.add(gap.mul(gap));
                }
                mask |= d2.le_mask(r2) << (g * GROUP);
            }
            while mask != 0 {
                let i = mask.trailing_zeros() as usize;
                mask &= mask - 1;
                self.prefetch_child(n.child[i], n.count[i]);
                stack.push((n.child[i], n.count[i]));
            }
        }
        false
    }
}
