//! The algorithm trait: an optimiser makes the initial population and each next generation from the current one, using the engine's evaluator; the engine keeps ids, counts and reports.
//!
//! A new algorithm is one file beside `pde.rs` and `nsga2.rs` (its parameters and its
//! [`Algorithm`] impl) plus a variant of [`super::choice::AlgorithmConfig`].

use std::sync::atomic::{AtomicU64, Ordering};

use super::archive::ArchiveReport;
use super::novelty::{NoveltySettings, novelty};
use super::{Evaluation, EvaluationError, Genome, Individual, Problem, Sense};
use crate::model::rng::{SimRng, derive_seed, rng_from_seed};
use rayon::prelude::*;

/// An initial population of `size` genomes, each drawn by `draw(num_reals, num_bits, bounds,
/// rng)` from the run's initial stream, with the evaluation seed of its slot: the one rule every
/// algorithm's initial population follows, so that slot `k` gets the same seed whatever draws it.
pub fn random_population<P: Problem>(
    problem: &P,
    run_seed: u64,
    size: usize,
    mut draw: impl FnMut(usize, usize, (f64, f64), &mut SimRng) -> Genome,
) -> Vec<(Genome, u64)> {
    let (nr, nb, bounds) = (
        problem.num_reals(),
        problem.num_bits(),
        problem.real_bounds(),
    );
    let mut rng = rng_from_seed(derive_seed(run_seed, &[0, u64::MAX]));
    (0..size)
        .map(|slot| {
            let g = draw(nr, nb, bounds, &mut rng);
            (g, derive_seed(run_seed, &[0, slot as u64, 0]))
        })
        .collect()
}

/// A genome evaluated with a seed.
#[derive(Clone, Debug)]
pub struct Evaluated<A> {
    /// The genes.
    pub genome: Genome,
    /// The seed of the evaluation.
    pub seed: u64,
    /// What it gave.
    pub evaluation: Evaluation<A>,
    /// The behaviour it showed ([`Problem::behaviour`] of its artifact), computed once, on the
    /// evaluation's thread.
    pub behaviour: Vec<f64>,
}

/// Evaluations on the engine's thread pool, counted. Results come back in the order asked
/// for, so they never depend on the number of threads.
pub struct Evaluator<'a, P: Problem> {
    problem: &'a P,
    pool: &'a rayon::ThreadPool,
    count: AtomicU64,
    /// With novelty: its objective, its settings, and the behaviours it is measured against.
    novelty: Option<(usize, NoveltySettings, &'a [Vec<f64>])>,
}

impl<'a, P: Problem> Evaluator<'a, P> {
    /// An evaluator of `problem` on `pool`, its count at zero.
    pub fn new(problem: &'a P, pool: &'a rayon::ThreadPool) -> Self {
        Self {
            problem,
            pool,
            count: AtomicU64::new(0),
            novelty: None,
        }
    }

    /// An evaluator that scores novelty against `reference` (when the problem has novelty).
    pub fn with_novelty_reference(mut self, reference: &'a [Vec<f64>]) -> Self {
        self.novelty = self.problem.novelty().map(|(i, s)| (i, s, reference));
        self
    }

    /// The problem.
    pub fn problem(&self) -> &P {
        self.problem
    }

    /// Evaluations made so far.
    pub fn count(&self) -> u64 {
        self.count.load(Ordering::Relaxed)
    }

    /// One evaluation, counted, with its behaviour (and its novelty against the reference,
    /// when the evaluator has one).
    ///
    /// # Errors
    /// The problem's.
    pub fn evaluate(
        &self,
        genome: Genome,
        seed: u64,
    ) -> Result<Evaluated<P::Artifact>, EvaluationError> {
        self.count.fetch_add(1, Ordering::Relaxed);
        let mut evaluation = self.problem.evaluate(&genome, seed)?;
        let behaviour = self.problem.behaviour(&evaluation.artifact);
        if let Some((index, settings, reference)) = self.novelty
            && let Some(v) = evaluation.objectives.get_mut(index)
        {
            *v = novelty(&behaviour, reference, settings.k_nearest, None);
        }
        Ok(Evaluated {
            genome,
            seed,
            evaluation,
            behaviour,
        })
    }

    /// Evaluates `(genome, seed)` pairs in parallel; the results in the same order. Every
    /// pair is evaluated even when one fails (no short cut on the first failure), so the error
    /// is the first in order whatever the threads, and an ask/tell run (`super::ask_tell`)
    /// learns every evaluation a generation needs in one pass.
    ///
    /// # Errors
    /// The first failed evaluation's, in order.
    pub fn evaluate_all(
        &self,
        genomes: Vec<(Genome, u64)>,
    ) -> Result<Vec<Evaluated<P::Artifact>>, EvaluationError> {
        let results: Vec<Result<_, _>> = self.pool.install(|| {
            genomes
                .into_par_iter()
                .map(|(genome, seed)| self.evaluate(genome, seed))
                .collect()
        });
        results.into_iter().collect()
    }

    /// Runs `f` for every slot `0..n` in parallel (a slot may evaluate several times, as PDE's
    /// domination rule does); the results in slot order. Every slot runs to its end, as in
    /// [`Evaluator::evaluate_all`].
    ///
    /// # Errors
    /// The first failed slot's, in slot order.
    pub fn map_slots<T: Send>(
        &self,
        n: usize,
        f: impl Fn(usize) -> Result<T, EvaluationError> + Sync + Send,
    ) -> Result<Vec<T>, EvaluationError> {
        let results: Vec<Result<T, _>> = self
            .pool
            .install(|| (0..n).into_par_iter().map(f).collect());
        results.into_iter().collect()
    }
}

/// What the engine lends an algorithm to make one generation.
pub struct Generation<'a, P: Problem> {
    /// The run's seed: every random draw derives from it and a path.
    pub run_seed: u64,
    /// The number of the generation being made (1, 2, …; 0 is the initial population).
    pub generation: usize,
    /// The objectives' senses.
    pub senses: &'a [Sense],
    /// The current population, in its order.
    pub population: &'a [Individual<P::Artifact>],
    /// Counted evaluations.
    pub evaluator: &'a Evaluator<'a, P>,
}

/// A member of the next population: kept from the current one, or one of the new offspring.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Slot {
    /// The current population's member at this index.
    Kept(usize),
    /// The offspring at this index.
    Offspring(usize),
}

/// One generation's work: the offspring made (each gets an id, in this order) and the next
/// population as a list of slots.
pub struct Breeding<A> {
    /// Every evaluated offspring that becomes an individual, in id order.
    pub offspring: Vec<Evaluated<A>>,
    /// The next population, in order.
    pub next: Vec<Slot>,
    /// PDE: children that dominated their main parent (others: 0).
    pub children_dominating_parent: u64,
}

/// An optimiser: its initial population and its rule for the next generation. Every random
/// draw comes from streams seeded by the run's seed and a path, so that results are the same
/// for any number of threads.
pub trait Algorithm<P: Problem>: Send + Sync {
    /// The initial population's `(genome, evaluation seed)` pairs.
    fn initial_genomes(&self, problem: &P, run_seed: u64) -> Vec<(Genome, u64)>;

    /// Which of the evaluated initial genomes make the first population, in order (default:
    /// all of them; a quality-diversity algorithm keeps its archive's elites).
    fn initial_survivors(&self, _problem: &P, offspring: &[Evaluated<P::Artifact>]) -> Vec<Slot> {
        (0..offspring.len()).map(Slot::Offspring).collect()
    }

    /// The next generation from `cx.population`.
    ///
    /// # Errors
    /// A failed evaluation.
    fn breed(&self, cx: &Generation<'_, P>) -> Result<Breeding<P::Artifact>, EvaluationError>;

    /// The archive the population is, for a quality-diversity algorithm (default: none); its
    /// metrics' `evaluations` is the engine's to fill.
    fn archive(
        &self,
        _problem: &P,
        _population: &[Individual<P::Artifact>],
    ) -> Option<ArchiveReport> {
        None
    }
}
