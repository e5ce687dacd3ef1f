//! Results on disk: `summary.json` (its schema is in the README), every front controller as a replayable JSON file, and the per-generation history as CSV; and reading them back.

use std::path::{Path, PathBuf};

use serde::Deserialize;

use super::archive_file::save_archive;
use super::controllers::{ControllerFileError, load_controller, save_controller};
use super::files::{AppendFile, write_atomically};
use super::summary::{FrontEntry, SUMMARY_FORMAT, Summary, archive_file, controller_file};
use crate::experiment::generation::{FrontPoint, HistoryRow};
use crate::experiment::records::{ControllerKey, FrontController};
use crate::experiment::runner::{Event, Outcome};
use crate::model::evo::archive::QdMetrics;

/// Writes the history as generations come, and everything else at the end.
pub struct ResultsWriter {
    dir: PathBuf,
    history: AppendFile,
    rows: Vec<HistoryRow>,
    /// The experiment is a quality-diversity one (its history has the archive's columns).
    format: HistoryFormat,
}

/// The header of `history.csv`.
pub const HISTORY_HEADER: &str = "run,generation,evaluations,evaluations_this_generation,children_dominating_parent,best_f1,front_size,hypervolume,front";

/// The header of a quality-diversity experiment's `history.csv`: the archive's metrics before
/// the front.
pub const HISTORY_QD_HEADER: &str = "run,generation,evaluations,evaluations_this_generation,children_dominating_parent,best_f1,front_size,hypervolume,coverage_pct,qd_score,max_fitness,moqd_score,global_hypervolume,front";

/// How an experiment's `history.csv` is written: its columns and its fitness' digits.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct HistoryFormat {
    /// The archive's columns (a quality-diversity experiment).
    pub qd: bool,
    /// A fitness below 0.1 in magnitude in exponent form (Kheperax's, minus a sum of squared
    /// actions, lives near zero); the paper's task keeps its fixed decimals.
    pub small_fitness_in_exponent_form: bool,
}

impl HistoryFormat {
    /// The format of an experiment's history.
    pub fn of(config: &crate::experiment::config::ExperimentConfig) -> Self {
        Self {
            qd: config.algorithm.is_qd(),
            small_fitness_in_exponent_form: !config.task.is_homing(),
        }
    }
}

/// `history.csv`'s whole text: the header and the rows by run, then generation.
fn history_text(rows: &[HistoryRow], format: HistoryFormat) -> String {
    let qd = format.qd;
    let mut rows: Vec<&HistoryRow> = rows.iter().collect();
    rows.sort_by_key(|r| (r.run, r.generation));
    let mut text = format!(
        "{}\n",
        if qd {
            HISTORY_QD_HEADER
        } else {
            HISTORY_HEADER
        }
    );
    for r in rows {
        text.push_str(&history_line(r, format));
        text.push('\n');
    }
    text
}

impl ResultsWriter {
    /// Creates the folder and starts `history.csv` in `format`.
    ///
    /// # Errors
    /// I/O errors, naming the path.
    pub fn create(dir: &Path, format: HistoryFormat) -> anyhow::Result<Self> {
        Self::with_history(dir, Vec::new(), format)
    }

    /// Goes on writing a folder being resumed: `history.csv` is written again from `rows`
    /// (the checkpoints' history), and new rows are appended.
    ///
    /// # Errors
    /// I/O errors, naming the path.
    pub fn resume(
        dir: &Path,
        rows: Vec<HistoryRow>,
        format: HistoryFormat,
    ) -> anyhow::Result<Self> {
        Self::with_history(dir, rows, format)
    }

    fn with_history(
        dir: &Path,
        rows: Vec<HistoryRow>,
        format: HistoryFormat,
    ) -> anyhow::Result<Self> {
        std::fs::create_dir_all(dir.join("controllers")).map_err(|e| {
            anyhow::anyhow!("cannot create the results folder '{}': {e}", dir.display())
        })?;
        let path = dir.join("history.csv");
        write_atomically(&path, history_text(&rows, format).as_bytes())?;
        Ok(Self {
            dir: dir.to_owned(),
            history: AppendFile::open(&path)?,
            rows,
            format,
        })
    }

    /// The results folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// The history so far (the rows of `history.csv`, in the order they came).
    pub fn history(&self) -> &[HistoryRow] {
        &self.rows
    }

    /// Records one event (generations go to `history.csv` at once).
    ///
    /// # Errors
    /// I/O errors, naming the file.
    pub fn on_event(&mut self, event: &Event) -> anyhow::Result<()> {
        if let Event::Generation(g) = event {
            let row = g.history_row();
            self.history.append(
                format!("{}\n", history_line(&row, self.format)).as_bytes(),
                false,
            )?;
            self.rows.push(row);
        }
        Ok(())
    }

    /// Writes the controllers and `history.csv` again in order (by run, then generation,
    /// whatever the order the runs' generations came in), each through a temporary file
    /// renamed; a controller file of no front (the fronts of an interrupted run, before it
    /// was resumed) is removed. `summary.json` comes last, with [`write_summary`], once
    /// everything else is on disk: a folder with a summary is complete.
    ///
    /// # Errors
    /// I/O errors, naming the file.
    pub fn finish(self, outcome: &Outcome) -> anyhow::Result<()> {
        let mut kept = std::collections::BTreeSet::new();
        for c in outcome.runs.iter().flat_map(|r| &r.front) {
            let path = self.dir.join(controller_file(c.key));
            save_controller(&path, c)?;
            kept.insert(path);
        }
        let folder = self.dir.join("controllers");
        for entry in std::fs::read_dir(&folder)
            .map_err(|e| anyhow::anyhow!("cannot read '{}': {e}", folder.display()))?
            .flatten()
        {
            let path = entry.path();
            if entry.file_type().is_ok_and(|t| t.is_file())
                && path.extension().is_some_and(|x| x == "json")
                && !kept.contains(&path)
            {
                std::fs::remove_file(&path)
                    .map_err(|e| anyhow::anyhow!("cannot remove '{}': {e}", path.display()))?;
            }
        }
        for r in &outcome.runs {
            if let Some(a) = &r.archive {
                save_archive(&self.dir.join(archive_file(r.run)), a)?;
            }
        }
        write_atomically(
            &self.dir.join("history.csv"),
            history_text(&self.rows, self.format).as_bytes(),
        )?;
        Ok(())
    }
}

/// Writes `summary.json` (through a temporary file renamed).
///
/// # Errors
/// I/O errors, naming the file.
pub fn write_summary(dir: &Path, summary: &Summary) -> anyhow::Result<()> {
    write_atomically(
        &dir.join("summary.json"),
        (serde_json::to_string_pretty(summary)? + "\n").as_bytes(),
    )?;
    Ok(())
}

/// A fitness in `history.csv`: `decimals` after the point, or with `exponent` four
/// significant digits in exponent form below 0.1 in magnitude (where Kheperax's fitness lives
/// and would read 0.000).
fn fitness_text(v: f64, decimals: usize, exponent: bool) -> String {
    if exponent && v != 0.0 && v.abs() < 0.1 {
        format!("{v:.3e}")
    } else {
        format!("{v:.decimals$}")
    }
}

/// One line of `history.csv` in `format` (with the archive's columns when the row has them).
pub fn history_line(row: &HistoryRow, format: HistoryFormat) -> String {
    let e = format.small_fitness_in_exponent_form;
    let front = row
        .front
        .iter()
        .map(|p| format!("{}:{}", p.hidden_neurons, fitness_text(p.f1, 3, e)))
        .collect::<Vec<_>>()
        .join(";");
    let qd = row.qd.map_or_else(String::new, |q| {
        let opt = |v: Option<f64>| v.map_or_else(String::new, |v| format!("{v:.6}"));
        format!(
            "{:.4},{:.6},{},{},{},",
            q.coverage_pct,
            q.qd_score,
            fitness_text(q.max_fitness, 6, e),
            opt(q.moqd_score),
            opt(q.global_hypervolume)
        )
    });
    format!(
        "{},{},{},{},{},{},{},{:.4},{qd}{front}",
        row.run,
        row.generation,
        row.evaluations,
        row.evaluations_this_generation,
        row.children_dominating_parent,
        fitness_text(row.best_f1, 4, e),
        row.front_size,
        row.hypervolume
    )
}

/// A line of `history.csv` that does not parse.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum HistoryLineError {
    /// Neither the header's nine columns nor a quality-diversity history's fourteen.
    #[error("expected 9 columns (14 with the archive's), got {0}")]
    Columns(usize),
    /// A column that should hold a number.
    #[error("column {column} is not a number: '{value}'")]
    NotANumber {
        /// The column's name.
        column: &'static str,
        /// What it holds.
        value: String,
    },
    /// A front point not written `hidden:F1`.
    #[error("front point '{0}' is not hidden:F1")]
    FrontPoint(String),
}

/// Reads one line of `history.csv` back (the values as written, to their printed precision).
///
/// # Errors
/// What is wrong with the line, naming the column.
pub fn parse_history_line(line: &str) -> Result<HistoryRow, HistoryLineError> {
    // The front, last, holds no comma: the count of columns tells the two layouts apart.
    let cols: Vec<&str> = line.split(',').collect();
    let (head, qd, front) = match cols.len() {
        9 => (&cols[..8], None, cols[8]),
        14 => (&cols[..8], Some(&cols[8..13]), cols[13]),
        n => return Err(HistoryLineError::Columns(n)),
    };
    let [
        run,
        generation,
        evaluations,
        this_gen,
        dominating,
        best,
        size,
        hv,
    ] = head
    else {
        return Err(HistoryLineError::Columns(cols.len()));
    };
    fn num<T: std::str::FromStr>(column: &'static str, v: &str) -> Result<T, HistoryLineError> {
        v.trim().parse().map_err(|_| HistoryLineError::NotANumber {
            column,
            value: v.to_owned(),
        })
    }
    let front = front
        .split(';')
        .filter(|p| !p.trim().is_empty())
        .map(|p| {
            let (h, f) = p
                .split_once(':')
                .ok_or_else(|| HistoryLineError::FrontPoint(p.to_owned()))?;
            Ok(FrontPoint {
                hidden_neurons: num("front", h)?,
                f1: num("front", f)?,
            })
        })
        .collect::<Result<_, HistoryLineError>>()?;
    let evaluations: u64 = num("evaluations", evaluations)?;
    let qd = match qd {
        None => None,
        Some(&[coverage, score, max, moqd, global]) => {
            let opt = |column: &'static str, v: &str| {
                (!v.trim().is_empty())
                    .then(|| num::<f64>(column, v))
                    .transpose()
            };
            Some(QdMetrics {
                evaluations,
                coverage_pct: num("coverage_pct", coverage)?,
                qd_score: num("qd_score", score)?,
                max_fitness: num("max_fitness", max)?,
                moqd_score: opt("moqd_score", moqd)?,
                global_hypervolume: opt("global_hypervolume", global)?,
                // The archive's size and the offset are the experiment's, not the line's.
                ..QdMetrics::default()
            })
        }
        Some(_) => return Err(HistoryLineError::Columns(cols.len())),
    };
    Ok(HistoryRow {
        run: num("run", run)?,
        generation: num("generation", generation)?,
        evaluations,
        evaluations_this_generation: num("evaluations_this_generation", this_gen)?,
        children_dominating_parent: num("children_dominating_parent", dominating)?,
        best_f1: num("best_f1", best)?,
        front_size: num("front_size", size)?,
        hypervolume: num("hypervolume", hv)?,
        front,
        qd,
    })
}

/// A results folder's `summary.json` that cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum SummaryError {
    /// Missing or unreadable.
    #[error("'{}': cannot read it: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// Not a summary of its format (syntax, types, unknown or missing fields).
    #[error("'{}': {source}", path.display())]
    Parse {
        /// The file.
        path: PathBuf,
        /// What serde said, with line and column.
        source: serde_json::Error,
    },
    /// A format this build does not read.
    #[error("'{}': format is '{found}', expected '{SUMMARY_FORMAT}' (or '{}')", path.display(), super::legacy::SUMMARY_FORMAT_V1)]
    Format {
        /// The file.
        path: PathBuf,
        /// The format it says it is.
        found: String,
    },
}

/// Loads a results folder's `summary.json`, of today's format or of format 1.
///
/// # Errors
/// A [`SummaryError`] naming the file.
pub fn load_summary(dir: &Path) -> Result<Summary, SummaryError> {
    let path = dir.join("summary.json");
    let text = crate::model::input::read_text(&path, crate::model::input::MAX_INPUT_FILE_BYTES * 8)
        .map_err(|source| SummaryError::Io {
            path: path.clone(),
            source,
        })?;
    parse_summary(&text, &path)
}

/// [`load_summary`] on text already read; `path` names it in errors.
///
/// # Errors
/// A [`SummaryError`] naming the file.
pub fn parse_summary(text: &str, path: &Path) -> Result<Summary, SummaryError> {
    let parse = |source| SummaryError::Parse {
        path: path.to_owned(),
        source,
    };
    #[derive(Deserialize)]
    struct Tag {
        format: String,
    }
    let tag: Tag = serde_json::from_str(text).map_err(parse)?;
    match tag.format.as_str() {
        SUMMARY_FORMAT => serde_json::from_str(text).map_err(parse),
        super::legacy::SUMMARY_FORMAT_V1 => super::legacy::summary_v1(text).map_err(parse),
        _ => Err(SummaryError::Format {
            path: path.to_owned(),
            found: tag.format,
        }),
    }
}

/// Something in a results folder that did not load (the folder's other parts still do).
#[derive(Debug, thiserror::Error)]
pub enum LoadProblem {
    /// A controller file the summary lists does not load.
    #[error(transparent)]
    Controller(#[from] ControllerFileError),
    /// A controller file holds another controller than the summary lists there.
    #[error("controller file '{}' holds {holds}, but summary.json lists {listed} there", path.display())]
    Mismatch {
        /// The file.
        path: PathBuf,
        /// What it holds.
        holds: ControllerKey,
        /// What the summary lists.
        listed: ControllerKey,
    },
    /// `history.csv` cannot be read.
    #[error("'{}': cannot read it: {source}", path.display())]
    HistoryFile {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// A line of `history.csv` does not parse.
    #[error("'{}' line {line}: {source}", path.display())]
    HistoryLine {
        /// The file.
        path: PathBuf,
        /// The line, 1-based.
        line: usize,
        /// What is wrong.
        source: HistoryLineError,
    },
}

impl LoadProblem {
    /// Whether it is about a controller (its genes are missing), not about the history.
    pub fn is_controller(&self) -> bool {
        matches!(self, Self::Controller(_) | Self::Mismatch { .. })
    }
}

/// A results folder read back: its summary, every front controller that loaded, each problem
/// met on the way (a controller file that does not load, history lines that do not parse).
#[derive(Debug)]
pub struct LoadedResults {
    /// `summary.json`.
    pub summary: Summary,
    /// Each run's final front, in the summary's order, as far as the files loaded.
    pub fronts: Vec<(usize, Vec<FrontController>)>,
    /// The history, as far as `history.csv` is there and parses.
    pub history: Vec<HistoryRow>,
    /// Each thing that could not be loaded, naming the file.
    pub problems: Vec<LoadProblem>,
}

/// Reads a results folder: the summary (which must load), then every controller it lists and
/// the history, reporting what does not load instead of dropping it silently.
///
/// # Errors
/// When `summary.json` is missing or not a summary.
pub fn load_results(dir: &Path) -> Result<LoadedResults, SummaryError> {
    let summary = load_summary(dir)?;
    let mut problems = Vec::new();
    let mut fronts = Vec::new();
    for r in &summary.runs {
        let mut front = Vec::new();
        for e in &r.front {
            match load_listed_controller(dir, e) {
                Ok(c) => front.push(c),
                Err(problem) => problems.push(problem),
            }
        }
        fronts.push((r.run, front));
    }
    let history_path = dir.join("history.csv");
    let mut history = Vec::new();
    match crate::model::input::read_text(
        &history_path,
        crate::model::input::MAX_INPUT_FILE_BYTES * 8,
    ) {
        Ok(text) => {
            for (k, line) in text.lines().enumerate().skip(1) {
                match parse_history_line(line) {
                    Ok(row) => history.push(row),
                    Err(source) => problems.push(LoadProblem::HistoryLine {
                        path: history_path.clone(),
                        line: k + 1,
                        source,
                    }),
                }
            }
        }
        Err(source) => problems.push(LoadProblem::HistoryFile {
            path: history_path,
            source,
        }),
    }
    Ok(LoadedResults {
        summary,
        fronts,
        history,
        problems,
    })
}

/// A controller a summary lists, checked against the summary's entry.
fn load_listed_controller(dir: &Path, e: &FrontEntry) -> Result<FrontController, LoadProblem> {
    let path = dir.join(&e.file);
    let c = load_controller(&path)?;
    if c.key != e.controller {
        return Err(LoadProblem::Mismatch {
            path,
            holds: c.key,
            listed: e.controller,
        });
    }
    Ok(c)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::generation::FrontPoint;

    #[test]
    fn a_history_line_keeps_a_fitness_near_zero_and_reads_back() {
        let row = HistoryRow {
            run: 1,
            generation: 7,
            evaluations: 640,
            evaluations_this_generation: 64,
            children_dominating_parent: 0,
            best_f1: -2.593_2e-5,
            front_size: 2,
            hypervolume: 0.125,
            front: vec![
                FrontPoint {
                    hidden_neurons: 3,
                    f1: -0.011_83,
                },
                FrontPoint {
                    hidden_neurons: 8,
                    f1: -2.593_2e-5,
                },
            ],
            qd: None,
        };
        let kheperax = HistoryFormat {
            qd: false,
            small_fitness_in_exponent_form: true,
        };
        let line = history_line(&row, kheperax);
        assert!(line.contains("-2.593e-5"), "{line}");
        assert!(
            !line.contains("-0.000"),
            "no fitness rounded to zero: {line}"
        );
        let back = parse_history_line(&line).expect("parses");
        assert_eq!((back.run, back.generation), (1, 7));
        let rel = |a: f64, b: f64| ((a - b) / b).abs();
        assert!(rel(back.best_f1, row.best_f1) < 1e-3);
        assert!(rel(back.front[0].f1, row.front[0].f1) < 1e-3);
        // The paper's F1 keeps its fixed decimals, small or not.
        let homing = HistoryRow {
            best_f1: 230.041_23,
            ..row
        };
        let line = history_line(&homing, HistoryFormat::default());
        assert!(
            line.contains(",230.0412,") && line.contains("3:-0.012;"),
            "{line}"
        );
    }
}
