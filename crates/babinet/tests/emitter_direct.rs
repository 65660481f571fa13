//! Direct-illumination sampling of the emitters against closed-form irradiance, Mitsuba's spot
//! profile, and a χ² test of the area light's solid-angle density.

use babinet::emitters::{AreaEmitter, Emitter};
use babinet::geometry::{Transform, TriangleMesh};
use babinet::math::chi2::{Chi2Config, Chi2Test, PolarParam};
use babinet::spectrum::{SpectralMeasure, Spectrum};
use glam::{DVec2, DVec3, Vec3};
use std::f64::consts::PI;

const LAMBDA: f64 = 550e-9;
const M: SpectralMeasure = SpectralMeasure::Continuous;

fn mesh(positions: &[DVec3], indices: Vec<[u32; 3]>) -> TriangleMesh {
    TriangleMesh {
        positions: positions.iter().map(|p| p.as_vec3()).collect::<Vec<Vec3>>(),
        normals: None,
        uvs: None,
        indices,
    }
}

/// Regular `n`-gon of circumradius `a` at height `h`, wound so that its normal is −z (facing the
/// origin below it).
fn disk(a: f64, h: f64, n: usize) -> TriangleMesh {
    let mut p = vec![DVec3::new(0.0, 0.0, h)];
    for k in 0..n {
        let t = 2.0 * PI * k as f64 / n as f64;
        p.push(DVec3::new(a * t.cos(), a * t.sin(), h));
    }
    let idx = (0..n as u32)
        .map(|k| [0, 1 + (k + 1) % n as u32, 1 + k])
        .collect();
    mesh(&p, idx)
}

/// Axis-aligned rectangle [x0, x0+a] × [y0, y0+b] at height h, normal −z.
fn rectangle(x0: f64, y0: f64, a: f64, b: f64, h: f64) -> TriangleMesh {
    let p = [
        DVec3::new(x0, y0, h),
        DVec3::new(x0 + a, y0, h),
        DVec3::new(x0 + a, y0 + b, h),
        DVec3::new(x0, y0 + b, h),
    ];
    mesh(&p, vec![[0, 2, 1], [0, 3, 2]])
}

/// E = ∫ L cos θ dω estimated from `sample_direct` on a stratified grid, for a receiver at
/// `reference` with normal `n`.
fn irradiance_by_sampling(e: &Emitter, reference: DVec3, n: DVec3, grid: usize) -> f64 {
    let mut acc = 0.0;
    for i in 0..grid {
        for j in 0..grid {
            let u = DVec2::new(
                (i as f64 + 0.5) / grid as f64,
                (j as f64 + 0.5) / grid as f64,
            );
            if let Some(s) = e.sample_direct(reference, LAMBDA, M, u) {
                acc += s.value * s.wi.dot(n).max(0.0);
            }
        }
    }
    acc / (grid * grid) as f64
}

/// Möller–Trumbore ray/triangle distance.
fn hit(o: DVec3, d: DVec3, [a, b, c]: [DVec3; 3]) -> Option<f64> {
    let (e1, e2) = (b - a, c - a);
    let p = d.cross(e2);
    let det = e1.dot(p);
    if det.abs() < 1e-14 {
        return None;
    }
    let s = o - a;
    let u = s.dot(p) / det;
    let q = s.cross(e1);
    let v = d.dot(q) / det;
    let t = e2.dot(q) / det;
    (u >= 0.0 && v >= 0.0 && u + v <= 1.0 && t > 0.0).then_some(t)
}

#[test]
fn disk_light_irradiance_on_axis() {
    // E = π L a²/(h² + a²) on axis under a uniform disk (e.g. Modest, Radiative Heat Transfer,
    // view factor of a parallel coaxial disk). Reference adjusted for the inscribed n-gon by
    // using its area-equivalent radius (error O((2π/n)⁴) after that).
    let (l, a, h, n) = (3.0, 0.8, 1.3, 256);
    let a_eq = a * ((n as f64 / (2.0 * PI)) * (2.0 * PI / n as f64).sin()).sqrt();
    let reference = PI * l * a_eq * a_eq / (h * h + a_eq * a_eq);
    let e = Emitter::Area(AreaEmitter::new(0, &disk(a, h, n), Spectrum::Uniform(l)));
    let by_sampling = irradiance_by_sampling(&e, DVec3::ZERO, DVec3::Z, 400);
    assert!(
        (by_sampling / reference - 1.0).abs() < 2e-3,
        "{by_sampling} vs {reference}"
    );

    // Quadrature of L·cos over the hemisphere through `eval_area` (hit the light's triangles).
    let Emitter::Area(area) = &e else {
        unreachable!()
    };
    let (nz, nphi) = (2000, 256);
    let mut quad = 0.0;
    for i in 0..nz {
        let z = (i as f64 + 0.5) / nz as f64;
        let r = (1.0 - z * z).sqrt();
        for j in 0..nphi {
            let phi = 2.0 * PI * (j as f64 + 0.5) / nphi as f64;
            let w = DVec3::new(r * phi.cos(), r * phi.sin(), z);
            if let Some(tri) = area
                .triangles
                .iter()
                .find(|t| hit(DVec3::ZERO, w, **t).is_some())
            {
                let ng = (tri[1] - tri[0]).cross(tri[2] - tri[0]).normalize();
                quad += e.eval_area(LAMBDA, M, ng, -w) * z;
            }
        }
    }
    quad *= 2.0 * PI / (nz * nphi) as f64;
    assert!(
        (quad / reference - 1.0).abs() < 3e-3,
        "quadrature {quad} vs {reference}"
    );
}

#[test]
fn rectangle_light_irradiance_under_a_corner() {
    // Differential area to a parallel rectangle a × b whose corner lies on its normal at height
    // h (Howell's catalogue of configuration factors, B-3): with A = a/h, B = b/h,
    // F = 1/(2π) [A/√(1+A²) atan(B/√(1+A²)) + B/√(1+B²) atan(A/√(1+B²))], E = π L F.
    let (l, a, b, h) = (2.0f64, 1.0f64, 2.0f64, 1.5f64);
    let (ca, cb) = (a / h, b / h);
    let f = (ca / (1.0 + ca * ca).sqrt() * (cb / (1.0 + ca * ca).sqrt()).atan()
        + cb / (1.0 + cb * cb).sqrt() * (ca / (1.0 + cb * cb).sqrt()).atan())
        / (2.0 * PI);
    let reference = PI * l * f;
    let e = Emitter::Area(AreaEmitter::new(
        0,
        &rectangle(0.0, 0.0, a, b, h),
        Spectrum::Uniform(l),
    ));
    let got = irradiance_by_sampling(&e, DVec3::ZERO, DVec3::Z, 400);
    assert!((got / reference - 1.0).abs() < 2e-3, "{got} vs {reference}");
    // Seen from above (behind the light) nothing arrives: one-sided emission.
    assert!(e
        .sample_direct(DVec3::new(0.5, 0.5, 3.0), LAMBDA, M, DVec2::splat(0.5))
        .is_none());
    assert_eq!(
        e.pdf_direct(
            DVec3::new(0.5, 0.5, 3.0),
            DVec3::new(0.5, 0.5, h),
            DVec3::NEG_Z
        ),
        0.0
    );
    assert_eq!(e.eval_area(LAMBDA, M, DVec3::NEG_Z, DVec3::Z), 0.0);
    assert_eq!(e.eval_area(LAMBDA, M, DVec3::NEG_Z, DVec3::NEG_Z), l);
}

#[test]
fn area_direct_sampling_passes_chi2() {
    // A rectangle above the reference point plus a tilted triangle off to the side, of unequal
    // areas: triangle selection and the area → solid angle Jacobian are both exercised.
    let mut m = rectangle(-1.0, -0.5, 1.5, 1.0, 0.7);
    let base = m.positions.len() as u32;
    m.positions.extend([
        Vec3::new(1.2, -0.3, 0.1),
        Vec3::new(1.0, 0.8, 0.6),
        Vec3::new(1.4, 0.5, -0.4),
    ]);
    m.indices.push([base, base + 1, base + 2]);
    let reference = DVec3::new(0.1, 0.05, 0.0);
    // Orient the extra triangle toward the reference point.
    let tri = m.vertices(2);
    if (tri[1] - tri[0])
        .cross(tri[2] - tri[0])
        .dot(reference - tri[0])
        < 0.0
    {
        m.indices[2].swap(1, 2);
    }
    let e = Emitter::Area(AreaEmitter::new(0, &m, Spectrum::Uniform(1.0)));
    let Emitter::Area(area) = &e else {
        unreachable!()
    };
    let declared = |w: DVec3| {
        // Sum over every triangle the ray crosses (sampling ignores occlusion).
        area.triangles
            .iter()
            .filter_map(|t| {
                let d = hit(reference, w, *t)?;
                let ng = (t[1] - t[0]).cross(t[2] - t[0]).normalize();
                Some(e.pdf_direct(reference, reference + w * d, ng))
            })
            .sum::<f64>()
    };
    for polar in [PolarParam::CosTheta, PolarParam::Theta] {
        let cfg = Chi2Config {
            polar,
            sample_count: 400_000,
            test_count: 2,
            ..Chi2Config::default()
        };
        let r = Chi2Test::new(cfg).run(
            |u| {
                e.sample_direct(reference, LAMBDA, M, DVec2::new(u[0], u[1]))
                    .map(|s| (s.wi, s.value))
            },
            declared,
        );
        eprintln!("{polar:?}: {}", r.message);
        assert!(r.passed, "{polar:?}: {}", r.message);
        assert!((r.pdf_integral - 1.0).abs() < 2e-3, "{}", r.message);
    }
    // The sample reports pdf_direct of its own point, and value = L/pdf.
    for k in 0..100 {
        let u = DVec2::new(
            (k as f64 + 0.5) / 100.0,
            ((k * 61) % 100) as f64 / 100.0 + 0.003,
        );
        let s = e.sample_direct(reference, LAMBDA, M, u).unwrap();
        assert!(((s.p - reference).length() - s.dist).abs() < 1e-12 && !s.delta);
        assert!(
            (s.pdf - declared(s.wi)).abs() < 1e-9 * s.pdf
                && (s.value - 1.0 / s.pdf).abs() < 1e-9 / s.pdf
        );
    }
}

#[test]
fn point_light_falls_off_as_inverse_square() {
    let e = Emitter::Point {
        position: DVec3::new(1.0, 2.0, 3.0),
        intensity: Spectrum::Uniform(5.0),
    };
    let reference = DVec3::new(1.0, 2.0, -1.0);
    let s = e
        .sample_direct(reference, LAMBDA, M, DVec2::splat(0.5))
        .unwrap();
    assert!(s.delta && s.pdf == 1.0 && (s.dist - 4.0).abs() < 1e-15);
    assert!((s.wi - DVec3::Z).length() < 1e-15);
    assert!((s.value - 5.0 / 16.0).abs() < 1e-15);
    assert!(e.is_delta() && e.pdf_direct(reference, s.p, DVec3::Z) == 0.0);
}

/// Mitsuba 3's spot profile, written out from its documentation: full intensity inside the
/// beam width, linear in the angle to zero at the cutoff angle.
fn mitsuba_spot_falloff(theta_deg: f64, cutoff_deg: f64, beam_deg: f64) -> f64 {
    if theta_deg >= cutoff_deg {
        0.0
    } else if theta_deg <= beam_deg {
        1.0
    } else {
        (cutoff_deg - theta_deg) / (cutoff_deg - beam_deg)
    }
}

#[test]
fn spot_light_profile_matches_mitsuba() {
    let origin = DVec3::new(0.5, -1.0, 2.0);
    let axis = DVec3::new(1.0, 1.0, -1.0).normalize();
    let to_world = Transform::look_at(origin, origin + axis, DVec3::Z).unwrap();
    let (cutoff, beam, intensity) = (30.0, 20.0, 7.0);
    let e = Emitter::Spot {
        to_world,
        intensity: Spectrum::Uniform(intensity),
        cutoff_angle_deg: cutoff,
        beam_width_deg: beam,
    };
    let frame = babinet::math::Frame::from_normal(axis);
    for theta in [
        0.0, 10.0, 19.9, 20.1, 22.5, 25.0, 29.0, 29.9, 30.1, 45.0, 120.0,
    ] {
        let r = 2.5;
        let t = f64::to_radians(theta);
        let w = frame.to_world(DVec3::new(t.sin() * 0.6, t.sin() * 0.8, t.cos()));
        let reference = origin + w * r;
        let s = e.sample_direct(reference, LAMBDA, M, DVec2::ZERO).unwrap();
        let expect = intensity * mitsuba_spot_falloff(theta, cutoff, beam) / (r * r);
        assert!(
            (s.value - expect).abs() < 1e-9,
            "θ {theta}: {} vs {expect}",
            s.value
        );
        assert!((s.wi + w).length() < 1e-12 && s.delta);
    }
}

#[test]
fn directional_light_delivers_its_irradiance() {
    let dir = DVec3::new(0.0, 0.6, -0.8);
    let e = Emitter::Directional {
        direction: dir * 3.0,
        irradiance: Spectrum::Uniform(2.0),
    };
    let s = e
        .sample_direct(DVec3::new(4.0, 5.0, 6.0), LAMBDA, M, DVec2::splat(0.1))
        .unwrap();
    assert!(s.delta && s.pdf == 1.0 && s.dist == f64::INFINITY);
    assert!((s.wi + dir).length() < 1e-15, "wi = −direction");
    assert_eq!(s.value, 2.0);
    // On a horizontal receiver the irradiance is E cos θ = 2 · 0.8.
    assert!((s.value * s.wi.dot(DVec3::Z) - 1.6).abs() < 1e-15);
}

#[test]
fn area_chi2_rejects_a_density_without_the_cosine() {
    // The same harness must reject the classic bug p_ω = r²/A (cos θ_e forgotten), normalised so
    // that only the shape of the density is wrong.
    let m = rectangle(-1.0, -1.0, 2.0, 2.0, 0.5);
    let e = Emitter::Area(AreaEmitter::new(0, &m, Spectrum::Uniform(1.0)));
    let wrong = |w: DVec3| {
        if w.z > 0.0 && (w.x / w.z * 0.5).abs() <= 1.0 && (w.y / w.z * 0.5).abs() <= 1.0 {
            let d = 0.5 / w.z;
            d * d / 4.0
        } else {
            0.0
        }
    };
    let cfg = Chi2Config {
        sample_count: 200_000,
        ..Chi2Config::default()
    };
    let t = Chi2Test::new(cfg);
    let norm: f64 = t.integrate_pdf(&wrong).iter().sum();
    let r = t.run(
        |u| {
            e.sample_direct(DVec3::ZERO, LAMBDA, M, DVec2::new(u[0], u[1]))
                .map(|s| (s.wi, s.value))
        },
        |w| wrong(w) / norm,
    );
    assert!(!r.passed && r.p_value < 1e-6, "{}", r.message);
}
