//! The Kheperax episode compiled a second time for CPUs with fused multiply-add, chosen at run time: its `mul_add`s become one instruction each instead of a call to `fmaf`, with the same bits (both round once), while the binary still runs on an x86-64 without FMA.

/// Runs `f`, compiled with the CPU's FMA instructions where it has them (x86-64 with FMA,
/// detected at run time; `std` caches the answer), else as the rest of the crate is built.
///
/// Only code inlined into `f` is compiled with FMA: `f` itself (a closure marked
/// `#[inline(always)]`) and the episode's functions are marked `#[inline(always)]` for that.
/// Either way the results are the same bits, since Rust's `mul_add` is a fused multiply-add
/// whether it is an instruction or a library call.
#[inline(always)]
pub fn with_fused_multiply_add<R>(f: impl FnOnce() -> R) -> R {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("fma") {
        // SAFETY: `with_fma` needs only the `fma` target feature, and the CPU has it (checked
        // just above).
        #[allow(unsafe_code)]
        return unsafe { with_fma(f) };
    }
    f()
}

/// `f()`, with FMA enabled in everything inlined into it.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "fma")]
fn with_fma<R>(f: impl FnOnce() -> R) -> R {
    f()
}
