//! Timing harness for A/B runs of the FSD construction (docs/performance.md, "FSD BSDF",
//! fourth pass): the benchmarks' holed and slit screens (benches/fsd.rs) built as a render
//! builds them — `Aperture::build_with` on a warm scratch, then `FsdLobe::new` — and cold
//! (`Aperture::build`), best of 7 × 2000 builds each. It uses only API that older revisions
//! have too, so the same file runs against a checkout of an earlier commit:
//!
//! ```text
//! cargo run --release -p babinet --example fsd_construct_ab            # the table
//! perf record target/release/examples/fsd_construct_ab hole64          # one case, for perf
//! valgrind --tool=callgrind target/release/examples/fsd_construct_ab slit64 3000  # whole lobes
//! ```

use babinet::optics::fsd::aperture::ApertureScratch;
use babinet::optics::fsd::{tables, Aperture, ApertureParams, FsdLobe, ScreenFrame};
use glam::DVec3;
use std::hint::black_box;
use std::time::Instant;
#[path = "../benches/common/screens.rs"]
mod screens;
use screens::{polygon_hole, slit, wall_border};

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
        ("wall2", wall_border()),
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
/// Warm builds of one case (`hole64` or else the 64-triangle slit), for a profiler: 300 000
/// `Aperture::build_with`, or with a count as the second argument that many whole
/// constructions (`FsdLobe::new` too; a few thousand for callgrind).
fn only(name: &str) {
    let lobes: Option<usize> = std::env::args().nth(2).map(|s| s.parse().expect("count"));
    let frame = ScreenFrame::new(DVec3::ZERO, DVec3::NEG_Z, DVec3::Y);
    let params = ApertureParams::new(1.0);
    let tris = if name == "hole64" {
        polygon_hole(32)
    } else {
        slit(16)
    };
    let mut sc = ApertureScratch::default();
    if let Some(n) = lobes {
        let _ = tables::tables();
        for _ in 0..n {
            black_box(FsdLobe::new(
                Aperture::build_with(frame, params, black_box(&tris), &mut sc).unwrap(),
            ));
        }
        return;
    }
    for _ in 0..300000 {
        black_box(Aperture::build_with(
            frame,
            params,
            black_box(&tris),
            &mut sc,
        ));
    }
}
