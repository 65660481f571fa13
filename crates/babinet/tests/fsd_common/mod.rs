//! Shared scaffolding of the FSD validation tests: triangulated screens with openings and a
//! brute-force quadrature of the Fraunhofer obstacle integral (FSD Eq. 21 with the exact
//! Gaussian beam, not its piecewise-linear approximation, and the exact depth phase).
#![allow(dead_code)]

use babinet::optics::fsd::{
    Aperture, ApertureParams, CandidateTriangle, Complex, FsdLobe, ScreenFrame,
};
use glam::{DVec2, DVec3};
use std::f64::consts::PI;

pub const LAMBDA: f64 = 1.0;
pub const SIGMA: f64 = 25.0;
/// Meshes extend to 8σ (beam amplitude e⁻³²: their outer boundary is invisible).
pub const MESH_HALF: f64 = 8.0 * SIGMA;
/// The brute-force integral stops at 5σ (amplitude e^{−12.5} ≈ 4·10⁻⁶).
pub const QUAD_HALF: f64 = 5.0 * SIGMA;

pub type Tri2 = [DVec2; 3];

pub fn v(x: f64, y: f64) -> DVec2 {
    DVec2::new(x, y)
}

pub fn rect(x0: f64, x1: f64, y0: f64, y1: f64) -> Vec<Tri2> {
    vec![
        [v(x0, y0), v(x1, y0), v(x1, y1)],
        [v(x0, y0), v(x1, y1), v(x0, y1)],
    ]
}

/// Regular n-gon of radius r around c (counter-clockwise).
pub fn ngon(c: DVec2, r: f64, n: usize) -> Vec<DVec2> {
    (0..n)
        .map(|i| c + r * DVec2::from_angle(2.0 * PI * i as f64 / n as f64))
        .collect()
}

/// Fan triangulation of a convex polygon (an obstacle disc).
pub fn fan(poly: &[DVec2]) -> Vec<Tri2> {
    (1..poly.len() - 1)
        .map(|i| [poly[0], poly[i], poly[i + 1]])
        .collect()
}

/// The obstacle [−MESH_HALF, MESH_HALF]² minus a convex polygonal hole star-shaped about `c`:
/// a strip of quads from the hole (edges subdivided so ≥ 256 rays) out to the square.
pub fn square_minus_hole(hole: &[DVec2], c: DVec2) -> Vec<Tri2> {
    let per_edge = (256 / hole.len()).max(1);
    let mut inner = Vec::new();
    for i in 0..hole.len() {
        let (a, b) = (hole[i], hole[(i + 1) % hole.len()]);
        for s in 0..per_edge {
            inner.push(a + (b - a) * (s as f64 / per_edge as f64));
        }
    }
    let outer: Vec<DVec2> = inner
        .iter()
        .map(|p| {
            let d = (*p - c).normalize();
            let t = MESH_HALF / d.x.abs().max(d.y.abs());
            c + d * t
        })
        .collect();
    let n = inner.len();
    let mut tris = Vec::new();
    for i in 0..n {
        let j = (i + 1) % n;
        tris.push([inner[i], outer[i], outer[j]]);
        tris.push([inner[i], outer[j], inner[j]]);
    }
    tris
}

/// Embeds screen-plane triangles as a two-sided sheet through `map`.
pub fn sheet(tris: &[Tri2], map: impl Fn(DVec2) -> DVec3) -> Vec<CandidateTriangle> {
    tris.iter()
        .map(|t| CandidateTriangle {
            vertices: t.map(&map),
            two_sided: true,
            rim: [false; 3],
        })
        .collect()
}

pub fn flat(p: DVec2) -> DVec3 {
    DVec3::new(p.x, p.y, 0.0)
}

pub fn frame() -> ScreenFrame {
    ScreenFrame::new(DVec3::ZERO, DVec3::Z, DVec3::Y)
}

pub fn params() -> ApertureParams {
    ApertureParams::new(LAMBDA)
}

pub fn lobe(tris: &[CandidateTriangle], params: ApertureParams) -> FsdLobe {
    FsdLobe::new(Aperture::build(frame(), params, tris).expect("aperture has edges"))
}

/// 8-point Gauss–Legendre on [−1, 1].
const GL8: [(f64, f64); 8] = [
    (-0.960_289_856_497_536_3, 0.101_228_536_290_376_3),
    (-0.796_666_477_413_626_7, 0.222_381_034_453_374_5),
    (-0.525_532_409_916_329, 0.313_706_645_877_887_3),
    (-0.183_434_642_495_649_8, 0.362_683_783_378_362),
    (0.183_434_642_495_649_8, 0.362_683_783_378_362),
    (0.525_532_409_916_329, 0.313_706_645_877_887_3),
    (0.796_666_477_413_626_7, 0.222_381_034_453_374_5),
    (0.960_289_856_497_536_3, 0.101_228_536_290_376_3),
];
/// Panel length: 8 nodes per 2.5λ resolve e^{−ikξ·q} for |ξ| ≤ 0.5 (period ≥ 2λ).
const PANEL: f64 = 2.5 * LAMBDA;

/// Gauss–Legendre nodes (x, w) covering [a, b] in panels ≤ PANEL.
pub fn nodes(a: f64, b: f64, out: &mut Vec<(f64, f64)>) {
    if b <= a {
        return;
    }
    let n = ((b - a) / PANEL).ceil() as usize;
    let h = (b - a) / n as f64;
    for p in 0..n {
        let c = a + h * (p as f64 + 0.5);
        for (x, w) in GL8 {
            out.push((c + 0.5 * h * x, 0.5 * h * w));
        }
    }
}

/// Nodes on [a, b] with panels graded geometrically (ratio 1/4, 6 levels) towards both ends,
/// for integrands with square-root behaviour at the ends (rows tangent to a circle).
pub fn graded_nodes(a: f64, b: f64, out: &mut Vec<(f64, f64)>) {
    let len = b - a;
    if len <= 0.0 {
        return;
    }
    let mut edge = (len * 0.25).min(PANEL);
    let mut cuts_lo = vec![a];
    let mut cuts_hi = vec![b];
    for _ in 0..6 {
        cuts_lo.push(a + edge);
        cuts_hi.push(b - edge);
        edge *= 0.25;
    }
    cuts_lo.reverse();
    // [a, a+e/4⁵], …, [a+e/4, a+e] and mirrored, then the middle.
    let mut lo: Vec<f64> = cuts_lo.iter().rev().copied().collect();
    lo.sort_by(f64::total_cmp);
    let mut hi: Vec<f64> = cuts_hi.clone();
    hi.sort_by(f64::total_cmp);
    for w in lo.windows(2) {
        nodes(w[0], w[1], out);
    }
    nodes(*lo.last().unwrap(), hi[0], out);
    for w in hi.windows(2) {
        nodes(w[0], w[1], out);
    }
}

/// A sheet for the brute-force integral, in its own coordinates (s, t): screen position
/// q = (s cos β, t), depth z = s sin β, tilted by β about ŷ through O, with β = `tilt` for s < 0
/// and `tilt_pos` for s ≥ 0 (a fold along t when they differ).
pub struct BruteSheet<F: Fn(f64) -> Vec<(f64, f64)>> {
    pub tilt: f64,
    pub tilt_pos: f64,
    /// Obstacle s-intervals of the row t, clipped by the caller to the quadrature domain.
    pub rows: F,
    /// Rows t where the intervals change non-smoothly (tangents of circles, corners): the
    /// t-quadrature breaks there, with panels graded geometrically towards them.
    pub breaks: Vec<f64>,
}

impl<F: Fn(f64) -> Vec<(f64, f64)>> BruteSheet<F> {
    /// ψ̄(ξ) = (k/2π) ∫_Ā φ(q) e^{ikz(1−cosθ)} e^{−ikξ·q} d²q by tensor Gauss–Legendre.
    pub fn fields(&self, xis: &[DVec2]) -> Vec<Complex> {
        let k = 2.0 * PI / LAMBDA;
        let side = |s: f64| if s < 0.0 { self.tilt } else { self.tilt_pos };
        let mut tn = Vec::new();
        let mut cuts: Vec<f64> = self
            .breaks
            .iter()
            .copied()
            .filter(|b| b.abs() < QUAD_HALF)
            .collect();
        cuts.push(-QUAD_HALF);
        cuts.push(QUAD_HALF);
        cuts.sort_by(f64::total_cmp);
        for w in cuts.windows(2) {
            graded_nodes(w[0], w[1], &mut tn);
        }
        let omc: Vec<f64> = xis
            .iter()
            .map(|x| 1.0 - (1.0 - x.length_squared()).sqrt())
            .collect();
        let mut acc = vec![Complex::ZERO; xis.len()];
        let mut sn = Vec::new();
        let (s_lo, s_hi) = (
            -QUAD_HALF / self.tilt.cos(),
            QUAD_HALF / self.tilt_pos.cos(),
        );
        for &(t, wt) in &tn {
            sn.clear();
            for (a, b) in (self.rows)(t) {
                let (a, b) = (a.max(s_lo), b.min(s_hi));
                // Split at the fold s = 0.
                nodes(a, b.min(0.0), &mut sn);
                nodes(a.max(0.0), b, &mut sn);
            }
            for &(s, ws) in &sn {
                let (sb, cb) = side(s).sin_cos();
                let q = DVec2::new(s * cb, t);
                let z = s * sb;
                let amp = (-q.length_squared() / (2.0 * SIGMA * SIGMA)).exp() * wt * ws * cb;
                for (i, xi) in xis.iter().enumerate() {
                    acc[i] += Complex::cis(k * (z * omc[i] - xi.dot(q))).scale(amp);
                }
            }
        }
        acc.iter().map(|a| a.scale(k / (2.0 * PI))).collect()
    }
}

/// Directions at polar angles `thetas` (degrees) × `n_az` azimuths, as direction sines.
pub fn directions(thetas: &[f64], n_az: usize) -> Vec<DVec2> {
    let mut out = Vec::new();
    for &t in thetas {
        let s = t.to_radians().sin();
        for a in 0..n_az {
            let phi = 2.0 * PI * (a as f64 + 0.37) / n_az as f64;
            out.push(s * DVec2::from_angle(phi));
        }
    }
    out
}

/// Relative L1 distance Σ|a − b|/Σ|b|.
pub fn rel_l1(a: &[f64], b: &[f64]) -> f64 {
    let num: f64 = a.iter().zip(b).map(|(x, y)| (x - y).abs()).sum();
    num / b.iter().map(|y| y.abs()).sum::<f64>()
}
