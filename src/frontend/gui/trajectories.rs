//! The paths of front controllers that have none (a results folder keeps no trajectories, nor does a hall-of-fame member chosen on validation): each driven once in its experiment's evolution mazes on a named thread (`rf-homing-trajectories`), through the same checked experiment construction as the session, and handed back to the view.

use std::path::PathBuf;
use std::sync::Arc;
use std::sync::mpsc::{Receiver, TryRecvError, channel};
use std::thread::JoinHandle;

use crate::experiment::config::{ConfigSource, Experiment, ExperimentConfig};
use crate::experiment::mazes::{NamedMaze, resolve_maze};
use crate::experiment::records::{ControllerKey, FrontController, HomingArtifact};
use crate::experiment::task::homing_task;
use crate::model::evo::Problem;
use crate::output::checkpoint;

use crate::model::rng::derive_seed;

/// The noise seed a loaded controller is replayed with for the trajectory view: derived from
/// its run's seed and its id, so the same folder always draws the same paths.
pub fn trajectory_replay_seed(c: &FrontController) -> u64 {
    derive_seed(c.run_seed, &[c.key.id])
}

/// Where the experiment the paths are driven in comes from.
#[derive(Clone, Debug)]
pub enum TrajectorySource {
    /// A results folder: the experiment as its checkpoint keeps it (its mazes' contents as
    /// they were run, as `--resume` rebuilds it) when it has one, else its configuration with
    /// its mazes looked up again.
    Folder {
        /// The folder.
        dir: PathBuf,
        /// Its configuration (`summary.json`'s).
        config: Box<ExperimentConfig>,
    },
    /// A configuration: the live experiment's, or the settings' (a controller file loaded
    /// alone).
    Config(Box<ExperimentConfig>),
}

impl TrajectorySource {
    /// The experiment, checked as the session checks it; only its evolution mazes are needed.
    ///
    /// # Errors
    /// What is wrong with the configuration or its mazes, in words.
    pub fn experiment(&self) -> Result<Experiment, String> {
        let config = match self {
            Self::Folder { dir, config } => {
                if checkpoint::exists(dir)
                    && let Ok(loaded) = checkpoint::load(dir)
                {
                    return Ok(loaded.experiment);
                }
                config
            }
            Self::Config(config) => config,
        };
        let t = config.episode.time_limit_secs;
        let evolution_mazes = config
            .evolution
            .mazes
            .iter()
            .map(|r| resolve_maze(r, None, t))
            .collect::<Result<Vec<NamedMaze>, _>>()
            .map_err(|e| e.to_string())?;
        Experiment::from_parts(
            (**config).clone(),
            ConfigSource::Settings,
            evolution_mazes,
            Vec::new(),
        )
        .map_err(|e| e.to_string())
    }
}

/// One controller's episodes, or why it could not be driven.
pub type Driven = (ControllerKey, Result<Arc<HomingArtifact>, String>);

/// What the job finished with: every controller's episodes (or problem), or why none could be
/// driven.
pub type JobOutcome = Result<Vec<Driven>, String>;

/// Drives `controllers` once each in the experiment's evolution mazes (one episode per maze,
/// the noise seed from [`trajectory_replay_seed`]), shared out over the cores.
pub fn drive(source: &TrajectorySource, controllers: &[FrontController]) -> JobOutcome {
    use rayon::prelude::*;
    let experiment = source
        .experiment()
        .map_err(|e| format!("cannot replay the front's trajectories: {e}"))?;
    let task = homing_task(&experiment);
    Ok(controllers
        .par_iter()
        .map(
            |c| match task.evaluate(&c.genome, trajectory_replay_seed(c)) {
                Ok(e) => (c.key, Ok(Arc::new(e.artifact))),
                Err(e) => (c.key, Err(format!("{}: {e}", c.key))),
            },
        )
        .collect())
}

/// Paths being driven in the background for one view.
pub struct TrajectoryJob {
    /// The view they are for ([`crate::frontend::gui::view::ExperimentView::epoch`]).
    pub epoch: u64,
    rx: Receiver<JobOutcome>,
    handle: Option<JoinHandle<()>>,
}

impl TrajectoryJob {
    /// Starts driving `controllers` on a named thread; `wake` is called when it is done (the
    /// UI's `request_repaint`).
    ///
    /// # Errors
    /// When the thread cannot start.
    pub fn start(
        epoch: u64,
        source: TrajectorySource,
        controllers: Vec<FrontController>,
        wake: impl Fn() + Send + 'static,
    ) -> std::io::Result<Self> {
        let (tx, rx) = channel();
        let handle = std::thread::Builder::new()
            .name("rf-homing-trajectories".into())
            .spawn(move || {
                // The UI may be gone; nothing to tell then.
                let _ = tx.send(drive(&source, &controllers));
                wake();
            })?;
        Ok(Self {
            epoch,
            rx,
            handle: Some(handle),
        })
    }

    /// The outcome, once it is done (then the thread is joined); a thread that died without
    /// one is an error that says so.
    pub fn finished(&mut self) -> Option<JobOutcome> {
        let outcome = match self.rx.try_recv() {
            Ok(outcome) => outcome,
            Err(TryRecvError::Empty) => return None,
            Err(TryRecvError::Disconnected) => {
                Err("the thread replaying the trajectories ended without a result".to_owned())
            }
        };
        if let Some(h) = self.handle.take() {
            let _ = h.join();
        }
        Some(outcome)
    }

    /// Waits for the outcome (tests, and a view about to be replaced).
    pub fn wait(mut self) -> JobOutcome {
        let outcome = self.rx.recv().unwrap_or_else(|_| {
            Err("the thread replaying the trajectories ended without a result".to_owned())
        });
        if let Some(h) = self.handle.take() {
            let _ = h.join();
        }
        outcome
    }
}

impl Drop for TrajectoryJob {
    fn drop(&mut self) {
        // The episodes of a few front controllers: the wait is short, and no thread outlives
        // the app.
        if let Some(h) = self.handle.take() {
            let _ = h.join();
        }
    }
}
