//! The FSD construction runs compiled for x86-64-v3 where the CPU has it (`math::isa`): its
//! apertures and lobes must be bitwise those of the portable baseline path, or renders would
//! depend on the CPU. Where the CPU lacks x86-64-v3 both sides take the baseline path and the
//! test is vacuous; it says so.

use babinet::math::isa::{has_x86_64_v3, BaselineOnThisThread};
use babinet::optics::fsd::aperture::ApertureScratch;
use babinet::optics::fsd::{
    Aperture, ApertureParams, CandidateTriangle, DiffractingEdge, FsdLobe, ScreenFrame,
};
use glam::{DMat3, DVec2, DVec3};
#[path = "../benches/common/screens.rs"]
#[allow(dead_code)]
mod screens;

/// The benchmarks' screens, a holed sheet tilted by 30° and bent along a crease (depth phases
/// and folds), each with the frame of its hit.
fn cases() -> Vec<(&'static str, ScreenFrame, Vec<CandidateTriangle>)> {
    let flat = ScreenFrame::new(DVec3::ZERO, DVec3::NEG_Z, DVec3::Y);
    let tilt = DMat3::from_rotation_x(30f64.to_radians());
    let tilted: Vec<_> = screens::polygon_hole(24)
        .into_iter()
        .map(|t| CandidateTriangle::new(t.vertices.map(|v| tilt * v), true))
        .collect();
    // Fold the slit screen along x = 40λ: the right part rises with slope 0.3 (a fold edge).
    let bent: Vec<_> = screens::slit(8)
        .into_iter()
        .map(|t| {
            CandidateTriangle::new(
                t.vertices
                    .map(|v| DVec3::new(v.x, v.y, 0.3 * (v.x - 40.0).max(0.0))),
                false,
            )
        })
        .collect();
    vec![
        ("hole64", flat, screens::polygon_hole(32)),
        ("slit64", flat, screens::slit(16)),
        ("wall border", flat, screens::wall_border()),
        ("tilted hole", flat, tilted),
        (
            "bent slit, oblique",
            ScreenFrame::new(
                DVec3::new(1.0, 2.0, 0.0),
                DVec3::new(0.2, -0.1, -1.0),
                DVec3::Y,
            ),
            bent,
        ),
    ]
}

/// Every field of every edge, as bits (`==` would let −0 pass for +0).
fn edge_bits(edges: &[DiffractingEdge]) -> Vec<u64> {
    edges
        .iter()
        .flat_map(|e| {
            [
                e.mid.x,
                e.mid.y,
                e.edge.x,
                e.edge.y,
                e.normal.x,
                e.normal.y,
                e.amp_a,
                e.amp_b,
                e.depth_mid,
                e.depth_gradient.x,
                e.depth_gradient.y,
                e.fold as u8 as f64,
            ]
            .map(f64::to_bits)
        })
        .collect()
}

fn lobe(frame: ScreenFrame, tris: &[CandidateTriangle]) -> FsdLobe {
    let mut scratch = ApertureScratch::default();
    let params = ApertureParams::new(1.0);
    FsdLobe::new(Aperture::build_with(frame, params, tris, &mut scratch).expect("edges in reach"))
}

#[test]
fn isa_paths_agree_bitwise() {
    if !has_x86_64_v3() {
        eprintln!("this CPU has no x86-64-v3: both sides run the baseline path");
    }
    for (name, frame, tris) in cases() {
        let fast = lobe(frame, &tris);
        let base = {
            let _baseline = BaselineOnThisThread::new();
            assert!(!has_x86_64_v3());
            lobe(frame, &tris)
        };
        let (a, b) = (fast.aperture(), base.aperture());
        assert!(!a.edges.is_empty(), "{name}");
        assert_eq!(edge_bits(&a.edges), edge_bits(&b.edges), "{name}: edges");
        assert_eq!(
            edge_bits(&a.proposal_edges),
            edge_bits(&b.proposal_edges),
            "{name}: proposal edges"
        );
        assert_eq!(
            a.obstacle_power.to_bits(),
            b.obstacle_power.to_bits(),
            "{name}: P_A"
        );
        assert_eq!(
            a.field_at_zero.to_bits(),
            b.field_at_zero.to_bits(),
            "{name}: psi(0)"
        );
        assert_eq!(
            fast.edge_power_sum().to_bits(),
            base.edge_power_sum().to_bits(),
            "{name}"
        );
        // The lobes the two built: the same values and the same samples everywhere probed.
        for i in 0..200 {
            let t = i as f64 * 0.618_033_988_749_895;
            let xi = DVec2::new((t.fract() - 0.5) * 1.2, ((t * 7.0).fract() - 0.5) * 1.2);
            assert_eq!(
                fast.clamped_intensity(xi).to_bits(),
                base.clamped_intensity(xi).to_bits(),
                "{name}: intensity at {xi}"
            );
            assert_eq!(
                fast.pdf_sines(xi).to_bits(),
                base.pdf_sines(xi).to_bits(),
                "{name}: pdf at {xi}"
            );
            let u = [t.fract(), (t * 3.0).fract(), (t * 11.0).fract()];
            let (s, r) = (fast.sample(u), base.sample(u));
            assert_eq!(s.is_some(), r.is_some(), "{name}");
            if let (Some(s), Some(r)) = (s, r) {
                assert_eq!(
                    s.direction.to_array().map(f64::to_bits),
                    r.direction.to_array().map(f64::to_bits),
                    "{name}: sample {u:?}"
                );
                assert_eq!(
                    s.weight.to_bits(),
                    r.weight.to_bits(),
                    "{name}: weight {u:?}"
                );
            }
        }
    }
}

/// The render's path: consecutive hits on one region keep the topology
/// (`Aperture::build_reusing` → the dispatched `build_keeping`, which re-projects it).
#[test]
fn kept_topology_paths_agree_bitwise() {
    let params = ApertureParams::new(1.0);
    for (name, _, tris) in cases() {
        let hits = |scratch: &mut ApertureScratch| -> Vec<Vec<u64>> {
            (0..6)
                .map(|i| {
                    let t = i as f64;
                    let frame = ScreenFrame::new(
                        DVec3::new(0.7 * t - 2.0, 0.4 * t, 0.0),
                        DVec3::new(0.03 * t, -0.02 * t, -1.0),
                        DVec3::Y,
                    );
                    Aperture::build_reusing(frame, params, &tris, scratch).map_or(Vec::new(), |a| {
                        let mut bits = edge_bits(&a.edges);
                        bits.push(a.obstacle_power.to_bits());
                        bits.push(a.field_at_zero.to_bits());
                        bits
                    })
                })
                .collect()
        };
        let fast = hits(&mut ApertureScratch::default());
        let base = {
            let _baseline = BaselineOnThisThread::new();
            hits(&mut ApertureScratch::default())
        };
        assert!(fast.iter().any(|h| !h.is_empty()), "{name}");
        assert_eq!(fast, base, "{name}");
    }
}
