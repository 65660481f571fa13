//! Named optical materials: dielectric IORs and conductor complex IOR spectra (Mitsuba 3 names).

use super::Spectrum;

/// Real IOR of a named dielectric (Mitsuba 3's `int_ior`/`ext_ior` names), if known.
pub fn named_ior(name: &str) -> Option<f64> {
    match name {
        "vacuum" => Some(1.0),
        _ => None,
    }
}

/// (η, κ) spectra of a named conductor (Mitsuba 3's `material` names), if known.
pub fn named_conductor(name: &str) -> Option<(Spectrum, Spectrum)> {
    match name {
        "none" => Some((Spectrum::Uniform(0.0), Spectrum::Uniform(1.0))),
        _ => None,
    }
}
