//! A closed (thick) mesh: a rotated cube, back faces culled, against the exact scalar integral
//! over its front faces with the depth phase. Its silhouette edges come from different faces at
//! different depths and the visible faces meet at folds: the general non-planar case.

mod fsd_common;
use babinet::optics::fsd::{Aperture, CandidateTriangle, Complex, FsdLobe, ScreenFrame};
use fsd_common::*;
use glam::{DMat3, DVec2, DVec3};
use std::f64::consts::PI;

/// Unit cube faces, counter-clockwise seen from outside (outward normals).
const FACES: [[[f64; 3]; 4]; 6] = [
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

fn cube(center: DVec3, half: f64, rot: DMat3) -> Vec<CandidateTriangle> {
    let mut out = Vec::new();
    for f in FACES {
        let p = f.map(|v| center + rot * (half * DVec3::from_array(v)));
        for t in [[p[0], p[1], p[2]], [p[0], p[2], p[3]]] {
            out.push(CandidateTriangle {
                vertices: t,
                two_sided: false,
                rim: [false; 3],
            });
        }
    }
    out
}

/// First hit of the ray o + t ẑ (Möller–Trumbore).
fn hit(tris: &[CandidateTriangle], o: DVec3) -> DVec3 {
    let d = DVec3::Z;
    let mut best = f64::INFINITY;
    for t in tris {
        let [a, b, c] = t.vertices;
        let (e1, e2) = (b - a, c - a);
        let p = d.cross(e2);
        let det = e1.dot(p);
        if det.abs() < 1e-12 {
            continue;
        }
        let s = o - a;
        let u = s.dot(p) / det;
        let q = s.cross(e1);
        let v = d.dot(q) / det;
        let tt = e2.dot(q) / det;
        if u >= 0.0 && v >= 0.0 && u + v <= 1.0 && tt > 0.0 {
            best = best.min(tt);
        }
    }
    o + best * d
}

/// Degree-5 7-point rule on the reference triangle (Dunavant 1985): (barycentrics, weight).
fn dunavant7() -> [([f64; 3], f64); 7] {
    let (a1, b1, w1) = (
        0.059_715_871_789_770,
        0.470_142_064_105_115,
        0.132_394_152_788_506,
    );
    let (a2, b2, w2) = (
        0.797_426_985_353_087,
        0.101_286_507_323_456,
        0.125_939_180_544_827,
    );
    [
        ([1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0], 0.225),
        ([a1, b1, b1], w1),
        ([b1, a1, b1], w1),
        ([b1, b1, a1], w1),
        ([a2, b2, b2], w2),
        ([b2, a2, b2], w2),
        ([b2, b2, a2], w2),
    ]
}

/// ψ̄(ξ) = (k/2π) Σ_front ∫_{T⊥} φ(q) e^{ikz(1−cosθ)} e^{−ikξ·q} d²q, each front face split into
/// sub-triangles of edge ≤ 0.4λ with the 7-point rule.
fn brute(frame: &ScreenFrame, tris: &[CandidateTriangle], xis: &[DVec2]) -> Vec<Complex> {
    let k = 2.0 * PI / LAMBDA;
    let rule = dunavant7();
    let omc: Vec<f64> = xis
        .iter()
        .map(|x| 1.0 - (1.0 - x.length_squared()).sqrt())
        .collect();
    let mut acc = vec![Complex::ZERO; xis.len()];
    for t in tris {
        let n = (t.vertices[1] - t.vertices[0]).cross(t.vertices[2] - t.vertices[0]);
        if n.dot(frame.z) >= 0.0 {
            continue; // back-facing or edge-on
        }
        let p: Vec<(DVec2, f64)> = t.vertices.iter().map(|v| frame.project(*v)).collect();
        let longest = (0..3)
            .map(|i| t.vertices[i].distance(t.vertices[(i + 1) % 3]))
            .fold(0.0, f64::max);
        let m = (longest / 0.4).ceil() as usize;
        let (q0, q1, q2) = (p[0].0, p[1].0, p[2].0);
        let (z0, z1, z2) = (p[0].1, p[1].1, p[2].1);
        let area = 0.5 * (q1 - q0).perp_dot(q2 - q0).abs() / (m * m) as f64;
        // Sub-triangles of the m×m barycentric grid (upright and inverted).
        for i in 0..m {
            for j in 0..m - i {
                let mut subs = vec![[(i, j), (i + 1, j), (i, j + 1)]];
                if i + j + 1 < m {
                    subs.push([(i + 1, j), (i + 1, j + 1), (i, j + 1)]);
                }
                for s in subs {
                    let bary = s.map(|(a, b)| (a as f64 / m as f64, b as f64 / m as f64));
                    for (l, w) in rule {
                        let u = l[0] * bary[0].0 + l[1] * bary[1].0 + l[2] * bary[2].0;
                        let v = l[0] * bary[0].1 + l[1] * bary[1].1 + l[2] * bary[2].1;
                        let q = q0 + u * (q1 - q0) + v * (q2 - q0);
                        let z = z0 + u * (z1 - z0) + v * (z2 - z0);
                        let amp = (-q.length_squared() / (2.0 * SIGMA * SIGMA)).exp() * w * area;
                        for (a, (xi, o)) in acc.iter_mut().zip(xis.iter().zip(&omc)) {
                            *a += Complex::cis(k * (z * o - xi.dot(q))).scale(amp);
                        }
                    }
                }
            }
        }
    }
    acc.iter().map(|a| a.scale(k / (2.0 * PI))).collect()
}

#[test]
fn rotated_cube_matches_exact_scalar_integral() {
    let rot =
        DMat3::from_rotation_x(25f64.to_radians()) * DMat3::from_rotation_y(35f64.to_radians());
    let tris = cube(DVec3::new(-9.0, 4.0, 60.0), 15.0, rot);
    let o = hit(&tris, DVec3::new(0.0, 0.0, -1e3));
    assert!(o.z.is_finite(), "the axis hits the cube");
    let frame = ScreenFrame::new(o, DVec3::Z, DVec3::Y);
    let lobe = FsdLobe::new(Aperture::build(frame, params(), &tris).expect("silhouette in reach"));
    let folds = lobe.aperture().edges.iter().filter(|e| e.fold).count();
    let xis = directions(&[5.0, 9.0, 15.0, 22.0], 10);
    let reference: Vec<f64> = brute(&frame, &tris, &xis)
        .iter()
        .map(|c| c.norm_sqr())
        .collect();
    let closed: Vec<f64> = xis.iter().map(|x| lobe.clamped_intensity(*x)).collect();
    let err = rel_l1(&closed, &reference);
    println!(
        "rotated cube: relative L1 {err:.4}, {} edges ({folds} fold sides)",
        lobe.aperture().edges.len()
    );
    assert!(folds > 0);
    assert!(err < 0.03, "{err}");
    // The paper's uniform rule (edges ≤ σ, no PL bisection) errs where edges cross the beam.
    let mut uniform = params();
    uniform.pl_tolerance = 0.0;
    let lu = FsdLobe::new(Aperture::build(frame, uniform, &tris).unwrap());
    let u: Vec<f64> = xis.iter().map(|x| lu.clamped_intensity(*x)).collect();
    let err_u = rel_l1(&u, &reference);
    println!("rotated cube, uniform edges ≤ σ: relative L1 {err_u:.4}");
    assert!(err_u > 2.0 * err);
    // Outward normals: every silhouette edge's m̂ points away from the projected cube centre.
    let (c, _) = frame.project(DVec3::new(-9.0, 4.0, 60.0));
    for e in lobe.aperture().edges.iter().filter(|e| !e.fold) {
        assert!(e.normal.dot(e.mid - c) > 0.0);
    }
}
