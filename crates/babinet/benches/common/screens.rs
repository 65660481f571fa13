//! The FSD benchmarks' screens (shared by benches/fsd.rs and examples/fsd_construct_ab.rs):
//! two-sided square sheets of half-size 8σ in the plane z = 0 of the hit (λ = 1, σ = 25λ).

use babinet::optics::fsd::CandidateTriangle;
use glam::{DVec2, DVec3};
use std::f64::consts::PI;

/// Outer half-size of every screen: 8σ (beam amplitude e⁻³² there).
pub const HALF: f64 = 200.0;

pub fn tri(a: DVec2, b: DVec2, c: DVec2) -> CandidateTriangle {
    CandidateTriangle::new([a, b, c].map(|p| DVec3::new(p.x, p.y, 0.0)), true)
}

/// A square screen of half-size `HALF` with a regular n-gon hole of radius 15λ centred 3λ from
/// the hit: one quad (2 triangles) per hole edge, from the hole out to the square. 2n triangles,
/// n hole edges within the beam.
pub fn polygon_hole(n: usize) -> Vec<CandidateTriangle> {
    let c = DVec2::new(3.0, -2.0);
    let inner: Vec<DVec2> = (0..n)
        .map(|i| c + 15.0 * DVec2::from_angle(2.0 * PI * (i as f64 + 0.5) / n as f64))
        .collect();
    let outer: Vec<DVec2> = inner
        .iter()
        .map(|p| {
            let d = (*p - c).normalize();
            c + d * (HALF / d.x.abs().max(d.y.abs()))
        })
        .collect();
    let mut out = Vec::with_capacity(2 * n);
    for i in 0..n {
        let j = (i + 1) % n;
        out.push(tri(inner[i], outer[i], outer[j]));
        out.push(tri(inner[i], outer[j], inner[j]));
    }
    out
}

/// A slit 10λ wide (x ∈ [−2, 8]λ) through a square screen: each half-plane is a column of
/// `rows` quads along y, so 4·rows triangles; the slit edges are split at the row boundaries.
pub fn slit(rows: usize) -> Vec<CandidateTriangle> {
    let mut out = Vec::with_capacity(4 * rows);
    for (x0, x1) in [(-HALF, -2.0), (8.0, HALF)] {
        for r in 0..rows {
            let y0 = -HALF + 2.0 * HALF * r as f64 / rows as f64;
            let y1 = -HALF + 2.0 * HALF * (r + 1) as f64 / rows as f64;
            let (a, b, c, d) = (
                DVec2::new(x0, y0),
                DVec2::new(x1, y0),
                DVec2::new(x1, y1),
                DVec2::new(x0, y1),
            );
            out.push(tri(a, b, c));
            out.push(tri(a, c, d));
        }
    }
    out
}

/// The border of a wall 2000σ wide passing 1σ from the hit (2 triangles): a Cornell box's wall
/// seen near its edge, whose borders are thousands of pieces ≤ σ long.
pub fn wall_border() -> Vec<CandidateTriangle> {
    let (w, d) = (2000.0 * 25.0, 25.0);
    let (a, b, c, e) = (
        DVec2::new(-w / 2.0, d),
        DVec2::new(w / 2.0, d),
        DVec2::new(w / 2.0, d + w),
        DVec2::new(-w / 2.0, d + w),
    );
    vec![tri(a, b, c), tri(a, c, e)]
}
