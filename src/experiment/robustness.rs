//! The paper's robustness protocol (its section 6): every front controller, several fresh-noise trials in each test maze; success means reaching the emitter's range before the time limit — and, as a second budget, before 3× the limit.

use serde::{Deserialize, Serialize};

use super::mazes::NamedMaze;
use super::records::{ControllerKey, FrontController, Score};
use super::task::ann_controller;
use crate::model::rng::derive_seed;
use crate::model::robot::RobotModel;
use crate::model::sim::{Episode, Pose2};

/// The second time budget: a trial that has not reached the emitter's range by the maze's
/// time limit runs on to this many times the limit, so that slow-but-right controllers show.
/// The budget that counts (the paper's) stays the maze's own limit.
pub const EXTENDED_LIMIT_FACTOR: f64 = 3.0;

/// One trial.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Trial {
    /// The controller tested.
    pub controller: ControllerKey,
    /// Its score from evolution.
    pub evolved: Score,
    /// The maze's stem.
    pub maze: String,
    /// Trial number, 0-based.
    pub trial: usize,
    /// Reached the emitter's range within the maze's time limit.
    pub success: bool,
    /// When it first did, within the limit, seconds.
    pub time_secs: Option<f64>,
    /// When it first reached the range within [`EXTENDED_LIMIT_FACTOR`] × the limit, seconds.
    pub extended_time_secs: Option<f64>,
    /// F1 of this episode, over the maze's time limit.
    pub episode_fitness: f64,
    /// Collisions within the maze's time limit.
    pub collisions: u32,
    /// The path, down-sampled, to the first arrival or the end of the extended budget (kept
    /// in checkpoints, left out of `summary.json`).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub trajectory: Vec<Pose2>,
}

/// How a trial ended, by the two time budgets.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum TrialOutcome {
    /// The emitter's range was not reached, even within the extended budget.
    Failure,
    /// Reached only after the maze's limit, within the extended budget.
    LateSuccess,
    /// Reached within the maze's limit.
    Success,
}

impl Trial {
    /// How it ended.
    pub fn outcome(&self) -> TrialOutcome {
        match (self.success, self.extended_time_secs.is_some()) {
            (true, _) => TrialOutcome::Success,
            (false, true) => TrialOutcome::LateSuccess,
            (false, false) => TrialOutcome::Failure,
        }
    }
}

/// Per maze, as the paper's Table 3.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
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
    /// The extended budget, seconds ([`EXTENDED_LIMIT_FACTOR`] × the maze's limit).
    #[serde(default)]
    pub extended_limit_secs: f64,
    /// Trials that reached the range within the extended budget, percent.
    #[serde(default)]
    pub extended_success_rate: f64,
    /// Mean time to reach the range over those trials, seconds.
    #[serde(default)]
    pub extended_mean_time_secs: Option<f64>,
}

/// Per controller, as the paper's Figure 6.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerSummary {
    /// The controller.
    pub controller: ControllerKey,
    /// Its score from evolution.
    pub evolved: Score,
    /// Successful trials over every maze, percent.
    pub success_rate: f64,
    /// Mean time over its successful trials, seconds.
    pub mean_time_secs: Option<f64>,
    /// Trials that reached the range within the extended budget, percent.
    pub extended_success_rate: f64,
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

/// The protocol's work: which controllers, in which mazes, how many trials, from which seed.
#[derive(Clone, Copy)]
pub struct Protocol<'a> {
    /// The controllers, in their order in the tables.
    pub controllers: &'a [FrontController],
    /// The test mazes, in config order.
    pub mazes: &'a [NamedMaze],
    /// The robot.
    pub model: &'a RobotModel,
    /// Trials per controller and maze.
    pub trials: usize,
    /// The seed every trial's noise derives from.
    pub seed: u64,
    /// Control steps per kept trajectory pose.
    pub stride_steps: usize,
}

/// One trial to run: indices into the protocol's controllers and mazes, and its number.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TrialJob {
    /// Index into [`Protocol::controllers`].
    pub controller: usize,
    /// Index into [`Protocol::mazes`].
    pub maze: usize,
    /// Trial number, 0-based.
    pub trial: usize,
}

impl Protocol<'_> {
    /// Every trial, in the tables' order: by controller, maze, trial.
    pub fn jobs(&self) -> Vec<TrialJob> {
        let (mazes, trials) = (self.mazes.len(), self.trials);
        (0..self.controllers.len())
            .flat_map(|c| {
                (0..mazes).flat_map(move |m| {
                    (0..trials).map(move |t| TrialJob {
                        controller: c,
                        maze: m,
                        trial: t,
                    })
                })
            })
            .collect()
    }

    /// Runs one trial: to the maze's time limit, then on to the extended budget if the
    /// emitter's range was not reached. Its noise depends only on the protocol's seed, the
    /// controller, the maze's position and the trial number.
    pub fn run(&self, job: TrialJob) -> Trial {
        let candidate = &self.controllers[job.controller];
        let named = &self.mazes[job.maze];
        let key = candidate.key;
        let seed = derive_seed(
            self.seed,
            &[key.run as u64, key.id, job.maze as u64, job.trial as u64],
        );
        let mut controller = ann_controller(&candidate.network, self.model);
        let mut episode = Episode::new(&named.maze, self.model, seed);
        let stride = self.stride_steps.max(1);
        let mut trajectory = Vec::new();
        let mut step = |episode: &mut Episode<'_>, trajectory: &mut Vec<Pose2>| {
            let record = episode.step(&mut controller);
            if (episode.steps_taken() - 1).is_multiple_of(stride) {
                trajectory.push(record.pose);
            }
        };
        while !episode.is_done() {
            step(&mut episode, &mut trajectory);
        }
        let within_limit = episode.reached_at_secs();
        let (episode_fitness, collisions) = (episode.fitness_f1(), episode.collisions());
        if within_limit.is_none() {
            let limit_steps = episode.total_steps() as f64;
            episode.run_on_to((limit_steps * EXTENDED_LIMIT_FACTOR).round() as usize);
            while !episode.is_done() && episode.reached_at_secs().is_none() {
                step(&mut episode, &mut trajectory);
            }
        }
        trajectory.push(episode.pose());
        Trial {
            controller: key,
            evolved: candidate.score,
            maze: named.stem.clone(),
            trial: job.trial,
            success: within_limit.is_some(),
            time_secs: within_limit,
            extended_time_secs: episode.reached_at_secs(),
            episode_fitness,
            collisions,
            trajectory,
        }
    }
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
            let extended: Vec<f64> = of.iter().filter_map(|t| t.extended_time_secs).collect();
            MazeSummary {
                maze: m.stem.clone(),
                success_rate: 100.0 * times.len() as f64 / of.len().max(1) as f64,
                mean_time_secs: mean(&times),
                mean_time_failures_as_limit_secs: mean(&with_failures).unwrap_or(0.0),
                trials: of.len(),
                extended_limit_secs: EXTENDED_LIMIT_FACTOR * m.maze.time_limit_secs,
                extended_success_rate: 100.0 * extended.len() as f64 / of.len().max(1) as f64,
                extended_mean_time_secs: mean(&extended),
            }
        })
        .collect();
    let per_controller = controllers
        .iter()
        .map(|c| {
            let of: Vec<&Trial> = trials.iter().filter(|t| t.controller == c.key).collect();
            let times: Vec<f64> = of.iter().filter_map(|t| t.time_secs).collect();
            let extended = of.iter().filter(|t| t.extended_time_secs.is_some()).count();
            ControllerSummary {
                controller: c.key,
                evolved: c.score,
                success_rate: 100.0 * times.len() as f64 / of.len().max(1) as f64,
                mean_time_secs: mean(&times),
                extended_success_rate: 100.0 * extended as f64 / of.len().max(1) as f64,
            }
        })
        .collect();
    RobustnessResults {
        trials,
        per_maze,
        per_controller,
    }
}
