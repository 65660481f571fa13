//! Batched evaluation of ψ̄(ξ) = Σ_j ψ̄_j(ξ) (FSD Eq. 22–27) over a struct-of-arrays copy of the
//! aperture's edges, written so the compiler vectorises it: lanes of [`LANES`] edges, no
//! branches (selects only), and a polynomial sincos with explicit range reduction instead of
//! the scalar libm calls. Per edge and direction: two sincos (the phase e^{−ikξ·v} and
//! y = ζ_x/2, shared by α₁ and α₂), one division for sinc, one for 1/|ζ|², and the edge length
//! is precomputed.
//!
//! Determinism: every lane performs the same IEEE operations (Rust never contracts a·b + c
//! into an FMA), the per-lane partial sums are added in a fixed order at the end, and the AVX2
//! build of the same code (chosen at run time) executes the identical operation sequence, so the
//! result is a pure function of the edges and ξ — bitwise the same with or without AVX2 and for
//! any thread count. It differs from the scalar [`DiffractingEdge::field`] sum only by rounding
//! (tested to 10⁻¹² relative).

use super::complex::Complex;
use super::edge_field::DiffractingEdge;
use std::f64::consts::PI;

/// Edges per lane group (4 × f64 = one AVX2 register, two SSE2 registers).
pub const LANES: usize = 4;

/// Largest |argument| the polynomial sincos reduces exactly: n = round(2x/π) < 2²⁰, so n times
/// each 33-bit part of π/2 is exact (fdlibm's __ieee754_rem_pio2 "medium" case). Beyond it the
/// batch falls back to libm (phases stay ≲ 10³ for σ = 25λ).
pub const SINCOS_MAX_ARG: f64 = 1.6e6;

/// 1.5·2⁵²: adding and subtracting it rounds an f64 of magnitude < 2⁵¹ to the nearest integer
/// (ties to even) with plain SSE2 arithmetic.
const ROUND_MAGIC: f64 = 6_755_399_441_055_744.0;

/// π/2 in three 33-bit parts (fdlibm e_rem_pio2.c: pio2_1, pio2_2, pio2_3) and 2/π.
const PIO2_1: f64 = 1.570_796_326_734_125_6e0;
const PIO2_2: f64 = 6.077_100_506_303_966e-11;
const PIO2_3: f64 = 2.022_266_248_711_166_5e-21;
const TWO_OVER_PI: f64 = std::f64::consts::FRAC_2_PI;

/// fdlibm k_sin.c: sin r ≈ r + r³(S1 + r²(S2 + … )) on |r| ≤ π/4, error < 2⁻⁵⁸ relative.
const S1: f64 = -1.666_666_666_666_663_2e-1;
const S2: f64 = 8.333_333_333_322_49e-3;
const S3: f64 = -1.984_126_982_985_795e-4;
const S4: f64 = 2.755_731_370_707_006_8e-6;
const S5: f64 = -2.505_076_025_340_686_3e-8;
const S6: f64 = 1.589_690_995_211_55e-10;
/// fdlibm k_cos.c: cos r ≈ 1 − r²/2 + r⁴(C1 + r²(C2 + … )) on |r| ≤ π/4, error < 2⁻⁵⁸.
const C1: f64 = 4.166_666_666_666_66e-2;
const C2: f64 = -1.388_888_888_887_411e-3;
const C3: f64 = 2.480_158_728_947_673e-5;
const C4: f64 = -2.755_731_435_139_066_3e-7;
const C5: f64 = 2.087_572_321_298_175e-9;
const C6: f64 = -1.135_964_755_778_819_5e-11;

/// (sin x, cos x) for |x| ≤ [`SINCOS_MAX_ARG`], branch-free: x = nπ/2 + r by Cody–Waite
/// reduction (|r| ≤ π/4 + 10⁻¹⁵, absolute error of r ≤ 3·10⁻¹⁶), fdlibm's kernels, quadrant
/// by selects. Measured max error against libm over the whole range: see
/// `poly_sincos_matches_libm` (≤ 10⁻¹⁵ absolute; the tolerance asked for is 10⁻¹²).
#[inline(always)]
pub fn sincos_poly(x: f64) -> (f64, f64) {
    let n = (x * TWO_OVER_PI + ROUND_MAGIC) - ROUND_MAGIC;
    let r = ((x - n * PIO2_1) - n * PIO2_2) - n * PIO2_3;
    let z = r * r;
    let s = r + r * z * (S1 + z * (S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)))));
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    let c =
        w + (((1.0 - w) - hz) + z * z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6))))));
    // Quadrant q = n mod 4 in floating point: floor(n/4) = round(n/4 − 3/8) exactly (no ties).
    let m = (n * 0.25 - 0.375 + ROUND_MAGIC) - ROUND_MAGIC;
    let q = n - 4.0 * m;
    let odd = q == 1.0 || q == 3.0;
    let (sv, cv) = if odd { (c, s) } else { (s, c) };
    let sin = if q >= 2.0 { -sv } else { sv };
    let cos = if q == 1.0 || q == 2.0 { -cv } else { cv };
    (sin, cos)
}

/// [`LANES`] f64 lanes. On x86_64: two SSE2 registers (SSE2 is the baseline of the target, so
/// no detection is needed; inside the AVX2 build LLVM may fuse them into one 256-bit op). The
/// selects are bit masks, so no lane branches. Elsewhere: plain arrays.
/// Operations of a group of [`LANES`] f64 lanes (IEEE per lane, no fused operations).
trait Lane:
    Copy
    + std::ops::Add<Output = Self>
    + std::ops::Sub<Output = Self>
    + std::ops::Mul<Output = Self>
    + std::ops::Div<Output = Self>
{
    type M: Mask;
    fn splat(x: f64) -> Self;
    fn load(s: &[f64], j: usize) -> Self;
    fn to_array(self) -> [f64; LANES];
    fn abs(self) -> Self;
    fn neg(self) -> Self;
    fn eq(self, o: Self) -> Self::M;
    fn lt(self, o: Self) -> Self::M;
    fn ge(self, o: Self) -> Self::M;
    fn gt(self, o: Self) -> Self::M;
    /// m ? a : b per lane.
    fn select(m: Self::M, a: Self, b: Self) -> Self;
}

trait Mask: Copy {
    fn or(self, o: Self) -> Self;
}

#[cfg(target_arch = "x86_64")]
mod lanes {
    // SSE2 intrinsics are safe to call on x86_64 in recent Rust; older compilers need `unsafe`.
    #![allow(unused_unsafe)]
    use super::{Lane, LANES};
    use std::arch::x86_64::*;

    #[derive(Clone, Copy)]
    pub struct V(pub __m128d, pub __m128d);
    #[derive(Clone, Copy)]
    pub struct M(__m128d, __m128d);

    macro_rules! each {
        ($f:ident, $a:expr, $b:expr) => {
            // SAFETY: SSE2 is part of the x86_64 baseline.
            unsafe { ($f($a.0, $b.0), $f($a.1, $b.1)) }
        };
    }

    impl super::Lane for V {
        type M = M;
        #[inline(always)]
        fn splat(x: f64) -> V {
            // SAFETY: SSE2 baseline.
            let r = unsafe { _mm_set1_pd(x) };
            V(r, r)
        }
        #[inline(always)]
        fn load(s: &[f64], j: usize) -> V {
            let s = &s[j..j + LANES];
            // SAFETY: s has 4 elements; unaligned loads.
            unsafe { V(_mm_loadu_pd(s.as_ptr()), _mm_loadu_pd(s.as_ptr().add(2))) }
        }
        #[inline(always)]
        fn to_array(self) -> [f64; LANES] {
            let mut out = [0.0; LANES];
            // SAFETY: out has 4 elements.
            unsafe {
                _mm_storeu_pd(out.as_mut_ptr(), self.0);
                _mm_storeu_pd(out.as_mut_ptr().add(2), self.1);
            }
            out
        }
        #[inline(always)]
        fn abs(self) -> V {
            let m = V::splat(-0.0);
            let (a, b) = each!(_mm_andnot_pd, m, self);
            V(a, b)
        }
        #[inline(always)]
        fn neg(self) -> V {
            let m = V::splat(-0.0);
            let (a, b) = each!(_mm_xor_pd, self, m);
            V(a, b)
        }
        #[inline(always)]
        fn eq(self, o: V) -> M {
            let (a, b) = each!(_mm_cmpeq_pd, self, o);
            M(a, b)
        }
        #[inline(always)]
        fn lt(self, o: V) -> M {
            let (a, b) = each!(_mm_cmplt_pd, self, o);
            M(a, b)
        }
        #[inline(always)]
        fn ge(self, o: V) -> M {
            let (a, b) = each!(_mm_cmpge_pd, self, o);
            M(a, b)
        }
        #[inline(always)]
        fn gt(self, o: V) -> M {
            let (a, b) = each!(_mm_cmpgt_pd, self, o);
            M(a, b)
        }
        /// m ? a : b per lane.
        #[inline(always)]
        fn select(m: M, a: V, b: V) -> V {
            let (x0, x1) = each!(_mm_and_pd, m, a);
            let (y0, y1) = each!(_mm_andnot_pd, m, b);
            let (r0, r1) = each!(_mm_or_pd, V(x0, x1), V(y0, y1));
            V(r0, r1)
        }
    }

    impl super::Mask for M {
        #[inline(always)]
        fn or(self, o: M) -> M {
            let (a, b) = each!(_mm_or_pd, self, o);
            M(a, b)
        }
    }

    macro_rules! binop {
        ($tr:ident, $f:ident, $op:ident) => {
            impl std::ops::$tr for V {
                type Output = V;
                #[inline(always)]
                fn $f(self, o: V) -> V {
                    let (a, b) = each!($op, self, o);
                    V(a, b)
                }
            }
        };
    }
    binop!(Add, add, _mm_add_pd);
    binop!(Sub, sub, _mm_sub_pd);
    binop!(Mul, mul, _mm_mul_pd);
    binop!(Div, div, _mm_div_pd);

    /// Four lanes in one AVX register: the same per-lane operations as [`V`] (so the same bits),
    /// used only inside `#[target_feature(enable = "avx2")]` code, where these always-inlined
    /// wrappers let the intrinsics inline.
    #[derive(Clone, Copy)]
    pub struct W(__m256d);
    #[derive(Clone, Copy)]
    pub struct WM(__m256d);

    impl Lane for W {
        type M = WM;
        #[inline(always)]
        fn splat(x: f64) -> W {
            // SAFETY (all W methods): only reached from AVX2-enabled code (`field_avx2`).
            unsafe { W(_mm256_set1_pd(x)) }
        }
        #[inline(always)]
        fn load(s: &[f64], j: usize) -> W {
            let s = &s[j..j + LANES];
            unsafe { W(_mm256_loadu_pd(s.as_ptr())) }
        }
        #[inline(always)]
        fn to_array(self) -> [f64; LANES] {
            let mut out = [0.0; LANES];
            unsafe { _mm256_storeu_pd(out.as_mut_ptr(), self.0) };
            out
        }
        #[inline(always)]
        fn abs(self) -> W {
            unsafe { W(_mm256_andnot_pd(_mm256_set1_pd(-0.0), self.0)) }
        }
        #[inline(always)]
        fn neg(self) -> W {
            unsafe { W(_mm256_xor_pd(self.0, _mm256_set1_pd(-0.0))) }
        }
        #[inline(always)]
        fn eq(self, o: W) -> WM {
            unsafe { WM(_mm256_cmp_pd::<_CMP_EQ_OQ>(self.0, o.0)) }
        }
        #[inline(always)]
        fn lt(self, o: W) -> WM {
            unsafe { WM(_mm256_cmp_pd::<_CMP_LT_OS>(self.0, o.0)) }
        }
        #[inline(always)]
        fn ge(self, o: W) -> WM {
            unsafe { WM(_mm256_cmp_pd::<_CMP_GE_OS>(self.0, o.0)) }
        }
        #[inline(always)]
        fn gt(self, o: W) -> WM {
            unsafe { WM(_mm256_cmp_pd::<_CMP_GT_OS>(self.0, o.0)) }
        }
        #[inline(always)]
        fn select(m: WM, a: W, b: W) -> W {
            unsafe {
                W(_mm256_or_pd(
                    _mm256_and_pd(m.0, a.0),
                    _mm256_andnot_pd(m.0, b.0),
                ))
            }
        }
    }

    impl super::Mask for WM {
        #[inline(always)]
        fn or(self, o: WM) -> WM {
            unsafe { WM(_mm256_or_pd(self.0, o.0)) }
        }
    }

    macro_rules! wop {
        ($tr:ident, $f:ident, $op:ident) => {
            impl std::ops::$tr for W {
                type Output = W;
                #[inline(always)]
                fn $f(self, o: W) -> W {
                    unsafe { W($op(self.0, o.0)) }
                }
            }
        };
    }
    wop!(Add, add, _mm256_add_pd);
    wop!(Sub, sub, _mm256_sub_pd);
    wop!(Mul, mul, _mm256_mul_pd);
    wop!(Div, div, _mm256_div_pd);
}

#[cfg(not(target_arch = "x86_64"))]
mod lanes {
    use super::{Lane, LANES};

    #[derive(Debug, Clone, Copy)]
    pub struct V(pub [f64; LANES]);
    #[derive(Debug, Clone, Copy)]
    pub struct M([bool; LANES]);

    impl super::Lane for V {
        type M = M;
        fn splat(x: f64) -> V {
            V([x; LANES])
        }
        fn load(s: &[f64], j: usize) -> V {
            V(std::array::from_fn(|l| s[j + l]))
        }
        fn to_array(self) -> [f64; LANES] {
            self.0
        }
        fn abs(self) -> V {
            V(self.0.map(f64::abs))
        }
        fn neg(self) -> V {
            V(self.0.map(|x| -x))
        }
        fn eq(self, o: V) -> M {
            M(std::array::from_fn(|l| self.0[l] == o.0[l]))
        }
        fn lt(self, o: V) -> M {
            M(std::array::from_fn(|l| self.0[l] < o.0[l]))
        }
        fn ge(self, o: V) -> M {
            M(std::array::from_fn(|l| self.0[l] >= o.0[l]))
        }
        fn gt(self, o: V) -> M {
            M(std::array::from_fn(|l| self.0[l] > o.0[l]))
        }
        fn select(m: M, a: V, b: V) -> V {
            V(std::array::from_fn(
                |l| if m.0[l] { a.0[l] } else { b.0[l] },
            ))
        }
    }

    impl super::Mask for M {
        fn or(self, o: M) -> M {
            M(std::array::from_fn(|l| self.0[l] || o.0[l]))
        }
    }

    macro_rules! binop {
        ($tr:ident, $f:ident, $op:tt) => {
            impl std::ops::$tr for V {
                type Output = V;
                fn $f(self, o: V) -> V {
                    V(std::array::from_fn(|l| self.0[l] $op o.0[l]))
                }
            }
        };
    }
    binop!(Add, add, +);
    binop!(Sub, sub, -);
    binop!(Mul, mul, *);
    binop!(Div, div, /);
}

use lanes::V;
#[cfg(target_arch = "x86_64")]
use lanes::W;

/// [`sincos_poly`] on [`LANES`] arguments: the identical operation sequence per lane.
#[inline(always)]
fn sincos_v<V: Lane>(x: V) -> (V, V) {
    let c = V::splat;
    let n = (x * c(TWO_OVER_PI) + c(ROUND_MAGIC)) - c(ROUND_MAGIC);
    let r = ((x - n * c(PIO2_1)) - n * c(PIO2_2)) - n * c(PIO2_3);
    let z = r * r;
    let s = r + r * z * (c(S1) + z * (c(S2) + z * (c(S3) + z * (c(S4) + z * (c(S5) + z * c(S6))))));
    let hz = c(0.5) * z;
    let w = c(1.0) - hz;
    let co = w
        + (((c(1.0) - w) - hz)
            + z * z * (c(C1) + z * (c(C2) + z * (c(C3) + z * (c(C4) + z * (c(C5) + z * c(C6)))))));
    let m = (n * c(0.25) - c(0.375) + c(ROUND_MAGIC)) - c(ROUND_MAGIC);
    let q = n - c(4.0) * m;
    let odd = q.eq(c(1.0)).or(q.eq(c(3.0)));
    let (sv, cv) = (V::select(odd, co, s), V::select(odd, s, co));
    let sin = V::select(q.ge(c(2.0)), sv.neg(), sv);
    let cos = V::select(q.eq(c(1.0)).or(q.eq(c(2.0))), cv.neg(), cv);
    (sin, cos)
}

/// Columns of [`EdgeBatch`] (struct of arrays, one allocation).
const KEX: usize = 0; // k e_x, k e_y: ζ_x = k ξ_eff·e
const KEY: usize = 1;
const KLNX: usize = 2; // k e m̂_x, k e m̂_y: ζ_y = k e ξ_eff·m̂ (e = |e_j| precomputed)
const KLNY: usize = 3;
const MX: usize = 4; // midpoint v_j (gradient term ξ_eff·q)
const MY: usize = 5;
const KMX: usize = 6; // k v_j (phase −kξ·v)
const KMY: usize = 7;
const KDEPTH: usize = 8; // k z(v_j): depth phase k z (1 − cos θ_o)
const GX: usize = 9; // ∇z of the edge's triangle
const GY: usize = 10;
const AMP_A: usize = 11;
const AMP_B: usize = 12;
const KE2: usize = 13; // k e_j² (the 1/(kR|Ξ_j|) of Eq. 23 with R = 1)
const COLUMNS: usize = 14;

/// Struct-of-arrays copy of the diffracting edges with the per-edge constants of FSD Eq. 23
/// folded in, padded with inert edges to a multiple of [`LANES`].
#[derive(Debug, Clone, Default)]
pub struct EdgeBatch {
    k: f64,
    /// Padded edge count.
    n: usize,
    /// COLUMNS columns of n values each.
    data: Vec<f64>,
    /// Bounds for the range check of the phases: max |v_j| + e_j/2, max |∇z|, max |z(v_j)|,
    /// max k e_j.
    reach: f64,
    max_gradient: f64,
    max_depth: f64,
    max_k_length: f64,
}

impl EdgeBatch {
    pub fn new(k: f64, edges: &[DiffractingEdge]) -> Self {
        let n = edges.len().div_ceil(LANES) * LANES;
        // Inert padding: ζ = 0 selects α = 0 and k e² = 0, so its contribution is exactly 0.
        let mut data = vec![0.0; COLUMNS * n];
        let mut b = EdgeBatch {
            k,
            n,
            ..Default::default()
        };
        for (j, e) in edges.iter().enumerate() {
            let len = e.length();
            let row = [
                k * e.edge.x,
                k * e.edge.y,
                k * len * e.normal.x,
                k * len * e.normal.y,
                e.mid.x,
                e.mid.y,
                k * e.mid.x,
                k * e.mid.y,
                k * e.depth_mid,
                e.depth_gradient.x,
                e.depth_gradient.y,
                e.amp_a,
                e.amp_b,
                k * e.edge.length_squared(),
            ];
            for (c, v) in row.into_iter().enumerate() {
                data[c * n + j] = v;
            }
            b.reach = b.reach.max(e.mid.length() + 0.5 * len);
            b.max_gradient = b.max_gradient.max(e.depth_gradient.length());
            b.max_depth = b.max_depth.max(e.depth_mid.abs());
            b.max_k_length = b.max_k_length.max(k * len);
        }
        b.data = data;
        b
    }

    #[inline(always)]
    fn col(&self, c: usize) -> &[f64] {
        &self.data[c * self.n..(c + 1) * self.n]
    }

    /// Padded edge count (a multiple of [`LANES`]).
    pub fn len(&self) -> usize {
        self.n
    }

    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// True if every phase argument at |ξ| < 1 stays within [`SINCOS_MAX_ARG`]:
    /// |k(ω z − ξ·v)| ≤ k(|z| + |v|) and |ζ_x/2| ≤ k e (1 + |∇z|)/2 with |ξ_eff| ≤ 1 + |∇z|.
    fn in_poly_range(&self) -> bool {
        let phase = self.k * (self.max_depth + self.reach);
        let half_zeta = 0.5 * self.max_k_length * (1.0 + self.max_gradient);
        phase.max(half_zeta) <= SINCOS_MAX_ARG
    }

    /// ψ̄(ξ) = Σ_j ψ̄_j(ξ), the same quantity as summing [`DiffractingEdge::field`] (FSD Eq. 23
    /// with the depth phase and beam-gradient correction, docs/fsd.md §3–4).
    pub fn field(&self, xi: [f64; 2], one_minus_cos: f64, gradient_weight: f64) -> Complex {
        #[cfg(target_arch = "x86_64")]
        {
            if avx2() {
                // SAFETY: the CPU supports AVX2 (checked at run time).
                return unsafe { self.field_avx2(xi, one_minus_cos, gradient_weight) };
            }
        }
        self.field_generic::<V>(xi, one_minus_cos, gradient_weight)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn field_avx2(&self, xi: [f64; 2], omc: f64, gw: f64) -> Complex {
        self.field_generic::<W>(xi, omc, gw)
    }

    #[inline(always)]
    fn field_generic<V: Lane>(&self, xi: [f64; 2], omc: f64, gw: f64) -> Complex {
        if !self.in_poly_range() {
            return self.field_libm(xi, omc, gw);
        }
        let n = self.len();
        let (kex, key, klnx, klny) = (self.col(KEX), self.col(KEY), self.col(KLNX), self.col(KLNY));
        let (mx, my, kmx, kmy) = (self.col(MX), self.col(MY), self.col(KMX), self.col(KMY));
        let (kdepth, gx, gy) = (self.col(KDEPTH), self.col(GX), self.col(GY));
        let (amp_a, amp_b, ke2) = (self.col(AMP_A), self.col(AMP_B), self.col(KE2));
        let inv_k = 1.0 / self.k;
        let mut acc_re = V::splat(0.0);
        let mut acc_im = V::splat(0.0);
        for j in (0..n).step_by(LANES) {
            let (re, im) = edge_term_v(
                xi,
                omc,
                gw,
                inv_k,
                [
                    V::load(kex, j),
                    V::load(key, j),
                    V::load(klnx, j),
                    V::load(klny, j),
                    V::load(mx, j),
                    V::load(my, j),
                    V::load(kmx, j),
                    V::load(kmy, j),
                    V::load(kdepth, j),
                    V::load(gx, j),
                    V::load(gy, j),
                    V::load(amp_a, j),
                    V::load(amp_b, j),
                    V::load(ke2, j),
                ],
            );
            acc_re = acc_re + re;
            acc_im = acc_im + im;
        }
        let (r, i) = (acc_re.to_array(), acc_im.to_array());
        Complex::new((r[0] + r[1]) + (r[2] + r[3]), (i[0] + i[1]) + (i[2] + i[3]))
    }

    /// The same sum with libm's sin_cos (arguments beyond [`SINCOS_MAX_ARG`]).
    fn field_libm(&self, xi: [f64; 2], omc: f64, gw: f64) -> Complex {
        let inv_k = 1.0 / self.k;
        let mut acc_re = [0.0; LANES];
        let mut acc_im = [0.0; LANES];
        for j in 0..self.len() {
            let c = |i: usize| self.data[i * self.n + j];
            let (re, im) = edge_term(
                xi,
                omc,
                gw,
                inv_k,
                c(KEX),
                c(KEY),
                c(KLNX),
                c(KLNY),
                c(MX),
                c(MY),
                c(KMX),
                c(KMY),
                c(KDEPTH),
                c(GX),
                c(GY),
                c(AMP_A),
                c(AMP_B),
                c(KE2),
                f64::sin_cos,
            );
            acc_re[j % LANES] += re;
            acc_im[j % LANES] += im;
        }
        Complex::new(
            (acc_re[0] + acc_re[1]) + (acc_re[2] + acc_re[3]),
            (acc_im[0] + acc_im[1]) + (acc_im[2] + acc_im[3]),
        )
    }
}

#[cfg(target_arch = "x86_64")]
fn avx2() -> bool {
    use std::sync::atomic::{AtomicU8, Ordering};
    static STATE: AtomicU8 = AtomicU8::new(0); // 0 unknown, 1 no, 2 yes
    match STATE.load(Ordering::Relaxed) {
        0 => {
            let yes = std::arch::is_x86_feature_detected!("avx2");
            STATE.store(if yes { 2 } else { 1 }, Ordering::Relaxed);
            yes
        }
        s => s == 2,
    }
}

/// One edge's ψ̄_j (FSD Eq. 23), branch-free; `sc` is the sincos used.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn edge_term(
    xi: [f64; 2],
    omc: f64,
    gw: f64,
    inv_k: f64,
    kex: f64,
    key: f64,
    klnx: f64,
    klny: f64,
    mx: f64,
    my: f64,
    kmx: f64,
    kmy: f64,
    kdepth: f64,
    gx: f64,
    gy: f64,
    amp_a: f64,
    amp_b: f64,
    ke2: f64,
    sc: impl Fn(f64) -> (f64, f64),
) -> (f64, f64) {
    // ξ_eff = ξ − (1 − cos θ_o)∇z (docs/fsd.md §3); ζ = k(ξ_eff·e, e ξ_eff·m̂) (FSD Eq. 25).
    let (xex, xey) = (xi[0] - omc * gx, xi[1] - omc * gy);
    let zx = kex * xex + key * xey;
    let zy = klnx * xex + klny * xey;
    let z2 = zx * zx + zy * zy;
    // α₁, α₂ (FSD Eq. 26–27) from one sincos of y = ζ_x/2.
    let y = 0.5 * zx;
    let (sy, cy) = sc(y);
    let sinc = if y == 0.0 { 1.0 } else { sy / y };
    let y2 = y * y;
    // Series of A(x) = (cos y − sinc y)/x for |y| < 0.25 (edge_field::linear_profile).
    let series = y
        * (-1.0 / 6.0
            + y2 * (2.0 / 120.0
                + y2 * (-3.0 / 5040.0 + y2 * (4.0 / 362_880.0 + y2 * (-5.0 / 39_916_800.0)))));
    let direct = (cy - sinc) / zx;
    let lin = if y.abs() < 0.25 { series } else { direct };
    let pre = if z2 == 0.0 { 0.0 } else { zy / (2.0 * PI * z2) };
    let (a1, a2) = (pre * lin, pre * sinc);
    // Beam-gradient correction (docs/fsd.md §4): a, b ← φ(1 + i w ξ_eff·q/(k|ξ_eff|²σ²)).
    let x2 = xex * xex + xey * xey;
    let c = if x2 > 0.0 { gw * inv_k / x2 } else { 0.0 };
    let xm = xex * mx + xey * my;
    let xe_half = 0.5 * zx * inv_k; // ξ_eff·e/2
    let (ai, bi) = (amp_a * c * (xm - xe_half), amp_b * c * (xm + xe_half));
    // FSD Eq. 23: e^{ik(ωz − ξ·v)}·k e²·[(a − b)α₁ + i(a + b)/2·α₂].
    let (dr, di) = (amp_a - amp_b, ai - bi);
    let (sr, si) = (0.5 * (amp_a + amp_b), 0.5 * (ai + bi));
    let br = (dr * a1 - si * a2) * ke2;
    let bi2 = (di * a1 + sr * a2) * ke2;
    let phase = omc * kdepth - (xi[0] * kmx + xi[1] * kmy);
    let (sp, cp) = sc(phase);
    (cp * br - sp * bi2, sp * br + cp * bi2)
}

/// [`edge_term`] on [`LANES`] edges at once (same operations per lane; `e` holds kex, key,
/// klnx, klny, mx, my, kmx, kmy, kdepth, gx, gy, amp_a, amp_b, ke2).
#[inline(always)]
fn edge_term_v<V: Lane>(xi: [f64; 2], omc: f64, gw: f64, inv_k: f64, e: [V; 14]) -> (V, V) {
    let c = V::splat;
    let [kex, key, klnx, klny, mx, my, kmx, kmy, kdepth, gx, gy, amp_a, amp_b, ke2] = e;
    let (xex, xey) = (c(xi[0]) - c(omc) * gx, c(xi[1]) - c(omc) * gy);
    let zx = kex * xex + key * xey;
    let zy = klnx * xex + klny * xey;
    let z2 = zx * zx + zy * zy;
    let y = c(0.5) * zx;
    let (sy, cy) = sincos_v(y);
    let sinc = V::select(y.eq(c(0.0)), c(1.0), sy / y);
    let y2 = y * y;
    let series = y
        * (c(-1.0 / 6.0)
            + y2 * (c(2.0 / 120.0)
                + y2 * (c(-3.0 / 5040.0)
                    + y2 * (c(4.0 / 362_880.0) + y2 * c(-5.0 / 39_916_800.0)))));
    let direct = (cy - sinc) / zx;
    let lin = V::select(y.abs().lt(c(0.25)), series, direct);
    let pre = V::select(z2.eq(c(0.0)), c(0.0), zy / (c(2.0 * PI) * z2));
    let (a1, a2) = (pre * lin, pre * sinc);
    let x2 = xex * xex + xey * xey;
    let cc = V::select(x2.gt(c(0.0)), c(gw * inv_k) / x2, c(0.0));
    let xm = xex * mx + xey * my;
    let xe_half = c(0.5) * zx * c(inv_k);
    let (ai, bi) = (amp_a * cc * (xm - xe_half), amp_b * cc * (xm + xe_half));
    let (dr, di) = (amp_a - amp_b, ai - bi);
    let (sr, si) = (c(0.5) * (amp_a + amp_b), c(0.5) * (ai + bi));
    let br = (dr * a1 - si * a2) * ke2;
    let bi2 = (di * a1 + sr * a2) * ke2;
    let phase = c(omc) * kdepth - (c(xi[0]) * kmx + c(xi[1]) * kmy);
    let (sp, cp) = sincos_v(phase);
    (cp * br - sp * bi2, sp * br + cp * bi2)
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec2;

    #[test]
    fn poly_sincos_matches_libm() {
        let mut worst: f64 = 0.0;
        let mut state = 0x1234_5678_9abc_def0u64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        for i in 0..400_000 {
            // Log-uniform magnitudes 10⁻⁸ … SINCOS_MAX_ARG, both signs, and exact multiples of π/4.
            let x = if i % 10 == 0 {
                (i / 10) as f64 * std::f64::consts::FRAC_PI_4 * if i % 20 == 0 { 1.0 } else { -1.0 }
            } else {
                let m = (1e-8f64).ln() + next() * (SINCOS_MAX_ARG / 1e-8).ln();
                m.exp() * if next() < 0.5 { -1.0 } else { 1.0 }
            };
            if x.abs() > SINCOS_MAX_ARG {
                continue;
            }
            let (s, c) = sincos_poly(x);
            let (s0, c0) = x.sin_cos();
            worst = worst.max((s - s0).abs()).max((c - c0).abs());
        }
        println!("poly sincos: max |error| {worst:e}");
        assert!(worst <= 1e-15, "{worst:e}");
        assert_eq!(sincos_poly(0.0), (0.0, 1.0));
    }

    fn edges() -> Vec<DiffractingEdge> {
        (0..23)
            .map(|i| {
                let t = i as f64;
                DiffractingEdge {
                    mid: DVec2::new(3.0 + t, -1.5 + 0.7 * t),
                    edge: DVec2::new(1.2 + 0.1 * t, 0.7 - 0.2 * t),
                    normal: DVec2::new(-(0.7 - 0.2 * t), 1.2 + 0.1 * t).normalize(),
                    amp_a: 0.8 - 0.01 * t,
                    amp_b: 0.35 + 0.02 * t,
                    depth_mid: 2.0 - 0.3 * t,
                    depth_gradient: DVec2::new(0.4, -0.1 * (i % 3) as f64),
                    fold: i % 5 == 0,
                }
            })
            .collect()
    }

    /// The batch equals the scalar edge sum to rounding, with and without the gradient term,
    /// including ζ_x = 0 and |y| around the series switch.
    #[test]
    fn batch_matches_scalar_sum() {
        let k = 2.0 * PI / 0.9;
        let es = edges();
        let batch = EdgeBatch::new(k, &es);
        assert_eq!(batch.len() % LANES, 0);
        for i in 0..200 {
            let xi = DVec2::new(0.004 * i as f64 - 0.4, 0.003 * (i % 37) as f64 - 0.05);
            let omc = super::super::edge_field::one_minus_cos_from_sin2(xi.length_squared());
            for gw in [0.0, 0.7 / 625.0] {
                let scalar = es
                    .iter()
                    .fold(Complex::ZERO, |a, e| a + e.field(k, xi, omc, gw));
                let got = batch.field([xi.x, xi.y], omc, gw);
                let scale = es
                    .iter()
                    .map(|e| e.field(k, xi, omc, gw).abs())
                    .sum::<f64>();
                assert!(
                    (got - scalar).abs() <= 1e-12 * scale,
                    "i={i}: {got:?} vs {scalar:?}"
                );
                let libm = batch.field_libm([xi.x, xi.y], omc, gw);
                assert!((libm - got).abs() <= 1e-13 * scale, "i={i}: libm {libm:?}");
                // The generic (SSE2) build and the dispatched one agree bitwise.
                let generic = batch.field_generic::<V>([xi.x, xi.y], omc, gw);
                assert_eq!(generic.re.to_bits(), got.re.to_bits());
                assert_eq!(generic.im.to_bits(), got.im.to_bits());
            }
        }
    }
}
