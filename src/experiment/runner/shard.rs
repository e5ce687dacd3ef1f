//! Shards: a slice of an experiment's runs (`--shard I/N`, a Slurm array task), parsed and checked.

use serde::{Deserialize, Serialize};

/// A shard's place in its experiment.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShardSpec {
    /// This shard, 0-based.
    pub index: usize,
    /// Shards in all.
    pub count: usize,
}

impl ShardSpec {
    /// Parses `I/N` (0-based I, as a Slurm array's task id).
    ///
    /// # Errors
    /// Not of that form, or I not below N.
    pub fn parse(text: &str) -> Result<Self, ShardParseError> {
        let bad = |problem| ShardParseError {
            text: text.to_owned(),
            problem,
        };
        let (i, n) = text
            .split_once('/')
            .ok_or_else(|| bad(ShardProblem::Form))?;
        let parse = |v: &str| {
            v.trim()
                .parse::<usize>()
                .map_err(|_| bad(ShardProblem::NotWhole(v.to_owned())))
        };
        let (index, count) = (parse(i)?, parse(n)?);
        if count == 0 || index >= count {
            return Err(bad(ShardProblem::OutOfRange));
        }
        Ok(Self { index, count })
    }

    /// The runs of an experiment of `runs` runs that this shard holds: every `count`-th, from
    /// `index` (with the seeds they have in the whole experiment).
    pub fn runs(self, runs: usize) -> Vec<usize> {
        (self.index..runs).step_by(self.count.max(1)).collect()
    }
}

/// The most shards an experiment of `runs` runs splits into: one run each (a shard with no
/// run would do nothing).
pub fn max_shards(runs: usize) -> usize {
    runs.max(1)
}

/// A `--shard` that is not `I/N` with I below N.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("--shard '{text}': {problem}")]
pub struct ShardParseError {
    /// What was given.
    pub text: String,
    /// What is wrong with it.
    pub problem: ShardProblem,
}

/// What is wrong with a `--shard`.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum ShardProblem {
    /// Not `I/N`.
    #[error("expected I/N, e.g. 0/4")]
    Form,
    /// A part that is not a whole number.
    #[error("'{0}' is not a whole number")]
    NotWhole(String),
    /// I not below N, or N zero.
    #[error("the shard (0-based) must be below the count, and the count at least 1")]
    OutOfRange,
}
