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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lists_split_on_commas_and_whitespace() {
        assert_eq!(tokens(" 1, 2 ,3\t4\n,,5 "), ["1", "2", "3", "4", "5"]);
        assert_eq!(floats("1e-3, -2.5").unwrap(), [1e-3, -2.5]);
        assert!(float("inf").is_err() && float("NaN").is_err() && float("1.0x").is_err());
        assert_eq!(vec3("1 2 3").unwrap(), DVec3::new(1.0, 2.0, 3.0));
        assert!(vec3("1 2").is_err());
        assert!(boolean("TRUE").unwrap() && !boolean("false").unwrap() && boolean("1").is_err());
        assert!(integer("7").is_ok() && integer("7.0").is_err());
    }
}
