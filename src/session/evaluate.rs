//! Evaluate anywhere: the paper's robustness protocol on any controllers (a results folder's fronts, controller files, the GUI's selection) in any mazes, without evolving again — with the same tables, figures and Rerun entities as after an experiment.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use serde::{Deserialize, Serialize};

use super::{Notice, OutMode, SessionError, check_out_over_inputs, open_logger, prepare_folder};
use crate::experiment::config::{TestedControllers, bounds};
use crate::experiment::mazes::{NamedMaze, check_distinct_stems, expand_maze_refs};
use crate::experiment::records::{ControllerKey, FrontController, Score};
use crate::experiment::robustness::{
    ControllerSummary, MazeSummary, Protocol, RobustnessResults, Trial,
};
use crate::experiment::runner::{
    CheckpointWriteError, Checkpoints, Event, RunCheckpoint, robustness_seed, run_robustness,
};
use crate::experiment::task::robot_model;
use crate::model::evo::RunControl;
use crate::model::robot::NoiseConfig;
use crate::model::sim::episode::DEFAULT_TRAJECTORY_STRIDE_STEPS;
use crate::output::archive_file::{is_archive_file, load_archive};
use crate::output::checkpoint;
use crate::output::controllers::load_controller;
use crate::output::files::FolderLock;
use crate::output::report;
use crate::output::rerun_log::{Destination, check_save_path};
use crate::output::results::load_results;
use crate::output::summary::trials_without_paths;

/// The `format` tag of an evaluation's `summary.json`.
pub const EVALUATION_FORMAT: &str = "rf-homing-evaluation/2";

/// Trials per controller and maze when neither the command nor a results folder says (the
/// paper's 3).
pub const DEFAULT_TRIALS: usize = 3;

/// The seed of an evaluation of controller files alone (a results folder brings its own).
pub const DEFAULT_SEED: u64 = 1;

/// What to evaluate, as the command line or the GUI says it.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct EvaluateRequest {
    /// Results folders (every run's final front), controller files and archive files (every
    /// elite), in order.
    pub sources: Vec<PathBuf>,
    /// Mazes: bundled names or paths (empty: the first results folder's test mazes).
    pub mazes: Vec<String>,
    /// Trials per controller and maze (default: the first results folder's, else 3).
    pub trials: Option<usize>,
    /// The seed the trials' noise derives from, as an experiment's robustness tests derive
    /// theirs from its seed (default: the first results folder's, else 1).
    pub seed: Option<u64>,
    /// Overrides every maze's time limit, seconds.
    pub time_limit_secs: Option<f64>,
    /// Evaluation threads (0: every core).
    pub threads: usize,
}

/// The controllers, mazes and settings of an evaluation, all loaded and checked.
#[derive(Clone, Debug)]
pub struct Evaluation {
    /// The controllers, each with the source it came from.
    pub controllers: Vec<(FrontController, String)>,
    /// The mazes.
    pub mazes: Vec<NamedMaze>,
    /// Trials per controller and maze.
    pub trials: usize,
    /// The seed (an experiment's seed: the trials derive theirs from it).
    pub seed: u64,
    /// Sensor and wheel noise.
    pub noise: NoiseConfig,
    /// Control steps per kept trajectory pose.
    pub stride_steps: usize,
    /// Evaluation threads.
    pub threads: usize,
}

/// A controller in an evaluation's `summary.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EvaluatedController {
    /// Its run and id.
    pub controller: ControllerKey,
    /// Its objectives from evolution.
    pub evolved: Score,
    /// Where it was loaded from.
    pub source: String,
}

/// An evaluation's `summary.json`: the robustness fields of an experiment's, and what was
/// evaluated.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EvaluationSummary {
    /// [`EVALUATION_FORMAT`].
    pub format: String,
    /// The controllers.
    pub controllers: Vec<EvaluatedController>,
    /// The mazes' stems.
    pub mazes: Vec<String>,
    /// Trials per controller and maze.
    pub trials: usize,
    /// The seed.
    pub seed: u64,
    /// The noise.
    pub noise: NoiseConfig,
    /// Stopped before the end.
    pub interrupted: bool,
    /// Wall time, seconds.
    pub wall_time_secs: f64,
    /// Every trial, without its path.
    pub robustness: Vec<Trial>,
    /// Per maze.
    pub robustness_summary: Vec<MazeSummary>,
    /// Per controller.
    pub robustness_per_controller: Vec<ControllerSummary>,
}

/// Counts the trials of each batch as it finishes (an evaluation keeps no checkpoint).
struct TrialCounter<'a>(&'a AtomicUsize);

impl Checkpoints for TrialCounter<'_> {
    fn save_run(&self, _: RunCheckpoint) -> Result<(), CheckpointWriteError> {
        Ok(())
    }
    fn due(&self, _run: usize) -> bool {
        false
    }
    fn save_trials(&self, trials: &[Trial]) -> Result<(), CheckpointWriteError> {
        self.0.fetch_add(trials.len(), Ordering::Relaxed);
        Ok(())
    }
}

/// What an evaluation takes from the first results folder it is given (its experiment's own
/// test), or the defaults for controller files alone.
struct TestDefaults {
    mazes: Vec<NamedMaze>,
    trials: usize,
    seed: u64,
    noise: NoiseConfig,
    stride_steps: usize,
}

impl Default for TestDefaults {
    fn default() -> Self {
        Self {
            mazes: Vec::new(),
            trials: DEFAULT_TRIALS,
            seed: DEFAULT_SEED,
            noise: NoiseConfig::default(),
            stride_steps: DEFAULT_TRAJECTORY_STRIDE_STEPS,
        }
    }
}

fn bad(message: impl Into<String>) -> SessionError {
    SessionError::BadInput(message.into())
}

impl EvaluateRequest {
    /// Loads the controllers and mazes and settles the settings.
    ///
    /// # Errors
    /// [`SessionError::BadInput`] naming the file or the problem.
    pub fn load(&self) -> Result<Evaluation, SessionError> {
        if self.sources.is_empty() {
            return Err(bad(
                "evaluate: name a results folder or controller files to evaluate",
            ));
        }
        let mut controllers: Vec<(FrontController, String)> = Vec::new();
        let mut defaults: Option<TestDefaults> = None;
        for source in &self.sources {
            let name = source.display().to_string();
            if source.is_dir() {
                let loaded = load_results(source).map_err(|e| bad(e.to_string()))?;
                if let Some(p) = loaded.problems.first() {
                    return Err(bad(format!("evaluate: {p}")));
                }
                if defaults.is_none() {
                    let c = &loaded.summary.config;
                    let mazes = if checkpoint::exists(source) {
                        checkpoint::load(source)
                            .map_err(|e| bad(e.to_string()))?
                            .experiment
                            .test_mazes
                    } else {
                        Vec::new()
                    };
                    defaults = Some(TestDefaults {
                        mazes,
                        trials: c.robustness.trials,
                        seed: c.seed,
                        noise: c.noise,
                        stride_steps: c.episode.trajectory_stride_steps,
                    });
                }
                // The controllers its experiment tested: every run's front, or the global one.
                let global: Vec<_> = loaded
                    .summary
                    .global_front
                    .iter()
                    .map(|e| e.controller)
                    .collect();
                let only_global =
                    loaded.summary.config.robustness.controllers == TestedControllers::Global;
                let tested = |c: &FrontController| !only_global || global.contains(&c.key);
                for (_, front) in loaded.fronts {
                    controllers.extend(
                        front
                            .into_iter()
                            .filter(|c| tested(c))
                            .map(|c| (c, name.clone())),
                    );
                }
            } else if is_archive_file(source) {
                // A quality-diversity run's archive: every elite of every cell.
                let (_, elites) = load_archive(source).map_err(|e| bad(e.to_string()))?;
                controllers.extend(elites.into_iter().map(|c| (c, name.clone())));
            } else {
                let c = load_controller(source).map_err(|e| bad(e.to_string()))?;
                controllers.push((c, name));
            }
        }
        if let Some(why) = controllers.iter().find_map(|(c, _)| protocol_refusal(c)) {
            return Err(bad(format!("evaluate: {why}")));
        }
        for (k, (c, source)) in controllers.iter().enumerate() {
            if let Some((_, other)) = controllers[..k].iter().find(|(o, _)| o.key == c.key) {
                return Err(bad(format!(
                    "evaluate: {} comes from both '{other}' and '{source}'; their trials would share seeds and table rows — evaluate them separately",
                    c.key
                )));
            }
        }
        let TestDefaults {
            mazes: default_mazes,
            trials: default_trials,
            seed: default_seed,
            noise,
            stride_steps: stride,
        } = defaults.unwrap_or_default();
        let mut mazes = if self.mazes.is_empty() {
            default_mazes
        } else {
            expand_maze_refs(&self.mazes, None).map_err(|e| bad(format!("evaluate: {e}")))?
        };
        if mazes.is_empty() {
            return Err(bad(
                "evaluate: name the mazes to evaluate in with --mazes (bundled names or maze files)",
            ));
        }
        check_distinct_stems(&mazes).map_err(|e| bad(format!("evaluate: {e}")))?;
        if !bounds::MAZES.contains(&mazes.len()) {
            return Err(bad(format!(
                "evaluate: {} mazes, at most {} are allowed",
                mazes.len(),
                bounds::MAZES.end()
            )));
        }
        if let Some(t) = self.time_limit_secs {
            if !(t.is_finite() && bounds::TIME_LIMIT_SECS.contains(&t)) {
                return Err(bad(format!(
                    "evaluate: --time-limit must be from {} to {} s, got {t}",
                    bounds::TIME_LIMIT_SECS.start(),
                    bounds::TIME_LIMIT_SECS.end()
                )));
            }
            for m in &mut mazes {
                Arc::make_mut(&mut m.maze).time_limit_secs = t;
            }
        }
        let trials = self.trials.unwrap_or(default_trials);
        if !bounds::TRIALS.contains(&trials) {
            return Err(bad(format!(
                "evaluate: --trials must be from {} to {}, got {trials}",
                bounds::TRIALS.start(),
                bounds::TRIALS.end()
            )));
        }
        if !bounds::THREADS.contains(&self.threads) {
            return Err(bad(format!(
                "evaluate: --threads must be at most {}, got {}",
                bounds::THREADS.end(),
                self.threads
            )));
        }
        Ok(Evaluation {
            controllers,
            mazes,
            trials,
            seed: self.seed.unwrap_or(default_seed),
            noise,
            stride_steps: stride,
            threads: self.threads,
        })
    }
}

/// Why `controller` cannot take the robustness protocol, if it cannot: a Kheperax policy
/// drives Kheperax's robot (three lasers, two bumpers, no receiver), so the protocol — the
/// Khepera homing in on the emitter, its success whether it gets there — has nothing to ask
/// of it.
pub fn protocol_refusal(controller: &FrontController) -> Option<String> {
    controller.network.kind().is_kheperax().then(|| {
        format!(
            "{} is a {} controller: it drives Kheperax's robot, which hears no emitter, so the \
             homing robustness protocol (does the Khepera reach the emitter?) does not apply to \
             it; replay it in its maze instead",
            controller.key,
            crate::model::brain::NetworkKind::KheperaxMlp.name()
        )
    })
}

/// How an evaluation ended.
#[derive(Clone, Debug)]
pub struct Evaluated {
    /// What the protocol measured.
    pub results: Arc<RobustnessResults>,
    /// The summary written, when results went to disk.
    pub summary: EvaluationSummary,
}

impl Evaluation {
    /// Runs the protocol (in batches: `control` stops it between two) and, with `out`, writes
    /// `summary.json`, `REPORT.md` and the figures there; with `rerun`, records the mazes and
    /// the trials.
    ///
    /// # Errors
    /// Bad input (an unusable folder or recording) or a failure while writing.
    pub fn run(
        &self,
        out: Option<(&Path, OutMode)>,
        rerun: Option<&Destination>,
        control: &RunControl,
        notice: impl FnMut(Notice<'_>),
    ) -> Result<Evaluated, SessionError> {
        self.run_counting(out, rerun, control, notice, &AtomicUsize::new(0))
    }

    /// Trials in all: controllers × mazes × trials.
    pub fn total_trials(&self) -> usize {
        self.controllers.len() * self.mazes.len() * self.trials
    }

    /// [`Evaluation::run`], adding to `done` the trials finished, batch by batch (for a
    /// progress display).
    ///
    /// # Errors
    /// As [`Evaluation::run`].
    pub fn run_counting(
        &self,
        out: Option<(&Path, OutMode)>,
        rerun: Option<&Destination>,
        control: &RunControl,
        mut notice: impl FnMut(Notice<'_>),
        done: &AtomicUsize,
    ) -> Result<Evaluated, SessionError> {
        let started = Instant::now();
        // Everything that can be checked is checked before the folder is touched.
        if let Some(why) = self
            .controllers
            .iter()
            .find_map(|(c, _)| protocol_refusal(c))
        {
            return Err(SessionError::BadInput(format!("evaluate: {why}")));
        }
        if let Some(Destination::Save(p)) = rerun {
            check_save_path(p).map_err(|e| SessionError::BadInput(e.to_string()))?;
        }
        let _lock: Option<FolderLock> = match out {
            Some((dir, mode)) => {
                self.check_out(dir)?;
                Some(prepare_folder(dir, mode)?)
            }
            None => None,
        };
        let logger = open_logger(rerun, None, &mut notice)?;
        if let Some(l) = &logger
            && let Err(e) = l.log_mazes(&self.mazes)
        {
            notice(Notice::Warning(format!("Rerun: {e}")));
        }
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(self.threads)
            .thread_name(|i| format!("rf-homing-eval-{i}"))
            .build()
            .map_err(|e| {
                SessionError::Failed(format!("cannot start the evaluation threads: {e}"))
            })?;
        let controllers: Vec<FrontController> =
            self.controllers.iter().map(|(c, _)| c.clone()).collect();
        let model = robot_model(self.noise);
        let protocol = Protocol {
            controllers: &controllers,
            mazes: &self.mazes,
            model: &model,
            trials: self.trials,
            seed: robustness_seed(self.seed),
            stride_steps: self.stride_steps,
        };
        let mut failures = Vec::new();
        let counter = TrialCounter(done);
        let (results, complete) = run_robustness(
            &protocol,
            &pool,
            &[],
            control,
            Some(&counter),
            &mut failures,
        );
        let results = Arc::new(results);
        let summary = EvaluationSummary {
            format: EVALUATION_FORMAT.to_owned(),
            controllers: self
                .controllers
                .iter()
                .map(|(c, source)| EvaluatedController {
                    controller: c.key,
                    evolved: c.score,
                    source: source.clone(),
                })
                .collect(),
            mazes: self.mazes.iter().map(|m| m.stem.clone()).collect(),
            trials: self.trials,
            seed: self.seed,
            noise: self.noise,
            interrupted: !complete,
            wall_time_secs: started.elapsed().as_secs_f64(),
            robustness: trials_without_paths(&results),
            robustness_summary: results.per_maze.clone(),
            robustness_per_controller: results.per_controller.clone(),
        };
        if let Some(l) = logger {
            let logged = l.log_event(&Event::Robustness(results.clone()), "");
            // Closed whether or not the trials were logged, so that the file is complete.
            for e in [logged, l.finish()].into_iter().filter_map(Result::err) {
                notice(Notice::Warning(format!("Rerun: {e}")));
            }
        }
        if let Some((dir, _)) = out {
            self.write(dir, &results, &summary)
                .map_err(|e| SessionError::Failed(e.to_string()))?;
        }
        Ok(Evaluated { results, summary })
    }

    /// The figures, `REPORT.md`, then `summary.json`.
    /// Writes an evaluation already run (`evaluated`) to `dir` as `run` with an output folder
    /// would: `summary.json`, `REPORT.md` and the figures.
    ///
    /// # Errors
    /// A folder that holds earlier results (with [`OutMode::Fresh`]) or a failure to write.
    pub fn save(
        &self,
        evaluated: &Evaluated,
        dir: &Path,
        mode: OutMode,
    ) -> Result<(), SessionError> {
        self.check_out(dir)?;
        let _lock = prepare_folder(dir, mode)?;
        self.write(dir, &evaluated.results, &evaluated.summary)
            .map_err(|e| SessionError::Failed(e.to_string()))
    }

    /// Refuses an output folder that is, or holds, one of the sources: its results would
    /// replace the controllers they are made from.
    fn check_out(&self, dir: &Path) -> Result<(), SessionError> {
        let sources: Vec<&str> = unique(self.controllers.iter().map(|(_, s)| s.as_str()));
        check_out_over_inputs(dir, sources.into_iter().map(Path::new))
    }

    fn write(
        &self,
        dir: &Path,
        results: &RobustnessResults,
        summary: &EvaluationSummary,
    ) -> anyhow::Result<()> {
        let figures = crate::output::figures::write_robustness(dir, results, &self.mazes)?;
        let mut md = String::from("# rf-homing evaluation\n\n");
        md.push_str(&format!(
            "{} {} × {} {} × {} trials, seed {}{}.\n\nControllers from: {}.\n\n## {}\n\n{}\n",
            summary.controllers.len(),
            report::plural(summary.controllers.len(), "controller", "controllers"),
            summary.mazes.len(),
            report::plural(summary.mazes.len(), "maze", "mazes"),
            summary.trials,
            summary.seed,
            if summary.interrupted {
                " (interrupted: partial results)"
            } else {
                ""
            },
            unique(summary.controllers.iter().map(|c| c.source.as_str())).join(", "),
            report::robustness_title(results),
            report::robustness_markdown(results)
        ));
        for (file, caption) in &figures {
            md.push_str(&format!("![{caption}]({file})\n\n*{caption}*\n\n"));
        }
        crate::output::files::write_atomically(&dir.join("REPORT.md"), md.as_bytes())?;
        crate::output::files::write_atomically(
            &dir.join("summary.json"),
            (serde_json::to_string_pretty(summary)? + "\n").as_bytes(),
        )?;
        Ok(())
    }
}

/// The distinct items, in first-seen order.
fn unique<'a>(items: impl Iterator<Item = &'a str>) -> Vec<&'a str> {
    let mut out: Vec<&str> = Vec::new();
    for i in items {
        if !out.contains(&i) {
            out.push(i);
        }
    }
    out
}
