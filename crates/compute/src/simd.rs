//! Runtime selection of wider vector code for the hot geometry loops.
//!
//! The workspace builds for the baseline x86-64 target (SSE2). The kernels are written as plain,
//! auto-vectorisable loops; [`dispatch`] runs such a loop body compiled a second time for
//! AVX2 + FMA when the CPU has them. Rust never contracts `a * b + c` into an FMA by itself and
//! the loops hold no floating-point reductions that the compiler could reorder, so both builds
//! give bit-identical results (tested in `tests/simd.rs`).

use std::sync::atomic::{AtomicU8, Ordering};

/// 0: not yet probed, 1: scalar (baseline) code, 2: AVX2 code.
static LEVEL: AtomicU8 = AtomicU8::new(0);

/// Forces the baseline code path (`false`) or restores runtime detection (`true`); for tests
/// and benchmarks comparing the two.
#[doc(hidden)]
pub fn set_wide_vectors(enabled: bool) {
    LEVEL.store(if enabled { 0 } else { 1 }, Ordering::Relaxed);
}

/// Whether [`dispatch`] currently runs the AVX2 build.
#[doc(hidden)]
pub fn wide_vectors() -> bool {
    level() == 2
}

#[inline]
fn level() -> u8 {
    match LEVEL.load(Ordering::Relaxed) {
        0 => {
            let l = detect();
            LEVEL.store(l, Ordering::Relaxed);
            l
        }
        l => l,
    }
}

fn detect() -> u8 {
    #[cfg(target_arch = "x86_64")]
    {
        if std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma") {
            return 2;
        }
    }
    1
}

/// Runs `f`, compiled for AVX2 + FMA when the CPU supports them (the closure and what it
/// inlines are code-generated inside the wider function).
#[inline(always)]
pub(crate) fn dispatch<R>(f: impl FnOnce() -> R) -> R {
    #[cfg(target_arch = "x86_64")]
    {
        if level() == 2 {
            // SAFETY: `level() == 2` only after AVX2 and FMA were detected on this CPU.
            return unsafe { avx2(f) };
        }
    }
    f()
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn avx2<R>(f: impl FnOnce() -> R) -> R {
    f()
}

/// Lanes of an AVX2 f32 vector: the block width of the SASA and SES kernels.
pub(crate) const BLOCK: usize = 8;
