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
use serde::{Deserialize, Serialize};

use super::config::{Experiment, MazeFamilies};
use super::generation::RunContext;
use super::mazes::NamedMaze;
use super::records::{
    ControllerKey, FrontController, HomingArtifact, Objectives, RecordError, ValidationScore,
};
use super::task::{HomingTask, homing_task_in};
use crate::model::evo::pareto::non_dominated;
use crate::model::evo::{Genome, Individual, IndividualState};
use crate::model::maze::generate::{GenerateError, generate};
use crate::model::rng::derive_seed;

/// The seed path's first element for the validation mazes (distinct from the training mazes'
/// and the engine's paths).
pub const VALIDATION_MAZES_PATH: u64 = 0x6d61_7a65_735f_7661; // "mazes_va"

/// The seed path's first element for the noise of a run's validation episodes.
pub const VALIDATION_EPISODES_PATH: u64 = 0x7661_6c69_6461_7465; // "validate"

/// A validation candidate kept from an earlier front (`hall_of_fame_every`), with the
/// generation whose front it was on.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HallEntry {
    /// The generation it was kept at (its front's).
    pub generation: usize,
    /// The individual as it was then (its objectives scored on that epoch's mazes).
    pub individual: IndividualState,
}

/// An experiment's validation mazes and the task that drives in them.
pub struct Validation {
    /// One entry per episode: the mazes, `episodes_per_maze` times over (each entry its own
    /// noise), one episode each.
    task: HomingTask,
    mazes: usize,
    /// The episodes validating one candidate costs (the configuration's count).
    episodes_per_candidate: u64,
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
    /// The experiment was stopped while it validated (the run then ends as interrupted, and
    /// a resume validates it again).
    #[error("stopped")]
    Stopped,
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
    /// `val-<k>`, maze k (`spec`'s, then each family's) drawn from the seed derived from the
    /// experiment's seed and k.
    ///
    /// # Errors
    /// A spec no draw can meet.
    pub fn new(experiment: &Experiment) -> Result<Option<Self>, GenerateError> {
        let Some(v) = &experiment.config.evolution.validation else {
            return Ok(None);
        };
        let mut mazes = v
            .specs()
            .enumerate()
            .map(|(k, spec)| {
                let spec = experiment.config.generator_spec(spec);
                let seed = derive_seed(experiment.config.seed, &[VALIDATION_MAZES_PATH, k as u64]);
                generate(&spec, seed).map(|m| NamedMaze {
                    stem: format!("val-{k}"),
                    maze: Arc::new(m.maze),
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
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
            episodes_per_candidate: experiment.config.validation_episodes_per_candidate(),
            generated: v.total_count(),
        }))
    }

    /// How many mazes it drives in (the generated ones and, with `with_training_mazes`, the
    /// named training mazes).
    pub fn mazes(&self) -> usize {
        self.mazes
    }

    /// The generated validation mazes, in order (`spec`'s, then each family's): one episode's
    /// worth of the task's mazes.
    pub fn generated_mazes(&self) -> &[Arc<crate::model::maze::Maze>] {
        &self.task.mazes[..self.generated]
    }

    /// The episodes validating a run's `candidates` costs.
    pub fn episodes_per_run(&self, candidates: usize) -> u64 {
        candidates as u64 * self.episodes_per_candidate
    }

    /// How each member (id, genes) of a run's population does in the validation mazes, in
    /// its order: the same noise seeds for every member, derived from the run's seed.
    ///
    /// # Errors
    /// The first member whose evaluation fails, or [`ValidationError::Stopped`] when
    /// `stopped` says so.
    /// `stopped` is asked before each member.
    pub fn scores(
        &self,
        members: &[(u64, &Genome)],
        run_seed: u64,
        pool: &rayon::ThreadPool,
        stopped: &(dyn Fn() -> bool + Sync),
    ) -> Result<Vec<ValidationScore>, ValidationError> {
        let seed = derive_seed(run_seed, &[VALIDATION_EPISODES_PATH]);
        pool.install(|| {
            members
                .par_iter()
                .map(|&(id, genome)| {
                    if stopped() {
                        return Err(ValidationError::Stopped);
                    }
                    let (score, artifact) =
                        self.task
                            .score(genome, seed)
                            .map_err(|e| ValidationError::Evaluation {
                                id,
                                message: e.to_string(),
                            })?;
                    let reached: Vec<bool> = artifact
                        .episodes
                        .iter()
                        .map(|o| o.reached_at_secs.is_some())
                        .collect();
                    Ok(ValidationScore {
                        success_pct: guarded_success_pct(&reached, self.mazes, self.generated),
                        f1: score.f1,
                    })
                })
                .collect()
        })
    }

    /// A run's final front drawn afresh, as the module doc says, in population order, and
    /// how many candidates it was chosen from.
    ///
    /// # Errors
    /// A member that cannot be evaluated or recorded, or a stop (`stopped`).
    pub fn front(
        &self,
        population: &[Individual<HomingArtifact>],
        hall_of_fame: &[HallEntry],
        context: &RunContext,
        generation: usize,
        pool: &rayon::ThreadPool,
        stopped: &(dyn Fn() -> bool + Sync),
    ) -> Result<(Vec<FrontController>, usize), ValidationError> {
        // The last population (with its training episodes, for drawing), then the hall of
        // fame's members not in it (their episodes are not kept).
        let none = Arc::new(HomingArtifact::default());
        let mut all: Vec<Candidate<'_>> = population
            .iter()
            .map(|i| Candidate {
                id: i.id,
                genome: &i.genome,
                objectives: &i.objectives,
                episodes: &i.artifact,
                generation,
            })
            .collect();
        for h in hall_of_fame {
            let i = &h.individual;
            if population.iter().all(|p| p.id != i.id) {
                all.push(Candidate {
                    id: i.id,
                    genome: &i.genome,
                    objectives: &i.objectives,
                    episodes: &none,
                    generation: h.generation,
                });
            }
        }
        let members: Vec<(u64, &Genome)> = all.iter().map(|m| (m.id, m.genome)).collect();
        let validated = self.scores(&members, context.seed, pool, stopped)?;
        let mut candidates = Vec::with_capacity(all.len());
        for (m, v) in all.iter().zip(validated) {
            let id = m.id;
            let score = context
                .objectives
                .score(m.objectives)
                .map_err(|source| RecordError::Score { id, source })?;
            let mut c = FrontController::new(
                ControllerKey {
                    run: context.run,
                    id,
                },
                m.generation,
                context.seed,
                score,
                m.genome.clone(),
                context.kind,
                context.origin.clone(),
            )
            .map_err(|source| RecordError::Genome { id, source })?;
            c.episodes = m.episodes.clone();
            c.validation = Some(v);
            candidates.push(c);
        }
        let count = candidates.len();
        Ok((select(candidates), count))
    }
}

/// A validation candidate: a member of the last population or of the hall of fame.
struct Candidate<'a> {
    /// Its id within the run.
    id: u64,
    /// Its genes.
    genome: &'a Genome,
    /// Its training objectives, in the engine's order (scored on its epoch's mazes).
    objectives: &'a [f64],
    /// Its training episodes, for drawing (none for the hall of fame's).
    episodes: &'a Arc<HomingArtifact>,
    /// The generation whose front or population it comes from.
    generation: usize,
}

/// A candidate's validation success from whether each of its episodes reached the emitter,
/// the episodes going round the `mazes` (`generated` of them first, then the named ones) once
/// per repeat: the share in the generated mazes, or, with named ones, the lower of that and
/// the share in the named ones.
pub fn guarded_success_pct(reached: &[bool], mazes: usize, generated: usize) -> f64 {
    let (mut hits, mut tried) = ([0usize; 2], [0usize; 2]);
    for (j, &r) in reached.iter().enumerate() {
        let named = usize::from(j % mazes.max(1) >= generated);
        tried[named] += 1;
        hits[named] += usize::from(r);
    }
    let pct = |g: usize| 100.0 * hits[g] as f64 / tried[g].max(1) as f64;
    if tried[1] == 0 {
        pct(0)
    } else {
        pct(0).min(pct(1))
    }
}

/// The non-dominated candidates on (validation success, F2), one per point (the one of
/// highest validation F1, the first on a tie), in their order; every candidate must have a
/// validation (one without counts at its F1: [`merge`] checks first).
pub fn select(candidates: Vec<FrontController>) -> Vec<FrontController> {
    let points: Vec<Vec<f64>> = candidates
        .iter()
        .map(|c| c.selection_values(true))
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

/// Whether every controller has a validation (and there is one): then fronts merge on
/// validation success, else on F1 — never on both scales at once (a run stopped before its
/// validation, a live view while some runs still evolve).
pub fn all_validated(controllers: &[&FrontController]) -> bool {
    !controllers.is_empty() && controllers.iter().all(|c| c.validation.is_some())
}

/// The global front of several fronts (given in run order): with every controller validated,
/// [`select`]'s rule over them all (ties across runs to the higher validation F1); else the
/// non-dominated union on (F1, F2), each objective vector once (the first met).
pub fn merge(fronts: &[&[FrontController]]) -> Vec<FrontController> {
    let all: Vec<&FrontController> = fronts.iter().flat_map(|f| f.iter()).collect();
    if all_validated(&all) {
        return select(all.into_iter().cloned().collect());
    }
    let points: Vec<Vec<Vec<f64>>> = fronts
        .iter()
        .map(|f| f.iter().map(|c| c.selection_values(false)).collect())
        .collect();
    crate::model::evo::pareto::merge_fronts(&points, &Objectives::paper().senses())
        .into_iter()
        .filter_map(|(r, i)| fronts.get(r).and_then(|f| f.get(i)).cloned())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::records::{Origin, Score};
    use crate::model::ann::MAX_HIDDEN;
    use crate::model::brain::NetworkKind;

    fn candidate(id: u64, hidden: usize, success_pct: f64, f1: f64) -> FrontController {
        let mut c = FrontController::new(
            ControllerKey { run: 0, id },
            3,
            1,
            Score {
                f1: 1000.0 - f1, // evolved F1: not what chooses
                hidden_neurons: hidden,
                novelty: None,
            },
            Genome {
                reals: vec![0.0; NetworkKind::FeedForward.num_reals()],
                bits: (0..MAX_HIDDEN).map(|h| h < hidden).collect(),
            },
            NetworkKind::FeedForward,
            Origin::default(),
        )
        .expect("a genome of the layout");
        c.validation = Some(ValidationScore { success_pct, f1 });
        c
    }

    fn ids(front: &[FrontController]) -> Vec<u64> {
        front.iter().map(|c| c.key.id).collect()
    }

    #[test]
    fn select_keeps_the_success_staircase_and_breaks_ties_on_validation_f1() {
        let front = select(vec![
            candidate(1, 1, 60.0, 200.0),
            candidate(2, 1, 60.0, 250.0), // the same point, higher validation F1: kept
            candidate(3, 2, 55.0, 900.0), // dominated: more neurons, less success
            candidate(4, 2, 80.0, 100.0),
            candidate(5, 3, 80.0, 300.0), // dominated by 4 (same success, more neurons)
            candidate(6, 4, 95.0, 10.0),
            candidate(7, 1, 60.0, 250.0), // tied with 2 in all: the first stays
        ]);
        assert_eq!(ids(&front), [2, 4, 6]);
        // Unvalidated controllers merge on F1 instead, never mixed with success.
        let mut plain = candidate(8, 1, 0.0, 0.0);
        plain.validation = None;
        let validated = candidate(9, 1, 100.0, -500.0); // evolved F1 1500, success 100 %
        assert!(!all_validated(&[&plain, &validated]));
        // On success 100 would lose to the plain one's F1 of 1000; on F1 1500 wins.
        let merged = merge(&[
            std::slice::from_ref(&plain),
            std::slice::from_ref(&validated),
        ]);
        assert_eq!(ids(&merged), [9], "merged on F1");
        let mut better = plain.clone();
        better.score.f1 = 2000.0;
        assert_eq!(ids(&merge(&[&[validated], &[better]])), [8]);
        // Every one validated: on success, ties across fronts to the higher validation F1.
        let a = candidate(10, 1, 70.0, 100.0);
        let b = candidate(11, 1, 70.0, 300.0);
        assert_eq!(ids(&merge(&[&[a], &[b]])), [11]);
    }

    #[test]
    fn the_guard_takes_the_lower_of_the_generated_and_named_shares() {
        // Two generated mazes and one named, two repeats: episodes g g n g g n.
        let reached = [true, true, false, true, false, false];
        assert_eq!(
            guarded_success_pct(&reached, 3, 2),
            0.0,
            "never in the arena"
        );
        let reached = [true, false, true, true, true, true];
        assert_eq!(
            guarded_success_pct(&reached, 3, 2),
            75.0,
            "3 of 4 generated"
        );
        let reached = [true, true, true, true, true, false];
        assert_eq!(
            guarded_success_pct(&reached, 3, 2),
            50.0,
            "1 of 2 in the arena"
        );
        // No named mazes: the generated share alone.
        assert_eq!(
            guarded_success_pct(&[true, false, false, false], 2, 2),
            25.0
        );
        assert_eq!(guarded_success_pct(&[], 2, 2), 0.0);
    }
}
