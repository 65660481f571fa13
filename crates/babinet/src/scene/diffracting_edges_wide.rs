//! The lane scan of small diffracting-edge indices (`DiffractingEdges::scan_flat`) sixteen
//! entries at a time with AVX-512F, where the CPU has it: the same f32 operations lane by lane as
//! the four-lane SSE scan (VMAXPS and the ordered comparisons treat NaN as MAXPS and CMPPS do, no
//! fused multiply-adds), so every lane keeps or drops its entry exactly as there, and the exact
//! f64 test that follows is shared. The Fig. 8 box's 45 entries are 3 groups instead of 12.

use super::FlatGroup;
use std::arch::x86_64::*;

/// Sixteen entries in lanes: four [`FlatGroup`]s side by side (padding lanes as there).
#[derive(Debug, Clone, Copy)]
pub(super) struct WideGroup {
    lo: [[f32; 16]; 3],
    hi: [[f32; 16]; 3],
    axis: [[f32; 16]; 3],
    band: [f32; 16],
    normals: [[[f32; 16]; 3]; 2],
    margins: [[f32; 16]; 2],
    two_sided: u32,
    one_sided: u32,
    ends: [[[f32; 16]; 3]; 2],
    radius: [f32; 16],
    pub(super) entry: [u32; 16],
}

/// The query's constants, as the four-lane scan splats them.
#[derive(Debug, Clone, Copy)]
pub(super) struct LaneQuery {
    pub center: [f32; 3],
    pub r2: f32,
    pub unit: bool,
    pub z: [f32; 3],
    pub x: [f32; 3],
    pub y: [f32; 3],
    pub dot_slack: f32,
    pub line_reach: f32,
    pub line_rel: f32,
    pub tiny: f32,
}

/// The four-lane groups regrouped by sixteen.
pub(super) fn wide_groups(flat: &[FlatGroup]) -> Vec<WideGroup> {
    flat.chunks(4)
        .map(|chunk| {
            let empty = FlatGroup::empty();
            let part = |q: usize| chunk.get(q).unwrap_or(&empty);
            let mut w = WideGroup {
                lo: [[0.0; 16]; 3],
                hi: [[0.0; 16]; 3],
                axis: [[0.0; 16]; 3],
                band: [0.0; 16],
                normals: [[[0.0; 16]; 3]; 2],
                margins: [[0.0; 16]; 2],
                two_sided: 0,
                one_sided: 0,
                ends: [[[0.0; 16]; 3]; 2],
                radius: [0.0; 16],
                entry: [u32::MAX; 16],
            };
            for q in 0..4 {
                let g = part(q);
                for l in 0..4 {
                    let i = 4 * q + l;
                    for a in 0..3 {
                        w.lo[a][i] = g.lo[a][l];
                        w.hi[a][i] = g.hi[a][l];
                        w.axis[a][i] = g.axis[a][l];
                        for s in 0..2 {
                            w.normals[s][a][i] = g.normals[s][a][l];
                            w.ends[s][a][i] = g.ends[s][a][l];
                        }
                    }
                    w.band[i] = g.band[l];
                    for s in 0..2 {
                        w.margins[s][i] = g.margins[s][l];
                    }
                    w.radius[i] = g.radius[l];
                    w.entry[i] = g.entry[l];
                }
                for l in 0..4 {
                    let bit = 1 << (4 * q + l);
                    match g.kind[l] {
                        super::LANE_TWO_SIDED => w.two_sided |= bit,
                        super::LANE_ONE_SIDED => w.one_sided |= bit,
                        _ => {}
                    }
                }
            }
            w
        })
        .collect()
}

/// Whether this CPU runs [`scan`] (detected once).
pub(super) fn available() -> bool {
    use std::sync::atomic::{AtomicU8, Ordering};
    static STATE: AtomicU8 = AtomicU8::new(0); // 0 unknown, 1 no, 2 yes
    match STATE.load(Ordering::Relaxed) {
        0 => {
            let yes = std::arch::is_x86_feature_detected!("avx512f");
            STATE.store(1 + u8::from(yes), Ordering::Relaxed);
            yes
        }
        s => s == 2,
    }
}

/// The lanes that survive the box, cone, facing and line tests, group by group; `exact(entry)`
/// is the f64 test of one survivor. True at the first survivor it confirms.
///
/// # Safety
/// The CPU must support AVX-512F ([`available`]).
#[target_feature(enable = "avx512f")]
pub(super) unsafe fn scan(
    groups: &[WideGroup],
    q: &LaneQuery,
    mut exact: impl FnMut(u32) -> bool,
) -> bool {
    let load = |a: &[f32; 16]| unsafe { _mm512_loadu_ps(a.as_ptr()) };
    let splat = |v: f32| _mm512_set1_ps(v);
    let sub = |a, b| _mm512_sub_ps(a, b);
    let mul = |a, b| _mm512_mul_ps(a, b);
    let add = |a, b| _mm512_add_ps(a, b);
    // VMAXPS: the second operand where either is NaN, as MAXPS.
    let max_keep = |x, acc| _mm512_max_ps(x, acc);
    let le = |a, b| _mm512_cmp_ps_mask::<_CMP_LE_OQ>(a, b) as u32;
    let lt = |a, b| _mm512_cmp_ps_mask::<_CMP_LT_OQ>(a, b) as u32;
    let zero = splat(0.0);
    let c = q.center.map(splat);
    let (zf, xf, yf) = (q.z.map(splat), q.x.map(splat), q.y.map(splat));
    let (r2, slack) = (splat(q.r2), splat(q.dot_slack));
    let (line_reach, line_rel, tiny) = (splat(q.line_reach), splat(q.line_rel), splat(q.tiny));
    let dot = |v: &[[f32; 16]; 3], f: &[__m512; 3]| {
        add(
            add(mul(load(&v[0]), f[0]), mul(load(&v[1]), f[1])),
            mul(load(&v[2]), f[2]),
        )
    };
    let abs = |x| max_keep(x, sub(zero, x));
    for g in groups {
        let mut d2 = zero;
        for (a, &ca) in c.iter().enumerate() {
            let gap = max_keep(
                max_keep(sub(load(&g.lo[a]), ca), sub(ca, load(&g.hi[a]))),
                zero,
            );
            d2 = add(d2, mul(gap, gap));
        }
        let mut live = le(d2, r2);
        if live == 0 {
            continue;
        }
        if q.unit {
            live &= le(abs(dot(&g.axis, &zf)), add(load(&g.band), slack));
            let u = [dot(&g.normals[0], &zf), dot(&g.normals[1], &zf)];
            let m = [0, 1].map(|s| add(load(&g.margins[s]), slack));
            let near_edge_on = le(abs(u[0]), m[0]) | le(abs(u[1]), m[1]);
            let both_back = lt(u[0], sub(zero, m[0])) & lt(u[1], sub(zero, m[1]));
            let both_front = lt(m[0], u[0]) & lt(m[1], u[1]);
            live &= !(g.two_sided & !near_edge_on | g.one_sided & (both_back | both_front));
        }
        if live != 0 {
            let on = |k: usize, f: &[__m512; 3]| {
                let end = |a: usize| sub(load(&g.ends[k][a]), c[a]);
                add(add(mul(end(0), f[0]), mul(end(1), f[1])), mul(end(2), f[2]))
            };
            let (ax, ay, bx, by) = (on(0, &xf), on(0, &yf), on(1, &xf), on(1, &yf));
            let (ex, ey) = (sub(bx, ax), sub(by, ay));
            let cross = sub(mul(ax, ey), mul(ay, ex));
            let t = add(load(&g.radius), line_reach);
            let bound = mul(mul(mul(add(mul(ex, ex), mul(ey, ey)), t), t), line_rel);
            live &= !(lt(bound, mul(cross, cross)) & le(tiny, bound));
        }
        while live != 0 {
            let l = live.trailing_zeros() as usize;
            live &= live - 1;
            if exact(g.entry[l]) {
                return true;
            }
        }
    }
    false
}
