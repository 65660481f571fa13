//! The `Bvh` type: storage, construction entry points and statistics. Queries live in
//! traverse.rs (rays) and ball.rs (spheres).

use super::aabb::Aabb;
use super::build::{self, BuildNode, PrimRef};
use super::packet::{TriPacket, LANES};
use super::wide::{self, WideNode};
use glam::Vec3;
use rayon::prelude::*;

/// Triangle BVH: 8-wide SoA nodes over a binned-SAH binary tree (see wide.rs for the choice of
/// layout), triangles stored in leaf order next to their original ids.
///
/// Non-finite triangles (any NaN/∞ coordinate) are left out: they can never be hit or queried.
#[derive(Clone, Default)]
pub struct Bvh {
    pub(super) nodes: Vec<WideNode>,
    /// Leaf triangles, four per packet; each leaf owns whole packets.
    pub(super) packets: Vec<TriPacket>,
    /// Number of (finite) triangles stored.
    triangles: usize,
    bounds: Aabb,
}

/// Summarises instead of dumping every node (a 1 M-triangle BVH is ~50 MB).
impl std::fmt::Debug for Bvh {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Bvh")
            .field("triangles", &self.triangles)
            .field("nodes", &self.nodes.len())
            .field("packets", &self.packets.len())
            .field("bounds", &self.bounds)
            .finish()
    }
}

/// Size and shape of a built BVH.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BvhStats {
    /// Triangles in the tree (non-finite ones are dropped).
    pub triangles: usize,
    /// Wide (8-child) nodes.
    pub nodes: usize,
    /// Leaves (one per occupied leaf lane).
    pub leaves: usize,
    /// Deepest leaf, in wide-node levels (root = 1).
    pub depth: usize,
    /// Bytes of node and triangle storage.
    pub memory_bytes: usize,
    /// SAH cost of the wide tree: expected node visits + packet tests of a random ray that hits
    /// the root box (Goldsmith & Salmon 1987 / MacDonald & Booth 1990).
    pub sah_cost: f64,
}

impl Bvh {
    /// Builds in parallel on the current rayon pool. Primitive id = index in `triangles`.
    ///
    /// # Panics
    /// If `triangles.len() > u32::MAX` (ids are u32).
    pub fn build(triangles: &[[Vec3; 3]]) -> Bvh {
        Self::build_with(triangles, true)
    }

    /// Builds on the calling thread only (`parallel = false`) or with rayon.
    pub fn build_with(triangles: &[[Vec3; 3]], parallel: bool) -> Bvh {
        assert!(
            u32::try_from(triangles.len()).is_ok(),
            "Bvh: more than u32::MAX triangles"
        );
        let make = |(i, t): (usize, &[Vec3; 3])| {
            let finite = t.iter().all(|v| v.is_finite());
            finite.then(|| PrimRef::new(Aabb::of_triangle(t), i as u32))
        };
        let mut prims: Vec<PrimRef> = if parallel {
            triangles.par_iter().enumerate().filter_map(make).collect()
        } else {
            triangles.iter().enumerate().filter_map(make).collect()
        };
        if prims.is_empty() {
            return Bvh::default();
        }
        let root = build::build(&mut prims, parallel);
        let mut packets = Vec::with_capacity(prims.len().div_ceil(LANES) * 5 / 4);
        let nodes = wide::collapse(&root, &mut |start, count| {
            let first = packets.len() as u32;
            for chunk in prims[start as usize..(start + count) as usize].chunks(LANES) {
                let mut pk = TriPacket::EMPTY;
                for (lane, p) in chunk.iter().enumerate() {
                    pk.set(lane, &triangles[p.id as usize], p.id);
                }
                packets.push(pk);
            }
            (first, packets.len() as u32 - first)
        });
        let bounds = root.bounds();
        root_free(root);
        Bvh {
            nodes,
            packets,
            triangles: prims.len(),
            bounds,
        }
    }

    /// Bounds of all (finite) triangles; empty (`lo > hi`) for an empty BVH.
    pub fn bounds(&self) -> (Vec3, Vec3) {
        (self.bounds.lo.into(), self.bounds.hi.into())
    }

    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    pub fn stats(&self) -> BvhStats {
        let mut s = BvhStats {
            triangles: self.triangles,
            nodes: self.nodes.len(),
            leaves: 0,
            depth: 0,
            memory_bytes: self.nodes.len() * std::mem::size_of::<WideNode>()
                + self.packets.len() * std::mem::size_of::<TriPacket>(),
            sah_cost: 0.0,
        };
        if self.nodes.is_empty() {
            return s;
        }
        let root_area = self.bounds.half_area() as f64;
        let mut stack = vec![(0u32, 1usize, root_area)];
        while let Some((n, depth, area)) = stack.pop() {
            s.depth = s.depth.max(depth);
            if root_area > 0.0 {
                s.sah_cost += area / root_area;
            }
            let node = &self.nodes[n as usize];
            for i in 0..wide::WIDTH {
                let b = node.lane_box(i);
                if b.is_empty() {
                    continue;
                }
                if node.count[i] > 0 {
                    s.leaves += 1;
                    if root_area > 0.0 {
                        // Cost per packet test (four triangles at once).
                        s.sah_cost += b.half_area() as f64 / root_area * node.count[i] as f64;
                    }
                } else {
                    stack.push((node.child[i], depth + 1, b.half_area() as f64));
                }
            }
        }
        s
    }
}

/// Frees the binary tree iteratively: dropping a degenerate, deep tree recursively could
/// overflow the stack.
fn root_free(root: BuildNode) {
    let mut stack = vec![root];
    while let Some(n) = stack.pop() {
        if let BuildNode::Inner { children, .. } = n {
            let [a, b] = *children;
            stack.push(a);
            stack.push(b);
        }
    }
}
