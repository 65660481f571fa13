//! The opening of the last FSD region, as the exit-point sampler needs it (FSD §6 "Practical
//! considerations": the diffracted ray leaves from "a point inside the aperture 𝒜⊥", found by
//! rejection sampling).
//!
//! 𝒜⊥ is what the region's triangles, projected on the screen, leave uncovered (the aperture
//! construction's obstacle is the same projection). A proposal on it is then confirmed by a ray
//! along ẑ through the search radius's depth, so the diffracted ray cannot re-hit nearby
//! geometry. Most proposals land on the obstacle (a slit holds a few % of the beam): the 2-D
//! test rejects them without a ray.
//!
//! **The opening's box.** Even a cheap test would be paid ~50 times per exit point.
//! [`opening_box`] finds an axis-aligned box B that provably holds every uncovered point of the
//! disc |q| ≤ R: coverage can change only across the triangles' edges, minus the edges two of
//! them share from opposite sides (interior edges); B bounds the others where they enter the
//! square |qₓ|, |q_y| ≤ R, so each of the (at most four, convex) parts of the disc outside B is
//! crossed by none of them and is covered throughout or not at all — one test each decides.
//! Proposals then come from B alone.

use super::fsd_region::FsdRegionScratch;
use super::Scene;
use crate::optics::fsd::ScreenFrame;
use glam::DVec2;

/// One region triangle on the screen: corners and box (for a cheap miss).
#[derive(Debug, Clone, Copy)]
pub struct ScreenObstacle {
    /// Shape and mesh vertex indices (shared edges of one mesh share both).
    shape: u32,
    ids: [u32; 3],
    q: [DVec2; 3],
    /// Twice the signed area (q₁ − q₀) × (q₂ − q₀), never 0.
    area2: f64,
    lo: DVec2,
    hi: DVec2,
}

impl ScreenObstacle {
    /// Does the triangle cover screen point `q`? Its closed interior: a point on an edge counts
    /// as covered (the ray test hits edges too, watertight).
    #[inline]
    fn covers(&self, q: DVec2) -> bool {
        if q.x < self.lo.x || q.y < self.lo.y || q.x > self.hi.x || q.y > self.hi.y {
            return false;
        }
        let [a, b, c] = self.q;
        // Barycentric weights × area2, all with area2's sign inside.
        let w0 = (c - b).perp_dot(q - b);
        let w1 = (a - c).perp_dot(q - c);
        let w2 = (b - a).perp_dot(q - a);
        if self.area2 > 0.0 {
            w0 >= 0.0 && w1 >= 0.0 && w2 >= 0.0
        } else {
            w0 <= 0.0 && w1 <= 0.0 && w2 <= 0.0
        }
    }
}

impl Scene {
    /// Projects the triangles of the region the last [`Scene::fsd_lobe`] call gathered with
    /// `scratch` onto `frame`'s screen (edge-on ones, which cover nothing, are left out), for
    /// [`covered`] and [`opening_box`] (with the second, scratch, slice). Valid until the next
    /// `fsd_lobe` call with the same scratch.
    #[allow(clippy::type_complexity)]
    pub fn fsd_region_obstacle<'s>(
        &self,
        frame: &ScreenFrame,
        scratch: &'s mut FsdRegionScratch,
    ) -> (&'s [ScreenObstacle], &'s mut Vec<(u32, u32, u32, u32)>) {
        let (region, out, edges) = scratch.region_and_obstacle();
        out.clear();
        for &prim in region.iter() {
            let (shape, tri) = self.locate_primitive(prim);
            let mesh = &self.shapes[shape].mesh;
            let q = mesh.vertices(tri).map(|v| frame.project(v).0);
            let area2 = (q[1] - q[0]).perp_dot(q[2] - q[0]);
            if area2 == 0.0 || !area2.is_finite() {
                continue;
            }
            out.push(ScreenObstacle {
                shape: shape as u32,
                ids: mesh.indices[tri],
                q,
                area2,
                lo: q[0].min(q[1]).min(q[2]),
                hi: q[0].max(q[1]).max(q[2]),
            });
        }
        (out, edges)
    }
}

/// The index of a triangle of `obstacle` that covers screen point `q`, trying triangle `first`
/// first (a hint: the previous answer). `Some` ⇒ q is on the projected obstacle, not in the
/// opening.
pub fn covered(obstacle: &[ScreenObstacle], first: usize, q: DVec2) -> Option<usize> {
    if obstacle.get(first).is_some_and(|t| t.covers(q)) {
        return Some(first);
    }
    obstacle.iter().position(|t| t.covers(q))
}

/// Relative widening of the opening box (rounding of the clipped edge ends).
const BOX_SLACK: f64 = 1e-9;

/// A box (lo, hi) on the screen, inside the square |qₓ|, |q_y| ≤ `radius`, that holds every
/// point of the disc |q| ≤ `radius` that no triangle of `obstacle` covers (module docs), or `None` when no such box is smaller than the square. `Some` with
/// lo > hi: the whole disc is covered. `edges` is scratch.
pub fn opening_box(
    obstacle: &[ScreenObstacle],
    radius: f64,
    edges: &mut Vec<(u32, u32, u32, u32)>,
) -> Option<(DVec2, DVec2)> {
    // Every edge as (shape, lower id, higher id, triangle << 2 | local edge).
    edges.clear();
    for (i, t) in obstacle.iter().enumerate() {
        for k in 0..3 {
            let (a, b) = (t.ids[k], t.ids[(k + 1) % 3]);
            edges.push((t.shape, a.min(b), a.max(b), (i as u32) << 2 | k as u32));
        }
    }
    edges.sort_unstable();
    let (mut lo, mut hi) = (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY));
    let mut i = 0;
    while i < edges.len() {
        let mut j = i + 1;
        while j < edges.len()
            && edges[j].0 == edges[i].0
            && edges[j].1 == edges[i].1
            && edges[j].2 == edges[i].2
        {
            j += 1;
        }
        if j - i != 2 || !opposite_sides(obstacle, edges[i].3, edges[i + 1].3) {
            for e in &edges[i..j] {
                let t = &obstacle[(e.3 >> 2) as usize];
                let k = (e.3 & 3) as usize;
                if let Some((p, q)) = clip_to_square(t.q[k], t.q[(k + 1) % 3], radius) {
                    (lo, hi) = (lo.min(p).min(q), hi.max(p).max(q));
                }
            }
        }
        i = j;
    }
    let slack = BOX_SLACK * radius;
    let (lo, hi) = (
        (lo - slack).max(DVec2::splat(-radius)),
        (hi + slack).min(DVec2::splat(radius)),
    );
    if lo.x > hi.x || lo.y > hi.y {
        // No edge crosses the square: the disc is covered throughout or not at all.
        return covered(obstacle, 0, DVec2::ZERO)
            .map(|_| (DVec2::splat(radius), DVec2::splat(-radius)));
    }
    // One point inside each part of the disc beyond a side of the box (parts that exist).
    let m = |a: f64, b: f64| 0.5 * (a + b);
    let parts = [
        (lo.x > -radius).then(|| DVec2::new(m(-radius, lo.x), 0.0)),
        (hi.x < radius).then(|| DVec2::new(m(hi.x, radius), 0.0)),
        (lo.y > -radius).then(|| DVec2::new(0.0, m(-radius, lo.y))),
        (hi.y < radius).then(|| DVec2::new(0.0, m(hi.y, radius))),
    ];
    let mut hint = 0;
    for p in parts.into_iter().flatten() {
        hint = covered(obstacle, hint, p)?;
    }
    Some((lo, hi))
}

/// Do the two uses `a`, `b` (triangle << 2 | local edge) of one shared edge lie on opposite
/// sides of it on the screen (an interior edge: coverage continues across it)?
fn opposite_sides(obstacle: &[ScreenObstacle], a: u32, b: u32) -> bool {
    let side = |tl: u32| {
        let t = &obstacle[(tl >> 2) as usize];
        let k = (tl & 3) as usize;
        let (p, q, r) = (t.q[k], t.q[(k + 1) % 3], t.q[(k + 2) % 3]);
        // Measured along the edge's own key order, so both uses see one orientation.
        let flip = t.ids[k] > t.ids[(k + 1) % 3];
        let s = (q - p).perp_dot(r - p);
        if flip {
            -s
        } else {
            s
        }
    };
    let (sa, sb) = (side(a), side(b));
    (sa > 0.0 && sb < 0.0) || (sa < 0.0 && sb > 0.0)
}

/// The part of segment [a, b] inside the square |x|, |y| ≤ r (Liang–Barsky).
fn clip_to_square(a: DVec2, b: DVec2, r: f64) -> Option<(DVec2, DVec2)> {
    let d = b - a;
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-d.x, a.x + r),
        (d.x, r - a.x),
        (-d.y, a.y + r),
        (d.y, r - a.y),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
        }
    }
    (t0 <= t1).then(|| (a + d * t0, a + d * t1))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tri(shape: u32, ids: [u32; 3], q: [DVec2; 3]) -> ScreenObstacle {
        ScreenObstacle {
            shape,
            ids,
            q,
            area2: (q[1] - q[0]).perp_dot(q[2] - q[0]),
            lo: q[0].min(q[1]).min(q[2]),
            hi: q[0].max(q[1]).max(q[2]),
        }
    }

    #[test]
    fn covers_interior_of_either_winding() {
        let q = [DVec2::ZERO, DVec2::new(2.0, 0.0), DVec2::new(0.0, 2.0)];
        for t in [tri(0, [0, 1, 2], q), tri(0, [0, 2, 1], [q[0], q[2], q[1]])] {
            assert!(t.covers(DVec2::new(0.5, 0.5)));
            assert!(t.covers(DVec2::new(1.0, 0.0)), "edge points count");
            assert!(!t.covers(DVec2::new(1.2, 1.2)));
            assert!(!t.covers(DVec2::new(-0.1, 0.5)));
        }
    }

    /// Two quads (4 triangles, shared diagonals) with a slit x ∈ [1, 2] between them, square
    /// far larger than the disc of radius 10.
    fn slit(gap: (f64, f64)) -> Vec<ScreenObstacle> {
        let h = 100.0;
        let quad = |shape: u32, x0: f64, x1: f64| {
            let c = [
                DVec2::new(x0, -h),
                DVec2::new(x1, -h),
                DVec2::new(x1, h),
                DVec2::new(x0, h),
            ];
            [
                tri(shape, [0, 1, 2], [c[0], c[1], c[2]]),
                tri(shape, [0, 2, 3], [c[0], c[2], c[3]]),
            ]
        };
        let mut v = quad(0, -h, gap.0).to_vec();
        v.extend(quad(1, gap.1, h));
        v
    }

    #[test]
    fn box_holds_the_slit_and_only_it() {
        let obstacle = slit((1.0, 2.0));
        let mut edges = Vec::new();
        let (lo, hi) = opening_box(&obstacle, 10.0, &mut edges).expect("a box");
        // The slit's sides (x = 1, 2) bound it across; along the slit, the square.
        assert!(
            (lo.x - 1.0).abs() < 1e-6 && (hi.x - 2.0).abs() < 1e-6,
            "{lo} {hi}"
        );
        assert!(lo.y <= -10.0 + 1e-6 && hi.y >= 10.0 - 1e-6, "{lo} {hi}");
        // Every uncovered point of the disc is inside (brute force over a grid).
        for i in 0..=200 {
            for j in 0..=200 {
                let q = DVec2::new(-10.0 + 0.1 * i as f64, -10.0 + 0.1 * j as f64);
                if q.length() <= 10.0 && covered(&obstacle, 0, q).is_none() {
                    assert!(
                        q.cmpge(lo).all() && q.cmple(hi).all(),
                        "{q} outside the box"
                    );
                }
            }
        }
    }

    #[test]
    fn box_is_refused_when_an_opening_lies_outside_it() {
        // The same screen with a second slit made by a missing triangle far from the first: the
        // missing triangle's edges are not interior, so they bound the box too — or, if they
        // did not, the part test would find the uncovered part. Here: a hole at x ∈ [6, 7].
        let mut obstacle = slit((1.0, 2.0));
        let h = 100.0;
        // Split the right quad's region [2, h] into [2, 6] ∪ [7, h] (new shapes, no shared ids).
        obstacle.truncate(2);
        for (shape, x0, x1) in [(1, 2.0, 6.0), (2, 7.0, h)] {
            let c = [
                DVec2::new(x0, -h),
                DVec2::new(x1, -h),
                DVec2::new(x1, h),
                DVec2::new(x0, h),
            ];
            obstacle.push(tri(shape, [0, 1, 2], [c[0], c[1], c[2]]));
            obstacle.push(tri(shape, [0, 2, 3], [c[0], c[2], c[3]]));
        }
        let mut edges = Vec::new();
        let (lo, hi) = opening_box(&obstacle, 10.0, &mut edges).expect("a box");
        assert!(lo.x <= 1.0 + 1e-6 && hi.x >= 7.0 - 1e-6, "{lo} {hi}");
        // A fully covered disc: an empty box.
        let full = slit((50.0, 50.0));
        let (lo, hi) = opening_box(&full, 10.0, &mut edges).expect("covered");
        assert!(lo.x > hi.x);
    }

    #[test]
    fn clipping_to_the_square() {
        let c = |a: (f64, f64), b: (f64, f64)| {
            clip_to_square(DVec2::new(a.0, a.1), DVec2::new(b.0, b.1), 1.0)
        };
        let (p, q) = c((-3.0, 0.5), (3.0, 0.5)).unwrap();
        assert!((p - DVec2::new(-1.0, 0.5)).length() < 1e-12);
        assert!((q - DVec2::new(1.0, 0.5)).length() < 1e-12);
        assert!(c((2.0, 2.0), (3.0, -3.0)).is_none());
        assert_eq!(
            c((0.1, 0.2), (0.3, 0.4)),
            Some((DVec2::new(0.1, 0.2), DVec2::new(0.3, 0.4)))
        );
    }
}
