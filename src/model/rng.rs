//! Seeds and random streams: one portable generator (ChaCha8) and a seed-derivation rule, so that every episode's noise is fixed by the experiment's seed alone.

use rand::SeedableRng;

/// The project's random generator: portable and reproducible on every platform.
pub type SimRng = rand_chacha::ChaCha8Rng;

/// A generator seeded from a 64-bit seed.
pub fn rng_from_seed(seed: u64) -> SimRng {
    SimRng::seed_from_u64(seed)
}

/// SplitMix64's finaliser: a fast, well-mixing bijection on 64-bit words.
fn mix64(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// Derives a child seed from a parent seed and a path of indices (run, generation, slot, …);
/// distinct paths give unrelated seeds, the same path the same seed.
pub fn derive_seed(parent: u64, path: &[u64]) -> u64 {
    path.iter()
        .fold(mix64(parent ^ 0x9e37_79b9_7f4a_7c15), |acc, &k| {
            mix64(
                acc.wrapping_add(0x9e37_79b9_7f4a_7c15)
                    .wrapping_add(mix64(k)),
            )
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derived_seeds_differ_by_path_and_repeat_for_the_same_path() {
        assert_eq!(derive_seed(7, &[1, 2]), derive_seed(7, &[1, 2]));
        assert_ne!(derive_seed(7, &[1, 2]), derive_seed(7, &[2, 1]));
        assert_ne!(derive_seed(7, &[1]), derive_seed(8, &[1]));
        assert_ne!(derive_seed(7, &[0]), derive_seed(7, &[]));
    }
}
