//! Small numerical building blocks shared by every module.

pub mod chi2;
pub mod distribution;
pub mod frame;
pub mod isa;
pub mod warp;

pub use distribution::Distribution1D;
pub use frame::Frame;
pub use glam::{DVec2, DVec3, Vec3, Vec3A};

/// Speed of light in vacuum, m/s (SI definition, exact).
pub const SPEED_OF_LIGHT: f64 = 299_792_458.0;
