//! The homing task as an optimisation problem: a genome becomes an ANN controller, an episode in the maze scores it (F1, maximised) and its switched-on hidden neurons count (F2, minimised).

use std::sync::Arc;

use serde::{Deserialize, Serialize};

use crate::ann::{AnnController, MAX_HIDDEN, NUM_REAL_GENES, Network};
use crate::evo::{Evaluation, Genome, Problem, Sense};
use crate::maze::Maze;
use crate::robot::RobotModel;
use crate::sim::geodesic::DistanceField;
use crate::sim::{EpisodeOutcome, run_episode};

/// Real genes are clamped to ±this (our choice: wide enough for the sigmoids to saturate,
/// and the range NSGA-II draws its initial weights from).
pub const WEIGHT_LIMIT: f64 = 5.0;

/// How an individual is scored when evaluated in several environments.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Aggregate {
    /// The mean F1 over the episodes (the paper has one episode: the same thing).
    #[default]
    Mean,
    /// The worst F1 over the episodes: rewards controllers that never fail.
    Min,
}

/// The homing problem: one or more mazes (the paper: one, the arena), one episode in each.
#[derive(Clone, Debug)]
pub struct HomingTask {
    /// Where the robot is evaluated.
    pub mazes: Vec<Arc<Maze>>,
    /// The robot.
    pub model: RobotModel,
    /// Trajectory down-sampling, control steps per kept pose.
    pub trajectory_stride_steps: usize,
    /// How several episodes' F1 combine.
    pub aggregate: Aggregate,
    /// The optional progress bonus (`None`: the paper's F1).
    pub progress: Option<ProgressShaping>,
}

/// The progress bonus: each episode scores F1 + `weight` × the share of the shortest way to
/// the emitter it covered (see `evolution.progress_bonus` in the config).
#[derive(Clone, Debug)]
pub struct ProgressShaping {
    /// Points for covering the whole way.
    pub weight: f64,
    /// One distance field per maze, in the task's order.
    pub fields: Vec<Arc<DistanceField>>,
}

/// What an evaluation keeps: each episode's outcome (trajectories for drawing).
#[derive(Clone, Debug, Default)]
pub struct HomingArtifact {
    /// One per maze, in the task's order.
    pub episodes: Vec<EpisodeOutcome>,
}

impl HomingTask {
    /// The controller a genome encodes.
    ///
    /// # Panics
    /// Never for genomes made by the engine (their shape is the task's).
    pub fn controller(&self, genome: &Genome) -> AnnController {
        #[allow(clippy::expect_used)] // the engine only makes genomes of the task's own shape
        let network =
            Network::from_genome(&genome.reals, &genome.bits).expect("genome shape is the task's");
        AnnController {
            network,
            limit_rad_per_s: self.model.geometry.wheel_speed_limit_rad_per_s,
        }
    }
}

impl Problem for HomingTask {
    type Artifact = HomingArtifact;
    fn num_reals(&self) -> usize {
        NUM_REAL_GENES
    }
    fn num_bits(&self) -> usize {
        MAX_HIDDEN
    }
    fn real_bounds(&self) -> (f64, f64) {
        (-WEIGHT_LIMIT, WEIGHT_LIMIT)
    }
    fn senses(&self) -> Vec<Sense> {
        vec![Sense::Maximize, Sense::Minimize]
    }
    fn objective_names(&self) -> Vec<String> {
        vec!["F1 (homing fitness)".into(), "F2 (hidden neurons)".into()]
    }
    fn reference_point(&self) -> Vec<f64> {
        // F1 = 0 and one neuron more than the most a network can have.
        vec![0.0, (MAX_HIDDEN + 1) as f64]
    }
    fn evaluate(&self, genome: &Genome, seed: u64) -> Evaluation<HomingArtifact> {
        let mut controller = self.controller(genome);
        let hidden = controller.network.active_hidden();
        let episodes: Vec<EpisodeOutcome> = self
            .mazes
            .iter()
            .enumerate()
            .map(|(k, maze)| {
                let s = crate::rng::derive_seed(seed, &[k as u64]);
                run_episode(
                    maze,
                    &self.model,
                    &mut controller,
                    s,
                    self.trajectory_stride_steps,
                )
            })
            .collect();
        let scores = episodes.iter().enumerate().map(|(k, e)| {
            let bonus = self.progress.as_ref().map_or(0.0, |p| {
                p.fields
                    .get(k)
                    .map_or(0.0, |f| p.weight * f.progress(&e.trajectory))
            });
            e.fitness_f1 + bonus
        });
        let f1 = match self.aggregate {
            Aggregate::Mean => scores.sum::<f64>() / episodes.len().max(1) as f64,
            Aggregate::Min => scores.fold(f64::INFINITY, f64::min),
        };
        Evaluation {
            objectives: vec![f1, hidden as f64],
            artifact: HomingArtifact { episodes },
        }
    }
}
