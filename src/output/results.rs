//! Results on disk: `summary.json` (its schema is in the README), every front controller as a replayable JSON file, and the per-generation history as CSV; and reading them back.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::controllers::{ControllerFileError, load_controller, save_controller};
use super::files::{AppendFile, write_atomically};
use crate::experiment::config::Experiment;
use crate::experiment::records::{
    ControllerKey, FrontController, FrontPoint, HistoryRow, Score, ValidationScore,
};
use crate::experiment::robustness::{ControllerSummary, MazeSummary, RobustnessResults, Trial};
use crate::experiment::runner::{Event, Outcome, ShardSpec};

/// The `format` tag of `summary.json`.
pub const SUMMARY_FORMAT: &str = "rf-homing-summary/1";

/// A front entry in `summary.json`: which controller, its score, and its file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FrontEntry {
    /// The run (0-based).
    pub run: usize,
    /// The individual's id within its run.
    pub id: u64,
    /// F1.
    pub fitness: f64,
    /// F2: switched-on hidden neurons.
    pub hidden: usize,
    /// The controller file, relative to the results folder.
    pub controller: String,
    /// How it did on the validation mazes that chose its run's front (`evolution.validation`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub validation: Option<ValidationScore>,
}

impl FrontEntry {
    fn of(c: &FrontController) -> Self {
        Self {
            run: c.key.run,
            id: c.key.id,
            fitness: c.score.f1,
            hidden: c.score.hidden_neurons,
            controller: controller_file(c.key),
            validation: c.validation,
        }
    }

    /// Which controller.
    pub fn key(&self) -> ControllerKey {
        ControllerKey {
            run: self.run,
            id: self.id,
        }
    }

    /// Its score.
    pub fn score(&self) -> Score {
        Score {
            f1: self.fitness,
            hidden_neurons: self.hidden,
            novelty: None,
        }
    }
}

/// A run in `summary.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunEntry {
    /// 0-based.
    pub run: usize,
    /// Its seed.
    pub seed: u64,
    /// Evaluations it cost (PDE's rejected children included).
    pub evaluations: u64,
    /// Generations completed after the initial population.
    pub generations: usize,
    /// Its final front.
    pub front: Vec<FrontEntry>,
}

/// A robustness trial in `summary.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrialEntry {
    /// The controller's run.
    pub run: usize,
    /// The controller's id.
    pub id: u64,
    /// Its hidden neurons.
    pub hidden: usize,
    /// Its F1 from evolution.
    pub fitness: f64,
    /// The maze's stem.
    pub maze: String,
    /// Trial number, 0-based.
    pub trial: usize,
    /// Reached the emitter's range within the time limit.
    pub success: bool,
    /// When it first did, seconds.
    pub time_secs: Option<f64>,
    /// F1 of this episode, over the maze's time limit.
    pub episode_fitness: f64,
    /// Collisions within the maze's time limit.
    pub collisions: u32,
    /// When it first reached the range within 3× the limit, seconds.
    #[serde(default)]
    pub extended_time_secs: Option<f64>,
}

impl TrialEntry {
    /// The entry of a trial.
    pub fn of(t: &Trial) -> Self {
        Self {
            run: t.controller.run,
            id: t.controller.id,
            hidden: t.evolved.hidden_neurons,
            fitness: t.evolved.f1,
            maze: t.maze.clone(),
            trial: t.trial,
            success: t.success,
            time_secs: t.time_secs,
            episode_fitness: t.episode_fitness,
            collisions: t.collisions,
            extended_time_secs: t.extended_time_secs,
        }
    }

    fn trial(&self) -> Trial {
        Trial {
            controller: ControllerKey {
                run: self.run,
                id: self.id,
            },
            evolved: Score {
                f1: self.fitness,
                hidden_neurons: self.hidden,
                novelty: None,
            },
            maze: self.maze.clone(),
            trial: self.trial,
            success: self.success,
            time_secs: self.time_secs,
            extended_time_secs: self.extended_time_secs,
            episode_fitness: self.episode_fitness,
            collisions: self.collisions,
            trajectory: Vec::new(),
        }
    }
}

/// A controller's robustness in `summary.json` (the paper's Figure 6).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ControllerEntry {
    /// Its run.
    pub run: usize,
    /// Its id.
    pub id: u64,
    /// Its hidden neurons.
    pub hidden: usize,
    /// Its F1 from evolution.
    pub fitness: f64,
    /// Successful trials over every maze, percent.
    pub success_rate: f64,
    /// Mean time over its successful trials, seconds.
    pub mean_time_secs: Option<f64>,
    /// Trials that reached the range within 3× the limit, percent.
    #[serde(default)]
    pub extended_success_rate: f64,
}

impl ControllerEntry {
    /// The entry of a controller's summary.
    pub fn of(c: &ControllerSummary) -> Self {
        Self {
            run: c.controller.run,
            id: c.controller.id,
            hidden: c.evolved.hidden_neurons,
            fitness: c.evolved.f1,
            success_rate: c.success_rate,
            mean_time_secs: c.mean_time_secs,
            extended_success_rate: c.extended_success_rate,
        }
    }

    fn summary(&self) -> ControllerSummary {
        ControllerSummary {
            controller: ControllerKey {
                run: self.run,
                id: self.id,
            },
            evolved: Score {
                f1: self.fitness,
                hidden_neurons: self.hidden,
                novelty: None,
            },
            success_rate: self.success_rate,
            mean_time_secs: self.mean_time_secs,
            extended_success_rate: self.extended_success_rate,
        }
    }
}

/// `summary.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// [`SUMMARY_FORMAT`].
    pub format: String,
    /// The configuration as run.
    pub config: crate::experiment::config::ExperimentConfig,
    /// The algorithm's name.
    pub algorithm: String,
    /// Stopped before the end (Ctrl-C).
    pub interrupted: bool,
    /// Wall time, seconds.
    pub wall_time_secs: f64,
    /// Episodes simulated (evolution and robustness).
    pub episodes: u64,
    /// The runs.
    pub runs: Vec<RunEntry>,
    /// The merged global front.
    pub global_front: Vec<FrontEntry>,
    /// Every robustness trial (empty when they did not run).
    pub robustness: Vec<TrialEntry>,
    /// Per maze: `{maze, success_rate (%), mean_time_secs, …}`.
    pub robustness_summary: Vec<MazeSummary>,
    /// Per controller (the paper's Figure 6).
    pub robustness_per_controller: Vec<ControllerEntry>,
    /// What failed, if the experiment did not finish (absent when nothing did).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub failures: Vec<String>,
    /// The shard these results are (absent for a whole experiment).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shard: Option<ShardSpec>,
}

impl Summary {
    /// The summary of an experiment's outcome.
    pub fn of(experiment: &Experiment, outcome: &Outcome) -> Self {
        let runs = outcome
            .runs
            .iter()
            .map(|r| RunEntry {
                run: r.run,
                seed: r.seed,
                evaluations: r.evaluations,
                generations: r.generations,
                front: r.front.iter().map(FrontEntry::of).collect(),
            })
            .collect();
        let robustness = outcome.robustness.as_deref();
        Self {
            format: SUMMARY_FORMAT.to_owned(),
            config: experiment.config.clone(),
            algorithm: experiment.config.algorithm_config().name().to_owned(),
            interrupted: outcome.interrupted,
            wall_time_secs: outcome.wall_time_secs,
            episodes: outcome.episodes,
            runs,
            global_front: outcome.global_front.iter().map(FrontEntry::of).collect(),
            robustness: robustness
                .map(|r| r.trials.iter().map(TrialEntry::of).collect())
                .unwrap_or_default(),
            robustness_summary: robustness.map(|r| r.per_maze.clone()).unwrap_or_default(),
            robustness_per_controller: robustness
                .map(|r| r.per_controller.iter().map(ControllerEntry::of).collect())
                .unwrap_or_default(),
            failures: outcome.failures.clone(),
            shard: outcome.shard,
        }
    }

    /// The robustness tables it holds (`None` when the tests did not run); trajectories are
    /// not kept in the file.
    pub fn robustness_results(&self) -> Option<RobustnessResults> {
        (!self.robustness_summary.is_empty()).then(|| RobustnessResults {
            trials: self.robustness.iter().map(TrialEntry::trial).collect(),
            per_maze: self.robustness_summary.clone(),
            per_controller: self
                .robustness_per_controller
                .iter()
                .map(ControllerEntry::summary)
                .collect(),
        })
    }
}

/// File name of a front controller, relative to the results folder.
pub fn controller_file(key: ControllerKey) -> String {
    format!("controllers/run{}-id{}.json", key.run, key.id)
}

/// Writes the history as generations come, and everything else at the end.
pub struct ResultsWriter {
    dir: PathBuf,
    history: AppendFile,
    rows: Vec<HistoryRow>,
}

/// The header of `history.csv`.
pub const HISTORY_HEADER: &str = "run,generation,evaluations,evaluations_this_generation,children_dominating_parent,best_f1,front_size,hypervolume,front";

/// `history.csv`'s whole text: the header and the rows by run, then generation.
fn history_text(rows: &[HistoryRow]) -> String {
    let mut rows: Vec<&HistoryRow> = rows.iter().collect();
    rows.sort_by_key(|r| (r.run, r.generation));
    let mut text = format!("{HISTORY_HEADER}\n");
    for r in rows {
        text.push_str(&history_line(r));
        text.push('\n');
    }
    text
}

impl ResultsWriter {
    /// Creates the folder and starts `history.csv`.
    ///
    /// # Errors
    /// I/O errors, naming the path.
    pub fn create(dir: &Path) -> anyhow::Result<Self> {
        Self::with_history(dir, Vec::new())
    }

    /// Goes on writing a folder being resumed: `history.csv` is written again from `rows`
    /// (the checkpoints' history), and new rows are appended.
    ///
    /// # Errors
    /// I/O errors, naming the path.
    pub fn resume(dir: &Path, rows: Vec<HistoryRow>) -> anyhow::Result<Self> {
        Self::with_history(dir, rows)
    }

    fn with_history(dir: &Path, rows: Vec<HistoryRow>) -> anyhow::Result<Self> {
        std::fs::create_dir_all(dir.join("controllers")).map_err(|e| {
            anyhow::anyhow!("cannot create the results folder '{}': {e}", dir.display())
        })?;
        let path = dir.join("history.csv");
        write_atomically(&path, history_text(&rows).as_bytes())?;
        Ok(Self {
            dir: dir.to_owned(),
            history: AppendFile::open(&path)?,
            rows,
        })
    }

    /// The results folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Records one event (generations go to `history.csv` at once).
    ///
    /// # Errors
    /// I/O errors, naming the file.
    pub fn on_event(&mut self, event: &Event) -> anyhow::Result<()> {
        if let Event::Generation(g) = event {
            let row = g.history_row();
            self.history
                .append(format!("{}\n", history_line(&row)).as_bytes(), false)?;
            self.rows.push(row);
        }
        Ok(())
    }

    /// Writes the controllers and `history.csv` again in order (by run, then generation,
    /// whatever the order the runs' generations came in), each through a temporary file
    /// renamed. `summary.json` comes last, with [`write_summary`], once everything else is
    /// on disk: a folder with a summary is complete.
    ///
    /// # Errors
    /// I/O errors, naming the file.
    pub fn finish(self, outcome: &Outcome) -> anyhow::Result<()> {
        for c in outcome.runs.iter().flat_map(|r| &r.front) {
            save_controller(&self.dir.join(controller_file(c.key)), c)?;
        }
        write_atomically(
            &self.dir.join("history.csv"),
            history_text(&self.rows).as_bytes(),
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

/// One line of `history.csv`.
pub fn history_line(row: &HistoryRow) -> String {
    let front = row
        .front
        .iter()
        .map(|p| format!("{}:{:.3}", p.hidden_neurons, p.f1))
        .collect::<Vec<_>>()
        .join(";");
    format!(
        "{},{},{},{},{},{:.4},{},{:.4},{front}",
        row.run,
        row.generation,
        row.evaluations,
        row.evaluations_this_generation,
        row.children_dominating_parent,
        row.best_f1,
        row.front_size,
        row.hypervolume
    )
}

/// Reads one line of `history.csv` back (the values as written, to their printed precision).
///
/// # Errors
/// What is wrong with the line, naming the column.
pub fn parse_history_line(line: &str) -> Result<HistoryRow, String> {
    let cols: Vec<&str> = line.splitn(9, ',').collect();
    let [
        run,
        generation,
        evaluations,
        this_gen,
        dominating,
        best,
        size,
        hv,
        front,
    ] = cols.as_slice()
    else {
        return Err(format!("expected 9 columns, got {}", cols.len()));
    };
    fn num<T: std::str::FromStr>(name: &str, v: &str) -> Result<T, String> {
        v.trim()
            .parse()
            .map_err(|_| format!("column {name} is not a number: '{v}'"))
    }
    let front = front
        .split(';')
        .filter(|p| !p.trim().is_empty())
        .map(|p| {
            let (h, f) = p
                .split_once(':')
                .ok_or_else(|| format!("front point '{p}' is not hidden:F1"))?;
            Ok(FrontPoint {
                hidden_neurons: num("front", h)?,
                f1: num("front", f)?,
            })
        })
        .collect::<Result<_, String>>()?;
    Ok(HistoryRow {
        run: num("run", run)?,
        generation: num("generation", generation)?,
        evaluations: num("evaluations", evaluations)?,
        evaluations_this_generation: num("evaluations_this_generation", this_gen)?,
        children_dominating_parent: num("children_dominating_parent", dominating)?,
        best_f1: num("best_f1", best)?,
        front_size: num("front_size", size)?,
        hypervolume: num("hypervolume", hv)?,
        front,
    })
}

/// Loads a results folder's `summary.json`.
///
/// # Errors
/// A message naming the file when it is missing or not a summary.
pub fn load_summary(dir: &Path) -> anyhow::Result<Summary> {
    let path = dir.join("summary.json");
    let text = crate::model::input::read_text(&path, crate::model::input::MAX_INPUT_FILE_BYTES * 8)
        .map_err(|e| anyhow::anyhow!("'{}': cannot read it: {e}", path.display()))?;
    let summary: Summary =
        serde_json::from_str(&text).map_err(|e| anyhow::anyhow!("'{}': {e}", path.display()))?;
    if summary.format != SUMMARY_FORMAT {
        anyhow::bail!(
            "'{}': format is '{}', expected '{SUMMARY_FORMAT}'",
            path.display(),
            summary.format
        );
    }
    Ok(summary)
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
    /// Each thing that could not be loaded, in words naming the file.
    pub problems: Vec<String>,
}

/// Reads a results folder: the summary (which must load), then every controller it lists and
/// the history, reporting what does not load instead of dropping it silently.
///
/// # Errors
/// When `summary.json` is missing or not a summary.
pub fn load_results(dir: &Path) -> anyhow::Result<LoadedResults> {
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
                    Err(e) => {
                        problems.push(format!("'{}' line {}: {e}", history_path.display(), k + 1))
                    }
                }
            }
        }
        Err(e) => problems.push(format!("'{}': cannot read it: {e}", history_path.display())),
    }
    Ok(LoadedResults {
        summary,
        fronts,
        history,
        problems,
    })
}

/// A controller a summary lists, checked against the summary's entry.
fn load_listed_controller(dir: &Path, e: &FrontEntry) -> Result<FrontController, String> {
    let c = load_controller(&dir.join(&e.controller))
        .map_err(|e: ControllerFileError| e.to_string())?;
    if c.key != e.key() {
        return Err(format!(
            "controller file '{}' holds {}, but summary.json lists {} there",
            dir.join(&e.controller).display(),
            c.key,
            e.key()
        ));
    }
    Ok(c)
}
