//! Float32 arithmetic as Kheperax's XLA:CPU build does it (docs/kheperax.md §9): XLA's own tanh, the floored modulo of angles, and the blocked order in which it sums an episode's rewards.
//!
//! [`fma`]`(a, b, c)` is a fused multiply-add (one rounding, `f32::mul_add`'s bits), as XLA
//! emits on a CPU with FMA; `a * b + c` written out rounds twice. `sin`, `cos` and `atan2` are the C library's, which
//! Rust's `f32` methods call on Linux.

use std::f32::consts::PI;

/// `2π` in float32 (`6.2831855`).
const TWO_PI: f32 = 2.0 * PI;

/// The low bits of an `f64` that an `f32` of the same value lacks (52 − 23 of the fraction).
const F32_DROPPED_BITS_MASK: u64 = (1 << 29) - 1;

/// Those low bits of an `f64` that lies exactly half-way between two neighbouring `f32`s.
const F32_HALFWAY_BITS: u64 = 1 << 28;

/// `a × b + c` rounded once to `f32`: the bits of `a.mul_add(b, c)`, which a build without
/// FMA instructions (the default x86-64 target) makes a call into the C library — a quarter
/// of a Kheperax episode's time before. The product of two `f32`s is exact in `f64` and the
/// sum rounds once there; rounding that to `f32` again gives the fused result unless the
/// `f64` lies exactly half-way between two `f32`s and is not the exact sum (the exact value
/// may then lie on either side), or lies below the `f32` normal range (where the half-way
/// points sit elsewhere); those rare cases take `mul_add`. (`f64` rounding cannot cross a
/// half-way point: each is an `f64`.)
#[inline]
pub fn fma(a: f32, b: f32, c: f32) -> f32 {
    if cfg!(target_feature = "fma") {
        return a.mul_add(b, c);
    }
    let r = f64_sum(a, b, c);
    if needs_fused(r, a, b, c) {
        a.mul_add(b, c)
    } else {
        r as f32
    }
}

/// [`fma`] of `a` with each of `b` and `c` lane by lane, written so that the compiler can
/// vectorise the lanes (one test for the rare cases over all of them).
#[inline]
pub fn fma_lanes<const N: usize>(a: f32, b: &[f32; N], c: &[f32; N]) -> [f32; N] {
    if cfg!(target_feature = "fma") {
        return std::array::from_fn(|j| a.mul_add(b[j], c[j]));
    }
    let r: [f64; N] = std::array::from_fn(|j| f64_sum(a, b[j], c[j]));
    let rare = (0..N).fold(false, |any, j| any | needs_fused(r[j], a, b[j], c[j]));
    if rare {
        std::array::from_fn(|j| fma(a, b[j], c[j]))
    } else {
        r.map(|v| v as f32)
    }
}

/// `a × b + c` in `f64`: the product exact, the sum rounded once.
#[inline]
fn f64_sum(a: f32, b: f32, c: f32) -> f64 {
    f64::from(a) * f64::from(b) + f64::from(c)
}

/// Whether rounding the `f64` sum `r` of `a × b + c` to `f32` may differ from fusing it.
#[inline]
fn needs_fused(r: f64, a: f32, b: f32, c: f32) -> bool {
    let halfway = r.to_bits() & F32_DROPPED_BITS_MASK == F32_HALFWAY_BITS;
    let tiny = r != 0.0 && r.abs() < f64::from(f32::MIN_POSITIVE);
    let inexact = || {
        let (ab, c) = (f64::from(a) * f64::from(b), f64::from(c));
        r - ab != c || r - c != ab
    };
    tiny || (halfway && inexact())
}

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
        p = fma(z, p, a);
    }
    let p = c * p;
    let mut q = TANH_DENOMINATOR[0];
    for &b in &TANH_DENOMINATOR[1..] {
        q = fma(z, q, b);
    }
    p / q
}

/// `jnp.mod(a, m)` for `m > 0`: the floored remainder, in `[0, m)`.
pub fn floored_mod(a: f32, m: f32) -> f32 {
    let r = a % m;
    if r != 0.0 && r < 0.0 { r + m } else { r }
}

/// An angle brought into `[−π, π)` as Kheperax's `normalize` does: `mod(a + π, 2π) − π`.
pub fn normalize_angle(a: f32) -> f32 {
    floored_mod(a + PI, TWO_PI) - PI
}

/// Values summed per window in XLA's reduce-window rewrite of `jnp.sum`.
const SUM_WINDOW: usize = 32;

/// Lanes accumulating within a window.
const SUM_LANES: usize = 8;

/// A pairwise tree sum of 2ⁿ values: `(v0 + v_h, v1 + v_{h+1}, …)` halving until one is left.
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
    let mut sums: Vec<f32> = (0..windows)
        .map(|w| {
            let mut lanes = [0.0_f32; SUM_LANES];
            for i in 0..SUM_WINDOW {
                lanes[i % SUM_LANES] += at(w * SUM_WINDOW + i);
            }
            tree_sum(&mut lanes)
        })
        .collect();
    sums.resize(windows.next_power_of_two(), 0.0);
    tree_sum(&mut sums)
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

    /// `f32::mul_add` computed as the C library does (the reference `fma` must match).
    fn fused(a: f32, b: f32, c: f32) -> f32 {
        a.mul_add(b, c)
    }

    #[test]
    fn fma_has_the_bits_of_mul_add_on_random_and_half_way_operands() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let mut checked = 0;
        for _ in 0..200_000 {
            let e = |rng: &mut rand_chacha::ChaCha8Rng| 2f32.powi(rng.random_range(-40..40));
            let (a, b, c) = (
                rng.random_range(-1.0f32..1.0) * e(&mut rng),
                rng.random_range(-1.0f32..1.0) * e(&mut rng),
                rng.random_range(-1.0f32..1.0) * e(&mut rng),
            );
            assert_eq!(
                fma(a, b, c).to_bits(),
                fused(a, b, c).to_bits(),
                "{a} {b} {c}"
            );
            checked += 1;
        }
        // 1 + 2⁻²³ + 2⁻²⁴ − 2⁻⁷⁰ rounds in f64 to the half-way point 1 + 2⁻²³ + 2⁻²⁴; rounded
        // once it is 1 + 2⁻²³, rounded twice (to even) 1 + 2⁻²².
        let (a, b, c) = (
            2f32.powi(-24) * (1.0 + 2f32.powi(-23)),
            1.0 - 2f32.powi(-23),
            1.0 + 2f32.powi(-23),
        );
        assert_eq!(fused(a, b, c), 1.0 + 2f32.powi(-23));
        assert_eq!(fma(a, b, c).to_bits(), fused(a, b, c).to_bits());
        assert_ne!(
            (f64::from(a) * f64::from(b) + f64::from(c)) as f32,
            fused(a, b, c)
        );
        // Below the normal range, zeros, infinities.
        for (a, b, c) in [
            (1e-20f32, 1e-20, 1e-39),
            (f32::MIN_POSITIVE, 0.5, 0.0),
            (0.0, -1.0, -0.0),
            (-0.0, 1.0, 0.0),
            (f32::MAX, 2.0, 0.0),
            (3.0, 0.5, f32::INFINITY),
        ] {
            assert_eq!(
                fma(a, b, c).to_bits(),
                fused(a, b, c).to_bits(),
                "{a} {b} {c}"
            );
            checked += 1;
        }
        assert!(checked > 200_000);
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
    }
}
