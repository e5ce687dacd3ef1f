//! The bounds of every size, count and time an experiment accepts, checked before anything starts; the GUI's fields use the same ranges. With the maze bounds ([`crate::model::maze::bounds`]) they keep any accepted configuration within memory and within days, not centuries, of CPU (the message of a value beyond them says what it would cost).

use std::ops::RangeInclusive;

/// Independent runs.
pub const RUNS: RangeInclusive<usize> = 1..=10_000;
/// Generations per run after the initial population.
pub const GENERATIONS: RangeInclusive<usize> = 1..=100_000;
/// Population size (PDE needs at least 4; NSGA-II an even number of at least 4).
pub const POPULATION: RangeInclusive<usize> = 4..=10_000;
/// Robustness trials per controller and maze.
pub const TRIALS: RangeInclusive<usize> = 1..=1_000;
/// Evaluation threads (0: every core).
pub const THREADS: RangeInclusive<usize> = 0..=1_024;
/// Runs evolved side by side.
pub const CONCURRENT_RUNS: RangeInclusive<usize> = 1..=64;
/// Mazes per evaluation or in the robustness tests.
pub const MAZES: RangeInclusive<usize> = 1..=64;
/// PDE's children tried per slot.
pub const CHILD_ATTEMPTS: RangeInclusive<u32> = 1..=100;
/// Control steps per kept trajectory pose.
pub const TRAJECTORY_STRIDE_STEPS: RangeInclusive<usize> = 1..=100_000;
/// The time-limit override, simulated seconds (the mazes' own bound).
pub const TIME_LIMIT_SECS: RangeInclusive<f64> = crate::model::maze::bounds::TIME_LIMIT_SECS;
/// Relative wheel slip (Webots' default 0.1; 1 is a wheel that may stop or double).
pub const WHEEL_SLIP_REL: RangeInclusive<f64> = 0.0..=1.0;
/// The progress bonus' weight, in F1 points (F1 itself is at most about 1,560).
pub const PROGRESS_BONUS: RangeInclusive<f64> = 0.0..=10_000.0;
/// Generated training mazes per evaluation.
pub const GENERATED_MAZES: RangeInclusive<usize> = 1..=16;
/// The floor of switched-on hidden neurons (at most every one of the network's).
pub const MIN_HIDDEN_NEURONS: RangeInclusive<usize> = 0..=crate::model::ann::MAX_HIDDEN;
/// Episodes per maze in an evaluation.
pub const EPISODES_PER_MAZE: RangeInclusive<usize> = 1..=100;
/// Generated validation mazes (`evolution.validation.count`, each family's count and all of
/// them together).
pub const VALIDATION_MAZES: RangeInclusive<usize> = 1..=400;
/// The most episodes an experiment may take (`ExperimentConfig::most_episodes`): each key
/// within its bound, their product could be 10¹⁵. 10¹⁰ 60-s episodes are some 230 core-days
/// (about 2 ms each): days on a cluster, not centuries.
pub const MAX_EPISODES: f64 = 1e10;
