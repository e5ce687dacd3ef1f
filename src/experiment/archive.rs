//! The quality-diversity archive as the records carry it: each elite's cell, descriptor, score and genes (the model's [`ArchiveReport`] typed), and the controller of any elite for replay or for a file.

use std::sync::Arc;

use super::records::{ControllerKey, FrontController, Objectives, Origin, RecordError, Score};
use crate::model::brain::NetworkKind;
use crate::model::evo::archive::{ArchiveReport, QdMetrics};

/// A run's archive after a generation.
#[derive(Clone, Debug)]
pub struct ArchiveSnapshot {
    /// The run, 0-based.
    pub run: usize,
    /// Its seed.
    pub run_seed: u64,
    /// The generation.
    pub generation: usize,
    /// The algorithm and mazes the elites come from.
    pub origin: Origin,
    /// The kind of network their genomes encode.
    pub kind: NetworkKind,
    /// Each elite's id, in the archive's order (cell by cell).
    pub ids: Vec<u64>,
    /// Each elite's score, in the same order.
    pub scores: Vec<Score>,
    /// The archive as the algorithm reported it: cells, descriptors, values, metrics, genes.
    pub report: Arc<ArchiveReport>,
}

impl ArchiveSnapshot {
    /// The metrics.
    pub fn metrics(&self) -> QdMetrics {
        self.report.metrics
    }

    /// How many elites it holds.
    pub fn len(&self) -> usize {
        self.ids.len()
    }

    /// Whether it holds none.
    pub fn is_empty(&self) -> bool {
        self.ids.is_empty()
    }

    /// The elites in a cell, as indices into the archive.
    pub fn in_cell(&self, cell: usize) -> Vec<usize> {
        self.report
            .member_cells
            .iter()
            .enumerate()
            .filter(|(_, c)| **c == cell)
            .map(|(k, _)| k)
            .collect()
    }

    /// Elite `k` as a controller (for replay and for its file); `None` beyond the archive.
    ///
    /// # Errors
    /// A genome that does not decode.
    pub fn controller(&self, k: usize) -> Option<Result<FrontController, RecordError>> {
        let (id, score, genome) = (
            *self.ids.get(k)?,
            *self.scores.get(k)?,
            self.report.genomes.get(k)?.clone(),
        );
        Some(
            FrontController::new(
                ControllerKey { run: self.run, id },
                self.generation,
                self.run_seed,
                score,
                genome,
                self.kind,
                self.origin.clone(),
            )
            .map_err(|source| RecordError::Genome { id, source }),
        )
    }

    /// Every elite as a controller, in the archive's order.
    ///
    /// # Errors
    /// The first genome that does not decode.
    pub fn controllers(&self) -> Result<Vec<FrontController>, RecordError> {
        (0..self.len()).filter_map(|k| self.controller(k)).collect()
    }
}

/// The scores of an archive's elites from their objective vectors.
///
/// # Errors
/// A vector that is not a score, naming the elite.
pub fn scores(
    objectives: &Objectives,
    ids: &[u64],
    vectors: &[Vec<f64>],
) -> Result<Vec<Score>, RecordError> {
    ids.iter()
        .zip(vectors)
        .map(|(&id, v)| {
            objectives
                .score(v)
                .map_err(|source| RecordError::Score { id, source })
        })
        .collect()
}
