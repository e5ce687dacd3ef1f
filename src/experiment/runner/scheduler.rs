//! The scheduler: an experiment's runs started a wave at a time on a shared thread pool, their events forwarded in order, then the robustness protocol in checkpointed batches.

use std::collections::BTreeMap;
use std::sync::Arc;
use std::time::Instant;

use rayon::prelude::*;

use super::checkpoints::{Checkpoints, Resume};
use super::events::{Event, Outcome, RunError};
use super::run::{RunParts, run_one};
use super::shard::ShardSpec;
use crate::experiment::config::Experiment;
use crate::experiment::config::{MazeFamilies, TestedControllers};
use crate::experiment::generation::{RunContext, RunRecord};
use crate::experiment::records::{ControllerKey, FrontController, GeneratedOrigin, Origin};
use crate::experiment::robustness::{Protocol, RobustnessResults, Trial, TrialJob, summarise};
use crate::experiment::training::TrainingMazes;
use crate::experiment::validation::Validation;
use crate::model::evo::RunControl;
use crate::model::rng::derive_seed;

/// How [`run_experiment`] runs: control, thread options, checkpoints, what to resume from,
/// and which runs.
pub struct Setup<'a> {
    /// Pause, step, stop between generations (and between robustness batches).
    pub control: &'a RunControl,
    /// Thread priority.
    pub options: RunOptions,
    /// Where checkpoints go (`None`: nowhere).
    pub checkpoints: Option<&'a dyn Checkpoints>,
    /// What to start from.
    pub resume: Resume,
    /// The shard to run (`None`: every run of the experiment).
    pub shard: Option<ShardSpec>,
}

impl<'a> Setup<'a> {
    /// Every run, from scratch, no checkpoints.
    pub fn new(control: &'a RunControl) -> Self {
        Self {
            control,
            options: RunOptions::default(),
            checkpoints: None,
            resume: Resume::default(),
            shard: None,
        }
    }
}

/// Robustness trials run between two checks of the stop switch and two checkpoints (a
/// second or so of work on two cores).
pub const ROBUSTNESS_BATCH_TRIALS: usize = 64;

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
        algorithm: experiment.config.algorithm,
        mazes: experiment
            .evolution_mazes
            .iter()
            .map(|m| m.stem.clone())
            .collect(),
        generated: experiment
            .config
            .evolution
            .generated
            .as_ref()
            .map(|g| GeneratedOrigin {
                count: g.total_count(),
                kind: g.spec.kind,
                resample_every: g.resample_every,
            }),
        init_from: experiment.config.evolution.init_from.clone(),
    }
}

/// How [`run_with`] treats the threads it starts; results never depend on it.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RunOptions {
    /// Nice value for the evaluation and run threads (`None`: inherit). The GUI sets
    /// [`crate::experiment::priority::GUI_EVOLUTION_NICE`] so that drawing and input are served first.
    pub thread_nice: Option<i32>,
    /// Evaluation threads instead of the configuration's (a resumed run or a cluster job on
    /// another machine); the configuration, and so the results, stay as they are.
    pub threads: Option<usize>,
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
/// When the evaluation threads cannot start.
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
/// When the evaluation threads cannot start.
pub fn run_with(
    experiment: &Experiment,
    control: &RunControl,
    options: RunOptions,
    on_event: impl FnMut(&Event),
) -> Result<Outcome, RunError> {
    let setup = Setup {
        options,
        ..Setup::new(control)
    };
    run_experiment(experiment, setup, on_event)
}

/// Runs an experiment as `setup` says: its runs (all, or a shard's), each from its checkpoint
/// when there is one, then the robustness protocol on their fronts (skipping trials already
/// run). A run that fails stops the experiment and is reported in [`Outcome::failures`], with
/// everything done so far kept.
///
/// # Errors
/// When the evaluation threads cannot start.
pub fn run_experiment(
    experiment: &Experiment,
    setup: Setup<'_>,
    mut on_event: impl FnMut(&Event),
) -> Result<Outcome, RunError> {
    let started = Instant::now();
    let cfg = &experiment.config;
    let control = setup.control;
    let options = setup.options;
    let training = TrainingMazes::new(experiment);
    let validation = Validation::new(experiment)?;
    let task = training.named_task().clone();
    let episodes_per_evaluation = training.episodes_per_evaluation();
    let pool = Arc::new(
        rayon::ThreadPoolBuilder::new()
            .num_threads(options.threads.unwrap_or(cfg.threads))
            .thread_name(|i| format!("rf-homing-eval-{i}"))
            .start_handler(move |_| options.apply_to_current_thread())
            .build()?,
    );
    let origin = origin(experiment);
    let mut outcome = Outcome::default();
    let concurrent = cfg.concurrent_runs.max(1);
    let all_runs: Vec<usize> = setup
        .shard
        .map_or_else(|| (0..cfg.runs).collect(), |s| s.runs(cfg.runs));
    outcome.shard = setup.shard;
    let resume = &setup.resume;
    let checkpoints = setup.checkpoints;
    for wave in all_runs.chunks(concurrent) {
        if outcome.interrupted {
            break;
        }
        let results: Vec<Result<(RunRecord, bool), RunError>> = std::thread::scope(|scope| {
            // Each run thread holds a sender; when every one of them has ended (normally or
            // in a panic) the channel closes and the loop below ends: no wait can hang.
            let (tx, rx) = std::sync::mpsc::channel::<Event>();
            let handles: Vec<_> = wave
                .iter()
                .map(|&run| {
                    let tx = tx.clone();
                    let pool = pool.clone();
                    let training = &training;
                    let context = RunContext {
                        run,
                        seed: run_seed(cfg.seed, run),
                        origin: origin.clone(),
                        objectives: task.objectives.clone(),
                        kind: task.kind,
                    };
                    let from = resume.runs.get(&run);
                    let validation = validation.as_ref();
                    let handle = std::thread::Builder::new()
                        .name(format!("rf-homing-run-{run}"))
                        .spawn_scoped(scope, move || {
                            options.apply_to_current_thread();
                            let r = run_one(
                                experiment,
                                RunParts {
                                    training,
                                    pool,
                                    context: &context,
                                    from,
                                    checkpoints,
                                    validation,
                                },
                                control,
                                &tx,
                            );
                            if r.is_err() {
                                // One run failing ends the experiment: the others stop at
                                // their next generation, checkpointed.
                                control.stop();
                            }
                            r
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
                        control.stop();
                        Err(RunError::Thread {
                            run,
                            message: format!("its thread panicked: {}", panic_message(&panic)),
                        })
                    }),
                    Err(e) => {
                        control.stop();
                        Err(RunError::Thread {
                            run,
                            message: format!("cannot start its thread: {e}"),
                        })
                    }
                })
                .collect()
        });
        for r in results {
            match r {
                Ok((record, interrupted)) => {
                    outcome.episodes +=
                        record.evaluations * episodes_per_evaluation + record.validation_episodes;
                    outcome.interrupted |= interrupted;
                    outcome.runs.push(record);
                }
                Err(e) => {
                    outcome.failures.push(e.to_string());
                    outcome.interrupted = true;
                }
            }
        }
    }
    outcome.runs.sort_by_key(|r| r.run);
    // On (F1, F2) whatever else a run optimised: novelties of different runs do not compare.
    outcome.global_front = global_front(&outcome.runs);
    if cfg.robustness.enabled && !outcome.interrupted && !control.is_stopped() {
        // A shard tests every front it holds (the global front is the merge's to know).
        let tested = match setup.shard {
            None => cfg.robustness.controllers,
            Some(_) => TestedControllers::Runs,
        };
        let controllers = tested_controllers(tested, &outcome.runs, &outcome.global_front);
        let protocol = Protocol {
            controllers: &controllers,
            mazes: &experiment.test_mazes,
            model: &task.model,
            trials: cfg.robustness.trials,
            seed: robustness_seed(cfg.seed),
            stride_steps: cfg.episode.trajectory_stride_steps,
        };
        let (results, complete) = run_robustness(
            &protocol,
            &pool,
            &resume.trials,
            control,
            checkpoints,
            &mut outcome.failures,
        );
        // Every trial is an episode of this experiment, whether run now or before a resume.
        outcome.episodes += results.trials.len() as u64;
        outcome.interrupted |= !complete;
        let results = Arc::new(results);
        on_event(&Event::Robustness(results.clone()));
        outcome.robustness = Some(results);
    }
    outcome.wall_time_secs = started.elapsed().as_secs_f64();
    Ok(outcome)
}

/// The protocol in batches, skipping the trials already done: returns the results (over the
/// trials done, when stopped early) and whether every trial is done.
pub fn run_robustness(
    protocol: &Protocol<'_>,
    pool: &rayon::ThreadPool,
    done: &[Trial],
    control: &RunControl,
    checkpoints: Option<&dyn Checkpoints>,
    failures: &mut Vec<String>,
) -> (RobustnessResults, bool) {
    let jobs = protocol.jobs();
    let key = |t: &Trial| (t.controller, t.maze.clone(), t.trial);
    let mut by_job: BTreeMap<(ControllerKey, String, usize), Trial> =
        done.iter().map(|t| (key(t), t.clone())).collect();
    let job_key = |j: &TrialJob| {
        (
            protocol.controllers[j.controller].key,
            protocol.mazes[j.maze].stem.clone(),
            j.trial,
        )
    };
    let todo: Vec<TrialJob> = jobs
        .iter()
        .copied()
        .filter(|j| !by_job.contains_key(&job_key(j)))
        .collect();
    let mut complete = true;
    for batch in todo.chunks(ROBUSTNESS_BATCH_TRIALS) {
        if control.is_stopped() {
            complete = false;
            break;
        }
        let trials: Vec<Trial> =
            pool.install(|| batch.par_iter().map(|&j| protocol.run(j)).collect());
        if let Some(c) = checkpoints
            && let Err(e) = c.save_trials(&trials)
        {
            failures.push(format!("robustness checkpoint: {e}"));
            complete = false;
        }
        for t in trials {
            by_job.insert(key(&t), t);
        }
        if !complete {
            break;
        }
    }
    let trials: Vec<Trial> = jobs
        .iter()
        .filter_map(|j| by_job.remove(&job_key(j)))
        .collect();
    (
        summarise(trials, protocol.mazes, protocol.controllers),
        complete,
    )
}

/// What a panic carried, in words.
pub fn panic_message(panic: &Box<dyn std::any::Any + Send>) -> String {
    panic
        .downcast_ref::<&str>()
        .map(|s| (*s).to_owned())
        .or_else(|| panic.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "(no message)".to_owned())
}

/// The runs' global front ([`crate::experiment::validation::merge`]: on validation success
/// when every front controller was validated, else the non-dominated union on (F1, F2)).
pub fn global_front(runs: &[RunRecord]) -> Vec<FrontController> {
    let fronts: Vec<&[FrontController]> = runs.iter().map(|r| r.front.as_slice()).collect();
    crate::experiment::validation::merge(&fronts)
}

/// Every final-front controller of every run, in run order: the robustness candidates.
pub fn front_controllers(runs: &[RunRecord]) -> Vec<FrontController> {
    runs.iter().flat_map(|r| r.front.iter().cloned()).collect()
}

/// The controllers the robustness tests take (`robustness.controllers`): every run's final
/// front, in run order, or the global front (`global`) alone.
pub fn tested_controllers(
    tested: TestedControllers,
    runs: &[RunRecord],
    global: &[FrontController],
) -> Vec<FrontController> {
    match tested {
        TestedControllers::Runs => front_controllers(runs),
        TestedControllers::Global => global.to_vec(),
    }
}
