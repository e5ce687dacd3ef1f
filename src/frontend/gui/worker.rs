//! The evolution worker: an experiment session on a named background thread, sending its events and warnings to the UI over a channel.

use std::sync::Arc;
use std::sync::mpsc::{Receiver, Sender, channel};
use std::thread::JoinHandle;

use crate::experiment::priority::GUI_EVOLUTION_NICE;
use crate::experiment::runner::{Event, Outcome, RunOptions};
use crate::model::evo::{RunControl, RunState};
use crate::session::{Notice, Session};

/// What the worker tells the UI.
#[derive(Debug)]
pub enum WorkerMsg {
    /// An experiment event.
    Event(Event),
    /// Something went wrong that does not stop the experiment (a Rerun viewer gone, …).
    Warning(String),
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
    /// Starts the session; `wake` is called after each message (the UI's `request_repaint`).
    ///
    /// # Errors
    /// When the thread cannot start.
    pub fn start(
        session: Session,
        paused: bool,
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
            .spawn(move || work(session, &c, &tx, &wake))?;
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

fn work(session: Session, control: &RunControl, tx: &Sender<WorkerMsg>, wake: &(impl Fn() + Send)) {
    let options = RunOptions {
        thread_nice: Some(GUI_EVOLUTION_NICE),
        threads: None,
    };
    options.apply_to_current_thread();
    // A send fails only when the UI is gone; the session then simply runs out.
    let result = session.run(control, options, |notice| {
        let msg = match notice {
            Notice::Event(e) => WorkerMsg::Event(e.clone()),
            Notice::Warning(w) => WorkerMsg::Warning(w),
        };
        let _ = tx.send(msg);
        wake();
    });
    let _ = tx.send(WorkerMsg::Finished(
        result
            .map(|f| Box::new(f.outcome))
            .map_err(|e| e.to_string()),
    ));
    wake();
}
