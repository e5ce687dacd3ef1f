//! Experiment configuration: the TOML file of headless mode and the GUI (algorithm and parameters, mazes, trials, noise, time limit, runs, seed), validated with errors that name the file and the key.
//!
//! `schema` is the file's layout, `bounds` every value's range, `checks` the validation,
//! `overrides` the command line's, `experiment` the checked experiment with its mazes.

pub mod bounds;
mod checks;
mod experiment;
mod overrides;
mod schema;
mod task;
mod task_checks;

pub use crate::model::evo::AlgorithmName;
pub use experiment::Experiment;
pub use overrides::Overrides;
pub use schema::{
    Aggregate, ConfigError, ConfigSource, ControllerSettings, EpisodeSettings, EvolutionSettings,
    ExperimentConfig, GeneratedTraining, MazeFamilies, MazeFamily, ProgressMeasure,
    RobustnessSettings, TestedControllers, ValidationSettings, read_config_text,
};
pub use task::{
    Descriptor, DescriptorPlane, KheperaxSettings, TaskSettings, bounds as task_bounds,
    descriptor_position_m, position_descriptor,
};
