//! The wide BVH the queries traverse, collapsed from the binary SAH tree.
//!
//! Why 8-wide SoA in groups of 4: one node holds the boxes of up to [`WIDTH`] = 8 children as
//! `[axis][group][lane]` arrays; a ray (or a ball) tests each group of four with a few SSE
//! instructions (SSE2 is the x86_64 baseline; AVX is not enabled by the default target). The
//! traversal is bound by the latency of dependent node loads (perf: ~45 % of closest-hit cycles
//! on the node and packet loads), and 8-wide nodes halve the depth (14 → 9 levels on the 1 M
//! benchmark mesh) at the same arithmetic per child: in interleaved runs 8-wide gave ~5–10 % more
//! rays per CPU-second than 4-wide (noisy, shared machine). This is the layout idea of Embree's
//! BVH4/BVH8 (Wald et al. 2014, "Embree: A Kernel Framework for Efficient CPU Ray Tracing", §4).
//! The collapse follows the greedy rule of Wald, Benthin, Boulos 2008 ("Getting Rid of Packets",
//! RT'08): open the child with the largest surface area until `WIDTH` children are collected.
//!
//! Why our own BVH rather than the `obvhs` crate (8-wide, compressed): the engine needs kernels
//! obvhs does not have in this form (the watertight packet test, the exact ball query, later cone
//! queries) and tests that compare every query bit for bit with brute force; owning the layout
//! keeps those simple. On the 1 M-triangle benchmark this design reaches 0.6× Embree 4's
//! single-ray throughput (docs/performance.md); obvhs was not benchmarked.

use super::aabb::Aabb;
use super::build::{BuildNode, MAX_SAH_DEPTH};

/// Children per node: a multiple of the SIMD width [`GROUP`], tested one group at a time
/// (8: see the module docs; 4 also works and was ~5–10 % slower).
pub const WIDTH: usize = 8;
/// Lanes of one SIMD box test.
pub const GROUP: usize = 4;
/// SIMD groups per node.
pub const GROUPS: usize = WIDTH / GROUP;
/// Binary depth ≤ MAX_SAH_DEPTH + 32 (see build.rs); a node pushes at most WIDTH−1 entries per
/// level on top of the one being processed.
pub const STACK_SIZE: usize = (WIDTH - 1) * (MAX_SAH_DEPTH as usize + 32) + 1;

/// Child boxes in SoA layout, `lo[axis][group][lane]`. Empty lanes have `lo = +∞`, `hi = −∞`:
/// every test misses them.
#[derive(Debug, Clone, Copy)]
#[repr(C, align(64))]
pub struct WideNode {
    pub lo: [[[f32; GROUP]; GROUPS]; 3],
    pub hi: [[[f32; GROUP]; GROUPS]; 3],
    /// Inner child: index into the node array. Leaf: first triangle packet of its range.
    pub child: [u32; WIDTH],
    /// 0 for an inner child (or empty lane), else the leaf's packet count.
    pub count: [u32; WIDTH],
}

impl WideNode {
    const EMPTY: WideNode = WideNode {
        lo: [[[f32::INFINITY; GROUP]; GROUPS]; 3],
        hi: [[[f32::NEG_INFINITY; GROUP]; GROUPS]; 3],
        child: [u32::MAX; WIDTH],
        count: [0; WIDTH],
    };

    fn set_lane(&mut self, i: usize, b: &Aabb, child: u32, count: u32) {
        for a in 0..3 {
            self.lo[a][i / GROUP][i % GROUP] = b.lo[a];
            self.hi[a][i / GROUP][i % GROUP] = b.hi[a];
        }
        self.child[i] = child;
        self.count[i] = count;
    }

    /// Box of lane `i` (empty for an unused lane).
    pub fn lane_box(&self, i: usize) -> Aabb {
        let (g, l) = (i / GROUP, i % GROUP);
        Aabb {
            lo: glam::Vec3A::new(self.lo[0][g][l], self.lo[1][g][l], self.lo[2][g][l]),
            hi: glam::Vec3A::new(self.hi[0][g][l], self.hi[1][g][l], self.hi[2][g][l]),
        }
    }
}

/// Collapses a binary tree into wide nodes (depth-first order, root at index 0). A root leaf
/// becomes a node with one occupied lane, so traversal always starts at an inner node.
/// `leaf(start, count)` stores the triangles of a binary leaf and returns the lane's
/// `(child, count)` (first packet, packet count).
pub fn collapse(root: &BuildNode, leaf: &mut impl FnMut(u32, u32) -> (u32, u32)) -> Vec<WideNode> {
    let mut nodes = Vec::new();
    match root {
        BuildNode::Leaf {
            bounds,
            start,
            count,
        } => {
            let mut n = WideNode::EMPTY;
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

/// Writes the wide node for binary inner node `b`, returns its index.
fn emit(
    b: &BuildNode,
    nodes: &mut Vec<WideNode>,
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
    nodes.push(WideNode::EMPTY);
    for (lane, k) in kids.iter().enumerate() {
        let (child, count) = match k {
            BuildNode::Leaf { start, count, .. } => leaf(*start, *count),
            BuildNode::Inner { .. } => (emit(k, nodes, leaf), 0),
        };
        nodes[index].set_lane(lane, &k.bounds(), child, count);
    }
    index as u32
}
