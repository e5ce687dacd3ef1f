//! The evaluate tab's job: the robustness protocol of `rf-homing evaluate` on the shown front or the selected controller, in any mazes (the editor's included), on a named background thread, counting its trials.

use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::mpsc::{Receiver, TryRecvError, channel};
use std::thread::JoinHandle;

use crate::experiment::mazes::{NamedMaze, expand_maze_refs};
use crate::experiment::records::FrontController;
use crate::experiment::robustness::RobustnessResults;
use crate::model::evo::RunControl;
use crate::session::evaluate::{Evaluated, Evaluation};

/// Which controllers an evaluation drives.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum EvaluateTarget {
    /// Every controller of every run's front shown (live or loaded).
    #[default]
    Front,
    /// The selected controller only.
    Selected,
}

impl EvaluateTarget {
    /// What is missing when there is nothing of this kind to evaluate.
    pub fn missing(self) -> &'static str {
        match self {
            Self::Front => "no front controllers: evolve or load a results folder first",
            Self::Selected => "no controller selected: pick one in the Evolution tab first",
        }
    }
}

/// What an evaluation finished with, as the tab shows it.
#[derive(Clone, Debug)]
pub struct EvaluationShown {
    /// What was evaluated, in words (for the heading).
    pub what: String,
    /// The mazes, in the order of the results.
    pub mazes: Vec<NamedMaze>,
    /// Trials per controller and maze asked for.
    pub trials_per_maze: usize,
    /// The seed.
    pub seed: u64,
    /// The one time limit every maze had, seconds (`None`: each its own).
    pub time_limit_secs: Option<f64>,
    /// The measurements.
    pub results: Arc<RobustnessResults>,
    /// The evaluation and its outcome, to save them as `rf-homing evaluate --out` would.
    pub evaluated: Arc<(Evaluation, Evaluated)>,
    /// Stopped before every trial ran.
    pub interrupted: bool,
    /// Wall-clock seconds it took.
    pub wall_time_secs: f64,
    /// Differs between evaluations: what drawings cached from one are keyed on.
    pub revision: u64,
}

/// An evaluation running in the background.
pub struct EvaluationJob {
    control: Arc<RunControl>,
    done: Arc<AtomicUsize>,
    /// Trials in all.
    pub total_trials: usize,
    rx: Receiver<Result<EvaluationShown, String>>,
    handle: Option<JoinHandle<()>>,
    /// What it evaluates, in words.
    pub what: String,
}

impl EvaluationJob {
    /// Starts `evaluation` on a named thread; `wake` is called when it ends (the UI's
    /// `request_repaint`).
    ///
    /// # Errors
    /// When the thread cannot start.
    pub fn start(
        evaluation: Evaluation,
        what: String,
        time_limit_secs: Option<f64>,
        wake: impl Fn() + Send + 'static,
    ) -> std::io::Result<Self> {
        let control = Arc::new(RunControl::default());
        let done = Arc::new(AtomicUsize::new(0));
        let total_trials = evaluation.total_trials();
        let (tx, rx) = channel();
        let c = control.clone();
        let counted = done.clone();
        let label = what.clone();
        let handle = std::thread::Builder::new()
            .name("rf-homing-evaluate".into())
            .spawn(move || {
                let outcome = evaluation
                    .run_counting(None, None, &c, |_| {}, &counted)
                    .map(|e| EvaluationShown {
                        what: label,
                        mazes: evaluation.mazes.clone(),
                        trials_per_maze: evaluation.trials,
                        seed: evaluation.seed,
                        time_limit_secs,
                        results: e.results.clone(),
                        interrupted: e.summary.interrupted,
                        wall_time_secs: e.summary.wall_time_secs,
                        revision: crate::frontend::gui::raster::next_revision(),
                        evaluated: Arc::new((evaluation.clone(), e)),
                    })
                    .map_err(|e| e.to_string());
                // The UI may be gone; nothing to tell then.
                let _ = tx.send(outcome);
                wake();
            })?;
        Ok(Self {
            control,
            done,
            total_trials,
            rx,
            handle: Some(handle),
            what,
        })
    }

    /// Asks it to stop after the trials in progress.
    pub fn stop(&self) {
        self.control.stop();
    }

    /// Trials finished so far.
    pub fn done_trials(&self) -> usize {
        self.done.load(Ordering::Relaxed)
    }

    /// Whether it was asked to stop.
    pub fn is_stopping(&self) -> bool {
        self.control.state() == crate::model::evo::RunState::Stopped
    }

    /// The outcome, once it ended (then the thread is joined); a thread that died without
    /// one (a panic) is an error that says so, never a wait without end.
    pub fn finished(&mut self) -> Option<Result<EvaluationShown, String>> {
        let outcome = match self.rx.try_recv() {
            Ok(outcome) => outcome,
            Err(TryRecvError::Empty) => return None,
            Err(TryRecvError::Disconnected) => Err(self.handle.take().map_or_else(
                || "the evaluation thread ended without a result".to_owned(),
                |h| match h.join() {
                    Err(panic) => format!(
                        "the evaluation thread panicked: {}",
                        crate::experiment::runner::panic_message(&panic)
                    ),
                    Ok(()) => "the evaluation thread ended without a result".to_owned(),
                },
            )),
        };
        if let Some(h) = self.handle.take() {
            let _ = h.join();
        }
        Some(outcome)
    }
}

impl Drop for EvaluationJob {
    fn drop(&mut self) {
        self.control.stop();
        if let Some(h) = self.handle.take() {
            let _ = h.join();
        }
    }
}

/// The mazes named in the tab's "more mazes" field: bundled names, maze files and folders
/// (every `*.json` in them), separated by commas (a path may hold spaces).
///
/// # Errors
/// A reference that is not a bundled maze, a readable valid maze file, or a folder of them.
pub fn extra_mazes(text: &str, time_limit: Option<f64>) -> Result<Vec<NamedMaze>, String> {
    let references: Vec<String> = text
        .split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .map(str::to_owned)
        .collect();
    expand_maze_refs(&references, time_limit).map_err(|e| e.to_string())
}

/// The words for what an evaluation drives.
pub fn describe(controllers: &[FrontController]) -> String {
    match controllers {
        [c] => format!(
            "{} ({} hidden, F1 {:.1})",
            c.key, c.score.hidden_neurons, c.score.f1
        ),
        cs => format!("{} front controllers", cs.len()),
    }
}
