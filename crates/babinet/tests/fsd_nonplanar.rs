//! The two apertures of issue 3 that are neither flat nor thin, against the exact scalar
//! Fraunhofer integral (FSD Eq. 21 with the exact Gaussian beam and the depth phase
//! e^{ikz(1−cos θ)}): the non-planar double slit of FSD Fig. 9 (left slit slanted by −30° and
//! moved 45λ forward, the wall between the slits at 60°), and a thick double slit made of closed
//! boxes lit at 20° incidence, where the slits' side walls face the light.
//!
//! Both screens are extruded along y, so the reference factorises exactly: the y integral of the
//! Gaussian is closed-form, the profile integral is 1-D Gauss–Legendre over each visible face.

mod fsd_common;
use babinet::optics::fsd::{Aperture, CandidateTriangle, Complex, FsdLobe, ScreenFrame};
use fsd_common::*;
use glam::{DVec2, DVec3};
use std::f64::consts::PI;

/// Relative L1 bound. The reference is converged far below it (Gauss–Legendre panels of 2.5λ,
/// the y factor exact); what remains is the closed form's piecewise-linear beam and the Eq. 22
/// approximation, measured at 0.2–0.4 % here, the few percent the issue allows being 3 %.
const TOLERANCE: f64 = 0.01;

/// A face of an extruded screen: the segment p0 → p1 in the world x–z plane (y = 0), extruded over
/// |y| ≤ MESH_HALF.
#[derive(Clone, Copy)]
struct Face {
    p0: DVec2,
    p1: DVec2,
}

fn xz(p: DVec2, y: f64) -> DVec3 {
    DVec3::new(p.x, y, p.y)
}

/// Two triangles per face (open sheets: `two_sided`, so the winding does not matter).
fn triangles(faces: &[Face], two_sided: bool) -> Vec<CandidateTriangle> {
    let h = MESH_HALF;
    faces
        .iter()
        .flat_map(|f| {
            let (a, b, c, d) = (xz(f.p0, -h), xz(f.p1, -h), xz(f.p1, h), xz(f.p0, h));
            [
                CandidateTriangle::new([a, c, b], two_sided),
                CandidateTriangle::new([a, d, c], two_sided),
            ]
        })
        .collect()
}

/// ψ(ξ) = (k/2π) ∫ φ(q) e^{ikz(1−cosθ)} e^{−ikξ·q} d²q over the projections of `faces` (each
/// face visible and not overlapping another in projection), in `frame`.
fn exact_field(frame: &ScreenFrame, faces: &[Face], xi: DVec2) -> Complex {
    let k = 2.0 * PI / LAMBDA;
    let one_minus_cos = 1.0 - (1.0 - xi.length_squared()).sqrt();
    // ∫ e^{−y²/2σ²} e^{−ikξ_y y} dy over ℝ (the screen's ±8σ edge is e^{−32} away).
    let y_factor = SIGMA * (2.0 * PI).sqrt() * (-(k * SIGMA * xi.y).powi(2) / 2.0).exp();
    let mut x_sum = Complex::ZERO;
    let mut pts = Vec::new();
    for f in faces {
        let (q0, z0) = frame.project(xz(f.p0, 0.0));
        let (q1, z1) = frame.project(xz(f.p1, 0.0));
        let (mut a, mut b) = (q0.x, q1.x);
        let slope = (z1 - z0) / (b - a);
        let depth = |x: f64| z0 + slope * (x - q0.x);
        if a > b {
            std::mem::swap(&mut a, &mut b);
        }
        pts.clear();
        nodes(a.max(-QUAD_HALF), b.min(QUAD_HALF), &mut pts);
        for &(x, w) in &pts {
            let amp = (-x * x / (2.0 * SIGMA * SIGMA)).exp() * w;
            x_sum += Complex::cis(k * (depth(x) * one_minus_cos - xi.x * x)).scale(amp);
        }
    }
    x_sum.scale(k / (2.0 * PI) * y_factor)
}

/// Directions in the x–z plane (where the fringes are) and a few off it, 5°–25° off the axis.
fn pattern_directions() -> Vec<DVec2> {
    let mut xis: Vec<DVec2> = (5..=25)
        .flat_map(|d| {
            let s = (d as f64).to_radians().sin();
            [DVec2::new(s, 0.0), DVec2::new(-s, 0.0)]
        })
        .collect();
    // Slightly out of the fringe plane (azimuth ±4° around ±x̂), where the y factor matters.
    for theta in [7.0f64, 12.0, 18.0] {
        for phi in [4.0f64, -4.0, 176.0, 184.0] {
            xis.push(theta.to_radians().sin() * DVec2::from_angle(phi.to_radians()));
        }
    }
    xis
}

fn compare(
    frame: ScreenFrame,
    tris: &[CandidateTriangle],
    faces: &[Face],
    name: &str,
) -> (f64, Vec<f64>) {
    let lobe = FsdLobe::new(Aperture::build(frame, params(), tris).expect("edges in reach"));
    let xis = pattern_directions();
    let reference: Vec<f64> = xis
        .iter()
        .map(|x| exact_field(&frame, faces, *x).norm_sqr())
        .collect();
    let ours: Vec<f64> = xis.iter().map(|x| lobe.clamped_intensity(*x)).collect();
    let err = rel_l1(&ours, &reference);
    if std::env::var("FSD_DEBUG").is_ok() {
        for ((x, a), b) in xis.iter().zip(&ours).zip(&reference) {
            println!(
                "  ξ=({:+.3},{:+.4}) ours {a:.4e} ref {b:.4e} ratio {:.3}",
                x.x,
                x.y,
                a / b
            );
        }
    }
    println!(
        "{name}: relative L1 {err:.4} over {} directions, {} edges",
        xis.len(),
        lobe.aperture().edges.len()
    );
    (err, ours)
}

/// FSD Fig. 9: the right slit (8λ wide, 8…16λ) in the plane z = 0; the middle wall from (8, 0)
/// up to the left at 60° to the x axis, 45λ forward; the left slit, 8λ wide in its own plane,
/// and the left screen slanted by −30° from there.
#[test]
fn fig9_non_planar_double_slit_matches_exact_integral() {
    let width = 8.0;
    let w_end = DVec2::new(8.0 - 45.0 / 60f64.to_radians().tan(), 45.0);
    let slant = DVec2::new(-(30f64.to_radians().cos()), 30f64.to_radians().sin());
    let left_slit_end = w_end + slant * width;
    let far_left = w_end + slant * ((MESH_HALF + w_end.x.abs()) / slant.x.abs());
    let faces = [
        Face {
            p0: DVec2::new(16.0, 0.0),
            p1: DVec2::new(MESH_HALF, 0.0),
        },
        Face {
            p0: w_end,
            p1: DVec2::new(8.0, 0.0),
        },
        Face {
            p0: far_left,
            p1: left_slit_end,
        },
    ];
    // The hit: the middle of the slanted wall, light along +z.
    let o = 0.5 * (w_end + DVec2::new(8.0, 0.0));
    let frame = ScreenFrame::new(xz(o, 0.0), DVec3::Z, DVec3::Y);
    let (err, non_planar) = compare(
        frame,
        &triangles(&faces, true),
        &faces,
        "Fig. 9 non-planar double slit",
    );
    assert!(err < TOLERANCE, "{err}");

    // The planar double slit with the same slits gives a clearly different pattern (the
    // fringes shift), so the agreement above is not the flat answer in disguise.
    let flat_faces = [
        Face {
            p0: DVec2::new(16.0, 0.0),
            p1: DVec2::new(MESH_HALF, 0.0),
        },
        Face {
            p0: DVec2::new(-8.0, 0.0),
            p1: DVec2::new(8.0, 0.0),
        },
        Face {
            p0: DVec2::new(-MESH_HALF, 0.0),
            p1: DVec2::new(-16.0, 0.0),
        },
    ];
    let flat_frame = ScreenFrame::new(DVec3::ZERO, DVec3::Z, DVec3::Y);
    let (_, flat) = compare(
        flat_frame,
        &triangles(&flat_faces, true),
        &flat_faces,
        "planar double slit",
    );
    let diff = rel_l1(&flat, &non_planar);
    assert!(diff > 0.2, "non-planar vs planar differ by only {diff}");
}

/// Closed boxes (6λ thick, front at z = 0) forming 8λ slits at −16…−8λ and 8…16λ, lit at 20°
/// in the x–z plane: the front faces and the slits' left side walls (normal −x) face the light.
#[test]
fn thick_closed_double_slit_at_oblique_incidence() {
    let t = 6.0;
    let blocks = [(-MESH_HALF, -16.0), (-8.0, 8.0), (16.0, MESH_HALF)];
    let h = MESH_HALF;
    let mut tris = Vec::new();
    for &(x0, x1) in &blocks {
        // Closed box [x0, x1] × [−h, h] × [0, t], outward normals (counter-clockwise outside).
        let c = |x: f64, y: f64, z: f64| DVec3::new(x, y, z);
        let quads = [
            [c(x0, -h, 0.0), c(x0, h, 0.0), c(x1, h, 0.0), c(x1, -h, 0.0)], // front, −z
            [c(x0, -h, t), c(x1, -h, t), c(x1, h, t), c(x0, h, t)],         // back, +z
            [c(x0, -h, 0.0), c(x0, -h, t), c(x0, h, t), c(x0, h, 0.0)],     // −x
            [c(x1, -h, 0.0), c(x1, h, 0.0), c(x1, h, t), c(x1, -h, t)],     // +x
            [c(x0, -h, 0.0), c(x1, -h, 0.0), c(x1, -h, t), c(x0, -h, t)],   // −y
            [c(x0, h, 0.0), c(x0, h, t), c(x1, h, t), c(x1, h, 0.0)],       // +y
        ];
        for q in quads {
            tris.push(CandidateTriangle::new([q[0], q[1], q[2]], false));
            tris.push(CandidateTriangle::new([q[0], q[2], q[3]], false));
        }
    }
    let alpha = 20f64.to_radians();
    let dir = DVec3::new(alpha.sin(), 0.0, alpha.cos());
    let frame = ScreenFrame::new(DVec3::ZERO, dir, DVec3::Y);
    // Visible: every front face, and the −x walls at x = −8 and x = 16 (inside the slits).
    let faces = [
        Face {
            p0: DVec2::new(-MESH_HALF, 0.0),
            p1: DVec2::new(-16.0, 0.0),
        },
        Face {
            p0: DVec2::new(-8.0, 0.0),
            p1: DVec2::new(8.0, 0.0),
        },
        Face {
            p0: DVec2::new(16.0, 0.0),
            p1: DVec2::new(MESH_HALF, 0.0),
        },
        Face {
            p0: DVec2::new(-8.0, 0.0),
            p1: DVec2::new(-8.0, t),
        },
        Face {
            p0: DVec2::new(16.0, 0.0),
            p1: DVec2::new(16.0, t),
        },
    ];
    let (err, thick) = compare(frame, &tris, &faces, "thick double slit at 20°");
    assert!(err < TOLERANCE, "{err}");
    // A zero-thickness screen at the same incidence differs: the walls narrow the slits.
    let thin = [faces[0], faces[1], faces[2]];
    let (_, thin_pattern) = compare(
        frame,
        &triangles(&thin, true),
        &thin,
        "thin double slit at 20°",
    );
    let diff = rel_l1(&thin_pattern, &thick);
    assert!(diff > 0.1, "thick vs thin differ by only {diff}");
}
