//! What MAP-Elites and MOME share: their settings, the tessellation made on first use from the problem's behaviour dimensions, and the report of an archive.

use std::sync::{Arc, OnceLock};

use super::super::archive::ArchiveReport;
use super::super::{Individual, Problem};
use super::metrics::archive_metrics;
use super::{QdSetup, Tessellation};

/// A QD algorithm's settings and its tessellation.
#[derive(Debug)]
pub(super) struct QdCore {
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
