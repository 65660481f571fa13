//! babinet — a spectral, wave-optical path tracer.
//!
//! Propagation is ray tracing (rays are degenerate Gaussian beams, see [`integrators::PathVertex`]);
//! wave effects enter through interactions. See ARCHITECTURE.md at the repository root for the map
//! of modules, data flow and invariants.

pub mod accel;
pub mod emitters;
pub mod error;
pub mod film;
pub mod geometry;
pub mod integrators;
pub mod io;
pub mod math;
pub mod optics;
pub mod render;
pub mod rng;
pub mod scene;
pub mod sensors;
pub mod spectrum;

pub use error::{Error, Location, Result};
