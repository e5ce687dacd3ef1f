//! The report's PNG figures (placeholder until the renderer lands).

use std::path::Path;

use crate::config::Experiment;
use crate::experiment::Outcome;

/// Writes every figure into `dir`; returns `(file, caption)` pairs.
///
/// # Errors
/// I/O errors.
pub fn write_all(
    _dir: &Path,
    _experiment: &Experiment,
    _outcome: &Outcome,
) -> anyhow::Result<Vec<(String, String)>> {
    Ok(Vec::new())
}
