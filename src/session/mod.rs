//! The session layer: one experiment with its sinks open — the results folder, the Rerun recording, progress — and the fan-out of its events with one error policy; headless mode and the GUI are two front-ends on it.
//!
//! The policy, the same for both: input that cannot be used (a bad config, an uncreatable
//! results folder or `.rrd`) is refused before anything runs; a Rerun viewer that cannot be
//! reached, or a recording that fails later, is a warning (the experiment goes on, the first
//! failure is reported, once); results that cannot be written fail the experiment.

pub mod evaluate;
pub mod merge;
pub mod revalidate;

use std::path::{Path, PathBuf};

use crate::experiment::config::{Experiment, Overrides};
use crate::experiment::generation::GenerationRecord;
use crate::experiment::runner::{
    self, Checkpoints, Event, Outcome, Resume, RunOptions, Setup, ShardSpec, max_shards,
};
use crate::experiment::sweep::SweepJob;
use crate::model::evo::RunControl;
use crate::output::checkpoint::{self, CheckpointWriter};
use crate::output::files::{FolderLock, clear_folder, holds_files, remove_temporaries};
use crate::output::report;
use crate::output::rerun_log::{Destination, RerunLogger, check_save_path};
use crate::output::results::{HistoryFormat, ResultsWriter, write_summary};
use crate::output::summary::Summary;

/// What a front-end asks for: which experiment, with which overrides, and where its data goes.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Launch {
    /// The experiment file (`None`: the bundled paper protocol).
    pub config: Option<PathBuf>,
    /// Command-line overrides.
    pub overrides: Overrides,
    /// Where the Rerun recording goes, if anywhere.
    pub rerun: Option<Destination>,
    /// Start evolving at once (the GUI's `--run`).
    pub start: bool,
}

impl Launch {
    /// Loads the experiment it names.
    ///
    /// # Errors
    /// The config's error, naming the file and the key.
    pub fn experiment(&self) -> Result<Experiment, SessionError> {
        let mut e = Experiment::load(self.config.as_deref(), &self.overrides)
            .map_err(|e| SessionError::BadInput(e.to_string()))?;
        load_initial_population(&mut e)?;
        Ok(e)
    }
}

/// What to do with a results folder that already holds files.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum OutMode {
    /// Refuse it (the default: nothing is ever mixed into an earlier experiment's results).
    #[default]
    Fresh,
    /// Clear it first (`--force`).
    Force,
}

/// Writes an experiment's results with `writer`: the controllers and the history, the figures
/// and `REPORT.md`, then `summary.json` last (a folder with a summary is complete); what could
/// not be written goes into the outcome's failures (and so into the summary).
fn write_results(writer: ResultsWriter, experiment: &Experiment, outcome: &mut Outcome) -> Summary {
    let dir = writer.dir().to_owned();
    let history = writer.history().to_vec();
    if let Err(e) = writer.finish(outcome) {
        outcome.failures.push(e.to_string());
    }
    if let Err(e) =
        crate::output::figures::write_all(&dir, experiment, outcome, &history).and_then(|figures| {
            let refs: Vec<(&str, &str)> = figures
                .iter()
                .map(|(a, b)| (a.as_str(), b.as_str()))
                .collect();
            report::write_report(&dir, &Summary::of(experiment, outcome), &refs)
        })
    {
        outcome.failures.push(e.to_string());
    }
    let summary = Summary::of(experiment, outcome);
    if let Err(e) = write_summary(&dir, &summary) {
        outcome.failures.push(e.to_string());
    }
    summary
}

/// Loads the genomes an experiment's `evolution.init_from` names — the global front of an
/// earlier results folder (relative to the config file) — into its initial populations.
///
/// # Errors
/// [`SessionError::BadInput`] naming the folder and what is wrong with it.
pub fn load_initial_population(experiment: &mut Experiment) -> Result<(), SessionError> {
    let Some(dir) = init_from_dir(experiment) else {
        experiment.initial_genomes.clear();
        return Ok(());
    };
    let bad = |problem: String| {
        SessionError::BadInput(format!(
            "evolution.init_from '{}': {problem}",
            dir.display()
        ))
    };
    let loaded = crate::output::results::load_results(&dir).map_err(|e| bad(e.to_string()))?;
    if let Some(p) = loaded.problems.iter().find(|p| p.is_controller()) {
        return Err(bad(p.to_string()));
    }
    let all: Vec<&crate::experiment::records::FrontController> =
        loaded.fronts.iter().flat_map(|(_, f)| f).collect();
    // The folder's controllers are of its experiment's kind; a feed-forward front seeds a
    // recurrent experiment as the same controllers with zero recurrent weights.
    let (from, into) = (
        loaded.summary.config.controller.kind,
        experiment.config.controller.kind,
    );
    let genomes: Vec<crate::model::evo::Genome> = loaded
        .summary
        .global_front
        .iter()
        .filter_map(|e| all.iter().find(|c| c.key == e.controller))
        .map(|c| {
            let into_direct = experiment.config.controller.direct_links;
            let reals = from
                .convert_reals(&c.genome.reals, into, into_direct)
                .map_err(|e| {
                    bad(format!(
                        "controller {} of a {} experiment cannot seed a {} one: {e}",
                        c.key,
                        from.name(),
                        into.name()
                    ))
                })?;
            Ok(crate::model::evo::Genome {
                reals,
                bits: c.genome.bits.clone(),
            })
        })
        .collect::<Result<_, SessionError>>()?;
    if genomes.is_empty() {
        return Err(bad(
            "its summary.json has no global front to start from".to_owned()
        ));
    }
    let population = experiment.config.algorithm_config().population();
    if genomes.len() > population {
        return Err(bad(format!(
            "its global front has {} controllers, more than the population of {population}",
            genomes.len()
        )));
    }
    experiment.initial_genomes = genomes;
    Ok(())
}

/// The results folder an experiment's `evolution.init_from` names (relative to its config
/// file), if any.
pub fn init_from_dir(experiment: &Experiment) -> Option<PathBuf> {
    let reference = experiment.config.evolution.init_from.as_ref()?;
    let path = Path::new(reference);
    Some(match experiment.source.base_dir() {
        Some(base) if path.is_relative() => base.join(path),
        _ => path.to_owned(),
    })
}

/// Refuses an output folder that is, or holds, one of a command's inputs: clearing it
/// (`--force`) or writing into it would replace what the results are made from.
///
/// # Errors
/// [`SessionError::BadInput`] naming both.
pub fn check_out_over_inputs<'a>(
    out: &Path,
    inputs: impl IntoIterator<Item = &'a Path>,
) -> Result<(), SessionError> {
    // A folder that is not there yet holds nothing.
    let Ok(out_path) = out.canonicalize() else {
        return Ok(());
    };
    for input in inputs {
        if input.canonicalize().is_ok_and(|i| i.starts_with(&out_path)) {
            return Err(SessionError::BadInput(format!(
                "--out '{}' is or holds '{}', an input of this command: its results would replace what they are made from; choose another --out",
                out.display(),
                input.display()
            )));
        }
    }
    Ok(())
}

/// Refuses a shard of an experiment that has fewer runs than shards (a shard with no run).
///
/// # Errors
/// [`SessionError::BadInput`] naming the flag.
pub fn check_shard(shard: ShardSpec, runs: usize) -> Result<(), SessionError> {
    if shard.count > max_shards(runs) {
        return Err(SessionError::BadInput(format!(
            "--shard {}/{}: the experiment has {runs} runs, so at most {} shards (each holds at least one run)",
            shard.index,
            shard.count,
            max_shards(runs)
        )));
    }
    Ok(())
}

/// Where a session's data goes.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Sinks {
    /// The results folder (`None`: no results on disk, no checkpoints).
    pub out_dir: Option<PathBuf>,
    /// The Rerun recording (`None`: none).
    pub rerun: Option<Destination>,
    /// What to do if the results folder is in use.
    pub mode: OutMode,
    /// Run only this shard's runs.
    pub shard: Option<ShardSpec>,
    /// The sweep setting it is, if any (recorded for merge).
    pub sweep: Option<SweepJob>,
}

/// Why a session did not run or did not finish.
#[derive(Debug, thiserror::Error)]
pub enum SessionError {
    /// Input that cannot be used; nothing was run.
    #[error("{0}")]
    BadInput(String),
    /// The experiment failed while running or writing.
    #[error("{0}")]
    Failed(String),
    /// Stopped by a signal before its end (what it wrote says how to go on).
    #[error("{0}")]
    Interrupted(String),
}

/// What a session tells its front-end while it runs.
#[derive(Debug)]
pub enum Notice<'a> {
    /// An experiment event.
    Event(&'a Event),
    /// Something went wrong that does not stop the experiment.
    Warning(String),
}

/// Progress through an experiment, from its events: what both front-ends show.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Progress {
    /// Generation reports expected in all: runs × (generations + the initial population).
    pub total_reports: usize,
    /// Generation reports seen.
    pub reports: usize,
    /// Evaluations so far, per run.
    pub evaluations: Vec<u64>,
    /// The best F1 seen on any front.
    pub best_f1: f64,
    /// The robustness tests are running.
    pub testing: bool,
    /// The robustness tests are done.
    pub tested: bool,
}

impl Progress {
    /// Progress at the start of an experiment.
    pub fn new(experiment: &Experiment) -> Self {
        let c = &experiment.config;
        Self {
            total_reports: c.runs * (c.generations + 1),
            evaluations: vec![0; c.runs],
            best_f1: f64::NEG_INFINITY,
            ..Self::default()
        }
    }

    /// Takes one event into account; `testing_next` says whether robustness tests follow the
    /// last run.
    pub fn apply(&mut self, event: &Event, testing_next: bool) {
        match event {
            Event::Generation(g) => self.generation(g),
            Event::RunFinished { .. } => {
                if testing_next && self.reports >= self.total_reports {
                    self.testing = true;
                }
            }
            Event::RunStarted { .. } | Event::Validated(_) => {}
            Event::Robustness(_) => {
                self.testing = false;
                self.tested = true;
            }
        }
    }

    fn generation(&mut self, g: &GenerationRecord) {
        self.reports += 1;
        if let Some(e) = self.evaluations.get_mut(g.run) {
            *e = g.evaluations;
        }
        self.best_f1 = self.best_f1.max(g.best_f1());
    }

    /// Evaluations so far in all runs.
    pub fn total_evaluations(&self) -> u64 {
        self.evaluations.iter().sum()
    }
}

/// How an experiment ended.
#[derive(Debug)]
pub struct Finished {
    /// What it produced.
    pub outcome: Outcome,
    /// The summary written, when results went to disk.
    pub summary: Option<Summary>,
}

/// What a folder to resume must hold, where the caller knows it.
#[derive(Clone, Copy, Debug, Default)]
pub struct Expected<'a> {
    /// This experiment (a `--config` given with `--resume`).
    pub experiment: Option<&'a Experiment>,
    /// This shard of it (`Some(None)`: the whole experiment), as a sweep job's folder must.
    pub shard: Option<Option<ShardSpec>>,
}

/// One experiment, its sinks open.
pub struct Session {
    experiment: Experiment,
    writer: Option<ResultsWriter>,
    logger: Option<RerunLogger>,
    checkpoints: Option<CheckpointWriter>,
    resume: Resume,
    shard: Option<ShardSpec>,
    /// Evaluation threads instead of the configuration's (results do not change).
    threads: Option<usize>,
    /// Held while the session lives: no other experiment writes into its folder.
    _lock: Option<FolderLock>,
}

/// Opens the Rerun recording a session asks for: an uncreatable `.rrd` is bad input, an
/// unreachable viewer a warning.
fn open_logger(
    destination: Option<&Destination>,
    recording_id: Option<&str>,
    notice: &mut impl FnMut(Notice<'_>),
) -> Result<Option<RerunLogger>, SessionError> {
    let Some(d) = destination else {
        return Ok(None);
    };
    if let Destination::Save(p) = d {
        check_save_path(p).map_err(|e| SessionError::BadInput(e.to_string()))?;
    }
    match RerunLogger::new(d, recording_id) {
        Ok(l) => Ok(Some(l)),
        Err(e) => match d {
            Destination::Save(p) => Err(SessionError::BadInput(format!(
                "--rerun-save '{}': {e}",
                p.display()
            ))),
            _ => {
                notice(Notice::Warning(format!(
                    "no Rerun viewer reached ({e}); going on without live streaming"
                )));
                Ok(None)
            }
        },
    }
}

/// Creates and locks a results folder for a new experiment or evaluation: one that holds
/// files is refused before anything is written into it, or cleared with [`OutMode::Force`] —
/// unless an experiment is running in a folder inside it.
fn prepare_folder(dir: &Path, mode: OutMode) -> Result<FolderLock, SessionError> {
    let not_empty = || {
        SessionError::BadInput(format!(
            "results folder '{}' is not empty (it holds earlier results): add --resume '{0}' to continue an interrupted experiment there, --force to clear the folder first, or choose another --out",
            dir.display()
        ))
    };
    if mode == OutMode::Fresh && holds_files(dir) {
        return Err(not_empty());
    }
    let lock = lock_folder(dir)?;
    if holds_files(dir) {
        match mode {
            OutMode::Fresh => return Err(not_empty()),
            OutMode::Force => {
                let _inside = FolderLock::acquire_below(dir)
                    .map_err(|e| SessionError::BadInput(e.to_string()))?;
                clear_folder(dir).map_err(|e| SessionError::BadInput(e.to_string()))?;
            }
        }
    }
    Ok(lock)
}

/// Creates and locks a results folder.
fn lock_folder(dir: &Path) -> Result<FolderLock, SessionError> {
    std::fs::create_dir_all(dir).map_err(|e| {
        SessionError::BadInput(format!(
            "cannot create the results folder '{}': {e}",
            dir.display()
        ))
    })?;
    FolderLock::acquire(dir).map_err(|e| SessionError::BadInput(e.to_string()))
}

/// A sink that reports only its first failure.
struct Once {
    what: &'static str,
    failed: bool,
}

impl Once {
    fn new(what: &'static str) -> Self {
        Self {
            what,
            failed: false,
        }
    }

    fn check(&mut self, result: anyhow::Result<()>, notice: &mut impl FnMut(Notice<'_>)) {
        if let Err(e) = result
            && !self.failed
        {
            self.failed = true;
            notice(Notice::Warning(format!("{}: {e}", self.what)));
        }
    }
}

/// Closes the recording, if there is one; a failure to flush it is the sink's warning.
fn close_logger(
    logger: Option<RerunLogger>,
    rerun: &mut Once,
    notice: &mut impl FnMut(Notice<'_>),
) {
    if let Some(l) = logger {
        rerun.check(l.finish(), notice);
    }
}

impl Session {
    /// Opens the sinks: locks and prepares the results folder (refusing one in use unless
    /// `--force`), starts the checkpoints, creates the recording.
    ///
    /// # Errors
    /// [`SessionError::BadInput`] naming the path.
    pub fn open(
        experiment: Experiment,
        sinks: &Sinks,
        mut notice: impl FnMut(Notice<'_>),
    ) -> Result<Self, SessionError> {
        // Everything that can be checked is checked before the folder is touched.
        if let Some(Destination::Save(p)) = &sinks.rerun {
            check_save_path(p).map_err(|e| SessionError::BadInput(e.to_string()))?;
        }
        if let Some(shard) = sinks.shard {
            check_shard(shard, experiment.config.runs)?;
        }
        let runs = sinks.shard.map(|s| s.runs(experiment.config.runs));
        let (lock, writer, checkpoints) = match &sinks.out_dir {
            None => (None, None, None),
            Some(dir) => {
                check_out_over_inputs(dir, init_from_dir(&experiment).as_deref())?;
                let lock = prepare_folder(dir, sinks.mode)?;
                let all: Vec<usize> = (0..experiment.config.runs).collect();
                let checkpoints = CheckpointWriter::start(
                    dir,
                    &experiment,
                    runs.as_deref().unwrap_or(&all),
                    sinks.shard,
                    sinks.sweep.clone(),
                )
                .map_err(|e| SessionError::BadInput(e.to_string()))?;
                let writer = ResultsWriter::create(dir, HistoryFormat::of(&experiment.config))
                    .map_err(|e| SessionError::BadInput(e.to_string()))?;
                (Some(lock), Some(writer), Some(checkpoints))
            }
        };
        let identity = experiment.identity();
        let logger = open_logger(sinks.rerun.as_ref(), Some(&identity), &mut notice)?;
        Ok(Self {
            experiment,
            writer,
            logger,
            checkpoints,
            resume: Resume::default(),
            shard: sinks.shard,
            threads: None,
            _lock: lock,
        })
    }

    /// Reopens an interrupted experiment's results folder to go on from its checkpoints. The
    /// experiment comes from the checkpoint; what `expected` names (a `--config` on the
    /// command line, a sweep job's shard) must be what the folder holds. `threads`, if given,
    /// is the number of evaluation threads to use (the configuration, and the results, stay as
    /// they are). Temporary files that a killed process left are removed.
    ///
    /// # Errors
    /// [`SessionError::BadInput`]: no checkpoint, a bad one, another experiment or shard, a
    /// folder in use.
    pub fn resume(
        dir: &Path,
        expected: Expected<'_>,
        threads: Option<usize>,
        rerun: Option<&Destination>,
        mut notice: impl FnMut(Notice<'_>),
    ) -> Result<Self, SessionError> {
        if let Some(Destination::Save(p)) = rerun {
            check_save_path(p).map_err(|e| SessionError::BadInput(e.to_string()))?;
        }
        if !checkpoint::exists(dir) {
            return Err(SessionError::BadInput(format!(
                "--resume '{}': no checkpoint to resume there ({}/experiment.json is missing)",
                dir.display(),
                checkpoint::CHECKPOINT_DIR
            )));
        }
        let lock = lock_folder(dir)?;
        let loaded = checkpoint::load(dir).map_err(|e| SessionError::BadInput(e.to_string()))?;
        let experiment = loaded.experiment;
        if let Some(e) = expected.experiment
            && e.identity() != experiment.identity()
        {
            return Err(SessionError::BadInput(format!(
                "--resume '{}': the configuration given is not the one this folder's experiment was started with (identity {} here, {} in the folder); resume without --config, or start anew with --force",
                dir.display(),
                e.identity(),
                experiment.identity()
            )));
        }
        if let Some(shard) = expected.shard
            && shard != loaded.shard
        {
            let describe = |s: Option<ShardSpec>| {
                s.map_or_else(
                    || "the whole experiment".to_owned(),
                    |s| format!("shard {} of {}", s.index, s.count),
                )
            };
            return Err(SessionError::BadInput(format!(
                "'{}' holds {} of this experiment, not {}: go on with the shards it was started with, or choose another folder",
                dir.display(),
                describe(loaded.shard),
                describe(shard)
            )));
        }
        remove_temporaries(dir).map_err(|e| SessionError::BadInput(e.to_string()))?;
        let rows = loaded
            .resume
            .runs
            .values()
            .flat_map(|c| c.history.iter().cloned())
            .collect();
        let writer = ResultsWriter::resume(dir, rows, HistoryFormat::of(&experiment.config))
            .map_err(|e| SessionError::BadInput(e.to_string()))?;
        let checkpoints = CheckpointWriter::reopen(dir, &experiment.identity())
            .map_err(|e| SessionError::BadInput(e.to_string()))?;
        let logger = open_logger(rerun, Some(&experiment.identity()), &mut notice)?;
        Ok(Self {
            experiment,
            writer: Some(writer),
            logger,
            checkpoints: Some(checkpoints),
            resume: loaded.resume,
            shard: loaded.shard,
            threads,
            _lock: Some(lock),
        })
    }

    /// The experiment.
    pub fn experiment(&self) -> &Experiment {
        &self.experiment
    }

    /// Uses `threads` evaluation threads instead of the configuration's (results do not
    /// change; the configuration written stays the one given).
    pub fn set_threads(&mut self, threads: Option<usize>) {
        self.threads = threads;
    }

    /// Runs the experiment, feeding every event to the sinks and then to `notice`; at the end
    /// writes the results, the figures and the report, and closes the recording (also when
    /// the run failed, so that what was logged stays readable).
    ///
    /// # Errors
    /// [`SessionError::Failed`] when a run failed or the results could not be written.
    pub fn run(
        self,
        control: &RunControl,
        options: RunOptions,
        mut notice: impl FnMut(Notice<'_>),
    ) -> Result<Finished, SessionError> {
        let Self {
            experiment,
            mut writer,
            logger,
            checkpoints,
            resume,
            shard,
            threads,
            _lock,
        } = self;
        let mut rerun = Once::new("Rerun");
        if let Some(l) = &logger {
            rerun.check(l.log_mazes(&experiment.all_mazes()), &mut notice);
        }
        let evolution_stem = experiment
            .evolution_mazes
            .first()
            .map_or_else(String::new, |m| m.stem.clone());
        let mut history_error: Option<String> = None;
        let setup = Setup {
            control,
            options: RunOptions {
                threads: threads.or(options.threads),
                ..options
            },
            checkpoints: checkpoints.as_ref().map(|c| c as &dyn Checkpoints),
            resume,
            shard,
        };
        let result = runner::run_experiment(&experiment, setup, |event| {
            if let Some(l) = &logger {
                rerun.check(l.log_event(event, &evolution_stem), &mut notice);
            }
            if let Some(w) = &mut writer
                && history_error.is_none()
                && let Err(e) = w.on_event(event)
            {
                // Results that cannot be written end the experiment.
                history_error = Some(e.to_string());
                control.stop();
            }
            notice(Notice::Event(event));
        });
        let mut outcome = match result {
            Ok(o) => o,
            Err(e) => {
                close_logger(logger, &mut rerun, &mut notice);
                return Err(SessionError::Failed(e.to_string()));
            }
        };
        if let Some(e) = history_error {
            outcome.failures.push(e);
            outcome.interrupted = true;
        }
        // What was done is written even when something failed (the summary says what), and
        // the summary last: a folder with a summary is complete.
        let summary = writer.map(|w| write_results(w, &experiment, &mut outcome));
        if let Some(l) = &logger {
            rerun.check(l.log_outcome(&outcome), &mut notice);
        }
        close_logger(logger, &mut rerun, &mut notice);
        if !outcome.failures.is_empty() {
            return Err(SessionError::Failed(outcome.failures.join("; ")));
        }
        Ok(Finished { outcome, summary })
    }
}
