//! The steppable evolution engine: each `step` runs one generation (the first evaluates the initial population) and yields a generation report.

use std::sync::Arc;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::pareto::{hypervolume_2d, non_dominated};
use super::{Genome, Individual, Problem, Sense, dominates, nsga2, pde};
use crate::rng::{derive_seed, rng_from_seed};

/// Which algorithm, with its parameters.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "algorithm", rename_all = "lowercase")]
pub enum AlgorithmConfig {
    /// Pareto-frontier Differential Evolution (the paper's).
    Pde(pde::PdeParams),
    /// NSGA-II.
    Nsga2(nsga2::Nsga2Params),
}

impl AlgorithmConfig {
    /// Short name: `pde` or `nsga2`.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Pde(_) => "pde",
            Self::Nsga2(_) => "nsga2",
        }
    }

    /// The population size.
    pub fn population(&self) -> usize {
        match self {
            Self::Pde(p) => p.population,
            Self::Nsga2(p) => p.population,
        }
    }

    /// Problems with the parameters, in words.
    pub fn problems(&self) -> Vec<String> {
        match self {
            Self::Pde(p) => p.problems(),
            Self::Nsga2(p) => p.problems(),
        }
    }
}

/// The engine could not be built.
#[derive(Debug, thiserror::Error)]
pub enum EngineError {
    /// Bad parameters.
    #[error("invalid algorithm parameters: {0}")]
    Params(String),
    /// The thread pool could not start.
    #[error("cannot start the evaluation threads: {0}")]
    Threads(#[from] rayon::ThreadPoolBuildError),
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
    algorithm: AlgorithmConfig,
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
            algorithm,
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
    pub fn step(&mut self) -> GenerationReport<P::Artifact> {
        let generation = self.generation.map_or(0, |g| g + 1);
        let before = self.evaluations;
        let dominating = match (self.generation, self.algorithm.clone()) {
            (None, _) => {
                self.initialise();
                0
            }
            (Some(_), AlgorithmConfig::Pde(p)) => self.pde_generation(&p, generation),
            (Some(_), AlgorithmConfig::Nsga2(p)) => {
                self.nsga2_generation(&p, generation);
                0
            }
        };
        self.generation = Some(generation);
        self.report(generation, self.evaluations - before, dominating)
    }

    fn evaluate_batch(
        &self,
        genomes: Vec<(Genome, u64)>,
    ) -> Vec<(Genome, super::Evaluation<P::Artifact>)> {
        let problem = &*self.problem;
        self.pool.install(|| {
            genomes
                .into_par_iter()
                .map(|(g, seed)| {
                    let e = problem.evaluate(&g, seed);
                    (g, e)
                })
                .collect()
        })
    }

    fn adopt(
        &mut self,
        genome: Genome,
        evaluation: super::Evaluation<P::Artifact>,
        born: usize,
    ) -> Individual<P::Artifact> {
        let id = self.next_id;
        self.next_id += 1;
        Individual {
            id,
            genome,
            objectives: evaluation.objectives,
            born,
            artifact: Arc::new(evaluation.artifact),
        }
    }

    fn initialise(&mut self) {
        let n = self.algorithm.population();
        let (nr, nb, bounds) = (
            self.problem.num_reals(),
            self.problem.num_bits(),
            self.problem.real_bounds(),
        );
        let mut rng = rng_from_seed(derive_seed(self.seed, &[0, u64::MAX]));
        let genomes: Vec<(Genome, u64)> = (0..n)
            .map(|slot| {
                let g = match &self.algorithm {
                    AlgorithmConfig::Pde(p) => pde::initial_genome(p, nr, nb, bounds, &mut rng),
                    AlgorithmConfig::Nsga2(_) => nsga2::initial_genome(nr, nb, bounds, &mut rng),
                };
                (g, derive_seed(self.seed, &[0, slot as u64, 0]))
            })
            .collect();
        let evaluated = self.evaluate_batch(genomes);
        self.evaluations += evaluated.len() as u64;
        self.population = evaluated
            .into_iter()
            .map(|(g, e)| self.adopt(g, e, 0))
            .collect();
    }

    fn pde_generation(&mut self, params: &pde::PdeParams, generation: usize) -> u64 {
        let objectives: Vec<Vec<f64>> = self
            .population
            .iter()
            .map(|i| i.objectives.clone())
            .collect();
        let keep = pde::select_survivors(
            &objectives,
            &self.senses,
            params.min_survivors,
            params.survivor_cap(),
        );
        let survivors: Vec<Individual<P::Artifact>> =
            keep.iter().map(|&i| self.population[i].clone()).collect();
        let needed = params.population.saturating_sub(survivors.len());
        let problem = &*self.problem;
        let senses = &self.senses;
        let bounds = problem.real_bounds();
        let seed = self.seed;
        let g = generation as u64;
        let children: Vec<(Genome, super::Evaluation<P::Artifact>, u64, bool)> =
            self.pool.install(|| {
                (0..needed)
                    .into_par_iter()
                    .map(|slot| {
                        let mut rng = rng_from_seed(derive_seed(seed, &[g, slot as u64, u64::MAX]));
                        let mut attempt = 0u64;
                        loop {
                            let [a, b, c] = pde::pick_parents(survivors.len(), &mut rng);
                            let child = pde::make_child(
                                params,
                                &survivors[a].genome,
                                &survivors[b].genome,
                                &survivors[c].genome,
                                bounds,
                                &mut rng,
                            );
                            let eval = problem
                                .evaluate(&child, derive_seed(seed, &[g, slot as u64, attempt]));
                            attempt += 1;
                            let wins =
                                dominates(&eval.objectives, &survivors[a].objectives, senses);
                            if wins || attempt >= u64::from(params.max_child_attempts) {
                                return (child, eval, attempt, wins);
                            }
                        }
                    })
                    .collect()
            });
        let mut dominating = 0;
        let mut next = survivors;
        for (genome, eval, attempts, wins) in children {
            self.evaluations += attempts;
            dominating += u64::from(wins);
            let ind = self.adopt(genome, eval, generation);
            next.push(ind);
        }
        self.population = next;
        dominating
    }

    fn nsga2_generation(&mut self, params: &nsga2::Nsga2Params, generation: usize) {
        let objectives: Vec<Vec<f64>> = self
            .population
            .iter()
            .map(|i| i.objectives.clone())
            .collect();
        let (rank, crowd) = nsga2::rank_and_crowding(&objectives, &self.senses);
        let n = self.population.len();
        let bounds = self.problem.real_bounds();
        let g = generation as u64;
        let mut rng = rng_from_seed(derive_seed(self.seed, &[g, u64::MAX]));
        let mut offspring: Vec<(Genome, u64)> = Vec::with_capacity(params.population);
        while offspring.len() < params.population {
            let mut pick = || {
                let a = rand::RngExt::random_range(&mut rng, 0..n);
                let b = rand::RngExt::random_range(&mut rng, 0..n);
                nsga2::tournament(a, b, &rank, &crowd)
            };
            let (p1, p2) = (pick(), pick());
            let children = nsga2::make_children(
                params,
                &self.population[p1].genome,
                &self.population[p2].genome,
                bounds,
                &mut rng,
            );
            for c in children {
                if offspring.len() < params.population {
                    let slot = offspring.len() as u64;
                    offspring.push((c, derive_seed(self.seed, &[g, slot, 0])));
                }
            }
        }
        let evaluated = self.evaluate_batch(offspring);
        self.evaluations += evaluated.len() as u64;
        let mut merged = std::mem::take(&mut self.population);
        for (genome, e) in evaluated {
            let ind = self.adopt(genome, e, generation);
            merged.push(ind);
        }
        let objectives: Vec<Vec<f64>> = merged.iter().map(|i| i.objectives.clone()).collect();
        let mut chosen = nsga2::select(&objectives, &self.senses, params.population);
        chosen.sort_unstable();
        self.population = chosen.into_iter().map(|i| merged[i].clone()).collect();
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
