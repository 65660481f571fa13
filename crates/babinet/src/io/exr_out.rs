//! OpenEXR output (linear, float32, uncompressed-free: ZIP compression by the `exr` crate).

use crate::error::{Error, Result};
use exr::prelude::*;
use std::path::Path;

fn exr_error(path: &Path, e: exr::error::Error) -> Error {
    Error::io(path, std::io::Error::other(e.to_string()))
}

/// Writes linear RGB, row-major from the top-left pixel, as float32 (converted per pixel: no
/// copy of the image).
pub fn write_exr_rgb(path: &Path, width: u32, height: u32, rgb: &[[f64; 3]]) -> Result<()> {
    assert_eq!(rgb.len(), width as usize * height as usize);
    let w = width as usize;
    write_rgb_file(path, w, height as usize, |x, y| {
        let p = rgb[y * w + x];
        (p[0] as f32, p[1] as f32, p[2] as f32)
    })
    .map_err(|e| exr_error(path, e))
}

/// Writes one linear channel named `Y`, as float32 (converted per pixel).
pub fn write_exr_mono(path: &Path, width: u32, height: u32, values: &[f64]) -> Result<()> {
    assert_eq!(values.len(), width as usize * height as usize);
    let w = width as usize;
    let channels = SpecificChannels::build()
        .with_channel("Y")
        .with_pixel_fn(|pos: Vec2<usize>| (values[pos.y() * w + pos.x()] as f32,));
    let image = Image::from_channels((w, height as usize), channels);
    image.write().to_file(path).map_err(|e| exr_error(path, e))
}
