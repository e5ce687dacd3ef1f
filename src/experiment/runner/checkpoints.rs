//! What the runner checkpoints and resumes from: a run's state after its generations (those [`Checkpoints::due`] asks for, and its last), the finished trials, and the trait through which the output layer writes them.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::experiment::generation::HistoryRow;
use crate::experiment::robustness::Trial;
use crate::experiment::validation::HallEntry;
use crate::model::evo::EngineState;

/// A run's checkpoint, written after its generations ([`Checkpoints::due`] says which, and
/// always after the last it does): its engine's state and its history so far.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunCheckpoint {
    /// The run, 0-based.
    pub run: usize,
    /// Its seed.
    pub seed: u64,
    /// The engine's state after its last generation.
    pub engine: EngineState,
    /// One row per generation so far.
    pub history: Vec<HistoryRow>,
    /// The validation candidates kept from earlier fronts
    /// (`evolution.validation.hall_of_fame_every`), in the order kept.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub hall_of_fame: Vec<HallEntry>,
}

/// A checkpoint that could not be written.
#[derive(Debug, thiserror::Error)]
#[error("cannot write '{}': {source}", path.display())]
pub struct CheckpointWriteError {
    /// The file.
    pub path: std::path::PathBuf,
    /// Why.
    pub source: std::io::Error,
}

/// Where checkpoints go (the output layer writes them; the runner says when).
pub trait Checkpoints: Sync {
    /// After a generation of a run that [`Checkpoints::due`] asked for (and after the run's
    /// last), from the run's own thread, before its event is sent.
    /// The checkpoint may be written later, on another thread (a newer one of the same run may
    /// then replace it unwritten); [`Checkpoints::flush_run`] waits for it.
    ///
    /// # Errors
    /// The file that could not be written (this checkpoint's, or an earlier one of the run's
    /// written in the background).
    fn save_run(&self, checkpoint: RunCheckpoint) -> Result<(), CheckpointWriteError>;

    /// Whether a checkpoint of the run is wanted after the generation it has just done; when
    /// not, the runner neither builds nor saves one, and saves the run's last state when its
    /// generations end (finished or stopped). Default: after every generation.
    fn due(&self, _run: usize) -> bool {
        true
    }

    /// Waits until the run's last saved checkpoint is written: when the run's generations end
    /// (finished or stopped), before its front is validated. Default: nothing to wait for.
    ///
    /// # Errors
    /// The file that could not be written.
    fn flush_run(&self, _run: usize) -> Result<(), CheckpointWriteError> {
        Ok(())
    }

    /// After each batch of robustness trials, with that batch.
    ///
    /// # Errors
    /// The file that could not be written.
    fn save_trials(&self, trials: &[Trial]) -> Result<(), CheckpointWriteError>;
}

/// What an interrupted experiment had done: its runs' last checkpoints and its finished
/// robustness trials.
#[derive(Clone, Debug, Default)]
pub struct Resume {
    /// By run.
    pub runs: BTreeMap<usize, RunCheckpoint>,
    /// Trials already run, in any order.
    pub trials: Vec<Trial>,
}
