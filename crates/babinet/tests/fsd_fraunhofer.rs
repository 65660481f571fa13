//! The closed-form FSD lobe (edge sum of FSD Eq. 23 with babinet's beam-scale central-lobe
//! removal) against brute-force quadrature of the Fraunhofer obstacle integral (Eq. 21 with the
//! exact Gaussian beam) outside the central lobe.
//!
//! Tolerance 3 % in relative L1 over directions from 4°–5° to 25°: Eq. 22 drops ∫∇φ·ξ/ξ², a
//! relative amplitude error O(1/(kσ|ξ|)) ≈ 7 % at 5° for σ = 25λ (design.md measured 2–3 % on
//! a double slit); babinet's beam-gradient correction (docs/fsd.md §4) leaves
//! O(1/(kσ|ξ|)²) ≈ 0.5 %, plus the piecewise-linear beam along edges ≤ σ (O(h²/σ²) in amplitude,
//! mostly radiated off the main fringes) and ~10⁻³ of quadrature error. Measured: 0.6–1.1 %.

mod fsd_common;
use fsd_common::*;
use glam::DVec2;

const THETAS: [f64; 4] = [5.0, 9.0, 15.0, 22.0];

fn compare<F: Fn(f64) -> Vec<(f64, f64)>>(
    name: &str,
    tris: &[Tri2],
    brute: BruteSheet<F>,
    tol: f64,
) {
    compare_at(name, tris, brute, &directions(&THETAS, 10), params(), tol);
}

/// Directions across slits along ŷ: ξ = (±sin θ, 0) for θ from 4° to 25° (FSD Fig. 4's cut).
fn across_slits() -> Vec<DVec2> {
    (0..44)
        .map(|i| {
            let t = (4.0 + 0.5 * (i / 2) as f64).to_radians().sin();
            DVec2::new(if i % 2 == 0 { t } else { -t }, 0.0)
        })
        .collect()
}

fn compare_at<F: Fn(f64) -> Vec<(f64, f64)>>(
    name: &str,
    tris: &[Tri2],
    brute: BruteSheet<F>,
    xis: &[DVec2],
    params: babinet::optics::fsd::ApertureParams,
    tol: f64,
) -> f64 {
    let lobe = lobe(&sheet(tris, flat), params);
    let closed: Vec<f64> = xis.iter().map(|&x| lobe.clamped_intensity(x)).collect();
    let reference: Vec<f64> = brute.fields(xis).iter().map(|c| c.norm_sqr()).collect();
    let err = rel_l1(&closed, &reference);
    println!(
        "{name}: relative L1 = {err:.4} over {} directions, {} edges",
        xis.len(),
        lobe.aperture().edges.len()
    );
    assert!(err < tol, "{name}: relative L1 error {err}");
    err
}

fn minus(a: f64, b: f64, holes: &[(f64, f64)]) -> Vec<(f64, f64)> {
    // [a, b] minus sorted disjoint holes.
    let mut out = Vec::new();
    let mut x = a;
    for &(h0, h1) in holes {
        if h1 <= x || h0 >= b {
            continue;
        }
        if h0 > x {
            out.push((x, h0));
        }
        x = x.max(h1);
    }
    if x < b {
        out.push((x, b));
    }
    out
}

#[test]
fn single_slit() {
    let m = MESH_HALF;
    let mut tris = rect(-m, 5.0, -m, m);
    tris.extend(rect(15.0, m, -m, m));
    let rows = |_t| minus(-1e9, 1e9, &[(5.0, 15.0)]);
    compare_at(
        "single slit",
        &tris,
        BruteSheet {
            tilt: 0.0,
            tilt_pos: 0.0,
            rows,
            breaks: vec![],
        },
        &across_slits(),
        params(),
        0.03,
    );
}

#[test]
fn double_slit() {
    let m = MESH_HALF;
    let mut tris = rect(-m, -12.0, -m, m);
    tris.extend(rect(-4.0, 4.0, -m, m));
    tris.extend(rect(12.0, m, -m, m));
    let holes = [(-12.0, -4.0), (4.0, 12.0)];
    let rows = move |_t| minus(-1e9, 1e9, &holes);
    compare_at(
        "double slit",
        &tris,
        BruteSheet {
            tilt: 0.0,
            tilt_pos: 0.0,
            rows,
            breaks: vec![],
        },
        &across_slits(),
        params(),
        0.03,
    );
}

/// Convergence as the tessellation is refined: off the slits' plane of incidence the true
/// intensity of a double slit is ~e^{−(kσξ_y)²} ≈ 0, and what the edge sum radiates there is
/// the piecewise-linear beam's error along the long slit edges: O(h²) in amplitude, O(h⁴) in
/// intensity. Measured relative to the in-plane pattern at the same polar angles.
#[test]
fn tessellation_refinement_converges() {
    let m = MESH_HALF;
    let mut tris = rect(-m, -12.0, -m, m);
    tris.extend(rect(-4.0, 4.0, -m, m));
    tris.extend(rect(12.0, m, -m, m));
    let holes = [(-12.0, -4.0), (4.0, 12.0)];
    let brute = BruteSheet {
        tilt: 0.0,
        tilt_pos: 0.0,
        rows: move |_t| minus(-1e9, 1e9, &holes),
        breaks: vec![],
    };
    let off = directions(&THETAS, 10);
    let in_plane: Vec<DVec2> = off.iter().map(|x| DVec2::new(x.length(), 0.0)).collect();
    let reference: Vec<f64> = brute.fields(&off).iter().map(|c| c.norm_sqr()).collect();
    let scale: f64 = brute.fields(&in_plane).iter().map(|c| c.norm_sqr()).sum();
    let mut errs = Vec::new();
    for div in [1.0, 2.0, 4.0] {
        let mut p = params();
        p.max_edge_length = SIGMA / div;
        p.pl_tolerance = 0.0; // uniform tessellation: the paper's rule and its refinements
        let l = lobe(&sheet(&tris, flat), p);
        let e: f64 = off
            .iter()
            .zip(&reference)
            .map(|(x, r)| (l.clamped_intensity(*x) - r).abs())
            .sum();
        errs.push(e / scale);
    }
    println!("off-plane error / in-plane intensity for edges ≤ σ, σ/2, σ/4: {errs:?}");
    // Measured 2.4e-4, 1.6e-5, 2.1e-6: ×15 then ×8 (the last step nears the quadrature floor).
    assert!(
        errs[0] / errs[1] > 8.0 && errs[1] / errs[2] > 4.0,
        "{errs:?}"
    );
    assert!(errs[0] < 1e-3, "{errs:?}");
}

#[test]
fn square_hole() {
    let hole = [v(5.0, -10.0), v(25.0, -10.0), v(25.0, 10.0), v(5.0, 10.0)];
    let tris = square_minus_hole(&hole, v(15.0, 0.0));
    let rows = |t: f64| {
        if t.abs() < 10.0 {
            minus(-1e9, 1e9, &[(5.0, 25.0)])
        } else {
            vec![(-1e9, 1e9)]
        }
    };
    compare(
        "square hole",
        &tris,
        BruteSheet {
            tilt: 0.0,
            tilt_pos: 0.0,
            rows,
            breaks: vec![-10.0, 10.0],
        },
        0.03,
    );
}

#[test]
fn triangle_hole() {
    let c = v(16.0, 0.0);
    let hole = ngon(c, 11.0, 3);
    let tris = square_minus_hole(&hole, c);
    let h = hole.clone();
    // Row t cuts the triangle in one interval: intersect the three half-planes.
    let rows = move |t: f64| {
        let (mut lo, mut hi) = (-1e9f64, 1e9f64);
        for i in 0..3 {
            let (a, b) = (h[i], h[(i + 1) % 3]);
            let e = b - a;
            // Inside: e.perp_dot(p − a) ≥ 0 for the counter-clockwise polygon; linear in s.
            let c0 = e.perp_dot(v(0.0, t) - a);
            let c1 = e.perp_dot(v(1.0, 0.0));
            if c1.abs() < 1e-15 {
                if c0 < 0.0 {
                    return vec![(-1e9, 1e9)];
                }
            } else if c1 > 0.0 {
                lo = lo.max(-c0 / c1);
            } else {
                hi = hi.min(-c0 / c1);
            }
        }
        if lo < hi {
            minus(-1e9, 1e9, &[(lo, hi)])
        } else {
            vec![(-1e9, 1e9)]
        }
    };
    let breaks = hole.iter().map(|p| p.y).collect();
    compare(
        "triangle hole",
        &tris,
        BruteSheet {
            tilt: 0.0,
            tilt_pos: 0.0,
            rows,
            breaks,
        },
        0.03,
    );
}

/// The paper's ring (Fig. 6b): an annular opening, each circle drawn with 128 edges.
#[test]
fn ring() {
    let c = v(22.0, 0.0);
    let (r1, r2) = (8.0, 16.0);
    let mut tris = square_minus_hole(&ngon(c, r2, 128), c);
    tris.extend(fan(&ngon(c, r1, 128)));
    let rows = move |t: f64| {
        let y = t - c.y;
        if y.abs() >= r2 {
            return vec![(-1e9, 1e9)];
        }
        let o = (r2 * r2 - y * y).sqrt();
        if y.abs() >= r1 {
            return minus(-1e9, 1e9, &[(c.x - o, c.x + o)]);
        }
        let i = (r1 * r1 - y * y).sqrt();
        minus(-1e9, 1e9, &[(c.x - o, c.x - i), (c.x + i, c.x + o)])
    };
    let breaks = vec![c.y - r2, c.y - r1, c.y + r1, c.y + r2];
    compare(
        "ring",
        &tris,
        BruteSheet {
            tilt: 0.0,
            tilt_pos: 0.0,
            rows,
            breaks,
        },
        0.03,
    );
}

/// design.md's short-edge case: a hole of radius 15λ drawn as a 64-gon (edges 1.5λ), hit 20λ
/// from its centre. The paper's per-edge removal keeps 10 % at 5°; babinet's keeps it all.
#[test]
fn polygonal_circle_keeps_its_pattern() {
    let c = v(20.0, 0.0);
    let tris = square_minus_hole(&ngon(c, 15.0, 64), c);
    let rows = move |t: f64| {
        let y = t - c.y;
        if y.abs() >= 15.0 {
            vec![(-1e9, 1e9)]
        } else {
            let o = (225.0 - y * y).sqrt();
            minus(-1e9, 1e9, &[(c.x - o, c.x + o)])
        }
    };
    let breaks = vec![c.y - 15.0, c.y + 15.0];
    compare(
        "64-gon hole",
        &tris,
        BruteSheet {
            tilt: 0.0,
            tilt_pos: 0.0,
            rows,
            breaks,
        },
        0.03,
    );
    // At 2°, still within the beam-scale removal's reach: (1 − χ_B) = 1 − e^{−(kσ sin 2°)²/6}.
    let lobe = lobe(&sheet(&tris, flat), params());
    let xi = DVec2::new(2f64.to_radians().sin(), 0.0);
    let kept = 1.0 - lobe.central_lobe_chi(xi);
    assert!(kept > 0.97, "kept {kept}");
}
