//! Free-space diffraction (FSD) BSDF of Steinberg et al. 2024 ("A Free-Space Diffraction BSDF",
//! §4–5, Alg. 1–3), in layers that are testable without a scene:
//!
//! - [`edge_field`]: the closed-form edge-diffracted wave ψ̄_j (Eq. 23–27).
//! - [`aperture`]: Alg. 1 from a given list of candidate triangles: boundary edges, P_Ā, ψ̄(0).
//! - [`tables`]: inverse-CDF tables of the edge lobes and the constants 𝔍₁, 𝔍₂ (Eq. 33).
//! - [`lobe`]: the BSDF: clamped diffracted term, exact sampling (Alg. 2–3), powers.
//! - [`construct`]: at a hit: ball query, allocation-free early exit, Alg. 1, BSDF.
//!
//! Where and why babinet departs from the paper is written down in docs/fsd.md.

pub mod aperture;
pub mod batch;
pub mod complex;
pub mod construct;
pub mod edge_field;
pub mod lobe;
pub mod power;
pub mod screen;
pub mod tables;
mod weld;

pub use aperture::{
    has_diffracting_edge, segment_distance_to_origin, Aperture, ApertureParams, CandidateTriangle,
    EDGE_REACH_SIGMAS,
};
pub use complex::Complex;
pub use construct::{construct_at_hit, construct_from_candidates, FsdScratch};
pub use edge_field::DiffractingEdge;
pub use lobe::{FsdLobe, FsdPowers, FsdSample, DIRECTION_MAP};
pub use screen::ScreenFrame;
