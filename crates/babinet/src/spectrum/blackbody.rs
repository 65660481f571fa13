//! Planck's law for the spectral radiance of a black body, in Mitsuba 3's units
//! (W·m⁻²·sr⁻¹·nm⁻¹, i.e. per nanometre of wavelength).
//!
//! Mitsuba 3's `blackbody` spectrum returns the same values but is zero outside its
//! `wavelength_min`/`wavelength_max` (default 360–830 nm); babinet evaluates Planck's law at every
//! wavelength (radio and IR users need it). An RGB film sees only 360–830 nm, so images agree.

use super::units::SPEED_OF_LIGHT;

/// Planck constant, J·s (CODATA 2018, exact since the 2019 SI redefinition).
pub const PLANCK: f64 = 6.626_070_15e-34;
/// Boltzmann constant, J/K (CODATA 2018, exact).
pub const BOLTZMANN: f64 = 1.380_649e-23;
/// Metres per nanometre: Planck's law per metre of wavelength × this = per nanometre.
const PER_NM: f64 = 1e-9;

/// B_λ(λ, T) = 2hc² / λ⁵ / (exp(hc / (λ k_B T)) − 1), in W·m⁻²·sr⁻¹·nm⁻¹, for `lambda` in metres
/// and `temperature` in kelvin. `expm1` keeps the Rayleigh–Jeans limit (radio wavelengths) exact;
/// an overflowing exponent (short λ, low T) gives 0.
pub fn planck(lambda: f64, temperature: f64) -> f64 {
    if !(lambda > 0.0 && temperature > 0.0) {
        return 0.0;
    }
    let c = SPEED_OF_LIGHT;
    let x = PLANCK * c / (lambda * BOLTZMANN * temperature);
    let denom = x.exp_m1();
    if !denom.is_finite() {
        return 0.0;
    }
    2.0 * PLANCK * c * c / lambda.powi(5) / denom * PER_NM
}
