//! Binary BVH construction: binned SAH (Wald 2007, "On fast Construction of SAH-based Bounding
//! Volume Hierarchies", IEEE RT'07), subtrees built in parallel with rayon.
//!
//! Primitives are partitioned in place, so every leaf is a contiguous range of the final order.
//! Robustness: non-finite triangles are dropped before this stage; nodes whose centroids coincide,
//! or whose SAH finds no split (NaN areas on ±10³⁸ boxes, rounding), fall back to an object-median
//! split; below [`MAX_SAH_DEPTH`] only median splits are used, which bounds the depth by
//! `MAX_SAH_DEPTH + log2(n)` whatever the input.

use super::aabb::Aabb;
use glam::{UVec3, Vec3A};
use rayon::prelude::*;

/// Number of SAH bins per axis. Wald 2007 §3 finds 16 bins within a few percent of a full sweep.
pub const BIN_COUNT: usize = 16;
/// SAH cost of one node traversal step relative to one leaf packet test (four triangles at
/// once, so triangle counts enter the SAH rounded up to packets, as in Embree's block SAH).
/// Tuned on the 1 M-triangle scene of benches/bvh_vs_embree.py (rays per CPU-second, 1 thread):
/// 0.5 → 1.6, 1 → 1.8, 2 → 1.9–2.0 Mrays/s; 3 builds the same tree as 2 (leaves capped below).
pub const TRAVERSAL_COST: f32 = 2.0;
/// Largest leaf the SAH may choose (two packets); leaves are only forced larger when centroids
/// coincide. 16 was no faster on the benchmark scene and builds coarser trees.
pub const MAX_LEAF_SIZE: usize = 8;
/// Beyond this many binary levels only median splits are made (see module docs); together with
/// log2(2³²) ≤ 32 median levels it bounds the depth by 80, which sizes the traversal stacks.
pub const MAX_SAH_DEPTH: u32 = 48;
/// Subtrees smaller than this are built on the current thread (rayon task overhead dominates).
const PARALLEL_SUBTREE: usize = 4096;
/// Nodes with more primitives than this are binned with a parallel fold.
const PARALLEL_BINNING: usize = 1 << 16;

/// Reference to one triangle during the build.
#[derive(Debug, Clone, Copy)]
pub struct PrimRef {
    pub bounds: Aabb,
    pub centroid: Vec3A,
    pub id: u32,
}

impl PrimRef {
    pub fn new(bounds: Aabb, id: u32) -> PrimRef {
        // Half-sums: no overflow for coordinates near ±f32::MAX.
        PrimRef {
            bounds,
            centroid: bounds.lo * 0.5 + bounds.hi * 0.5,
            id,
        }
    }
}

#[derive(Debug)]
pub enum BuildNode {
    Leaf {
        bounds: Aabb,
        start: u32,
        count: u32,
    },
    Inner {
        bounds: Aabb,
        children: Box<[BuildNode; 2]>,
    },
}

impl BuildNode {
    pub fn bounds(&self) -> Aabb {
        match self {
            BuildNode::Leaf { bounds, .. } | BuildNode::Inner { bounds, .. } => *bounds,
        }
    }
}

/// Builds the tree over `prims` (reordered in place). `parallel` enables rayon.
pub fn build(prims: &mut [PrimRef], parallel: bool) -> BuildNode {
    build_rec(prims, 0, 0, parallel)
}

#[derive(Clone, Copy)]
struct Bin {
    bounds: Aabb,
    count: u32,
}

const EMPTY_BIN: Bin = Bin {
    bounds: Aabb::EMPTY,
    count: 0,
};
type Bins = [[Bin; BIN_COUNT]; 3];

/// Maps centroids to bins along each axis; computed on half-coordinates so wide boxes do not
/// overflow. Degenerate axes (zero or non-finite extent) get scale 0: everything lands in bin 0.
#[derive(Clone, Copy)]
struct Binner {
    lo_half: Vec3A,
    scale: Vec3A,
}

impl Binner {
    fn new(c: &Aabb) -> Binner {
        let lo_half = c.lo * 0.5;
        let ext = c.hi * 0.5 - lo_half;
        let s = |e: f32| {
            let k = BIN_COUNT as f32 / e;
            if e > 0.0 && k.is_finite() {
                k * (1.0 - f32::EPSILON)
            } else {
                0.0
            }
        };
        Binner {
            lo_half,
            scale: Vec3A::new(s(ext.x), s(ext.y), s(ext.z)),
        }
    }

    /// Bin of `c` along each axis; `as` saturates and maps NaN to 0.
    #[inline]
    fn bins(&self, c: Vec3A) -> UVec3 {
        ((c * 0.5 - self.lo_half) * self.scale)
            .as_uvec3()
            .min(UVec3::splat(BIN_COUNT as u32 - 1))
    }

    #[inline]
    fn bin(&self, c: Vec3A, axis: usize) -> usize {
        self.bins(c)[axis] as usize
    }
}

fn bin_prims(prims: &[PrimRef], b: &Binner) -> Bins {
    let mut bins = [[EMPTY_BIN; BIN_COUNT]; 3];
    for p in prims {
        let ks = b.bins(p.centroid);
        for (axis, row) in bins.iter_mut().enumerate() {
            let k = ks[axis] as usize;
            row[k].count += 1;
            row[k].bounds = row[k].bounds.union(p.bounds);
        }
    }
    bins
}

fn merge_bins(mut a: Bins, b: Bins) -> Bins {
    for (ra, rb) in a.iter_mut().zip(b.iter()) {
        for (x, y) in ra.iter_mut().zip(rb.iter()) {
            x.count += y.count;
            x.bounds = x.bounds.union(y.bounds);
        }
    }
    a
}

fn bounds_of(prims: &[PrimRef], parallel: bool) -> (Aabb, Aabb) {
    let fold = |(b, c): (Aabb, Aabb), p: &PrimRef| {
        let mut c = c;
        c.grow(p.centroid);
        (b.union(p.bounds), c)
    };
    if parallel && prims.len() > PARALLEL_BINNING {
        prims
            .par_iter()
            .fold(|| (Aabb::EMPTY, Aabb::EMPTY), fold)
            .reduce(
                || (Aabb::EMPTY, Aabb::EMPTY),
                |x, y| (x.0.union(y.0), x.1.union(y.1)),
            )
    } else {
        prims.iter().fold((Aabb::EMPTY, Aabb::EMPTY), fold)
    }
}

/// Best split: (cost, axis, first bin of the right side).
fn best_split(bins: &Bins) -> Option<(f32, usize, usize)> {
    let mut best: Option<(f32, usize, usize)> = None;
    for (axis, row) in bins.iter().enumerate() {
        // Right-to-left sweep of prefix areas·counts, then left-to-right evaluation.
        let mut right_cost = [0.0f32; BIN_COUNT];
        let mut acc = Aabb::EMPTY;
        let mut n = 0u32;
        for k in (1..BIN_COUNT).rev() {
            acc = acc.union(row[k].bounds);
            n += row[k].count;
            right_cost[k] = if n == 0 {
                f32::NAN
            } else {
                acc.half_area() * blocks(n)
            };
        }
        let mut acc = Aabb::EMPTY;
        let mut n = 0u32;
        for k in 1..BIN_COUNT {
            acc = acc.union(row[k - 1].bounds);
            n += row[k - 1].count;
            if n == 0 {
                continue;
            }
            let cost = acc.half_area() * blocks(n) + right_cost[k];
            // NaN (an empty side or overflowing areas) never wins.
            if cost < best.map_or(f32::INFINITY, |b| b.0) {
                best = Some((cost, axis, k));
            }
        }
    }
    best
}

/// Packets of four needed for `n` triangles.
#[inline]
fn blocks(n: u32) -> f32 {
    n.div_ceil(super::packet::LANES as u32) as f32
}

fn leaf(bounds: Aabb, offset: usize, n: usize) -> BuildNode {
    BuildNode::Leaf {
        bounds,
        start: offset as u32,
        count: n as u32,
    }
}

fn build_rec(prims: &mut [PrimRef], offset: usize, depth: u32, parallel: bool) -> BuildNode {
    let n = prims.len();
    let (bounds, cbounds) = bounds_of(prims, parallel);
    if n == 1 {
        return leaf(bounds, offset, n);
    }
    let ext = cbounds.hi * 0.5 - cbounds.lo * 0.5;
    // NaN extents (non-finite centroids cannot occur, but be safe) count as coincident.
    let all_coincide = ext.max_element().is_nan() || ext.max_element() <= 0.0;
    if all_coincide && n <= MAX_LEAF_SIZE {
        return leaf(bounds, offset, n);
    }
    let mut mid = None;
    if !all_coincide && depth < MAX_SAH_DEPTH {
        let binner = Binner::new(&cbounds);
        let bins = if parallel && n > PARALLEL_BINNING {
            prims
                .par_chunks(PARALLEL_BINNING / 4)
                .map(|c| bin_prims(c, &binner))
                .reduce(|| [[EMPTY_BIN; BIN_COUNT]; 3], merge_bins)
        } else {
            bin_prims(prims, &binner)
        };
        if let Some((cost, axis, split)) = best_split(&bins) {
            let area = bounds.half_area();
            let split_cost = TRAVERSAL_COST + cost / area;
            if n <= MAX_LEAF_SIZE && blocks(n as u32) <= split_cost {
                return leaf(bounds, offset, n);
            }
            let m = partition(prims, |p| binner.bin(p.centroid, axis) < split);
            if m > 0 && m < n {
                mid = Some(m);
            }
        }
    }
    let mid = mid.unwrap_or_else(|| median_split(prims, &ext));
    let (l, r) = prims.split_at_mut(mid);
    let children = if parallel && n > PARALLEL_SUBTREE {
        let (a, b) = rayon::join(
            || build_rec(l, offset, depth + 1, true),
            || build_rec(r, offset + mid, depth + 1, true),
        );
        [a, b]
    } else {
        [
            build_rec(l, offset, depth + 1, false),
            build_rec(r, offset + mid, depth + 1, false),
        ]
    };
    BuildNode::Inner {
        bounds,
        children: Box::new(children),
    }
}

/// Object median along the widest centroid axis; always splits `n ≥ 2` into two non-empty halves.
fn median_split(prims: &mut [PrimRef], ext: &Vec3A) -> usize {
    let axis = if ext.x >= ext.y && ext.x >= ext.z {
        0
    } else if ext.y >= ext.z {
        1
    } else {
        2
    };
    let mid = prims.len() / 2;
    prims.select_nth_unstable_by(mid, |a, b| a.centroid[axis].total_cmp(&b.centroid[axis]));
    mid
}

/// In-place partition; returns the number of elements for which `left` holds (now in front).
fn partition(prims: &mut [PrimRef], left: impl Fn(&PrimRef) -> bool) -> usize {
    let mut i = 0;
    let mut j = prims.len();
    while i < j {
        if left(&prims[i]) {
            i += 1;
        } else {
            j -= 1;
            prims.swap(i, j);
        }
    }
    i
}
