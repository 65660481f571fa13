//! Pinhole camera in Mitsuba 3's conventions: camera space has +z forward, +y up and +x to the
//! *left* of the image, so image column 0 looks toward +x. Pixel (0, 0) is the top-left corner.

use super::{FovAxis, SensorDesc};
use crate::error::{Error, Result};
use crate::geometry::Transform;
use glam::{DVec2, DVec3};

/// A primary ray: unit direction, valid for t in (t_min, t_max).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CameraRay {
    pub origin: DVec3,
    pub dir: DVec3,
    pub t_min: f64,
    pub t_max: f64,
}

#[derive(Debug, Clone)]
pub struct PerspectiveCamera {
    to_world: Transform,
    width: u32,
    height: u32,
    /// tan of the half field of view along image x and y.
    tan_half: DVec2,
    near_clip: f64,
    far_clip: f64,
}

impl PerspectiveCamera {
    pub fn new(desc: &SensorDesc) -> Result<Self> {
        let (w, h) = (desc.film.width, desc.film.height);
        if w == 0 || h == 0 {
            return Err(Error::invalid(
                "film",
                format!("size {w}×{h} must be at least 1×1"),
            ));
        }
        if !(desc.fov_deg > 0.0 && desc.fov_deg < 180.0) {
            return Err(Error::invalid(
                "sensor",
                format!("fov {}° must lie in (0°, 180°)", desc.fov_deg),
            ));
        }
        if !(desc.near_clip > 0.0 && desc.far_clip > desc.near_clip) {
            return Err(Error::invalid(
                "sensor",
                format!(
                    "clip planes near={} far={} need 0 < near < far",
                    desc.near_clip, desc.far_clip
                ),
            ));
        }
        let (wf, hf) = (w as f64, h as f64);
        let t = (0.5 * desc.fov_deg.to_radians()).tan();
        let axis = match desc.fov_axis {
            FovAxis::Smaller if w <= h => FovAxis::X,
            FovAxis::Smaller => FovAxis::Y,
            FovAxis::Larger if w >= h => FovAxis::X,
            FovAxis::Larger => FovAxis::Y,
            a => a,
        };
        let tan_half = match axis {
            FovAxis::X => DVec2::new(t, t * hf / wf),
            FovAxis::Y => DVec2::new(t * wf / hf, t),
            _ => {
                let diag = (wf * wf + hf * hf).sqrt();
                DVec2::new(t * wf / diag, t * hf / diag)
            }
        };
        Ok(PerspectiveCamera {
            to_world: desc.to_world,
            width: w,
            height: h,
            tan_half,
            near_clip: desc.near_clip,
            far_clip: desc.far_clip,
        })
    }

    pub fn resolution(&self) -> (u32, u32) {
        (self.width, self.height)
    }

    /// The ray through film position `pos` in pixel units ((0,0) top-left, (w,h) bottom-right).
    pub fn ray(&self, pos: DVec2) -> CameraRay {
        let fx = pos.x / self.width as f64;
        let fy = pos.y / self.height as f64;
        let local = DVec3::new(
            (1.0 - 2.0 * fx) * self.tan_half.x,
            (1.0 - 2.0 * fy) * self.tan_half.y,
            1.0,
        );
        let len = local.length();
        let dir = self.to_world.vector(local).normalize();
        // Clip planes are distances along local z; along the unit ray they scale by 1/cos.
        CameraRay {
            origin: self.to_world.point(DVec3::ZERO),
            dir,
            t_min: self.near_clip * len,
            t_max: self.far_clip * len,
        }
    }
}
