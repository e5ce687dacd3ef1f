//! Named mazes: the one lookup of a maze reference (a bundled name, a file, a folder of files) into the mazes an experiment or an evaluation uses.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use crate::model::maze::{Maze, MazeError};

/// A maze in use, with the name its tables and files give it.
#[derive(Clone, Debug)]
pub struct NamedMaze {
    /// The file's stem (`arena`, `o-maze`, …) or the bundled name.
    pub stem: String,
    /// The maze (time limit already overridden if the config says so).
    pub maze: Arc<Maze>,
}

/// A maze reference that names no usable mazes.
#[derive(Debug, thiserror::Error)]
pub enum MazeRefError {
    /// The maze itself does not load (its error names the file).
    #[error(transparent)]
    Maze(#[from] MazeError),
    /// A folder that cannot be listed.
    #[error("cannot read the folder {}: {source}", folder.display())]
    Folder {
        /// The folder.
        folder: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// A folder with no maze files in it.
    #[error("the folder {} holds no maze (*.json) files", .0.display())]
    EmptyFolder(PathBuf),
    /// Two mazes of one name: their trials would share table rows.
    #[error(
        "two mazes are named '{0}'; their trials would share one table row — name each maze once (or rename a file)"
    )]
    DuplicateStem(String),
}

/// Resolves a maze reference — a bundled name, or a path (relative ones against `base` when
/// given, as the config files document) — and applies a time-limit override: the one maze
/// lookup of the workbench.
///
/// # Errors
/// The maze's own error, naming its file.
pub fn resolve_maze(
    reference: &str,
    base: Option<&Path>,
    time_limit: Option<f64>,
) -> Result<NamedMaze, MazeError> {
    let (stem, mut maze) = if let Some(b) = super::bundled::maze(reference) {
        (
            reference.to_owned(),
            Maze::from_json_str(b.json, &Path::new("mazes").join(b.file))?,
        )
    } else {
        let p = Path::new(reference);
        let path = match base {
            Some(b) if p.is_relative() => b.join(p),
            _ => p.to_owned(),
        };
        let stem = path.file_stem().map_or_else(
            || reference.to_owned(),
            |s| s.to_string_lossy().into_owned(),
        );
        (stem, Maze::load(&path)?)
    };
    if let Some(t) = time_limit {
        maze.time_limit_secs = t;
    }
    Ok(NamedMaze {
        stem,
        maze: Arc::new(maze),
    })
}

/// The mazes that references name: bundled names, maze files, and folders (every `*.json` in
/// them, in natural order: `maze-2` before `maze-10`); `time_limit` overrides each maze's own.
///
/// # Errors
/// A reference that is none of these, or a maze that does not load, named.
pub fn expand_maze_refs(
    references: &[String],
    time_limit: Option<f64>,
) -> Result<Vec<NamedMaze>, MazeRefError> {
    let mut mazes = Vec::new();
    for reference in references {
        let p = Path::new(reference);
        if p.is_dir() {
            let mut files: Vec<PathBuf> = std::fs::read_dir(p)
                .map_err(|source| MazeRefError::Folder {
                    folder: p.to_owned(),
                    source,
                })?
                .filter_map(Result::ok)
                .map(|e| e.path())
                .filter(|f| f.is_file() && f.extension().is_some_and(|x| x == "json"))
                .collect();
            files.sort_by(|a, b| natural_cmp(&a.display().to_string(), &b.display().to_string()));
            if files.is_empty() {
                return Err(MazeRefError::EmptyFolder(p.to_owned()));
            }
            for f in files {
                mazes.push(resolve_maze(&f.display().to_string(), None, time_limit)?);
            }
        } else {
            mazes.push(resolve_maze(reference, None, time_limit)?);
        }
    }
    Ok(mazes)
}

/// Refuses two mazes of the same name (file stem): their trials would share table rows.
///
/// # Errors
/// [`MazeRefError::DuplicateStem`] naming the stem.
pub fn check_distinct_stems(mazes: &[NamedMaze]) -> Result<(), MazeRefError> {
    for (k, m) in mazes.iter().enumerate() {
        if mazes[..k].iter().any(|o| o.stem == m.stem) {
            return Err(MazeRefError::DuplicateStem(m.stem.clone()));
        }
    }
    Ok(())
}

/// Compares names with their runs of digits as numbers (`a-2` < `a-10`).
pub fn natural_cmp(a: &str, b: &str) -> std::cmp::Ordering {
    fn chunks(s: &str) -> Vec<(bool, &str)> {
        let mut out = Vec::new();
        let mut start = 0;
        let bytes = s.as_bytes();
        for i in 1..=bytes.len() {
            if i == bytes.len() || bytes[i].is_ascii_digit() != bytes[start].is_ascii_digit() {
                out.push((bytes[start].is_ascii_digit(), &s[start..i]));
                start = i;
            }
        }
        out
    }
    let (ca, cb) = (chunks(a), chunks(b));
    for ((da, xa), (db, xb)) in ca.iter().zip(&cb) {
        let o = if *da && *db {
            let (ta, tb) = (xa.trim_start_matches('0'), xb.trim_start_matches('0'));
            ta.len()
                .cmp(&tb.len())
                .then(ta.cmp(tb))
                .then(xa.len().cmp(&xb.len()))
        } else {
            xa.cmp(xb)
        };
        if o.is_ne() {
            return o;
        }
    }
    ca.len().cmp(&cb.len())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn maze_folders_list_in_natural_order() {
        let mut names = vec!["m-10", "m-2", "m-1", "m-02", "b", "m-19"];
        names.sort_by(|a, b| natural_cmp(a, b));
        assert_eq!(names, ["b", "m-1", "m-2", "m-02", "m-10", "m-19"]);
    }
}
