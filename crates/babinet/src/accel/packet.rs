//! Leaf storage: triangles in packets of four (SoA) and the 4-wide watertight ray test.
//!
//! The lane arithmetic is exactly the scalar `WatertightRay::intersect` of triangle.rs, in the
//! same operation order and without FMA contraction, so a packet hit is bit-identical to the scalar
//! reference (the property tests check this through the BVH). Unused lanes hold NaN vertices,
//! which fail every comparison and so can never be hit or selected by a ball query.

use super::simd::F4;
use super::triangle::WatertightRay;
use glam::Vec3;

pub const LANES: usize = 4;
/// Id of an unused lane.
pub const NO_PRIM: u32 = u32::MAX;

#[derive(Debug, Clone, Copy)]
#[repr(C, align(16))]
pub struct TriPacket {
    /// `p[vertex][axis][lane]`.
    pub p: [[[f32; LANES]; 3]; 3],
    /// Caller's triangle id per lane, [`NO_PRIM`] for unused lanes.
    pub id: [u32; LANES],
}

impl TriPacket {
    pub const EMPTY: TriPacket = TriPacket {
        p: [[[f32::NAN; LANES]; 3]; 3],
        id: [NO_PRIM; LANES],
    };

    pub fn set(&mut self, lane: usize, t: &[Vec3; 3], id: u32) {
        for (v, p) in t.iter().enumerate() {
            for a in 0..3 {
                self.p[v][a][lane] = p[a];
            }
        }
        self.id[lane] = id;
    }

    pub fn triangle(&self, lane: usize) -> [Vec3; 3] {
        std::array::from_fn(|v| {
            Vec3::new(self.p[v][0][lane], self.p[v][1][lane], self.p[v][2][lane])
        })
    }
}

/// Per-ray splats of the watertight constants.
pub struct PacketRay {
    o: [F4; 3],
    k: [usize; 3],
    sx: F4,
    sy: F4,
    sz: F4,
}

impl PacketRay {
    pub fn new(w: &WatertightRay) -> PacketRay {
        let o = w.origin.to_array();
        PacketRay {
            o: [F4::splat(o[0]), F4::splat(o[1]), F4::splat(o[2])],
            k: [w.kx, w.ky, w.kz],
            sx: F4::splat(w.sx),
            sy: F4::splat(w.sy),
            sz: F4::splat(w.sz),
        }
    }

    /// Hits in `(0, t_max)`: returns (lane mask, t, u, v per lane).
    #[inline(always)]
    pub fn intersect(&self, pk: &TriPacket, t_max: f32) -> (u32, [f32; 4], [f32; 4], [f32; 4]) {
        let [kx, ky, kz] = self.k;
        let rel = |v: usize, a: usize| F4::load(&pk.p[v][a]).sub(self.o[a]);
        let (a_x, a_y, a_z) = (rel(0, kx), rel(0, ky), rel(0, kz));
        let (b_x, b_y, b_z) = (rel(1, kx), rel(1, ky), rel(1, kz));
        let (c_x, c_y, c_z) = (rel(2, kx), rel(2, ky), rel(2, kz));
        let ax = a_x.sub(self.sx.mul(a_z));
        let ay = a_y.sub(self.sy.mul(a_z));
        let bx = b_x.sub(self.sx.mul(b_z));
        let by = b_y.sub(self.sy.mul(b_z));
        let cx = c_x.sub(self.sx.mul(c_z));
        let cy = c_y.sub(self.sy.mul(c_z));
        let mut u = cx.mul(by).sub(cy.mul(bx));
        let mut v = ax.mul(cy).sub(ay.mul(cx));
        let mut w = bx.mul(ay).sub(by.mul(ax));
        let zero = F4::splat(0.0);
        let on_edge = u.eq_mask(zero) | v.eq_mask(zero) | w.eq_mask(zero);
        if on_edge != 0 {
            // Rare: recompute the edge functions of those lanes in f64 (as the scalar test does).
            let (ax, ay, bx, by, cx, cy) = (
                ax.to_array(),
                ay.to_array(),
                bx.to_array(),
                by.to_array(),
                cx.to_array(),
                cy.to_array(),
            );
            let (mut ua, mut va, mut wa) = (u.to_array(), v.to_array(), w.to_array());
            for i in 0..LANES {
                if on_edge & (1 << i) != 0 {
                    let (ax, ay, bx, by, cx, cy) = (
                        ax[i] as f64,
                        ay[i] as f64,
                        bx[i] as f64,
                        by[i] as f64,
                        cx[i] as f64,
                        cy[i] as f64,
                    );
                    ua[i] = (cx * by - cy * bx) as f32;
                    va[i] = (ax * cy - ay * cx) as f32;
                    wa[i] = (bx * ay - by * ax) as f32;
                }
            }
            (u, v, w) = (F4::load(&ua), F4::load(&va), F4::load(&wa));
        }
        let neg = u.lt_mask(zero) | v.lt_mask(zero) | w.lt_mask(zero);
        let pos = zero.lt_mask(u) | zero.lt_mask(v) | zero.lt_mask(w);
        let mut mask = !(neg & pos) & 0xF;
        let det = u.add(v).add(w);
        mask &= !det.eq_mask(zero);
        if mask == 0 {
            return (0, [0.0; 4], [0.0; 4], [0.0; 4]);
        }
        let az = self.sz.mul(a_z);
        let bz = self.sz.mul(b_z);
        let cz = self.sz.mul(c_z);
        let t_scaled = u.mul(az).add(v.mul(bz)).add(w.mul(cz));
        let inv_det = F4::splat(1.0).div(det);
        let t = t_scaled.mul(inv_det);
        mask &= zero.lt_mask(t) & t.lt_mask(F4::splat(t_max));
        (
            mask,
            t.to_array(),
            v.mul(inv_det).to_array(),
            w.mul(inv_det).to_array(),
        )
    }
}
