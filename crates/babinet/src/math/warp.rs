//! Warps from the unit square to common domains, with their densities (pbrt-v4 §A.5).

use glam::{DVec2, DVec3};
use std::f64::consts::{FRAC_1_PI, PI};

/// Concentric map of the unit square to the unit disk (Shirley & Chiu 1997): low distortion.
pub fn square_to_disk_concentric(u: DVec2) -> DVec2 {
    let o = 2.0 * u - DVec2::ONE;
    if o.x == 0.0 && o.y == 0.0 {
        return DVec2::ZERO;
    }
    let (r, theta) = if o.x.abs() > o.y.abs() {
        (o.x, std::f64::consts::FRAC_PI_4 * (o.y / o.x))
    } else {
        (
            o.y,
            std::f64::consts::FRAC_PI_2 - std::f64::consts::FRAC_PI_4 * (o.x / o.y),
        )
    };
    r * DVec2::new(theta.cos(), theta.sin())
}

/// Cosine-weighted hemisphere around +z (Malley's method); density cosθ/π.
pub fn square_to_cosine_hemisphere(u: DVec2) -> DVec3 {
    let d = square_to_disk_concentric(u);
    let z = (1.0 - d.length_squared()).max(0.0).sqrt();
    DVec3::new(d.x, d.y, z)
}

pub fn cosine_hemisphere_pdf(cos_theta: f64) -> f64 {
    if cos_theta > 0.0 {
        cos_theta * FRAC_1_PI
    } else {
        0.0
    }
}

/// Uniform direction on the unit sphere; density 1/(4π).
pub fn square_to_uniform_sphere(u: DVec2) -> DVec3 {
    let z = 1.0 - 2.0 * u.x;
    let r = (1.0 - z * z).max(0.0).sqrt();
    let phi = 2.0 * PI * u.y;
    DVec3::new(r * phi.cos(), r * phi.sin(), z)
}

pub const UNIFORM_SPHERE_PDF: f64 = 0.25 * FRAC_1_PI;

/// Uniform direction in a cone of half-angle acos(cos_max) around +z; density 1/(2π(1−cos_max)).
pub fn square_to_uniform_cone(u: DVec2, cos_max: f64) -> DVec3 {
    let cos_t = 1.0 - u.x * (1.0 - cos_max);
    let sin_t = (1.0 - cos_t * cos_t).max(0.0).sqrt();
    let phi = 2.0 * PI * u.y;
    DVec3::new(sin_t * phi.cos(), sin_t * phi.sin(), cos_t)
}

/// Uniform barycentrics (b1, b2) on a triangle (Heitz 2019, "A Low-Distortion Map Between
/// Triangle and Square"); the point is (1−b1−b2)·p0 + b1·p1 + b2·p2.
pub fn square_to_triangle(u: DVec2) -> DVec2 {
    let (b0, b1);
    if u.y > u.x {
        b0 = u.x / 2.0;
        b1 = u.y - b0;
    } else {
        b1 = u.y / 2.0;
        b0 = u.x - b1;
    }
    DVec2::new(b1, 1.0 - b0 - b1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cosine_hemisphere_is_unit_and_upper() {
        for i in 0..64 {
            for j in 0..64 {
                let u = DVec2::new((i as f64 + 0.5) / 64.0, (j as f64 + 0.5) / 64.0);
                let d = square_to_cosine_hemisphere(u);
                assert!((d.length() - 1.0).abs() < 1e-12 && d.z >= 0.0);
            }
        }
    }

    #[test]
    fn triangle_map_stays_inside() {
        for i in 0..32 {
            for j in 0..32 {
                let b = square_to_triangle(DVec2::new(i as f64 / 31.0, j as f64 / 31.0));
                assert!(b.x >= -1e-15 && b.y >= -1e-15 && b.x + b.y <= 1.0 + 1e-15);
            }
        }
    }
}
