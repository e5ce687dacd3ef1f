//! The steppable evolution engine: each `step` runs one generation (the first evaluates the initial population) and yields a generation report; the algorithm breeds, the engine evaluates, numbers, counts and reports.

use std::sync::Arc;

use serde::{Deserialize, Serialize};

use super::algorithm::{Algorithm, Breeding, Evaluated, Evaluator, Generation, Slot};
use super::archive::ArchiveReport;
use super::choice::AlgorithmConfig;
use super::pareto::{hypervolume, non_dominated};
use super::{EvaluationError, Genome, Individual, Problem, Sense};
use crate::model::rng::derive_seed;

/// The seed path's last element for re-evaluations after a change of problem (distinct from
/// every path the algorithms use: attempts are small, their streams use `u64::MAX`).
const REEVALUATION_PATH: u64 = u64::MAX - 1;

/// The engine could not be built, or a run could not go on.
#[derive(Debug, thiserror::Error)]
pub enum EngineError {
    /// Bad parameters.
    #[error("invalid algorithm parameters: {0}")]
    Params(String),
    /// The thread pool could not start.
    #[error("cannot start the evaluation threads: {0}")]
    Threads(#[from] rayon::ThreadPoolBuildError),
    /// An evaluation failed; the run cannot go on.
    #[error(transparent)]
    Evaluation(#[from] EvaluationError),
    /// The algorithm named a member that does not exist (a bug in the algorithm).
    #[error("the algorithm chose {0:?}, which does not exist")]
    NoSuchMember(Slot),
    /// A saved state that cannot be restored: inconsistent, or its individuals no longer
    /// evaluate to what it says (another build or another problem).
    #[error("cannot restore the run: {0}")]
    Restore(String),
}

/// An individual as a checkpoint keeps it: enough to evaluate it again, and what it scored.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IndividualState {
    /// Id within the run.
    pub id: u64,
    /// Its genes.
    pub genome: Genome,
    /// Its objectives, in the problem's senses.
    pub objectives: Vec<f64>,
    /// Generation of birth.
    pub born: usize,
    /// The seed of its evaluation.
    pub eval_seed: u64,
}

/// A run's whole state between generations: with the run's seed, the algorithm and the
/// problem it determines every later generation (all randomness derives from seeds and
/// paths), so a run restored from it goes on exactly as if it had never stopped.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EngineState {
    /// Generations completed (`None`: not started).
    pub generation: Option<usize>,
    /// Evaluations so far.
    pub evaluations: u64,
    /// The next id to give.
    pub next_id: u64,
    /// Evaluations the last generation cost.
    pub evaluations_this_generation: u64,
    /// PDE children that dominated their parent in the last generation.
    pub children_dominating_parent: u64,
    /// The population, in order.
    pub population: Vec<IndividualState>,
    /// Novelty search's archive of past behaviours.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub archive: Vec<Vec<f64>>,
}

/// One individual as reports carry it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct IndividualSummary {
    /// Id within the run.
    pub id: u64,
    /// Objectives, in the problem's senses.
    pub objectives: Vec<f64>,
    /// Generation of birth.
    pub born: usize,
}

/// A member of the current front, with what is needed to replay it.
#[derive(Clone, Debug)]
pub struct FrontMember<A> {
    /// Id within the run.
    pub id: u64,
    /// Objectives, in the problem's senses.
    pub objectives: Vec<f64>,
    /// Its genes.
    pub genome: Genome,
    /// Its evaluation's artifact.
    pub artifact: Arc<A>,
}

/// What one generation produced: the one stream the GUI, the Rerun logger and the results consume.
#[derive(Clone, Debug)]
pub struct GenerationReport<A> {
    /// 0 for the initial population, then 1, 2, …
    pub generation: usize,
    /// Evaluations so far in this run.
    pub evaluations: u64,
    /// Evaluations this generation cost.
    pub evaluations_this_generation: u64,
    /// PDE: children that dominated their main parent this generation (NSGA-II: 0).
    pub children_dominating_parent: u64,
    /// The whole population after this generation.
    pub population: Vec<IndividualSummary>,
    /// Its non-dominated members, in increasing id order.
    pub front: Vec<FrontMember<A>>,
    /// The front's hypervolume against the problem's reference point.
    pub hypervolume: f64,
    /// A quality-diversity algorithm's archive (the population is its elites).
    pub archive: Option<Arc<ArchiveReport>>,
}

/// One run of one algorithm on one problem, one generation per [`Engine::step`].
pub struct Engine<P: Problem> {
    problem: Arc<P>,
    algorithm: Box<dyn Algorithm<P>>,
    senses: Vec<Sense>,
    seed: u64,
    pool: Arc<rayon::ThreadPool>,
    population: Vec<Individual<P::Artifact>>,
    generation: Option<usize>,
    evaluations: u64,
    next_id: u64,
    /// (evaluations, dominating children) of the last generation, for its report.
    last_generation: (u64, u64),
    /// Genomes that take the first places of the initial population.
    initial: Vec<Genome>,
    /// Evaluations made since the last generation (re-evaluations after a change of
    /// problem), counted in the next one.
    pending_evaluations: u64,
    /// Novelty search's archive of past behaviours.
    archive: Vec<Vec<f64>>,
}

impl<P: Problem> Engine<P> {
    /// A new run; `threads = 0` uses every core. Results do not depend on `threads`.
    ///
    /// # Errors
    /// Bad parameters or a thread pool that cannot start.
    pub fn new(
        problem: Arc<P>,
        algorithm: AlgorithmConfig,
        seed: u64,
        threads: usize,
    ) -> Result<Self, EngineError> {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .thread_name(|i| format!("rf-homing-eval-{i}"))
            .build()?;
        Self::with_pool(problem, algorithm, seed, Arc::new(pool))
    }

    /// A new run sharing an existing thread pool.
    ///
    /// # Errors
    /// Bad parameters.
    pub fn with_pool(
        problem: Arc<P>,
        algorithm: AlgorithmConfig,
        seed: u64,
        pool: Arc<rayon::ThreadPool>,
    ) -> Result<Self, EngineError> {
        let problems = algorithm.problems();
        if !problems.is_empty() {
            return Err(EngineError::Params(problems.join("; ")));
        }
        let senses = problem.senses();
        Ok(Self {
            problem,
            algorithm: algorithm.build(),
            senses,
            seed,
            pool,
            population: Vec::new(),
            generation: None,
            evaluations: 0,
            next_id: 0,
            last_generation: (0, 0),
            initial: Vec::new(),
            pending_evaluations: 0,
            archive: Vec::new(),
        })
    }

    /// Starts the initial population with these genomes (an earlier result's front), the
    /// rest drawn as the algorithm draws them; each is evaluated with the seed of its slot.
    /// Genomes of another shape fail their evaluation.
    pub fn seed_initial(&mut self, genomes: Vec<Genome>) {
        self.initial = genomes;
    }

    /// Swaps the problem for another with the same genes and objectives (a new sample of
    /// training mazes) and evaluates the whole population again in it, with seeds derived
    /// from the run's seed, the coming generation and each slot, so that survivors and
    /// children compare on the same problem. The evaluations count in the next generation.
    ///
    /// # Errors
    /// A failed evaluation; the engine then keeps its old problem and population.
    pub fn change_problem(&mut self, problem: Arc<P>) -> Result<(), EngineError> {
        let coming = self.generation.map_or(0, |g| g + 1) as u64;
        let evaluator = Evaluator::new(&*problem, &self.pool);
        let again = evaluator.evaluate_all(
            self.population
                .iter()
                .enumerate()
                .map(|(slot, i)| {
                    (
                        i.genome.clone(),
                        derive_seed(self.seed, &[coming, slot as u64, REEVALUATION_PATH]),
                    )
                })
                .collect(),
        )?;
        for (i, e) in self.population.iter_mut().zip(again) {
            i.objectives = e.evaluation.objectives;
            i.eval_seed = e.seed;
            i.artifact = Arc::new(e.evaluation.artifact);
            i.behaviour = e.behaviour;
        }
        self.pending_evaluations += evaluator.count();
        self.problem = problem;
        // Behaviours in other mazes are not comparable with the new ones.
        self.archive.clear();
        Ok(())
    }

    /// The run's state now, for a checkpoint.
    pub fn snapshot(&self) -> EngineState {
        EngineState {
            generation: self.generation,
            evaluations: self.evaluations,
            next_id: self.next_id,
            evaluations_this_generation: self.last_generation.0,
            children_dominating_parent: self.last_generation.1,
            population: self
                .population
                .iter()
                .map(|i| IndividualState {
                    id: i.id,
                    genome: i.genome.clone(),
                    objectives: i.objectives.clone(),
                    born: i.born,
                    eval_seed: i.eval_seed,
                })
                .collect(),
            archive: self.archive.clone(),
        }
    }

    /// A run restored from a checkpoint: the state is checked for consistency and every
    /// individual is evaluated again with its own seed (rebuilding what evaluations keep);
    /// each must score exactly what the state says.
    ///
    /// # Errors
    /// Bad parameters, an inconsistent state, or one that does not evaluate to itself.
    pub fn restore(
        problem: Arc<P>,
        algorithm: AlgorithmConfig,
        seed: u64,
        pool: Arc<rayon::ThreadPool>,
        state: EngineState,
    ) -> Result<Self, EngineError> {
        let expected = algorithm.fixed_population();
        let mut engine = Self::with_pool(problem, algorithm, seed, pool)?;
        let bad = |m: String| Err(EngineError::Restore(m));
        match state.generation {
            None if !state.population.is_empty() => {
                return bad("a run that has not started has no population".into());
            }
            Some(_) if expected.is_some_and(|n| state.population.len() != n) => {
                return bad(format!(
                    "the population has {} members, the algorithm keeps {}",
                    state.population.len(),
                    expected.unwrap_or_default()
                ));
            }
            _ => {}
        }
        let mut ids: Vec<u64> = state.population.iter().map(|i| i.id).collect();
        ids.sort_unstable();
        if ids.windows(2).any(|w| w[0] == w[1]) {
            return bad("two individuals share an id".into());
        }
        if ids.last().is_some_and(|&last| last >= state.next_id) {
            return bad(format!("an id is not below next_id {}", state.next_id));
        }
        let (reals, bits) = (engine.problem.num_reals(), engine.problem.num_bits());
        if let Some(i) = state
            .population
            .iter()
            .find(|i| i.genome.reals.len() != reals || i.genome.bits.len() != bits)
        {
            return bad(format!(
                "individual {} has {} real genes and {} bits, the problem {reals} and {bits} (another configuration?)",
                i.id,
                i.genome.reals.len(),
                i.genome.bits.len()
            ));
        }
        let generation = state.generation.unwrap_or(0);
        if state.population.iter().any(|i| i.born > generation) {
            return bad("an individual is born after the state's generation".into());
        }
        let evaluator = Evaluator::new(&*engine.problem, &engine.pool);
        let again = evaluator.evaluate_all(
            state
                .population
                .iter()
                .map(|i| (i.genome.clone(), i.eval_seed))
                .collect(),
        )?;
        let mut population = Vec::with_capacity(again.len());
        // A novelty depends on the generation's reference set, not on the genome alone: it is
        // kept as saved and not compared.
        let novelty_index = engine.problem.novelty().map(|(i, _)| i);
        for (saved, fresh) in state.population.into_iter().zip(again) {
            let same = saved.objectives.len() == fresh.evaluation.objectives.len()
                && saved
                    .objectives
                    .iter()
                    .zip(&fresh.evaluation.objectives)
                    .enumerate()
                    .all(|(k, (a, b))| Some(k) == novelty_index || a.to_bits() == b.to_bits());
            if !same {
                return bad(format!(
                    "individual {} evaluates to {:?}, but the checkpoint says {:?} (another build or configuration?)",
                    saved.id, fresh.evaluation.objectives, saved.objectives
                ));
            }
            population.push(Individual {
                id: saved.id,
                genome: saved.genome,
                objectives: saved.objectives,
                born: saved.born,
                eval_seed: saved.eval_seed,
                artifact: Arc::new(fresh.evaluation.artifact),
                behaviour: fresh.behaviour,
            });
        }
        engine.population = population;
        engine.archive = state.archive;
        engine.generation = state.generation;
        engine.evaluations = state.evaluations;
        engine.next_id = state.next_id;
        engine.last_generation = (
            state.evaluations_this_generation,
            state.children_dominating_parent,
        );
        Ok(engine)
    }

    /// The report of the last generation completed (`None` before the first), as
    /// [`Engine::step`] returned it.
    pub fn last_report(&self) -> Option<GenerationReport<P::Artifact>> {
        let g = self.generation?;
        Some(self.report(g, self.last_generation.0, self.last_generation.1))
    }

    /// Generations completed (the initial population counts as generation 0).
    pub fn generation(&self) -> Option<usize> {
        self.generation
    }

    /// Evaluations so far.
    pub fn evaluations(&self) -> u64 {
        self.evaluations
    }

    /// The current population.
    pub fn population(&self) -> &[Individual<P::Artifact>] {
        &self.population
    }

    /// The problem.
    pub fn problem(&self) -> &P {
        &self.problem
    }

    /// Runs one generation and reports it.
    ///
    /// # Errors
    /// A failed evaluation; the engine is then left as it was before the step.
    pub fn step(&mut self) -> Result<GenerationReport<P::Artifact>, EngineError> {
        let generation = self.generation.map_or(0, |g| g + 1);
        // Novelty: this generation's reference set (the population's behaviours and the
        // archive), fixed before it starts; the population is scored against it anew, so that
        // children and parents compare on the same reference.
        let reference = self.novelty_reference();
        if let Some(r) = &reference
            && self.generation.is_some()
        {
            self.rescore_novelty(r);
        }
        let evaluator = Evaluator::new(&*self.problem, &self.pool);
        let evaluator = match &reference {
            Some(r) if self.generation.is_some() => evaluator.with_novelty_reference(r),
            _ => evaluator,
        };
        let breeding = match self.generation {
            None => {
                let mut genomes = self.algorithm.initial_genomes(&self.problem, self.seed);
                for (slot, g) in genomes.iter_mut().zip(&self.initial) {
                    slot.0.clone_from(g);
                }
                for (g, _) in &mut genomes {
                    self.problem.repair(g);
                }
                let mut offspring = evaluator.evaluate_all(genomes)?;
                self.score_initial_novelty(&mut offspring);
                let next = self.algorithm.initial_survivors(&self.problem, &offspring);
                Breeding {
                    offspring,
                    next,
                    children_dominating_parent: 0,
                }
            }
            Some(_) => self.algorithm.breed(&Generation {
                run_seed: self.seed,
                generation,
                senses: &self.senses,
                population: &self.population,
                evaluator: &evaluator,
            })?,
        };
        let evaluations_this_generation = evaluator.count() + self.pending_evaluations;
        self.pending_evaluations = 0;
        let dominating = breeding.children_dominating_parent;
        self.evaluations += evaluations_this_generation;
        let first_new = self.next_id;
        self.adopt(breeding, generation)?;
        self.grow_archive(first_new);
        self.generation = Some(generation);
        self.last_generation = (evaluations_this_generation, dominating);
        Ok(self.report(generation, evaluations_this_generation, dominating))
    }

    /// The behaviours novelty is measured against this generation (`None` without novelty).
    fn novelty_reference(&self) -> Option<Vec<Vec<f64>>> {
        self.problem.novelty()?;
        Some(
            self.population
                .iter()
                .map(|i| i.behaviour.clone())
                .chain(self.archive.iter().cloned())
                .collect(),
        )
    }

    /// Scores the population's novelty against the reference (each one leaving itself out).
    fn rescore_novelty(&mut self, reference: &[Vec<f64>]) {
        let Some((index, settings)) = self.problem.novelty() else {
            return;
        };
        for (k, i) in self.population.iter_mut().enumerate() {
            if let Some(v) = i.objectives.get_mut(index) {
                *v = super::novelty::novelty(&i.behaviour, reference, settings.k_nearest, Some(k));
            }
        }
    }

    /// The initial population's novelty: against itself (and the archive, empty at first).
    fn score_initial_novelty(&self, offspring: &mut [Evaluated<P::Artifact>]) {
        let Some((index, settings)) = self.problem.novelty() else {
            return;
        };
        let reference: Vec<Vec<f64>> = offspring
            .iter()
            .map(|o| o.behaviour.clone())
            .chain(self.archive.iter().cloned())
            .collect();
        for (k, o) in offspring.iter_mut().enumerate() {
            if let Some(v) = o.evaluation.objectives.get_mut(index) {
                *v =
                    super::novelty::novelty(&reference[k], &reference, settings.k_nearest, Some(k));
            }
        }
    }

    /// Adds the most novel of the individuals born this generation (ids from `first_new`) to
    /// the archive, ties to the lower id; the oldest leave beyond its size.
    fn grow_archive(&mut self, first_new: u64) {
        let Some((index, settings)) = self.problem.novelty() else {
            return;
        };
        let mut born: Vec<&Individual<P::Artifact>> = self
            .population
            .iter()
            .filter(|i| i.id >= first_new)
            .collect();
        born.sort_by(|a, b| {
            let (x, y) = (a.objectives.get(index), b.objectives.get(index));
            y.partial_cmp(&x)
                .unwrap_or(std::cmp::Ordering::Equal)
                .then(a.id.cmp(&b.id))
        });
        for i in born.into_iter().take(settings.archive_per_generation) {
            self.archive.push(i.behaviour.clone());
        }
        let excess = self.archive.len().saturating_sub(settings.archive_max);
        self.archive.drain(..excess);
    }

    /// Numbers the offspring in order and makes the next population from the slots.
    fn adopt(&mut self, breeding: Breeding<P::Artifact>, born: usize) -> Result<(), EngineError> {
        let offspring: Vec<Individual<P::Artifact>> = breeding
            .offspring
            .into_iter()
            .map(|o: Evaluated<P::Artifact>| {
                let id = self.next_id;
                self.next_id += 1;
                Individual {
                    id,
                    genome: o.genome,
                    objectives: o.evaluation.objectives,
                    born,
                    eval_seed: o.seed,
                    artifact: Arc::new(o.evaluation.artifact),
                    behaviour: o.behaviour,
                }
            })
            .collect();
        if let Some(&slot) = breeding.next.iter().find(|&&slot| match slot {
            Slot::Kept(i) => i >= self.population.len(),
            Slot::Offspring(i) => i >= offspring.len(),
        }) {
            return Err(EngineError::NoSuchMember(slot));
        }
        // Each member is moved to its first slot and cloned for any later one.
        enum Source<A> {
            /// Not placed yet.
            Waiting(Individual<A>),
            /// Placed at this index of the next population.
            Placed(usize),
        }
        let mut kept: Vec<Source<P::Artifact>> = std::mem::take(&mut self.population)
            .into_iter()
            .map(Source::Waiting)
            .collect();
        let mut born_now: Vec<Source<P::Artifact>> =
            offspring.into_iter().map(Source::Waiting).collect();
        let mut next: Vec<Individual<P::Artifact>> = Vec::with_capacity(breeding.next.len());
        for slot in breeding.next {
            let source = match slot {
                Slot::Kept(i) => &mut kept[i],
                Slot::Offspring(i) => &mut born_now[i],
            };
            let member = match std::mem::replace(source, Source::Placed(next.len())) {
                Source::Waiting(m) => m,
                Source::Placed(first) => {
                    *source = Source::Placed(first);
                    next[first].clone()
                }
            };
            next.push(member);
        }
        self.population = next;
        // The members left out are freed on the pool, beside the next generation, not here.
        self.pool.spawn(move || drop((kept, born_now)));
        Ok(())
    }

    fn report(
        &self,
        generation: usize,
        evaluations_this_generation: u64,
        dominating: u64,
    ) -> GenerationReport<P::Artifact> {
        // The front and its hypervolume on the reported objectives (all but a novelty).
        let k = self.problem.reported_objectives().min(self.senses.len());
        let reported = |o: &[f64]| o[..k.min(o.len())].to_vec();
        let objectives: Vec<Vec<f64>> = self
            .population
            .iter()
            .map(|i| reported(&i.objectives))
            .collect();
        let mut front: Vec<FrontMember<P::Artifact>> =
            non_dominated(&objectives, &self.senses[..k])
                .into_iter()
                .map(|i| {
                    let ind = &self.population[i];
                    FrontMember {
                        id: ind.id,
                        objectives: ind.objectives.clone(),
                        genome: ind.genome.clone(),
                        artifact: ind.artifact.clone(),
                    }
                })
                .collect();
        front.sort_by_key(|m| m.id);
        let front_objectives: Vec<Vec<f64>> =
            front.iter().map(|m| reported(&m.objectives)).collect();
        let reference = self.problem.reference_point();
        let hypervolume = hypervolume(&front_objectives, &reference[..k], &self.senses[..k]);
        let archive = self
            .algorithm
            .archive(&self.problem, &self.population)
            .map(|mut a| {
                a.metrics.evaluations = self.evaluations;
                a.genomes = self.population.iter().map(|i| i.genome.clone()).collect();
                Arc::new(a)
            });
        GenerationReport {
            archive,
            generation,
            evaluations: self.evaluations,
            evaluations_this_generation,
            children_dominating_parent: dominating,
            population: self
                .population
                .iter()
                .map(|i| IndividualSummary {
                    id: i.id,
                    objectives: i.objectives.clone(),
                    born: i.born,
                })
                .collect(),
            front,
            hypervolume,
        }
    }
}
