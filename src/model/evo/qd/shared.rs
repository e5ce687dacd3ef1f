//! What MAP-Elites and MOME share: their settings, the tessellation made on first use from the problem's behaviour dimensions, the report of an archive, and the one [`Algorithm`] implementation over the rule that tells them apart.

use std::sync::{Arc, OnceLock};

use super::super::algorithm::{Algorithm, Breeding, Evaluated, Generation, Slot};
use super::super::archive::ArchiveReport;
use super::super::{EvaluationError, Genome, Individual, Problem};
use super::metrics::archive_metrics;
use super::{QdSetup, Tessellation, initial_genomes};

/// An archive after a batch of candidates was inserted into it.
#[derive(Debug, PartialEq)]
pub struct Inserted {
    /// Its elites, cell by cell (a MOME cell's front in its order).
    pub next: Vec<Slot>,
    /// How many of the batch entered it.
    pub entered: u64,
}

impl Inserted {
    /// A generation's breeding: its offspring and this archive, the children that entered it
    /// counted as `children_dominating_parent`.
    pub fn breeding<A>(self, offspring: Vec<Evaluated<A>>) -> Breeding<A> {
        Breeding {
            offspring,
            next: self.next,
            children_dominating_parent: self.entered,
        }
    }
}

/// What tells MAP-Elites and MOME apart, how a cell keeps its elites: each implements this,
/// and the [`Algorithm`] they share (random initial genomes, the archive's report) comes from
/// it.
pub trait CellRule: Send + Sync {
    /// Each cell keeps a Pareto front (MOME), not one elite (MAP-Elites).
    const FRONTS: bool;

    /// The settings and the tessellation.
    fn core(&self) -> &QdCore;

    /// The first archive, over the cells of `t`: the evaluated initial genomes inserted into
    /// empty cells.
    fn first_archive<P: Problem>(
        &self,
        t: &Tessellation,
        problem: &P,
        offspring: &[Evaluated<P::Artifact>],
    ) -> Vec<Slot>;

    /// One generation over the cells of `t`: children of the archive's elites, inserted into
    /// it.
    ///
    /// # Errors
    /// A failed evaluation.
    fn next_archive<P: Problem>(
        &self,
        t: &Tessellation,
        cx: &Generation<'_, P>,
    ) -> Result<Breeding<P::Artifact>, EvaluationError>;
}

impl<P: Problem, R: CellRule> Algorithm<P> for R {
    fn initial_genomes(&self, problem: &P, run_seed: u64) -> Vec<(Genome, u64)> {
        initial_genomes(&self.core().setup.params, problem, run_seed)
    }

    fn initial_survivors(&self, problem: &P, offspring: &[Evaluated<P::Artifact>]) -> Vec<Slot> {
        let t = self.core().tessellation(problem.behaviour_dims());
        self.first_archive(t, problem, offspring)
    }

    fn breed(&self, cx: &Generation<'_, P>) -> Result<Breeding<P::Artifact>, EvaluationError> {
        let t = self
            .core()
            .tessellation(cx.evaluator.problem().behaviour_dims());
        self.next_archive(t, cx)
    }

    fn archive(
        &self,
        problem: &P,
        population: &[Individual<P::Artifact>],
    ) -> Option<ArchiveReport> {
        Some(self.core().report(problem, population, R::FRONTS))
    }
}

/// A QD algorithm's settings and its tessellation.
#[derive(Debug)]
pub struct QdCore {
    /// The settings, with the variation resolved.
    pub setup: QdSetup,
    /// Made on first use, from the problem's behaviour dimensions.
    tessellation: OnceLock<Tessellation>,
    /// Its cells' centres, made with it.
    centres: OnceLock<Arc<Vec<Vec<f64>>>>,
}

impl QdCore {
    /// These settings, the tessellation not made yet.
    pub fn new(setup: QdSetup) -> Self {
        Self {
            setup,
            tessellation: OnceLock::new(),
            centres: OnceLock::new(),
        }
    }

    /// The tessellation of a descriptor space of `dims` dimensions (made on the first call).
    pub fn tessellation(&self, dims: usize) -> &Tessellation {
        self.tessellation
            .get_or_init(|| Tessellation::new(&self.setup.params.archive, dims))
    }

    /// The report of the archive `population` holds (`fronts`: each cell holds a front, MOME).
    pub fn report<P: Problem>(
        &self,
        problem: &P,
        population: &[Individual<P::Artifact>],
        fronts: bool,
    ) -> ArchiveReport {
        let t = self.tessellation(problem.behaviour_dims());
        let centres = self
            .centres
            .get_or_init(|| Arc::new((0..t.cells()).map(|c| t.centre(c)).collect()));
        report(
            t,
            centres,
            problem,
            population,
            self.setup.params.qd_offset,
            fronts,
        )
    }
}

/// An archive's report: its elites' cells and descriptors and its metrics (`fronts`: each
/// cell holds a front, MOME).
fn report<P: Problem>(
    t: &Tessellation,
    centres: &Arc<Vec<Vec<f64>>>,
    problem: &P,
    population: &[Individual<P::Artifact>],
    qd_offset: f64,
    fronts: bool,
) -> ArchiveReport {
    let descriptors: Vec<Vec<f64>> = population.iter().map(|i| i.behaviour.clone()).collect();
    let member_cells: Vec<usize> = descriptors.iter().map(|d| t.cell(d)).collect();
    let k = problem.reported_objectives();
    let senses = problem.senses();
    let objectives: Vec<Vec<f64>> = population
        .iter()
        .map(|i| i.objectives[..k.min(i.objectives.len())].to_vec())
        .collect();
    let reference = problem.reference_point();
    let (metrics, cell_values) = archive_metrics(
        t.cells(),
        &member_cells,
        &objectives,
        &senses[..k.min(senses.len())],
        &reference[..k.min(reference.len())],
        qd_offset,
        fronts,
    );
    ArchiveReport {
        grid_bins: match t {
            Tessellation::Grid { bins } => Some(bins.clone()),
            Tessellation::Cvt { .. } => None,
        },
        centres: centres.clone(),
        member_cells,
        descriptors,
        cell_values,
        metrics,
        genomes: Vec::new(),
    }
}
