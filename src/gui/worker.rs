//! The evolution worker: the same experiment runner as headless mode, on a named background thread, sending its events to the UI over a channel.

use std::sync::Arc;
use std::sync::mpsc::{Receiver, Sender, channel};
use std::thread::JoinHandle;

use crate::config::Experiment;
use crate::evo::{RunControl, RunState};
use crate::experiment::{self, Event, Outcome};
use crate::rerun_log::RerunLogger;

/// What the worker tells the UI.
#[derive(Debug)]
pub enum WorkerMsg {
    /// An experiment event.
    Event(Event),
    /// The experiment ended.
    Finished(Result<Box<Outcome>, String>),
}

/// A running (or finished) experiment in the background.
pub struct Worker {
    control: Arc<RunControl>,
    rx: Receiver<WorkerMsg>,
    handle: Option<JoinHandle<()>>,
}

impl Worker {
    /// Starts evolving; `wake` is called after each message (the UI's `request_repaint`).
    ///
    /// # Errors
    /// When the thread cannot start.
    pub fn start(
        experiment: Experiment,
        paused: bool,
        logger: Option<RerunLogger>,
        wake: impl Fn() + Send + 'static,
    ) -> std::io::Result<Self> {
        let control = Arc::new(RunControl::new(if paused {
            RunState::Paused { steps: 0 }
        } else {
            RunState::Running
        }));
        let (tx, rx) = channel();
        let c = control.clone();
        let handle = std::thread::Builder::new()
            .name("rf-homing-evolution".into())
            .spawn(move || work(&experiment, &c, logger, &tx, &wake))?;
        Ok(Self {
            control,
            rx,
            handle: Some(handle),
        })
    }

    /// The run switch.
    pub fn control(&self) -> &RunControl {
        &self.control
    }

    /// Every message waiting, without blocking.
    pub fn drain(&self) -> Vec<WorkerMsg> {
        self.rx.try_iter().collect()
    }

    /// Whether the thread has ended.
    pub fn is_finished(&self) -> bool {
        self.handle.as_ref().is_none_or(JoinHandle::is_finished)
    }

    /// Stops after the current generation and waits for the thread.
    pub fn stop_and_join(&mut self) {
        self.control.stop();
        if let Some(h) = self.handle.take() {
            let _ = h.join();
        }
    }
}

impl Drop for Worker {
    fn drop(&mut self) {
        self.stop_and_join();
    }
}

fn work(
    experiment: &Experiment,
    control: &RunControl,
    logger: Option<RerunLogger>,
    tx: &Sender<WorkerMsg>,
    wake: &(impl Fn() + Send),
) {
    if let Some(l) = &logger {
        let _ = l.log_mazes(&experiment.all_mazes());
    }
    let stem = experiment
        .evolution_mazes
        .first()
        .map_or_else(String::new, |m| m.stem.clone());
    let options = experiment::RunOptions {
        thread_nice: Some(crate::priority::GUI_EVOLUTION_NICE),
    };
    options.apply_to_current_thread();
    let result = experiment::run_with(experiment, control, options, |event| {
        if let Some(l) = &logger {
            let _ = l.log_event(event, &stem);
        }
        let _ = tx.send(WorkerMsg::Event(event.clone()));
        wake();
    });
    if let (Some(l), Ok(outcome)) = (&logger, &result) {
        let _ = l.log_outcome(outcome);
    }
    if let Some(l) = logger {
        l.finish();
    }
    let _ = tx.send(WorkerMsg::Finished(
        result.map(Box::new).map_err(|e| e.to_string()),
    ));
    wake();
}
