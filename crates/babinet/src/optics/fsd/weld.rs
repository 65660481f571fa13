//! Welding of coincident vertices by position (within a tolerance), so that edges shared by
//! triangles of different meshes, or by duplicated vertices of one mesh, are recognised as
//! interior (FSD Alg. 1 line 10).
//!
//! Two passes over the ≲ 10³ vertices of one hit, with buffers kept in a [`WeldScratch`]:
//! bitwise duplicates (shared mesh vertices: most of them) are grouped by a small open-addressing
//! hash table, in input order; then only the groups are swept within the tolerance along a
//! fixed generic direction (a screen is often a plane of one x and a wall a grid of quads:
//! sweeping along an axis there compares whole rows). A hash grid with the std hasher cost 27
//! SipHash look-ups per vertex (~80 % of a construction); the previous lexicographic sort of
//! 32-byte keys ~15 %.

use glam::DVec3;

/// Reusable buffers of [`weld_into`] (capacity kept between calls).
#[derive(Debug, Default, Clone)]
pub struct WeldScratch {
    /// Open-addressing table of group ids (`u32::MAX`: empty), indexed by a position hash.
    table: Vec<u32>,
    /// Per group (in order of first appearance), its first point.
    lead: Vec<u32>,
    /// Per group, (sweep coordinate as a total-order key) << 32 | group, sorted.
    sorted: Vec<u128>,
    /// Per group, its sweep coordinate.
    proj: Vec<f64>,
    /// Per group, its position in `sorted`.
    pos: Vec<u32>,
    /// Per group, its representative group.
    rep: Vec<u32>,
}

/// The sweep direction (1, √2, √3)/√6 (unit length to rounding).
const SWEEP: DVec3 = DVec3::new(
    0.408_248_290_463_863_1,
    0.577_350_269_189_625_8,
    std::f64::consts::FRAC_1_SQRT_2,
);

/// f64 bits mapped to an unsigned key with the order of `f64::total_cmp`.
#[inline]
fn total_key(x: f64) -> u64 {
    let b = x.to_bits();
    if b >> 63 == 1 {
        !b
    } else {
        b | 1 << 63
    }
}

/// Hash of a position's bits (multiplicative, Knuth's 2⁶⁴/φ; the top bits are used).
#[inline]
fn position_hash(p: DVec3) -> u64 {
    let h = p.x.to_bits() ^ p.y.to_bits().rotate_left(21) ^ p.z.to_bits().rotate_left(42);
    let h = h.wrapping_mul(0x9E37_79B9_7F4A_7C15);
    (h ^ (h >> 32)).wrapping_mul(0x9E37_79B9_7F4A_7C15)
}

#[inline]
fn same_bits(a: DVec3, b: DVec3) -> bool {
    a.x.to_bits() == b.x.to_bits()
        && a.y.to_bits() == b.y.to_bits()
        && a.z.to_bits() == b.z.to_bits()
}

/// For every point, the index of its representative: the lowest-index earlier representative
/// within `tolerance` (Euclidean), or itself. Representatives are exactly the points that have
/// no earlier representative within the tolerance, so any two points closer than the tolerance
/// with a common representative chain weld as with the previous hash grid.
#[cfg(test)]
pub fn weld(points: &[DVec3], tolerance: f64) -> Vec<u32> {
    let mut out = Vec::new();
    weld_into(points, tolerance, &mut WeldScratch::default(), &mut out);
    out
}

/// [`weld`] into `out`, with reusable buffers: no heap allocation once `scratch` and `out`
/// have the capacity.
pub fn weld_into(points: &[DVec3], tolerance: f64, s: &mut WeldScratch, out: &mut Vec<u32>) {
    assert!(tolerance > 0.0 && tolerance.is_finite());
    assert!(points.len() < u32::MAX as usize);
    let n = points.len();
    out.clear();
    out.reserve(n); // exact: one allocation for a fresh buffer

    // Bitwise duplicates share a group, led by their lowest index (groups in input order, so
    // group order is lead-index order). Load factor ≤ 1/2.
    let bits = (2 * n).next_power_of_two().max(16).trailing_zeros();
    let mask = (1usize << bits) - 1;
    s.table.clear();
    s.table.resize(1 << bits, u32::MAX);
    s.lead.clear();
    s.lead.reserve(n); // at most one group per point
    for (i, &p) in points.iter().enumerate() {
        let mut h = (position_hash(p) >> (64 - bits)) as usize;
        let group = loop {
            let g = s.table[h];
            if g == u32::MAX {
                let g = s.lead.len() as u32;
                s.table[h] = g;
                s.lead.push(i as u32);
                break g;
            }
            if same_bits(points[s.lead[g as usize] as usize], p) {
                break g;
            }
            h = (h + 1) & mask;
        };
        out.push(group);
    }
    let g = s.lead.len();
    // Sweep coordinate: the projection on a fixed unit direction ∝ (1, √2, √3) (rationally
    // independent components, so no grid of vertices puts a whole row at one coordinate, as an
    // axis would for a screen in a plane x = const or a grid of quads). Its rounding, ≤ 3ε·|p|₁
    // per point, widens the window so that no pair within the tolerance is missed.
    s.proj.clear();
    s.proj.reserve(g);
    let mut l1 = 0.0f64;
    for &l in &s.lead {
        let p = points[l as usize];
        s.proj.push(p.dot(SWEEP));
        let n = p.abs().element_sum();
        if n.is_finite() {
            l1 = l1.max(n);
        }
    }
    let reach = tolerance * (1.0 + 4.0 * f64::EPSILON) + 8.0 * f64::EPSILON * l1;
    let coord = |k: u32| s.proj[k as usize];
    s.sorted.clear();
    s.sorted
        .extend((0..g as u32).map(|k| (total_key(coord(k)) as u128) << 32 | k as u128));
    s.sorted.sort_unstable();
    s.pos.clear();
    s.pos.resize(g, 0);
    for (k, &e) in s.sorted.iter().enumerate() {
        s.pos[e as u32 as usize] = k as u32;
    }
    // Greedy in input order: a group welds to the lowest-index earlier representative group
    // within the tolerance (looking only at neighbours within `reach` along the sweep).
    let t2 = tolerance * tolerance;
    s.rep.clear();
    s.rep.resize(g, u32::MAX);
    for k in 0..g {
        let p = points[s.lead[k] as usize];
        let c = s.proj[k];
        let at = s.pos[k] as usize;
        let mut best = k as u32;
        let mut consider = |h: u32| {
            if h < best
                && s.rep[h as usize] == h
                && points[s.lead[h as usize] as usize].distance_squared(p) <= t2
            {
                best = h;
            }
        };
        for &e in s.sorted[..at].iter().rev() {
            let h = e as u32;
            if c - coord(h) > reach {
                break;
            }
            consider(h);
        }
        for &e in &s.sorted[at + 1..] {
            let h = e as u32;
            if coord(h) - c > reach {
                break;
            }
            consider(h);
        }
        s.rep[k] = best;
    }
    for w in out.iter_mut() {
        *w = s.lead[s.rep[*w as usize] as usize];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn merges_within_tolerance_across_cell_borders() {
        let pts = [
            DVec3::new(0.9999e-3, 0.0, 0.0),
            DVec3::new(1.0001e-3, 0.0, 0.0), // 2e-7 away
            DVec3::new(5e-3, 0.0, 0.0),
            DVec3::new(5e-3, 0.0, 0.5e-3),
            DVec3::new(5e-3, 2e-3, 0.0),
            DVec3::new(0.9999e-3, 0.0, 0.0), // exact duplicate of 0
            DVec3::new(5e-3, 1.2e-3, 0.0),   // within tolerance of 4 only
        ];
        let w = weld(&pts, 1e-3);
        assert_eq!(w, vec![0, 0, 2, 2, 4, 0, 4]);
    }

    /// The definition, point by point: O(n²).
    fn reference(points: &[DVec3], tolerance: f64) -> Vec<u32> {
        let mut out: Vec<u32> = Vec::with_capacity(points.len());
        for (i, p) in points.iter().enumerate() {
            let r = (0..i)
                .find(|&j| {
                    out[j] == j as u32 && points[j].distance_squared(*p) <= tolerance * tolerance
                })
                .unwrap_or(i);
            out.push(r as u32);
        }
        out
    }

    /// Random clusters (bitwise duplicates, near misses inside and outside the tolerance, ±0,
    /// whole planes of one coordinate, far from the origin): equal to the definition, with one scratch reused.
    #[test]
    fn matches_definition_on_random_clusters() {
        let mut state = 0x1234_5678_9abc_def0u64;
        let mut uniform = || {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let tol = 1e-3;
        let mut scratch = WeldScratch::default();
        let mut out = Vec::new();
        for case in 0..200 {
            let n = 1 + (uniform() * 120.0) as usize;
            let mut pts: Vec<DVec3> = Vec::with_capacity(n);
            for _ in 0..n {
                let r = uniform();
                let p = if r < 0.4 && !pts.is_empty() {
                    pts[(uniform() * pts.len() as f64) as usize] // bitwise duplicate
                } else if r < 0.7 && !pts.is_empty() {
                    let q = pts[(uniform() * pts.len() as f64) as usize];
                    let j = DVec3::new(uniform(), uniform(), uniform()) - 0.5;
                    q + j * 2.4 * tol // within or beyond the tolerance
                } else {
                    let g = |x: f64| (x * 8.0).floor() * 0.01; // a coarse grid
                    DVec3::new(g(uniform()), g(uniform()), g(uniform()))
                };
                pts.push(p);
            }
            if case % 3 == 0 {
                for p in &mut pts {
                    p.x = if case % 2 == 0 { 0.0 } else { -0.0 }; // one plane, ±0
                }
            }
            if case % 5 == 1 {
                // Far from the origin: the sweep coordinate's rounding is ~10⁻¹² here.
                for p in &mut pts {
                    *p += DVec3::new(1e4, -3e4, 2e4);
                }
            }
            weld_into(&pts, tol, &mut scratch, &mut out);
            assert_eq!(out, reference(&pts, tol), "case {case}");
        }
    }
}
