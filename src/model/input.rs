//! Reading input files within bounds: regular files only (no FIFO can block a read, no device can fill memory) and at most a stated size.

use std::io::Read;
use std::path::Path;

/// The most bytes a maze, experiment or controller file may have (the largest valid ones are
/// a few hundred kilobytes).
pub const MAX_INPUT_FILE_BYTES: u64 = 16 * 1024 * 1024;

/// Reads a text file of at most `max_bytes`.
///
/// # Errors
/// Not a regular file, larger than `max_bytes`, unreadable or not UTF-8, in words.
pub fn read_text(path: &Path, max_bytes: u64) -> std::io::Result<String> {
    let file = std::fs::File::open(path)?;
    if !file.metadata()?.is_file() {
        return Err(std::io::Error::other("not a regular file"));
    }
    let mut text = String::new();
    file.take(max_bytes + 1).read_to_string(&mut text)?;
    if text.len() as u64 > max_bytes {
        return Err(std::io::Error::other(format!(
            "larger than the {max_bytes} bytes an input file may have"
        )));
    }
    Ok(text)
}
