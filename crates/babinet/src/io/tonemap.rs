//! Display transforms: exposure, clamping and the sRGB transfer function (IEC 61966-2-1).

/// sRGB encoding of a linear value in [0, 1] (IEC 61966-2-1 §5.2).
pub fn srgb_encode(linear: f64) -> f64 {
    let v = linear.clamp(0.0, 1.0);
    if v <= 0.003_130_8 {
        12.92 * v
    } else {
        1.055 * v.powf(1.0 / 2.4) - 0.055
    }
}

/// Linear RGB → 8-bit sRGB with exposure `2^ev`; NaN maps to 0.
pub fn to_srgb8(rgb: &[[f64; 3]], ev: f64) -> Vec<[u8; 3]> {
    let scale = ev.exp2();
    rgb.iter()
        .map(|p| p.map(|c| if c.is_nan() { 0 } else { (srgb_encode(c * scale) * 255.0 + 0.5) as u8 }))
        .collect()
}

/// Exposure (EV) that maps the `quantile` of the per-pixel maximum channel to 1; for
/// non-imaging (irradiance, monochrome radio) renders whose absolute scale is arbitrary.
pub fn auto_exposure(rgb: &[[f64; 3]], quantile: f64) -> f64 {
    let mut v: Vec<f64> = rgb.iter().map(|p| p[0].max(p[1]).max(p[2])).filter(|x| x.is_finite() && *x > 0.0).collect();
    if v.is_empty() {
        return 0.0;
    }
    v.sort_by(f64::total_cmp);
    let k = ((v.len() - 1) as f64 * quantile.clamp(0.0, 1.0)).round() as usize;
    -v[k].log2()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn srgb_known_values() {
        assert_eq!(srgb_encode(0.0), 0.0);
        assert!((srgb_encode(1.0) - 1.0).abs() < 1e-12);
        // 18 % grey encodes to ≈ 0.4613 (IEC 61966-2-1 curve).
        assert!((srgb_encode(0.18) - 0.46135).abs() < 1e-4);
        // Continuity at the linear/power junction.
        assert!((12.92 * 0.003_130_8 - (1.055 * 0.003_130_8f64.powf(1.0 / 2.4) - 0.055)).abs() < 1e-6);
    }
}
