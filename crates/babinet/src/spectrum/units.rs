//! Parsing of quantities with units: wavelengths ("500nm", "0.5 um", "10cm") or frequencies
//! ("3.5GHz") converted to a wavelength in metres.

/// Speed of light in vacuum, m/s (exact by the SI definition of the metre).
pub const SPEED_OF_LIGHT: f64 = 299_792_458.0;

/// Unit suffixes and what one unit is: a length in metres or a frequency in hertz.
enum Unit {
    Length(f64),
    Frequency(f64),
}

/// Accepted units. "µ" (U+00B5 MICRO SIGN) and "μ" (U+03BC GREEK SMALL LETTER MU) are both
/// accepted, since keyboards and documents use either.
const UNITS: &[(&str, Unit)] = &[
    ("nm", Unit::Length(1e-9)),
    ("um", Unit::Length(1e-6)),
    ("\u{b5}m", Unit::Length(1e-6)),
    ("\u{3bc}m", Unit::Length(1e-6)),
    ("mm", Unit::Length(1e-3)),
    ("cm", Unit::Length(1e-2)),
    ("m", Unit::Length(1.0)),
    ("Hz", Unit::Frequency(1.0)),
    ("kHz", Unit::Frequency(1e3)),
    ("MHz", Unit::Frequency(1e6)),
    ("GHz", Unit::Frequency(1e9)),
    ("THz", Unit::Frequency(1e12)),
];

/// Parses a wavelength ("500nm", "0.5um", "0.5 µm", "10cm", "1e-7m") or a frequency ("3.5GHz",
/// "900 MHz", converted with λ = c/f) into a wavelength in metres.
///
/// A bare number ("550") is in nanometres, like the wavelength keys of Mitsuba spectra. Units are
/// case-sensitive (SI: "mm" is not "Mm"); whitespace between number and unit is allowed.
/// Errors say what was wrong: missing number, unparsable number, unknown unit, or a value that is
/// not positive and finite.
pub fn parse_wavelength(text: &str) -> Result<f64, String> {
    let t = text.trim();
    if t.is_empty() {
        return Err(
            "empty wavelength: expected a number with a unit, e.g. '500nm' or '3.5GHz'".into(),
        );
    }
    // Rust's float parser accepts "inf" and "NaN"; name them before they look like units.
    let unsigned = t.trim_start_matches(['+', '-']).to_ascii_lowercase();
    if unsigned.starts_with("inf") || unsigned.starts_with("nan") {
        return Err(format!("wavelength '{text}' must be a finite number"));
    }
    // The number ends where the unit starts: the first letter or micro sign that is not an
    // exponent marker directly followed by a digit or sign ("1e-7m", "2E3nm").
    let chars: Vec<(usize, char)> = t.char_indices().collect();
    let mut split = t.len();
    for (j, &(i, c)) in chars.iter().enumerate() {
        if c.is_alphabetic() {
            let is_exponent = (c == 'e' || c == 'E')
                && j > 0
                && (chars[j - 1].1.is_ascii_digit() || chars[j - 1].1 == '.')
                && chars
                    .get(j + 1)
                    .is_some_and(|&(_, n)| n.is_ascii_digit() || n == '-' || n == '+');
            if !is_exponent {
                split = i;
                break;
            }
        }
    }
    let (num, unit) = t.split_at(split);
    let (num, unit) = (num.trim(), unit.trim());
    if num.is_empty() {
        return Err(format!("'{text}' has no number before the unit '{unit}'"));
    }
    let value: f64 = num
        .parse()
        .map_err(|_| format!("'{num}' in '{text}' is not a number"))?;
    if value.is_nan() || value.is_infinite() {
        return Err(format!("wavelength '{text}' must be finite"));
    }
    if value <= 0.0 {
        return Err(format!(
            "wavelength '{text}' must be positive (got {value})"
        ));
    }
    let unit = if unit.is_empty() { "nm" } else { unit };
    let Some((_, kind)) = UNITS.iter().find(|(name, _)| *name == unit) else {
        let known: Vec<&str> = UNITS.iter().map(|(n, _)| *n).collect();
        return Err(format!(
            "unknown unit '{unit}' in '{text}' (known: {})",
            known.join(", ")
        ));
    };
    let lambda = match kind {
        // Dividing by the exact power of ten 1/scale rounds correctly ("500nm" → 5e-7 exactly
        // as the literal 500e-9 does), where multiplying by the inexact 1e-9 is off by an ulp.
        Unit::Length(scale) if *scale < 1.0 => value / (1.0 / scale).round(),
        Unit::Length(scale) => value * scale,
        Unit::Frequency(scale) => SPEED_OF_LIGHT / (value * scale),
    };
    if !(lambda.is_finite() && lambda > 0.0) {
        return Err(format!(
            "wavelength '{text}' is out of the representable range"
        ));
    }
    Ok(lambda)
}
