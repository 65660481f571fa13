//! Scene-facing FSD construction at a hit (issue 3 §1, §4): ball query around O, early exit
//! when no diffracting edge is near, then Alg. 1 and the BSDF.
//!
//! The triangle source and the ball query are closures, so any acceleration structure (e.g.
//! `accel::Bvh::ball_query`) and any mesh storage plug in without this module knowing them.
//! [`FsdScratch`] holds reusable buffers: once warm, a hit without diffracting edges costs one
//! ball query, the projection, the weld and one in-place sort, with no heap allocation.

use super::aperture::{Aperture, ApertureParams, ApertureScratch, CandidateTriangle};
use super::lobe::FsdLobe;
use super::screen::ScreenFrame;
use glam::DVec3;

/// Reusable buffers of [`construct_at_hit`] (one per thread).
#[derive(Debug, Default)]
pub struct FsdScratch {
    ids: Vec<u32>,
    candidates: Vec<CandidateTriangle>,
    /// Two constructions' intermediates, so that two regions a render alternates between (the
    /// light's hit at a screen, a connection's end at another edge) both keep their topology;
    /// `last` is the one the latest construction used.
    apertures: [ApertureScratch; 2],
    last: usize,
    /// Which gathering of `candidates` each aperture's topology was last built from (counted
    /// by `gathered`; `None`: not since): where it is the current one, the topology holds these
    /// candidates without comparing them vertex by vertex.
    built_from: [Option<u64>; 2],
    gathered: u64,
}

impl FsdScratch {
    pub fn new() -> Self {
        Self::default()
    }

    /// The intermediates of the last construction (its projected obstacle, for the exit
    /// point): valid until the next [`construct_at_hit`] with this scratch.
    pub fn aperture(&self) -> &ApertureScratch {
        &self.apertures[self.last]
    }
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
    scratch.gathered += 1;
    construct_from_candidates(frame, params, scratch)
}

/// [`construct_at_hit`] over the candidates its last call with `scratch` gathered (a caller
/// that knows they are unchanged for this frame skips gathering them).
pub fn construct_from_candidates(
    frame: ScreenFrame,
    params: ApertureParams,
    scratch: &mut FsdScratch,
) -> Option<FsdLobe> {
    // Alg. 1's own boundary test decides `None` (before any integral or allocation): a separate
    // pre-check here repeated the projection and a sort of every hit that goes on to build.
    // Consecutive hits on one region (a render's light at a screen) keep its topology.
    // The scratch that holds these candidates' topology, else the one used less recently.
    let holds_current = |scratch: &FsdScratch, i: usize| {
        if scratch.built_from[i] == Some(scratch.gathered) {
            scratch.apertures[i].topology_complete()
        } else {
            scratch.apertures[i].holds(&scratch.candidates)
        }
    };
    let mut holds = holds_current(scratch, scratch.last);
    if !holds {
        scratch.last = 1 - scratch.last;
        holds = holds_current(scratch, scratch.last);
    }
    let aperture = &mut scratch.apertures[scratch.last];
    let lobe = Aperture::build_keeping(frame, params, &scratch.candidates, aperture, holds)
        .map(FsdLobe::new);
    // Whether kept or rebuilt, that topology is now these candidates' (if it completed).
    scratch.built_from[scratch.last] = Some(scratch.gathered);
    lobe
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

    /// Alg. 1's boundary test (`Aperture::build` is `None` without boundary edges) agrees with
    /// the quadratic reference `has_diffracting_edge` where every edge is in reach.
    #[test]
    fn build_and_quadratic_early_exits_agree() {
        let params = ApertureParams::new(1.0);
        let frame = ScreenFrame::new(DVec3::ZERO, DVec3::Z, DVec3::Y);
        let octahedron = |two_sided: bool| -> Vec<CandidateTriangle> {
            // A closed surface seen from outside: front faces share all edges with back faces
            // only, so they form a boundary (its silhouette).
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
                    two_sided,
                    rim: [false; 3],
                })
                .collect()
        };
        // A triangle seen edge-on is not front-facing: no edge.
        let edge_on = vec![CandidateTriangle {
            vertices: [DVec3::ZERO, DVec3::X, DVec3::X + DVec3::Z],
            two_sided: true,
            rim: [false; 3],
        }];
        // A two-sided octahedron: every edge is used by two facing triangles, the silhouette's
        // by two of different slope (a fold), so there is no boundary at all.
        let cases = [
            (octahedron(false), true),
            (grid_sheet(4, 10.0), true),
            (edge_on, false),
            (octahedron(true), false),
        ];
        for (tris, expected) in cases {
            assert_eq!(has_diffracting_edge(&frame, &params, &tris), expected);
            assert_eq!(Aperture::build(frame, params, &tris).is_some(), expected);
        }
    }
}
