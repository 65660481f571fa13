//! Geometry: triangle meshes, affine transforms, analytic-shape tessellation, edge adjacency.

pub mod adjacency;
pub mod mesh;
pub mod shapes;
pub mod transform;

pub use adjacency::EdgeAdjacency;
pub use mesh::TriangleMesh;
pub use transform::Transform;
