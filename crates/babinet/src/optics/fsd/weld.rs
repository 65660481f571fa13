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
    let mut order: Vec<u32> = (0..n as u32).collect();
    order.sort_unstable_by(|&a, &b| {
        points[a as usize]
            .x
            .total_cmp(&points[b as usize].x)
            .then(a.cmp(&b))
    });
    let mut pos = vec![0u32; n];
    for (k, &i) in order.iter().enumerate() {
        pos[i as usize] = k as u32;
    }
    let t2 = tolerance * tolerance;
    let mut rep = vec![u32::MAX; n];
    for i in 0..n {
        let p = points[i];
        let mut best = i as u32;
        let mut consider = |j: u32| {
            let j_ = j as usize;
            if j_ < i && rep[j_] == j && j < best && points[j_].distance_squared(p) <= t2 {
                best = j;
            }
        };
        let k = pos[i] as usize;
        for &j in order[..k].iter().rev() {
            if p.x - points[j as usize].x > tolerance {
                break;
            }
            consider(j);
        }
        for &j in &order[k + 1..] {
            if points[j as usize].x - p.x > tolerance {
                break;
            }
            consider(j);
        }
        rep[i] = best;
    }
    rep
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
        ];
        let w = weld(&pts, 1e-3);
        assert_eq!(w, vec![0, 0, 2, 2, 4]);
    }
}
