//! P_Ā (FSD Eq. 31) and ψ̄(0) (FSD Eq. 34) from the boundary integrals of `optics::fsd::power`
//! against brute-force adaptive quadrature of the exact Gaussian over every front-facing
//! triangle: the validation apertures, a tilted and a folded sheet, a closed rotated cube (back
//! faces culled), a sheet folded back over itself (overlapping projections), region cuts.

mod fsd_common;
use babinet::optics::fsd::{Aperture, ApertureParams, CandidateTriangle, ScreenFrame};
use fsd_common::*;
use glam::{DMat3, DVec2, DVec3};
use std::f64::consts::PI;

/// Radon's 7-point degree-5 rule on a triangle (barycentric points, weights summing to 1).
fn radon7(q: [DVec2; 3], f: &impl Fn(DVec2) -> f64) -> f64 {
    let r = 15f64.sqrt();
    let (a, wa) = ((6.0 - r) / 21.0, (155.0 - r) / 1200.0);
    let (b, wb) = ((6.0 + r) / 21.0, (155.0 + r) / 1200.0);
    let at = |l: [f64; 3]| f(q[0] * l[0] + q[1] * l[1] + q[2] * l[2]);
    let mut s = 0.225 * at([1.0 / 3.0; 3]);
    for (c, w) in [(a, wa), (b, wb)] {
        let o = 1.0 - 2.0 * c;
        s += w * (at([o, c, c]) + at([c, o, c]) + at([c, c, o]));
    }
    s * 0.5 * (q[1] - q[0]).perp_dot(q[2] - q[0]).abs()
}

fn dist_to_origin(q: [DVec2; 3]) -> f64 {
    (0..3)
        .map(|i| {
            let (a, b) = (q[i], q[(i + 1) % 3]);
            let e = b - a;
            (a + e * (-a.dot(e) / e.length_squared()).clamp(0.0, 1.0)).length()
        })
        .fold(f64::INFINITY, f64::min)
}

/// ∫_T f by 1 → 4 midpoint subdivision until the rule changes by ≤ `tol` (and pieces ≤ s).
fn adaptive(q: [DVec2; 3], f: &impl Fn(DVec2) -> f64, s: f64, tol: f64, depth: u32) -> f64 {
    let inside = {
        let o = (q[1] - q[0]).perp_dot(q[2] - q[0]).signum();
        (0..3).all(|i| o * (q[(i + 1) % 3] - q[i]).perp_dot(-q[i]) >= 0.0)
    };
    // e^{−81} of the peak beyond 9s: far below the tolerances here.
    if !inside && dist_to_origin(q) > 9.0 * s {
        return 0.0;
    }
    let m = [
        (q[0] + q[1]) * 0.5,
        (q[1] + q[2]) * 0.5,
        (q[2] + q[0]) * 0.5,
    ];
    let kids = [
        [q[0], m[0], m[2]],
        [m[0], q[1], m[1]],
        [m[2], m[1], q[2]],
        [m[0], m[1], m[2]],
    ];
    let whole = radon7(q, f);
    let parts: f64 = kids.iter().map(|k| radon7(*k, f)).sum();
    let h = (0..3)
        .map(|i| q[i].distance(q[(i + 1) % 3]))
        .fold(0.0, f64::max);
    if depth >= 14 || (h <= s && (parts - whole).abs() <= tol) {
        return parts;
    }
    kids.iter()
        .map(|k| adaptive(*k, f, s, tol / 4.0, depth + 1))
        .sum()
}

/// (∫|φ|², ∫φ) over the front-facing projected triangles (the rule of Aperture::build).
fn brute(frame: &ScreenFrame, p: &ApertureParams, tris: &[CandidateTriangle]) -> (f64, f64) {
    let s2 = p.beam_sigma * p.beam_sigma;
    let power = |q: DVec2| (-q.length_squared() / s2).exp();
    let amp = |q: DVec2| (-q.length_squared() / (2.0 * s2)).exp();
    let (mut pw, mut am) = (0.0, 0.0);
    for t in tris {
        let v = t.vertices;
        let n = (v[1] - v[0]).cross(v[2] - v[0]);
        let facing = n.dot(frame.z);
        if facing.abs() <= 1e-9 * (v[1] - v[0]).length() * (v[2] - v[0]).length()
            || (facing > 0.0 && !t.two_sided)
        {
            continue;
        }
        let q = v.map(|x| frame.project(x).0);
        pw += adaptive(q, &power, p.beam_sigma, 1e-9 * s2, 0);
        am += adaptive(q, &amp, p.beam_sigma, 1e-9 * s2, 0);
    }
    (pw, am)
}

fn check(name: &str, frame: ScreenFrame, tris: &[CandidateTriangle]) {
    let p = params();
    let ap = Aperture::build(frame, p, tris).expect("aperture has edges");
    let (pw, am) = brute(&frame, &p, tris);
    let integral = ap.field_at_zero * 2.0 * PI / p.wavenumber();
    let (ep, ea) = (ap.obstacle_power / pw - 1.0, integral / am - 1.0);
    println!(
        "{name}: P_Ā {:.9} vs {pw:.9} ({ep:+.2e}); ∫φ {integral:.9} vs {am:.9} ({ea:+.2e})",
        ap.obstacle_power
    );
    assert!(ep.abs() < 1e-6 && ea.abs() < 1e-6, "{name}");
}

fn rot(a: f64, b: f64) -> DMat3 {
    DMat3::from_rotation_y(a.to_radians()) * DMat3::from_rotation_x(b.to_radians())
}

#[test]
fn validation_apertures() {
    let m = MESH_HALF;
    let mut single = rect(-m, 5.0, -m, m);
    single.extend(rect(15.0, m, -m, m));
    let mut double = rect(-m, -12.0, -m, m);
    double.extend(rect(-4.0, 4.0, -m, m));
    double.extend(rect(12.0, m, -m, m));
    let square = square_minus_hole(
        &[v(5.0, -10.0), v(25.0, -10.0), v(25.0, 10.0), v(5.0, 10.0)],
        v(15.0, 0.0),
    );
    let triangle = square_minus_hole(&ngon(v(16.0, 0.0), 11.0, 3), v(16.0, 0.0));
    let c = v(22.0, 0.0);
    let mut ring = square_minus_hole(&ngon(c, 16.0, 128), c);
    ring.extend(fan(&ngon(c, 8.0, 128)));
    let c = v(3.6, 0.0);
    let gon = square_minus_hole(&ngon(c, 15.0, 64), c);
    for (name, t) in [
        ("single slit", single),
        ("double slit", double),
        ("square hole", square),
        ("triangle hole", triangle),
        ("ring", ring),
        ("64-gon hole", gon),
    ] {
        check(name, frame(), &sheet(&t, flat));
    }
}

#[test]
fn tilted_and_folded_sheets() {
    let beta = 30f64.to_radians();
    let m = MESH_HALF;
    let mut tris = rect(-m, 15.0, -m, m);
    tris.extend(rect(25.0, m, -m, m));
    let tilted = |p: DVec2| DVec3::new(p.x * beta.cos(), p.y, p.x * beta.sin());
    check("tilted slit", frame(), &sheet(&tris, tilted));
    let mut tris = rect(-m, 0.0, -m, m);
    tris.extend(rect(0.0, 15.0, -m, m));
    tris.extend(rect(25.0, m / beta.cos(), -m, m));
    let folded = |p: DVec2| {
        if p.x < 0.0 {
            DVec3::new(p.x, p.y, 0.0)
        } else {
            DVec3::new(p.x * beta.cos(), p.y, p.x * beta.sin())
        }
    };
    check("folded sheet", frame(), &sheet(&tris, folded));
}

/// A sheet folded back over itself (a Z-fold): the projected triangles overlap and the fold
/// edge is used by two triangles on the same side. Aperture::build sums the triangles like the
/// per-triangle rule (the overlap counts twice), from the boundary alone.
#[test]
fn overlapping_projection_is_summed_per_triangle() {
    let mut tris = Vec::new();
    for (x0, x1, z0, z1) in [(-40.0, 10.0, 0.0, 0.0), (10.0, -20.0, 0.0, 6.0)] {
        let p = |x: f64, y: f64, z: f64| DVec3::new(x, y, z);
        let c = [
            p(x0, -30.0, z0),
            p(x1, -30.0, z1),
            p(x1, 30.0, z1),
            p(x0, 30.0, z0),
        ];
        for t in [[c[0], c[1], c[2]], [c[0], c[2], c[3]]] {
            tris.push(CandidateTriangle::new(t, true));
        }
    }
    check("Z-fold", frame(), &tris);
    // Two separate sheets one behind the other (no shared edge, overlapping projections).
    let mut two = sheet(&rect(-30.0, 20.0, -25.0, 25.0), flat);
    two.extend(sheet(&rect(-10.0, 40.0, -5.0, 45.0), |p| {
        DVec3::new(p.x, p.y, 9.0)
    }));
    check("stacked sheets", frame(), &two);
}

/// A closed cube (back faces culled), rotated; the hit frame sits on its front.
#[test]
fn closed_rotated_cube() {
    let faces: [[[f64; 3]; 4]; 6] = [
        [[1., -1., -1.], [1., 1., -1.], [1., 1., 1.], [1., -1., 1.]],
        [
            [-1., -1., -1.],
            [-1., -1., 1.],
            [-1., 1., 1.],
            [-1., 1., -1.],
        ],
        [[-1., 1., -1.], [-1., 1., 1.], [1., 1., 1.], [1., 1., -1.]],
        [
            [-1., -1., -1.],
            [1., -1., -1.],
            [1., -1., 1.],
            [-1., -1., 1.],
        ],
        [[-1., -1., 1.], [1., -1., 1.], [1., 1., 1.], [-1., 1., 1.]],
        [
            [-1., -1., -1.],
            [-1., 1., -1.],
            [1., 1., -1.],
            [1., -1., -1.],
        ],
    ];
    for (center, half, r) in [
        (DVec3::new(3.0, -2.0, 40.0), 15.0, rot(25.0, 35.0)),
        (DVec3::new(-20.0, 10.0, 60.0), 40.0, rot(-10.0, 50.0)),
    ] {
        let mut tris = Vec::new();
        for f in faces {
            let p = f.map(|x| center + r * (half * DVec3::from_array(x)));
            for t in [[p[0], p[1], p[2]], [p[0], p[2], p[3]]] {
                tris.push(CandidateTriangle::new(t, false));
            }
        }
        check("cube", frame(), &tris);
    }
}

/// Region cuts (`rim`) are no diffracting edges but still bound the triangles' area.
#[test]
fn region_cuts_bound_the_area() {
    let mut tris = sheet(&rect(-60.0, 5.0, -60.0, 60.0), flat);
    for t in &mut tris {
        for i in 0..3 {
            let (a, b) = (t.vertices[i], t.vertices[(i + 1) % 3]);
            t.rim[i] = a.x == b.x && a.x < 0.0 || (a.y == b.y && a.y.abs() == 60.0);
        }
    }
    let ap = Aperture::build(frame(), params(), &tris).unwrap();
    assert!(ap.edges.iter().all(|e| (e.mid.x - 5.0).abs() < 1e-9));
    check("cut sheet", frame(), &tris);
}
