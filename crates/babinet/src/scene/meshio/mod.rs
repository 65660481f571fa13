//! Triangle-mesh file readers (PLY, Wavefront OBJ). They return the mesh exactly as stored, in the
//! file's own frame; the scene loader applies `to_world`, normal handling and validation.
//!
//! Every error is an [`Error::Parse`] whose [`Location`] names the file, the line (0 inside binary
//! PLY data, where the message gives the byte offset) and the element ("PLY header line 4",
//! "OBJ statement 'f'"…).

mod obj;
mod ply;

pub use obj::{load_obj, parse_obj};
pub use ply::{load_ply, parse_ply};

use crate::error::{Error, Location, Result};
use crate::geometry::TriangleMesh;
use std::path::Path;

/// Loads a mesh, choosing the reader from the extension (`.ply` or `.obj`, case-insensitive).
pub fn load_mesh(path: &Path) -> Result<TriangleMesh> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match ext.as_deref() {
        Some("ply") => load_ply(path),
        Some("obj") => load_obj(path),
        _ => Err(Error::parse(
            Location {
                file: path.to_path_buf(),
                element: "mesh file name".into(),
                ..Default::default()
            },
            "unknown mesh format (expected a .ply or .obj extension)",
        )),
    }
}

fn read_file(path: &Path) -> Result<Vec<u8>> {
    std::fs::read(path).map_err(|e| Error::io(path, e))
}

/// Vertex-index lists of any length become a triangle fan (v0, vᵢ, vᵢ₊₁), like Mitsuba's readers.
fn push_fan(indices: &mut Vec<[u32; 3]>, polygon: &[u32]) {
    for i in 1..polygon.len().saturating_sub(1) {
        indices.push([polygon[0], polygon[i], polygon[i + 1]]);
    }
}

/// Upper bound for `Vec::with_capacity` from counts declared in a file, so that a corrupt header
/// cannot request a huge allocation before the data runs out.
const MAX_PREALLOCATION: usize = 1 << 20;
