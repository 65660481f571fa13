//! Diagnostic harness: the distribution of FSD sample weights f·cos θ/pdf at the hits a scene's
//! light makes (the light tracer's and BDPT's light-side throughput factor at an FSD vertex).
//!
//! Loads a scene (default: the Fig. 8 double slit), builds the FSD lobe at `n` points drawn
//! uniformly over the 0.1° spot's footprint on the plane x = 0.00275 m (the Fig. 8 screen's),
//! for light along +x at λ = 550 nm, draws `PER` samples (environment, default 5000) from each
//! lobe, and prints the weights' mean (the diffracted albedo), spread and upper quantiles, and
//! the worst sample. A heavy upper tail is a sampler that misses part of the lobe: fireflies.
//!
//! ```text
//! cargo run --release -p babinet --example fsd_weight_tails [SCENE.xml] [N]
//! ```
//!
//! Measured 2026-12-15 (200 hits × 5000): the double slit's weights reach 1.6 (mean 0.019),
//! the ring's 6.6; the Fig. 9 non-planar double slit's 6.3·10⁴ (mean 0.39, p99.99 234), at
//! |ξ| ≈ 0.86 along the screen's x axis — the direction in the plane of its 60° middle wall,
//! where the depth phases of that wall's edges agree and the lobe has a spike the planar edge
//! proposals do not cover.

use babinet::optics::fsd::ApertureParams;
use babinet::scene::FsdRegionScratch;
use glam::DVec3;

#[path = "support/spot_hits.rs"]
mod spot_hits;
use spot_hits::{footprint_points, frame, load_or_exit, Lcg, WAVELENGTH};

fn main() {
    let mut args = std::env::args().skip(1);
    let path = args
        .next()
        .unwrap_or_else(|| "scenes/fsd/fig8-double-slit.xml".into());
    let n: usize = args.next().map_or(200, |s| s.parse().expect("N"));
    let scene = load_or_exit(&path);
    let params = ApertureParams::new(WAVELENGTH);
    let radius = 3.0 * params.beam_sigma;
    let mut scratch = FsdRegionScratch::new();
    let mut rng = Lcg::new();
    let points = footprint_points(n, &mut rng);
    let per: usize = std::env::var("PER")
        .ok()
        .map_or(5000, |s| s.parse().expect("PER: samples per lobe"));
    let mut weights = Vec::new();
    let mut built = 0;
    let mut worst: Option<Worst> = None;
    for &p in &points {
        let Some(lobe) = scene.fsd_lobe(frame(p), params, radius, &mut scratch) else {
            continue;
        };
        built += 1;
        for _ in 0..per {
            // A None draw (ξ = 0, measure zero) is a zero-weight sample of the estimator.
            let w = match lobe.sample([rng.uniform(), rng.uniform(), rng.uniform()]) {
                Some(s) => {
                    if worst.as_ref().is_none_or(|w| s.weight > w.weight) {
                        worst = Some(Worst {
                            weight: s.weight,
                            xi: s.xi,
                            pdf: s.pdf,
                            f: lobe.normalised_intensity(s.xi),
                            hit: p,
                            edges: lobe.aperture().edges.len(),
                            proposals: lobe.aperture().proposal_edges.len(),
                        });
                    }
                    s.weight
                }
                None => 0.0,
            };
            weights.push(w);
        }
    }
    let Some(worst) = worst else {
        println!("no FSD lobe at any of the {n} hits");
        return;
    };
    let count = weights.len() as f64;
    let mean = weights.iter().sum::<f64>() / count;
    let var = weights.iter().map(|w| (w - mean) * (w - mean)).sum::<f64>() / count;
    weights.sort_by(f64::total_cmp);
    let q = |f: f64| weights[((count - 1.0) * f) as usize];
    println!(
        "{built} lobes, {} samples: mean {mean:.4} sd {:.4} p50 {:.4} p99 {:.4} p99.9 {:.4} \
         p99.99 {:.4} max {:.4}; {} negative",
        weights.len(),
        var.sqrt(),
        q(0.5),
        q(0.99),
        q(0.999),
        q(0.9999),
        weights[weights.len() - 1],
        weights.iter().filter(|w| **w < 0.0).count()
    );
    println!(
        "worst: weight {:.4e} at ξ ({:.5}, {:.5}) (|ξ| {:.4}), pdf {:.4e}, f {:.4e}, hit {:?}, \
         {} evaluation / {} proposal edges",
        worst.weight,
        worst.xi.x,
        worst.xi.y,
        worst.xi.length(),
        worst.pdf,
        worst.f,
        worst.hit,
        worst.edges,
        worst.proposals
    );
}

/// The sample with the largest weight, and what its lobe was made of.
struct Worst {
    weight: f64,
    xi: glam::DVec2,
    /// Solid-angle density.
    pdf: f64,
    /// f = ŵ/P_Ā per unit ξ-area.
    f: f64,
    hit: DVec3,
    edges: usize,
    proposals: usize,
}
