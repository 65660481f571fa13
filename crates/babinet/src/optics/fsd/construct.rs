//! Scene-facing FSD construction at a hit (issue 3 §1, §4): ball query around O, early exit
//! when no diffracting edge is near, then Alg. 1 and the BSDF.
//!
//! The triangle source and the ball query are closures, so any acceleration structure (e.g.
//! `accel::Bvh::ball_query`) and any mesh storage plug in without this module knowing them.
//! [`FsdScratch`] holds reusable buffers: once warm, a hit without diffracting edges costs one
//! ball query and an in-place sort, with no heap allocation.

use super::aperture::{
    project_front_facing, segment_distance_to_origin, Aperture, ApertureParams, CandidateTriangle,
    EDGE_REACH_SIGMAS,
};
use super::lobe::FsdLobe;
use super::screen::ScreenFrame;
use glam::DVec3;

/// Reusable buffers of [`construct_at_hit`] (one per thread).
#[derive(Debug, Default)]
pub struct FsdScratch {
    ids: Vec<u32>,
    candidates: Vec<CandidateTriangle>,
    edge_keys: Vec<[[i64; 3]; 2]>,
}

impl FsdScratch {
    pub fn new() -> Self {
        Self::default()
    }
}

/// Snap cell of the early exit: tolerance/√3, so vertices in one cell are within the weld
/// tolerance of each other. Vertices within tolerance but in different cells make the early
/// exit report a (false) edge; [`Aperture::build`] then welds them properly. So the early exit
/// never says "no FSD" where Alg. 1 would find an edge.
fn snap(p: DVec3, cell: f64) -> [i64; 3] {
    let c = (p / cell).floor();
    [c.x as i64, c.y as i64, c.z as i64]
}

/// Lexicographic ≤ of positions (IEEE comparison, so welded ±0 coordinates order alike).
fn position_le(a: DVec3, b: DVec3) -> bool {
    (a.x, a.y, a.z) <= (b.x, b.y, b.z)
}

/// Does any front-facing candidate have an edge used by no other front-facing candidate?
/// In-place sort of snapped edge keys: O(n log n), no allocation once `keys` has capacity.
pub fn has_boundary_edge(
    frame: &ScreenFrame,
    params: &ApertureParams,
    triangles: &[CandidateTriangle],
    keys: &mut Vec<[[i64; 3]; 2]>,
) -> bool {
    let cell = params.weld_tolerance / 3f64.sqrt();
    let reach = EDGE_REACH_SIGMAS * params.beam_sigma;
    keys.clear();
    for t in triangles {
        let Some(st) = project_front_facing(frame, t) else {
            continue;
        };
        let v = t.vertices.map(|p| snap(p, cell));
        for i in 0..3 {
            // An edge out of the beam's reach diffracts nothing, whatever its neighbours; every
            // use of an edge has the same geometry, so dropping it keeps the use counts honest.
            // The distance is computed with the endpoints in one canonical (position) order:
            // `segment_distance_to_origin` is not bitwise symmetric, and both uses of a shared
            // edge must be kept or dropped together (the edge index relies on it).
            let j = (i + 1) % 3;
            let (qa, qb) = if position_le(t.vertices[i], t.vertices[j]) {
                (st.q[i], st.q[j])
            } else {
                (st.q[j], st.q[i])
            };
            if t.rim[i] || segment_distance_to_origin(qa, qb) > reach {
                continue;
            }
            let (a, b) = (v[i], v[(i + 1) % 3]);
            keys.push(if a <= b { [a, b] } else { [b, a] });
        }
    }
    keys.sort_unstable();
    let mut i = 0;
    while i < keys.len() {
        let mut j = i + 1;
        while j < keys.len() && keys[j] == keys[i] {
            j += 1;
        }
        if j - i == 1 {
            return true;
        }
        i = j;
    }
    false
}

/// Builds the FSD BSDF at hit point `frame.origin` for propagation direction `frame.z`:
/// `ball_query(center, radius, out)` appends candidate triangle ids, `triangle(id)` returns one.
/// `None`: no diffracting edge within the search radius (the surface material takes all).
pub fn construct_at_hit(
    frame: ScreenFrame,
    params: ApertureParams,
    search_radius: f64,
    ball_query: impl FnOnce(DVec3, f64, &mut Vec<u32>),
    triangle: impl Fn(u32) -> CandidateTriangle,
    scratch: &mut FsdScratch,
) -> Option<FsdLobe> {
    scratch.ids.clear();
    ball_query(frame.origin, search_radius, &mut scratch.ids);
    scratch.candidates.clear();
    scratch
        .candidates
        .extend(scratch.ids.iter().map(|&i| triangle(i)));
    if !has_boundary_edge(&frame, &params, &scratch.candidates, &mut scratch.edge_keys) {
        return None;
    }
    Aperture::build(frame, params, &scratch.candidates).map(FsdLobe::new)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::optics::fsd::has_diffracting_edge;

    /// A 40×40λ two-sided sheet of 2×2λ quads, hit at its centre looking along −normal.
    fn grid_sheet(n: usize, h: f64) -> Vec<CandidateTriangle> {
        let mut out = Vec::new();
        let p = |i: usize, j: usize| {
            DVec3::new(
                -h + 2.0 * h * i as f64 / n as f64,
                -h + 2.0 * h * j as f64 / n as f64,
                0.0,
            )
        };
        for i in 0..n {
            for j in 0..n {
                let (a, b, c, d) = (p(i, j), p(i + 1, j), p(i + 1, j + 1), p(i, j + 1));
                out.push(CandidateTriangle {
                    vertices: [a, b, c],
                    two_sided: true,
                    rim: [false; 3],
                });
                out.push(CandidateTriangle {
                    vertices: [a, c, d],
                    two_sided: true,
                    rim: [false; 3],
                });
            }
        }
        out
    }

    fn ball(tris: &[CandidateTriangle]) -> impl Fn(DVec3, f64, &mut Vec<u32>) + '_ {
        move |c, r, out| {
            for (i, t) in tris.iter().enumerate() {
                // Conservative: any vertex or the centroid inside the ball.
                let cen = (t.vertices[0] + t.vertices[1] + t.vertices[2]) / 3.0;
                if t.vertices
                    .iter()
                    .chain(std::iter::once(&cen))
                    .any(|v| v.distance(c) <= r)
                {
                    out.push(i as u32);
                }
            }
        }
    }

    #[test]
    fn interior_hit_exits_early_edge_hit_builds() {
        let params = ApertureParams::new(1.0);
        let tris = grid_sheet(100, 200.0); // 4λ quads, sheet of ±200λ = ±8σ
        let mut scratch = FsdScratch::new();
        let frame = |o: DVec3| ScreenFrame::new(o, DVec3::Z, DVec3::Y);
        // Inside a large sheet the only boundary is the rim of the candidate set (fake edges at
        // ≥ 3σ with amplitude ≤ e^{−4.5}, as in the paper's Alg. 1): it still builds.
        let at_centre = construct_at_hit(
            frame(DVec3::ZERO),
            params,
            75.0,
            ball(&tris),
            |i| tris[i as usize],
            &mut scratch,
        );
        assert!(
            at_centre.is_some(),
            "the search region's own rim is a boundary (paper's Alg. 1)"
        );
        // A sheet wholly inside the region has its real boundary; a hit far outside finds nothing.
        let small = grid_sheet(10, 20.0);
        let far = construct_at_hit(
            frame(DVec3::new(500.0, 0.0, 0.0)),
            params,
            75.0,
            ball(&small),
            |i| small[i as usize],
            &mut scratch,
        );
        assert!(far.is_none());
        let near = construct_at_hit(
            frame(DVec3::new(10.0, 0.0, 0.0)),
            params,
            75.0,
            ball(&small),
            |i| small[i as usize],
            &mut scratch,
        )
        .unwrap();
        let perimeter: f64 = near.aperture().edges.iter().map(|e| e.length()).sum();
        assert!((perimeter - 160.0).abs() < 1e-9, "{perimeter}");
    }

    #[test]
    fn sort_based_and_quadratic_early_exits_agree() {
        let params = ApertureParams::new(1.0);
        let frame = ScreenFrame::new(DVec3::ZERO, DVec3::Z, DVec3::Y);
        let mut keys = Vec::new();
        let closed_ring: Vec<CandidateTriangle> = {
            // A closed surface (octahedron) seen from outside: front faces share all edges with
            // back faces only, so they form a boundary (its silhouette).
            let v = [
                DVec3::X,
                -DVec3::X,
                DVec3::Y,
                -DVec3::Y,
                DVec3::Z,
                -DVec3::Z,
            ]
            .map(|p| p * 10.0);
            let f = [
                [0, 2, 4],
                [2, 1, 4],
                [1, 3, 4],
                [3, 0, 4],
                [2, 0, 5],
                [1, 2, 5],
                [3, 1, 5],
                [0, 3, 5],
            ];
            f.iter()
                .map(|t| CandidateTriangle {
                    vertices: t.map(|i| v[i]),
                    two_sided: false,
                    rim: [false; 3],
                })
                .collect()
        };
        for tris in [closed_ring, grid_sheet(4, 10.0)] {
            assert_eq!(
                has_boundary_edge(&frame, &params, &tris, &mut keys),
                has_diffracting_edge(&frame, &params, &tris)
            );
            assert!(has_boundary_edge(&frame, &params, &tris, &mut keys));
        }
        // A triangle seen edge-on is not front-facing: no edge.
        let edge_on = [CandidateTriangle {
            vertices: [DVec3::ZERO, DVec3::X, DVec3::X + DVec3::Z],
            two_sided: true,
            rim: [false; 3],
        }];
        assert!(!has_boundary_edge(&frame, &params, &edge_on, &mut keys));
        // Warm scratch: no reallocation on a second call of the same size.
        let cap = keys.capacity();
        has_boundary_edge(&frame, &params, &grid_sheet(4, 10.0), &mut keys);
        assert_eq!(keys.capacity(), cap);
    }
}
