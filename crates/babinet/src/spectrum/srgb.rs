//! sRGB (IEC 61966-2-1:1999): linear RGB ↔ CIE 1931 XYZ with the D65 white, and the transfer
//! function. The matrices are the exact ones implied by the standard's primaries
//! (0.64, 0.33), (0.30, 0.60), (0.15, 0.06) and white (0.3127, 0.3290), to 7 digits; the
//! standard itself prints them rounded to 4 digits.

/// XYZ → linear sRGB.
#[rustfmt::skip]
pub const XYZ_TO_SRGB: [[f64; 3]; 3] = [
    [ 3.2404542, -1.5371385, -0.4985314],
    [-0.9692660,  1.8760108,  0.0415560],
    [ 0.0556434, -0.2040259,  1.0572252],
];

/// Linear sRGB → XYZ (inverse of [`XYZ_TO_SRGB`]; the Y row is the sRGB luminance weights).
#[rustfmt::skip]
pub const SRGB_TO_XYZ: [[f64; 3]; 3] = [
    [0.4124564, 0.3575761, 0.1804375],
    [0.2126729, 0.7151522, 0.0721750],
    [0.0193339, 0.1191920, 0.9503041],
];

/// Linear segment threshold of the encoding (IEC 61966-2-1 §5.2), in linear units.
const ENCODE_LINEAR_LIMIT: f64 = 0.0031308;
/// Linear segment threshold of the decoding, in encoded units (12.92 · 0.0031308 ≈ 0.04045).
const DECODE_LINEAR_LIMIT: f64 = 0.04045;
const LINEAR_SLOPE: f64 = 12.92;
const GAMMA: f64 = 2.4;
const OFFSET: f64 = 0.055;

fn mul(m: &[[f64; 3]; 3], v: [f64; 3]) -> [f64; 3] {
    [0, 1, 2].map(|r| m[r][0] * v[0] + m[r][1] * v[1] + m[r][2] * v[2])
}

/// Linear sRGB (IEC 61966-2-1, D65 white) from CIE 1931 XYZ.
pub fn xyz_to_linear_srgb(xyz: [f64; 3]) -> [f64; 3] {
    mul(&XYZ_TO_SRGB, xyz)
}

/// CIE 1931 XYZ from linear sRGB.
pub fn linear_srgb_to_xyz(rgb: [f64; 3]) -> [f64; 3] {
    mul(&SRGB_TO_XYZ, rgb)
}

/// sRGB transfer function (linear → encoded, both nominally in [0, 1]). Negative input is
/// mirrored (odd extension), so out-of-gamut values stay finite and monotone.
pub fn srgb_encode(linear: f64) -> f64 {
    let a = linear.abs();
    let e = if a <= ENCODE_LINEAR_LIMIT {
        LINEAR_SLOPE * a
    } else {
        (1.0 + OFFSET) * a.powf(1.0 / GAMMA) - OFFSET
    };
    e.copysign(linear)
}

/// Inverse of [`srgb_encode`] (encoded → linear).
pub fn srgb_decode(encoded: f64) -> f64 {
    let a = encoded.abs();
    let l = if a <= DECODE_LINEAR_LIMIT {
        a / LINEAR_SLOPE
    } else {
        ((a + OFFSET) / (1.0 + OFFSET)).powf(GAMMA)
    };
    l.copysign(encoded)
}
