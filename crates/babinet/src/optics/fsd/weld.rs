//! Welding of coincident vertices by position (within a tolerance), so that edges shared by
//! triangles of different meshes, or by duplicated vertices of one mesh, are recognised as
//! interior (FSD Alg. 1 line 10).
//!
//! One pass over the ≲ 10³ vertices of one hit, with buffers kept in a [`WeldScratch`]: each
//! point's projection on a fixed generic direction (a screen is often a plane of one x and a
//! wall a grid of quads: an axis would put whole rows at one coordinate) falls in a bucket of
//! twice the tolerance's reach; representatives are linked per bucket in a small
//! open-addressing table, and a point looks only at the representatives of its own bucket and
//! its two neighbours. A bitwise copy of an earlier point (shared mesh vertices: two thirds of
//! the points) is found first, in one probe of a table over exact positions, and welds as that
//! point did (−17 % of the weld's instructions in a 64-triangle build). History: a hash grid with the std hasher cost 27 SipHash
//! look-ups per vertex (~80 % of a construction); a lexicographic sort of 32-byte keys ~15 %;
//! bitwise groups then a sorted sweep of 128-bit keys 13 % of a 64-triangle build (the sort
//! alone a third of it).

use glam::DVec3;

/// Reusable buffers of [`weld_into`] (capacity kept between calls).
#[derive(Debug, Default, Clone)]
pub struct WeldScratch {
    /// Open-addressing table indexed by a bucket hash: the first representative of the bucket
    /// (`u32::MAX`: empty slot).
    head: Vec<u32>,
    /// Per slot, its bucket (valid where `head` is not `u32::MAX`).
    bucket: Vec<i64>,
    /// Per point, the next representative of its bucket (`u32::MAX`: none; only
    /// representatives are linked).
    next: Vec<u32>,
    /// Open-addressing table over exact positions (hash of the bits): the first point at each
    /// distinct position (`u32::MAX`: empty slot).
    exact: Vec<u32>,
}

/// The sweep direction (1, √2, √3)/√6 (unit length to rounding).
const SWEEP: DVec3 = DVec3::new(
    0.408_248_290_463_863_1,
    0.577_350_269_189_625_8,
    std::f64::consts::FRAC_1_SQRT_2,
);

/// Hash of a bucket index (multiplicative, Knuth's 2⁶⁴/φ; the top bits are used).
#[inline]
fn bucket_hash(b: i64) -> u64 {
    let h = (b as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15);
    (h ^ (h >> 29)).wrapping_mul(0x9E37_79B9_7F4A_7C15)
}

/// Hash of a position's bits (multiplicative; the top bits are used).
#[inline]
fn bits_hash(p: DVec3) -> u64 {
    let h = p.x.to_bits() ^ p.y.to_bits().rotate_left(21) ^ p.z.to_bits().rotate_left(42);
    (h ^ (h >> 31)).wrapping_mul(0x9E37_79B9_7F4A_7C15)
}

#[inline]
fn same_bits(a: DVec3, b: DVec3) -> bool {
    a.x.to_bits() == b.x.to_bits()
        && a.y.to_bits() == b.y.to_bits()
        && a.z.to_bits() == b.z.to_bits()
}

/// max |p|₁ over the points with finite |p|₁ (0 if none), in four independent chains.
#[inline(always)]
fn max_finite_l1(points: &[DVec3]) -> f64 {
    let mut m = [0.0f64; 4];
    let mut chunks = points.chunks_exact(4);
    for c in &mut chunks {
        for k in 0..4 {
            let n = c[k].abs().element_sum();
            // Comparisons are false for NaN; ∞ fails the second.
            if n > m[k] && n < f64::INFINITY {
                m[k] = n;
            }
        }
    }
    for p in chunks.remainder() {
        let n = p.abs().element_sum();
        if n > m[0] && n < f64::INFINITY {
            m[0] = n;
        }
    }
    m[0].max(m[1]).max(m[2].max(m[3]))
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
#[inline(always)]
pub fn weld_into(points: &[DVec3], tolerance: f64, s: &mut WeldScratch, out: &mut Vec<u32>) {
    assert!(tolerance > 0.0 && tolerance.is_finite());
    assert!(points.len() < u32::MAX as usize);
    let n = points.len();
    out.clear();
    out.reserve(n); // exact: one allocation for a fresh buffer
    const NONE: u32 = u32::MAX;

    // Sweep coordinate c = p·SWEEP. Its rounding, ≤ 3ε·|p|₁ per point, widens the reach so
    // that no pair within the tolerance is missed; the term 8ε·max|p|₁ also keeps
    // |c|/(2·reach) ≤ 2⁴⁸, so the bucket index c/(2·reach) rounds by < 2⁻⁴ and two points
    // within `reach` of each other fall in the same or adjacent buckets.
    let l1 = max_finite_l1(points);
    let reach = tolerance * (1.0 + 4.0 * f64::EPSILON) + 8.0 * f64::EPSILON * l1;
    let inv_width = 0.5 / reach;
    // Truncation, not floor (a libm call without SSE4.1): any monotone rounding whose buckets
    // are at least one unit wide keeps neighbours within one bucket (the bucket of 0 is two
    // wide). Non-finite coordinates saturate (NaN: bucket 0); they match only bitwise copies.
    let bucket_of = |p: DVec3| (p.dot(SWEEP) * inv_width) as i64;

    // Load factor ≤ 1/2: at most one bucket per point.
    let bits = (2 * n).next_power_of_two().max(16).trailing_zeros();
    let mask = (1usize << bits) - 1;
    s.head.clear();
    s.head.resize(1 << bits, NONE);
    if s.bucket.len() < 1 << bits {
        s.bucket.resize(1 << bits, 0); // read only where `head` is set: never cleared
    }
    s.next.clear();
    s.next.resize(n, NONE);
    // The slot of bucket `b`: its own, or the empty one where it would go.
    let slot = |head: &[u32], bucket: &[i64], b: i64| {
        let mut h = (bucket_hash(b) >> (64 - bits)) as usize;
        while head[h] != NONE && bucket[h] != b {
            h = (h + 1) & mask;
        }
        h
    };
    s.exact.clear();
    s.exact.resize(1 << bits, NONE);
    let t2 = tolerance * tolerance;
    'points: for (i, &p) in points.iter().enumerate() {
        // A bitwise copy of an earlier point welds as that point did (shared mesh vertices:
        // most points), found in one probe of the exact table: the representatives added since
        // are all later than its representative, so the lowest within the tolerance is the same.
        let mut e = (bits_hash(p) >> (64 - bits)) as usize;
        loop {
            let k = s.exact[e];
            if k == NONE {
                break;
            }
            if same_bits(points[k as usize], p) {
                let r = out[k as usize];
                out.push(r);
                continue 'points;
            }
            e = (e + 1) & mask;
        }
        s.exact[e] = i as u32;
        // A new position: the lowest earlier representative within the tolerance, from this
        // bucket and its two neighbours (no bitwise copy among them: it would have been found).
        let b = bucket_of(p);
        let own = slot(&s.head, &s.bucket, b);
        let mut best = NONE;
        for (k, nb) in [b, b.wrapping_sub(1), b.wrapping_add(1)]
            .into_iter()
            .enumerate()
        {
            let mut r = s.head[if k == 0 {
                own
            } else {
                slot(&s.head, &s.bucket, nb)
            }];
            while r != NONE {
                if r < best && points[r as usize].distance_squared(p) <= t2 {
                    best = r;
                }
                r = s.next[r as usize];
            }
        }
        if best == NONE {
            // A new representative: first in its bucket's list.
            s.next[i] = s.head[own];
            s.head[own] = i as u32;
            s.bucket[own] = b;
            best = i as u32;
        }
        out.push(best);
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
