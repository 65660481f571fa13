//! Parsing of attribute values: numbers and Mitsuba's comma/space separated lists.

use glam::DVec3;

/// Splits on commas and whitespace, dropping empty pieces (Mitsuba's `string::tokenize`).
pub(crate) fn tokens(s: &str) -> Vec<&str> {
    s.split(|c: char| c == ',' || c.is_whitespace())
        .filter(|t| !t.is_empty())
        .collect()
}

/// A finite floating-point number.
pub(crate) fn float(s: &str) -> Result<f64, String> {
    let v: f64 = s
        .trim()
        .parse()
        .map_err(|_| format!("'{s}' is not a number"))?;
    if !v.is_finite() {
        return Err(format!("'{s}' is not a finite number"));
    }
    Ok(v)
}

pub(crate) fn floats(s: &str) -> Result<Vec<f64>, String> {
    tokens(s).into_iter().map(float).collect()
}

/// Exactly three numbers ("x y z" or "x, y, z").
pub(crate) fn vec3(s: &str) -> Result<DVec3, String> {
    match floats(s)?.as_slice() {
        [x, y, z] => Ok(DVec3::new(*x, *y, *z)),
        other => Err(format!(
            "expected 3 numbers in '{s}', found {}",
            other.len()
        )),
    }
}

pub(crate) fn integer(s: &str) -> Result<i64, String> {
    s.trim()
        .parse()
        .map_err(|_| format!("'{s}' is not an integer"))
}

/// "true" / "false", case-insensitive like Mitsuba.
pub(crate) fn boolean(s: &str) -> Result<bool, String> {
    match s.trim().to_ascii_lowercase().as_str() {
        "true" => Ok(true),
        "false" => Ok(false),
        _ => Err(format!(
            "'{s}' is not a boolean (expected \"true\" or \"false\")"
        )),
    }
}
