//! Model selection after evolution (`evolution.validation`): a run's final population scored again on generated mazes held apart from training, and the run's front drawn afresh on (validation F1, F2).
//!
//! Training F1 is one noisy episode in each maze of the current sample, and a front kept for
//! it keeps lucky controllers too. With validation, every member of a run's last population
//! is evaluated once more — in `count` generated mazes that no run trains on, the same for
//! every run (drawn from the experiment's seed), with the same noise seeds for every member
//! (common random numbers) — and the run's final front is the non-dominated set of the
//! population on (that F1, F2). The validation mazes are not the robustness tests and not
//! `mazes/held-out`: they choose, the others measure.

use std::sync::Arc;

use rayon::prelude::*;

use super::config::{Experiment, NamedMaze};
use super::records::{FrontController, HomingArtifact, Objectives, RecordError, RunContext};
use super::task::{HomingTask, homing_task_in};
use crate::model::evo::pareto::non_dominated;
use crate::model::evo::{Genome, Individual, Problem};
use crate::model::maze::generate::{GenerateError, generate};
use crate::model::rng::derive_seed;

/// The seed path's first element for the validation mazes (distinct from the training mazes'
/// and the engine's paths).
pub const VALIDATION_MAZES_PATH: u64 = 0x6d61_7a65_735f_7661; // "mazes_va"

/// The seed path's first element for the noise of a run's validation episodes.
pub const VALIDATION_EPISODES_PATH: u64 = 0x7661_6c69_6461_7465; // "validate"

/// An experiment's validation mazes and the task that scores in them.
pub struct Validation {
    task: HomingTask,
    mazes: usize,
}

/// Why a run's front could not be validated.
#[derive(Debug, thiserror::Error)]
pub enum ValidationError {
    /// A member's genome does not decode, or its validated score is not a score.
    #[error(transparent)]
    Record(#[from] RecordError),
    /// A member's evaluation failed.
    #[error("individual {id}: {message}")]
    Evaluation {
        /// Its id.
        id: u64,
        /// Why.
        message: String,
    },
}

impl Validation {
    /// The validation mazes of an experiment (`None` when it asks for none), named
    /// `val-<k>`, maze k drawn from the seed derived from the experiment's seed and k.
    ///
    /// # Errors
    /// A spec no draw can meet.
    pub fn new(experiment: &Experiment) -> Result<Option<Self>, GenerateError> {
        let Some(v) = &experiment.config.evolution.validation else {
            return Ok(None);
        };
        let mut spec = v.spec;
        if let Some(t) = experiment.config.episode.time_limit_secs {
            spec.time_limit_secs = t;
        }
        let mazes = (0..v.count)
            .map(|k| {
                let seed = derive_seed(experiment.config.seed, &[VALIDATION_MAZES_PATH, k as u64]);
                generate(&spec, seed).map(|m| NamedMaze {
                    stem: format!("val-{k}"),
                    maze: Arc::new(m.maze),
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        let mut task = homing_task_in(experiment, mazes);
        task.episodes_per_maze = v.episodes_per_maze.max(1);
        Ok(Some(Self {
            task,
            mazes: v.count,
        }))
    }

    /// How many mazes it scores in.
    pub fn mazes(&self) -> usize {
        self.mazes
    }

    /// The episodes validating one run of a `population` costs.
    pub fn episodes_per_run(&self, population: usize) -> u64 {
        (population * self.mazes * self.task.episodes_per_maze) as u64
    }

    /// The validation F1 of each member (id, genes) of a run's population, in its order: the
    /// same noise seeds for every member, derived from the run's seed.
    ///
    /// # Errors
    /// The first member whose evaluation fails.
    pub fn scores(
        &self,
        members: &[(u64, &Genome)],
        run_seed: u64,
        pool: &rayon::ThreadPool,
    ) -> Result<Vec<f64>, ValidationError> {
        let seed = derive_seed(run_seed, &[VALIDATION_EPISODES_PATH]);
        let objectives = &self.task.objectives;
        pool.install(|| {
            members
                .par_iter()
                .map(|&(id, genome)| {
                    let e = self.task.evaluate(genome, seed).map_err(|e| {
                        ValidationError::Evaluation {
                            id,
                            message: e.to_string(),
                        }
                    })?;
                    let score = objectives
                        .score(&e.objectives)
                        .map_err(|source| RecordError::Score { id, source })?;
                    Ok(score.f1)
                })
                .collect()
        })
    }

    /// A run's final front drawn afresh: the population's non-dominated members on
    /// (validation F1, F2), in population order, each scored with its validation F1 (its
    /// other objectives and its training episodes, for drawing, as evolved).
    ///
    /// # Errors
    /// A member that cannot be evaluated or recorded.
    pub fn front(
        &self,
        population: &[Individual<HomingArtifact>],
        context: &RunContext,
        generation: usize,
        pool: &rayon::ThreadPool,
    ) -> Result<Vec<FrontController>, ValidationError> {
        let members: Vec<(u64, &Genome)> = population.iter().map(|i| (i.id, &i.genome)).collect();
        let f1 = self.scores(&members, context.seed, pool)?;
        let mut scores = Vec::with_capacity(population.len());
        for (i, &f1) in population.iter().zip(&f1) {
            let trained = context
                .objectives
                .score(&i.objectives)
                .map_err(|source| RecordError::Score { id: i.id, source })?;
            scores.push(super::records::Score { f1, ..trained });
        }
        let paper = Objectives::paper();
        let points: Vec<Vec<f64>> = scores.iter().map(|s| paper.values(s)).collect();
        let mut keep = non_dominated(&points, &paper.senses());
        keep.sort_unstable();
        keep.into_iter()
            .map(|k| {
                let i = &population[k];
                let mut c = FrontController::new(
                    super::records::ControllerKey {
                        run: context.run,
                        id: i.id,
                    },
                    generation,
                    context.seed,
                    scores[k],
                    i.genome.clone(),
                    context.kind,
                    context.origin.clone(),
                )
                .map_err(|source| RecordError::Genome { id: i.id, source })?;
                c.episodes = i.artifact.clone();
                Ok(c)
            })
            .collect()
    }
}
