//! The experiment runner: several independent runs of the engine on the homing task, then the robustness protocol, as one stream of events for the GUI, the Rerun logger and the results writer.

use std::sync::Arc;
use std::time::Instant;

use crate::config::Experiment;
use crate::evo::pareto::merge_fronts;
use crate::evo::{Engine, EngineError, FrontMember, GenerationReport, Problem, RunControl};
use crate::rng::derive_seed;
use crate::robot::RobotModel;
use crate::robustness::{Candidate, RobustnessResults, run_protocol};
use crate::sim::geodesic::DistanceField;
use crate::task::ProgressShaping;
use crate::task::{HomingArtifact, HomingTask};

/// A generation report of the homing task.
pub type HomingReport = GenerationReport<HomingArtifact>;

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
    /// A generation finished.
    Generation {
        /// Its run.
        run: usize,
        /// What it produced.
        report: Arc<HomingReport>,
    },
    /// A run ended (normally or stopped).
    RunFinished {
        /// 0-based.
        run: usize,
    },
    /// The robustness protocol finished.
    Robustness(Arc<RobustnessResults>),
}

/// One run's end state.
#[derive(Clone, Debug)]
pub struct RunResult {
    /// 0-based.
    pub run: usize,
    /// Its seed.
    pub seed: u64,
    /// Evaluations it cost.
    pub evaluations: u64,
    /// Generations completed after the initial population.
    pub generations: usize,
    /// Its final front.
    pub front: Vec<FrontMember<HomingArtifact>>,
}

/// What an experiment produced.
#[derive(Clone, Debug, Default)]
pub struct Outcome {
    /// Every run started, in order.
    pub runs: Vec<RunResult>,
    /// The global front: `(run index in runs, index in its front)`.
    pub global_front: Vec<(usize, usize)>,
    /// The robustness tests, if they ran.
    pub robustness: Option<Arc<RobustnessResults>>,
    /// Stopped before the end.
    pub interrupted: bool,
    /// Wall time, seconds.
    pub wall_time_secs: f64,
    /// Episodes simulated in all.
    pub episodes: u64,
}

/// The robot model an experiment uses.
pub fn robot_model(experiment: &Experiment) -> RobotModel {
    RobotModel {
        noise: experiment.config.noise,
        ..RobotModel::default()
    }
}

/// The homing task an experiment evolves on.
pub fn homing_task(experiment: &Experiment) -> HomingTask {
    let model = robot_model(experiment);
    let progress = progress_shaping(experiment, model.geometry.body_radius_m);
    HomingTask {
        mazes: experiment
            .evolution_mazes
            .iter()
            .map(|m| m.maze.clone())
            .collect(),
        model,
        trajectory_stride_steps: experiment.config.episode.trajectory_stride_steps,
        aggregate: experiment.config.evolution.aggregate,
        progress,
    }
}

/// The progress bonus' weight and each evolution maze's distance field (for a robot of
/// `radius_m`), when it is on.
fn progress_shaping(experiment: &Experiment, radius_m: f64) -> Option<ProgressShaping> {
    let weight = experiment.config.evolution.progress_bonus;
    (weight > 0.0).then(|| ProgressShaping {
        weight,
        fields: experiment
            .evolution_mazes
            .iter()
            .map(|m| Arc::new(DistanceField::new(&m.maze, radius_m)))
            .collect(),
    })
}

/// The seed of run `run`.
pub fn run_seed(experiment_seed: u64, run: usize) -> u64 {
    derive_seed(experiment_seed, &[run as u64])
}

/// How [`run_with`] treats the threads it starts; results never depend on it.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RunOptions {
    /// Nice value for the evaluation and run threads (`None`: inherit). The GUI sets
    /// [`crate::priority::GUI_EVOLUTION_NICE`] so that drawing and input are served first.
    pub thread_nice: Option<i32>,
}

impl RunOptions {
    /// Gives the calling thread these options' priority (nothing when `thread_nice` is unset).
    pub fn apply_to_current_thread(self) {
        if let Some(n) = self.thread_nice {
            crate::priority::set_current_thread_nice(n);
        }
    }
}

/// Runs the whole experiment: `control` pauses, steps or stops it between generations;
/// `on_event` sees every event as it happens.
///
/// # Errors
/// When the engine cannot start (bad parameters, no threads).
pub fn run(
    experiment: &Experiment,
    control: &RunControl,
    on_event: impl FnMut(&Event),
) -> Result<Outcome, EngineError> {
    run_with(experiment, control, RunOptions::default(), on_event)
}

/// [`run`] with [`RunOptions`] for its threads.
///
/// # Errors
/// When the engine cannot start (bad parameters, no threads).
pub fn run_with(
    experiment: &Experiment,
    control: &RunControl,
    options: RunOptions,
    mut on_event: impl FnMut(&Event),
) -> Result<Outcome, EngineError> {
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
    let mut outcome = Outcome::default();
    let concurrent = cfg.concurrent_runs.max(1);
    let (tx, rx) = std::sync::mpsc::channel::<Event>();
    let mut next_run = 0;
    while next_run < cfg.runs && !outcome.interrupted {
        let wave: Vec<usize> = (next_run..cfg.runs.min(next_run + concurrent)).collect();
        next_run += wave.len();
        let results: Vec<Result<(RunResult, bool), EngineError>> = std::thread::scope(|scope| {
            let handles: Vec<_> = wave
                .iter()
                .map(|&run| {
                    let tx = tx.clone();
                    let (task, pool) = (task.clone(), pool.clone());
                    std::thread::Builder::new()
                        .name(format!("rf-homing-run-{run}"))
                        .spawn_scoped(scope, move || {
                            options.apply_to_current_thread();
                            run_one(experiment, task, pool, run, control, &tx)
                        })
                })
                .collect();
            // Forward events as they come, until every run of the wave has hung up.
            let mut open = handles.len();
            while open > 0 {
                match rx.recv() {
                    Ok(Event::RunFinished { run }) => {
                        open -= 1;
                        on_event(&Event::RunFinished { run });
                    }
                    Ok(e) => on_event(&e),
                    Err(_) => break,
                }
            }
            handles
                .into_iter()
                .map(|h| match h {
                    Ok(h) => h.join().unwrap_or_else(|_| {
                        Err(EngineError::Params("a run thread panicked".into()))
                    }),
                    Err(e) => Err(EngineError::Params(format!(
                        "cannot start a run thread: {e}"
                    ))),
                })
                .collect()
        });
        for r in results {
            let (result, interrupted) = r?;
            outcome.episodes += result.evaluations * episodes_per_evaluation;
            outcome.interrupted |= interrupted;
            outcome.runs.push(result);
        }
    }
    outcome.runs.sort_by_key(|r| r.run);
    let fronts: Vec<Vec<Vec<f64>>> = outcome
        .runs
        .iter()
        .map(|r| r.front.iter().map(|m| m.objectives.clone()).collect())
        .collect();
    outcome.global_front = merge_fronts(&fronts, &task.senses());
    if cfg.robustness.enabled && !outcome.interrupted && !control.is_stopped() {
        let candidates = candidates(&outcome);
        let results = run_protocol(
            &candidates,
            &experiment.test_mazes,
            &task.model,
            cfg.robustness.trials,
            derive_seed(cfg.seed, &[u64::MAX, 0x7e57]),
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

/// One run, on its own thread: sends its events, then `RunFinished`; returns its result and
/// whether it was stopped early.
fn run_one(
    experiment: &Experiment,
    task: Arc<HomingTask>,
    pool: Arc<rayon::ThreadPool>,
    run: usize,
    control: &RunControl,
    tx: &std::sync::mpsc::Sender<Event>,
) -> Result<(RunResult, bool), EngineError> {
    let cfg = &experiment.config;
    let seed = run_seed(cfg.seed, run);
    let mut result = RunResult {
        run,
        seed,
        evaluations: 0,
        generations: 0,
        front: Vec::new(),
    };
    let mut interrupted = false;
    let engine = Engine::with_pool(task, cfg.algorithm_config(), seed, pool);
    let mut engine = match engine {
        Ok(e) => e,
        Err(e) => {
            let _ = tx.send(Event::RunFinished { run });
            return Err(e);
        }
    };
    // A send fails only when the receiver is gone; the run then simply ends.
    let _ = tx.send(Event::RunStarted { run, seed });
    for _ in 0..=cfg.generations {
        if !control.wait_turn() {
            interrupted = true;
            break;
        }
        let report = Arc::new(engine.step());
        result.evaluations = report.evaluations;
        result.generations = report.generation;
        result.front = report.front.clone();
        let _ = tx.send(Event::Generation { run, report });
    }
    let _ = tx.send(Event::RunFinished { run });
    Ok((result, interrupted))
}

/// Every final-front controller of every run, as robustness candidates.
pub fn candidates(outcome: &Outcome) -> Vec<Candidate> {
    outcome
        .runs
        .iter()
        .flat_map(|r| {
            r.front.iter().map(|m| Candidate {
                run: r.run,
                id: m.id,
                fitness: m.objectives[0],
                hidden: m.objectives[1] as usize,
                genome: m.genome.clone(),
            })
        })
        .collect()
}
