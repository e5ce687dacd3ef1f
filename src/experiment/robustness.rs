//! The paper's robustness protocol (its section 6): every front controller, several fresh-noise trials in each test maze; success means reaching the emitter's range before the time limit.

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::config::NamedMaze;
use super::records::{ControllerKey, FrontController, Score};
use super::task::ann_controller;
use crate::model::rng::derive_seed;
use crate::model::robot::RobotModel;
use crate::model::sim::{Pose2, run_episode};

/// One trial.
#[derive(Clone, Debug, PartialEq)]
pub struct Trial {
    /// The controller tested.
    pub controller: ControllerKey,
    /// Its score from evolution.
    pub evolved: Score,
    /// The maze's stem.
    pub maze: String,
    /// Trial number, 0-based.
    pub trial: usize,
    /// Reached the emitter's range within the time limit.
    pub success: bool,
    /// When it first did, seconds.
    pub time_secs: Option<f64>,
    /// F1 of this episode.
    pub episode_fitness: f64,
    /// Collisions.
    pub collisions: u32,
    /// The path, down-sampled (not written to `summary.json`).
    pub trajectory: Vec<Pose2>,
}

/// Per maze, as the paper's Table 3.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MazeSummary {
    /// The maze's stem.
    pub maze: String,
    /// Successful trials, percent.
    pub success_rate: f64,
    /// Mean time to reach the range over the successful trials, seconds (`null` if none).
    pub mean_time_secs: Option<f64>,
    /// Mean time counting a failure as the full time limit, seconds.
    pub mean_time_failures_as_limit_secs: f64,
    /// Trials.
    pub trials: usize,
}

/// Per controller, as the paper's Figure 6.
#[derive(Clone, Debug, PartialEq)]
pub struct ControllerSummary {
    /// The controller.
    pub controller: ControllerKey,
    /// Its score from evolution.
    pub evolved: Score,
    /// Successful trials over every maze, percent.
    pub success_rate: f64,
    /// Mean time over its successful trials, seconds.
    pub mean_time_secs: Option<f64>,
}

/// Everything the protocol measured.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RobustnessResults {
    /// Every trial, ordered by run, id, maze (config order) and trial.
    pub trials: Vec<Trial>,
    /// Per maze, config order.
    pub per_maze: Vec<MazeSummary>,
    /// Per controller, ordered by run and id.
    pub per_controller: Vec<ControllerSummary>,
}

fn mean(v: &[f64]) -> Option<f64> {
    (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
}

/// Runs `trials` episodes per controller and maze, in parallel on `pool`; trial seeds come
/// from `seed`, the controller and the maze's position, so results do not depend on threads.
pub fn run_protocol(
    controllers: &[FrontController],
    mazes: &[NamedMaze],
    model: &RobotModel,
    trials: usize,
    seed: u64,
    stride_steps: usize,
    pool: &rayon::ThreadPool,
) -> RobustnessResults {
    let jobs: Vec<(usize, usize, usize)> = (0..controllers.len())
        .flat_map(|c| (0..mazes.len()).flat_map(move |m| (0..trials).map(move |t| (c, m, t))))
        .collect();
    let trials_out: Vec<Trial> = pool.install(|| {
        jobs.par_iter()
            .map(|&(c, m, t)| {
                let candidate = &controllers[c];
                let maze = &mazes[m];
                let mut controller = ann_controller(candidate.network.clone(), model);
                let key = candidate.key;
                let s = derive_seed(seed, &[key.run as u64, key.id, m as u64, t as u64]);
                let out = run_episode(&maze.maze, model, &mut controller, s, stride_steps);
                Trial {
                    controller: key,
                    evolved: candidate.score,
                    maze: maze.stem.clone(),
                    trial: t,
                    success: out.reached_at_secs.is_some(),
                    time_secs: out.reached_at_secs,
                    episode_fitness: out.fitness_f1,
                    collisions: out.collisions,
                    trajectory: out.trajectory,
                }
            })
            .collect()
    });
    summarise(trials_out, mazes, controllers)
}

/// Builds the per-maze and per-controller tables from the trials.
pub fn summarise(
    trials: Vec<Trial>,
    mazes: &[NamedMaze],
    controllers: &[FrontController],
) -> RobustnessResults {
    let per_maze = mazes
        .iter()
        .map(|m| {
            let of: Vec<&Trial> = trials.iter().filter(|t| t.maze == m.stem).collect();
            let times: Vec<f64> = of.iter().filter_map(|t| t.time_secs).collect();
            let with_failures: Vec<f64> = of
                .iter()
                .map(|t| t.time_secs.unwrap_or(m.maze.time_limit_secs))
                .collect();
            MazeSummary {
                maze: m.stem.clone(),
                success_rate: 100.0 * times.len() as f64 / of.len().max(1) as f64,
                mean_time_secs: mean(&times),
                mean_time_failures_as_limit_secs: mean(&with_failures).unwrap_or(0.0),
                trials: of.len(),
            }
        })
        .collect();
    let per_controller = controllers
        .iter()
        .map(|c| {
            let of: Vec<&Trial> = trials.iter().filter(|t| t.controller == c.key).collect();
            let times: Vec<f64> = of.iter().filter_map(|t| t.time_secs).collect();
            ControllerSummary {
                controller: c.key,
                evolved: c.score,
                success_rate: 100.0 * times.len() as f64 / of.len().max(1) as f64,
                mean_time_secs: mean(&times),
            }
        })
        .collect();
    RobustnessResults {
        trials,
        per_maze,
        per_controller,
    }
}

/// The paper's Table 3, for side-by-side reports: (maze stem, success %, time s).
pub const PAPER_TABLE3: [(&str, f64, f64); 5] = [
    ("arena", 67.78, 11.668),
    ("o-maze", 45.67, 28.781),
    ("t-maze", 40.33, 30.544),
    ("8-maze", 18.67, 55.67),
    ("s-maze", 9.79, 58.73),
];

/// The paper's Table 2, the global front: (F1, hidden neurons).
pub const PAPER_TABLE2: [(f64, usize); 4] = [(109.9, 1), (195.15, 2), (304.16, 4), (388.95, 10)];
