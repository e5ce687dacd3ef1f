//! Float32 arithmetic as Kheperax's XLA:CPU build does it (docs/kheperax.md §9): XLA's own tanh, the floored modulo of angles, and the blocked order in which it sums an episode's rewards.
//!
//! `a.mul_add(b, c)` is a fused multiply-add (one rounding), as XLA emits on a CPU with FMA;
//! `a * b + c` written out rounds twice. `sin`, `cos` and `atan2` are the C library's, which
//! Rust's `f32` methods call on Linux.

use std::f32::consts::PI;

/// `2π` in float32 (`6.2831855`).
const TWO_PI: f32 = 2.0 * PI;

/// Below this magnitude XLA's tanh returns its argument.
const TANH_IDENTITY_BELOW: f32 = 0.0004;

/// XLA clamps tanh's argument to ±this (the FMA variant's constant).
const TANH_CLAMP: f32 = 7.998_811_7;

/// At and beyond this magnitude XLA's tanh is ±1.
const TANH_SATURATES_AT: f32 = 20.0;

/// The numerator's coefficients of XLA's rational tanh (`llvm_ir::EmitFastTanh`), highest
/// power first.
const TANH_NUMERATOR: [f32; 7] = [
    -2.760_768_4e-16,
    2.000_188e-13,
    -8.604_672e-11,
    5.122_297_3e-8,
    1.485_722_35e-5,
    6.372_619_5e-4,
    4.893_524_6e-3,
];

/// The denominator's coefficients, highest power first.
const TANH_DENOMINATOR: [f32; 4] = [1.198_258_4e-6, 1.185_347_1e-4, 2.268_434_7e-3, 4.893_525e-3];

/// XLA:CPU's float32 tanh: a rational approximation evaluated with fused multiply-adds.
#[inline(always)]
pub fn xla_tanh(x: f32) -> f32 {
    if x.abs() >= TANH_SATURATES_AT {
        return 1.0_f32.copysign(x);
    }
    if x.abs() < TANH_IDENTITY_BELOW {
        return x;
    }
    let c = x.clamp(-TANH_CLAMP, TANH_CLAMP);
    let z = c * c;
    let mut p = TANH_NUMERATOR[0];
    for &a in &TANH_NUMERATOR[1..] {
        p = z.mul_add(p, a);
    }
    let p = c * p;
    let mut q = TANH_DENOMINATOR[0];
    for &b in &TANH_DENOMINATOR[1..] {
        q = z.mul_add(q, b);
    }
    p / q
}

/// `jnp.mod(a, m)` for `m > 0`: the floored remainder, in `[0, m)`.
#[inline(always)]
pub fn floored_mod(a: f32, m: f32) -> f32 {
    let r = a % m;
    if r != 0.0 && r < 0.0 { r + m } else { r }
}

/// An angle brought into `[−π, π)` as Kheperax's `normalize` does: `mod(a + π, 2π) − π`.
#[inline(always)]
pub fn normalize_angle(a: f32) -> f32 {
    floored_mod(a + PI, TWO_PI) - PI
}

/// Values summed per window in XLA's reduce-window rewrite of `jnp.sum`.
const SUM_WINDOW: usize = 32;

/// Lanes accumulating within a window.
const SUM_LANES: usize = 8;

/// Windows whose sums [`xla_sum`] keeps on the stack (more go to the heap).
const STACK_WINDOWS: usize = 64;

/// A pairwise tree sum of 2ⁿ values: `(v0 + v_h, v1 + v_{h+1}, …)` halving until one is left.
#[inline(always)]
fn tree_sum(v: &mut [f32]) -> f32 {
    let mut n = v.len();
    while n > 1 {
        let h = n / 2;
        for i in 0..h {
            v[i] += v[i + h];
        }
        n = h;
    }
    v.first().copied().unwrap_or(0.0)
}

/// `jnp.sum` of an episode's rewards in XLA:CPU's order: padded with zeros to whole windows of
/// 32 (half the padding in front), each window summed in 8 lanes (value `i` into lane
/// `i mod 8`) and the lanes by a pairwise tree, the windows then by the same tree (padded to a
/// power of two with zeros).
#[inline(always)]
pub fn xla_sum(values: &[f32]) -> f32 {
    let windows = values.len().div_ceil(SUM_WINDOW).max(1);
    let pad = windows * SUM_WINDOW - values.len();
    let front = pad / 2;
    let at = |i: usize| {
        i.checked_sub(front)
            .and_then(|k| values.get(k))
            .copied()
            .unwrap_or(0.0)
    };
    // The windows' sums on the stack up to 2,048 values (Kheperax's episodes: 250 or 1,000).
    let padded = windows.next_power_of_two();
    let mut on_stack = [0.0_f32; STACK_WINDOWS];
    let mut on_heap = Vec::new();
    let sums: &mut [f32] = if padded <= STACK_WINDOWS {
        &mut on_stack[..padded]
    } else {
        on_heap.resize(padded, 0.0);
        &mut on_heap
    };
    for (w, sum) in sums.iter_mut().take(windows).enumerate() {
        let mut lanes = [0.0_f32; SUM_LANES];
        for i in 0..SUM_WINDOW {
            lanes[i % SUM_LANES] += at(w * SUM_WINDOW + i);
        }
        *sum = tree_sum(&mut lanes);
    }
    tree_sum(sums)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tanh_is_close_to_the_true_tanh_and_exact_at_its_edges() {
        for k in -400..=400 {
            let x = k as f32 * 0.025;
            assert!(
                (f64::from(xla_tanh(x)) - f64::from(x).tanh()).abs() < 1e-6,
                "{x}"
            );
        }
        assert_eq!(xla_tanh(0.0001), 0.0001);
        assert_eq!(xla_tanh(-25.0), -1.0);
    }

    #[test]
    fn angles_wrap_into_minus_pi_to_pi_and_sums_follow_the_windows() {
        assert!((normalize_angle(3.0 * PI / 2.0) + PI / 2.0).abs() < 1e-6);
        assert!((-PI..PI).contains(&normalize_angle(-7.0)));
        let v: Vec<f32> = (0..250).map(|i| i as f32).collect();
        assert_eq!(
            xla_sum(&v),
            (0..250).sum::<i32>() as f32,
            "exact on integers"
        );
        assert_eq!(xla_sum(&[]), 0.0);
        // More windows than the stack holds.
        let v: Vec<f32> = (0..3000).map(|i| i as f32).collect();
        assert_eq!(xla_sum(&v), (0..3000).sum::<i32>() as f32);
    }
}
