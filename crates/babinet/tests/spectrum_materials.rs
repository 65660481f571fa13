//! Named dielectric IORs and conductor spectra.

use babinet::spectrum::materials::{conductor_names, named_conductor, named_ior};

#[test]
fn mitsuba_dielectric_table() {
    // Mitsuba 3, include/mitsuba/render/ior.h.
    let expected = [
        ("vacuum", 1.0),
        ("helium", 1.000036),
        ("hydrogen", 1.000132),
        ("air", 1.000277),
        ("carbon dioxide", 1.00045),
        ("water", 1.333),
        ("acetone", 1.36),
        ("ethanol", 1.361),
        ("carbon tetrachloride", 1.461),
        ("glycerol", 1.4729),
        ("benzene", 1.501),
        ("silicone oil", 1.52045),
        ("bromine", 1.661),
        ("water ice", 1.31),
        ("fused quartz", 1.458),
        ("pyrex", 1.47),
        ("acrylic glass", 1.49),
        ("polypropylene", 1.49),
        ("bk7", 1.5046),
        ("sodium chloride", 1.544),
        ("amber", 1.55),
        ("pet", 1.575),
        ("diamond", 2.419),
    ];
    for (name, v) in expected {
        assert_eq!(named_ior(name), Some(v), "{name}");
    }
    assert_eq!(named_ior("BK7"), Some(1.5046));
    assert_eq!(named_ior("Water Ice"), Some(1.31));
    assert_eq!(named_ior("unobtainium"), None);
}

#[test]
fn conductors_cover_the_visible_with_measured_values() {
    for name in ["Au", "Ag", "Cu", "Al", "Cr"] {
        let (eta, k) = named_conductor(name).unwrap_or_else(|| panic!("{name}"));
        for i in 0..=47 {
            let l = (360.0 + 10.0 * i as f64) * 1e-9;
            let (e, kk) = (eta.eval(l), k.eval(l));
            assert!(
                e > 0.0 && e < 5.0 && kk > 0.5 && kk < 10.0,
                "{name} at {l}: {e} + {kk}i"
            );
        }
        // Held constant beyond the measured range.
        assert_eq!(eta.eval(0.1), eta.eval(2e-6));
    }
    // Johnson & Christy 1972 at 0.6168 µm (tabulated row): Au 0.21 + 3.272i, Ag 0.06 + 4.152i.
    let (eta, k) = named_conductor("Au").unwrap();
    assert!((eta.eval(616.8e-9) - 0.21).abs() < 1e-12 && (k.eval(616.8e-9) - 3.272).abs() < 1e-12);
    // Mitsuba's own Au.eta.spd (luxpop data) gives 0.194 at 619.9 nm and 0.236 at 590.4 nm; the
    // two measurements agree to a few hundredths.
    assert!((eta.eval(619.9e-9) - 0.194).abs() < 0.03);
    assert!((eta.eval(590.4e-9) - 0.236).abs() < 0.05);
    // Normal-incidence reflectance ((n−1)² + k²)/((n+1)² + k²) of silver at 550 nm is ≈ 0.98,
    // aluminium ≈ 0.92 (textbook values).
    let r = |name: &str, l: f64| {
        let (eta, k) = named_conductor(name).unwrap();
        let (n, k) = (eta.eval(l), k.eval(l));
        ((n - 1.0).powi(2) + k * k) / ((n + 1.0).powi(2) + k * k)
    };
    assert!((r("Ag", 550e-9) - 0.98).abs() < 0.01);
    assert!((r("Al", 550e-9) - 0.92).abs() < 0.01);
    // Gold is yellow: much more reflective in the red than in the blue.
    assert!(r("Au", 650e-9) > r("Au", 450e-9) + 0.4);
}

#[test]
fn none_is_a_perfect_mirror() {
    let (eta, k) = named_conductor("none").unwrap();
    // Complex IOR n = 0 + 1i: |(cos θ − n)/(cos θ + n)|² = (cos²θ + 1)/(cos²θ + 1) = 1.
    for i in 0..=10 {
        let c = i as f64 / 10.0;
        let (n, kk) = (eta.eval(500e-9), k.eval(500e-9));
        let rs = ((c - n).powi(2) + kk * kk) / ((c + n).powi(2) + kk * kk);
        assert!((rs - 1.0).abs() < 1e-12);
    }
    assert!(named_conductor("Unobtainium").is_none());
    assert!(conductor_names().any(|n| n == "none"));
}
