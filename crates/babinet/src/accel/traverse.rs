//! Ray traversal of the wide BVH: ordered closest hit and early-out any hit.
//!
//! Box test: slabs with the near/far planes picked per ray from the direction signs (so no per-lane
//! min/max of the two slab distances), `t_far` widened by `1 + 2γ₃` so that rounding never culls a
//! box the ray touches (Ize 2013, "Robust BVH Ray Traversal", JCGT 2(2), Eq. 8; γₙ = nε/(1−nε),
//! ε = 2⁻²⁴). Zero direction components give ±∞ reciprocals; the resulting NaNs are ignored by the
//! `*_keep` operations (see simd.rs).

use super::bvh::Bvh;
use super::packet::PacketRay;
use super::simd::{prefetch, F4};
use super::stack::Stack;
use super::triangle::WatertightRay;
use super::wide::{WideNode, GROUP, GROUPS, WIDTH};
use super::{Hit, Ray};

/// 1 + 2γ₃ with γ₃ = 3ε/(1−3ε), ε = 2⁻²⁴ (Ize 2013, Eq. 8), rounded up.
const FAR_SCALE: f32 =
    1.0 + 2.0 * (3.0 * f32::EPSILON * 0.5) / (1.0 - 3.0 * f32::EPSILON * 0.5) + f32::EPSILON;

/// Per-ray constants of the box test.
struct BoxRay {
    o: [F4; 3],
    inv: [F4; 3],
    /// Per axis: true when the direction is negative, i.e. the near plane is `hi`.
    neg: [bool; 3],
}

impl BoxRay {
    fn new(ray: &Ray) -> BoxRay {
        let d = ray.dir.to_array();
        let o = ray.origin.to_array();
        BoxRay {
            o: [F4::splat(o[0]), F4::splat(o[1]), F4::splat(o[2])],
            inv: [
                F4::splat(1.0 / d[0]),
                F4::splat(1.0 / d[1]),
                F4::splat(1.0 / d[2]),
            ],
            // −0.0 counts as negative so that its −∞ reciprocal pairs with the `hi` near plane.
            neg: [
                d[0].is_sign_negative(),
                d[1].is_sign_negative(),
                d[2].is_sign_negative(),
            ],
        }
    }

    /// Entry distances of the node's lanes and the mask of lanes hit within `[0, t_max]`.
    #[inline(always)]
    fn test(&self, n: &WideNode, t_max: f32) -> ([f32; WIDTH], u32) {
        let mut t_entry = [0.0f32; WIDTH];
        let mut mask = 0;
        for g in 0..GROUPS {
            let mut t_near = F4::splat(0.0);
            let mut t_far = F4::splat(f32::INFINITY);
            for a in 0..3 {
                let (near, far) = if self.neg[a] {
                    (&n.hi[a][g], &n.lo[a][g])
                } else {
                    (&n.lo[a][g], &n.hi[a][g])
                };
                let tn = F4::load(near).sub(self.o[a]).mul(self.inv[a]);
                let tf = F4::load(far).sub(self.o[a]).mul(self.inv[a]);
                t_near = F4::max_keep(tn, t_near);
                t_far = F4::min_keep(tf, t_far);
            }
            let t_far = F4::min_keep(t_far.mul(F4::splat(FAR_SCALE)), F4::splat(t_max));
            t_entry[g * GROUP..(g + 1) * GROUP].copy_from_slice(&t_near.to_array());
            mask |= t_near.le_mask(t_far) << (g * GROUP);
        }
        (t_entry, mask)
    }
}

#[derive(Clone, Copy)]
struct Entry {
    child: u32,
    count: u32,
    t: f32,
}

impl Bvh {
    /// Prefetches a pushed child: both lines of a node, or the first packet of a leaf.
    #[inline(always)]
    pub(super) fn prefetch_child(&self, child: u32, count: u32) {
        if count > 0 {
            if let Some(p) = self.packets.get(child as usize) {
                prefetch(p, 3);
            }
        } else if let Some(n) = self.nodes.get(child as usize) {
            prefetch(n, std::mem::size_of::<WideNode>().div_ceil(64));
        }
    }

    /// Closest hit with `t ∈ (0, t_max)`; `None` for an empty BVH, a zero or non-finite ray.
    pub fn intersect(&self, ray: &Ray, t_max: f32) -> Option<Hit> {
        if self.nodes.is_empty() || t_max.is_nan() || t_max <= 0.0 {
            return None;
        }
        let pr = PacketRay::new(&WatertightRay::new(ray)?);
        let br = BoxRay::new(ray);
        let mut best_t = t_max;
        let mut best: Option<(u32, f32, f32)> = None;
        let mut stack = Stack::new();
        stack.push(Entry {
            child: 0,
            count: 0,
            t: 0.0,
        });
        while let Some(e) = stack.pop() {
            if e.t > best_t {
                continue;
            }
            if e.count > 0 {
                let start = e.child as usize;
                for pk in &self.packets[start..start + e.count as usize] {
                    let (mut mask, t, u, v) = pr.intersect(pk, best_t);
                    // Lanes in order with strict `<`: the first of tied lanes wins, as in the
                    // scalar reference loop.
                    while mask != 0 {
                        let i = mask.trailing_zeros() as usize;
                        mask &= mask - 1;
                        if t[i] < best_t {
                            best_t = t[i];
                            best = Some((pk.id[i], u[i], v[i]));
                        }
                    }
                }
                continue;
            }
            let node = &self.nodes[e.child as usize];
            let (tn, mut mask) = br.test(node, best_t);
            // Push far-to-near so that the nearest child is popped first (insertion by distance).
            let base = stack.len();
            while mask != 0 {
                let i = mask.trailing_zeros() as usize;
                mask &= mask - 1;
                let new = Entry {
                    child: node.child[i],
                    count: node.count[i],
                    t: tn[i],
                };
                self.prefetch_child(new.child, new.count);
                stack.push_ordered(base, new, |e, v| e.t < v.t);
            }
        }
        best.map(|(prim, u, v)| Hit {
            prim,
            t: best_t,
            u,
            v,
        })
    }

    /// Whether anything is hit with `t ∈ (0, t_max)`; returns at the first hit found.
    pub fn occluded(&self, ray: &Ray, t_max: f32) -> bool {
        if self.nodes.is_empty() || t_max.is_nan() || t_max <= 0.0 {
            return false;
        }
        let Some(wr) = WatertightRay::new(ray) else {
            return false;
        };
        let pr = PacketRay::new(&wr);
        let br = BoxRay::new(ray);
        let mut stack = Stack::new();
        stack.push((0u32, 0u32));
        while let Some((child, count)) = stack.pop() {
            if count > 0 {
                let start = child as usize;
                if self.packets[start..start + count as usize]
                    .iter()
                    .any(|pk| pr.intersect(pk, t_max).0 != 0)
                {
                    return true;
                }
                continue;
            }
            let node = &self.nodes[child as usize];
            let (_, mut mask) = br.test(node, t_max);
            while mask != 0 {
                let i = mask.trailing_zeros() as usize;
                mask &= mask - 1;
                self.prefetch_child(node.child[i], node.count[i]);
                stack.push((node.child[i], node.count[i]));
            }
        }
        false
    }
}
