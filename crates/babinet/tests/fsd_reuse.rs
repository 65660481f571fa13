//! `Aperture::build_reusing` (the topology of the last construction kept across hits, as
//! `construct_at_hit` does for consecutive hits on one region) gives bitwise the result of a
//! fresh `Aperture::build_with` for every hit: it must notice changed candidates, a changed
//! weld tolerance, triangles that turn to or away from the beam, and sheets seen from the other
//! side (their screen orientation flips).

use babinet::optics::fsd::aperture::ApertureScratch;
use babinet::optics::fsd::{Aperture, ApertureParams, CandidateTriangle, ScreenFrame};
use glam::{DVec2, DVec3};

mod common;

/// A square sheet of half-size 200 in the plane z = `z0` with a square hole of half-size `hole`
/// centred at (3, −2), as 8 triangles (two-sided) or as one side of a closed slab.
fn holed_sheet(hole: f64, z0: f64, two_sided: bool, flip: bool) -> Vec<CandidateTriangle> {
    let c = DVec2::new(3.0, -2.0);
    let inner = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
        .map(|(x, y)| c + DVec2::new(x, y) * hole);
    let outer =
        [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)].map(|(x, y)| DVec2::new(x, y) * 200.0);
    let p = |q: DVec2| DVec3::new(q.x, q.y, z0);
    let mut out = Vec::new();
    for i in 0..4 {
        let j = (i + 1) % 4;
        for mut t in [
            [p(inner[i]), p(outer[i]), p(outer[j])],
            [p(inner[i]), p(outer[j]), p(inner[j])],
        ] {
            if flip {
                t.swap(1, 2);
            }
            out.push(CandidateTriangle::new(t, two_sided));
        }
    }
    out
}

/// A closed axis-aligned box [lo, hi] (outward normals), 12 triangles.
fn closed_box(lo: DVec3, hi: DVec3) -> Vec<CandidateTriangle> {
    let v = |i: usize| {
        DVec3::new(
            if i & 1 == 0 { lo.x } else { hi.x },
            if i & 2 == 0 { lo.y } else { hi.y },
            if i & 4 == 0 { lo.z } else { hi.z },
        )
    };
    let mut out = Vec::new();
    for q in common::UNIT_CUBE_QUADS.map(|q| q.map(|i| i as usize)) {
        out.push(CandidateTriangle::new([v(q[0]), v(q[1]), v(q[2])], false));
        out.push(CandidateTriangle::new([v(q[0]), v(q[2]), v(q[3])], false));
    }
    out
}

#[test]
fn reusing_the_topology_is_bitwise_a_fresh_build() {
    let sheet = holed_sheet(15.0, 0.0, true, false);
    let sheet_flipped = holed_sheet(15.0, 0.0, true, true);
    let mut slab = holed_sheet(15.0, 0.0, false, false);
    slab.extend(holed_sheet(15.0, -4.0, false, true));
    let cube = closed_box(DVec3::new(-10.0, -12.0, -8.0), DVec3::new(14.0, 9.0, 6.0));
    // One side of a closed mesh alone: from behind every triangle turns away at once.
    let one_sided = holed_sheet(15.0, 0.0, false, false);
    // Every second triangle moved by 1.5·10⁻³λ: welded to its neighbours at the doubled weld
    // tolerance (2·10⁻³λ), not at the default (10⁻³λ), so the topology depends on it.
    let mut gapped = sheet.clone();
    for t in gapped.iter_mut().skip(1).step_by(2) {
        for v in &mut t.vertices {
            v.x += 1.5e-3;
        }
    }
    let mut state = 3u64;
    let mut u = || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut reused = ApertureScratch::default();
    let mut fresh = ApertureScratch::default();
    let mut built = 0;
    for i in 0..600 {
        // Runs of hits on one candidate set (reused), switches between sets, and directions
        // from either side and grazing (facing and orientation change within a run).
        let tris = match (i / 25) % 6 {
            0 => &sheet,
            1 => &slab,
            2 => &cube,
            3 => &one_sided,
            4 => &gapped,
            _ => &sheet_flipped,
        };
        let o = DVec3::new(30.0 * u() - 15.0, 30.0 * u() - 15.0, 0.0);
        let side = if u() < 0.5 { -1.0 } else { 1.0 };
        let mut z = DVec3::new(0.6 * u() - 0.3, 0.6 * u() - 0.3, side);
        if i % 7 == 0 {
            z.z = 1e-3 * side; // grazing: the box's faces turn
        }
        let frame = ScreenFrame::new(o, z.normalize(), DVec3::Y);
        let mut params = ApertureParams::new(1.0);
        if i % 5 == 0 {
            params.weld_tolerance *= 2.0;
        }
        let a = Aperture::build_reusing(frame, params, tris, &mut reused);
        let b = Aperture::build_with(frame, params, tris, &mut fresh);
        assert_eq!(format!("{a:?}"), format!("{b:?}"), "hit {i}");
        let ta: Vec<_> = reused.obstacle_transitions().collect();
        let tb: Vec<_> = fresh.obstacle_transitions().collect();
        assert_eq!(
            format!("{ta:?}"),
            format!("{tb:?}"),
            "hit {i}: the opening's edges"
        );
        built += usize::from(a.is_some());
    }
    assert!(built > 250, "{built} of 600 hits built a lobe");
}
