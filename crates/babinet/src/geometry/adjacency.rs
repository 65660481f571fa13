//! Mesh edge adjacency after welding coincident vertices (issue 2 §4). Filled in by the
//! geometry work; the FSD construction asks which triangles share each edge.

/// Edge → triangles table of one mesh, built once.
#[derive(Debug, Clone, Default)]
pub struct EdgeAdjacency {}
