//! Welding of coincident vertices by position (within a tolerance), so that edges shared by
//! triangles of different meshes, or by duplicated vertices of one mesh, are recognised as
//! interior (FSD Alg. 1 line 10).
//!
//! Sort-and-sweep along x instead of a hash grid: the ≲ 10³ vertices of one hit are sorted once
//! and each looks only at its neighbours within the tolerance in x (a hash grid with the std
//! hasher cost 27 SipHash look-ups per vertex, ~80 % of a construction).

use glam::DVec3;

/// For every point, the index of its representative: the lowest-index earlier representative
/// within `tolerance` (Euclidean), or itself. Representatives are exactly the points that have
/// no earlier representative within the tolerance, so any two points closer than the tolerance
/// with a common representative chain weld as with the previous hash grid.
pub fn weld(points: &[DVec3], tolerance: f64) -> Vec<u32> {
    assert!(tolerance > 0.0 && tolerance.is_finite());
    let n = points.len();
    // Sort on integer keys (f64 bits mapped to their total order, as f64::total_cmp), no
    // indirection in the comparisons.
    let total = |x: f64| {
        let b = x.to_bits() as i64;
        b ^ ((((b >> 63) as u64) >> 1) as i64)
    };
    let mut order: Vec<([i64; 3], u32)> = points
        .iter()
        .enumerate()
        .map(|(i, p)| ([total(p.x), total(p.y), total(p.z)], i as u32))
        .collect();
    order.sort_unstable();
    // Bitwise duplicates (shared mesh vertices: most of them) are adjacent; each group is led by
    // its lowest index. Only the groups take part in the tolerance sweep, so a column of
    // vertices with one x costs O(unique²), not O(copies²).
    let mut lead: Vec<u32> = Vec::with_capacity(n); // per group, in x order
    let mut group_of = vec![0u32; n];
    for (k, &(key, i)) in order.iter().enumerate() {
        if k == 0 || key != order[k - 1].0 {
            lead.push(i);
        }
        group_of[i as usize] = (lead.len() - 1) as u32;
    }
    let g = lead.len();
    // Greedy in input order: a group welds to the lowest-index earlier representative group
    // within the tolerance.
    let mut by_index: Vec<u32> = (0..g as u32).collect();
    by_index.sort_unstable_by_key(|&k| lead[k as usize]);
    let t2 = tolerance * tolerance;
    let mut rep = vec![u32::MAX; g];
    for &k in &by_index {
        let k = k as usize;
        let (li, p) = (lead[k], points[lead[k] as usize]);
        let mut best = k;
        let mut consider = |h: usize| {
            let lh = lead[h];
            if lh < li
                && rep[h] == h as u32
                && lh < lead[best]
                && points[lh as usize].distance_squared(p) <= t2
            {
                best = h;
            }
        };
        for h in (0..k).rev() {
            if p.x - points[lead[h] as usize].x > tolerance {
                break;
            }
            consider(h);
        }
        for h in k + 1..g {
            if points[lead[h] as usize].x - p.x > tolerance {
                break;
            }
            consider(h);
        }
        rep[k] = best as u32;
    }
    (0..n)
        .map(|i| lead[rep[group_of[i] as usize] as usize])
        .collect()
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
}
