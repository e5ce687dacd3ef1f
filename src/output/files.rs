//! Writing files so that a reader never sees half of one: through a temporary sibling and a rename.

use std::path::Path;

/// A file that could not be written, naming it.
#[derive(Debug, thiserror::Error)]
#[error("cannot write '{path}': {source}")]
pub struct WriteError {
    /// The file.
    pub path: std::path::PathBuf,
    /// Why.
    pub source: std::io::Error,
}

/// Writes `bytes` to `path` through a temporary sibling renamed over it.
///
/// # Errors
/// A [`WriteError`] naming the file.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> Result<(), WriteError> {
    let tmp = path.with_extension("tmp");
    let fail = |source| WriteError {
        path: path.to_owned(),
        source,
    };
    std::fs::write(&tmp, bytes).map_err(fail)?;
    std::fs::rename(&tmp, path).map_err(fail)
}
