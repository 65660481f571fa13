//! Display transforms: exposure, clamping to [0, 1] and sRGB encoding (IEC 61966-2-1).

use crate::spectrum::srgb_encode;

/// Linear RGB → 8-bit sRGB with exposure `2^ev`; NaN maps to 0.
pub fn to_srgb8(rgb: &[[f64; 3]], ev: f64) -> Vec<[u8; 3]> {
    let scale = ev.exp2();
    rgb.iter()
        .map(|p| {
            p.map(|c| {
                if c.is_nan() {
                    0
                } else {
                    (srgb_encode((c * scale).clamp(0.0, 1.0)) * 255.0 + 0.5) as u8
                }
            })
        })
        .collect()
}

/// Exposure (EV) that maps the `quantile` of the per-pixel maximum channel to 1; for
/// non-imaging (irradiance, monochrome radio) renders whose absolute scale is arbitrary.
pub fn auto_exposure(rgb: &[[f64; 3]], quantile: f64) -> f64 {
    let mut v: Vec<f64> = rgb
        .iter()
        .map(|p| p[0].max(p[1]).max(p[2]))
        .filter(|x| x.is_finite() && *x > 0.0)
        .collect();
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
    fn clamps_and_encodes() {
        let px = to_srgb8(&[[0.0, 1.0, 2.0], [0.18, f64::NAN, -1.0]], 0.0);
        assert_eq!(px[0], [0, 255, 255]);
        // 18 % grey encodes to ≈ 0.4613 → 118.
        assert_eq!(px[1], [118, 0, 0]);
        assert_eq!(to_srgb8(&[[0.5, 0.5, 0.5]], 1.0)[0], [255, 255, 255]);
    }

    #[test]
    fn auto_exposure_maps_quantile_to_white() {
        let v: Vec<[f64; 3]> = (1..=100).map(|i| [i as f64 * 0.01, 0.0, 0.0]).collect();
        assert!((auto_exposure(&v, 1.0) - 0.0).abs() < 1e-12);
        assert!((auto_exposure(&[[0.25, 0.0, 0.0]], 0.5) - 2.0).abs() < 1e-12);
    }
}
