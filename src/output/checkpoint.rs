//! Checkpoints in a results folder — the experiment as started (its configuration, its mazes' contents, its identity, the runs it holds), each run's engine state after its generations (at most once a second, and after its last), the robustness trials as they finish — and reading them back for `--resume`.
//!
//! Layout: `checkpoint/experiment.json`, `checkpoint/run<R>.json` (rewritten atomically after
//! a generation at most every [`RUN_CHECKPOINT_INTERVAL`] and after the run's last, on a
//! background thread: [`super::run_writer`]), `checkpoint/trials.jsonl` (one finished trial per line, appended and synced a
//! batch at a time; a line torn by a crash is ignored).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use serde::{Deserialize, Serialize};

use super::files::{AppendFile, WriteError, write_atomically};
use super::run_writer::RunWriter;
use crate::experiment::config::{ConfigSource, Experiment, ExperimentConfig};
use crate::experiment::mazes::NamedMaze;
use crate::experiment::robustness::Trial;
use crate::experiment::runner::{
    CheckpointWriteError, Checkpoints, Resume, RunCheckpoint, ShardSpec, run_seed,
};
use crate::experiment::sweep::SweepJob;
use crate::model::maze::Maze;

/// The checkpoint folder inside a results folder.
pub const CHECKPOINT_DIR: &str = "checkpoint";

/// The finished robustness trials, one JSON line each, in the checkpoint folder.
const TRIALS_FILE: &str = "trials.jsonl";
/// The `format` tag of `checkpoint/experiment.json`: format 2's run files carry the identity
/// of their experiment.
pub const CHECKPOINT_FORMAT: &str = "rf-homing-checkpoint/2";
/// Format 1, still read: its run files carry no identity, and are taken as they are.
const CHECKPOINT_FORMAT_V1: &str = "rf-homing-checkpoint/1";
/// The least time between two checkpoints of a run: a generation done sooner after the last
/// checkpoint gets none (a kill then loses at most this much evolution and a generation,
/// with what the writer had not yet written, which `--resume` redoes to the same bits; a
/// paused run saves the state it pauses in). Kheperax's example does a generation in about 40 ms and would
/// otherwise rewrite its 2.8 MB archive each time; a run whose generations take longer than
/// this is checkpointed after every one.
pub const RUN_CHECKPOINT_INTERVAL: std::time::Duration = std::time::Duration::from_secs(1);
/// The most bytes a checkpoint file may have (a run of the largest population allowed is
/// about 60 MB); larger files are refused before they are read.
pub const MAX_CHECKPOINT_FILE_BYTES: u64 = 512 * 1024 * 1024;

/// A maze as the checkpoint keeps it: its stem and its whole contents.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct MazeEntry {
    stem: String,
    maze: Maze,
}

/// `checkpoint/experiment.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct ExperimentFile {
    format: String,
    identity: String,
    config: ExperimentConfig,
    evolution_mazes: Vec<MazeEntry>,
    test_mazes: Vec<MazeEntry>,
    runs: Vec<usize>,
    #[serde(default)]
    shard: Option<ShardSpec>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    initial_genomes: Vec<crate::model::evo::Genome>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    sweep: Option<SweepJob>,
}

/// A checkpoint that cannot be used, naming the file and the problem.
#[derive(Debug, thiserror::Error)]
#[error("checkpoint '{path}': {problem}")]
pub struct CheckpointError {
    /// The file.
    pub path: PathBuf,
    /// What is wrong.
    pub problem: String,
}

fn error(path: &Path, problem: impl Into<String>) -> CheckpointError {
    CheckpointError {
        path: path.to_owned(),
        problem: problem.into(),
    }
}

/// Reads a checkpoint file, refusing one larger than [`MAX_CHECKPOINT_FILE_BYTES`].
fn read_bounded(path: &Path) -> Result<String, CheckpointError> {
    crate::model::input::read_text(path, MAX_CHECKPOINT_FILE_BYTES)
        .map_err(|e| error(path, format!("cannot read it: {e}")))
}

/// `checkpoint/run<R>.json`: a run's checkpoint, stamped with the identity of its experiment
/// (so that a run file of another experiment of the same seed is refused at load).
#[derive(Serialize)]
struct RunFile<'a> {
    identity: &'a str,
    #[serde(flatten)]
    run: &'a RunCheckpoint,
}

/// Writes an experiment's checkpoints into a results folder: the run files on a background
/// thread (dropping the writer writes what is still queued), the trials at once.
pub struct CheckpointWriter {
    dir: PathBuf,
    runs: RunWriter,
    trials: Mutex<AppendFile>,
}

impl CheckpointWriter {
    /// Starts the checkpoints of an experiment (the runs it will hold; its shard, if any).
    ///
    /// # Errors
    /// What could not be written, naming the file.
    pub fn start(
        results_dir: &Path,
        experiment: &Experiment,
        runs: &[usize],
        shard: Option<ShardSpec>,
        sweep: Option<SweepJob>,
    ) -> anyhow::Result<Self> {
        let dir = results_dir.join(CHECKPOINT_DIR);
        std::fs::create_dir_all(&dir)
            .map_err(|e| anyhow::anyhow!("cannot create '{}': {e}", dir.display()))?;
        let entries = |list: &[NamedMaze]| {
            list.iter()
                .map(|m| MazeEntry {
                    stem: m.stem.clone(),
                    maze: (*m.maze).clone(),
                })
                .collect()
        };
        let file = ExperimentFile {
            format: CHECKPOINT_FORMAT.to_owned(),
            identity: experiment.identity(),
            config: experiment.config.clone(),
            evolution_mazes: entries(&experiment.evolution_mazes),
            test_mazes: entries(&experiment.test_mazes),
            runs: runs.to_vec(),
            shard,
            initial_genomes: experiment.initial_genomes.clone(),
            sweep,
        };
        write_atomically(
            &dir.join("experiment.json"),
            (serde_json::to_string_pretty(&file)? + "\n").as_bytes(),
        )?;
        Self::reopen(results_dir, &file.identity)
    }

    /// Goes on writing the checkpoints of a folder being resumed, of the experiment of
    /// `identity`.
    ///
    /// # Errors
    /// What could not be opened, naming the file.
    pub fn reopen(results_dir: &Path, identity: &str) -> anyhow::Result<Self> {
        let dir = results_dir.join(CHECKPOINT_DIR);
        let path = dir.join(TRIALS_FILE);
        // A line torn by a crash is cut off before anything is appended after it.
        if let Ok(text) = crate::model::input::read_bytes(&path, MAX_CHECKPOINT_FILE_BYTES)
            && !text.is_empty()
            && !text.ends_with(b"\n")
        {
            let keep = text.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
            std::fs::OpenOptions::new()
                .write(true)
                .open(&path)
                .and_then(|f| f.set_len(keep as u64))
                .map_err(|e| anyhow::anyhow!("cannot repair '{}': {e}", path.display()))?;
        }
        let trials = AppendFile::open(&path)?;
        let identity = identity.to_owned();
        let encode = move |checkpoint: &RunCheckpoint| {
            let file = RunFile {
                identity: &identity,
                run: checkpoint,
            };
            let mut json = serde_json::to_vec(&file).map_err(std::io::Error::other)?;
            json.push(b'\n');
            Ok(json)
        };
        let write = |path: &PathBuf, bytes: &[u8]| Ok(write_atomically(path, bytes)?);
        let runs = RunWriter::start(Box::new(encode), Box::new(write)).map_err(|e| {
            anyhow::anyhow!(
                "cannot start the checkpoint writer of '{}': {e}",
                dir.display()
            )
        })?;
        Ok(Self {
            dir,
            runs,
            trials: Mutex::new(trials),
        })
    }
}

impl From<WriteError> for CheckpointWriteError {
    fn from(e: WriteError) -> Self {
        Self {
            path: e.path,
            source: e.source,
        }
    }
}

impl Checkpoints for CheckpointWriter {
    fn save_run(&self, checkpoint: RunCheckpoint) -> Result<(), CheckpointWriteError> {
        let path = self.dir.join(format!("run{}.json", checkpoint.run));
        self.runs.queue(path, checkpoint)
    }

    fn due(&self, run: usize) -> bool {
        self.runs.due(run, RUN_CHECKPOINT_INTERVAL)
    }

    fn flush_run(&self, run: usize) -> Result<(), CheckpointWriteError> {
        self.runs.flush(run)
    }

    fn save_trials(&self, trials: &[Trial]) -> Result<(), CheckpointWriteError> {
        let mut text = String::new();
        for t in trials {
            text.push_str(&serde_json::to_string(t).map_err(|e| CheckpointWriteError {
                path: self.dir.join(TRIALS_FILE),
                source: std::io::Error::other(e),
            })?);
            text.push('\n');
        }
        let mut file = self
            .trials
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        Ok(file.append(text.as_bytes(), true)?)
    }
}

/// A results folder's checkpoints, read back.
#[derive(Debug)]
pub struct Loaded {
    /// The experiment as started, rebuilt from the checkpoint alone (no file it named is read
    /// again).
    pub experiment: Experiment,
    /// The runs the folder holds.
    pub runs: Vec<usize>,
    /// Its shard, if it is one.
    pub shard: Option<ShardSpec>,
    /// Its sweep setting, if it is one.
    pub sweep: Option<SweepJob>,
    /// What was done.
    pub resume: Resume,
}

impl Loaded {
    /// The first run the folder holds that has not done all its generations, with the
    /// generations it has done (`None`: none).
    pub fn unfinished_run(&self) -> Option<(usize, Option<usize>)> {
        let total = self.experiment.config.generations;
        self.runs
            .iter()
            .map(|&run| {
                let done = self.resume.runs.get(&run).and_then(|c| c.engine.generation);
                (run, done)
            })
            .find(|&(_, done)| done != Some(total))
    }
}

/// Whether a results folder has checkpoints.
pub fn exists(results_dir: &Path) -> bool {
    results_dir
        .join(CHECKPOINT_DIR)
        .join("experiment.json")
        .is_file()
}

/// Reads a results folder's checkpoints, checking each against the experiment.
///
/// # Errors
/// A [`CheckpointError`] naming the file and the problem.
pub fn load(results_dir: &Path) -> Result<Loaded, CheckpointError> {
    let dir = results_dir.join(CHECKPOINT_DIR);
    let path = dir.join("experiment.json");
    let file: ExperimentFile =
        serde_json::from_str(&read_bounded(&path)?).map_err(|e| error(&path, e.to_string()))?;
    let stamped = match file.format.as_str() {
        CHECKPOINT_FORMAT => true,
        CHECKPOINT_FORMAT_V1 => false,
        other => {
            return Err(error(
                &path,
                format!(
                    "format is '{other}', expected '{CHECKPOINT_FORMAT}' (or '{CHECKPOINT_FORMAT_V1}')"
                ),
            ));
        }
    };
    let named = |list: Vec<MazeEntry>| {
        list.into_iter()
            .map(|e| NamedMaze {
                stem: e.stem,
                maze: std::sync::Arc::new(e.maze),
            })
            .collect()
    };
    let mut experiment = Experiment::from_parts(
        file.config,
        ConfigSource::File(path.clone()),
        named(file.evolution_mazes),
        named(file.test_mazes),
    )
    .map_err(|e| error(&path, e.to_string()))?;
    experiment.initial_genomes = file.initial_genomes;
    if experiment.identity() != file.identity {
        return Err(error(
            &path,
            format!(
                "its identity {} does not match its contents ({}): the file was changed",
                file.identity,
                experiment.identity()
            ),
        ));
    }
    let total = experiment.config.runs;
    let mut runs = file.runs;
    runs.sort_unstable();
    runs.dedup();
    if let Some(&bad) = runs.iter().find(|&&r| r >= total) {
        return Err(error(
            &path,
            format!("it lists run {bad}, but the experiment has {total} runs"),
        ));
    }
    let mut resume = Resume::default();
    for &run in &runs {
        let run_path = dir.join(format!("run{run}.json"));
        if !run_path.exists() {
            continue; // not started when the experiment stopped
        }
        let c = read_run(&run_path, &file.identity, stamped)?;
        if c.run != run || c.seed != run_seed(experiment.config.seed, run) {
            return Err(error(
                &run_path,
                format!(
                    "it holds run {} with seed {}, expected run {run} with seed {}",
                    c.run,
                    c.seed,
                    run_seed(experiment.config.seed, run)
                ),
            ));
        }
        if c.engine
            .generation
            .is_some_and(|g| g > experiment.config.generations)
            || c.history.len() != c.engine.generation.map_or(0, |g| g + 1)
        {
            return Err(error(
                &run_path,
                "its generation and its history do not fit the experiment".to_owned(),
            ));
        }
        resume.runs.insert(run, c);
    }
    resume.trials = load_trials(&dir.join(TRIALS_FILE), &experiment)?;
    Ok(Loaded {
        experiment,
        runs,
        shard: file.shard,
        sweep: file.sweep,
        resume,
    })
}

/// Reads `checkpoint/run<R>.json`, which must be of the experiment of `identity`; one without
/// an identity is refused when the folder's format stamps its run files (`stamped`), and taken
/// as it is in a folder of format 1.
fn read_run(path: &Path, identity: &str, stamped: bool) -> Result<RunCheckpoint, CheckpointError> {
    let mut value: serde_json::Value =
        serde_json::from_str(&read_bounded(path)?).map_err(|e| error(path, e.to_string()))?;
    let stamp = value
        .as_object_mut()
        .and_then(|fields| fields.remove("identity"));
    match stamp {
        None if stamped => {
            return Err(error(
                path,
                "it carries no experiment identity (a run file of format 1, or of another folder): it was copied from another folder".to_owned(),
            ));
        }
        None => {}
        Some(serde_json::Value::String(s)) if s == identity => {}
        Some(other) => {
            return Err(error(
                path,
                format!(
                    "it is a run of another experiment (identity {other}, this folder's is {identity}): it was copied from another folder"
                ),
            ));
        }
    }
    RunCheckpoint::deserialize(value).map_err(|e| error(path, e.to_string()))
}

/// The finished trials of `trials.jsonl`; the last line may be torn by a crash and is then
/// ignored, any other bad line is an error.
fn load_trials(path: &Path, experiment: &Experiment) -> Result<Vec<Trial>, CheckpointError> {
    if !path.exists() {
        return Ok(Vec::new());
    }
    let text = read_bounded(path)?;
    let lines: Vec<&str> = text.split('\n').collect();
    let mut trials = Vec::new();
    let stems: Vec<&str> = experiment
        .test_mazes
        .iter()
        .map(|m| m.stem.as_str())
        .collect();
    let mut seen = BTreeMap::new();
    for (k, line) in lines.iter().enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        let last = k + 1 >= lines.len() || lines[k + 1..].iter().all(|l| l.trim().is_empty());
        match serde_json::from_str::<Trial>(line) {
            Ok(t) => {
                if !stems.contains(&t.maze.as_str())
                    || t.trial >= experiment.config.robustness.trials
                {
                    return Err(error(
                        path,
                        format!("line {}: a trial the experiment does not have", k + 1),
                    ));
                }
                if seen
                    .insert((t.controller, t.maze.clone(), t.trial), ())
                    .is_none()
                {
                    trials.push(t);
                }
            }
            Err(_) if last && !text.ends_with('\n') => {} // torn by a crash mid-write
            Err(e) => return Err(error(path, format!("line {}: {e}", k + 1))),
        }
    }
    Ok(trials)
}
