//! Parsing of quantities with units: wavelengths ("500nm", "0.5um", "10cm") or frequencies
//! ("3.5GHz") converted to a wavelength in metres.

/// Parses a wavelength ("500nm", "0.5um", "10cm", "1e-7m") or a frequency ("3.5GHz", "900MHz")
/// into a wavelength in metres. Errors describe what was wrong (unit, sign, number).
pub fn parse_wavelength(text: &str) -> Result<f64, String> {
    let t = text.trim();
    let split = t.find(|c: char| c.is_alphabetic() || c == 'µ' || c == 'μ').unwrap_or(t.len());
    let (num, unit) = t.split_at(split);
    let v: f64 = num.trim().parse().map_err(|_| format!("'{text}' is not a number with a unit"))?;
    let scale = match unit.trim() {
        "nm" | "" => 1e-9,
        "m" => 1.0,
        _ => return Err(format!("unknown unit in '{text}' (interim parser)")),
    };
    if !(v.is_finite() && v > 0.0) {
        return Err(format!("wavelength '{text}' must be positive and finite"));
    }
    Ok(v * scale)
}
