//! Pinhole camera in Mitsuba 3's conventions: camera space has +z forward, +y up and +x to the
//! *left* of the image, so image column 0 looks toward +x. Pixel (0, 0) is the top-left corner.

use super::{FovAxis, SensorDesc, SensorKind};
use crate::error::{Error, Result};
use crate::geometry::Transform;
use glam::{DMat3, DVec2, DVec3};

/// A primary ray: unit direction, valid for t in (t_min, t_max).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CameraRay {
    pub origin: DVec3,
    pub dir: DVec3,
    pub t_min: f64,
    pub t_max: f64,
}

/// A world point seen by the camera (light tracing's connection to the sensor).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CameraConnection {
    /// Pixel index y·W + x the point projects to.
    pub pixel: usize,
    /// Film position in pixel units ((0,0) top-left), as [`PerspectiveCamera::ray`] takes it.
    pub raster: DVec2,
    /// The camera (pinhole) position in world space.
    pub position: DVec3,
    /// Importance factor: see [`PerspectiveCamera::connect`].
    pub importance: f64,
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
        let SensorKind::Perspective {
            to_world,
            fov_deg,
            fov_axis,
            near_clip,
            far_clip,
        } = desc.kind
        else {
            return Err(Error::invalid("sensor", "not a perspective camera"));
        };
        let (w, h) = (desc.film.width, desc.film.height);
        if w == 0 || h == 0 {
            return Err(Error::invalid(
                "film",
                format!("size {w}×{h} must be at least 1×1"),
            ));
        }
        if !(fov_deg > 0.0 && fov_deg < 180.0) {
            return Err(Error::invalid(
                "sensor",
                format!("fov {}° must lie in (0°, 180°)", fov_deg),
            ));
        }
        if !(near_clip > 0.0 && far_clip > near_clip) {
            return Err(Error::invalid(
                "sensor",
                format!(
                    "clip planes near={} far={} need 0 < near < far",
                    near_clip, far_clip
                ),
            ));
        }
        let (wf, hf) = (w as f64, h as f64);
        let t = (0.5 * fov_deg.to_radians()).tan();
        let axis = match fov_axis {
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
            to_world,
            width: w,
            height: h,
            tan_half,
            near_clip,
            far_clip,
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

    /// Light-tracing connection (pbrt-v3 `PerspectiveCamera::Sample_Wi`, Mitsuba
    /// `sample_direction`): for a world point `p`, the pixel it projects to (None if outside the
    /// image, behind the camera or outside the clip range), the camera position, and the
    /// importance factor such that splatting
    ///
    /// ```text
    ///     beta · f · |cos θ_p| / dist² · importance
    /// ```
    ///
    /// into that pixel, for N = spp · W · H light paths, with pixel value = splat sum / spp,
    /// estimates the same pixel mean radiance the path tracer computes.
    ///
    /// Derivation. The path tracer's pixel j is V_j = (1/A_pix) ∫_pixel L(s) ds over film
    /// positions s on the local plane z = 1 (A_film = 4 tan(fov_x/2) tan(fov_y/2), A_pix =
    /// A_film/(W·H)). For a rigid camera ds = dω / cos³θ (θ from the optical axis), and
    /// dω = |cos θ_p| dA_p / dist², so V_j = ∫ L(p→camera) |cos θ_p| / dist² · 1/(A_pix cos³θ) dA_p
    /// over the points seen in pixel j. pbrt's We = 1/(A_film cos⁴θ) is per unit film area with
    /// the camera-side cos θ of the measurement equation left out: We·cos θ = 1/(A_film cos³θ).
    /// Spreading the 1/A_pix = W·H/A_film over W·H pixels' worth of light paths (N = spp·W·H,
    /// divided by spp) gives importance = 1/(A_film cos³θ). For a general (non-rigid) linear part
    /// M of `to_world`, ds/dω = |M (s, 1)|³ / |det M| replaces 1/cos³θ (which it equals when M is
    /// a rotation).
    /// Density over solid angle, normalised over the whole film, with which pixel-uniform camera
    /// rays take world direction `dir` (pbrt-v3 `PerspectiveCamera::Pdf_We`): (ds/dω)/A_film,
    /// the same factor as [`PerspectiveCamera::connect`]'s importance; 0 outside the image.
    /// BDPT's MIS compares it with light-tracing densities per light path.
    pub fn direction_pdf(&self, dir: DVec3) -> f64 {
        let local = self.to_world.inverse.transform_vector3(dir);
        if local.z.is_nan() || local.z <= 0.0 {
            return 0.0;
        }
        let s = DVec2::new(local.x / local.z, local.y / local.z);
        if s.x.abs() > self.tan_half.x || s.y.abs() > self.tan_half.y {
            return 0.0;
        }
        let m = DMat3::from_mat4(self.to_world.matrix);
        let a_film = 4.0 * self.tan_half.x * self.tan_half.y;
        (m * DVec3::new(s.x, s.y, 1.0)).length().powi(3) / m.determinant().abs() / a_film
    }

    pub fn connect(&self, p: DVec3) -> Option<CameraConnection> {
        let position = self.to_world.point(DVec3::ZERO);
        let local = self.to_world.inverse.transform_point3(p);
        if local.z.is_nan() || local.z <= 0.0 {
            return None;
        }
        // The same clip test as `ray`: world distance within (near, far)·|local dir at z = 1|.
        let dist = (p - position).length();
        let len = local.length() / local.z;
        if !(dist > self.near_clip * len && dist < self.far_clip * len) {
            return None;
        }
        let s = DVec2::new(local.x / local.z, local.y / local.z);
        let fx = 0.5 * (1.0 - s.x / self.tan_half.x);
        let fy = 0.5 * (1.0 - s.y / self.tan_half.y);
        if !((0.0..1.0).contains(&fx) && (0.0..1.0).contains(&fy)) {
            return None;
        }
        let raster = DVec2::new(fx * self.width as f64, fy * self.height as f64);
        let x = (raster.x as u32).min(self.width - 1);
        let y = (raster.y as u32).min(self.height - 1);
        let m = DMat3::from_mat4(self.to_world.matrix);
        let a_film = 4.0 * self.tan_half.x * self.tan_half.y;
        let ds_domega = (m * DVec3::new(s.x, s.y, 1.0)).length().powi(3) / m.determinant().abs();
        Some(CameraConnection {
            pixel: y as usize * self.width as usize + x as usize,
            raster,
            position,
            importance: ds_domega / a_film,
        })
    }
}
