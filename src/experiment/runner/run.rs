//! One run's loop on its own thread: restore or start its engine, step it generation by generation (checkpoint when due, then event), resample its training mazes, validate its final front.

use std::sync::Arc;

use super::checkpoints::{Checkpoints, RunCheckpoint};
use super::events::{Event, RunError, ValidatedFront};
use crate::experiment::config::Experiment;
use crate::experiment::generation::{GenerationRecord, RunContext, RunRecord};
use crate::experiment::records::HomingArtifact;
use crate::experiment::training::TrainingMazes;
use crate::experiment::validation::{HallEntry, Validation, ValidationError};
use crate::model::evo::{Engine, GenerationReport, Individual, IndividualState, RunControl};

/// What a run thread needs besides the experiment.
pub(super) struct RunParts<'a> {
    pub(super) training: &'a TrainingMazes<'a>,
    pub(super) pool: Arc<rayon::ThreadPool>,
    pub(super) context: &'a RunContext,
    pub(super) from: Option<&'a RunCheckpoint>,
    pub(super) checkpoints: Option<&'a dyn Checkpoints>,
    pub(super) validation: Option<&'a Validation>,
}

/// One run, on its own thread: restores its checkpoint if it has one, then sends its events
/// (a checkpoint, when due, saved before each generation's, and the last generation's state
/// saved when its generations end), then `RunFinished`; returns its record and whether it was
/// stopped early.
pub(super) fn run_one(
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
        let checkpoint_error = |source| RunError::Checkpoint { run, source };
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
            archive: None,
            qd: None,
        };
        if let Some(report) = engine.last_report() {
            let g = GenerationRecord::from_report(context, &report)
                .map_err(|source| RunError::Record { run, source })?;
            record.front = g.front;
            record.qd = g.archive.as_ref().map(|a| a.metrics());
            record.archive = g.archive;
        }
        let first = engine.generation().map_or(0, |g| g + 1);
        let mut interrupted = false;
        // A generation done whose checkpoint was not due.
        let mut unsaved = false;
        let checkpoint = |engine: &Engine<_>, history: &Vec<_>, hall: &Vec<_>| RunCheckpoint {
            run,
            seed: context.seed,
            engine: engine.snapshot(),
            history: history.clone(),
            hall_of_fame: hall.clone(),
        };
        // A step that failed: the engine is still at its last generation, whose state is saved
        // before the run ends with the failure — unless the training mazes were changed for
        // the step (the population then scored in mazes its generation does not draw).
        let mut failure = None;
        for g in first..=cfg.generations {
            if unsaved
                && control.would_wait()
                && let Some(c) = checkpoints
            {
                // Paused (in the GUI): the state it pauses in is saved, not left for later.
                c.save_run(checkpoint(&engine, &history, &hall))
                    .map_err(checkpoint_error)?;
                unsaved = false;
            }
            if !control.wait_turn() {
                interrupted = true;
                break;
            }
            let stepped = (|| {
                if training.epoch(g) != epoch {
                    let (task, next) = training
                        .task(context.seed, training.epoch(g))
                        .map_err(sample_error)?;
                    unsaved = false;
                    engine.change_problem(task).map_err(engine_error)?;
                    (epoch, sample) = (training.epoch(g), next);
                }
                engine.step().map_err(engine_error)
            })();
            let report = match stepped {
                Ok(report) => report,
                Err(e) => {
                    failure = Some(e);
                    break;
                }
            };
            let mut generation = GenerationRecord::from_report(context, &report)
                .map_err(|source| RunError::Record { run, source })?;
            generation.sample.clone_from(&sample);
            history.push(generation.history_row());
            if hall_every > 0 && g % hall_every == 0 {
                keep_front(&mut hall, &report, engine.population(), g);
            }
            if let Some(c) = checkpoints {
                if c.due(run) {
                    c.save_run(checkpoint(&engine, &history, &hall))
                        .map_err(checkpoint_error)?;
                    unsaved = false;
                } else {
                    unsaved = true;
                }
            }
            record.evaluations = generation.evaluations;
            record.generations = generation.generation;
            record.front.clone_from(&generation.front);
            record.archive.clone_from(&generation.archive);
            record.qd = generation.archive.as_ref().map(|a| a.metrics());
            let g = generation.generation;
            let _ = tx.send(Event::Generation(Arc::new(generation)));
            crate::experiment::faults::after_generation(run, g);
        }
        // What a resume would start from is on disk before the run goes on or ends: its last
        // generation's state (also when a step failed; the step's error is the run's then).
        if let Some(c) = checkpoints {
            let saved = if unsaved {
                c.save_run(checkpoint(&engine, &history, &hall))
            } else {
                Ok(())
            }
            .and_then(|()| c.flush_run(run));
            if failure.is_none() {
                saved.map_err(checkpoint_error)?;
            }
        }
        if let Some(e) = failure {
            return Err(e);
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
