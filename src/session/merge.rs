//! Merging shards: the folders of one experiment's shards become one results folder bit-identical to running the whole experiment on one machine (wall times aside); the folders of a sweep's jobs become one merged folder per setting and a sweep report.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use super::{OutMode, SessionError, check_out_over_inputs, prepare_folder, write_results};
use crate::experiment::config::Experiment;
use crate::experiment::generation::{HistoryRow, RunRecord};
use crate::experiment::records::FrontController;
use crate::experiment::robustness::{Protocol, Trial, summarise};
use crate::experiment::runner::{
    Checkpoints, Outcome, RunCheckpoint, global_front, robustness_seed, tested_controllers,
};
use crate::experiment::sweep::SweepJob;
use crate::experiment::task::robot_model;
use crate::model::evo::RunControl;
use crate::model::evo::pareto::hypervolume;
use crate::output::checkpoint::{self, CheckpointWriter, Loaded};
use crate::output::files::write_atomically;
use crate::output::results::{HistoryFormat, LoadedResults, ResultsWriter, load_results};
use crate::output::summary::Summary;
use crate::output::sweep_report::{MazeSuccess, SweepRow};

/// The file a merge writes first into its folder and removes last: a folder that has it holds
/// a merge that did not finish (stopped by a signal, killed), which the same merge clears and
/// does again.
pub const MERGE_MARKER: &str = ".rf-homing-merge";

/// One shard's folder, read back.
struct ShardFolder {
    dir: PathBuf,
    checkpoint: Loaded,
    results: LoadedResults,
}

fn bad(message: String) -> SessionError {
    SessionError::BadInput(format!("merge: {message}"))
}

/// Reads a shard folder: its checkpoint and its results, which must be complete.
fn read_shard(dir: &Path) -> Result<ShardFolder, SessionError> {
    let name = dir.display();
    if !checkpoint::exists(dir) {
        return Err(bad(format!(
            "'{name}' is not an rf-homing results folder (it has no checkpoint/experiment.json)"
        )));
    }
    let checkpoint = checkpoint::load(dir).map_err(|e| bad(e.to_string()))?;
    if !dir.join("summary.json").exists() {
        return Err(bad(format!(
            "'{name}' is incomplete: it has no summary.json (the shard did not finish: --resume '{name}')"
        )));
    }
    let results = load_results(dir).map_err(|e| bad(e.to_string()))?;
    if let Some(p) = results.problems.first() {
        return Err(bad(format!("'{name}': {p}")));
    }
    let s = &results.summary;
    if s.interrupted || !s.failures.is_empty() {
        return Err(bad(format!(
            "'{name}' is incomplete: the shard was interrupted{} (--resume '{name}' finishes it)",
            s.failures
                .first()
                .map_or_else(String::new, |f| format!(" ({f})"))
        )));
    }
    if let Some((run, generation)) = checkpoint.unfinished_run() {
        return Err(bad(format!(
            "'{name}' is incomplete: run {run} stopped at generation {} of {}",
            generation.map_or_else(|| "none".to_owned(), |g| g.to_string()),
            checkpoint.experiment.config.generations
        )));
    }
    Ok(ShardFolder {
        dir: dir.to_owned(),
        checkpoint,
        results,
    })
}

/// What a merge wrote.
#[derive(Debug)]
pub struct Merged {
    /// One summary per merged experiment (one, or one per sweep setting), with its folder.
    pub experiments: Vec<(PathBuf, Summary)>,
    /// The sweep report, when the folders were a sweep's.
    pub sweep_report: Option<PathBuf>,
}

/// One experiment's shards merged in memory and checked: what its folder will hold.
struct Assembled {
    experiment: Experiment,
    outcome: Outcome,
    checkpoints: Vec<RunCheckpoint>,
    history: Vec<HistoryRow>,
    /// Each QD run's archive file in its shard, and its name in the merged folder.
    archive_copies: Vec<(PathBuf, String)>,
}

/// Everything a merge will write, read and checked before anything is written.
struct Plan {
    /// The experiments: one (no sweep job), or each setting of a sweep with its job.
    parts: Vec<(Option<SweepJob>, Assembled)>,
    /// What the marker of an unfinished merge of these folders says.
    key: String,
}

/// Reads every folder and checks everything a merge can check — one experiment or one
/// sweep, every run in exactly one shard, every setting and every trial there — and merges
/// them in memory.
fn plan(dirs: &[PathBuf]) -> Result<Plan, SessionError> {
    if dirs.is_empty() {
        return Err(bad("name the shard folders to merge".to_owned()));
    }
    let shards = dirs
        .iter()
        .map(|d| read_shard(d))
        .collect::<Result<Vec<_>, _>>()?;
    // Folders of another experiment than the first are refused, unless all are sweep jobs.
    let first_identity = shards[0].checkpoint.experiment.identity();
    if let Some(other) = shards.iter().find(|s| {
        s.checkpoint.experiment.identity() != first_identity
            && (s.checkpoint.sweep.is_none() || shards[0].checkpoint.sweep.is_none())
    }) {
        return Err(bad(format!(
            "'{}' holds another experiment than '{}' (identity {} against {first_identity}): merge each experiment's shards separately",
            other.dir.display(),
            shards[0].dir.display(),
            other.checkpoint.experiment.identity()
        )));
    }
    let mut groups: BTreeMap<String, Vec<ShardFolder>> = BTreeMap::new();
    for s in shards {
        groups
            .entry(s.checkpoint.experiment.identity())
            .or_default()
            .push(s);
    }
    let mut key: String = groups.keys().map(|k| format!("{k}\n")).collect();
    if groups.len() == 1 {
        let group = groups.into_values().next().unwrap_or_default();
        return Ok(Plan {
            parts: vec![(None, assemble(group)?)],
            key,
        });
    }
    // Several experiments: they must be settings of one sweep.
    let mut settings: BTreeMap<usize, (SweepJob, Vec<ShardFolder>)> = BTreeMap::new();
    let mut sweep_id: Option<(String, PathBuf)> = None;
    for (_, group) in groups {
        let first = &group[0];
        let Some(job) = first.checkpoint.sweep.clone() else {
            return Err(bad(format!(
                "'{}' holds another experiment than the other folders (and is no sweep job): merge each experiment's shards separately",
                first.dir.display()
            )));
        };
        match &sweep_id {
            Some((id, other)) if *id != job.sweep_id => {
                return Err(bad(format!(
                    "'{}' belongs to another sweep than '{}'",
                    first.dir.display(),
                    other.display()
                )));
            }
            Some(_) => {}
            None => sweep_id = Some((job.sweep_id.clone(), first.dir.clone())),
        }
        settings.insert(job.setting, (job, group));
    }
    let expected = settings.values().next().map_or(0, |(j, _)| j.settings);
    if let Some(missing) = (0..expected).find(|k| !settings.contains_key(k)) {
        return Err(bad(format!(
            "sweep setting {missing} of {expected} is in none of the folders"
        )));
    }
    if let Some((id, _)) = &sweep_id {
        key.push_str(&format!("sweep {id}\n"));
    }
    let parts = settings
        .into_values()
        .map(|(job, group)| Ok((Some(job), assemble(group)?)))
        .collect::<Result<_, SessionError>>()?;
    Ok(Plan { parts, key })
}

/// Whether `out` holds a merge of the same folders that did not finish.
fn unfinished_merge(out: &Path, key: &str) -> bool {
    crate::model::input::read_text(&out.join(MERGE_MARKER), 1 << 20).is_ok_and(|k| k == key)
}

/// Merges shard folders into `out`: one experiment's shards into one results folder, or a
/// sweep's jobs into `out/setting-<k>/` each and `out/SWEEP.md`. Everything is read and
/// checked before `out` is touched; `control` stops it between two files (the same merge
/// again then finishes it, as after a crash).
///
/// # Errors
/// Folders of different experiments (not one sweep's), a run missing or in two shards, an
/// incomplete shard, an `out` that is or holds one of them, each named; a failure while
/// writing; [`SessionError::Interrupted`] when stopped.
pub fn merge(
    out: &Path,
    mode: OutMode,
    dirs: &[PathBuf],
    control: &RunControl,
) -> Result<Merged, SessionError> {
    let plan = plan(dirs)?;
    check_out_over_inputs(out, dirs.iter().map(PathBuf::as_path))?;
    let mode = if unfinished_merge(out, &plan.key) {
        OutMode::Force
    } else {
        mode
    };
    let _lock = prepare_folder(out, mode)?;
    let fail = |e: &dyn std::fmt::Display| SessionError::Failed(e.to_string());
    let marker = out.join(MERGE_MARKER);
    write_atomically(&marker, plan.key.as_bytes()).map_err(|e| fail(&e))?;
    let step = || {
        crate::experiment::faults::merge_step();
        if control.is_stopped() {
            Err(SessionError::Interrupted(format!(
                "merge stopped before its end: the same merge again finishes '{}'",
                out.display()
            )))
        } else {
            Ok(())
        }
    };
    step()?;
    let sweep = plan.parts.first().is_some_and(|(job, _)| job.is_some());
    let mut experiments = Vec::new();
    let mut rows = Vec::new();
    for (job, assembled) in plan.parts {
        let dir = match &job {
            Some(job) => out.join(format!("setting-{}", job.setting)),
            None => out.to_owned(),
        };
        std::fs::create_dir_all(&dir)
            .map_err(|e| fail(&format!("cannot create '{}': {e}", dir.display())))?;
        let test_mazes: Vec<String> = assembled
            .experiment
            .test_mazes
            .iter()
            .map(|m| m.stem.clone())
            .collect();
        let summary = write_merged(&dir, assembled, &step)?;
        if let Some(job) = &job {
            rows.push(sweep_row(job, &summary, &test_mazes));
        }
        experiments.push((dir, summary));
    }
    let sweep_report = if sweep {
        step()?;
        Some(crate::output::sweep_report::write_sweep_report(out, &rows).map_err(|e| fail(&e))?)
    } else {
        None
    };
    std::fs::remove_file(&marker)
        .map_err(|e| fail(&format!("cannot remove '{}': {e}", marker.display())))?;
    Ok(Merged {
        experiments,
        sweep_report,
    })
}

/// A setting's row of the sweep report.
fn sweep_row(job: &SweepJob, summary: &Summary, mazes: &[String]) -> SweepRow {
    {
        // The task's fitness and, where they are an objective, the hidden neurons (not
        // novelty, which is measured against a population).
        let objectives = summary.config.objectives();
        let k = objectives.as_slice().len().min(2);
        let points: Vec<Vec<f64>> = summary
            .global_front
            .iter()
            .map(|e| objectives.values(&e.score)[..k].to_vec())
            .collect();
        SweepRow {
            setting: job.setting,
            values: job.values.clone(),
            hypervolume: hypervolume(
                &points,
                &objectives.reference_point()[..k],
                &objectives.senses()[..k],
            ),
            success: mazes
                .iter()
                .filter_map(|m| {
                    summary
                        .robustness_summary
                        .iter()
                        .find(|s| s.maze == *m)
                        .map(|s| MazeSuccess {
                            maze: m.clone(),
                            success_pct: s.success_rate,
                            extended_success_pct: s.extended_success_rate,
                        })
                })
                .collect(),
        }
    }
}

/// Merges one experiment's shards in memory, checking that every run is in exactly one shard
/// and every robustness trial in one of them.
fn assemble(shards: Vec<ShardFolder>) -> Result<Assembled, SessionError> {
    let experiment: Experiment = shards[0].checkpoint.experiment.clone();
    let total = experiment.config.runs;
    // Every run in exactly one shard.
    let mut owner: BTreeMap<usize, &Path> = BTreeMap::new();
    for s in &shards {
        for &run in &s.checkpoint.runs {
            if let Some(other) = owner.insert(run, &s.dir) {
                return Err(bad(format!(
                    "run {run} is in both '{}' and '{}'",
                    other.display(),
                    s.dir.display()
                )));
            }
        }
    }
    if let Some(missing) = (0..total).find(|r| !owner.contains_key(r)) {
        let count = shards[0].checkpoint.shard.map_or(1, |s| s.count);
        return Err(bad(format!(
            "run {missing} of {total} is in none of the folders (its shard of {count} is missing)"
        )));
    }
    // The runs, their histories and checkpoints, and every trial, from the shards.
    let mut runs: Vec<RunRecord> = Vec::new();
    let mut history: Vec<HistoryRow> = Vec::new();
    let mut checkpoints: Vec<RunCheckpoint> = Vec::new();
    let mut trials: BTreeMap<(crate::experiment::records::ControllerKey, String, usize), Trial> =
        BTreeMap::new();
    let mut episodes = 0;
    let mut wall_time_secs: f64 = 0.0;
    let mut archive_copies: Vec<(PathBuf, String)> = Vec::new();
    for s in shards {
        let summary = &s.results.summary;
        archive_copies.extend(
            summary
                .runs
                .iter()
                .filter_map(|r| r.archive.clone().map(|f| (s.dir.join(&f), f))),
        );
        episodes += summary.episodes;
        wall_time_secs = wall_time_secs.max(summary.wall_time_secs);
        for entry in &summary.runs {
            let front: Vec<FrontController> = s
                .results
                .fronts
                .iter()
                .find(|(run, _)| *run == entry.run)
                .map(|(_, f)| f.clone())
                .unwrap_or_default();
            runs.push(RunRecord {
                run: entry.run,
                seed: entry.seed,
                evaluations: entry.evaluations,
                generations: entry.generations,
                front,
                // Counted in the shard's episodes above.
                validation_episodes: 0,
                // Its file is copied from the shard as it is.
                archive: None,
                qd: entry.qd,
            });
        }
        history.extend(s.results.history.iter().cloned());
        checkpoints.extend(s.checkpoint.resume.runs.into_values());
        for t in s.checkpoint.resume.trials {
            trials.insert((t.controller, t.maze.clone(), t.trial), t);
        }
    }
    runs.sort_by_key(|r| r.run);
    // The robustness tables as the whole experiment makes them: its controllers in run
    // order, each trial in its place.
    // With `robustness.controllers = "global"` the shards tested every front they held; the
    // global front's trials are kept.
    let global = global_front(&runs);
    let controllers = tested_controllers(experiment.config.robustness.controllers, &runs, &global);
    let robustness = experiment.config.robustness.enabled.then(|| {
        let model = robot_model(experiment.config.noise);
        let protocol = Protocol {
            controllers: &controllers,
            mazes: &experiment.test_mazes,
            model: &model,
            trials: experiment.config.robustness.trials,
            seed: robustness_seed(experiment.config.seed),
            stride_steps: experiment.config.episode.trajectory_stride_steps,
        };
        let ordered: Vec<Trial> = protocol
            .jobs()
            .iter()
            .filter_map(|j| {
                trials.remove(&(
                    controllers[j.controller].key,
                    experiment.test_mazes[j.maze].stem.clone(),
                    j.trial,
                ))
            })
            .collect();
        (ordered, protocol.jobs().len())
    });
    let robustness = match robustness {
        Some((ordered, expected)) if ordered.len() != expected => {
            return Err(bad(format!(
                "the shards hold {} of the {expected} robustness trials (a shard's tests did not finish)",
                ordered.len()
            )));
        }
        Some((ordered, _)) => Some(std::sync::Arc::new(summarise(
            ordered,
            &experiment.test_mazes,
            &controllers,
        ))),
        None => None,
    };
    let outcome = Outcome {
        global_front: global,
        runs,
        robustness,
        interrupted: false,
        failures: Vec::new(),
        wall_time_secs,
        episodes,
        shard: None,
    };
    Ok(Assembled {
        experiment,
        outcome,
        checkpoints,
        history,
        archive_copies,
    })
}

/// Writes one merged experiment into `out`, calling `step` between files (a stop there
/// ends the merge).
fn write_merged(
    out: &Path,
    assembled: Assembled,
    step: &dyn Fn() -> Result<(), SessionError>,
) -> Result<Summary, SessionError> {
    let Assembled {
        experiment,
        mut outcome,
        checkpoints,
        history,
        archive_copies,
    } = assembled;
    // The merged folder is a whole experiment's: its checkpoints too (for evaluate, resume).
    let all: Vec<usize> = (0..experiment.config.runs).collect();
    let fail = |e: &dyn std::fmt::Display| SessionError::Failed(e.to_string());
    let writer_checkpoints =
        CheckpointWriter::start(out, &experiment, &all, None, None).map_err(|e| fail(&e))?;
    step()?;
    for c in checkpoints {
        let run = c.run;
        writer_checkpoints.save_run(c).map_err(|e| fail(&e))?;
        writer_checkpoints.flush_run(run).map_err(|e| fail(&e))?;
        step()?;
    }
    if let Some(r) = &outcome.robustness {
        writer_checkpoints
            .save_trials(&r.trials)
            .map_err(|e| fail(&e))?;
        step()?;
    }
    // A quality-diversity experiment's archives are each a shard's, copied as they are.
    for (from, file) in &archive_copies {
        let to = out.join(file);
        if let Some(dir) = to.parent() {
            std::fs::create_dir_all(dir)
                .map_err(|e| fail(&format!("cannot create '{}': {e}", dir.display())))?;
        }
        let bytes = std::fs::read(from)
            .map_err(|e| fail(&format!("cannot read '{}': {e}", from.display())))?;
        crate::output::files::write_atomically(&to, &bytes).map_err(|e| fail(&e))?;
        step()?;
    }
    let writer = ResultsWriter::resume(out, history, HistoryFormat::of(&experiment.config))
        .map_err(|e| fail(&e))?;
    step()?;
    let summary = write_results(writer, &experiment, &mut outcome);
    if !outcome.failures.is_empty() {
        return Err(SessionError::Failed(outcome.failures.join("; ")));
    }
    Ok(summary)
}
