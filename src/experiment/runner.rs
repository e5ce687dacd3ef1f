//! The experiment runner: several independent runs of the engine on the homing task, then the robustness protocol, as one stream of typed events for the GUI, the Rerun logger and the results writer.

use std::collections::BTreeMap;
use std::sync::Arc;
use std::time::Instant;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::config::Experiment;
use super::records::{
    ControllerKey, FrontController, GenerationRecord, HistoryRow, HomingArtifact, Origin,
    RecordError, RunContext, RunRecord,
};
use super::robustness::{Protocol, RobustnessResults, Trial, TrialJob, summarise};
use super::training::TrainingMazes;
use super::validation::{HallEntry, Validation, ValidationError};
use crate::model::evo::{
    Engine, EngineError, EngineState, GenerationReport, Individual, IndividualState, RunControl,
};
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
    /// A run's final front, drawn afresh on the validation mazes (`evolution.validation`),
    /// after its last generation and before it ends.
    Validated(Arc<ValidatedFront>),
    /// A run ended (normally or stopped).
    RunFinished {
        /// 0-based.
        run: usize,
    },
    /// The robustness protocol finished.
    Robustness(Arc<RobustnessResults>),
}

/// A run's final front chosen on the validation mazes ([`crate::experiment::validation`]).
#[derive(Clone, Debug)]
pub struct ValidatedFront {
    /// The run.
    pub run: usize,
    /// Its last generation (its front's members may come from earlier ones' fronts).
    pub generation: usize,
    /// Validation mazes its candidates drove in.
    pub mazes: usize,
    /// Candidates validated: the last population and the hall of fame's others.
    pub candidates: usize,
    /// The front, each with its evolved score and its validation.
    pub front: Vec<FrontController>,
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
    /// The validation mazes could not be generated.
    #[error("cannot generate the validation mazes: {0}")]
    ValidationMazes(#[from] crate::model::maze::generate::GenerateError),
    /// A run's final population could not be validated.
    #[error("run {run}: validation: {source}")]
    Validation {
        /// The run.
        run: usize,
        /// Why.
        source: ValidationError,
    },
    /// A run's thread could not start or ended in a panic.
    #[error("run {run}: {message}")]
    Thread {
        /// The run.
        run: usize,
        /// What happened.
        message: String,
    },
}

/// A shard's place in its experiment.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShardSpec {
    /// This shard, 0-based.
    pub index: usize,
    /// Shards in all.
    pub count: usize,
}

impl ShardSpec {
    /// Parses `I/N` (0-based I, as a Slurm array's task id).
    ///
    /// # Errors
    /// Not of that form, or I not below N.
    pub fn parse(text: &str) -> Result<Self, String> {
        let (i, n) = text
            .split_once('/')
            .ok_or_else(|| format!("--shard '{text}': expected I/N, e.g. 0/4"))?;
        let parse = |v: &str| {
            v.trim()
                .parse::<usize>()
                .map_err(|_| format!("--shard '{text}': '{v}' is not a whole number"))
        };
        let (index, count) = (parse(i)?, parse(n)?);
        if count == 0 || index >= count {
            return Err(format!(
                "--shard '{text}': the shard (0-based) must be below the count, and the count at least 1"
            ));
        }
        Ok(Self { index, count })
    }

    /// The runs of an experiment of `runs` runs that this shard holds: every `count`-th, from
    /// `index` (with the seeds they have in the whole experiment).
    pub fn runs(self, runs: usize) -> Vec<usize> {
        (self.index..runs).step_by(self.count.max(1)).collect()
    }
}

/// What an experiment produced.
#[derive(Clone, Debug, Default)]
pub struct Outcome {
    /// Every run that ran (or was restored), in order.
    pub runs: Vec<RunRecord>,
    /// The global front: the non-dominated union of the runs' fronts.
    pub global_front: Vec<FrontController>,
    /// The robustness tests, if they ran (in part, when interrupted).
    pub robustness: Option<Arc<RobustnessResults>>,
    /// Stopped before the end (Ctrl-C, or a failure).
    pub interrupted: bool,
    /// What failed, one line each: a run that could not go on, a checkpoint not written.
    pub failures: Vec<String>,
    /// Wall time, seconds.
    pub wall_time_secs: f64,
    /// Episodes simulated in all.
    pub episodes: u64,
    /// The shard it ran, if it ran one.
    pub shard: Option<ShardSpec>,
}

/// A run's checkpoint, written after each of its generations: its engine's state and its
/// history so far.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunCheckpoint {
    /// The run, 0-based.
    pub run: usize,
    /// Its seed.
    pub seed: u64,
    /// The engine's state after its last generation.
    pub engine: EngineState,
    /// One row per generation so far.
    pub history: Vec<HistoryRow>,
    /// The validation candidates kept from earlier fronts
    /// (`evolution.validation.hall_of_fame_every`), in the order kept.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub hall_of_fame: Vec<HallEntry>,
}

/// Where checkpoints go (the output layer writes them; the runner says when).
pub trait Checkpoints: Sync {
    /// After each generation of a run, from the run's own thread, before its event is sent.
    ///
    /// # Errors
    /// What could not be written, in words.
    fn save_run(&self, checkpoint: &RunCheckpoint) -> Result<(), String>;

    /// After each batch of robustness trials, with that batch.
    ///
    /// # Errors
    /// What could not be written, in words.
    fn save_trials(&self, trials: &[Trial]) -> Result<(), String>;
}

/// What an interrupted experiment had done: its runs' last checkpoints and its finished
/// robustness trials.
#[derive(Clone, Debug, Default)]
pub struct Resume {
    /// By run.
    pub runs: BTreeMap<usize, RunCheckpoint>,
    /// Trials already run, in any order.
    pub trials: Vec<Trial>,
}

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
    let mut mazes: Vec<String> = experiment
        .evolution_mazes
        .iter()
        .map(|m| m.stem.clone())
        .collect();
    if let Some(g) = &experiment.config.evolution.generated {
        mazes.push(format!(
            "{} generated ({}, every {} generations)",
            g.count,
            g.spec.kind.name(),
            g.resample_every
        ));
    }
    Origin {
        algorithm: experiment.config.algorithm_config().name().to_owned(),
        mazes: mazes.join("+"),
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
        let controllers = front_controllers(&outcome.runs);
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
    super::validation::merge(&fronts)
}

/// What a run thread needs besides the experiment.
struct RunParts<'a> {
    training: &'a TrainingMazes<'a>,
    pool: Arc<rayon::ThreadPool>,
    context: &'a RunContext,
    from: Option<&'a RunCheckpoint>,
    checkpoints: Option<&'a dyn Checkpoints>,
    validation: Option<&'a Validation>,
}

/// One run, on its own thread: restores its checkpoint if it has one, then sends its events
/// (a checkpoint written before each generation's), then `RunFinished`; returns its record and
/// whether it was stopped early.
fn run_one(
    experiment: &Experiment,
    parts: RunParts<'_>,
    control: &RunControl,
    tx: &std::sync::mpsc::Sender<Event>,
) -> Result<(RunRecord, bool), RunError> {
    let cfg = &experiment.config;
    let RunParts {
        training,
        pool,
        context,
        from,
        checkpoints,
        validation,
    } = parts;
    let run = context.run;
    // A send fails only when the receiver is gone; the run then simply ends.
    let finished = || {
        let _ = tx.send(Event::RunFinished { run });
    };
    let result = (|| {
        let engine_error = |source| RunError::Engine { run, source };
        let sample_error = |e: crate::model::maze::generate::GenerateError| RunError::Thread {
            run,
            message: format!("cannot generate its training mazes: {e}"),
        };
        let mut history = from.map(|c| c.history.clone()).unwrap_or_default();
        let mut hall = from.map(|c| c.hall_of_fame.clone()).unwrap_or_default();
        let hall_every = cfg
            .evolution
            .validation
            .as_ref()
            .map_or(0, |v| v.hall_of_fame_every);
        let mut epoch = training.epoch(from.and_then(|c| c.engine.generation).unwrap_or(0));
        let (task, mut sample) = training.task(context.seed, epoch).map_err(sample_error)?;
        let mut engine = match from {
            Some(c) => Engine::restore(
                task,
                cfg.algorithm_config(),
                context.seed,
                pool.clone(),
                c.engine.clone(),
            ),
            None => Engine::with_pool(task, cfg.algorithm_config(), context.seed, pool.clone())
                .map(|mut e| {
                    e.seed_initial(experiment.initial_genomes.clone());
                    e
                }),
        }
        .map_err(engine_error)?;
        let _ = tx.send(Event::RunStarted {
            run,
            seed: context.seed,
        });
        let mut record = RunRecord {
            run,
            seed: context.seed,
            evaluations: engine.evaluations(),
            generations: engine.generation().unwrap_or(0),
            front: Vec::new(),
            validation_episodes: 0,
        };
        if let Some(report) = engine.last_report() {
            let g = GenerationRecord::from_report(context, &report)
                .map_err(|source| RunError::Record { run, source })?;
            record.front = g.front;
        }
        let first = engine.generation().map_or(0, |g| g + 1);
        let mut interrupted = false;
        for g in first..=cfg.generations {
            if !control.wait_turn() {
                interrupted = true;
                break;
            }
            if training.epoch(g) != epoch {
                epoch = training.epoch(g);
                let (task, next) = training.task(context.seed, epoch).map_err(sample_error)?;
                engine.change_problem(task).map_err(engine_error)?;
                sample = next;
            }
            let report = engine.step().map_err(engine_error)?;
            let mut generation = GenerationRecord::from_report(context, &report)
                .map_err(|source| RunError::Record { run, source })?;
            generation.sample.clone_from(&sample);
            history.push(generation.history_row());
            if hall_every > 0 && g % hall_every == 0 {
                keep_front(&mut hall, &report, engine.population(), g);
            }
            if let Some(c) = checkpoints {
                c.save_run(&RunCheckpoint {
                    run,
                    seed: context.seed,
                    engine: engine.snapshot(),
                    history: history.clone(),
                    hall_of_fame: hall.clone(),
                })
                .map_err(|message| RunError::Thread {
                    run,
                    message: format!("cannot write its checkpoint: {message}"),
                })?;
            }
            record.evaluations = generation.evaluations;
            record.generations = generation.generation;
            record.front.clone_from(&generation.front);
            let g = generation.generation;
            let _ = tx.send(Event::Generation(Arc::new(generation)));
            super::faults::after_generation(run, g);
        }
        // A finished run (now or before a resume: the same population, the same front).
        if let Some(v) =
            validation.filter(|_| !interrupted && record.generations == cfg.generations)
        {
            let chosen = v.front(
                engine.population(),
                &hall,
                context,
                record.generations,
                &pool,
                &|| control.is_stopped(),
            );
            match chosen {
                Ok((front, candidates)) => {
                    record.front.clone_from(&front);
                    record.validation_episodes = v.episodes_per_run(candidates);
                    let _ = tx.send(Event::Validated(Arc::new(ValidatedFront {
                        run,
                        generation: record.generations,
                        mazes: v.mazes(),
                        candidates,
                        front,
                    })));
                }
                // Stopped while validating: the run ends interrupted, its training front
                // kept; a resume validates it again from its last checkpoint.
                Err(ValidationError::Stopped) => interrupted = true,
                Err(source) => return Err(RunError::Validation { run, source }),
            }
        }
        Ok((record, interrupted))
    })();
    finished();
    result
}

/// Adds a generation's front members to the hall of fame (each id once, in the order met).
fn keep_front(
    hall: &mut Vec<HallEntry>,
    report: &GenerationReport<HomingArtifact>,
    population: &[Individual<HomingArtifact>],
    generation: usize,
) {
    for m in &report.front {
        if hall.iter().any(|h| h.individual.id == m.id) {
            continue;
        }
        if let Some(i) = population.iter().find(|i| i.id == m.id) {
            hall.push(HallEntry {
                generation,
                individual: IndividualState {
                    id: i.id,
                    genome: i.genome.clone(),
                    objectives: i.objectives.clone(),
                    born: i.born,
                    eval_seed: i.eval_seed,
                },
            });
        }
    }
}

/// Every final-front controller of every run, in run order: the robustness candidates.
pub fn front_controllers(runs: &[RunRecord]) -> Vec<FrontController> {
    runs.iter().flat_map(|r| r.front.iter().cloned()).collect()
}
