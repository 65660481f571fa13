//! Image and array output: linear float32 EXR, tonemapped 8-bit sRGB PNG, NumPy `.npy`.

mod exr_out;
mod npy;
mod png_out;
pub mod tonemap;

pub use exr_out::{write_exr_mono, write_exr_rgb};
pub use npy::{write_npy_f32, write_npy_f64};
pub use png_out::write_png_rgb8;
