//! What an experiment tells its consumers as it runs (the typed event stream), what it produced in the end, and how it can fail.

use std::sync::Arc;

use super::checkpoints::CheckpointWriteError;
use super::shard::ShardSpec;
use crate::experiment::generation::{GenerationRecord, RunRecord};
use crate::experiment::records::{FrontController, RecordError};
use crate::experiment::robustness::RobustnessResults;
use crate::experiment::validation::ValidationError;
use crate::model::evo::EngineError;

/// Something that happened in an experiment.
#[derive(Clone, Debug)]
pub enum Event {
    /// A run begins.
    RunStarted {
        /// 0-based.
        run: usize,
        /// Its seed.
        seed: u64,
    },
    /// A generation of a run finished.
    Generation(Arc<GenerationRecord>),
    /// A run's final front, drawn afresh on the validation mazes (`evolution.validation`),
    /// after its last generation and before it ends.
    Validated(Arc<ValidatedFront>),
    /// A run ended (normally or stopped).
    RunFinished {
        /// 0-based.
        run: usize,
    },
    /// The robustness protocol finished.
    Robustness(Arc<RobustnessResults>),
}

/// A run's final front chosen on the validation mazes ([`crate::experiment::validation`]).
#[derive(Clone, Debug)]
pub struct ValidatedFront {
    /// The run.
    pub run: usize,
    /// Its last generation (its front's members may come from earlier ones' fronts).
    pub generation: usize,
    /// Validation mazes its candidates drove in.
    pub mazes: usize,
    /// Candidates validated: the last population and the hall of fame's others.
    pub candidates: usize,
    /// The front, each with its evolved score and its validation.
    pub front: Vec<FrontController>,
}

/// An experiment that could not run to its end.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// The engine could not start or a run could not go on.
    #[error("run {run}: {source}")]
    Engine {
        /// The run.
        run: usize,
        /// Why.
        source: EngineError,
    },
    /// A generation's report was not a valid record.
    #[error("run {run}: {source}")]
    Record {
        /// The run.
        run: usize,
        /// Why.
        source: RecordError,
    },
    /// The shared evaluation threads could not start.
    #[error("cannot start the evaluation threads: {0}")]
    Threads(#[from] rayon::ThreadPoolBuildError),
    /// The validation mazes could not be generated.
    #[error("cannot generate the validation mazes: {0}")]
    ValidationMazes(#[from] crate::model::maze::generate::GenerateError),
    /// A run's final population could not be validated.
    #[error("run {run}: validation: {source}")]
    Validation {
        /// The run.
        run: usize,
        /// Why.
        source: ValidationError,
    },
    /// A run's checkpoint could not be written.
    #[error("run {run}: cannot write its checkpoint: {source}")]
    Checkpoint {
        /// The run.
        run: usize,
        /// Why.
        source: CheckpointWriteError,
    },
    /// A run's thread could not start or ended in a panic.
    #[error("run {run}: {message}")]
    Thread {
        /// The run.
        run: usize,
        /// What happened.
        message: String,
    },
}

/// What an experiment produced.
#[derive(Clone, Debug, Default)]
pub struct Outcome {
    /// Every run that ran (or was restored), in order.
    pub runs: Vec<RunRecord>,
    /// The global front: the non-dominated union of the runs' fronts.
    pub global_front: Vec<FrontController>,
    /// The robustness tests, if they ran (in part, when interrupted).
    pub robustness: Option<Arc<RobustnessResults>>,
    /// Stopped before the end (Ctrl-C, or a failure).
    pub interrupted: bool,
    /// What failed, one line each: a run that could not go on, a checkpoint not written.
    pub failures: Vec<String>,
    /// Wall time, seconds.
    pub wall_time_secs: f64,
    /// Episodes simulated in all.
    pub episodes: u64,
    /// The shard it ran, if it ran one.
    pub shard: Option<ShardSpec>,
}
