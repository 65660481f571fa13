//! Tessellation of long boundary edges (FSD §4.2: pieces ≤ σ). A wall triangle's border can be
//! thousands of σ long while the beam sees a few σ of it; the construction only generates the
//! pieces near O, on the whole edge's grid. Checked against the pieces of that grid computed
//! here from the definition: uniform pieces t ∈ [s/n, (s+1)/n], n = ⌈|e|/σ⌉, kept where the beam
//! amplitude at an end reaches `AMPLITUDE_CUTOFF`.

use babinet::optics::fsd::aperture::AMPLITUDE_CUTOFF;
use babinet::optics::fsd::ScreenFrame;
use babinet::optics::fsd::{Aperture, ApertureParams, CandidateTriangle, DiffractingEdge};
use glam::{DVec2, DVec3};

/// Screen frame at the origin looking along −z: world (−x, y, 0) projects to (x, y).
fn frame() -> ScreenFrame {
    ScreenFrame::new(DVec3::ZERO, DVec3::NEG_Z, DVec3::Y)
}

fn world(q: DVec2) -> DVec3 {
    DVec3::new(-q.x, q.y, 0.0)
}

/// A sheet triangle with edge A = (a, d)σ → B = (b, d)σ and its apex 1000σ above (the
/// triangle's corners on the screen, and the triangle).
fn sheet(p: &ApertureParams, a: f64, b: f64, d: f64) -> ([DVec2; 3], CandidateTriangle) {
    let s = p.beam_sigma;
    let (qa, qb) = (DVec2::new(a, d) * s, DVec2::new(b, d) * s);
    let apex = DVec2::new(0.5 * (a + b), d + 1000.0) * s;
    let tri = CandidateTriangle::new([world(qa), world(qb), world(apex)], true);
    ([qa, qb, apex], tri)
}

/// A piece with its ends in lexicographic order.
fn ordered(a: DVec2, b: DVec2) -> (DVec2, DVec2) {
    if (a.x, a.y) <= (b.x, b.y) {
        (a, b)
    } else {
        (b, a)
    }
}

fn sort(v: &mut [(DVec2, DVec2)]) {
    v.sort_by(|x, y| (x.0.x, x.0.y).partial_cmp(&(y.0.x, y.0.y)).unwrap());
}

/// The kept pieces of the uniform grids on the triangle's three edges, sorted.
fn reference_pieces(p: &ApertureParams, q: [DVec2; 3]) -> Vec<(DVec2, DVec2)> {
    let beam = |q: DVec2| (-q.length_squared() / (2.0 * p.beam_sigma * p.beam_sigma)).exp();
    let mut v = Vec::new();
    for i in 0..3 {
        let (qa, e) = (q[i], q[(i + 1) % 3] - q[i]);
        let n = (e.length() / p.max_edge_length).ceil() as usize;
        for s in 0..n {
            let (a, b) = (
                qa + e * (s as f64 / n as f64),
                qa + e * ((s + 1) as f64 / n as f64),
            );
            if beam(a) >= AMPLITUDE_CUTOFF || beam(b) >= AMPLITUDE_CUTOFF {
                v.push(ordered(a, b));
            }
        }
    }
    sort(&mut v);
    v
}

/// The aperture's pieces, sorted.
fn pieces(edges: &[DiffractingEdge]) -> Vec<(DVec2, DVec2)> {
    let mut v: Vec<_> = edges
        .iter()
        .map(|e| ordered(e.mid - e.edge * 0.5, e.mid + e.edge * 0.5))
        .collect();
    sort(&mut v);
    v
}

/// (a, b, d) in σ: O's foot inside a 2500σ edge, near either end (then the edge from that end
/// to the apex is in reach too), beyond an end, and a short edge for comparison.
const CASES: [(f64, f64, f64); 7] = [
    (-1000.0, 1500.0, 0.5),
    (-0.3, 1500.0, 1.0),
    (-1500.0, 0.2, 0.0),
    (3.0, 2500.0, 0.5),
    (-2500.0, -4.0, 1.5),
    (-1234.567, 987.6, 5.0),
    (-2.0, 3.5, 0.5),
];

#[test]
fn long_edges_keep_exactly_the_pieces_of_the_whole_grid() {
    let mut p = ApertureParams::new(1.0);
    p.pl_tolerance = 0.0; // the uniform grid alone
    let tol = 1e-9 * p.beam_sigma;
    for (a, b, d) in CASES {
        let (ends, tri) = sheet(&p, a, b, d);
        let ap = Aperture::build(frame(), p, &[tri]).expect("AB is within reach");
        let (got, want) = (pieces(&ap.edges), reference_pieces(&p, ends));
        assert_eq!(got.len(), want.len(), "case {:?}: piece count", (a, b, d));
        for (g, w) in got.iter().zip(&want) {
            assert!(
                g.0.distance(w.0) < tol && g.1.distance(w.1) < tol,
                "case {:?}: piece {g:?} vs {w:?}",
                (a, b, d)
            );
        }
    }
}

#[test]
fn bisected_long_edges_cover_every_piece_the_beam_reaches() {
    let p = ApertureParams::new(1.0); // bisection on
    let beam = |q: DVec2| (-q.length_squared() / (2.0 * p.beam_sigma * p.beam_sigma)).exp();
    let tol = 1e-9 * p.beam_sigma;
    // Both ends of AB (and so the apex edges) out of reach: AB's pieces alone.
    for (a, b, d) in [
        (-1000.0, 1500.0, 0.5),
        (-1234.567, 987.6, 5.0),
        (-12.0, 2400.0, 0.0),
    ] {
        let (corners, tri) = sheet(&p, a, b, d);
        let ap = Aperture::build(frame(), p, &[tri]).expect("AB is within reach");
        let got = pieces(&ap.edges);
        // Contiguous: bisection splits grid pieces; none is lost between kept ones.
        for w in got.windows(2) {
            assert!(w[0].1.distance(w[1].0) < tol, "case {:?}: gap", (a, b, d));
        }
        // Every grid piece the beam reaches is covered, and both outer ends are out of the beam.
        let want = reference_pieces(&p, corners);
        let (lo, hi) = (got[0].0, got[got.len() - 1].1);
        assert!(lo.x <= want[0].0.x + tol && hi.x >= want[want.len() - 1].1.x - tol);
        for end in [lo, hi] {
            assert!(
                beam(end) < AMPLITUDE_CUTOFF,
                "case {:?}: kept run ends inside the beam at {end:?}",
                (a, b, d)
            );
        }
    }
}
