//! Batched evaluation of ψ̄(ξ) = Σ_j ψ̄_j(ξ) (FSD Eq. 22–27) over a struct-of-arrays copy of the
//! aperture's edges, written so the compiler vectorises it: lane groups of [`LANES`] edges, no
//! branches (selects only), and a polynomial sincos with explicit range reduction instead of
//! the scalar libm calls. Per edge and direction: two sincos (the phase e^{−ikξ·v} and
//! y = ζ_x/2, shared by α₁ and α₂) and one division (1/(y|ζ|²) gives 1/y for sinc and 1/|ζ|²
//! for α and the gradient term); the edge length, k e²/(2π) and the amplitudes are folded into
//! the columns.
//!
//! Determinism: every lane performs the same IEEE operations (Rust never contracts a·b + c
//! into an FMA), the lane groups are summed in one fixed order (`EdgeBatch::finish`), and the
//! SSE2, AVX2 and AVX-512 builds of the same code (chosen at run time) execute the identical
//! operation sequence per lane, so the result is a pure function of the edges and ξ — bitwise
//! the same on any x86_64 CPU and for any thread count. It differs from the scalar
//! [`DiffractingEdge::field`] sum only by rounding (tested to 10⁻¹² relative).

use super::complex::Complex;
use super::edge_field::{DiffractingEdge, SERIES_HALF_X};

/// Edges per lane group (4 × f64 = one AVX2 register, two SSE2 registers, half an AVX-512 one).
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
/// 1/(2π), the k e²/(2π) prefactor of the edge field (FSD Eq. 23) as a product.
const INV_TWO_PI: f64 = 0.5 * std::f64::consts::FRAC_1_PI;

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

/// Operations of a group of f64 lanes (IEEE per lane, no fused operations). Bit operations act
/// on the IEEE bits of each lane.
trait Lane:
    Copy
    + std::ops::Add<Output = Self>
    + std::ops::Sub<Output = Self>
    + std::ops::Mul<Output = Self>
    + std::ops::Div<Output = Self>
{
    type M: Copy;
    /// Lanes (4, or 8 for AVX-512).
    const N: usize;
    fn splat(x: f64) -> Self;
    /// Lanes j..j+N of `s`.
    fn load(s: &[f64], j: usize) -> Self;
    /// Writes the N lanes to `out[..N]`.
    fn store(self, out: &mut [f64]);
    fn abs(self) -> Self;
    fn lt(self, o: Self) -> Self::M;
    /// m ? a : b per lane.
    fn select(m: Self::M, a: Self, b: Self) -> Self;
    /// maxpd semantics: self > o ? self : o.
    fn max(self, o: Self) -> Self;
    fn and(self, o: Self) -> Self;
    fn xor(self, o: Self) -> Self;
    /// The bits shifted left by 62 (bit 1 of the integer part of a [`ROUND_MAGIC`] sum to the
    /// sign).
    fn shl62(self) -> Self;
    /// The bits plus one (as a 64-bit integer).
    fn inc_bits(self) -> Self;
    /// Per lane: bit 0 of `t`'s bits set ? a : b.
    fn select_odd(t: Self, a: Self, b: Self) -> Self;
}

#[cfg(target_arch = "x86_64")]
mod lanes {
    // SSE2 intrinsics are safe to call on x86_64 in recent Rust; older compilers need `unsafe`.
    #![allow(unused_unsafe)]
    use super::{Lane, LANES};
    use std::arch::x86_64::*;

    /// Four lanes in two SSE2 registers (SSE2 is the x86_64 baseline: no detection needed).
    #[derive(Clone, Copy)]
    pub struct V(pub __m128d, pub __m128d);
    #[derive(Clone, Copy)]
    pub struct M(__m128d, __m128d);

    macro_rules! each {
        ($f:ident, $a:expr, $b:expr) => {
            // SAFETY: SSE2 is part of the x86_64 baseline.
            unsafe { V($f($a.0, $b.0), $f($a.1, $b.1)) }
        };
    }
    macro_rules! each_int {
        ($a:expr, |$x:ident| $body:expr) => {{
            // SAFETY: SSE2 is part of the x86_64 baseline.
            let f = |$x: __m128d| unsafe { _mm_castsi128_pd($body) };
            V(f($a.0), f($a.1))
        }};
    }

    impl Lane for V {
        type M = M;
        const N: usize = LANES;
        #[inline(always)]
        fn splat(x: f64) -> V {
            // SAFETY: SSE2 baseline.
            let r = unsafe { _mm_set1_pd(x) };
            V(r, r)
        }
        #[inline(always)]
        fn load(s: &[f64], j: usize) -> V {
            let s = &s[j..j + 4];
            // SAFETY: s has 4 elements; unaligned loads.
            unsafe { V(_mm_loadu_pd(s.as_ptr()), _mm_loadu_pd(s.as_ptr().add(2))) }
        }
        #[inline(always)]
        fn store(self, out: &mut [f64]) {
            let out = &mut out[..4];
            // SAFETY: out has 4 elements.
            unsafe {
                _mm_storeu_pd(out.as_mut_ptr(), self.0);
                _mm_storeu_pd(out.as_mut_ptr().add(2), self.1);
            }
        }
        #[inline(always)]
        fn abs(self) -> V {
            each!(_mm_andnot_pd, V::splat(-0.0), self)
        }
        #[inline(always)]
        fn lt(self, o: V) -> M {
            let v = each!(_mm_cmplt_pd, self, o);
            M(v.0, v.1)
        }
        #[inline(always)]
        fn select(m: M, a: V, b: V) -> V {
            let m = V(m.0, m.1);
            let x = each!(_mm_and_pd, m, a);
            let y = each!(_mm_andnot_pd, m, b);
            each!(_mm_or_pd, x, y)
        }
        #[inline(always)]
        fn max(self, o: V) -> V {
            each!(_mm_max_pd, self, o)
        }
        #[inline(always)]
        fn and(self, o: V) -> V {
            each!(_mm_and_pd, self, o)
        }
        #[inline(always)]
        fn xor(self, o: V) -> V {
            each!(_mm_xor_pd, self, o)
        }
        #[inline(always)]
        fn shl62(self) -> V {
            each_int!(self, |x| _mm_slli_epi64::<62>(_mm_castpd_si128(x)))
        }
        #[inline(always)]
        fn inc_bits(self) -> V {
            each_int!(self, |x| _mm_add_epi64(
                _mm_castpd_si128(x),
                _mm_set1_epi64x(1)
            ))
        }
        #[inline(always)]
        fn select_odd(t: V, a: V, b: V) -> V {
            // Bit 0 to the sign, the sign over the high dword, the high dwords over the lane.
            let m = each_int!(t, |x| _mm_shuffle_epi32::<0b11_11_01_01>(_mm_srai_epi32::<
                31,
            >(
                _mm_slli_epi64::<63>(_mm_castpd_si128(x))
            )));
            V::select(M(m.0, m.1), a, b)
        }
    }

    macro_rules! binop {
        ($ty:ident, $tr:ident, $f:ident, $op:ident) => {
            impl std::ops::$tr for $ty {
                type Output = $ty;
                #[inline(always)]
                fn $f(self, o: $ty) -> $ty {
                    each!($op, self, o)
                }
            }
        };
    }
    binop!(V, Add, add, _mm_add_pd);
    binop!(V, Sub, sub, _mm_sub_pd);
    binop!(V, Mul, mul, _mm_mul_pd);
    binop!(V, Div, div, _mm_div_pd);

    /// Four lanes in one AVX register: the same per-lane operations as [`V`] (so the same bits),
    /// used only inside `#[target_feature(enable = "avx2")]` code, where these always-inlined
    /// wrappers let the intrinsics inline.
    #[derive(Clone, Copy)]
    pub struct W(__m256d);

    // SAFETY (all W methods): only reached from AVX2-enabled code (`field_avx2`, `field_avx512`).
    impl Lane for W {
        type M = W;
        const N: usize = LANES;
        #[inline(always)]
        fn splat(x: f64) -> W {
            unsafe { W(_mm256_set1_pd(x)) }
        }
        #[inline(always)]
        fn load(s: &[f64], j: usize) -> W {
            let s = &s[j..j + 4];
            unsafe { W(_mm256_loadu_pd(s.as_ptr())) }
        }
        #[inline(always)]
        fn store(self, out: &mut [f64]) {
            let out = &mut out[..4];
            unsafe { _mm256_storeu_pd(out.as_mut_ptr(), self.0) };
        }
        #[inline(always)]
        fn abs(self) -> W {
            unsafe { W(_mm256_andnot_pd(_mm256_set1_pd(-0.0), self.0)) }
        }
        #[inline(always)]
        fn lt(self, o: W) -> W {
            unsafe { W(_mm256_cmp_pd::<_CMP_LT_OS>(self.0, o.0)) }
        }
        #[inline(always)]
        fn select(m: W, a: W, b: W) -> W {
            // The masks are all-ones or zero: blendv (sign bit) is the and/andnot/or select.
            unsafe { W(_mm256_blendv_pd(b.0, a.0, m.0)) }
        }
        #[inline(always)]
        fn max(self, o: W) -> W {
            unsafe { W(_mm256_max_pd(self.0, o.0)) }
        }
        #[inline(always)]
        fn and(self, o: W) -> W {
            unsafe { W(_mm256_and_pd(self.0, o.0)) }
        }
        #[inline(always)]
        fn xor(self, o: W) -> W {
            unsafe { W(_mm256_xor_pd(self.0, o.0)) }
        }
        #[inline(always)]
        fn shl62(self) -> W {
            unsafe {
                W(_mm256_castsi256_pd(_mm256_slli_epi64::<62>(
                    _mm256_castpd_si256(self.0),
                )))
            }
        }
        #[inline(always)]
        fn inc_bits(self) -> W {
            unsafe {
                W(_mm256_castsi256_pd(_mm256_add_epi64(
                    _mm256_castpd_si256(self.0),
                    _mm256_set1_epi64x(1),
                )))
            }
        }
        #[inline(always)]
        fn select_odd(t: W, a: W, b: W) -> W {
            // blendv reads the sign bit: bit 0 shifted there.
            unsafe {
                let m = _mm256_slli_epi64::<63>(_mm256_castpd_si256(t.0));
                W(_mm256_blendv_pd(b.0, a.0, _mm256_castsi256_pd(m)))
            }
        }
    }

    macro_rules! wop {
        ($ty:ident, $tr:ident, $f:ident, $op:ident) => {
            impl std::ops::$tr for $ty {
                type Output = $ty;
                #[inline(always)]
                fn $f(self, o: $ty) -> $ty {
                    unsafe { $ty($op(self.0, o.0)) }
                }
            }
        };
    }
    wop!(W, Add, add, _mm256_add_pd);
    wop!(W, Sub, sub, _mm256_sub_pd);
    wop!(W, Mul, mul, _mm256_mul_pd);
    wop!(W, Div, div, _mm256_div_pd);

    /// Eight lanes in one AVX-512 register (two lane groups of [`LANES`] side by side), the same
    /// per-lane operations again; only inside `#[target_feature(enable = "avx512f")]` code.
    #[derive(Clone, Copy)]
    pub struct Z(__m512d);

    // SAFETY (all Z methods): only reached from AVX-512F-enabled code (`field_avx512`).
    impl Lane for Z {
        type M = __mmask8;
        const N: usize = 2 * LANES;
        #[inline(always)]
        fn splat(x: f64) -> Z {
            unsafe { Z(_mm512_set1_pd(x)) }
        }
        #[inline(always)]
        fn load(s: &[f64], j: usize) -> Z {
            let s = &s[j..j + 8];
            unsafe { Z(_mm512_loadu_pd(s.as_ptr())) }
        }
        #[inline(always)]
        fn store(self, out: &mut [f64]) {
            let out = &mut out[..8];
            unsafe { _mm512_storeu_pd(out.as_mut_ptr(), self.0) };
        }
        #[inline(always)]
        fn abs(self) -> Z {
            unsafe { Z(_mm512_abs_pd(self.0)) }
        }
        #[inline(always)]
        fn lt(self, o: Z) -> __mmask8 {
            unsafe { _mm512_cmp_pd_mask::<_CMP_LT_OS>(self.0, o.0) }
        }
        #[inline(always)]
        fn select(m: __mmask8, a: Z, b: Z) -> Z {
            unsafe { Z(_mm512_mask_blend_pd(m, b.0, a.0)) }
        }
        #[inline(always)]
        fn max(self, o: Z) -> Z {
            unsafe { Z(_mm512_max_pd(self.0, o.0)) }
        }
        #[inline(always)]
        fn and(self, o: Z) -> Z {
            unsafe {
                Z(_mm512_castsi512_pd(_mm512_and_si512(
                    _mm512_castpd_si512(self.0),
                    _mm512_castpd_si512(o.0),
                )))
            }
        }
        #[inline(always)]
        fn xor(self, o: Z) -> Z {
            unsafe {
                Z(_mm512_castsi512_pd(_mm512_xor_si512(
                    _mm512_castpd_si512(self.0),
                    _mm512_castpd_si512(o.0),
                )))
            }
        }
        #[inline(always)]
        fn shl62(self) -> Z {
            unsafe {
                Z(_mm512_castsi512_pd(_mm512_slli_epi64::<62>(
                    _mm512_castpd_si512(self.0),
                )))
            }
        }
        #[inline(always)]
        fn inc_bits(self) -> Z {
            unsafe {
                Z(_mm512_castsi512_pd(_mm512_add_epi64(
                    _mm512_castpd_si512(self.0),
                    _mm512_set1_epi64(1),
                )))
            }
        }
        #[inline(always)]
        fn select_odd(t: Z, a: Z, b: Z) -> Z {
            unsafe {
                let m = _mm512_test_epi64_mask(_mm512_castpd_si512(t.0), _mm512_set1_epi64(1));
                Z(_mm512_mask_blend_pd(m, b.0, a.0))
            }
        }
    }

    wop!(Z, Add, add, _mm512_add_pd);
    wop!(Z, Sub, sub, _mm512_sub_pd);
    wop!(Z, Mul, mul, _mm512_mul_pd);
    wop!(Z, Div, div, _mm512_div_pd);
}

#[cfg(not(target_arch = "x86_64"))]
mod lanes {
    use super::{Lane, LANES};

    #[derive(Debug, Clone, Copy)]
    pub struct V(pub [f64; LANES]);

    impl V {
        fn bits(self, f: impl Fn(u64) -> u64) -> V {
            V(self.0.map(|x| f64::from_bits(f(x.to_bits()))))
        }
        fn zip(self, o: V, f: impl Fn(f64, f64) -> f64) -> V {
            V(std::array::from_fn(|l| f(self.0[l], o.0[l])))
        }
    }

    impl Lane for V {
        type M = [bool; LANES];
        const N: usize = LANES;
        fn splat(x: f64) -> V {
            V([x; LANES])
        }
        fn load(s: &[f64], j: usize) -> V {
            V(std::array::from_fn(|l| s[j + l]))
        }
        fn store(self, out: &mut [f64]) {
            out[..LANES].copy_from_slice(&self.0);
        }
        fn abs(self) -> V {
            V(self.0.map(f64::abs))
        }
        fn lt(self, o: V) -> [bool; LANES] {
            std::array::from_fn(|l| self.0[l] < o.0[l])
        }
        fn select(m: [bool; LANES], a: V, b: V) -> V {
            V(std::array::from_fn(|l| if m[l] { a.0[l] } else { b.0[l] }))
        }
        fn max(self, o: V) -> V {
            self.zip(o, |a, b| if a > b { a } else { b })
        }
        fn and(self, o: V) -> V {
            self.zip(o, |a, b| f64::from_bits(a.to_bits() & b.to_bits()))
        }
        fn xor(self, o: V) -> V {
            self.zip(o, |a, b| f64::from_bits(a.to_bits() ^ b.to_bits()))
        }
        fn shl62(self) -> V {
            self.bits(|b| b << 62)
        }
        fn inc_bits(self) -> V {
            self.bits(|b| b.wrapping_add(1))
        }
        fn select_odd(t: V, a: V, b: V) -> V {
            V(std::array::from_fn(|l| {
                if t.0[l].to_bits() & 1 == 1 {
                    a.0[l]
                } else {
                    b.0[l]
                }
            }))
        }
    }

    macro_rules! binop {
        ($tr:ident, $f:ident, $op:tt) => {
            impl std::ops::$tr for V {
                type Output = V;
                fn $f(self, o: V) -> V {
                    self.zip(o, |a, b| a $op b)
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
use lanes::{W, Z};

/// [`sincos_poly`] on a lane group: the identical floating-point operations per lane (so the same
/// bits), with the quadrant q = n mod 4 read from the low bits of t = x·2/π + 1.5·2⁵² (whose
/// ulp is 1, so its mantissa holds 2⁵¹ + n) instead of recomputed in floating point.
#[inline(always)]
fn sincos_v<V: Lane>(x: V) -> (V, V) {
    let c = V::splat;
    let t = x * c(TWO_OVER_PI) + c(ROUND_MAGIC);
    let n = t - c(ROUND_MAGIC);
    let r = ((x - n * c(PIO2_1)) - n * c(PIO2_2)) - n * c(PIO2_3);
    let z = r * r;
    let s = r + r * z * (c(S1) + z * (c(S2) + z * (c(S3) + z * (c(S4) + z * (c(S5) + z * c(S6))))));
    let hz = c(0.5) * z;
    let w = c(1.0) - hz;
    let co = w
        + (((c(1.0) - w) - hz)
            + z * z * (c(C1) + z * (c(C2) + z * (c(C3) + z * (c(C4) + z * (c(C5) + z * c(C6)))))));
    // Odd q: sin ↔ cos. sin flips sign for q ∈ {2, 3} (bit 1 of q), cos for q ∈ {1, 2} (bit 1
    // of q + 1).
    let (sv, cv) = (V::select_odd(t, co, s), V::select_odd(t, s, co));
    let sign = c(-0.0);
    let sin = sv.xor(t.shl62().and(sign));
    let cos = cv.xor(t.inc_bits().shl62().and(sign));
    (sin, cos)
}

/// Below this |y| = |ζ_x|/2, sinc y = 1 (in f64 already below 2⁻²⁶) and y is replaced by 1 in
/// the shared reciprocal, so that y|ζ|² ≥ 4|y|³ > 10⁻³⁰⁰ stays a normal number above it.
const Y_TINY: f64 = 1e-100;
/// Floor of the product whose reciprocal gives 1/y and 1/|ζ|²: reached only at ζ = 0 (padding,
/// ξ_eff = 0, where every term is 0 anyway) or |ζ| < 10⁻¹⁵⁰, which `field` routes to the exact
/// scalar sum (|ξ|² < [`XI2_EXACT_MIN`]) unless ξ_eff cancels (|∇z| ≥ 2, a measure-zero set).
const D_MIN: f64 = 1e-300;
/// Directions with |ξ|² below this take the scalar path with plain divisions (see [`D_MIN`]).
const XI2_EXACT_MIN: f64 = 1e-200;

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
// Amplitudes times k e_j²/(2π) (FSD Eq. 23's 1/(kR|Ξ_j|) with R = 1, and α's 1/(2π)):
const AMP_D: usize = 11; // (a − b)
const AMP_S: usize = 12; // (a + b)/2
const AMP_A: usize = 13; // a
const AMP_B: usize = 14; // b
const KE2: usize = 15; // k e_j² (gradient term: 1/(k|ξ_eff|²) = k e²/|ζ|²)
const COLUMNS: usize = 16;

/// Struct-of-arrays copy of the diffracting edges with the per-edge constants of FSD Eq. 23
/// folded in, padded with inert edges to a multiple of [`LANES`].
#[derive(Debug, Clone, Default)]
pub struct EdgeBatch {
    /// 1/k.
    inv_k: f64,
    /// Padded edge count.
    n: usize,
    /// COLUMNS columns of n values each.
    data: Vec<f64>,
    /// Every phase at |ξ| < 1 is within [`SINCOS_MAX_ARG`] (see `in_poly_range`).
    poly_range: bool,
}

impl EdgeBatch {
    pub fn new(k: f64, edges: &[DiffractingEdge]) -> Self {
        Self::new_in(k, edges, Vec::new())
    }

    /// [`EdgeBatch::new`] in the storage of `data` (any length: it is overwritten).
    #[inline(always)]
    pub fn new_in(k: f64, edges: &[DiffractingEdge], mut data: Vec<f64>) -> Self {
        let n = edges.len().div_ceil(LANES) * LANES;
        // Every value is written below (the edges' rows, then the padding), so a recycled
        // buffer is only resized — not zeroed first, which was a 5–10 kB memset per lobe.
        data.resize(COLUMNS * n, 0.0);
        // Bounds for the range check of the phases: max |v_j| + max e_j/2 (≥ max(|v_j| + e_j/2):
        // a bound is all the check needs), max |∇z|, max |z(v_j)|, max k e_j. Maxima of lengths
        // from their squares and k·max e_j (sqrt and the rounding of k·e are monotonic: the
        // same values, one sqrt per edge fewer); plain comparisons, equal to f64::max here (the
        // maxima start at 0; a NaN compares false, as f64::max ignores it) without its NaN
        // handling.
        let (mut max_mid2, mut max_gradient2, mut max_depth, mut max_length) =
            (0f64, 0f64, 0f64, 0f64);
        {
            // One slice per column: no index arithmetic or bounds check per value.
            let mut cols: [&mut [f64]; COLUMNS] = Default::default();
            let mut rest = data.as_mut_slice();
            for c in cols.iter_mut() {
                let (col, tail) = rest.split_at_mut(n);
                *c = col;
                rest = tail;
            }
            for (j, e) in edges.iter().enumerate() {
                let len = e.length();
                let ke2 = k * e.edge.length_squared();
                let w = ke2 * INV_TWO_PI;
                let row: [f64; COLUMNS] = [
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
                    (e.amp_a - e.amp_b) * w,
                    0.5 * (e.amp_a + e.amp_b) * w,
                    e.amp_a * w,
                    e.amp_b * w,
                    ke2,
                ];
                for (col, v) in cols.iter_mut().zip(row) {
                    col[j] = v;
                }
                let m2 = e.mid.length_squared();
                if m2 > max_mid2 {
                    max_mid2 = m2;
                }
                let g2 = e.depth_gradient.length_squared();
                if g2 > max_gradient2 {
                    max_gradient2 = g2;
                }
                if e.depth_mid.abs() > max_depth {
                    max_depth = e.depth_mid.abs();
                }
                if len > max_length {
                    max_length = len;
                }
            }
            // Inert padding: all columns 0 make every term of the edge exactly 0.
            for col in cols.iter_mut() {
                col[edges.len()..].fill(0.0);
            }
        }
        let (max_gradient, max_k_length) = (max_gradient2.sqrt(), k * max_length);
        let reach = max_mid2.sqrt() + 0.5 * max_length;
        EdgeBatch {
            inv_k: 1.0 / k,
            n,
            data,
            poly_range: Self::in_poly_range(k, reach, max_gradient, max_depth, max_k_length),
        }
    }

    /// Takes the storage out (for reuse by [`EdgeBatch::new_in`]), leaving an empty batch.
    pub fn take_storage(&mut self) -> Vec<f64> {
        self.n = 0;
        std::mem::take(&mut self.data)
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
    fn in_poly_range(k: f64, reach: f64, max_gradient: f64, max_depth: f64, max_kl: f64) -> bool {
        let phase = k * (max_depth + reach);
        let half_zeta = 0.5 * max_kl * (1.0 + max_gradient);
        phase.max(half_zeta) <= SINCOS_MAX_ARG
    }

    /// ψ̄(ξ) = Σ_j ψ̄_j(ξ), the same quantity as summing [`DiffractingEdge::field`] (FSD Eq. 23
    /// with the depth phase and beam-gradient correction, docs/fsd.md §3–4).
    #[inline]
    pub fn field(&self, xi: [f64; 2], one_minus_cos: f64, gradient_weight: f64) -> Complex {
        if !self.poly_range || xi[0] * xi[0] + xi[1] * xi[1] < XI2_EXACT_MIN {
            return self.field_libm(xi, one_minus_cos, gradient_weight);
        }
        #[cfg(target_arch = "x86_64")]
        {
            match simd_level() {
                // SAFETY: the CPU supports the feature (checked at run time).
                Simd::Avx512 => {
                    return unsafe { self.field_avx512(xi, one_minus_cos, gradient_weight) }
                }
                Simd::Avx2 => {
                    return unsafe { self.field_avx2(xi, one_minus_cos, gradient_weight) }
                }
                Simd::Sse2 => {}
            }
        }
        self.field_lanes::<V>(xi, one_minus_cos, gradient_weight)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn field_avx2(&self, xi: [f64; 2], omc: f64, gw: f64) -> Complex {
        self.field_lanes::<W>(xi, omc, gw)
    }

    /// The column values of lanes j.. as one `L`.
    #[inline(always)]
    fn load<L: Lane>(&self, j: usize) -> [L; COLUMNS] {
        // Spelled out: through a closure (`array::from_fn`) the loads would not inline into the
        // target-feature callers, leaving a call per load.
        macro_rules! cols {
            ($($c:expr),*) => { [$(L::load(self.col($c), j)),*] };
        }
        cols!(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15)
    }

    /// The fixed summation order every path follows: lane group g (edges 4g..4g+3) adds into
    /// partial sum g mod 2, lane-wise, in increasing g; then the two partial sums lane-wise and
    /// the lanes as (0 + 1) + (2 + 3).
    #[inline(always)]
    fn finish(even: [f64; 2 * LANES], odd: [f64; 2 * LANES]) -> Complex {
        // even/odd: re lanes then im lanes.
        let s: [f64; 2 * LANES] = std::array::from_fn(|l| even[l] + odd[l]);
        Complex::new((s[0] + s[1]) + (s[2] + s[3]), (s[4] + s[5]) + (s[6] + s[7]))
    }

    /// The sum with a 4-lane type, two partial sums (also two independent chains per step).
    #[inline(always)]
    fn field_lanes<L: Lane>(&self, xi: [f64; 2], omc: f64, gw: f64) -> Complex {
        let groups = self.n / LANES;
        let zero = L::splat(0.0);
        let (mut re, mut im) = ([zero; 2], [zero; 2]);
        for g in 0..groups {
            let (r, i) = edge_term_v(xi, omc, gw, self.inv_k, self.load::<L>(g * L::N));
            re[g % 2] = re[g % 2] + r;
            im[g % 2] = im[g % 2] + i;
        }
        let (mut even, mut odd) = ([0.0; 2 * LANES], [0.0; 2 * LANES]);
        re[0].store(&mut even[..LANES]);
        im[0].store(&mut even[LANES..]);
        re[1].store(&mut odd[..LANES]);
        im[1].store(&mut odd[LANES..]);
        Self::finish(even, odd)
    }

    /// The same sum with AVX-512: a register holds groups 2m (low half) and 2m + 1 (high half),
    /// so its lanes are the two partial sums; an odd last group goes through AVX2 into the even
    /// sum, last, as in [`EdgeBatch::field_lanes`].
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f,avx2")]
    unsafe fn field_avx512(&self, xi: [f64; 2], omc: f64, gw: f64) -> Complex {
        let groups = self.n / LANES;
        let (mut re, mut im) = (Z::splat(0.0), Z::splat(0.0));
        for p in 0..groups / 2 {
            let (r, i) = edge_term_v(xi, omc, gw, self.inv_k, self.load::<Z>(p * Z::N));
            re = re + r;
            im = im + i;
        }
        let (mut a, mut b) = ([0.0; 2 * LANES], [0.0; 2 * LANES]);
        re.store(&mut a);
        im.store(&mut b);
        let mut even: [f64; 2 * LANES] =
            std::array::from_fn(|l| if l < LANES { a[l] } else { b[l - LANES] });
        let odd: [f64; 2 * LANES] =
            std::array::from_fn(|l| if l < LANES { a[LANES + l] } else { b[l] });
        if groups % 2 == 1 {
            let (r, i) = edge_term_v(
                xi,
                omc,
                gw,
                self.inv_k,
                self.load::<W>((groups - 1) * LANES),
            );
            let mut t = [0.0; 2 * LANES];
            r.store(&mut t[..LANES]);
            i.store(&mut t[LANES..]);
            even.iter_mut().zip(t).for_each(|(x, y)| *x += y);
        }
        Self::finish(even, odd)
    }

    /// The same sum with libm's sin_cos and plain divisions (arguments beyond
    /// [`SINCOS_MAX_ARG`], and |ξ|² < [`XI2_EXACT_MIN`]).
    fn field_libm(&self, xi: [f64; 2], omc: f64, gw: f64) -> Complex {
        let mut acc_re = [0.0; LANES];
        let mut acc_im = [0.0; LANES];
        for j in 0..self.len() {
            let c = |i: usize| self.data[i * self.n + j];
            let (re, im) = edge_term(
                xi,
                omc,
                gw,
                self.inv_k,
                std::array::from_fn(c),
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
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Simd {
    Sse2,
    Avx2,
    Avx512,
}

/// The widest supported instruction set, detected once.
#[cfg(target_arch = "x86_64")]
fn simd_level() -> Simd {
    use std::sync::atomic::{AtomicU8, Ordering};
    static STATE: AtomicU8 = AtomicU8::new(0); // 0 unknown, else 1 + level
    let levels = [Simd::Sse2, Simd::Avx2, Simd::Avx512];
    match STATE.load(Ordering::Relaxed) {
        0 => {
            let level = if std::arch::is_x86_feature_detected!("avx512f") {
                Simd::Avx512
            } else if std::arch::is_x86_feature_detected!("avx2") {
                Simd::Avx2
            } else {
                Simd::Sse2
            };
            STATE.store(1 + level as u8, Ordering::Relaxed);
            level
        }
        s => levels[(s - 1) as usize],
    }
}

/// One edge's ψ̄_j (FSD Eq. 23) with plain divisions, the reference for [`edge_term_v`]; `sc` is
/// the sincos used and `e` the row of columns.
#[inline(always)]
fn edge_term(
    xi: [f64; 2],
    omc: f64,
    gw: f64,
    inv_k: f64,
    e: [f64; COLUMNS],
    sc: impl Fn(f64) -> (f64, f64),
) -> (f64, f64) {
    // ξ_eff = ξ − (1 − cos θ_o)∇z (docs/fsd.md §3); ζ = k(ξ_eff·e, e ξ_eff·m̂) (FSD Eq. 25).
    let (xex, xey) = (xi[0] - omc * e[GX], xi[1] - omc * e[GY]);
    let zx = e[KEX] * xex + e[KEY] * xey;
    let zy = e[KLNX] * xex + e[KLNY] * xey;
    let z2 = zx * zx + zy * zy;
    // α₁, α₂ (FSD Eq. 26–27) times 2π/(k e²), from one sincos of y = ζ_x/2.
    let y = 0.5 * zx;
    let (sy, cy) = sc(y);
    let sinc = if y == 0.0 { 1.0 } else { sy / y };
    let lin = if y.abs() < SERIES_HALF_X {
        linear_series(y)
    } else {
        (cy - sinc) / zx
    };
    let pre = if z2 == 0.0 { 0.0 } else { zy / z2 };
    // Beam-gradient correction (docs/fsd.md §4): a, b ← φ(1 + i w ξ_eff·q/(k|ξ_eff|²σ²)).
    let x2 = xex * xex + xey * xey;
    let cc = if x2 > 0.0 { gw * inv_k / x2 } else { 0.0 };
    let xm = xex * e[MX] + xey * e[MY];
    let h = y * inv_k; // ξ_eff·e/2
    let (ta, tb) = (e[AMP_A] * (xm - h), e[AMP_B] * (xm + h));
    let (di, si) = ((ta - tb) * cc, (ta + tb) * (0.5 * cc));
    // FSD Eq. 23: e^{ik(ωz − ξ·v)}·k e²·[(a − b)α₁ + i(a + b)/2·α₂].
    let br = e[AMP_D] * (pre * lin) - si * (pre * sinc);
    let bi = di * (pre * lin) + e[AMP_S] * (pre * sinc);
    let phase = omc * e[KDEPTH] - (xi[0] * e[KMX] + xi[1] * e[KMY]);
    let (sp, cp) = sc(phase);
    (cp * br - sp * bi, sp * br + cp * bi)
}

/// A(x) = (cos y − sinc y)/x, x = 2y, by its series for |y| < [`SERIES_HALF_X`]
/// (edge_field::linear_profile).
#[inline(always)]
fn linear_series(y: f64) -> f64 {
    let y2 = y * y;
    y * (-1.0 / 6.0
        + y2 * (2.0 / 120.0
            + y2 * (-3.0 / 5040.0 + y2 * (4.0 / 362_880.0 + y2 * (-5.0 / 39_916_800.0)))))
}

/// [`edge_term`] on a lane group, branch-free, with one division: r = 1/(|y|·|ζ|²) gives
/// 1/|y| = r|ζ|² and 1/|ζ|² = r|y| (and 1/(k|ξ_eff|²) = k e²/|ζ|², since |ζ| = k e |ξ_eff|
/// for the orthonormal (ê, m̂)). Equal to [`edge_term`] to rounding.
#[inline(always)]
fn edge_term_v<V: Lane>(xi: [f64; 2], omc: f64, gw: f64, inv_k: f64, e: [V; COLUMNS]) -> (V, V) {
    let c = V::splat;
    let (xex, xey) = (c(xi[0]) - c(omc) * e[GX], c(xi[1]) - c(omc) * e[GY]);
    let zx = e[KEX] * xex + e[KEY] * xey;
    let zy = e[KLNX] * xex + e[KLNY] * xey;
    let z2 = zx * zx + zy * zy;
    let y = c(0.5) * zx;
    let (sy, cy) = sincos_v(y);
    let ay = y.abs();
    let tiny = ay.lt(c(Y_TINY));
    let ay = V::select(tiny, c(1.0), ay);
    let r = c(1.0) / (ay * z2).max(c(D_MIN));
    let inv_y = (r * z2).xor(y.and(c(-0.0))); // 1/y, sign restored
    let inv_z2 = r * ay;
    let sinc = V::select(tiny, c(1.0), sy * inv_y);
    let y2 = y * y;
    let series = y
        * (c(-1.0 / 6.0)
            + y2 * (c(2.0 / 120.0)
                + y2 * (c(-3.0 / 5040.0)
                    + y2 * (c(4.0 / 362_880.0) + y2 * c(-5.0 / 39_916_800.0)))));
    let direct = (cy - sinc) * (c(0.5) * inv_y);
    let lin = V::select(y.abs().lt(c(SERIES_HALF_X)), series, direct);
    let pre = zy * inv_z2;
    let (pl, ps) = (pre * lin, pre * sinc);
    let cc = c(gw) * e[KE2] * inv_z2;
    let xm = xex * e[MX] + xey * e[MY];
    let h = y * c(inv_k);
    let (ta, tb) = (e[AMP_A] * (xm - h), e[AMP_B] * (xm + h));
    let (di, si) = ((ta - tb) * cc, (ta + tb) * (c(0.5) * cc));
    let br = e[AMP_D] * pl - si * ps;
    let bi = di * pl + e[AMP_S] * ps;
    let phase = c(omc) * e[KDEPTH] - (c(xi[0]) * e[KMX] + c(xi[1]) * e[KMY]);
    let (sp, cp) = sincos_v(phase);
    (cp * br - sp * bi, sp * br + cp * bi)
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec2;
    use std::f64::consts::PI;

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

    /// The lane sincos equals the scalar one bitwise, for every lane type this CPU runs.
    #[test]
    fn lane_sincos_matches_scalar_bitwise() {
        let mut xs: Vec<f64> = (-400..=400)
            .map(|i| i as f64 * std::f64::consts::FRAC_PI_4)
            .collect();
        let mut x = 1e-9;
        while x < SINCOS_MAX_ARG {
            xs.extend([x, -x, x * 1.000_000_1, -x * 0.999_999_9]);
            x *= 1.37;
        }
        xs.extend([0.0, -0.0, 1e-300]);
        xs.truncate(xs.len() / 8 * 8);
        fn check<L: Lane>(xs: &[f64]) {
            let (mut s, mut c) = (vec![0.0; L::N], vec![0.0; L::N]);
            for chunk in xs.chunks(L::N) {
                let (sv, cv) = sincos_v(L::load(chunk, 0));
                sv.store(&mut s);
                cv.store(&mut c);
                for (l, &x) in chunk.iter().enumerate() {
                    let (s0, c0) = sincos_poly(x);
                    assert_eq!(
                        (s[l].to_bits(), c[l].to_bits()),
                        (s0.to_bits(), c0.to_bits()),
                        "{x}"
                    );
                }
            }
        }
        check::<V>(&xs);
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx2") {
                // SAFETY: AVX2 checked.
                #[target_feature(enable = "avx2")]
                unsafe fn avx2(xs: &[f64]) {
                    check::<W>(xs)
                }
                unsafe { avx2(&xs) };
            }
            if std::arch::is_x86_feature_detected!("avx512f") {
                // SAFETY: AVX-512F checked.
                #[target_feature(enable = "avx512f,avx2")]
                unsafe fn avx512(xs: &[f64]) {
                    check::<Z>(xs)
                }
                unsafe { avx512(&xs) };
            }
        }
    }

    fn edges(count: usize) -> Vec<DiffractingEdge> {
        (0..count)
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

    /// Every path this CPU runs (SSE2, AVX2, AVX-512) at ξ, checked bitwise against each other.
    fn all_paths(batch: &EdgeBatch, xi: [f64; 2], omc: f64, gw: f64) -> Complex {
        let generic = batch.field_lanes::<V>(xi, omc, gw);
        let same = |c: Complex, what: &str| {
            assert_eq!(
                (c.re.to_bits(), c.im.to_bits()),
                (generic.re.to_bits(), generic.im.to_bits()),
                "{what} at {xi:?}"
            );
        };
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx2") {
                // SAFETY: AVX2 checked.
                same(unsafe { batch.field_avx2(xi, omc, gw) }, "AVX2");
            }
            if std::arch::is_x86_feature_detected!("avx512f") {
                // SAFETY: AVX-512F checked.
                same(unsafe { batch.field_avx512(xi, omc, gw) }, "AVX-512");
            }
        }
        same(batch.field(xi, omc, gw), "dispatched");
        generic
    }

    /// The batch equals the scalar edge sum to rounding, with and without the gradient term,
    /// including ζ_x = 0 and |y| around the series switch, for edge counts that leave one or
    /// several lane groups, odd and even (the AVX-512 tail), and all paths agree bitwise.
    #[test]
    fn batch_matches_scalar_sum() {
        let k = 2.0 * PI / 0.9;
        let mut worst: f64 = 0.0;
        for count in [1, 3, 4, 5, 8, 9, 12, 23] {
            let es = edges(count);
            let batch = EdgeBatch::new(k, &es);
            assert_eq!(batch.len() % LANES, 0);
            for i in 0..200 {
                let xi = DVec2::new(0.004 * i as f64 - 0.4, 0.003 * (i % 37) as f64 - 0.05);
                let omc = super::super::edge_field::one_minus_cos_from_sin2(xi.length_squared());
                for gw in [0.0, 0.7 / 625.0] {
                    let scalar = es
                        .iter()
                        .fold(Complex::ZERO, |a, e| a + e.field(k, xi, omc, gw));
                    let got = all_paths(&batch, [xi.x, xi.y], omc, gw);
                    let scale = es
                        .iter()
                        .map(|e| e.field(k, xi, omc, gw).abs())
                        .sum::<f64>();
                    worst = worst.max((got - scalar).abs() / scale);
                    assert!(
                        (got - scalar).abs() <= 1e-12 * scale,
                        "{count} edges, i={i}: {got:?} vs {scalar:?}"
                    );
                    let libm = batch.field_libm([xi.x, xi.y], omc, gw);
                    assert!((libm - got).abs() <= 1e-13 * scale, "i={i}: libm {libm:?}");
                }
            }
        }
        println!("batch vs scalar: max |Δψ|/Σ|ψ_j| = {worst:e}");
    }

    /// ζ = 0 for every edge (ξ = 0; padding) and the tiny directions that take the exact path:
    /// finite and equal to the scalar sum.
    #[test]
    fn zero_and_tiny_directions() {
        let k = 2.0 * PI;
        let es = edges(9);
        let batch = EdgeBatch::new(k, &es);
        for gw in [0.0, 1.0 / 625.0] {
            let z = all_paths(&batch, [0.0, 0.0], 0.0, gw);
            assert_eq!((z.re, z.im), (0.0, 0.0));
            for s in [1e-150, 1e-99, 1e-60, 1e-20, 1e-8] {
                let xi = DVec2::new(0.6 * s, -0.8 * s);
                let omc = super::super::edge_field::one_minus_cos_from_sin2(xi.length_squared());
                let got = batch.field([xi.x, xi.y], omc, gw);
                let want = es
                    .iter()
                    .fold(Complex::ZERO, |a, e| a + e.field(k, xi, omc, gw));
                let scale = es
                    .iter()
                    .map(|e| e.field(k, xi, omc, gw).abs())
                    .sum::<f64>();
                assert!(got.re.is_finite() && got.im.is_finite(), "{s}");
                assert!(
                    (got - want).abs() <= 1e-12 * scale,
                    "{s}: {got:?} vs {want:?}"
                );
            }
        }
    }
}
