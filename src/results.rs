//! Results on disk: `summary.json` (schema in the README), every front controller as a replayable JSON file, and the per-generation history as CSV.

use std::io::Write;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::ann::{CONTROLLER_FORMAT, Provenance, SavedController};
use crate::config::Experiment;
use crate::experiment::{Event, HomingReport, Outcome};
use crate::robustness::{ControllerSummary, MazeSummary, Trial};

/// The `format` tag of `summary.json`.
pub const SUMMARY_FORMAT: &str = "rf-homing-summary/1";

/// A front entry in `summary.json`.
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

/// `summary.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// [`SUMMARY_FORMAT`].
    pub format: String,
    /// The configuration as run.
    pub config: crate::config::ExperimentConfig,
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
    pub robustness: Vec<Trial>,
    /// Per maze: `{maze, success_rate (%), mean_time_secs, …}`.
    pub robustness_summary: Vec<MazeSummary>,
    /// Per controller (the paper's Figure 6).
    pub robustness_per_controller: Vec<ControllerSummary>,
}

/// File name of a front controller.
pub fn controller_file(run: usize, id: u64) -> String {
    format!("controllers/run{run}-id{id}.json")
}

/// Writes the history as generations come, and everything else at the end.
pub struct ResultsWriter {
    dir: PathBuf,
    history: std::fs::File,
}

/// The header of `history.csv`.
pub const HISTORY_HEADER: &str = "run,generation,evaluations,evaluations_this_generation,children_dominating_parent,best_f1,front_size,hypervolume,front";

impl ResultsWriter {
    /// Creates the folder and starts `history.csv`.
    ///
    /// # Errors
    /// I/O errors, naming the path.
    pub fn create(dir: &Path) -> anyhow::Result<Self> {
        std::fs::create_dir_all(dir.join("controllers")).map_err(|e| {
            anyhow::anyhow!("cannot create the results folder '{}': {e}", dir.display())
        })?;
        let path = dir.join("history.csv");
        let mut history = std::fs::File::create(&path)
            .map_err(|e| anyhow::anyhow!("cannot create '{}': {e}", path.display()))?;
        writeln!(history, "{HISTORY_HEADER}")?;
        Ok(Self {
            dir: dir.to_owned(),
            history,
        })
    }

    /// Records one event (generations go to `history.csv` at once).
    ///
    /// # Errors
    /// I/O errors.
    pub fn on_event(&mut self, event: &Event) -> anyhow::Result<()> {
        if let Event::Generation { run, report } = event {
            writeln!(self.history, "{}", history_line(*run, report))?;
            self.history.flush()?;
        }
        Ok(())
    }

    /// Writes the controllers and `summary.json` (atomically: a temporary file renamed).
    ///
    /// # Errors
    /// I/O errors.
    pub fn finish(self, experiment: &Experiment, outcome: &Outcome) -> anyhow::Result<Summary> {
        let algorithm = experiment.config.algorithm_config().name().to_owned();
        let maze = experiment
            .evolution_mazes
            .iter()
            .map(|m| m.stem.as_str())
            .collect::<Vec<_>>()
            .join("+");
        let mut runs = Vec::new();
        for r in &outcome.runs {
            let mut front = Vec::new();
            for m in &r.front {
                let file = controller_file(r.run, m.id);
                let saved = SavedController {
                    format: CONTROLLER_FORMAT.to_owned(),
                    provenance: Provenance {
                        run: r.run,
                        generation: r.generations,
                        run_seed: r.seed,
                        id: m.id,
                        fitness_f1: m.objectives[0],
                        hidden: m.objectives[1] as usize,
                        algorithm: algorithm.clone(),
                        maze: maze.clone(),
                    },
                    weights: m.genome.reals.clone(),
                    hidden_on: m.genome.bits.clone(),
                };
                let path = self.dir.join(&file);
                saved
                    .save(&path)
                    .map_err(|e| anyhow::anyhow!("cannot write '{}': {e}", path.display()))?;
                front.push(FrontEntry {
                    run: r.run,
                    id: m.id,
                    fitness: m.objectives[0],
                    hidden: m.objectives[1] as usize,
                    controller: file,
                });
            }
            runs.push(RunEntry {
                run: r.run,
                seed: r.seed,
                evaluations: r.evaluations,
                generations: r.generations,
                front,
            });
        }
        let global_front = outcome
            .global_front
            .iter()
            .map(|&(r, i)| runs[r].front[i].clone())
            .collect();
        let (robustness, robustness_summary, robustness_per_controller) = match &outcome.robustness
        {
            Some(res) => (
                res.trials.clone(),
                res.per_maze.clone(),
                res.per_controller.clone(),
            ),
            None => (Vec::new(), Vec::new(), Vec::new()),
        };
        let summary = Summary {
            format: SUMMARY_FORMAT.to_owned(),
            config: experiment.config.clone(),
            algorithm,
            interrupted: outcome.interrupted,
            wall_time_secs: outcome.wall_time_secs,
            episodes: outcome.episodes,
            runs,
            global_front,
            robustness,
            robustness_summary,
            robustness_per_controller,
        };
        write_atomically(
            &self.dir.join("summary.json"),
            &(serde_json::to_string_pretty(&summary)? + "\n"),
        )?;
        Ok(summary)
    }
}

/// Writes a file through a temporary sibling and a rename, so a reader never sees half of it.
///
/// # Errors
/// I/O errors, naming the path.
pub fn write_atomically(path: &Path, text: &str) -> anyhow::Result<()> {
    let tmp = path.with_extension("tmp");
    std::fs::write(&tmp, text)
        .map_err(|e| anyhow::anyhow!("cannot write '{}': {e}", tmp.display()))?;
    std::fs::rename(&tmp, path)
        .map_err(|e| anyhow::anyhow!("cannot write '{}': {e}", path.display()))?;
    Ok(())
}

/// One line of `history.csv`.
pub fn history_line(run: usize, report: &HomingReport) -> String {
    let best = report
        .front
        .iter()
        .map(|m| m.objectives[0])
        .fold(f64::NEG_INFINITY, f64::max);
    let mut front: Vec<(usize, f64)> = report
        .front
        .iter()
        .map(|m| (m.objectives[1] as usize, m.objectives[0]))
        .collect();
    front.sort_by(|a, b| a.0.cmp(&b.0).then(a.1.total_cmp(&b.1)));
    let front = front
        .iter()
        .map(|(h, f)| format!("{h}:{f:.3}"))
        .collect::<Vec<_>>()
        .join(";");
    format!(
        "{run},{},{},{},{},{best:.4},{},{:.4},{front}",
        report.generation,
        report.evaluations,
        report.evaluations_this_generation,
        report.children_dominating_parent,
        report.front.len(),
        report.hypervolume
    )
}

/// Loads a results folder's `summary.json`.
///
/// # Errors
/// A message naming the file when it is missing or not a summary.
pub fn load_summary(dir: &Path) -> anyhow::Result<Summary> {
    let path = dir.join("summary.json");
    let text = std::fs::read_to_string(&path)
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
