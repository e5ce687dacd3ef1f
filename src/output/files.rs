//! Writing files so that a reader never sees half of one and a crash leaves nothing half-written under a final name: unique temporary siblings, fsync, rename; append-only logs that roll back a failed write; and the lock that keeps two experiments out of one folder.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// A file that could not be written, naming it.
#[derive(Debug, thiserror::Error)]
#[error("cannot write '{path}': {source}")]
pub struct WriteError {
    /// The file.
    pub path: PathBuf,
    /// Why.
    pub source: std::io::Error,
}

/// Temporary files made by this process, numbered so that no two writers share one.
static TEMP_COUNTER: AtomicU64 = AtomicU64::new(0);

/// Writes `bytes` to `path` through a unique temporary sibling (`.<name>.<pid>-<n>.tmp`), synced
/// to disk and renamed over `path`, the folder synced after; on any failure the temporary file
/// is removed and `path` is left as it was.
///
/// # Errors
/// A [`WriteError`] naming the file.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> Result<(), WriteError> {
    let fail = |source| WriteError {
        path: path.to_owned(),
        source,
    };
    let name = path
        .file_name()
        .map_or_else(|| "file".into(), |n| n.to_string_lossy().into_owned());
    let tmp = path.with_file_name(temporary_name(
        &name,
        std::process::id(),
        TEMP_COUNTER.fetch_add(1, Ordering::Relaxed),
    ));
    let written = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if let Err(e) = written {
        let _ = std::fs::remove_file(&tmp);
        return Err(fail(e));
    }
    sync_folder(path.parent()).map_err(fail)
}

/// The name of a temporary sibling of the file `name`: `.<name>.<pid>-<n>.tmp`.
fn temporary_name(name: &str, pid: u32, n: u64) -> String {
    format!(".{name}.{pid}-{n}.tmp")
}

/// Whether a file name is that of a temporary file of [`write_atomically`].
fn is_temporary(name: &str) -> bool {
    let digits = |s: &str| !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit());
    name.strip_prefix('.')
        .and_then(|n| n.strip_suffix(".tmp"))
        .and_then(|n| n.rsplit_once('.'))
        .and_then(|(_, tag)| tag.split_once('-'))
        .is_some_and(|(pid, n)| digits(pid) && digits(n))
}

/// Removes the temporary files that processes killed in the middle of a write (`kill -9`, a
/// power cut) left anywhere in a results folder; only the folder's lock holder may call it.
///
/// # Errors
/// The first one that could not be removed, named.
pub fn remove_temporaries(folder: &Path) -> Result<(), WriteError> {
    visit_files(folder, |_, entry| {
        if is_temporary(&entry.file_name().to_string_lossy()) {
            let path = entry.path();
            std::fs::remove_file(&path).map_err(|source| WriteError { path, source })?;
        }
        Ok(())
    })
}

/// Calls `visit(dir, entry)` for every plain file below `folder`, depth first, without
/// following symbolic links; folders that cannot be read are passed over.
///
/// # Errors
/// The first error of `visit`, which ends the walk.
fn visit_files<E>(
    folder: &Path,
    mut visit: impl FnMut(&Path, &std::fs::DirEntry) -> Result<(), E>,
) -> Result<(), E> {
    let mut stack = vec![folder.to_owned()];
    while let Some(dir) = stack.pop() {
        let Ok(entries) = std::fs::read_dir(&dir) else {
            continue;
        };
        for entry in entries.flatten() {
            let Ok(kind) = entry.file_type() else {
                continue;
            };
            if kind.is_dir() {
                stack.push(entry.path());
            } else if kind.is_file() {
                visit(&dir, &entry)?;
            }
        }
    }
    Ok(())
}

/// Writes a maze file in the bundled mazes' layout ([`crate::model::maze::json`]), atomically.
///
/// # Errors
/// A [`WriteError`] naming the file.
pub fn save_maze(path: &Path, maze: &crate::model::maze::Maze) -> Result<(), WriteError> {
    let bytes = crate::model::maze::json::to_json(maze).map_err(|e| WriteError {
        path: path.to_owned(),
        source: std::io::Error::other(e),
    })?;
    write_atomically(path, &bytes)
}

/// Syncs a folder's entries (a rename is durable once its folder is).
fn sync_folder(folder: Option<&Path>) -> std::io::Result<()> {
    let folder = match folder {
        Some(f) if !f.as_os_str().is_empty() => f,
        _ => Path::new("."),
    };
    match std::fs::File::open(folder) {
        Ok(f) => f.sync_all().or_else(|e| {
            // Some file systems cannot sync a folder; the data itself is synced.
            if e.kind() == std::io::ErrorKind::InvalidInput {
                Ok(())
            } else {
                Err(e)
            }
        }),
        Err(e) => Err(e),
    }
}

/// An append-only file (a log, `history.csv` while it grows): each append is whole or not at
/// all — a failed write is cut back to the last complete append.
pub struct AppendFile {
    path: PathBuf,
    file: std::fs::File,
    len: u64,
}

impl AppendFile {
    /// Opens `path` for appending, creating it if needed.
    ///
    /// # Errors
    /// A [`WriteError`] naming the file.
    pub fn open(path: &Path) -> Result<Self, WriteError> {
        let fail = |source| WriteError {
            path: path.to_owned(),
            source,
        };
        let file = std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(path)
            .map_err(fail)?;
        let len = file.metadata().map_err(fail)?.len();
        Ok(Self {
            path: path.to_owned(),
            file,
            len,
        })
    }

    /// Appends `bytes` (synced to disk when `durable`); on failure the file is cut back to
    /// what it was.
    ///
    /// # Errors
    /// A [`WriteError`] naming the file.
    pub fn append(&mut self, bytes: &[u8], durable: bool) -> Result<(), WriteError> {
        let result = (|| {
            self.file.write_all(bytes)?;
            self.file.flush()?;
            if durable {
                self.file.sync_data()?;
            }
            Ok(())
        })();
        match result {
            Ok(()) => {
                self.len += bytes.len() as u64;
                Ok(())
            }
            Err(source) => {
                let _ = self.file.set_len(self.len);
                Err(WriteError {
                    path: self.path.clone(),
                    source,
                })
            }
        }
    }
}

/// The name of the lock file in a results folder.
pub const LOCK_FILE: &str = ".rf-homing.lock";

/// An exclusive lock on a results folder, held while it lives (the operating system releases
/// it when the process ends, however it ends).
#[derive(Debug)]
pub struct FolderLock {
    _file: std::fs::File,
}

/// A folder that could not be locked.
#[derive(Debug, thiserror::Error)]
pub enum LockError {
    /// Another process holds it.
    #[error(
        "results folder '{folder}' is in use by another rf-homing process{}: wait for it, or choose another --out",
        .holder.as_ref().map_or_else(String::new, |p| format!(" (pid {p})"))
    )]
    Busy {
        /// The folder.
        folder: PathBuf,
        /// The pid written by the holder, if readable.
        holder: Option<String>,
    },
    /// The lock file could not be made.
    #[error("cannot lock results folder '{folder}': {source}")]
    Io {
        /// The folder.
        folder: PathBuf,
        /// Why.
        source: std::io::Error,
    },
}

impl FolderLock {
    /// Locks `folder` (which must exist) or says who holds it.
    ///
    /// # Errors
    /// A [`LockError`].
    pub fn acquire(folder: &Path) -> Result<Self, LockError> {
        let mut file = Self::try_lock(folder, true)?;
        let io = |source| LockError::Io {
            folder: folder.to_owned(),
            source,
        };
        file.set_len(0).map_err(io)?;
        write!(file, "{}", std::process::id()).map_err(io)?;
        Ok(Self { _file: file })
    }

    /// Locks every folder below `folder` that has a lock file (not `folder`'s own) — results
    /// folders inside it — so that nothing clears a folder while an experiment writes inside
    /// it; held while the returned locks live. Symbolic links are not followed.
    ///
    /// # Errors
    /// [`LockError::Busy`] naming the first folder in use below, or a lock file that cannot be
    /// opened.
    pub fn acquire_below(folder: &Path) -> Result<Vec<Self>, LockError> {
        let mut held = Vec::new();
        visit_files(folder, |dir, entry| {
            if dir != folder && entry.file_name() == LOCK_FILE {
                held.push(Self {
                    _file: Self::try_lock(dir, false)?,
                });
            }
            Ok(())
        })?;
        Ok(held)
    }

    /// Opens `folder`'s lock file (creating it if `create`) and takes its lock.
    fn try_lock(folder: &Path, create: bool) -> Result<std::fs::File, LockError> {
        let path = folder.join(LOCK_FILE);
        let io = |source| LockError::Io {
            folder: folder.to_owned(),
            source,
        };
        let file = std::fs::OpenOptions::new()
            .create(create)
            .truncate(false)
            .read(true)
            .write(true)
            .open(&path)
            .map_err(io)?;
        match file.try_lock() {
            Ok(()) => Ok(file),
            Err(std::fs::TryLockError::WouldBlock) => {
                let holder = crate::model::input::read_text(&path, 64)
                    .ok()
                    .map(|s| s.trim().to_owned())
                    .filter(|s| !s.is_empty());
                Err(LockError::Busy {
                    folder: folder.to_owned(),
                    holder,
                })
            }
            Err(std::fs::TryLockError::Error(e)) => Err(io(e)),
        }
    }
}

/// Whether a folder holds anything besides its lock file.
pub fn holds_files(folder: &Path) -> bool {
    std::fs::read_dir(folder)
        .is_ok_and(|mut entries| entries.any(|e| e.is_ok_and(|e| e.file_name() != LOCK_FILE)))
}

/// Empties a folder, keeping its lock file.
///
/// # Errors
/// The first entry that could not be removed, named.
pub fn clear_folder(folder: &Path) -> Result<(), WriteError> {
    let fail = |path: PathBuf| move |source| WriteError { path, source };
    for entry in std::fs::read_dir(folder).map_err(fail(folder.to_owned()))? {
        let entry = entry.map_err(fail(folder.to_owned()))?;
        if entry.file_name() == LOCK_FILE {
            continue;
        }
        let path = entry.path();
        let removed = if entry.file_type().is_ok_and(|t| t.is_dir()) {
            std::fs::remove_dir_all(&path)
        } else {
            std::fs::remove_file(&path)
        };
        removed.map_err(fail(path))?;
    }
    Ok(())
}
