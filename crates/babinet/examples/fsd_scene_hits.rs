//! Profiling harness: the cost of `Scene::fsd_lobe` at the hits a scene's light actually makes.
//!
//! Loads a scene (default: the Fig. 8 double slit) and builds the FSD lobe at `n` points drawn
//! uniformly over a disc of radius `r` on the plane x = `x0` (default: the 0.1° spot's
//! footprint on the screen, 14 µm around the slits), for light along +x at λ = 550 nm; prints
//! the mean time per hit and the mean number of evaluation edges. The criterion benchmarks
//! (benches/fsd.rs) hold the targets; this is for perf sessions:
//!
//! ```text
//! cargo run --release -p babinet --example fsd_scene_hits [SCENE.xml] [N] [THRASH_KB]
//! perf record --call-graph dwarf target/release/examples/fsd_scene_hits
//! ```
//!
//! With `THRASH_KB` > 0, a buffer of that size is swept (one write per cache line) before every
//! hit, outside the timing: the cache state a render leaves between two lobes (its other work
//! touches far less than the L2, so 32–256 KB, which evicts L1, is the render-like setting).

use babinet::optics::fsd::ApertureParams;
use babinet::scene::FsdRegionScratch;
use std::time::Instant;

#[path = "support/spot_hits.rs"]
mod spot_hits;
use spot_hits::{footprint_points, frame, load_or_exit, Lcg, WAVELENGTH};

fn main() {
    let mut args = std::env::args().skip(1);
    let path = args
        .next()
        .unwrap_or_else(|| "scenes/fsd/fig8-double-slit.xml".into());
    let n: usize = args.next().map_or(20_000, |s| s.parse().expect("N"));
    let thrash_words = args
        .next()
        .map_or(0, |s| s.parse::<usize>().expect("THRASH_KB"))
        * 1024
        / 8;
    let scene = load_or_exit(&path);
    let params = ApertureParams::new(WAVELENGTH);
    let radius = 3.0 * params.beam_sigma;
    let mut scratch = FsdRegionScratch::new();
    let mut rng = Lcg::new();
    let points = footprint_points(n, &mut rng);
    // Warm up: the sampling tables and the diffracting-edge index are built on first use.
    let _ = scene.fsd_lobe(frame(points[0]), params, radius, &mut scratch);
    let mut junk = vec![1u64; thrash_words];
    let mut sink = 0u64;
    let mut elapsed = 0.0;
    let (mut built, mut edges) = (0usize, 0usize);
    let whole = Instant::now();
    for &p in &points {
        // With a sweep, each hit is timed alone (two clock reads, ~50 ns, included).
        let start = (thrash_words > 0).then(|| {
            for w in junk.iter_mut().step_by(8) {
                *w = w.wrapping_add(sink);
                sink = sink.wrapping_add(*w);
            }
            Instant::now()
        });
        if let Some(lobe) = scene.fsd_lobe(frame(p), params, radius, &mut scratch) {
            built += 1;
            edges += lobe.aperture().edges.len();
        }
        if let Some(s) = start {
            elapsed += s.elapsed().as_secs_f64();
        }
    }
    if thrash_words == 0 {
        elapsed = whole.elapsed().as_secs_f64();
    }
    std::hint::black_box(sink);
    let per_hit = elapsed / n as f64;
    println!(
        "fsd_lobe: {:.2} µs per hit over {n} hits, {built} built, {:.1} evaluation edges on average",
        per_hit * 1e6,
        edges as f64 / built.max(1) as f64
    );
}
