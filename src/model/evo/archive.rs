//! What a quality-diversity archive reports each generation: the cell of every elite, its descriptor, the cells' values and the field's QD metrics — coverage, QD-score with its offset, the best fitness, and for multi-objective archives the MOQD-score (the sum of the cells' hypervolumes) and the global front's hypervolume.

use serde::{Deserialize, Serialize};

/// The field's metrics of an archive (QDax's `default_qd_metrics` and `default_moqd_metrics`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct QdMetrics {
    /// Evaluations made so far in the run.
    pub evaluations: u64,
    /// Cells in the archive.
    pub cells: usize,
    /// Cells holding at least one elite.
    pub filled_cells: usize,
    /// `100 × filled / cells`.
    pub coverage_pct: f64,
    /// Σ over filled cells of (the cell's best fitness + `qd_offset`).
    pub qd_score: f64,
    /// The offset added to each filled cell's fitness (Kheperax's example: 0.5), so that the
    /// score grows with coverage whatever the fitness' sign.
    pub qd_offset: f64,
    /// The best fitness in the archive (the first objective, in its own sense).
    pub max_fitness: f64,
    /// Multi-objective archives: Σ over cells of the hypervolume of the cell's front.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub moqd_score: Option<f64>,
    /// Multi-objective archives: the hypervolume of the non-dominated set of every elite.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub global_hypervolume: Option<f64>,
}

/// An archive as one generation leaves it.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ArchiveReport {
    /// How the descriptor space is cut, for drawing: bins per dimension of a grid, or none
    /// for a CVT (then [`Self::centres`] place the cells).
    pub grid_bins: Option<Vec<usize>>,
    /// Each cell's centre in descriptor space (`[0, 1]^d`), shared by every report of the
    /// archive.
    pub centres: std::sync::Arc<Vec<Vec<f64>>>,
    /// The cell of each member of the population, in the population's order.
    pub member_cells: Vec<usize>,
    /// Each member's descriptor, in the population's order.
    pub descriptors: Vec<Vec<f64>>,
    /// Each filled cell's value: its best fitness (MAP-Elites) or its front's hypervolume
    /// (MOME), by cell; `None` for an empty cell.
    pub cell_values: Vec<Option<f64>>,
    /// The metrics.
    pub metrics: QdMetrics,
    /// Each member's genes, in the population's order (the engine's to fill).
    pub genomes: Vec<super::Genome>,
}
