//! Reading input files within bounds: regular files only (no FIFO can block a read, no device can fill memory) and at most a stated size. Every input file of the workbench — mazes, experiment files, controllers, summaries, checkpoints — is read here.

use std::io::Read;
use std::path::Path;

/// The most bytes a maze, experiment or controller file may have (the largest valid ones are
/// a few hundred kilobytes).
pub const MAX_INPUT_FILE_BYTES: u64 = 16 * 1024 * 1024;

/// What a path that is not a regular file is, in words.
fn kind_of(file_type: std::fs::FileType) -> &'static str {
    if file_type.is_dir() {
        return "a folder";
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if file_type.is_fifo() {
            return "a FIFO";
        } else if file_type.is_socket() {
            return "a socket";
        } else if file_type.is_char_device() || file_type.is_block_device() {
            return "a device";
        }
    }
    "not a file"
}

/// Refuses a path that is not a regular file (after symbolic links), before anything opens
/// it: opening a FIFO for reading blocks until a writer comes, a device never ends.
///
/// # Errors
/// "not a regular file (a FIFO)" and the like, or the error of looking it up.
pub fn check_regular_file(path: &Path) -> std::io::Result<()> {
    let file_type = std::fs::metadata(path)?.file_type();
    if file_type.is_file() {
        Ok(())
    } else {
        Err(std::io::Error::other(format!(
            "not a regular file ({})",
            kind_of(file_type)
        )))
    }
}

/// Reads a file of at most `max_bytes`, refusing anything but a regular file before it is
/// opened.
///
/// # Errors
/// Not a regular file, larger than `max_bytes` or unreadable, in words.
pub fn read_bytes(path: &Path, max_bytes: u64) -> std::io::Result<Vec<u8>> {
    check_regular_file(path)?;
    let file = std::fs::File::open(path)?;
    // The path could have been replaced between the look and the open.
    if !file.metadata()?.is_file() {
        return Err(std::io::Error::other("not a regular file"));
    }
    let mut bytes = Vec::new();
    file.take(max_bytes + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > max_bytes {
        return Err(std::io::Error::other(format!(
            "larger than the {max_bytes} bytes an input file may have"
        )));
    }
    Ok(bytes)
}

/// Reads a maze, experiment or controller file: text of at most [`MAX_INPUT_FILE_BYTES`].
///
/// # Errors
/// As [`read_text`].
pub fn read_input(path: &Path) -> std::io::Result<String> {
    read_text(path, MAX_INPUT_FILE_BYTES)
}

/// Reads a text file of at most `max_bytes`, as [`read_bytes`].
///
/// # Errors
/// Not a regular file, larger than `max_bytes`, unreadable or not UTF-8, in words.
pub fn read_text(path: &Path, max_bytes: u64) -> std::io::Result<String> {
    String::from_utf8(read_bytes(path, max_bytes)?)
        .map_err(|_| std::io::Error::new(std::io::ErrorKind::InvalidData, "not UTF-8 text"))
}
