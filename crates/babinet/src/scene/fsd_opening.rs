//! The opening of the last FSD region, as the exit-point sampler needs it (FSD §6 "Practical
//! considerations": the diffracted ray leaves from "a point inside the aperture 𝒜⊥", found by
//! rejection sampling).
//!
//! 𝒜⊥ is what the obstacle Ā — the region's front-facing triangles projected on the screen,
//! exactly as the aperture construction projected and welded them (taken from its scratch: no
//! second projection) — leaves uncovered. A proposal on it is then confirmed by a ray along ẑ
//! through the search radius's depth, so the diffracted ray cannot re-hit nearby geometry.
//! Most proposals land on the obstacle (a slit holds a few % of the beam): the 2-D test rejects
//! them without a ray.
//!
//! **The opening's box.** Even a cheap test would be paid ~50 times per exit point.
//! [`opening_box`] finds an axis-aligned box B that provably holds every uncovered point of the
//! disc |q| ≤ R: the coverage count changes only across edges whose net orientation count is
//! nonzero (the construction's own bookkeeping for P_Ā; across the others the triangles on both
//! sides cancel); B bounds those where they enter the square |qₓ|, |q_y| ≤ R, so each of the (at
//! most four, convex) parts of the disc outside B is crossed by none of them and is covered
//! throughout or not at all — one test each decides. Proposals then come from B alone. Only
//! transitions that enter the disc count (the square's corners beyond it are never sampled),
//! and where the longest of them is oblique to the screen's axes the box is also built in axes
//! along it ([`BoxAxes`]; the beam is isotropic) and kept where it is much smaller.

use super::fsd_region::FsdRegionScratch;
use glam::DVec2;

/// One obstacle triangle on the screen: corners and box (for a cheap miss).
#[derive(Debug, Clone, Copy)]
pub struct ScreenObstacle {
    q: [DVec2; 3],
    /// Twice the signed area (q₁ − q₀) × (q₂ − q₀), never 0.
    area2: f64,
    lo: DVec2,
    hi: DVec2,
}

impl ScreenObstacle {
    /// `None` for a triangle that covers nothing (zero or non-finite area).
    pub fn new(q: [DVec2; 3]) -> Option<Self> {
        let area2 = (q[1] - q[0]).perp_dot(q[2] - q[0]);
        (area2 != 0.0 && area2.is_finite()).then(|| ScreenObstacle {
            q,
            area2,
            lo: q[0].min(q[1]).min(q[2]),
            hi: q[0].max(q[1]).max(q[2]),
        })
    }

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

/// A rotation of the screen's axes about O: box coordinates (u, v) = (c·x + s·y, −s·x + c·y)
/// of screen point (x, y). The beam is isotropic, so the exit point's law has the same form in
/// any such frame; a box aligned with an oblique opening (a gap between a screen and a wall
/// seen at an angle) holds far less covered area than the screen-aligned one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoxAxes {
    pub cos: f64,
    pub sin: f64,
}

impl BoxAxes {
    /// The screen's own axes.
    pub const SCREEN: BoxAxes = BoxAxes { cos: 1.0, sin: 0.0 };

    /// Box coordinates of screen point `q`.
    #[inline]
    pub fn to_box(self, q: DVec2) -> DVec2 {
        DVec2::new(
            self.cos * q.x + self.sin * q.y,
            self.cos * q.y - self.sin * q.x,
        )
    }

    /// Screen point of box coordinates `p`.
    #[inline]
    pub fn to_screen(self, p: DVec2) -> DVec2 {
        DVec2::new(
            self.cos * p.x - self.sin * p.y,
            self.sin * p.x + self.cos * p.y,
        )
    }
}

/// Smallest |sin 2θ| of the longest transition's angle θ to the screen axes for which a box
/// along it is tried (≈ 3°: boxes of openings within a few degrees of an axis are nearly tight).
const OBLIQUE_SIN_2THETA: f64 = 0.1;
/// A box along the longest transition replaces the screen-aligned one where its area is at
/// most this fraction of that one's.
const ROTATED_AREA_GAIN: f64 = 0.5;

/// The obstacle of the construction the last [`super::Scene::fsd_lobe`] call with `scratch`
/// built (on that lobe's screen), and the box of its opening within `radius` ([`opening_box`]),
/// both in box coordinates (`BoxAxes`: the screen's axes, or axes along the opening's longest
/// side where that box is much smaller). With a box, the obstacle holds only the triangles that
/// meet it: a point outside the box is covered, one inside is covered exactly when one of those
/// covers it. Valid until the next `fsd_lobe` call with the same scratch.
#[allow(clippy::type_complexity)]
pub fn last_opening(
    scratch: &mut FsdRegionScratch,
    radius: f64,
) -> (&[ScreenObstacle], Option<(DVec2, DVec2)>, BoxAxes) {
    let (aperture, out, hints) = scratch.aperture_and_obstacle();
    out.clear();
    out.extend(
        aperture
            .obstacle_triangles()
            .filter_map(ScreenObstacle::new),
    );
    let disc = radius * (1.0 + BOX_SLACK);
    let mut axes = BoxAxes::SCREEN;
    // One pass over the transitions that enter the disc: the box's bound and the longest.
    let mut bound = ClipBound::EMPTY;
    let mut longest = DVec2::ZERO;
    for (a, b) in aperture.obstacle_transitions() {
        if !meets_disc(a, b, disc) {
            continue;
        }
        let d = b - a;
        if d.length_squared() > longest.length_squared() {
            longest = d;
        }
        bound.add(a, b, radius);
    }
    let mut boxed = bound.opening_box(out, radius, hints);
    let l2 = longest.length_squared();
    let area = |b: Option<(DVec2, DVec2)>| {
        b.map_or(4.0 * radius * radius, |(lo, hi)| {
            let d = (hi - lo).max(DVec2::ZERO);
            d.x * d.y
        })
    };
    let oblique = l2 > 0.0
        && (2.0 * longest.x * longest.y).abs() > OBLIQUE_SIN_2THETA * l2
        && boxed.is_none_or(|(lo, hi)| lo.x <= hi.x && lo.y <= hi.y);
    if oblique {
        let inv = 1.0 / l2.sqrt();
        let turned = BoxAxes {
            cos: longest.x * inv,
            sin: longest.y * inv,
        };
        let rotated: Vec<ScreenObstacle> = aperture
            .obstacle_triangles()
            .filter_map(|q| ScreenObstacle::new(q.map(|p| turned.to_box(p))))
            .collect();
        let turned_box = opening_box(
            &rotated,
            radius,
            aperture
                .obstacle_transitions()
                .map(|(a, b)| (turned.to_box(a), turned.to_box(b))),
        );
        if area(turned_box) <= ROTATED_AREA_GAIN * area(boxed) {
            *out = rotated;
            (axes, boxed) = (turned, turned_box);
        }
    }
    // A box no wider than its rounding slack (the opening's sides coincide on the screen: a
    // screen's rim seen exactly along a wall) holds no area to sample: covered.
    if let Some((lo, hi)) = boxed {
        if (hi - lo).min_element() <= NULL_WIDTH * radius {
            boxed = Some((DVec2::splat(radius), DVec2::splat(-radius)));
        }
    }
    // Every uncovered point of the disc is in the box, so only triangles meeting it can decide
    // a proposal there; callers reject proposals outside it (covered) without a test.
    if let Some((lo, hi)) = boxed {
        out.retain(|t| t.lo.x <= hi.x && t.hi.x >= lo.x && t.lo.y <= hi.y && t.hi.y >= lo.y);
    }
    (out, boxed, axes)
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

/// Is the box lo ≤ q ≤ hi (lo < hi) covered by the union of `obstacle`'s triangles, so that no
/// proposal there can land in the opening (up to slivers below 10⁻¹² of the box's area)? The box
/// less the largest triangles in turn, as convex pieces clipped by their edge lines; pieces
/// below that share count as covered (rounding along edges two triangles share). Only the 8
/// largest triangles are tried and at most 64 pieces kept: beyond, `false` (undecided), so the
/// test stays cheap where the box does hold an opening.
///
/// Coverage changes only across the obstacle's transitions, so a box around them can hold no
/// opening at all where every transition separates two covered sides (a region's rim over a
/// wall just behind it, e.g. an emitter disk in front of a wall, whose triangles the wall's
/// few large ones cover): there the exit point's proposals would all be rejected.
pub fn box_covered(obstacle: &[ScreenObstacle], lo: DVec2, hi: DVec2) -> bool {
    let box_area = (hi.x - lo.x) * (hi.y - lo.y);
    if !box_area.is_finite() || box_area <= 0.0 {
        return false;
    }
    let mut order: Vec<&ScreenObstacle> = obstacle.iter().collect();
    order.sort_by(|a, b| b.area2.abs().total_cmp(&a.area2.abs()));
    let mut pieces: Vec<Vec<DVec2>> =
        vec![vec![lo, DVec2::new(hi.x, lo.y), hi, DVec2::new(lo.x, hi.y)]];
    let mut next = Vec::new();
    for t in order.into_iter().take(COVER_TRIANGLES) {
        next.clear();
        for piece in pieces.drain(..) {
            let (plo, phi) = piece
                .iter()
                .fold((DVec2::INFINITY, DVec2::NEG_INFINITY), |(a, b), &p| {
                    (a.min(p), b.max(p))
                });
            if phi.x <= t.lo.x || plo.x >= t.hi.x || phi.y <= t.lo.y || plo.y >= t.hi.y {
                next.push(piece); // apart from the triangle
                continue;
            }
            // The piece outside each edge line in turn (inside: the side of the area's sign),
            // what is inside all three lines being covered.
            let mut inside = piece;
            for i in 0..3 {
                let (a, b) = (t.q[i], t.q[(i + 1) % 3]);
                let side = |p: DVec2| (b - a).perp_dot(p - a) * t.area2.signum();
                let outside = clip_half_plane(&inside, |p| -side(p));
                if polygon_area(&outside) > SLIVER_AREA * box_area {
                    next.push(outside);
                }
                inside = clip_half_plane(&inside, side);
                if polygon_area(&inside) <= SLIVER_AREA * box_area {
                    break;
                }
            }
        }
        std::mem::swap(&mut pieces, &mut next);
        if pieces.is_empty() {
            return true;
        }
        if pieces.len() > MAX_PIECES {
            return false;
        }
    }
    false
}

/// The part of convex polygon `poly` where `f ≥ 0` (f affine), by Sutherland–Hodgman.
fn clip_half_plane(poly: &[DVec2], f: impl Fn(DVec2) -> f64) -> Vec<DVec2> {
    let mut out = Vec::with_capacity(poly.len() + 1);
    for (i, &p) in poly.iter().enumerate() {
        let q = poly[(i + 1) % poly.len()];
        let (fp, fq) = (f(p), f(q));
        if fp >= 0.0 {
            out.push(p);
        }
        if (fp >= 0.0) != (fq >= 0.0) {
            out.push(p + (q - p) * (fp / (fp - fq)));
        }
    }
    out
}

/// Area of a convex polygon (shoelace about its first vertex, so that the rounding follows the
/// polygon's size, not its distance from O).
fn polygon_area(poly: &[DVec2]) -> f64 {
    if poly.len() < 3 {
        return 0.0;
    }
    let o = poly[0];
    let mut a = 0.0;
    for w in poly[1..].windows(2) {
        a += (w[0] - o).perp_dot(w[1] - o);
    }
    0.5 * a.abs()
}

/// Pieces of the box left uncovered below this share of its area are rounding (slivers along
/// edges two triangles share), not an opening a proposal could find.
const SLIVER_AREA: f64 = 1e-12;
/// Most pieces [`box_covered`] keeps, and how many of the largest triangles it tries, before it
/// gives up (an undecided `false`).
const MAX_PIECES: usize = 64;
const COVER_TRIANGLES: usize = 8;

/// Relative widening of the opening box (rounding of the clipped edge ends).
const BOX_SLACK: f64 = 1e-9;
/// Box width (relative to the radius) at or below which the opening is taken as empty: a few
/// times the two sides' slack, 10⁻⁸ of the radius (≈ 10⁻⁶ λ at the default 75λ radius).
const NULL_WIDTH: f64 = 10.0 * BOX_SLACK;

/// A box (lo, hi) on the screen, inside the square |qₓ|, |q_y| ≤ `radius`, that holds every
/// point of the disc |q| ≤ `radius` that no triangle of `obstacle` covers, given every segment
/// across which the coverage changes (`transitions`, module docs); `None` when no such box is
/// smaller than the square. `Some` with lo > hi: the whole disc is covered.
pub fn opening_box(
    obstacle: &[ScreenObstacle],
    radius: f64,
    transitions: impl Iterator<Item = (DVec2, DVec2)>,
) -> Option<(DVec2, DVec2)> {
    let disc = radius * (1.0 + BOX_SLACK);
    let mut bound = ClipBound::EMPTY;
    for (a, b) in transitions {
        // A transition that does not enter the disc partitions nothing of it (the square's
        // corners beyond the disc are not sampled): a region whose edges lie beyond the disc
        // but within the edges' reach (5.26σ) is covered or open throughout.
        if meets_disc(a, b, disc) {
            bound.add(a, b, radius);
        }
    }
    bound.opening_box(obstacle, radius, &mut [0; 4])
}

/// The bound of the transitions entering the disc, clipped to the square |qₓ|, |q_y| ≤ R
/// ([`opening_box`]'s first step).
#[derive(Debug, Clone, Copy)]
struct ClipBound {
    lo: DVec2,
    hi: DVec2,
}

impl ClipBound {
    const EMPTY: ClipBound = ClipBound {
        lo: DVec2::splat(f64::INFINITY),
        hi: DVec2::splat(f64::NEG_INFINITY),
    };

    /// Adds the part of transition [a, b] inside the square of half-side `radius`.
    #[inline]
    fn add(&mut self, a: DVec2, b: DVec2, radius: f64) {
        if let Some((p, q)) = clip_to_square(a, b, radius) {
            (self.lo, self.hi) = (self.lo.min(p).min(q), self.hi.max(p).max(q));
        }
    }

    /// [`opening_box`] from this bound: the parts of the disc beyond it are tested for
    /// coverage, each first by the triangle of `obstacle` in its slot of `hints` (updated to
    /// the one that covered it). The hints change which triangle is found, never whether one is.
    fn opening_box(
        self,
        obstacle: &[ScreenObstacle],
        radius: f64,
        hints: &mut [usize; 4],
    ) -> Option<(DVec2, DVec2)> {
        let slack = BOX_SLACK * radius;
        let (lo, hi) = (
            (self.lo - slack).max(DVec2::splat(-radius)),
            (self.hi + slack).min(DVec2::splat(radius)),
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
        for (p, hint) in parts.into_iter().zip(hints.iter_mut()) {
            if let Some(p) = p {
                *hint = covered(obstacle, *hint, p)?;
            }
        }
        Some((lo, hi))
    }
}

/// Does segment [a, b] come within `r` of the origin? Squared, without a division: an end
/// inside, or the foot of the origin on the segment and the line within r (|a × d|² ≤ r²|d|²,
/// 0 ≤ −a·d ≤ |d|²). Callers pass r with a relative margin over the rounding (≲ 10⁻¹⁵).
#[inline]
fn meets_disc(a: DVec2, b: DVec2, r: f64) -> bool {
    let r2 = r * r;
    if a.length_squared() <= r2 || b.length_squared() <= r2 {
        return true;
    }
    let d = b - a;
    let (c, t, l2) = (a.perp_dot(d), -a.dot(d), d.length_squared());
    t >= 0.0 && t <= l2 && c * c <= r2 * l2
}

/// The part of segment [a, b] inside the square |x|, |y| ≤ r (Liang–Barsky).
fn clip_to_square(a: DVec2, b: DVec2, r: f64) -> Option<(DVec2, DVec2)> {
    let d = b - a;
    // Without the four divisions where the answer is plain (most transitions of a region: the
    // aperture's own sides inside, the region's far rim beyond one side): what the clip
    // computes there, t₀ = 0 and t₁ = 1, or nothing.
    let (lo, hi) = (a.min(b), a.max(b));
    if lo.x >= -r && lo.y >= -r && hi.x <= r && hi.y <= r {
        return Some((a + d * 0.0, a + d * 1.0));
    }
    if hi.x < -r || hi.y < -r || lo.x > r || lo.y > r {
        return None;
    }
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

    /// A test triangle: its screen corners and (shape, vertex ids), the welded identity the
    /// aperture construction gives shared edges.
    #[derive(Clone, Copy)]
    struct Tri {
        shape: u32,
        ids: [u32; 3],
        q: [DVec2; 3],
    }

    fn tri(shape: u32, ids: [u32; 3], q: [DVec2; 3]) -> Tri {
        Tri { shape, ids, q }
    }

    /// The obstacle and the segments with a nonzero net orientation count, as the aperture
    /// construction's bookkeeping gives them (+1 where the triangle lies left of low → high id).
    fn obstacle_of(tris: &[Tri]) -> (Vec<ScreenObstacle>, Vec<(DVec2, DVec2)>) {
        let mut net = std::collections::BTreeMap::<(u32, u32, u32), (i32, DVec2, DVec2)>::new();
        for t in tris {
            let ccw = (t.q[1] - t.q[0]).perp_dot(t.q[2] - t.q[0]) > 0.0;
            for k in 0..3 {
                let (a, b) = (t.ids[k], t.ids[(k + 1) % 3]);
                let e = net.entry((t.shape, a.min(b), a.max(b))).or_insert((
                    0,
                    t.q[k],
                    t.q[(k + 1) % 3],
                ));
                e.0 += if ccw == (a < b) { 1 } else { -1 };
            }
        }
        let obstacle = tris
            .iter()
            .filter_map(|t| ScreenObstacle::new(t.q))
            .collect();
        let transitions = net
            .values()
            .filter(|e| e.0 != 0)
            .map(|e| (e.1, e.2))
            .collect();
        (obstacle, transitions)
    }

    fn boxed(tris: &[Tri], radius: f64) -> (Vec<ScreenObstacle>, Option<(DVec2, DVec2)>) {
        let (obstacle, transitions) = obstacle_of(tris);
        let b = opening_box(&obstacle, radius, transitions.into_iter());
        (obstacle, b)
    }

    #[test]
    fn covers_interior_of_either_winding() {
        let q = [DVec2::ZERO, DVec2::new(2.0, 0.0), DVec2::new(0.0, 2.0)];
        for t in [q, [q[0], q[2], q[1]]].map(|q| ScreenObstacle::new(q).unwrap()) {
            assert!(t.covers(DVec2::new(0.5, 0.5)));
            assert!(t.covers(DVec2::new(1.0, 0.0)), "edge points count");
            assert!(!t.covers(DVec2::new(1.2, 1.2)));
            assert!(!t.covers(DVec2::new(-0.1, 0.5)));
        }
    }

    /// Two quads (4 triangles, shared diagonals) with a slit x ∈ [1, 2] between them, square
    /// far larger than the disc of radius 10.
    fn slit(gap: (f64, f64)) -> Vec<Tri> {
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

    fn obstacle(tris: &[[DVec2; 3]]) -> Vec<ScreenObstacle> {
        tris.iter()
            .filter_map(|&q| ScreenObstacle::new(q))
            .collect()
    }

    /// Whether a 200 × 200 grid over the box finds a point no triangle covers (offset from the
    /// cells' centres, so that no grid point lies on a shared edge through a symmetric centre,
    /// where `covers`' rounding can leave a crack).
    fn grid_finds_opening(obstacle: &[ScreenObstacle], lo: DVec2, hi: DVec2) -> bool {
        (0..200).any(|i| {
            (0..200).any(|j| {
                let t = DVec2::new((i as f64 + 0.3141) / 200.0, (j as f64 + 0.7183) / 200.0);
                covered(obstacle, 0, lo + (hi - lo) * t).is_none()
            })
        })
    }

    /// Covered by one triangle, by two sharing a diagonal (either winding), by a fan in front of
    /// a wall (the wall's two triangles, the largest, are tried first); not where a slit
    /// crosses the box or a corner is left out, and undecided (`false`) for a box only the fan's
    /// 64 thin triangles cover (beyond the 8 tried).
    #[test]
    fn box_covered_by_the_union_of_triangles() {
        let v = |x: f64, y: f64| DVec2::new(x, y);
        let (lo, hi) = (v(-1.0, -1.0), v(1.0, 1.0));
        assert!(box_covered(
            &obstacle(&[[v(-5.0, -5.0), v(5.0, -5.0), v(0.0, 8.0)]]),
            lo,
            hi
        ));
        let wall = [
            [v(-3.0, -3.0), v(3.0, -3.0), v(3.0, 3.0)],
            [v(-3.0, -3.0), v(-3.0, 3.0), v(3.0, 3.0)],
        ];
        assert!(box_covered(&obstacle(&wall), lo, hi));
        // A fan of 64 thin triangles (a disk) in front of the wall: still covered.
        let mut disk: Vec<[DVec2; 3]> = (0..64)
            .map(|k| {
                let a = |k: usize| std::f64::consts::TAU * k as f64 / 64.0;
                [
                    v(0.3, 0.2),
                    v(0.3, 0.2) + 0.9 * DVec2::from_angle(a(k)),
                    v(0.3, 0.2) + 0.9 * DVec2::from_angle(a(k + 1)),
                ]
            })
            .collect();
        let inner = (v(0.0, -0.1), v(0.6, 0.5));
        assert!(!grid_finds_opening(&obstacle(&disk), inner.0, inner.1));
        assert!(
            !box_covered(&obstacle(&disk), inner.0, inner.1),
            "undecided"
        );
        disk.extend(wall);
        assert!(box_covered(&obstacle(&disk), lo, hi));
        // A slit x ∈ [0.1, 0.2] through the box, and a quad whose second triangle leaves the
        // corner near (1, 1) uncovered (≈ 10 % of the box).
        let slit = [
            [v(-3.0, -3.0), v(0.1, -3.0), v(0.1, 3.0)],
            [v(-3.0, -3.0), v(0.1, 3.0), v(-3.0, 3.0)],
            [v(0.2, -3.0), v(3.0, -3.0), v(3.0, 3.0)],
            [v(0.2, -3.0), v(3.0, 3.0), v(0.2, 3.0)],
        ];
        assert!(!box_covered(&obstacle(&slit), lo, hi));
        let corner = [
            [v(-3.0, -3.0), v(3.0, -3.0), v(-3.0, 3.0)],
            [v(3.0, -3.0), v(-1.1, 3.0), v(-3.0, 3.0)],
        ];
        assert!(grid_finds_opening(&obstacle(&corner), lo, hi));
        assert!(!box_covered(&obstacle(&corner), lo, hi));
    }

    /// A jittered quad mesh (4 × 4 cells, 32 triangles, shared edges), turned and scaled, over a
    /// box inside it: covered by its 8 largest triangles where the box meets no more of them,
    /// and never covered once a triangle over the box is removed.
    #[test]
    fn box_covered_by_a_turned_mesh_and_not_with_a_hole() {
        for (scale, turn) in [(1.0, 0.0), (75.0, 0.4), (1e-3, 2.1)] {
            let rot = DVec2::from_angle(turn);
            let jitter = |i: usize, j: usize| 0.05 * (((i * 7 + j * 13) % 11) as f64 / 11.0 - 0.5);
            let node = |i: usize, j: usize| {
                let p = DVec2::new(i as f64 + jitter(i, j), j as f64 + jitter(j, i))
                    - DVec2::splat(2.0);
                rot.rotate(p) * scale
            };
            let mut tris = Vec::new();
            for i in 0..4 {
                for j in 0..4 {
                    let (a, b, c, d) = (
                        node(i, j),
                        node(i + 1, j),
                        node(i + 1, j + 1),
                        node(i, j + 1),
                    );
                    tris.push([a, b, c]);
                    tris.push([a, d, c]); // the other winding
                }
            }
            // The box around the mesh's centre node (within the 4 cells that share it).
            let c = node(2, 2);
            let (lo, hi) = (c - DVec2::splat(0.3 * scale), c + DVec2::splat(0.3 * scale));
            let obs = obstacle(&tris);
            let near: Vec<ScreenObstacle> = obs
                .iter()
                .filter(|t| t.lo.x <= hi.x && t.hi.x >= lo.x && t.lo.y <= hi.y && t.hi.y >= lo.y)
                .copied()
                .collect();
            assert!(near.len() <= COVER_TRIANGLES, "{}", near.len());
            assert!(box_covered(&near, lo, hi), "scale {scale}, turn {turn}");
            for k in 0..near.len() {
                let mut holed = near.clone();
                let gone = holed.remove(k);
                let (glo, ghi) = (gone.lo.max(lo), gone.hi.min(hi));
                if glo.x < ghi.x && glo.y < ghi.y && grid_finds_opening(&holed, lo, hi) {
                    assert!(
                        !box_covered(&holed, lo, hi),
                        "scale {scale}, turn {turn}, hole {k}"
                    );
                }
            }
        }
    }

    /// Random triangle soups against a grid: `true` only where the grid finds no opening, and
    /// every opening the grid finds gives `false`.
    #[test]
    fn box_covered_agrees_with_a_grid() {
        // Counter-based uniforms (the renderer's own hash): deterministic soups.
        let mut counter = 0u64;
        let mut u = || {
            counter += 1;
            crate::rng::to_unit_f64(crate::rng::hash3(0xB0C5, counter, 0))
        };
        let (lo, hi) = (DVec2::new(-1.0, -0.5), DVec2::new(1.0, 0.5));
        let (mut yes, mut no) = (0, 0);
        for _ in 0..400 {
            let n = 2 + (u() * 10.0) as usize;
            let mut p = || DVec2::new(6.0 * u() - 3.0, 4.0 * u() - 2.0);
            let tris: Vec<[DVec2; 3]> = (0..n).map(|_| [p(), p(), p()]).collect();
            let obs = obstacle(&tris);
            let open = grid_finds_opening(&obs, lo, hi);
            let full = box_covered(&obs, lo, hi);
            assert!(!(open && full), "{tris:?}");
            if full {
                yes += 1;
            } else {
                no += 1;
            }
        }
        assert!(
            yes >= 20 && no >= 20,
            "both answers exercised: {yes} covered, {no} not"
        );
    }

    #[test]
    fn box_holds_the_slit_and_only_it() {
        let (obstacle, b) = boxed(&slit((1.0, 2.0)), 10.0);
        let (lo, hi) = b.expect("a box");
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
        let (lo, hi) = boxed(&obstacle, 10.0).1.expect("a box");
        assert!(lo.x <= 1.0 + 1e-6 && hi.x >= 7.0 - 1e-6, "{lo} {hi}");
        // A fully covered disc: an empty box.
        let (lo, hi) = boxed(&slit((50.0, 50.0)), 10.0).1.expect("covered");
        assert!(lo.x > hi.x);
    }

    /// The construction's own bookkeeping gives the transitions: for a slit between two quads
    /// (two triangles each, shared diagonals), the eight quad sides and not the diagonals, and
    /// the box they bound holds the slit.
    #[test]
    fn a_real_construction_gives_the_quads_sides_as_transitions() {
        use crate::optics::fsd::aperture::{Aperture, ApertureParams, ApertureScratch};
        use crate::optics::fsd::{CandidateTriangle, ScreenFrame};
        use glam::DVec3;
        let quad = |x0: f64, x1: f64| {
            let c = [(x0, -100.0), (x1, -100.0), (x1, 100.0), (x0, 100.0)]
                .map(|(x, y)| DVec3::new(x, y, 0.0));
            [[c[0], c[1], c[2]], [c[0], c[2], c[3]]].map(|v| CandidateTriangle::new(v, true))
        };
        let mut tris = quad(-100.0, 1.0).to_vec();
        tris.extend(quad(2.0, 100.0));
        let frame = ScreenFrame::new(DVec3::ZERO, DVec3::NEG_Z, DVec3::Y);
        let mut scratch = ApertureScratch::default();
        Aperture::build_with(frame, ApertureParams::new(1.0), &tris, &mut scratch)
            .expect("the slit diffracts");
        let transitions: Vec<_> = scratch.obstacle_transitions().collect();
        assert_eq!(transitions.len(), 8);
        for (a, b) in &transitions {
            assert!(a.x == b.x || a.y == b.y, "a diagonal: {a} {b}");
        }
        let obstacle: Vec<_> = scratch
            .obstacle_triangles()
            .filter_map(ScreenObstacle::new)
            .collect();
        assert_eq!(obstacle.len(), 4);
        let (lo, hi) = opening_box(&obstacle, 10.0, transitions.into_iter()).expect("a box");
        // Screen x̂ = ŷ × ẑ = −world x: the slit x ∈ [1, 2] is screen x ∈ [−2, −1].
        assert!(
            (lo.x + 2.0).abs() < 1e-6 && (hi.x + 1.0).abs() < 1e-6,
            "{lo} {hi}"
        );
        assert!(
            covered(&obstacle, 0, (lo + hi) * 0.5).is_none(),
            "the box's centre is in the slit"
        );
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
