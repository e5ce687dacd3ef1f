//! One experiment with its sinks open — the results folder, the Rerun recording, progress — and the fan-out of its events with one error policy; headless mode and the GUI are two front-ends on it.
//!
//! The policy, the same for both: input that cannot be used (a bad config, an uncreatable
//! results folder or `.rrd`) is refused before anything runs; a Rerun viewer that cannot be
//! reached, or a recording that fails later, is a warning (the experiment goes on, the first
//! failure is reported, once); results that cannot be written fail the experiment.

use std::path::PathBuf;

use crate::experiment::config::{ConfigError, Experiment, Overrides};
use crate::experiment::records::GenerationRecord;
use crate::experiment::runner::{self, Event, Outcome, RunOptions};
use crate::model::evo::RunControl;
use crate::output::report;
use crate::output::rerun_log::{Destination, RerunLogger, check_save_path};
use crate::output::results::{ResultsWriter, Summary};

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
    pub fn experiment(&self) -> Result<Experiment, ConfigError> {
        Experiment::load(self.config.as_deref(), &self.overrides)
    }
}

/// Where a session's data goes.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Sinks {
    /// The results folder (`None`: no results on disk).
    pub out_dir: Option<PathBuf>,
    /// The Rerun recording (`None`: none).
    pub rerun: Option<Destination>,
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
            Event::RunStarted { .. } => {}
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

/// One experiment, its sinks open.
pub struct Session {
    experiment: Experiment,
    writer: Option<ResultsWriter>,
    logger: Option<RerunLogger>,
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

impl Session {
    /// Opens the sinks: creates the results folder and the recording. A viewer that cannot be
    /// reached is a warning; an `.rrd` or a results folder that cannot be created is bad input.
    ///
    /// # Errors
    /// [`SessionError::BadInput`] naming the path.
    pub fn open(
        experiment: Experiment,
        sinks: &Sinks,
        mut notice: impl FnMut(Notice<'_>),
    ) -> Result<Self, SessionError> {
        let logger = match &sinks.rerun {
            None => None,
            Some(d) => {
                if let Destination::Save(p) = d {
                    check_save_path(p).map_err(|e| SessionError::BadInput(e.to_string()))?;
                }
                match RerunLogger::new(d) {
                    Ok(l) => Some(l),
                    Err(e) => match d {
                        Destination::Save(p) => {
                            return Err(SessionError::BadInput(format!(
                                "--rerun-save '{}': {e}",
                                p.display()
                            )));
                        }
                        _ => {
                            notice(Notice::Warning(format!(
                                "no Rerun viewer reached ({e}); going on without live streaming"
                            )));
                            None
                        }
                    },
                }
            }
        };
        let writer = match &sinks.out_dir {
            None => None,
            Some(dir) => Some(
                ResultsWriter::create(dir).map_err(|e| SessionError::BadInput(e.to_string()))?,
            ),
        };
        Ok(Self {
            experiment,
            writer,
            logger,
        })
    }

    /// The experiment.
    pub fn experiment(&self) -> &Experiment {
        &self.experiment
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
        let result = runner::run_with(&experiment, control, options, |event| {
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
        let close = |logger: Option<RerunLogger>| {
            if let Some(l) = logger {
                l.finish();
            }
        };
        let outcome = match (result, history_error) {
            (Ok(o), None) => o,
            (_, Some(e)) => {
                close(logger);
                return Err(SessionError::Failed(e));
            }
            (Err(e), None) => {
                close(logger);
                return Err(SessionError::Failed(e.to_string()));
            }
        };
        let summary = match writer {
            Some(w) => {
                let dir = w.dir().to_owned();
                match w.finish(&experiment, &outcome) {
                    Ok(s) => {
                        write_figures_and_report(&dir, &experiment, &outcome, &s, &mut notice);
                        Some(s)
                    }
                    Err(e) => {
                        close(logger);
                        return Err(SessionError::Failed(e.to_string()));
                    }
                }
            }
            None => None,
        };
        if let Some(l) = &logger {
            rerun.check(l.log_outcome(&outcome), &mut notice);
        }
        close(logger);
        Ok(Finished { outcome, summary })
    }
}

/// The figures and `REPORT.md` beside the summary; failures are warnings (the results are
/// already on disk).
fn write_figures_and_report(
    dir: &std::path::Path,
    experiment: &Experiment,
    outcome: &Outcome,
    summary: &Summary,
    notice: &mut impl FnMut(Notice<'_>),
) {
    let figures = crate::output::figures::write_all(dir, experiment, outcome).unwrap_or_else(|e| {
        notice(Notice::Warning(format!("figures: {e}")));
        Vec::new()
    });
    let figure_refs: Vec<(&str, &str)> = figures
        .iter()
        .map(|(a, b)| (a.as_str(), b.as_str()))
        .collect();
    if let Err(e) = report::write_report(dir, summary, &figure_refs) {
        notice(Notice::Warning(format!("REPORT.md: {e}")));
    }
}
