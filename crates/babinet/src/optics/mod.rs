//! Light–matter interactions. Surface BSDFs now; free-space diffraction (fsd/), UTD wedges and
//! polarization join here as the interaction set a hit point offers to the integrator.

pub mod bsdf;
pub mod fsd;
