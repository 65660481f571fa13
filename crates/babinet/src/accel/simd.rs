//! Four-lane f32 operations for the node and packet tests: SSE2 on x86_64 (always available there),
//! plain arrays elsewhere. Only the handful of operations the traversal kernels need.
//!
//! `max_keep(x, acc)` / `min_keep(x, acc)` return `acc` in lanes where `x` is NaN. The slab test
//! produces NaN exactly when the ray lies in a slab's boundary plane (0·∞); ignoring that axis is
//! then correct because the boxes are closed (Ize 2013, "Robust BVH Ray Traversal", JCGT 2(2) §3).

#[cfg(target_arch = "x86_64")]
mod imp {
    use std::arch::x86_64::*;

    #[derive(Clone, Copy, Debug)]
    #[repr(transparent)]
    pub struct F4(__m128);

    // SAFETY (all blocks below): SSE2 is part of the x86_64 baseline, so these intrinsics are
    // always available; loads go through references to properly sized arrays.
    impl F4 {
        #[inline(always)]
        pub fn splat(v: f32) -> F4 {
            F4(unsafe { _mm_set1_ps(v) })
        }
        #[inline(always)]
        pub fn load(a: &[f32; 4]) -> F4 {
            F4(unsafe { _mm_loadu_ps(a.as_ptr()) })
        }
        #[inline(always)]
        pub fn sub(self, o: F4) -> F4 {
            F4(unsafe { _mm_sub_ps(self.0, o.0) })
        }
        #[inline(always)]
        pub fn mul(self, o: F4) -> F4 {
            F4(unsafe { _mm_mul_ps(self.0, o.0) })
        }
        #[inline(always)]
        pub fn add(self, o: F4) -> F4 {
            F4(unsafe { _mm_add_ps(self.0, o.0) })
        }
        /// MAXPS returns its second operand when either is NaN.
        #[inline(always)]
        pub fn max_keep(x: F4, acc: F4) -> F4 {
            F4(unsafe { _mm_max_ps(x.0, acc.0) })
        }
        /// MINPS returns its second operand when either is NaN.
        #[inline(always)]
        pub fn min_keep(x: F4, acc: F4) -> F4 {
            F4(unsafe { _mm_min_ps(x.0, acc.0) })
        }
        #[inline(always)]
        pub fn div(self, o: F4) -> F4 {
            F4(unsafe { _mm_div_ps(self.0, o.0) })
        }
        /// Bit i set where lane i of `self <= o` (false for NaN).
        #[inline(always)]
        pub fn le_mask(self, o: F4) -> u32 {
            unsafe { _mm_movemask_ps(_mm_cmple_ps(self.0, o.0)) as u32 }
        }
        /// Bit i set where lane i of `self < o` (false for NaN).
        #[inline(always)]
        pub fn lt_mask(self, o: F4) -> u32 {
            unsafe { _mm_movemask_ps(_mm_cmplt_ps(self.0, o.0)) as u32 }
        }
        /// Bit i set where lane i of `self == o` (false for NaN).
        #[inline(always)]
        pub fn eq_mask(self, o: F4) -> u32 {
            unsafe { _mm_movemask_ps(_mm_cmpeq_ps(self.0, o.0)) as u32 }
        }
        #[inline(always)]
        pub fn to_array(self) -> [f32; 4] {
            let mut a = [0.0f32; 4];
            unsafe { _mm_storeu_ps(a.as_mut_ptr(), self.0) };
            a
        }
    }
}

#[cfg(not(target_arch = "x86_64"))]
mod imp {
    #[derive(Clone, Copy, Debug)]
    pub struct F4([f32; 4]);

    impl F4 {
        #[inline(always)]
        pub fn splat(v: f32) -> F4 {
            F4([v; 4])
        }
        #[inline(always)]
        pub fn load(a: &[f32; 4]) -> F4 {
            F4(*a)
        }
        #[inline(always)]
        pub fn sub(self, o: F4) -> F4 {
            F4(std::array::from_fn(|i| self.0[i] - o.0[i]))
        }
        #[inline(always)]
        pub fn mul(self, o: F4) -> F4 {
            F4(std::array::from_fn(|i| self.0[i] * o.0[i]))
        }
        #[inline(always)]
        pub fn add(self, o: F4) -> F4 {
            F4(std::array::from_fn(|i| self.0[i] + o.0[i]))
        }
        #[inline(always)]
        pub fn max_keep(x: F4, acc: F4) -> F4 {
            F4(std::array::from_fn(|i| {
                if x.0[i] > acc.0[i] {
                    x.0[i]
                } else {
                    acc.0[i]
                }
            }))
        }
        #[inline(always)]
        pub fn min_keep(x: F4, acc: F4) -> F4 {
            F4(std::array::from_fn(|i| {
                if x.0[i] < acc.0[i] {
                    x.0[i]
                } else {
                    acc.0[i]
                }
            }))
        }
        #[inline(always)]
        pub fn div(self, o: F4) -> F4 {
            F4(std::array::from_fn(|i| self.0[i] / o.0[i]))
        }
        #[inline(always)]
        pub fn le_mask(self, o: F4) -> u32 {
            (0..4).fold(0, |m, i| m | (((self.0[i] <= o.0[i]) as u32) << i))
        }
        #[inline(always)]
        pub fn lt_mask(self, o: F4) -> u32 {
            (0..4).fold(0, |m, i| m | (((self.0[i] < o.0[i]) as u32) << i))
        }
        #[inline(always)]
        pub fn eq_mask(self, o: F4) -> u32 {
            (0..4).fold(0, |m, i| m | (((self.0[i] == o.0[i]) as u32) << i))
        }
        #[inline(always)]
        pub fn to_array(self) -> [f32; 4] {
            self.0
        }
    }
}

pub use imp::F4;

/// Cache-line size assumed by [`prefetch`] (x86_64 and most AArch64 cores).
const CACHE_LINE: usize = 64;

/// Hints the cache to fetch the first `lines` cache lines of `*r` (no-op off x86_64). The
/// traversal is bound by node and packet load latency (perf: ~45 % of closest-hit cycles on the
/// two loads), so children are prefetched when they are pushed.
#[inline(always)]
pub fn prefetch<T>(r: &T, lines: usize) {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::{_mm_prefetch, _MM_HINT_T0};
        let p = r as *const T as *const i8;
        for l in 0..lines {
            // SAFETY: prefetch never faults, even past the end of an allocation; SSE is baseline.
            unsafe { _mm_prefetch::<_MM_HINT_T0>(p.wrapping_add(l * CACHE_LINE)) };
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = (r, lines, CACHE_LINE);
}

#[cfg(test)]
mod tests {
    use super::F4;

    #[test]
    fn keep_ops_ignore_nan_in_first_operand() {
        let acc = F4::splat(1.0);
        let x = F4::load(&[f32::NAN, 2.0, 0.5, f32::NAN]);
        assert_eq!(F4::max_keep(x, acc).to_array(), [1.0, 2.0, 1.0, 1.0]);
        assert_eq!(F4::min_keep(x, acc).to_array(), [1.0, 1.0, 0.5, 1.0]);
        assert_eq!(x.le_mask(acc), 0b0100);
    }
}
