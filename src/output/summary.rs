//! `summary.json`'s records, built from the domain types: the experiment as run, its runs and fronts (each controller by key and score, with its file), and the robustness tables.

use serde::{Deserialize, Serialize};

use crate::experiment::config::Experiment;
use crate::experiment::generation::RunRecord;
use crate::experiment::records::{ControllerKey, FrontController, Score, ValidationScore};
use crate::experiment::robustness::{ControllerSummary, MazeSummary, RobustnessResults, Trial};
use crate::experiment::runner::{Outcome, ShardSpec};
use crate::model::evo::AlgorithmName;
use crate::model::evo::archive::QdMetrics;

/// The `format` tag of `summary.json` (format 1, read by [`super::legacy`], spelled F1
/// `fitness` and F2 `hidden` in flat records and kept no novelty).
pub const SUMMARY_FORMAT: &str = "rf-homing-summary/2";

/// A front controller in `summary.json`: which it is, its score, and its file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrontEntry {
    /// Its run and id.
    pub controller: ControllerKey,
    /// Its objectives as evolved (novelty too, when the run measured it).
    pub score: Score,
    /// The controller file, relative to the results folder.
    pub file: String,
    /// How it did on the validation mazes that chose its run's front (`evolution.validation`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub validation: Option<ValidationScore>,
}

impl FrontEntry {
    /// The entry of a front controller.
    pub fn of(c: &FrontController) -> Self {
        Self {
            controller: c.key,
            score: c.score,
            file: controller_file(c.key),
            validation: c.validation,
        }
    }
}

/// A run in `summary.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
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
    /// A quality-diversity run's final archive: coverage, QD-score and the rest.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub qd: Option<QdMetrics>,
    /// A quality-diversity run's archive file, relative to the results folder.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub archive: Option<String>,
}

impl RunEntry {
    /// The entry of a run's record.
    pub fn of(r: &RunRecord) -> Self {
        Self {
            run: r.run,
            seed: r.seed,
            evaluations: r.evaluations,
            generations: r.generations,
            front: r.front.iter().map(FrontEntry::of).collect(),
            qd: r.qd,
            archive: r.qd.map(|_| archive_file(r.run)),
        }
    }
}

/// `summary.json`: the experiment as run and everything it produced but the controllers'
/// genes (in `controllers/`) and the history (in `history.csv`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Summary {
    /// [`SUMMARY_FORMAT`].
    pub format: String,
    /// The configuration as run.
    pub config: crate::experiment::config::ExperimentConfig,
    /// The algorithm.
    pub algorithm: AlgorithmName,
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
    /// Every robustness trial, without its path (empty when they did not run).
    pub robustness: Vec<Trial>,
    /// Per maze (the paper's Table 3).
    pub robustness_summary: Vec<MazeSummary>,
    /// Per controller (the paper's Figure 6).
    pub robustness_per_controller: Vec<ControllerSummary>,
    /// What failed, if the experiment did not finish (absent when nothing did).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub failures: Vec<String>,
    /// The shard these results are (absent for a whole experiment).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shard: Option<ShardSpec>,
    /// A quality-diversity experiment's archives: every metric the mean over its runs (each
    /// run's own in `runs`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub qd: Option<QdMetrics>,
}

impl Summary {
    /// The summary of an experiment's outcome.
    pub fn of(experiment: &Experiment, outcome: &Outcome) -> Self {
        let robustness = outcome.robustness.as_deref();
        Self {
            format: SUMMARY_FORMAT.to_owned(),
            config: experiment.config.clone(),
            algorithm: experiment.config.algorithm,
            interrupted: outcome.interrupted,
            wall_time_secs: outcome.wall_time_secs,
            episodes: outcome.episodes,
            runs: outcome.runs.iter().map(RunEntry::of).collect(),
            global_front: outcome.global_front.iter().map(FrontEntry::of).collect(),
            robustness: robustness.map(trials_without_paths).unwrap_or_default(),
            robustness_summary: robustness.map(|r| r.per_maze.clone()).unwrap_or_default(),
            robustness_per_controller: robustness
                .map(|r| r.per_controller.clone())
                .unwrap_or_default(),
            failures: outcome.failures.clone(),
            shard: outcome.shard,
            qd: mean_qd(outcome.runs.iter().filter_map(|r| r.qd)),
        }
    }

    /// The robustness tables it holds (`None` when the tests did not run); trajectories are
    /// not kept in the file.
    pub fn robustness_results(&self) -> Option<RobustnessResults> {
        (!self.robustness_summary.is_empty()).then(|| RobustnessResults {
            trials: self.robustness.clone(),
            per_maze: self.robustness_summary.clone(),
            per_controller: self.robustness_per_controller.clone(),
        })
    }
}

/// File name of a run's archive, relative to the results folder.
pub fn archive_file(run: usize) -> String {
    format!("archive/run{run}.json")
}

/// The mean of runs' QD metrics, field by field (`None` without any).
pub fn mean_qd(runs: impl Iterator<Item = QdMetrics>) -> Option<QdMetrics> {
    let all: Vec<QdMetrics> = runs.collect();
    let n = all.len();
    if n == 0 {
        return None;
    }
    let mean = |f: &dyn Fn(&QdMetrics) -> f64| all.iter().map(f).sum::<f64>() / n as f64;
    let mean_opt = |f: &dyn Fn(&QdMetrics) -> Option<f64>| {
        all.iter()
            .map(f)
            .collect::<Option<Vec<f64>>>()
            .map(|v| v.iter().sum::<f64>() / n as f64)
    };
    Some(QdMetrics {
        evaluations: (all.iter().map(|m| m.evaluations).sum::<u64>() as f64 / n as f64).round()
            as u64,
        cells: all[0].cells,
        filled_cells: mean(&|m| m.filled_cells as f64).round() as usize,
        coverage_pct: mean(&|m| m.coverage_pct),
        qd_score: mean(&|m| m.qd_score),
        qd_offset: all[0].qd_offset,
        max_fitness: mean(&|m| m.max_fitness),
        moqd_score: mean_opt(&|m| m.moqd_score),
        global_hypervolume: mean_opt(&|m| m.global_hypervolume),
    })
}

/// The trials of a protocol as files keep them: without their paths.
pub fn trials_without_paths(results: &RobustnessResults) -> Vec<Trial> {
    results
        .trials
        .iter()
        .map(|t| Trial {
            trajectory: Vec::new(),
            ..t.clone()
        })
        .collect()
}

/// File name of a front controller, relative to the results folder.
pub fn controller_file(key: ControllerKey) -> String {
    format!("controllers/run{}-id{}.json", key.run, key.id)
}
