//! Emission sampling (`sample_emission`, `pdf_emission`, `power`) for light tracing: χ² of the
//! emitted directions, mean weights against closed-form powers, and position distributions.

use babinet::emitters::{AreaEmitter, Emitter, SceneSphere};
use babinet::geometry::{Transform, TriangleMesh};
use babinet::math::chi2::{Chi2Config, Chi2Test, PolarParam};
use babinet::spectrum::{SpectralMeasure, Spectrum};
use glam::{DVec2, DVec3, Vec3};
use std::f64::consts::PI;

const LAMBDA: f64 = 550e-9;
const M: SpectralMeasure = SpectralMeasure::Continuous;
const BOUNDS: SceneSphere = SceneSphere {
    center: DVec3::new(1.0, -2.0, 0.5),
    radius: 3.0,
};

fn spot(cutoff: f64, beam: f64) -> Emitter {
    let origin = DVec3::new(0.3, 0.2, 1.0);
    let to_world =
        Transform::look_at(origin, origin + DVec3::new(1.0, -0.5, -2.0), DVec3::Z).unwrap();
    Emitter::Spot {
        to_world,
        intensity: Spectrum::Uniform(4.0),
        cutoff_angle_deg: cutoff,
        beam_width_deg: beam,
    }
}

/// A tilted 2√2 × 0.5 rectangle (normal (−1, 0, 1)/√2) split into three triangles of unequal
/// areas (3 : 4 : 1).
fn tilted_quad() -> (TriangleMesh, f64) {
    let p = [
        Vec3::new(0.0, 0.0, 0.0),
        Vec3::new(1.5, 0.0, 1.5),
        Vec3::new(2.0, 0.0, 2.0),
        Vec3::new(2.0, 0.5, 2.0),
        Vec3::new(0.0, 0.5, 0.0),
    ];
    // In-plane coordinates (along the slope, y): 0 = (0, 0), 1 = (1.5√2, 0), 2 = (2√2, 0),
    // 3 = (2√2, 0.5), 4 = (0, 0.5). Areas: (0,1,4) = ½·1.5√2·0.5, (1,3,4) = ½·2√2·0.5 (base 4→3),
    // (1,2,3) = ½·0.5√2·0.5.
    let m = TriangleMesh {
        positions: p.to_vec(),
        normals: None,
        uvs: None,
        indices: vec![[0, 1, 4], [1, 3, 4], [1, 2, 3]],
    };
    (m, 2.0 * 2f64.sqrt() * 0.5)
}

fn mean_weight(e: &Emitter, grid: usize) -> f64 {
    let mut acc = 0.0;
    for i in 0..grid {
        for j in 0..grid {
            let u = DVec2::new(
                (i as f64 + 0.5) / grid as f64,
                (j as f64 + 0.5) / grid as f64,
            );
            let u2 = DVec2::new(
                ((i * 7 + j * 3) % grid) as f64 / grid as f64,
                ((i * 5 + j * 11) % grid) as f64 / grid as f64,
            );
            if let Some(s) = e.sample_emission(u2, u, LAMBDA, M, &BOUNDS) {
                acc += s.weight;
            }
        }
    }
    acc / (grid * grid) as f64
}

fn chi2_directions(e: &Emitter, polar: PolarParam, test_count: usize, seed: u64) {
    let cfg = Chi2Config {
        polar,
        sample_count: 400_000,
        sample_dim: 4,
        test_count,
        seed,
        ..Chi2Config::default()
    };
    let r = Chi2Test::new(cfg).run(
        |u| {
            let s = e.sample_emission(
                DVec2::new(u[0], u[1]),
                DVec2::new(u[2], u[3]),
                LAMBDA,
                M,
                &BOUNDS,
            )?;
            let (pp, pd) = e.pdf_emission(s.origin, s.normal, s.direction, &BOUNDS);
            assert!(
                (pp - s.pdf_pos).abs() <= 1e-12 * pp && (pd - s.pdf_dir).abs() <= 1e-9 * pd,
                "pdf_emission"
            );
            Some((s.direction, s.weight))
        },
        |w| {
            // All sampled origins share the normal here; any origin works for the direction pdf.
            let s = e
                .sample_emission(DVec2::splat(0.5), DVec2::splat(0.5), LAMBDA, M, &BOUNDS)
                .unwrap();
            e.pdf_emission(s.origin, s.normal, w, &BOUNDS).1
        },
    );
    eprintln!("{polar:?}: {}", r.message);
    assert!(r.passed, "{}", r.message);
}

#[test]
fn spot_emission_directions_pass_chi2() {
    let e = spot(30.0, 20.0);
    chi2_directions(&e, PolarParam::CosTheta, 2, 11);
    chi2_directions(&e, PolarParam::Theta, 2, 12);
}

#[test]
fn point_and_area_emission_directions_pass_chi2() {
    let p = Emitter::Point {
        position: DVec3::new(1.0, 2.0, 3.0),
        intensity: Spectrum::Uniform(1.5),
    };
    chi2_directions(&p, PolarParam::CosTheta, 2, 21);
    let (m, _) = tilted_quad();
    let a = Emitter::Area(AreaEmitter::new(0, &m, Spectrum::Uniform(2.0)));
    chi2_directions(&a, PolarParam::CosTheta, 2, 22);
}

/// Mitsuba 3's spot profile (documentation of `spot`), independent of the implementation.
fn falloff(theta: f64, cutoff: f64, beam: f64) -> f64 {
    if theta >= cutoff {
        0.0
    } else if theta <= beam {
        1.0
    } else {
        (cutoff - theta) / (cutoff - beam)
    }
}

#[test]
fn emission_weights_average_to_the_power() {
    // Point: Φ = 4πI.
    let p = Emitter::Point {
        position: DVec3::ZERO,
        intensity: Spectrum::Uniform(1.5),
    };
    assert!((p.power(LAMBDA, M, &BOUNDS) - 6.0 * PI).abs() < 1e-12);
    assert!(
        (mean_weight(&p, 64) / (6.0 * PI) - 1.0).abs() < 1e-12,
        "uniform sphere sampling has constant weight"
    );

    // Spot: Φ = I · 2π ∫ falloff(θ) sin θ dθ, here by a fine midpoint rule.
    for (cutoff, beam) in [(30.0f64, 20.0f64), (45.0, 45.0), (60.0, 10.0)] {
        let e = spot(cutoff, beam);
        let (c, b) = (cutoff.to_radians(), beam.to_radians());
        let n = 200_000;
        let quad: f64 = (0..n)
            .map(|k| {
                let t = (k as f64 + 0.5) / n as f64 * c;
                falloff(t, c, b) * t.sin()
            })
            .sum::<f64>()
            * c
            / n as f64
            * 2.0
            * PI
            * 4.0;
        let power = e.power(LAMBDA, M, &BOUNDS);
        assert!(
            (power / quad - 1.0).abs() < 1e-6,
            "{cutoff}/{beam}: {power} vs {quad}"
        );
        let mean = mean_weight(&e, 300);
        assert!(
            (mean / quad - 1.0).abs() < 2e-3,
            "{cutoff}/{beam}: mean weight {mean} vs {quad}"
        );
    }

    // Area: Φ = π L A.
    let (m, area) = tilted_quad();
    let a = Emitter::Area(AreaEmitter::new(0, &m, Spectrum::Uniform(2.0)));
    assert!((a.power(LAMBDA, M, &BOUNDS) / (2.0 * PI * area) - 1.0).abs() < 1e-6);
    assert!((mean_weight(&a, 64) / (2.0 * PI * area) - 1.0).abs() < 1e-6);

    // Directional: the power crossing the bounding sphere, E π R².
    let d = Emitter::Directional {
        direction: DVec3::new(0.0, 1.0, -1.0),
        irradiance: Spectrum::Uniform(0.5),
    };
    assert!((d.power(LAMBDA, M, &BOUNDS) - 0.5 * PI * 9.0).abs() < 1e-12);
    assert!((mean_weight(&d, 64) - 0.5 * PI * 9.0).abs() < 1e-9);
}

#[test]
fn spot_emission_weight_is_the_falloff() {
    let e = spot(30.0, 20.0);
    let Emitter::Spot { to_world, .. } = &e else {
        unreachable!()
    };
    let axis = to_world.vector(DVec3::Z).normalize();
    for k in 0..200 {
        let u = DVec2::new((k as f64 + 0.5) / 200.0, ((k * 73) % 200) as f64 / 200.0);
        let s = e
            .sample_emission(DVec2::ZERO, u, LAMBDA, M, &BOUNDS)
            .unwrap();
        assert!(
            s.delta_pos
                && !s.delta_dir
                && (s.origin - to_world.point(DVec3::ZERO)).length() < 1e-12
        );
        let theta = s.direction.dot(axis).clamp(-1.0, 1.0).acos();
        let expect = 4.0 * falloff(theta, 30f64.to_radians(), 20f64.to_radians()) / s.pdf_dir;
        assert!(
            (s.weight - expect).abs() < 1e-9 * expect.max(1.0),
            "θ {theta}: {} vs {expect}",
            s.weight
        );
    }
}

#[test]
fn area_emission_positions_are_uniform_by_area() {
    let (m, area) = tilted_quad();
    let e = AreaEmitter::new(0, &m, Spectrum::Uniform(1.0));
    assert!((e.total_area / area - 1.0).abs() < 1e-6);
    let n = 100_000;
    let mut per_tri = [0usize; 3];
    for k in 0..n {
        let u = DVec2::new(
            (k as f64 + 0.5) / n as f64,
            (k as f64 * 0.618_033_988_749_894_9).fract(),
        );
        let ps = e.sample_position(u).unwrap();
        assert!((ps.pdf * area - 1.0).abs() < 1e-6);
        let t = (0..3)
            .find(|&t| {
                let [a, b, c] = e.triangles[t];
                let n = (b - a).cross(c - a);
                let inside = |p: DVec3, q: DVec3| (q - p).cross(ps.p - p).dot(n) >= -1e-9;
                inside(a, b) && inside(b, c) && inside(c, a) && (ps.p - a).dot(n).abs() < 1e-9
            })
            .expect("sample lies on a triangle");
        per_tri[t] += 1;
        let nz = DVec3::new(-1.0, 0.0, 1.0).normalize();
        assert!((ps.n - nz).length() < 1e-6, "normal from the winding");
    }
    // Areas 0.375√2 : 0.5√2 : 0.125√2 of the total √2 (stratified u.x).
    for (t, frac) in [(0, 0.375), (1, 0.5), (2, 0.125)] {
        assert!(
            (per_tri[t] as f64 / n as f64 - frac).abs() < 1e-3,
            "{t}: {per_tri:?}"
        );
    }
}

#[test]
fn directional_emission_starts_on_the_upstream_disk() {
    let dir = DVec3::new(0.0, 1.0, -1.0).normalize();
    let e = Emitter::Directional {
        direction: dir,
        irradiance: Spectrum::Uniform(0.5),
    };
    let (mut r2, n) = (0.0, 128);
    for i in 0..n {
        for j in 0..n {
            let u = DVec2::new((i as f64 + 0.5) / n as f64, (j as f64 + 0.5) / n as f64);
            let s = e
                .sample_emission(u, DVec2::ZERO, LAMBDA, M, &BOUNDS)
                .unwrap();
            let rel = s.origin - BOUNDS.center;
            assert!(
                (rel.dot(dir) + BOUNDS.radius).abs() < 1e-12,
                "upstream plane"
            );
            let lateral = rel - dir * rel.dot(dir);
            assert!(lateral.length() <= BOUNDS.radius * (1.0 + 1e-12));
            assert!((s.direction - dir).length() < 1e-15 && s.delta_dir && !s.delta_pos);
            assert!((s.pdf_pos * PI * 9.0 - 1.0).abs() < 1e-12);
            r2 += lateral.length_squared();
        }
    }
    // Uniform on a disk: E[r²] = R²/2.
    assert!((r2 / (n * n) as f64 / 4.5 - 1.0).abs() < 1e-3);
}
