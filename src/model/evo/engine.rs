//! The steppable evolution engine: each `step` runs one generation (the first evaluates the initial population) and yields a generation report; the algorithm breeds, the engine evaluates, numbers, counts and reports.

use std::sync::Arc;

use serde::{Deserialize, Serialize};

use super::algorithm::{Algorithm, AlgorithmConfig, Breeding, Evaluator, Generation, Slot};
use super::pareto::{hypervolume_2d, non_dominated};
use super::{Evaluation, EvaluationError, Genome, Individual, Problem, Sense};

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
        })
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
        let evaluator = Evaluator::new(&*self.problem, &self.pool);
        let breeding = match self.generation {
            None => {
                let genomes = self.algorithm.initial_genomes(&self.problem, self.seed);
                let offspring = evaluator.evaluate_all(genomes)?;
                let next = (0..offspring.len()).map(Slot::Offspring).collect();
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
        let evaluations_this_generation = evaluator.count();
        let dominating = breeding.children_dominating_parent;
        self.evaluations += evaluations_this_generation;
        self.adopt(breeding, generation)?;
        self.generation = Some(generation);
        Ok(self.report(generation, evaluations_this_generation, dominating))
    }

    /// Numbers the offspring in order and makes the next population from the slots.
    fn adopt(&mut self, breeding: Breeding<P::Artifact>, born: usize) -> Result<(), EngineError> {
        let offspring: Vec<Individual<P::Artifact>> = breeding
            .offspring
            .into_iter()
            .map(|(genome, evaluation): (Genome, Evaluation<P::Artifact>)| {
                let id = self.next_id;
                self.next_id += 1;
                Individual {
                    id,
                    genome,
                    objectives: evaluation.objectives,
                    born,
                    artifact: Arc::new(evaluation.artifact),
                }
            })
            .collect();
        self.population = breeding
            .next
            .into_iter()
            .map(|slot| {
                match slot {
                    Slot::Kept(i) => self.population.get(i),
                    Slot::Offspring(i) => offspring.get(i),
                }
                .cloned()
                .ok_or(EngineError::NoSuchMember(slot))
            })
            .collect::<Result<_, _>>()?;
        Ok(())
    }

    fn report(
        &self,
        generation: usize,
        evaluations_this_generation: u64,
        dominating: u64,
    ) -> GenerationReport<P::Artifact> {
        let objectives: Vec<Vec<f64>> = self
            .population
            .iter()
            .map(|i| i.objectives.clone())
            .collect();
        let mut front: Vec<FrontMember<P::Artifact>> = non_dominated(&objectives, &self.senses)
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
        let front_objectives: Vec<Vec<f64>> = front.iter().map(|m| m.objectives.clone()).collect();
        let hypervolume = if self.senses.len() == 2 {
            hypervolume_2d(
                &front_objectives,
                &self.problem.reference_point(),
                &self.senses,
            )
        } else {
            f64::NAN
        };
        GenerationReport {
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
