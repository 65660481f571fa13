//! Runtime dispatch of scalar hot paths to x86-64-v3 (AVX2, FMA, BMI1/2, LZCNT, MOVBE: Intel
//! Core since Haswell, AMD since Excavator; some Pentium/Celeron/Atom parts lacked AVX until
//! about 2021), keeping the portable x86-64 baseline for the CPUs without it.
//!
//! Used for the FSD construction (docs/performance.md, "FSD BSDF", eleventh pass): its code is
//! scalar and branchy; compiled for the baseline it pays a libm call per `ceil`/`floor` (one
//! instruction with SSE4.1), longer bit scans and SSE-only moves, ≈ 9 % more instructions. The
//! results are bitwise the same on both paths: Rust never contracts `a * b + c` into a fused
//! multiply-add (only `mul_add` is one, correctly rounded on both), and LLVM does not
//! reassociate floating-point arithmetic when it vectorises, so the wider instructions change
//! speed only — `tests/fsd_isa_dispatch.rs` asserts it. (Across *machines* results may still
//! differ in the last bit: glibc itself picks FMA or plain builds of `exp`, `sin`, … per CPU.)

/// Does this CPU run x86-64-v3 code (and is this thread not held to the baseline by
/// [`BaselineOnThisThread`])? The CPU is probed once; afterwards a relaxed load and a
/// thread-local read.
#[cfg(target_arch = "x86_64")]
#[inline]
pub fn has_x86_64_v3() -> bool {
    use std::sync::atomic::{AtomicU8, Ordering};
    static STATE: AtomicU8 = AtomicU8::new(0); // 0 unknown, 1 no, 2 yes
    let cpu = match STATE.load(Ordering::Relaxed) {
        0 => {
            // Every feature `x86_64_v3_dispatch!` enables, each probed (std_detect reports
            // CPUID bits one by one: AVX2 alone does not prove AVX or SSE4.1).
            let yes = std::arch::is_x86_feature_detected!("avx")
                && std::arch::is_x86_feature_detected!("avx2")
                && std::arch::is_x86_feature_detected!("sse3")
                && std::arch::is_x86_feature_detected!("ssse3")
                && std::arch::is_x86_feature_detected!("sse4.1")
                && std::arch::is_x86_feature_detected!("fma")
                && std::arch::is_x86_feature_detected!("bmi1")
                && std::arch::is_x86_feature_detected!("bmi2")
                && std::arch::is_x86_feature_detected!("lzcnt")
                && std::arch::is_x86_feature_detected!("movbe")
                && std::arch::is_x86_feature_detected!("popcnt")
                && std::arch::is_x86_feature_detected!("sse4.2")
                && std::env::var_os("BABINET_ISA").is_none_or(|v| v != "baseline");
            STATE.store(1 + yes as u8, Ordering::Relaxed);
            yes
        }
        s => s == 2,
    };
    cpu && !BASELINE.with(|b| b.get())
}

/// Not x86-64: there is no v3 path.
#[cfg(not(target_arch = "x86_64"))]
#[inline]
pub fn has_x86_64_v3() -> bool {
    false
}

thread_local! {
    static BASELINE: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// While alive, dispatched code on this thread takes the baseline path (tests compare the two;
/// `BABINET_ISA=baseline` in the environment does it for a whole process).
#[derive(Debug)]
pub struct BaselineOnThisThread {
    before: bool,
}

impl BaselineOnThisThread {
    pub fn new() -> Self {
        BaselineOnThisThread {
            before: BASELINE.with(|b| b.replace(true)),
        }
    }
}

impl Default for BaselineOnThisThread {
    fn default() -> Self {
        Self::new()
    }
}

impl Drop for BaselineOnThisThread {
    fn drop(&mut self) {
        BASELINE.with(|b| b.set(self.before));
    }
}

/// Defines `fn NAME(args) -> RET { body }` whose body runs compiled for x86-64-v3 where
/// [`has_x86_64_v3`], else for the baseline. What the body calls is compiled into each path
/// only where it is inlined: mark the callees that matter `#[inline(always)]`.
macro_rules! x86_64_v3_dispatch {
    (
        $(#[$m:meta])*
        $vis:vis fn $name:ident($($arg:ident: $ty:ty),* $(,)?) -> $ret:ty $body:block
    ) => {
        $(#[$m])*
        $vis fn $name($($arg: $ty),*) -> $ret {
            #[inline(always)]
            fn body($($arg: $ty),*) -> $ret $body
            #[cfg(target_arch = "x86_64")]
            {
                #[target_feature(
                    enable = "avx,avx2,fma,bmi1,bmi2,lzcnt,movbe,popcnt,sse3,ssse3,sse4.1,sse4.2"
                )]
                unsafe fn v3($($arg: $ty),*) -> $ret {
                    body($($arg),*)
                }
                if $crate::math::isa::has_x86_64_v3() {
                    // SAFETY: the CPU has every feature `v3` is compiled for (checked above).
                    return unsafe { v3($($arg),*) };
                }
            }
            body($($arg),*)
        }
    };
}
pub(crate) use x86_64_v3_dispatch;
