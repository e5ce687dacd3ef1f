//! `--revalidate`: a finished experiment's fronts chosen and tested again under other validation and robustness settings, from its checkpoints, without evolving again.
//!
//! Validation ([`crate::experiment::validation`]) runs after a run's last generation and
//! draws from seeds of its own, and the robustness tests after that, so neither changes
//! evolution: an experiment that differs from a finished one only in
//! `[evolution.validation]` (but its `hall_of_fame_every`, which decides what the checkpoints
//! kept) and `[robustness]` evolves the same generations, bit for bit. Its session starts
//! from the finished runs' checkpoints (copied into its own folder, stamped with its own
//! identity) and their history, so that it validates and tests at once and writes the
//! results a fresh run of it would write (but the wall time): a study of how to choose among
//! what evolution found costs the choice, not the evolution.

use std::path::Path;

use serde_json::Value;

use super::{Notice, Session, SessionError, Sinks, lock_folder};
use crate::experiment::config::{Experiment, ExperimentConfig};
use crate::experiment::runner::{Checkpoints, Resume};
use crate::output::checkpoint;
use crate::output::results::{HistoryFormat, ResultsWriter};

/// The configuration keys that may differ from the finished experiment's: they change
/// neither evolution nor its results (`name`, `description`, `threads`, `concurrent_runs`),
/// or act only after the last generation (`robustness`; `evolution.validation` is compared
/// apart, its `hall_of_fame_every` kept).
const FREE_KEYS: [&str; 5] = [
    "name",
    "description",
    "threads",
    "concurrent_runs",
    "robustness",
];

/// Where `new` differs from `old` in what evolution depends on: the dotted keys, in order.
pub fn evolution_differences(old: &ExperimentConfig, new: &ExperimentConfig) -> Vec<String> {
    let hall = |c: &ExperimentConfig| {
        c.evolution
            .validation
            .as_ref()
            .map(|v| v.hall_of_fame_every)
    };
    let mut out = Vec::new();
    if hall(old) != hall(new) {
        out.push("evolution.validation.hall_of_fame_every".to_owned());
    }
    let comparable = |c: &ExperimentConfig| {
        let mut v = serde_json::to_value(c).unwrap_or(Value::Null);
        if let Value::Object(map) = &mut v {
            for k in FREE_KEYS {
                map.remove(k);
            }
            if let Some(Value::Object(evolution)) = map.get_mut("evolution") {
                evolution.remove("validation");
            }
        }
        v
    };
    differing_keys("", &comparable(old), &comparable(new), &mut out);
    out
}

/// The dotted keys under `prefix` where `a` and `b` differ (a whole table where one side is
/// not a table).
fn differing_keys(prefix: &str, a: &Value, b: &Value, out: &mut Vec<String>) {
    match (a, b) {
        (Value::Object(a), Value::Object(b)) => {
            let mut keys: Vec<&String> = a.keys().chain(b.keys()).collect();
            keys.sort();
            keys.dedup();
            for k in keys {
                let key = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                match (a.get(k), b.get(k)) {
                    (Some(x), Some(y)) => differing_keys(&key, x, y, out),
                    _ => out.push(key),
                }
            }
        }
        _ if a != b => out.push(prefix.to_owned()),
        _ => {}
    }
}

impl Session {
    /// Opens a session that chooses and tests the finished experiment in `source` again as
    /// `experiment` asks (the module doc says what may differ), writing into `sinks.out_dir`
    /// (a new folder, or one cleared with `--force`; never `source`).
    ///
    /// # Errors
    /// [`SessionError::BadInput`], naming the folder: no checkpoint there, a shard, a run
    /// not finished, or an `experiment` that would evolve otherwise (naming the keys).
    pub fn revalidate(
        source: &Path,
        experiment: Experiment,
        sinks: &Sinks,
        notice: impl FnMut(Notice<'_>),
    ) -> Result<Self, SessionError> {
        let bad = |what: String| {
            SessionError::BadInput(format!("--revalidate '{}': {what}", source.display()))
        };
        if !checkpoint::exists(source) {
            return Err(bad(format!(
                "no checkpoint there ({}/experiment.json is missing): only a results folder of this workbench's experiments can be chosen again",
                checkpoint::CHECKPOINT_DIR
            )));
        }
        let Some(out) = &sinks.out_dir else {
            return Err(bad("needs a results folder (--out)".to_owned()));
        };
        super::check_out_over_inputs(out, [source])?;
        let loaded = {
            // Nothing else writes into the folder while it is read.
            let _lock = lock_folder(source)?;
            checkpoint::load(source).map_err(|e| SessionError::BadInput(e.to_string()))?
        };
        if let Some(shard) = loaded.shard {
            return Err(bad(format!(
                "it holds shard {} of {}: merge the shards first (`rf-homing merge`), then choose again from the merged folder",
                shard.index, shard.count
            )));
        }
        let old = &loaded.experiment;
        let mut differences = evolution_differences(&old.config, &experiment.config);
        let mazes = |e: &Experiment| -> Vec<(String, crate::model::maze::Maze)> {
            e.evolution_mazes
                .iter()
                .map(|m| (m.stem.clone(), (*m.maze).clone()))
                .collect()
        };
        if mazes(old) != mazes(&experiment) {
            differences.push("evolution.mazes (their contents)".to_owned());
        }
        if old.initial_genomes != experiment.initial_genomes {
            differences.push("evolution.init_from (the genomes it gives)".to_owned());
        }
        if !differences.is_empty() {
            return Err(bad(format!(
                "this configuration would not evolve what the folder's experiment evolved: it differs in {} (only [evolution.validation], but its hall_of_fame_every, and [robustness] may differ; the folder's seed is {})",
                differences.join(", "),
                old.config.seed
            )));
        }
        if let Some((run, done)) = loaded.unfinished_run() {
            return Err(bad(format!(
                "run {run} has {} of its {} generations: finish the experiment first (--resume '{}')",
                done.unwrap_or(0),
                old.config.generations,
                source.display()
            )));
        }
        let runs = loaded.resume.runs;
        let rows = runs
            .values()
            .flat_map(|c| c.history.iter().cloned())
            .collect();
        let format = HistoryFormat::of(&experiment.config);
        let mut session = Self::open(experiment, sinks, notice)?;
        // The finished runs, as the new folder's own checkpoints and history.
        if let Some(c) = &session.checkpoints {
            for checkpoint in runs.values() {
                c.save_run(checkpoint.clone())
                    .map_err(|e| SessionError::BadInput(e.to_string()))?;
            }
            for &run in runs.keys() {
                c.flush_run(run)
                    .map_err(|e| SessionError::BadInput(e.to_string()))?;
            }
        }
        session.writer = Some(
            ResultsWriter::resume(out, rows, format)
                .map_err(|e| SessionError::BadInput(e.to_string()))?,
        );
        session.resume = Resume {
            runs,
            trials: Vec::new(),
        };
        Ok(session)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The tests' tiny experiment with a validation that keeps a hall of fame.
    fn config() -> ExperimentConfig {
        let text = include_str!("../../tests/data/tiny.toml").to_owned()
            + "\n[evolution.validation]\ncount = 4\nhall_of_fame_every = 2\n";
        toml::from_str(&text).expect("config")
    }

    #[test]
    fn only_validation_and_robustness_may_differ_and_each_other_key_is_named() {
        let old = config();
        let mut free = old.clone();
        free.name = "b".to_owned();
        free.description = "another".to_owned();
        free.threads = 1;
        free.robustness.trials = 7;
        let v = free.evolution.validation.as_mut().expect("validation");
        v.count = 9;
        v.episodes_per_maze = 3;
        v.with_training_mazes = true;
        assert_eq!(evolution_differences(&old, &free), Vec::<String>::new());
        let mut seed = old.clone();
        seed.seed = 4;
        seed.generations = 5;
        assert_eq!(evolution_differences(&old, &seed), ["generations", "seed"]);
        let mut hall = old.clone();
        hall.evolution
            .validation
            .as_mut()
            .expect("validation")
            .hall_of_fame_every = 1;
        assert_eq!(
            evolution_differences(&old, &hall),
            ["evolution.validation.hall_of_fame_every"]
        );
        let mut none = old.clone();
        none.evolution.validation = None;
        assert_eq!(
            evolution_differences(&old, &none),
            ["evolution.validation.hall_of_fame_every"]
        );
        let mut noise = old.clone();
        noise.noise.wheel_slip_rel = 0.3;
        assert_eq!(
            evolution_differences(&old, &noise),
            ["noise.wheel_slip_rel"]
        );
    }
}
