//! The experiment runner: several independent runs of the engine on the homing task, then the robustness protocol, as one stream of typed events for the GUI, the Rerun logger and the results writer.
//!
//! `events` is the stream and the outcome, `shard` the runs a shard holds, `checkpoints` what
//! is saved and resumed, `scheduler` the experiment's runs and robustness tests, `run` one
//! run's loop.

mod checkpoints;
mod events;
mod run;
mod scheduler;
mod shard;

pub use checkpoints::{CheckpointWriteError, Checkpoints, Resume, RunCheckpoint};
pub use events::{Event, Outcome, RunError, ValidatedFront};
pub use scheduler::{
    ROBUSTNESS_BATCH_TRIALS, RunOptions, Setup, front_controllers, global_front, origin,
    panic_message, robustness_seed, run, run_experiment, run_robustness, run_seed, run_with,
    tested_controllers,
};
pub use shard::{ShardParseError, ShardProblem, ShardSpec, max_shards};
