//! Depth and Babinet: a sheet tilted by 30° against the exact scalar integral with the depth
//! phase e^{ikz(1−cos θ_o)}, and complementary screens giving the same pattern outside the
//! central lobe.

mod fsd_common;
use babinet::optics::fsd::{Aperture, FsdLobe};
use fsd_common::*;
use glam::{DVec2, DVec3};

fn minus_slit(s0: f64, s1: f64) -> Vec<(f64, f64)> {
    vec![(-1e9, s0), (s1, 1e9)]
}

/// Directions in the tilt plane (x–z) on both sides, 4° to 25°.
fn in_tilt_plane() -> Vec<DVec2> {
    (0..44)
        .map(|i| {
            let t = (4.0 + 0.5 * (i / 2) as f64).to_radians().sin();
            DVec2::new(if i % 2 == 0 { t } else { -t }, 0.0)
        })
        .collect()
}

/// A 30°-tilted sheet with a slit 15–25λ from the hit (in the sheet), design.md's case. The
/// closed form with babinet's depth handling must match the exact scalar integral; dropping the
/// depth (the flat projection, as the authors' renderer effectively does) must not.
#[test]
fn tilted_sheet_matches_exact_scalar_integral() {
    let beta = 30f64.to_radians();
    let m = MESH_HALF / beta.cos();
    let mut tris = rect(-m, 15.0, -MESH_HALF, MESH_HALF);
    tris.extend(rect(25.0, m, -MESH_HALF, MESH_HALF));
    let tilted = |p: DVec2| DVec3::new(p.x * beta.cos(), p.y, p.x * beta.sin());
    let projected = |p: DVec2| DVec3::new(p.x * beta.cos(), p.y, 0.0);
    let brute = BruteSheet {
        tilt: beta,
        tilt_pos: beta,
        rows: |_t| minus_slit(15.0, 25.0),
        breaks: vec![],
    };
    let mut xis = in_tilt_plane();
    xis.extend(directions(&[5.0, 9.0, 15.0], 8));
    let reference: Vec<f64> = brute.fields(&xis).iter().map(|c| c.norm_sqr()).collect();
    let with_depth = lobe(&sheet(&tris, tilted), params());
    let flat = lobe(&sheet(&tris, projected), params());
    let a: Vec<f64> = xis
        .iter()
        .map(|x| with_depth.clamped_intensity(*x))
        .collect();
    let b: Vec<f64> = xis.iter().map(|x| flat.clamped_intensity(*x)).collect();
    let (ea, eb) = (rel_l1(&a, &reference), rel_l1(&b, &reference));
    println!("tilted sheet: relative L1 with depth {ea:.4}, depth dropped {eb:.4}");
    assert!(ea < 0.03, "with depth: {ea}");
    assert!(
        eb > 5.0 * ea,
        "dropping the depth should be visibly wrong: {eb}"
    );
    // A tilted sheet without the slit (edges at ±3σ) must not shift the direct beam off the axis:
    // a bare e^{−ikz} would put its lobe at ξ_x ≈ −tan 30° (design.md). Its intensity anywhere
    // in the tilt plane stays far below the slit's pattern.
    let s3 = 3.0 * SIGMA;
    let full = lobe(
        &sheet(&rect(-s3 / beta.cos(), s3 / beta.cos(), -s3, s3), tilted),
        params(),
    );
    let x5 = DVec2::new(5f64.to_radians().sin(), 0.0);
    for x in [-0.58, -0.5, -0.3, -0.1, 0.1, 0.3, 0.5] {
        let i = full.clamped_intensity(DVec2::new(x, 0.0));
        assert!(
            i < 1e-3 * with_depth.clamped_intensity(x5),
            "ξ_x = {x}: {i}"
        );
    }
}

/// Babinet's principle: an annular opening in a screen and the complementary annular sheet
/// diffract the same pattern outside the central lobe (their edge fields are exact negatives,
/// up to the screen's far outer boundary at 8σ).
#[test]
fn complementary_screens_give_the_same_pattern() {
    let c = v(22.0, 0.0);
    let (outer, inner) = (ngon(c, 16.0, 128), ngon(c, 8.0, 128));
    let mut screen = square_minus_hole(&outer, c);
    screen.extend(fan(&inner));
    // square_minus_hole splits each outer edge in two; the annulus does the same so both
    // screens carry the same piecewise-linear beam on their common edges.
    let mut annulus = Vec::new();
    for i in 0..128 {
        let j = (i + 1) % 128;
        let mid = (outer[i] + outer[j]) * 0.5;
        annulus.push([inner[i], outer[i], mid]);
        annulus.push([inner[i], mid, outer[j]]);
        annulus.push([inner[i], outer[j], inner[j]]);
    }
    let a = lobe(&sheet(&screen, flat), params());
    let b = FsdLobe::new(Aperture::build(frame(), params(), &sheet(&annulus, flat)).unwrap());
    let mut worst: f64 = 0.0;
    for xi in directions(&[3.0, 6.0, 12.0, 20.0], 12) {
        let (ia, ib) = (a.clamped_intensity(xi), b.clamped_intensity(xi));
        worst = worst.max((ia - ib).abs() / ia.max(ib));
    }
    println!("Babinet: worst relative difference {worst:.2e}");
    assert!(worst < 1e-9, "{worst}");
    // The obstacle powers differ (one intercepts the beam's centre, the other a ring).
    assert!(a.aperture().obstacle_power > 2.0 * b.aperture().obstacle_power);
}

/// A non-planar aperture (cf. FSD Fig. 9): a sheet folded along the line through the hit,
/// flat for s < 0 and tilted by 30° for s > 0, with a slit 15–25λ out on the tilted side. The
/// fold is an interior edge between front-facing triangles of different slope; babinet keeps it
/// as an edge pair so the depth phase stays exact per triangle.
#[test]
fn folded_sheet_matches_exact_scalar_integral() {
    let beta = 30f64.to_radians();
    let m = MESH_HALF / beta.cos();
    let mut tris = rect(-MESH_HALF, 0.0, -MESH_HALF, MESH_HALF);
    tris.extend(rect(0.0, 15.0, -MESH_HALF, MESH_HALF));
    tris.extend(rect(25.0, m, -MESH_HALF, MESH_HALF));
    let folded = |p: DVec2| {
        if p.x < 0.0 {
            DVec3::new(p.x, p.y, 0.0)
        } else {
            DVec3::new(p.x * beta.cos(), p.y, p.x * beta.sin())
        }
    };
    let brute = BruteSheet {
        tilt: 0.0,
        tilt_pos: beta,
        rows: |_t| minus_slit(15.0, 25.0),
        breaks: vec![],
    };
    let mut xis = in_tilt_plane();
    xis.extend(directions(&[5.0, 9.0, 15.0], 8));
    let reference: Vec<f64> = brute.fields(&xis).iter().map(|c| c.norm_sqr()).collect();
    let l = lobe(&sheet(&tris, folded), params());
    assert!(
        l.aperture().edges.iter().any(|e| e.fold),
        "the fold is detected"
    );
    let with_folds: Vec<f64> = xis.iter().map(|x| l.clamped_intensity(*x)).collect();
    // The same aperture without its fold pairs: what per-triangle depth alone would give.
    let mut ap = l.aperture().clone();
    ap.edges.retain(|e| !e.fold);
    let no_folds = FsdLobe::new(ap);
    let without: Vec<f64> = xis.iter().map(|x| no_folds.clamped_intensity(*x)).collect();
    let (ea, eb) = (
        rel_l1(&with_folds, &reference),
        rel_l1(&without, &reference),
    );
    println!("folded sheet: relative L1 with fold edges {ea:.4}, without {eb:.4}");
    assert!(ea < 0.03, "with folds: {ea}");
}
