//! A quality-diversity run's archive on disk (`archive/run<R>.json`): every elite with its cell, its descriptor, its score and its genes, loadable as controllers (for `rf-homing evaluate`, replay, a later run's start).

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::controllers::ControllerFileError;
use super::files::{WriteError, write_atomically};
use crate::experiment::archive::ArchiveSnapshot;
use crate::experiment::records::{ControllerKey, FrontController, Origin, Score};
use crate::model::brain::{BrainShapeError, NetworkKind};
use crate::model::evo::Genome;
use crate::model::evo::archive::QdMetrics;

/// The `format` tag of archive files.
pub const ARCHIVE_FORMAT: &str = "rf-homing-archive/1";

/// An elite whose genes do not make its network.
#[derive(Debug, thiserror::Error)]
#[error("elite {elite}: {source}")]
pub struct EliteError {
    /// The elite.
    pub elite: ControllerKey,
    /// Why its network cannot be built.
    #[source]
    pub source: BrainShapeError,
}

/// One elite.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EliteEntry {
    /// Its cell.
    pub cell: usize,
    /// Its behaviour descriptor, in `[0, 1]^d`.
    pub descriptor: Vec<f64>,
    /// Its run and id.
    pub controller: ControllerKey,
    /// Its score.
    pub score: Score,
    /// Its genes.
    pub genome: Genome,
}

/// An archive file's schema.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ArchiveFile {
    /// [`ARCHIVE_FORMAT`].
    pub format: String,
    /// The run.
    pub run: usize,
    /// Its seed.
    pub run_seed: u64,
    /// The generation it is the archive of.
    pub generation: usize,
    /// The kind of network the genomes encode.
    pub network: NetworkKind,
    /// Where the elites were evolved.
    pub origin: Origin,
    /// Bins per dimension of its grid (absent for a CVT).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub grid_bins: Option<Vec<usize>>,
    /// Its metrics.
    pub metrics: QdMetrics,
    /// The elites, cell by cell.
    pub elites: Vec<EliteEntry>,
}

impl ArchiveFile {
    /// The file of an archive.
    pub fn of(a: &ArchiveSnapshot) -> Self {
        let r = &a.report;
        Self {
            format: ARCHIVE_FORMAT.to_owned(),
            run: a.run,
            run_seed: a.run_seed,
            generation: a.generation,
            network: a.kind,
            origin: a.origin.clone(),
            grid_bins: r.grid_bins.clone(),
            metrics: r.metrics,
            elites: (0..a.len())
                .map(|k| EliteEntry {
                    cell: r.member_cells[k],
                    descriptor: r.descriptors[k].clone(),
                    controller: ControllerKey {
                        run: a.run,
                        id: a.ids[k],
                    },
                    score: a.scores[k],
                    genome: r.genomes[k].clone(),
                })
                .collect(),
        }
    }

    /// Every elite as a controller, in the file's order.
    ///
    /// # Errors
    /// A genome that does not decode, naming the elite.
    pub fn controllers(&self) -> Result<Vec<FrontController>, EliteError> {
        self.elites
            .iter()
            .map(|e| {
                FrontController::new(
                    e.controller,
                    self.generation,
                    self.run_seed,
                    e.score,
                    e.genome.clone(),
                    self.network,
                    self.origin.clone(),
                )
                .map_err(|source| EliteError {
                    elite: e.controller,
                    source,
                })
            })
            .collect()
    }
}

/// Writes a run's archive file.
///
/// # Errors
/// A write error naming the file.
pub fn save_archive(path: &Path, a: &ArchiveSnapshot) -> Result<(), WriteError> {
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).map_err(|source| WriteError {
            path: dir.to_owned(),
            source,
        })?;
    }
    let text = serde_json::to_string(&ArchiveFile::of(a)).map_err(|e| WriteError {
        path: path.to_owned(),
        source: std::io::Error::other(e),
    })? + "\n";
    write_atomically(path, text.as_bytes())
}

/// Whether a file is an archive file (its `format` tag is an archive's, of any version), as
/// opposed to a controller file: what `evaluate` reads it as. Unreadable files are not.
pub fn is_archive_file(path: &Path) -> bool {
    #[derive(Deserialize)]
    struct Tag {
        format: String,
    }
    crate::model::input::read_text(path, crate::model::input::MAX_INPUT_FILE_BYTES * 8)
        .ok()
        .and_then(|text| serde_json::from_str::<Tag>(&text).ok())
        .is_some_and(|t| t.format.starts_with("rf-homing-archive/"))
}

/// Reads an archive file and its elites as controllers.
///
/// # Errors
/// A [`ControllerFileError`] naming the file.
pub fn load_archive(
    path: &Path,
) -> Result<(ArchiveFile, Vec<FrontController>), ControllerFileError> {
    let invalid = |problem: String| ControllerFileError::Invalid {
        path: path.to_owned(),
        problem,
    };
    let text = crate::model::input::read_text(path, crate::model::input::MAX_INPUT_FILE_BYTES * 8)
        .map_err(|source| ControllerFileError::Io {
            path: path.to_owned(),
            source,
        })?;
    let file: ArchiveFile = serde_json::from_str(&text).map_err(|e| invalid(e.to_string()))?;
    if file.format != ARCHIVE_FORMAT {
        return Err(invalid(format!(
            "format is '{}', expected '{ARCHIVE_FORMAT}'",
            file.format
        )));
    }
    if file
        .elites
        .iter()
        .any(|e| e.genome.reals.iter().any(|w| !w.is_finite()) || !e.score.f1.is_finite())
    {
        return Err(invalid(
            "an elite's weight or score is not a finite number".to_owned(),
        ));
    }
    let controllers = file.controllers().map_err(|e| invalid(e.to_string()))?;
    Ok((file, controllers))
}
