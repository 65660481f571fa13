//! Sampling and energy tests of the surface BSDFs: χ² goodness of fit, albedo by quadrature,
//! pdf normalisation, reciprocity, and the dielectric's R + T = 1 bookkeeping.

use babinet::math::chi2::{Chi2Config, Chi2Test};
use babinet::optics::bsdf::{fresnel, Bsdf, TransportMode};
use babinet::spectrum::Spectrum;
use glam::{DVec2, DVec3};
use std::f64::consts::PI;

const LAMBDA: f64 = 550e-9;

fn dir(theta: f64, phi: f64, sign: f64) -> DVec3 {
    DVec3::new(
        theta.sin() * phi.cos(),
        theta.sin() * phi.sin(),
        sign * theta.cos(),
    )
}

fn diffuse(rho: f64) -> Bsdf {
    Bsdf::Diffuse {
        reflectance: Spectrum::Uniform(rho),
    }
}

/// ∫_{S²} g(ω) dω by the midpoint rule in (cos θ, φ), independent of the χ² harness.
fn sphere_integral(g: impl Fn(DVec3) -> f64, n: usize) -> f64 {
    let (nz, nphi) = (n, 2 * n);
    let mut acc = 0.0;
    for i in 0..nz {
        let z = -1.0 + 2.0 * (i as f64 + 0.5) / nz as f64;
        let r = (1.0 - z * z).sqrt();
        for j in 0..nphi {
            let phi = 2.0 * PI * (j as f64 + 0.5) / nphi as f64;
            acc += g(DVec3::new(r * phi.cos(), r * phi.sin(), z));
        }
    }
    acc * 4.0 * PI / (nz * nphi) as f64
}

#[test]
fn diffuse_sampling_passes_chi2() {
    let cases = [(0.0, 1.0), (0.5, 1.0), (1.2, 1.0), (1.5, 1.0), (0.8, -1.0)];
    for (case, &(theta, side)) in cases.iter().enumerate() {
        // The last case goes through `twosided` (wo below the surface).
        let bsdf = if side > 0.0 {
            diffuse(0.7)
        } else {
            Bsdf::two_sided(diffuse(0.7))
        };
        let wo = dir(theta, 0.4, side);
        // Distinct seeds: cosine sampling does not depend on wo, so equal seeds would repeat one test.
        let cfg = Chi2Config {
            sample_count: 400_000,
            test_count: cases.len(),
            seed: 1 + case as u64,
            ..Chi2Config::default()
        };
        let r = Chi2Test::new(cfg).run(
            |u| {
                bsdf.sample(LAMBDA, wo, u[0], DVec2::new(u[1], u[2]))
                    .map(|s| (s.wi, s.weight))
            },
            |w| bsdf.pdf(LAMBDA, wo, w),
        );
        eprintln!("θo {theta} side {side}: {}", r.message);
        assert!(r.passed, "θo {theta} side {side}: {}", r.message);
        assert!((r.pdf_integral - 1.0).abs() < 1e-4, "{}", r.message);
    }
}

#[test]
fn diffuse_albedo_pdf_and_weights() {
    let rho = 0.63;
    let bsdf = diffuse(rho);
    for theta in [0.0, 0.4, 1.0, 1.45] {
        let wo = dir(theta, 1.1, 1.0);
        // ∫ f cos dω = ρ for a Lambertian surface.
        let albedo = sphere_integral(|w| bsdf.eval(LAMBDA, wo, w), 400);
        assert!((albedo - rho).abs() < 1e-4, "albedo {albedo}");
        let norm = sphere_integral(|w| bsdf.pdf(LAMBDA, wo, w), 400);
        assert!((norm - 1.0).abs() < 1e-4, "∫pdf {norm}");
        // Each sample's weight is f cos/pdf, and the pdf it reports is pdf(wi).
        for k in 0..64 {
            let u = DVec2::new(
                (k as f64 + 0.5) / 64.0,
                ((k * 37) % 64) as f64 / 64.0 + 0.004,
            );
            let s = bsdf.sample(LAMBDA, wo, 0.5, u).unwrap();
            let f = bsdf.eval(LAMBDA, wo, s.wi);
            assert!(
                (s.weight - f / s.pdf).abs() < 1e-12
                    && (s.pdf - bsdf.pdf(LAMBDA, wo, s.wi)).abs() < 1e-12
            );
        }
    }
    // One-sided: nothing below the surface, in either argument.
    let (up, down) = (dir(0.3, 0.0, 1.0), dir(0.3, 0.0, -1.0));
    assert_eq!(bsdf.eval(LAMBDA, down, up), 0.0);
    assert_eq!(bsdf.eval(LAMBDA, up, down), 0.0);
    assert_eq!(bsdf.pdf(LAMBDA, up, down), 0.0);
    assert!(bsdf.sample(LAMBDA, down, 0.5, DVec2::splat(0.3)).is_none());
    // Reflectances above one are clamped (no energy creation).
    let albedo = sphere_integral(|w| diffuse(1.7).eval(LAMBDA, up, w), 200);
    assert!(albedo <= 1.0 + 1e-3);
}

#[test]
fn diffuse_is_reciprocal() {
    let bsdf = Bsdf::two_sided(diffuse(0.5));
    for i in 0..50 {
        let sign = if i % 2 == 0 { 1.0 } else { -1.0 };
        let a = dir(0.03 * i as f64, 0.7 * i as f64, sign);
        let b = dir(1.5 - 0.029 * i as f64, -0.3 * i as f64, sign);
        // f(a, b) = f(b, a), with eval = f |cos θ_i|.
        let fab = bsdf.eval(LAMBDA, a, b) / b.z.abs();
        let fba = bsdf.eval(LAMBDA, b, a) / a.z.abs();
        assert!(fab > 0.0 && (fab - fba).abs() < 1e-14, "{fab} vs {fba}");
    }
}

#[test]
fn twosided_uses_the_back_bsdf_mirrored() {
    let bsdf = Bsdf::TwoSided {
        front: Box::new(diffuse(0.2)),
        back: Box::new(diffuse(0.8)),
    };
    let (wo, wi) = (dir(0.5, 0.0, 1.0), dir(0.9, 2.0, 1.0));
    let flip = |w: DVec3| DVec3::new(w.x, w.y, -w.z);
    assert!((bsdf.eval(LAMBDA, wo, wi) - 0.2 * wi.z / PI).abs() < 1e-15);
    assert!((bsdf.eval(LAMBDA, flip(wo), flip(wi)) - 0.8 * wi.z / PI).abs() < 1e-15);
    assert_eq!(
        bsdf.eval(LAMBDA, flip(wo), wi),
        0.0,
        "no transmission through a two-sided diffuse"
    );
    let s = bsdf
        .sample(LAMBDA, flip(wo), 0.5, DVec2::new(0.3, 0.6))
        .unwrap();
    assert!(s.wi.z < 0.0 && (s.weight - 0.8).abs() < 1e-15);
    assert!(!bsdf.is_delta());
}

/// Reflection/refraction frequencies over stratified lobe variates.
fn lobe_statistics(bsdf: &Bsdf, wo: DVec3, mode: TransportMode, n: usize) -> (f64, f64, f64) {
    let (mut refl, mut mean_refl_w, mut mean_w) = (0.0, 0.0, 0.0);
    for k in 0..n {
        let u = (k as f64 + 0.5) / n as f64;
        let s = bsdf.sample_mode(LAMBDA, wo, u, DVec2::ZERO, mode).unwrap();
        if s.wi.z * wo.z > 0.0 {
            refl += 1.0;
            mean_refl_w += s.weight;
        }
        mean_w += s.weight;
    }
    (refl / n as f64, mean_refl_w / n as f64, mean_w / n as f64)
}

#[test]
fn dielectric_energy_is_conserved_and_split_by_fresnel() {
    let n = 1.5;
    let bsdf = Bsdf::Dielectric {
        int_ior: n,
        ext_ior: 1.0,
        specular_reflectance: Spectrum::Uniform(1.0),
        specular_transmittance: Spectrum::Uniform(1.0),
    };
    let samples = 20_000;
    for deg in [0.0, 20.0, 45.0, 60.0, 80.0, 89.0] {
        for side in [1.0, -1.0] {
            let wo = dir(f64::to_radians(deg), 0.3, side);
            // Independent reference: R = (R_s + R_p)/2 from the amplitudes of Hecht Eq. 4.42-43.
            let (eta_i, eta_t) = if side > 0.0 { (1.0, n) } else { (n, 1.0) };
            let ci = wo.z.abs();
            let sin_t = eta_i / eta_t * (1.0 - ci * ci).sqrt();
            let r_ref = if sin_t >= 1.0 {
                1.0
            } else {
                let ct = (1.0 - sin_t * sin_t).sqrt();
                let rs = (eta_i * ci - eta_t * ct) / (eta_i * ci + eta_t * ct);
                let rp = (eta_t * ci - eta_i * ct) / (eta_t * ci + eta_i * ct);
                0.5 * (rs * rs + rp * rp)
            };
            let (p_refl, w_refl, w_imp) =
                lobe_statistics(&bsdf, wo, TransportMode::Importance, samples);
            assert!(
                (p_refl - r_ref).abs() < 2.0 / samples as f64,
                "{deg}° side {side}: {p_refl} vs {r_ref}"
            );
            // E[weight·1_refl] = R and E[weight] = R + T = 1 (importance is not scaled).
            assert!((w_refl - r_ref).abs() < 2.0 / samples as f64);
            assert!((w_imp - 1.0).abs() < 1e-12, "R + T = {w_imp}");
            // Radiance mode: E[weight] = R + T (n_o/n_i)² with n_o on wo's side.
            let (_, _, w_rad) = lobe_statistics(&bsdf, wo, TransportMode::Radiance, samples);
            let expect = r_ref + (1.0 - r_ref) * (eta_i / eta_t).powi(2);
            assert!(
                (w_rad - expect).abs() < 2.0 / samples as f64 * 2.25,
                "{deg}°: {w_rad} vs {expect}"
            );
            assert!((fresnel::dielectric(wo.z, n).r - r_ref).abs() < 1e-13);
        }
    }
    assert!(bsdf.is_delta());
    let wo = dir(0.4, 0.0, 1.0);
    assert_eq!(bsdf.eval(LAMBDA, wo, DVec3::new(-wo.x, -wo.y, wo.z)), 0.0);
    assert_eq!(bsdf.pdf(LAMBDA, wo, DVec3::new(-wo.x, -wo.y, wo.z)), 0.0);
}

#[test]
fn dielectric_lobe_weights_carry_the_tint() {
    let bsdf = Bsdf::Dielectric {
        int_ior: 1.33,
        ext_ior: 1.0,
        specular_reflectance: Spectrum::Uniform(0.5),
        specular_transmittance: Spectrum::Uniform(0.25),
    };
    let wo = dir(0.7, 0.0, 1.0);
    let r = fresnel::dielectric(wo.z, 1.33).r;
    let s = bsdf.sample(LAMBDA, wo, 0.0, DVec2::ZERO).unwrap();
    assert!((s.weight - 0.5).abs() < 1e-15 && (s.pdf - r).abs() < 1e-15);
    let s = bsdf.sample(LAMBDA, wo, 0.9999, DVec2::ZERO).unwrap();
    assert!(
        (s.weight - 0.25 / (1.33f64 * 1.33)).abs() < 1e-14 && (s.pdf - (1.0 - r)).abs() < 1e-15
    );
}
