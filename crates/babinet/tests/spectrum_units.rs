//! Wavelength / frequency parsing.

use babinet::spectrum::units::parse_wavelength;

#[test]
fn parses_lengths_and_frequencies() {
    let cases: &[(&str, f64)] = &[
        ("500nm", 500e-9),
        ("500 nm", 500e-9),
        ("  632.8nm ", 632.8e-9),
        ("550", 550e-9),
        ("0.5um", 0.5e-6),
        ("0.5\u{b5}m", 0.5e-6),
        ("0.5\u{3bc}m", 0.5e-6),
        ("0.5 μm", 0.5e-6),
        ("2mm", 2e-3),
        ("10cm", 0.1),
        ("1.5m", 1.5),
        ("1e-7m", 1e-7),
        ("5E2nm", 500e-9),
        ("1.2e+3 nm", 1.2e-6),
        ("3.5GHz", 0.085_654_988),
        ("3.5 GHz", 0.085_654_988),
        ("28GHz", 299_792_458.0 / 28e9),
        ("900MHz", 299_792_458.0 / 900e6),
        ("100kHz", 2_997.924_58),
        ("1Hz", 299_792_458.0),
        ("500THz", 299_792_458.0 / 500e12),
        ("+1e9Hz", 0.299_792_458),
    ];
    for &(text, expected) in cases {
        let got = parse_wavelength(text).unwrap_or_else(|e| panic!("{text}: {e}"));
        assert!(
            (got / expected - 1.0).abs() < 1e-8,
            "{text}: {got} vs {expected}"
        );
    }
    // 3.5 GHz → 0.08565 m to the brief's 4 digits.
    assert!((parse_wavelength("3.5GHz").unwrap() - 0.08565).abs() < 5e-6);
}

#[test]
fn errors_say_what_is_wrong() {
    let cases: &[(&str, &str)] = &[
        ("", "empty"),
        ("   ", "empty"),
        ("-500nm", "positive"),
        ("0nm", "positive"),
        ("0 GHz", "positive"),
        ("NaN nm", "finite"),
        ("inf", "finite"),
        ("-inf m", "finite"),
        ("500 furlongs", "unknown unit"),
        ("500Nm", "unknown unit"),
        ("500 ghz", "unknown unit"),
        ("nm", "no number"),
        ("GHz", "no number"),
        ("1.2.3nm", "not a number"),
        ("5e nm", "unknown unit"),
        ("1e999m", "finite"),
    ];
    for &(text, needle) in cases {
        let err = parse_wavelength(text).expect_err(text);
        assert!(
            err.contains(needle),
            "'{text}': message '{err}' lacks '{needle}'"
        );
    }
}

#[test]
fn decimal_wavelengths_round_like_literals() {
    use babinet::spectrum::units::parse_wavelength;
    assert_eq!(parse_wavelength("500nm").unwrap(), 500e-9);
    assert_eq!(parse_wavelength("532nm").unwrap(), 532e-9);
    assert_eq!(parse_wavelength("0.5um").unwrap(), 0.5e-6);
    assert_eq!(parse_wavelength("10cm").unwrap(), 10e-2);
}
