//! The Kheperax episode compiled a second time for CPUs with fused multiply-add and AVX2, chosen at run time: its `mul_add`s become one instruction each instead of a call to `fmaf`, with the same bits (both round once), and its lasers test eight walls in one vector instruction, while the binary still runs on an x86-64 without them.

/// Runs `f`, compiled with the CPU's FMA and AVX2 instructions where it has both (x86-64,
/// detected at run time; `std` caches the answer), else as the rest of the crate is built.
///
/// Only code inlined into `f` is compiled with FMA: `f` itself (a closure marked
/// `#[inline(always)]`) and the episode's functions are marked `#[inline(always)]` for that.
/// Either way the results are the same bits, since Rust's `mul_add` is a fused multiply-add
/// whether it is an instruction or a library call, and a vector lane rounds as a scalar does
/// (Rust never fuses a product and a sum it was not asked to).
#[inline(always)]
pub fn with_fused_multiply_add<R>(f: impl FnOnce() -> R) -> R {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("fma") && std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: `with_fma` needs only the `fma` and `avx2` target features, and the CPU has
        // them (checked just above).
        #[allow(unsafe_code)]
        return unsafe { with_fma(f) };
    }
    f()
}

/// `f()`, with FMA and AVX2 enabled in everything inlined into it.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "fma,avx2")]
fn with_fma<R>(f: impl FnOnce() -> R) -> R {
    f()
}
