//! The 4-wide BVH the queries traverse, collapsed from the binary SAH tree.
//!
//! Why 4-wide SoA: one node holds the boxes of four children as `[axis][lane]` arrays, so a ray (or
//! a ball) is tested against all four with a few SSE instructions and one 128-byte, cache-line
//! aligned load; the tree has about half the levels of the binary one. This is the layout Embree's
//! BVH4 uses (Wald et al. 2014, "Embree: A Kernel Framework for Efficient CPU Ray Tracing", §4);
//! 8-wide would need AVX, which the default x86_64 target does not enable. The collapse follows
//! the greedy rule of Wald, Benthin, Boulos 2008 ("Getting Rid of Packets", RT'08): open the child
//! with the largest surface area until four children are collected.
//!
//! Why our own BVH rather than the `obvhs` crate (8-wide, compressed): the engine needs kernels
//! obvhs does not have in this form (the watertight packet test, the exact ball query, later cone
//! queries) and tests that compare every query bit for bit with brute force; owning the layout
//! keeps those simple. On the 1 M-triangle benchmark this design reaches 0.6× Embree 4's
//! single-ray throughput (docs/performance.md); obvhs was not benchmarked.

use super::aabb::Aabb;
use super::build::{BuildNode, MAX_SAH_DEPTH};

/// Lanes per node.
pub const WIDTH: usize = 4;
/// Binary depth ≤ MAX_SAH_DEPTH + 32 (see build.rs); a 4-wide node pushes at most WIDTH−1
/// entries per level on top of the one being processed.
pub const STACK_SIZE: usize = (WIDTH - 1) * (MAX_SAH_DEPTH as usize + 32) + 1;

/// Four child boxes in SoA layout. Empty lanes have `lo = +∞`, `hi = −∞`: every test misses them.
#[derive(Debug, Clone, Copy)]
#[repr(C, align(64))]
pub struct Node4 {
    pub lo: [[f32; WIDTH]; 3],
    pub hi: [[f32; WIDTH]; 3],
    /// Inner child: index into the node array. Leaf: first triangle packet of its range.
    pub child: [u32; WIDTH],
    /// 0 for an inner child (or empty lane), else the leaf's packet count.
    pub count: [u32; WIDTH],
}

impl Node4 {
    const EMPTY: Node4 = Node4 {
        lo: [[f32::INFINITY; WIDTH]; 3],
        hi: [[f32::NEG_INFINITY; WIDTH]; 3],
        child: [u32::MAX; WIDTH],
        count: [0; WIDTH],
    };

    fn set_lane(&mut self, i: usize, b: &Aabb, child: u32, count: u32) {
        for a in 0..3 {
            self.lo[a][i] = b.lo[a];
            self.hi[a][i] = b.hi[a];
        }
        self.child[i] = child;
        self.count[i] = count;
    }
}

/// Collapses a binary tree into 4-wide nodes (depth-first order, root at index 0). A root leaf
/// becomes a node with one occupied lane, so traversal always starts at an inner node.
/// `leaf(start, count)` stores the triangles of a binary leaf and returns the lane's
/// `(child, count)` (first packet, packet count).
pub fn collapse(root: &BuildNode, leaf: &mut impl FnMut(u32, u32) -> (u32, u32)) -> Vec<Node4> {
    let mut nodes = Vec::new();
    match root {
        BuildNode::Leaf {
            bounds,
            start,
            count,
        } => {
            let mut n = Node4::EMPTY;
            let (c, k) = leaf(*start, *count);
            n.set_lane(0, bounds, c, k);
            nodes.push(n);
        }
        BuildNode::Inner { .. } => {
            emit(root, &mut nodes, leaf);
        }
    }
    nodes
}

/// Writes the 4-wide node for binary inner node `b`, returns its index.
fn emit(
    b: &BuildNode,
    nodes: &mut Vec<Node4>,
    leaf: &mut impl FnMut(u32, u32) -> (u32, u32),
) -> u32 {
    let mut kids: Vec<&BuildNode> = match b {
        BuildNode::Inner { children, .. } => vec![&children[0], &children[1]],
        BuildNode::Leaf { .. } => unreachable!("emit is only called on inner nodes"),
    };
    while kids.len() < WIDTH {
        let best = kids
            .iter()
            .enumerate()
            .filter(|(_, k)| matches!(k, BuildNode::Inner { .. }))
            .max_by(|a, b| {
                a.1.bounds()
                    .half_area()
                    .total_cmp(&b.1.bounds().half_area())
            })
            .map(|(i, _)| i);
        let Some(i) = best else { break };
        let BuildNode::Inner { children, .. } = kids.swap_remove(i) else {
            unreachable!()
        };
        kids.push(&children[0]);
        kids.push(&children[1]);
    }
    let index = nodes.len();
    nodes.push(Node4::EMPTY);
    for (lane, k) in kids.iter().enumerate() {
        let (child, count) = match k {
            BuildNode::Leaf { start, count, .. } => leaf(*start, *count),
            BuildNode::Inner { .. } => (emit(k, nodes, leaf), 0),
        };
        nodes[index].set_lane(lane, &k.bounds(), child, count);
    }
    index as u32
}
