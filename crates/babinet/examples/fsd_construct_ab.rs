//! Timing harness for A/B runs of the FSD construction (docs/performance.md, "FSD BSDF",
//! fourth pass): the benchmarks' holed and slit screens (benches/fsd.rs) built as a render
//! builds them — `Aperture::build_with` on a warm scratch, then `FsdLobe::new` — and cold
//! (`Aperture::build`), best of 7 × 2000 builds each. It uses only API that older revisions
//! have too, so the same file runs against a checkout of an earlier commit:
//!
//! ```text
//! cargo run --release -p babinet --example fsd_construct_ab            # the table
//! perf record target/release/examples/fsd_construct_ab hole64          # one case, for perf
//! ```

use babinet::optics::fsd::aperture::ApertureScratch;
use babinet::optics::fsd::{
    tables, Aperture, ApertureParams, CandidateTriangle, FsdLobe, ScreenFrame,
};
use glam::{DVec2, DVec3};
use std::f64::consts::PI;
use std::hint::black_box;
use std::time::Instant;
/// Outer half-size of every screen: 8σ, as in benches/fsd.rs.
const HALF: f64 = 200.0;
fn tri(a: DVec2, b: DVec2, c: DVec2) -> CandidateTriangle {
    CandidateTriangle::new([a, b, c].map(|p| DVec3::new(p.x, p.y, 0.0)), true)
}
/// A regular n-gon hole of radius 15λ centred 3.6λ from the hit, one quad per edge out to the
/// square border (2n triangles), as `polygon_hole` in benches/fsd.rs.
fn polygon_hole(n: usize) -> Vec<CandidateTriangle> {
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
    let mut out = Vec::new();
    for i in 0..n {
        let j = (i + 1) % n;
        out.push(tri(inner[i], outer[i], outer[j]));
        out.push(tri(inner[i], outer[j], inner[j]));
    }
    out
}
/// A 10λ slit between two columns of `rows` quads (4·rows triangles), as in benches/fsd.rs.
fn slit(rows: usize) -> Vec<CandidateTriangle> {
    let mut out = Vec::new();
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
/// Best of 7 runs of `n` calls, µs per call.
fn t(n: usize, mut f: impl FnMut()) -> f64 {
    let mut best = f64::INFINITY;
    for _ in 0..7 {
        let s = Instant::now();
        for _ in 0..n {
            f();
        }
        best = best.min(s.elapsed().as_secs_f64() / n as f64 * 1e6);
    }
    best
}
fn main() {
    if let Some(n) = std::env::args().nth(1) {
        only(&n);
        return;
    }
    let _ = tables::tables();
    let frame = ScreenFrame::new(DVec3::ZERO, DVec3::NEG_Z, DVec3::Y);
    let params = ApertureParams::new(1.0);
    for (name, tris) in [
        ("hole32", polygon_hole(16)),
        ("hole64", polygon_hole(32)),
        ("slit32", slit(8)),
        ("slit64", slit(16)),
    ] {
        let mut sc = ApertureScratch::default();
        let cold = t(2000, || {
            black_box(FsdLobe::new(
                Aperture::build(frame, params, black_box(&tris)).unwrap(),
            ));
        });
        let warm = t(2000, || {
            black_box(FsdLobe::new(
                Aperture::build_with(frame, params, black_box(&tris), &mut sc).unwrap(),
            ));
        });
        let ap = Aperture::build_with(frame, params, &tris, &mut sc).unwrap();
        let build = t(2000, || {
            black_box(Aperture::build_with(
                frame,
                params,
                black_box(&tris),
                &mut sc,
            ));
        });
        let lobe = t(2000, || {
            black_box(FsdLobe::new(black_box(ap.clone())));
        });
        println!("{name}: cold {cold:.2} warm {warm:.2} | build_with {build:.2} lobe_new {lobe:.2} µs; {} edges", ap.edges.len());
    }
}
/// 300 000 warm builds of one case (`hole64` or else the 64-triangle slit), for a profiler.
fn only(name: &str) {
    let frame = ScreenFrame::new(DVec3::ZERO, DVec3::NEG_Z, DVec3::Y);
    let params = ApertureParams::new(1.0);
    let tris = if name == "hole64" {
        polygon_hole(32)
    } else {
        slit(16)
    };
    let mut sc = ApertureScratch::default();
    for _ in 0..300000 {
        black_box(Aperture::build_with(
            frame,
            params,
            black_box(&tris),
            &mut sc,
        ));
    }
}
