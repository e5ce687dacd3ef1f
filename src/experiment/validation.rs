//! Model selection after evolution (`evolution.validation`): a run's final population tried again in generated mazes held apart from training, and the run's front drawn afresh on (validation success, F2).
//!
//! Training F1 is one noisy episode in each maze of the current sample, and a front kept for
//! it keeps lucky controllers too; F1 also rewards what the robustness tests do not measure
//! (time spent near the emitter, the progress bonus). With validation, after a run's last
//! generation:
//! - the **candidates** are its last population and, with `hall_of_fame_every = k`, every
//!   member of its front at each k-th generation (good generalisers that the noise of
//!   training F1 dropped later);
//! - each drives in `count` generated mazes that no run trains on, the same for every run
//!   (drawn from the experiment's seed), `episodes_per_maze` times each, with the same noise
//!   seeds for every candidate (common random numbers); its **validation success** is the
//!   share of those episodes that reach the emitter within the limit — the robustness
//!   protocol's own measure — and, with `with_training_mazes`, the lower of that and its
//!   share in the named training mazes (one that forgets the environment it was evolved in is
//!   not chosen for doing well elsewhere);
//! - the run's final front is the candidates' non-dominated set on (validation success, F2),
//!   of candidates equal in both the one of highest validation F1; each keeps its evolved
//!   score beside its [`ValidationScore`].
//!
//! The validation mazes are not the robustness tests and not `mazes/held-out`: they choose,
//! the others measure.

use std::sync::Arc;

use rayon::prelude::*;

use super::config::{Experiment, NamedMaze};
use super::records::{
    ControllerKey, FrontController, HomingArtifact, Objectives, RecordError, RunContext,
    ValidationScore,
};
use super::task::{HomingTask, homing_task_in};
use crate::model::evo::pareto::non_dominated;
use crate::model::evo::{Genome, Individual, IndividualState, Problem};
use crate::model::maze::generate::{GenerateError, generate};
use crate::model::rng::derive_seed;

/// The seed path's first element for the validation mazes (distinct from the training mazes'
/// and the engine's paths).
pub const VALIDATION_MAZES_PATH: u64 = 0x6d61_7a65_735f_7661; // "mazes_va"

/// The seed path's first element for the noise of a run's validation episodes.
pub const VALIDATION_EPISODES_PATH: u64 = 0x7661_6c69_6461_7465; // "validate"

/// An experiment's validation mazes and the task that drives in them.
pub struct Validation {
    /// One entry per episode: the mazes, `episodes_per_maze` times over (each entry its own
    /// noise), one episode each.
    task: HomingTask,
    mazes: usize,
    /// How many of the mazes (the first ones) are generated; the rest are the named
    /// training mazes.
    generated: usize,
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
        let mut mazes = mazes;
        if v.with_training_mazes {
            mazes.extend(experiment.evolution_mazes.iter().cloned());
        }
        let count = mazes.len();
        let episodes: Vec<NamedMaze> = (0..v.episodes_per_maze.max(1))
            .flat_map(|_| mazes.iter().cloned())
            .collect();
        let mut task = homing_task_in(experiment, episodes);
        task.episodes_per_maze = 1;
        Ok(Some(Self {
            task,
            mazes: count,
            generated: v.count,
        }))
    }

    /// How many mazes it drives in (the generated ones and, with `with_training_mazes`, the
    /// named training mazes).
    pub fn mazes(&self) -> usize {
        self.mazes
    }

    /// The episodes validating a run's `candidates` costs.
    pub fn episodes_per_run(&self, candidates: usize) -> u64 {
        (candidates * self.task.mazes.len()) as u64
    }

    /// How each member (id, genes) of a run's population does in the validation mazes, in
    /// its order: the same noise seeds for every member, derived from the run's seed.
    ///
    /// # Errors
    /// The first member whose evaluation fails.
    pub fn scores(
        &self,
        members: &[(u64, &Genome)],
        run_seed: u64,
        pool: &rayon::ThreadPool,
    ) -> Result<Vec<ValidationScore>, ValidationError> {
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
                    // Success in the generated mazes and in the named ones, apart.
                    let (mut reached, mut tried) = ([0usize; 2], [0usize; 2]);
                    for (j, o) in e.artifact.episodes.iter().enumerate() {
                        let named = usize::from(j % self.mazes.max(1) >= self.generated);
                        tried[named] += 1;
                        reached[named] += usize::from(o.reached_at_secs.is_some());
                    }
                    let pct = |g: usize| 100.0 * reached[g] as f64 / tried[g].max(1) as f64;
                    let success_pct = if tried[1] == 0 {
                        pct(0)
                    } else {
                        pct(0).min(pct(1))
                    };
                    Ok(ValidationScore {
                        success_pct,
                        f1: score.f1,
                    })
                })
                .collect()
        })
    }

    /// A run's final front drawn afresh, as the module doc says, in population order.
    ///
    /// # Errors
    /// A member that cannot be evaluated or recorded.
    pub fn front(
        &self,
        population: &[Individual<HomingArtifact>],
        hall_of_fame: &[IndividualState],
        context: &RunContext,
        generation: usize,
        pool: &rayon::ThreadPool,
    ) -> Result<Vec<FrontController>, ValidationError> {
        // The last population (with its training episodes, for drawing), then the hall of
        // fame's members not in it (their episodes are not kept).
        let none = Arc::new(HomingArtifact::default());
        let mut all: Vec<(u64, &Genome, &[f64], &Arc<HomingArtifact>)> = population
            .iter()
            .map(|i| (i.id, &i.genome, i.objectives.as_slice(), &i.artifact))
            .collect();
        for h in hall_of_fame {
            if population.iter().all(|i| i.id != h.id) {
                all.push((h.id, &h.genome, h.objectives.as_slice(), &none));
            }
        }
        let members: Vec<(u64, &Genome)> = all.iter().map(|m| (m.0, m.1)).collect();
        let validated = self.scores(&members, context.seed, pool)?;
        let mut candidates = Vec::with_capacity(all.len());
        for (&(id, genome, objectives, artifact), v) in all.iter().zip(validated) {
            let score = context
                .objectives
                .score(objectives)
                .map_err(|source| RecordError::Score { id, source })?;
            let mut c = FrontController::new(
                ControllerKey {
                    run: context.run,
                    id,
                },
                generation,
                context.seed,
                score,
                genome.clone(),
                context.kind,
                context.origin.clone(),
            )
            .map_err(|source| RecordError::Genome { id, source })?;
            c.episodes = artifact.clone();
            c.validation = Some(v);
            candidates.push(c);
        }
        Ok(select(candidates))
    }
}

/// The non-dominated candidates on [`FrontController::selection_values`], one per point (the
/// one of highest validation F1, the first on a tie), in their order.
pub fn select(candidates: Vec<FrontController>) -> Vec<FrontController> {
    let points: Vec<Vec<f64>> = candidates
        .iter()
        .map(FrontController::selection_values)
        .collect();
    let f1 = |c: &FrontController| c.validation.map_or(c.score.f1, |v| v.f1);
    let mut keep = non_dominated(&points, &Objectives::paper().senses());
    keep.sort_unstable();
    let mut best: Vec<usize> = Vec::new();
    for k in keep {
        match best.iter_mut().find(|b| points[**b] == points[k]) {
            Some(b) if f1(&candidates[k]) > f1(&candidates[*b]) => *b = k,
            Some(_) => {}
            None => best.push(k),
        }
    }
    best.sort_unstable();
    candidates
        .into_iter()
        .enumerate()
        .filter(|(k, _)| best.binary_search(k).is_ok())
        .map(|(_, c)| c)
        .collect()
}
