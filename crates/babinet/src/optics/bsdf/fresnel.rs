//! Exact unpolarised Fresnel reflectance for dielectric and conducting interfaces.
//!
//! Amplitude coefficients (Hecht, *Optics*, 5th ed., Eq. 4.42–4.43; Born & Wolf §1.5.2):
//!   r_s = (n_i cos θ_i − n_t cos θ_t) / (n_i cos θ_i + n_t cos θ_t)
//!   r_p = (n_t cos θ_i − n_i cos θ_t) / (n_t cos θ_i + n_i cos θ_t)
//! and unpolarised reflectance R = (|r_s|² + |r_p|²)/2. For a conductor n_t = η + iκ is complex
//! and cos θ_t = √(1 − sin²θ_i/n_t²) is complex too (Born & Wolf §14.2); |r|² does not depend on
//! the sign convention of κ.

/// Result of the dielectric Fresnel evaluation, in Mitsuba 3's `fresnel()` conventions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DielectricFresnel {
    /// Unpolarised reflectance R (1 under total internal reflection).
    pub r: f64,
    /// Cosine of the refracted direction with the normal, signed: opposite sign to cos θ_i
    /// (0 under total internal reflection).
    pub cos_theta_t: f64,
    /// Relative index n_t/n_i seen from the incident side.
    pub eta_it: f64,
    /// Its inverse n_i/n_t.
    pub eta_ti: f64,
}

/// s- and p-polarised reflectances (R_s, R_p) of a dielectric interface with relative index
/// `eta` = n_int/n_ext, for a direction with cosine `cos_theta_i` to the normal (negative: the
/// direction is on the interior side). Under total internal reflection both are 1.
pub fn dielectric_sp(cos_theta_i: f64, eta: f64) -> (f64, f64) {
    let f = dielectric_amplitudes(cos_theta_i, eta);
    match f {
        Some((rs, rp, _, _)) => (rs * rs, rp * rp),
        None => (1.0, 1.0),
    }
}

/// (r_s, r_p, cos θ_t signed, η_it), or `None` under total internal reflection.
fn dielectric_amplitudes(cos_theta_i: f64, eta: f64) -> Option<(f64, f64, f64, f64)> {
    let outside = cos_theta_i >= 0.0;
    let eta_it = if outside { eta } else { 1.0 / eta };
    let ci = cos_theta_i.abs().min(1.0);
    // Snell: sin θ_t = sin θ_i / η_it.
    let sin2_t = (1.0 - ci * ci) / (eta_it * eta_it);
    if sin2_t >= 1.0 {
        return None;
    }
    let ct = (1.0 - sin2_t).sqrt();
    // Dividing Hecht's n_i, n_t by n_i leaves (1, η_it).
    let rs = (ci - eta_it * ct) / (ci + eta_it * ct);
    let rp = (eta_it * ci - ct) / (eta_it * ci + ct);
    let ct_signed = if outside { -ct } else { ct };
    Some((rs, rp, ct_signed, eta_it))
}

/// Unpolarised dielectric Fresnel term with the refraction cosine (see [`DielectricFresnel`]).
pub fn dielectric(cos_theta_i: f64, eta: f64) -> DielectricFresnel {
    let eta_it = if cos_theta_i >= 0.0 { eta } else { 1.0 / eta };
    match dielectric_amplitudes(cos_theta_i, eta) {
        Some((rs, rp, ct, eta_it)) => DielectricFresnel {
            r: 0.5 * (rs * rs + rp * rp),
            cos_theta_t: ct,
            eta_it,
            eta_ti: 1.0 / eta_it,
        },
        None => DielectricFresnel {
            r: 1.0,
            cos_theta_t: 0.0,
            eta_it,
            eta_ti: 1.0 / eta_it,
        },
    }
}

/// Minimal complex arithmetic for the conductor formula.
#[derive(Debug, Clone, Copy, PartialEq)]
struct C64 {
    re: f64,
    im: f64,
}

impl C64 {
    fn new(re: f64, im: f64) -> Self {
        C64 { re, im }
    }
    fn add(self, o: C64) -> C64 {
        C64::new(self.re + o.re, self.im + o.im)
    }
    fn sub(self, o: C64) -> C64 {
        C64::new(self.re - o.re, self.im - o.im)
    }
    fn mul(self, o: C64) -> C64 {
        C64::new(
            self.re * o.re - self.im * o.im,
            self.re * o.im + self.im * o.re,
        )
    }
    fn scale(self, s: f64) -> C64 {
        C64::new(self.re * s, self.im * s)
    }
    fn norm2(self) -> f64 {
        self.re * self.re + self.im * self.im
    }
    fn div(self, o: C64) -> C64 {
        let d = o.norm2();
        C64::new(
            (self.re * o.re + self.im * o.im) / d,
            (self.im * o.re - self.re * o.im) / d,
        )
    }
    /// Principal square root (Re ≥ 0), computed without cancellation.
    fn sqrt(self) -> C64 {
        let r = self.norm2().sqrt();
        if r == 0.0 {
            return C64::new(0.0, 0.0);
        }
        let t = (0.5 * (r + self.re.abs())).sqrt();
        if self.re >= 0.0 {
            C64::new(t, 0.5 * self.im / t)
        } else {
            C64::new(0.5 * self.im.abs() / t, t.copysign(self.im))
        }
    }
}

/// s- and p-polarised reflectances of a conductor with complex relative index η + iκ at
/// |cos θ_i| = `cos_theta_i` (clamped to [0, 1]).
pub fn conductor_sp(cos_theta_i: f64, eta: f64, k: f64) -> (f64, f64) {
    let ci = cos_theta_i.abs().min(1.0);
    let n = C64::new(eta, k);
    let sin2_i = 1.0 - ci * ci;
    // n cos θ_t = √(n² − sin²θ_i): avoids dividing by n and keeps the principal branch.
    let n_ct = n.mul(n).sub(C64::new(sin2_i, 0.0)).sqrt();
    let ci_c = C64::new(ci, 0.0);
    let rs = ci_c.sub(n_ct).div(ci_c.add(n_ct));
    // r_p = (n cos θ_i − cos θ_t)/(n cos θ_i + cos θ_t); multiply through by n:
    // (n² cos θ_i − n cos θ_t)/(n² cos θ_i + n cos θ_t).
    let n2_ci = n.mul(n).scale(ci);
    let rp = n2_ci.sub(n_ct).div(n2_ci.add(n_ct));
    (rs.norm2(), rp.norm2())
}

/// Unpolarised conductor reflectance (Mitsuba 3 `fresnel_conductor`, pbrt-v4 `FrComplex`).
pub fn conductor(cos_theta_i: f64, eta: f64, k: f64) -> f64 {
    let (rs, rp) = conductor_sp(cos_theta_i, eta, k);
    0.5 * (rs + rp)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn conductor_with_zero_k_matches_dielectric() {
        for i in 0..=20 {
            let c = i as f64 / 20.0;
            let d = dielectric(c, 1.7).r;
            let m = conductor(c, 1.7, 0.0);
            assert!((d - m).abs() < 1e-12, "cos {c}: {d} vs {m}");
        }
    }

    #[test]
    fn dielectric_is_symmetric_in_direction() {
        // Reflectance is the same seen from either side along reciprocal (Snell-related) rays.
        let f = dielectric(0.8, 1.5);
        let back = dielectric(f.cos_theta_t, 1.5);
        assert!((f.r - back.r).abs() < 1e-12);
        assert!((back.cos_theta_t - 0.8).abs() < 1e-12);
    }
}
