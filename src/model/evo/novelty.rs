//! Novelty as an objective (Lehman & Stanley's novelty search, used as Mouret & Doncieux's multi-objectivisation): an individual's novelty is the mean distance of its behaviour to its k nearest neighbours among the population and an archive of past behaviours.
//!
//! Everything here is deterministic: the reference set of a generation is fixed before the
//! generation starts (the population's behaviours and the archive), every child is scored
//! against it, and the archive grows after the generation by the most novel new individuals
//! (ties to the lower id), so results do not depend on the number of threads.

use serde::{Deserialize, Serialize};

use crate::model::bounds::check_count;

/// How novelty is measured and remembered.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct NoveltySettings {
    /// Neighbours the novelty averages over (Lehman & Stanley: 15).
    pub k_nearest: usize,
    /// New individuals added to the archive after each generation, the most novel first.
    pub archive_per_generation: usize,
    /// The archive's size; the oldest behaviours leave first.
    pub archive_max: usize,
    /// Points of each episode's path in the behaviour (evenly spaced in time).
    pub samples_per_episode: usize,
}

impl Default for NoveltySettings {
    fn default() -> Self {
        Self {
            k_nearest: 15,
            archive_per_generation: 2,
            archive_max: 500,
            samples_per_episode: 8,
        }
    }
}

/// The bounds of the novelty settings.
pub mod bounds {
    use std::ops::RangeInclusive;
    /// `k_nearest`.
    pub const K_NEAREST: RangeInclusive<usize> = 1..=100;
    /// `archive_per_generation`.
    pub const ARCHIVE_PER_GENERATION: RangeInclusive<usize> = 0..=100;
    /// `archive_max`.
    pub const ARCHIVE_MAX: RangeInclusive<usize> = 0..=10_000;
    /// `samples_per_episode`.
    pub const SAMPLES_PER_EPISODE: RangeInclusive<usize> = 1..=64;
}

impl NoveltySettings {
    /// Every value out of its bounds, naming its key.
    pub fn problems(&self) -> Vec<String> {
        let mut out = Vec::new();
        for (key, v, range) in [
            ("novelty.k_nearest", self.k_nearest, bounds::K_NEAREST),
            (
                "novelty.archive_per_generation",
                self.archive_per_generation,
                bounds::ARCHIVE_PER_GENERATION,
            ),
            ("novelty.archive_max", self.archive_max, bounds::ARCHIVE_MAX),
            (
                "novelty.samples_per_episode",
                self.samples_per_episode,
                bounds::SAMPLES_PER_EPISODE,
            ),
        ] {
            check_count(&mut out, key, v, range);
        }
        out
    }
}

/// The Euclidean distance between two behaviours (of equal length; extra coordinates of a
/// longer one are ignored).
fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}

/// The novelty of `behaviour` against `reference`: the mean distance to its `k` nearest
/// (all of them when fewer); `skip` leaves one reference point out (the individual itself).
/// 0 against an empty reference.
pub fn novelty(behaviour: &[f64], reference: &[Vec<f64>], k: usize, skip: Option<usize>) -> f64 {
    let mut d: Vec<f64> = reference
        .iter()
        .enumerate()
        .filter(|(i, _)| Some(*i) != skip)
        .map(|(_, r)| distance(behaviour, r))
        .collect();
    if d.is_empty() {
        return 0.0;
    }
    d.sort_by(f64::total_cmp);
    let n = k.clamp(1, d.len());
    d[..n].iter().sum::<f64>() / n as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn novelty_is_the_mean_distance_to_the_k_nearest() {
        let reference = vec![vec![0.0, 0.0], vec![3.0, 4.0], vec![6.0, 8.0]];
        assert_eq!(novelty(&[0.0, 0.0], &reference, 1, Some(0)), 5.0);
        assert_eq!(novelty(&[0.0, 0.0], &reference, 2, Some(0)), 7.5);
        assert_eq!(novelty(&[0.0, 0.0], &reference, 2, None), 2.5);
        assert_eq!(novelty(&[1.0, 1.0], &[], 15, None), 0.0);
        assert_eq!(
            novelty(&[0.0, 0.0], &reference, 100, None),
            5.0,
            "k beyond the set"
        );
    }
}
