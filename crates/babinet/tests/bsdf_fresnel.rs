//! Fresnel terms against closed forms and textbook values, and the delta BSDFs built on them.

use babinet::optics::bsdf::{fresnel, Bsdf, TransportMode};
use babinet::spectrum::Spectrum;
use glam::{DVec2, DVec3};

const LAMBDA: f64 = 600e-9;

/// Local direction at polar angle `theta` (radians) in the xz-plane, on the side of `sign`.
fn dir(theta: f64, sign: f64) -> DVec3 {
    DVec3::new(theta.sin(), 0.0, sign * theta.cos())
}

fn glass(n: f64) -> Bsdf {
    Bsdf::Dielectric {
        int_ior: n,
        ext_ior: 1.0,
        specular_reflectance: Spectrum::Uniform(1.0),
        specular_transmittance: Spectrum::Uniform(1.0),
    }
}

#[test]
fn dielectric_normal_incidence_is_squared_ratio() {
    // R(0) = ((n − 1)/(n + 1))² (Hecht Eq. 4.67), seen from either side.
    for n in [1.333f64, 1.5, 2.417] {
        let reference = ((n - 1.0) / (n + 1.0)).powi(2);
        let outside = fresnel::dielectric(1.0, n).r;
        let inside = fresnel::dielectric(-1.0, n).r;
        assert!(
            (outside - reference).abs() < 1e-14,
            "n {n}: {outside} vs {reference}"
        );
        assert!((inside - reference).abs() < 1e-14, "n {n} inside: {inside}");
    }
    assert!((fresnel::dielectric(1.0, 1.5).r - 0.04).abs() < 1e-14);
}

#[test]
fn glass_at_45_degrees_matches_textbook() {
    // Air → crown glass n = 1.5 at 45°: R_s = 0.0920, R_p = 0.0085, R = 0.0503 (e.g. Hecht §4.6.2,
    // Fig. 4.49 tabulation; four-decimal values).
    let c = 45f64.to_radians().cos();
    let (rs, rp) = fresnel::dielectric_sp(c, 1.5);
    assert!((rs - 0.0920).abs() < 1e-4, "R_s {rs}");
    assert!((rp - 0.0085).abs() < 1e-4, "R_p {rp}");
    assert!((fresnel::dielectric(c, 1.5).r - 0.0503).abs() < 1e-4);
}

#[test]
fn brewster_angle_has_no_p_reflection() {
    // tan θ_B = n_t/n_i (Hecht Eq. 4.72), from outside and from inside.
    for n in [1.33f64, 1.5, 2.0] {
        let (rs, rp) = fresnel::dielectric_sp(n.atan().cos(), n);
        assert!(rp < 1e-28 && rs > 0.01, "n {n}: R_p {rp}");
        let (rs, rp) = fresnel::dielectric_sp(-(1.0 / n).atan().cos(), n);
        assert!(rp < 1e-28 && rs > 0.01, "n {n} inside: R_p {rp}");
        // Slightly off Brewster, R_p is no longer zero.
        assert!(fresnel::dielectric_sp((n.atan() + 0.05).cos(), n).1 > 1e-5);
    }
}

#[test]
fn total_internal_reflection_beyond_critical_angle() {
    let n: f64 = 1.5;
    let critical = (1.0 / n).asin(); // 41.81°
    for deg in [42.0, 50.0, 70.0, 89.0] {
        let t = f64::to_radians(deg);
        assert!(t > critical);
        let f = fresnel::dielectric(-t.cos(), n);
        assert_eq!(f.r, 1.0, "{deg}°");
        // Every sample reflects, with the lobe weight specular_reflectance.
        let wo = dir(t, -1.0);
        for k in 0..16 {
            let s = glass(n)
                .sample(LAMBDA, wo, (k as f64 + 0.5) / 16.0, DVec2::splat(0.5))
                .unwrap();
            assert!(
                s.delta && s.wi.z < 0.0 && (s.wi - DVec3::new(-wo.x, -wo.y, wo.z)).length() < 1e-14
            );
            assert_eq!(s.weight, 1.0);
        }
    }
    // Just below the critical angle light still gets through.
    assert!(fresnel::dielectric(-(critical - 1e-3).cos(), n).r < 1.0);
}

/// Minimal complex numbers for an independent evaluation of the Fresnel equations.
#[derive(Clone, Copy, Debug)]
struct Cx(f64, f64);
impl Cx {
    fn add(self, o: Cx) -> Cx {
        Cx(self.0 + o.0, self.1 + o.1)
    }
    fn sub(self, o: Cx) -> Cx {
        Cx(self.0 - o.0, self.1 - o.1)
    }
    fn mul(self, o: Cx) -> Cx {
        Cx(self.0 * o.0 - self.1 * o.1, self.0 * o.1 + self.1 * o.0)
    }
    fn div(self, o: Cx) -> Cx {
        let d = o.0 * o.0 + o.1 * o.1;
        Cx(
            (self.0 * o.0 + self.1 * o.1) / d,
            (self.1 * o.0 - self.0 * o.1) / d,
        )
    }
    fn abs2(self) -> f64 {
        self.0 * self.0 + self.1 * self.1
    }
    /// Principal root via polar form.
    fn sqrt(self) -> Cx {
        let r = self.abs2().sqrt().sqrt();
        let a = 0.5 * self.1.atan2(self.0);
        Cx(r * a.cos(), r * a.sin())
    }
}

/// Textbook s/p Fresnel equations with complex n_t = η + iκ, n_i = 1 (Born & Wolf §14.2):
/// cos θ_t = √(1 − sin²θ_i / n²), r_s = (cos θ_i − n cos θ_t)/(cos θ_i + n cos θ_t),
/// r_p = (n cos θ_i − cos θ_t)/(n cos θ_i + cos θ_t).
fn reference_conductor(cos_i: f64, eta: f64, kappa: f64) -> f64 {
    let n = Cx(eta, kappa);
    let ci = Cx(cos_i, 0.0);
    let sin2 = Cx(1.0 - cos_i * cos_i, 0.0);
    let ct = Cx(1.0, 0.0).sub(sin2.div(n.mul(n))).sqrt();
    let rs = ci.sub(n.mul(ct)).div(ci.add(n.mul(ct)));
    let rp = n.mul(ci).sub(ct).div(n.mul(ci).add(ct));
    0.5 * (rs.abs2() + rp.abs2())
}

#[test]
fn gold_reflectance_matches_complex_fresnel_equations() {
    // Gold near 600 nm: η ≈ 0.2, κ ≈ 3 (Johnson & Christy 1972, rounded).
    let (eta, kappa) = (0.2, 3.0);
    // Normal incidence closed form ((η−1)² + κ²)/((η+1)² + κ²) = 9.64/10.44.
    let r0 = ((eta - 1.0f64).powi(2) + kappa * kappa) / ((eta + 1.0f64).powi(2) + kappa * kappa);
    assert!((fresnel::conductor(1.0, eta, kappa) - r0).abs() < 1e-13);
    assert!((r0 - 0.923_371_647_509_578_5).abs() < 1e-12);
    for deg in [0.0, 15.0, 30.0, 45.0, 60.0, 75.0, 85.0, 89.5] {
        let c = f64::to_radians(deg).cos();
        let reference = reference_conductor(c, eta, kappa);
        let r = fresnel::conductor(c, eta, kappa);
        assert!((r - reference).abs() < 1e-12, "{deg}°: {r} vs {reference}");
    }
    // Grazing incidence reflects everything.
    assert!((fresnel::conductor(0.0, eta, kappa) - 1.0).abs() < 1e-12);
    // Also an aluminium-like metal (η ≈ 1.2, κ ≈ 7.26 at 650 nm, Rakić 1995).
    for deg in [0.0, 40.0, 80.0] {
        let c = f64::to_radians(deg).cos();
        assert!(
            (fresnel::conductor(c, 1.2, 7.26) - reference_conductor(c, 1.2, 7.26)).abs() < 1e-12
        );
    }
}

#[test]
fn conductor_bsdf_is_a_fresnel_weighted_one_sided_mirror() {
    let bsdf = Bsdf::Conductor {
        eta: Spectrum::Uniform(0.2),
        k: Spectrum::Uniform(3.0),
        specular_reflectance: Spectrum::Uniform(0.5),
    };
    assert!(bsdf.is_delta());
    let wo = dir(0.7, 1.0);
    let s = bsdf.sample(LAMBDA, wo, 0.3, DVec2::new(0.2, 0.9)).unwrap();
    assert!(s.delta && s.pdf == 1.0);
    assert!((s.wi - DVec3::new(-wo.x, -wo.y, wo.z)).length() < 1e-15);
    assert!((s.weight - 0.5 * reference_conductor(0.7f64.cos(), 0.2, 3.0)).abs() < 1e-12);
    assert_eq!(bsdf.eval(LAMBDA, wo, s.wi), 0.0);
    assert_eq!(bsdf.pdf(LAMBDA, wo, s.wi), 0.0);
    assert!(
        bsdf.sample(LAMBDA, dir(0.7, -1.0), 0.3, DVec2::splat(0.5))
            .is_none(),
        "one-sided"
    );
    // Two-sided with one child mirrors from below as well.
    let two = Bsdf::two_sided(bsdf);
    let s = two
        .sample(LAMBDA, dir(0.7, -1.0), 0.3, DVec2::splat(0.5))
        .unwrap();
    assert!(
        s.wi.z < 0.0
            && (s.weight - 0.5 * reference_conductor(0.7f64.cos(), 0.2, 3.0)).abs() < 1e-12
    );
}

#[test]
fn dielectric_refraction_obeys_snell_and_scales_radiance() {
    let n = 1.5;
    let bsdf = glass(n);
    for (theta, side) in [(0.3, 1.0), (1.2, 1.0), (0.3, -1.0), (0.6, -1.0)] {
        let wo = dir(theta, side);
        let r = fresnel::dielectric(wo.z, n).r;
        // u_lobe above R picks refraction.
        let s = bsdf.sample(LAMBDA, wo, 0.999_999, DVec2::ZERO).unwrap();
        assert!(s.delta && s.wi.z * wo.z < 0.0, "refracts through");
        assert!((s.wi.length() - 1.0).abs() < 1e-12);
        assert!((s.pdf - (1.0 - r)).abs() < 1e-14);
        let (n_o, n_i) = if side > 0.0 { (1.0, n) } else { (n, 1.0) };
        let sin_o = (1.0 - wo.z * wo.z).sqrt();
        let sin_i = (1.0 - s.wi.z * s.wi.z).sqrt();
        assert!((n_o * sin_o - n_i * sin_i).abs() < 1e-12, "Snell");
        assert!(
            s.wi.x * wo.x < 0.0,
            "tangential component reverses: wo and wi on opposite sides"
        );
        // Radiance: L_o = (n_o/n_i)² L_i · T; importance: unscaled.
        assert!(
            (s.weight - (n_o / n_i).powi(2)).abs() < 1e-12,
            "radiance weight {}",
            s.weight
        );
        let si = bsdf
            .sample_mode(
                LAMBDA,
                wo,
                0.999_999,
                DVec2::ZERO,
                TransportMode::Importance,
            )
            .unwrap();
        assert!((si.weight - 1.0).abs() < 1e-14 && si.wi == s.wi);
        // u_lobe below R picks reflection with pdf R.
        let s = bsdf.sample(LAMBDA, wo, 0.0, DVec2::ZERO).unwrap();
        assert!(s.wi.z * wo.z > 0.0 && (s.pdf - r).abs() < 1e-14 && s.weight == 1.0);
    }
}
