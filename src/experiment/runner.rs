//! The experiment runner: several independent runs of the engine on the homing task, then the robustness protocol, as one stream of typed events for the GUI, the Rerun logger and the results writer.

use std::sync::Arc;
use std::time::Instant;

use super::config::Experiment;
use super::records::{
    FrontController, GenerationRecord, Origin, RecordError, RunContext, RunRecord,
};
use super::robustness::{RobustnessResults, run_protocol};
use super::task::{HomingTask, homing_task};
use crate::model::evo::pareto::merge_fronts;
use crate::model::evo::{Engine, EngineError, Problem, RunControl};
use crate::model::rng::derive_seed;

/// Something that happened in an experiment.
#[derive(Clone, Debug)]
pub enum Event {
    /// A run begins.
    RunStarted {
        /// 0-based.
        run: usize,
        /// Its seed.
        seed: u64,
    },
    /// A generation of a run finished.
    Generation(Arc<GenerationRecord>),
    /// A run ended (normally or stopped).
    RunFinished {
        /// 0-based.
        run: usize,
    },
    /// The robustness protocol finished.
    Robustness(Arc<RobustnessResults>),
}

/// An experiment that could not run to its end.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// The engine could not start or a run could not go on.
    #[error("run {run}: {source}")]
    Engine {
        /// The run.
        run: usize,
        /// Why.
        source: EngineError,
    },
    /// A generation's report was not a valid record.
    #[error("run {run}: {source}")]
    Record {
        /// The run.
        run: usize,
        /// Why.
        source: RecordError,
    },
    /// The shared evaluation threads could not start.
    #[error("cannot start the evaluation threads: {0}")]
    Threads(#[from] rayon::ThreadPoolBuildError),
    /// A run's thread could not start or ended in a panic.
    #[error("run {run}: {message}")]
    Thread {
        /// The run.
        run: usize,
        /// What happened.
        message: String,
    },
}

/// What an experiment produced.
#[derive(Clone, Debug, Default)]
pub struct Outcome {
    /// Every run started, in order.
    pub runs: Vec<RunRecord>,
    /// The global front: the non-dominated union of the runs' fronts.
    pub global_front: Vec<FrontController>,
    /// The robustness tests, if they ran.
    pub robustness: Option<Arc<RobustnessResults>>,
    /// Stopped before the end.
    pub interrupted: bool,
    /// Wall time, seconds.
    pub wall_time_secs: f64,
    /// Episodes simulated in all.
    pub episodes: u64,
}

/// The seed of run `run`.
pub fn run_seed(experiment_seed: u64, run: usize) -> u64 {
    derive_seed(experiment_seed, &[run as u64])
}

/// The seed of the robustness trials.
pub fn robustness_seed(experiment_seed: u64) -> u64 {
    derive_seed(experiment_seed, &[u64::MAX, 0x7e57])
}

/// The algorithm and mazes an experiment's controllers come from.
pub fn origin(experiment: &Experiment) -> Origin {
    Origin {
        algorithm: experiment.config.algorithm_config().name().to_owned(),
        mazes: experiment
            .evolution_mazes
            .iter()
            .map(|m| m.stem.as_str())
            .collect::<Vec<_>>()
            .join("+"),
    }
}

/// How [`run_with`] treats the threads it starts; results never depend on it.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RunOptions {
    /// Nice value for the evaluation and run threads (`None`: inherit). The GUI sets
    /// [`crate::experiment::priority::GUI_EVOLUTION_NICE`] so that drawing and input are served first.
    pub thread_nice: Option<i32>,
}

impl RunOptions {
    /// Gives the calling thread these options' priority (nothing when `thread_nice` is unset).
    pub fn apply_to_current_thread(self) {
        if let Some(n) = self.thread_nice {
            crate::experiment::priority::set_current_thread_nice(n);
        }
    }
}

/// Runs the whole experiment: `control` pauses, steps or stops it between generations;
/// `on_event` sees every event as it happens.
///
/// # Errors
/// When a run cannot start or go on.
pub fn run(
    experiment: &Experiment,
    control: &RunControl,
    on_event: impl FnMut(&Event),
) -> Result<Outcome, RunError> {
    run_with(experiment, control, RunOptions::default(), on_event)
}

/// [`run`] with [`RunOptions`] for its threads.
///
/// # Errors
/// When a run cannot start or go on.
pub fn run_with(
    experiment: &Experiment,
    control: &RunControl,
    options: RunOptions,
    mut on_event: impl FnMut(&Event),
) -> Result<Outcome, RunError> {
    let started = Instant::now();
    let cfg = &experiment.config;
    let task = Arc::new(homing_task(experiment));
    let episodes_per_evaluation = task.mazes.len() as u64;
    let pool = Arc::new(
        rayon::ThreadPoolBuilder::new()
            .num_threads(cfg.threads)
            .thread_name(|i| format!("rf-homing-eval-{i}"))
            .start_handler(move |_| options.apply_to_current_thread())
            .build()?,
    );
    let origin = origin(experiment);
    let mut outcome = Outcome::default();
    let concurrent = cfg.concurrent_runs.max(1);
    let mut next_run = 0;
    while next_run < cfg.runs && !outcome.interrupted {
        let wave: Vec<usize> = (next_run..cfg.runs.min(next_run + concurrent)).collect();
        next_run += wave.len();
        let results: Vec<Result<(RunRecord, bool), RunError>> = std::thread::scope(|scope| {
            // Each run thread holds a sender; when every one of them has ended (normally or
            // in a panic) the channel closes and the loop below ends: no wait can hang.
            let (tx, rx) = std::sync::mpsc::channel::<Event>();
            let handles: Vec<_> = wave
                .iter()
                .map(|&run| {
                    let tx = tx.clone();
                    let (task, pool) = (task.clone(), pool.clone());
                    let context = RunContext {
                        run,
                        seed: run_seed(cfg.seed, run),
                        origin: origin.clone(),
                        objectives: task.objectives.clone(),
                    };
                    let handle = std::thread::Builder::new()
                        .name(format!("rf-homing-run-{run}"))
                        .spawn_scoped(scope, move || {
                            options.apply_to_current_thread();
                            run_one(experiment, task, pool, &context, control, &tx)
                        });
                    (run, handle)
                })
                .collect();
            drop(tx);
            for event in rx {
                on_event(&event);
            }
            handles
                .into_iter()
                .map(|(run, h)| match h {
                    Ok(h) => h.join().unwrap_or_else(|panic| {
                        Err(RunError::Thread {
                            run,
                            message: format!("its thread panicked: {}", panic_message(&panic)),
                        })
                    }),
                    Err(e) => Err(RunError::Thread {
                        run,
                        message: format!("cannot start its thread: {e}"),
                    }),
                })
                .collect()
        });
        for r in results {
            let (record, interrupted) = r?;
            outcome.episodes += record.evaluations * episodes_per_evaluation;
            outcome.interrupted |= interrupted;
            outcome.runs.push(record);
        }
    }
    outcome.runs.sort_by_key(|r| r.run);
    outcome.global_front = global_front(&outcome.runs, &task);
    if cfg.robustness.enabled && !outcome.interrupted && !control.is_stopped() {
        let results = run_protocol(
            &front_controllers(&outcome.runs),
            &experiment.test_mazes,
            &task.model,
            cfg.robustness.trials,
            robustness_seed(cfg.seed),
            cfg.episode.trajectory_stride_steps,
            &pool,
        );
        outcome.episodes += results.trials.len() as u64;
        let results = Arc::new(results);
        on_event(&Event::Robustness(results.clone()));
        outcome.robustness = Some(results);
    }
    outcome.wall_time_secs = started.elapsed().as_secs_f64();
    Ok(outcome)
}

/// What a panic carried, in words.
fn panic_message(panic: &Box<dyn std::any::Any + Send>) -> String {
    panic
        .downcast_ref::<&str>()
        .map(|s| (*s).to_owned())
        .or_else(|| panic.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "(no message)".to_owned())
}

/// The non-dominated union of the runs' fronts, each objective vector once (the first met).
pub fn global_front(runs: &[RunRecord], task: &HomingTask) -> Vec<FrontController> {
    let fronts: Vec<Vec<Vec<f64>>> = runs
        .iter()
        .map(|r| {
            r.front
                .iter()
                .map(|c| task.objectives.values(&c.score))
                .collect()
        })
        .collect();
    merge_fronts(&fronts, &task.senses())
        .into_iter()
        .filter_map(|(r, i)| runs.get(r).and_then(|run| run.front.get(i)).cloned())
        .collect()
}

/// One run, on its own thread: sends its events, then `RunFinished`; returns its record and
/// whether it was stopped early.
fn run_one(
    experiment: &Experiment,
    task: Arc<HomingTask>,
    pool: Arc<rayon::ThreadPool>,
    context: &RunContext,
    control: &RunControl,
    tx: &std::sync::mpsc::Sender<Event>,
) -> Result<(RunRecord, bool), RunError> {
    let cfg = &experiment.config;
    let run = context.run;
    // A send fails only when the receiver is gone; the run then simply ends.
    let finished = || {
        let _ = tx.send(Event::RunFinished { run });
    };
    let mut record = RunRecord {
        run,
        seed: context.seed,
        evaluations: 0,
        generations: 0,
        front: Vec::new(),
    };
    let mut engine = match Engine::with_pool(task, cfg.algorithm_config(), context.seed, pool) {
        Ok(e) => e,
        Err(source) => {
            finished();
            return Err(RunError::Engine { run, source });
        }
    };
    let _ = tx.send(Event::RunStarted {
        run,
        seed: context.seed,
    });
    let mut interrupted = false;
    for _ in 0..=cfg.generations {
        if !control.wait_turn() {
            interrupted = true;
            break;
        }
        let generation = engine
            .step()
            .map_err(|source| RunError::Engine { run, source })
            .and_then(|report| {
                GenerationRecord::from_report(context, &report)
                    .map_err(|source| RunError::Record { run, source })
            });
        let generation = match generation {
            Ok(g) => Arc::new(g),
            Err(e) => {
                finished();
                return Err(e);
            }
        };
        record.evaluations = generation.evaluations;
        record.generations = generation.generation;
        record.front.clone_from(&generation.front);
        let _ = tx.send(Event::Generation(generation));
    }
    finished();
    Ok((record, interrupted))
}

/// Every final-front controller of every run, in run order: the robustness candidates.
pub fn front_controllers(runs: &[RunRecord]) -> Vec<FrontController> {
    runs.iter().flat_map(|r| r.front.iter().cloned()).collect()
}
