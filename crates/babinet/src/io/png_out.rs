//! 8-bit PNG output (already tonemapped and sRGB-encoded values).

use crate::error::{Error, Result};
use std::path::Path;

/// Writes 8-bit RGB, row-major from the top-left pixel, tagged as sRGB.
pub fn write_png_rgb8(path: &Path, width: u32, height: u32, rgb: &[[u8; 3]]) -> Result<()> {
    assert_eq!(rgb.len(), width as usize * height as usize);
    let file = std::fs::File::create(path).map_err(|e| Error::io(path, e))?;
    let mut enc = png::Encoder::new(std::io::BufWriter::new(file), width, height);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    enc.set_source_srgb(png::SrgbRenderingIntent::Perceptual);
    let to_io = |e: png::EncodingError| Error::io(path, std::io::Error::other(e.to_string()));
    let mut writer = enc.write_header().map_err(to_io)?;
    let bytes: Vec<u8> = rgb.iter().flatten().copied().collect();
    writer.write_image_data(&bytes).map_err(to_io)?;
    writer.finish().map_err(to_io)
}
