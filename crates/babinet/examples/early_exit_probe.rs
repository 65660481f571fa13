//! Profiling harness: the cost of the FSD early exit (`Scene::fsd_edges_within_reach`, the
//! diffracting-edge index's query) at points on a scene's wall, for light arriving from random
//! directions inside the room.
//!
//! Loads a scene (default: the Fig. 8 double slit), prints the index's sizes, and queries it at
//! `n` points drawn uniformly over the plane x = `x0` within |y|, |z| ≤ `half` (default: the
//! Fig. 8 right wall) for light along random directions with a positive x component, at
//! λ = 550 nm and the default search radius; prints the mean time per query and how many
//! answered "maybe". A render makes ≈ 12 such queries per BDPT sample (docs/performance.md, "FSD
//! in light transport", thirteenth pass):
//!
//! ```text
//! cargo run --release -p babinet --example early_exit_probe [SCENE.xml] [N] [X0] [HALF]
//! perf record target/release/examples/early_exit_probe
//! ```

use babinet::optics::fsd::{ApertureParams, ScreenFrame};
use babinet::scene::{mitsuba, Scene};
use glam::DVec3;
use std::time::Instant;

/// The Fig. 8 box's half side and its right wall's plane (scenes/fsd/make_scenes.py).
const HALF_SIDE: f64 = 0.0055;
const WAVELENGTH: f64 = 550e-9;
/// Passes over the same points (the first one warms the caches and builds the index).
const ROUNDS: usize = 40;

fn main() {
    let mut args = std::env::args().skip(1);
    let path = args
        .next()
        .unwrap_or_else(|| "scenes/fsd/fig8-double-slit.xml".into());
    let n: usize = args.next().map_or(100_000, |s| s.parse().expect("N"));
    let x0: f64 = args.next().map_or(HALF_SIDE, |s| s.parse().expect("X0"));
    let half: f64 = args.next().map_or(HALF_SIDE, |s| s.parse().expect("HALF"));
    let scene = match mitsuba::load_scene(path.as_ref(), &[]).and_then(Scene::new) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(1);
        }
    };
    eprintln!("{:?}", scene.diffracting_edges().stats());
    let params = ApertureParams::new(WAVELENGTH);
    let radius = babinet::optics::fsd::aperture::DEFAULT_SEARCH_RADIUS_SIGMAS * params.beam_sigma;
    // A fixed LCG: the same points every run.
    let mut state = 1u64;
    let mut uniform = || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let frames: Vec<ScreenFrame> = (0..n)
        .map(|_| {
            let p = DVec3::new(
                x0,
                half * (2.0 * uniform() - 1.0),
                half * (2.0 * uniform() - 1.0),
            );
            let z = DVec3::new(
                uniform() + 0.1,
                2.0 * uniform() - 1.0,
                2.0 * uniform() - 1.0,
            )
            .normalize();
            ScreenFrame::from_unit_direction(p, z)
        })
        .collect();
    let maybe = frames
        .iter()
        .filter(|f| scene.fsd_edges_within_reach(f, &params, radius))
        .count();
    let start = Instant::now();
    let mut answers = 0usize;
    for _ in 0..ROUNDS {
        for f in &frames {
            answers += usize::from(scene.fsd_edges_within_reach(f, &params, radius));
        }
    }
    let ns = start.elapsed().as_secs_f64() * 1e9 / (ROUNDS * n) as f64;
    assert_eq!(
        answers,
        ROUNDS * maybe,
        "the index answers the same every pass"
    );
    println!("early exit: {ns:.1} ns per query over {n} points, {maybe} answered \"maybe\"");
}
