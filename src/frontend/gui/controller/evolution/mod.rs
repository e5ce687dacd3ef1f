//! The evolution tab's controller: the experiment shown (evolving here in the session's worker, or loaded from a results folder or a controller file), the selection, the reference front, the experiment's TOML file, and the background replay of trajectories a front lacks — no egui in it.

use std::path::PathBuf;
use std::sync::Arc;

use crate::experiment::config::{ConfigSource, Experiment, ExperimentConfig};
use crate::experiment::mazes::resolve_maze;
use crate::experiment::records::FrontController;
use crate::experiment::runner::Event;
use crate::model::evo::RunState;
use crate::model::maze::Maze;
use crate::output::rerun_log::Destination;
use crate::session::{Notice, Progress, Session, Sinks};

use crate::frontend::gui::command::{
    Command, Confirmation, EvaluateCommand, EvolutionCommand, ReplayCommand,
};
use crate::frontend::gui::settings::Settings;
use crate::frontend::gui::trajectories::{TrajectoryJob, TrajectorySource};
use crate::frontend::gui::view::ReferenceFront;
use crate::frontend::gui::view::{ExperimentView, Plan, ViewOrigin};
use crate::frontend::gui::worker::{Worker, WorkerMsg};

use super::Wake;

mod export;
mod files;
mod results;
#[cfg(test)]
mod tests;

pub use export::ExportNote;
pub use results::{CloseQuestion, ResultsHome, resume_command};

impl EvolutionCommand {
    /// The verb of a confirmation's button for this command, when the command may replace
    /// the experiment shown.
    pub fn discarding_verb(&self) -> Option<&'static str> {
        match self {
            Self::Start | Self::Step => Some("Discard it and start"),
            Self::Reset => Some("Discard it"),
            Self::Load => Some("Discard it and load"),
            _ => None,
        }
    }
}

/// The settings' first evolution maze, resolved again only when its reference changes (never
/// once per frame).
#[derive(Default)]
struct MazePreview {
    key: Option<(String, Option<f64>)>,
    maze: Option<Arc<Maze>>,
}

impl MazePreview {
    /// Resolves the maze again if the settings now name another one (file work: called after
    /// the frame's layout, never during it); returns whether it changed.
    fn refresh(&mut self, config: &ExperimentConfig) -> bool {
        let key = config
            .evolution
            .mazes
            .first()
            .map(|r| (r.clone(), config.episode.time_limit_secs));
        if self.key == key {
            return false;
        }
        self.maze = key
            .as_ref()
            .and_then(|(r, t)| resolve_maze(r, None, *t).ok())
            .map(|m| m.maze);
        self.key = key;
        true
    }
}

/// What a command of the evolution tab is run with, lent by the app: the settings it reads
/// and changes, the error line, and the waker of the UI for the background threads.
pub struct EvolutionContext<'a> {
    /// The persisted settings.
    pub settings: &'a mut Settings,
    /// The error line of the settings panel.
    pub error: &'a mut Option<String>,
    /// Asks the UI for a frame.
    pub wake: &'a Wake,
}

/// The evolution tab's runtime state.
pub struct EvolutionController {
    /// The experiment's state as drawn.
    pub view: ExperimentView,
    /// The selected controller (always one of `view`'s: cleared when the view is replaced).
    pub selected: Option<FrontController>,
    /// A results folder's global front, drawn beside the live one.
    pub reference: Option<ReferenceFront>,
    /// The worker, while one exists.
    pub worker: Option<Worker>,
    /// The outcome of the last thing done, shown while nothing runs (while something runs the
    /// status line says what it does: [`EvolutionController::status_line`]).
    pub status: String,
    /// What the last Load TOML or Save TOML did (the full path), shown under those buttons.
    pub config_note: Option<String>,
    /// What the last export wrote, or why it failed, shown beside the export buttons.
    pub export_note: Option<ExportNote>,
    /// The TOML file the settings were loaded from (or last saved to), as it was then:
    /// saved again, it keeps its comments.
    pub config_file: Option<crate::frontend::gui::files::LoadedToml>,
    /// The settings as last loaded (a TOML file, a folder, the command line) or saved to a
    /// file; `None`: the bundled paper's. Settings that differ are edits kept nowhere else,
    /// which loading others replaces only when asked.
    pub config_baseline: Option<ExperimentConfig>,
    /// The running experiment's progress, as headless mode counts it (runs, robustness tests),
    /// and whether robustness tests follow the runs.
    progress: Option<(Progress, bool)>,
    /// The running or loaded experiment's evolution maze.
    evolution_maze: Option<Arc<Maze>>,
    /// The configuration the live experiment runs (the settings may change meanwhile): its
    /// validated fronts' paths are replayed with it.
    live_config: Option<Box<ExperimentConfig>>,
    preview: MazePreview,
    /// The paths being driven for the view, in the background.
    trajectories: Option<TrajectoryJob>,
    /// Where the Rerun recording goes (the command line's choice).
    rerun: Option<Destination>,
    /// The app's frame count when the current experiment started (for the frame rate while
    /// evolving).
    frames_at_start: u64,
    /// Where the experiment evolved here is written, if one was started.
    home: Option<ResultsHome>,
}

impl EvolutionController {
    /// A controller with nothing shown; `rerun` is where experiments started here record.
    pub fn new(rerun: Option<Destination>, config: &ExperimentConfig) -> Self {
        let mut preview = MazePreview::default();
        preview.refresh(config);
        Self {
            view: ExperimentView::default(),
            selected: None,
            reference: None,
            worker: None,
            status: "Ready. Press Start to evolve.".to_owned(),
            config_note: None,
            export_note: None,
            config_file: None,
            config_baseline: None,
            progress: None,
            evolution_maze: None,
            live_config: None,
            preview,
            trajectories: None,
            rerun,
            frames_at_start: 0,
            home: None,
        }
    }

    /// Whether evolution is running in the background (paused or not).
    pub fn is_running(&self) -> bool {
        self.worker.as_ref().is_some_and(|w| !w.is_finished())
    }

    /// Whether trajectories are being replayed in the background.
    pub fn is_replaying_trajectories(&self) -> bool {
        self.trajectories.is_some()
    }

    /// The running worker's state, if one runs.
    pub fn run_state(&self) -> Option<RunState> {
        self.worker
            .as_ref()
            .filter(|w| !w.is_finished())
            .map(|w| w.control().state())
    }

    /// The configuration of the experiment shown: the one evolving here, else `settings`
    /// (which a results folder loaded sets to its own).
    pub fn shown_config<'a>(&'a self, settings: &'a ExperimentConfig) -> &'a ExperimentConfig {
        self.live_config.as_deref().unwrap_or(settings)
    }

    /// The maze the trajectories are drawn in: the running or loaded experiment's, else the
    /// settings' first evolution maze.
    pub fn maze(&self) -> Option<Arc<Maze>> {
        self.evolution_maze
            .clone()
            .or_else(|| self.preview.maze.clone())
    }

    /// Resolves the settings' evolution maze again if they name another one; returns whether
    /// it changed.
    pub fn refresh_preview(&mut self, config: &ExperimentConfig) -> bool {
        self.preview.refresh(config)
    }

    /// Notes the app's frame count when an experiment starts.
    pub fn set_frames_at_start(&mut self, frames: u64) {
        self.frames_at_start = frames;
    }

    /// What the status line says: what the running experiment does now, else the outcome of
    /// the last thing done.
    pub fn status_line(&self) -> String {
        let testing = self.progress.as_ref().is_some_and(|(p, _)| p.testing);
        match self.run_state() {
            Some(RunState::Running) if testing => {
                "Testing robustness: every front controller in each test maze…".to_owned()
            }
            Some(RunState::Running) => "Evolving…".to_owned(),
            Some(RunState::Paused { .. }) => {
                "Paused between generations: Step runs one, Resume goes on.".to_owned()
            }
            Some(RunState::Stopped) => "Stopping after the current generation…".to_owned(),
            None => self.status.clone(),
        }
    }

    /// The progress bar: its fraction, its text and its hover text, counted in generations
    /// after the initial populations (a run of 20 generations goes from 0/20 to 20/20; 10
    /// runs of 100, from 0/1000 to 1000/1000).
    pub fn progress(&self, settings: &Settings) -> (f32, String, String) {
        let plan = self.view.plan.unwrap_or(Plan {
            runs: settings.config.runs,
            generations: settings.config.generations,
        });
        let total = plan.runs * plan.generations;
        let done = self.view.generations_done().min(total);
        let testing = self.progress.as_ref().is_some_and(|(p, _)| p.testing) && self.is_running();
        let text = if testing {
            format!("{done}/{total} generations, testing")
        } else {
            format!("{done}/{total} generations")
        };
        let hover = format!(
            "{} run{} × {} generations after each run's initial population",
            plan.runs,
            if plan.runs == 1 { "" } else { "s" },
            plan.generations
        );
        (done as f32 / total.max(1) as f32, text, hover)
    }

    /// What must be settled before `c` runs: a new experiment that cannot start is refused
    /// at once (before anything is asked), and one that would discard the experiment evolved
    /// here (kept nowhere else) asks first.
    ///
    /// # Errors
    /// Why the settings cannot start an experiment, naming the setting or the file.
    pub fn before(
        &self,
        c: &EvolutionCommand,
        settings: &Settings,
    ) -> Result<Option<Confirmation>, String> {
        let starts = match c {
            EvolutionCommand::Start => true,
            EvolutionCommand::Step => !self.is_running(),
            _ => false,
        };
        if starts {
            experiment_from(settings)?;
            results::home_for_start(settings)?;
        }
        Ok(self.confirmation_for(c, settings))
    }

    /// Whether the settings were edited since they were last loaded or saved to a file.
    pub fn settings_unsaved(&self, settings: &Settings) -> bool {
        match &self.config_baseline {
            Some(c) => *c != settings.config,
            None => settings.config != ExperimentConfig::paper(),
        }
    }

    /// The question to ask before `c` runs, when it would discard the experiment evolved here
    /// (kept nowhere else), or (loading a folder) settings edited and saved to no file.
    pub fn confirmation_for(
        &self,
        c: &EvolutionCommand,
        settings: &Settings,
    ) -> Option<Confirmation> {
        let verb = c.discarding_verb()?;
        let discards = match c {
            EvolutionCommand::Step => !self.is_running(),
            // A controller file joins the view; only a folder replaces it.
            EvolutionCommand::Load => PathBuf::from(&settings.load_path).is_dir(),
            _ => true,
        };
        if !discards {
            return None;
        }
        let folder = matches!(c, EvolutionCommand::Load);
        let settings_lost = folder && self.settings_unsaved(settings);
        if !self.holds_unsaved_result() {
            return settings_lost.then(|| Confirmation {
                title: "Replace the settings?",
                question: SETTINGS_EDITED.to_owned(),
                verb: "Load anyway",
                command: Command::Evolution(c.clone()),
            });
        }
        let controllers = self.view.all_fronts().len();
        let state = if self.is_running() {
            "is still running"
        } else {
            "has ended"
        };
        let tested = if self.view.robustness.is_some() {
            ", robustness tested"
        } else {
            ""
        };
        Some(Confirmation {
            title: "Discard the experiment?",
            question: format!(
                "The experiment evolved here {state} ({} generations, {controllers} front \
                 controllers{tested}) and is kept only in this window. Discard it?{}",
                self.view.generations_done(),
                if settings_lost {
                    format!(" {SETTINGS_EDITED}")
                } else {
                    String::new()
                }
            ),
            verb,
            command: Command::Evolution(c.clone()),
        })
    }

    /// Shows a new view in place of the old one: the selection, and any trajectories being
    /// driven, belonged to the old one.
    fn replace_view(&mut self, mut view: ExperimentView) {
        view.epoch = crate::frontend::gui::raster::next_revision();
        self.view = view;
        self.selected = None;
        self.trajectories = None;
    }

    /// Stops the experiment evolving here, if any, and waits for its thread.
    fn stop_worker(&mut self) {
        if let Some(mut w) = self.worker.take() {
            w.stop_and_join();
        }
    }

    /// Runs one of the tab's commands; returns the commands that follow from it (run after
    /// the next frame).
    ///
    /// # Errors
    /// What went wrong, in words, for the error line.
    pub fn handle(
        &mut self,
        c: EvolutionCommand,
        cx: &mut EvolutionContext<'_>,
    ) -> Result<Vec<Command>, String> {
        match c {
            EvolutionCommand::Start => return self.start(cx, false),
            EvolutionCommand::Pause => {
                if let Some(w) = &self.worker {
                    w.control().pause();
                }
            }
            EvolutionCommand::Resume => {
                if let Some(w) = &self.worker {
                    w.control().run();
                }
            }
            EvolutionCommand::Step => match &self.worker {
                Some(w) if !w.is_finished() => w.control().step(),
                _ => {
                    let follow = self.start(cx, true)?;
                    if let Some(w) = &self.worker {
                        w.control().step();
                    }
                    return Ok(follow);
                }
            },
            EvolutionCommand::Stop => {
                if let Some(w) = &self.worker {
                    w.control().stop();
                }
            }
            EvolutionCommand::Reset => {
                self.stop_worker();
                self.discard_home();
                self.replace_view(ExperimentView::default());
                self.progress = None;
                self.status = "Reset.".to_owned();
                return Ok(vec![Command::Replay(ReplayCommand::Clear)]);
            }
            EvolutionCommand::SaveResults => self.save_results(cx.settings)?,
            EvolutionCommand::LoadConfig { discard } => return self.load_config(cx, discard),
            EvolutionCommand::SaveConfig { overwrite } => return self.save_config(cx, overwrite),
            EvolutionCommand::Load => return self.load(cx),
            EvolutionCommand::ReplayTrajectories(source) => {
                self.replay_trajectories(*source, cx)?
            }
            EvolutionCommand::LoadReference => self.load_reference(cx)?,
            EvolutionCommand::ClearReference => self.reference = None,
            EvolutionCommand::Select(key) => {
                let entry = self
                    .view
                    .controller(key)
                    .ok_or_else(|| format!("no controller {key}"))??;
                self.selected = Some(entry);
                return Ok(vec![Command::Replay(ReplayCommand::Selected)]);
            }
            EvolutionCommand::Export { format, overwrite } => {
                // A failure is said beside the export buttons, where the user looks.
                return Ok(self
                    .export(cx.settings, format, overwrite)
                    .unwrap_or_else(|why| {
                        self.export_note = Some(ExportNote {
                            text: format!("Not exported: {why}"),
                            failed: true,
                        });
                        Vec::new()
                    }));
            }
            EvolutionCommand::UseForEvolution(path) => {
                cx.settings.config.evolution.mazes = vec![path.clone()];
                self.status = format!("Evolution will use {path}");
            }
            EvolutionCommand::UseForTests(path) => {
                if !cx.settings.config.robustness.mazes.contains(&path) {
                    cx.settings.config.robustness.mazes.push(path.clone());
                }
                self.status = format!("Robustness tests will include {path}");
            }
        }
        Ok(Vec::new())
    }

    /// Starts a new experiment from the settings (paused: for Step); the evaluate tab then
    /// starts from its own test, as for a folder loaded.
    fn start(
        &mut self,
        cx: &mut EvolutionContext<'_>,
        paused: bool,
    ) -> Result<Vec<Command>, String> {
        let experiment = experiment_from(cx.settings)?;
        let config = experiment.config.clone();
        let home = results::home_for_start(cx.settings)?;
        self.stop_worker();
        // The experiment shown before is discarded (asked, when it was not saved).
        self.discard_home();
        self.evolution_maze = experiment.evolution_mazes.first().map(|m| m.maze.clone());
        self.live_config = Some(Box::new(experiment.config.clone()));
        self.replace_view(ExperimentView {
            source: format!("live: {}", experiment.config.name),
            origin: ViewOrigin::Live,
            plan: Some(Plan {
                runs: experiment.config.runs,
                generations: experiment.config.generations,
            }),
            ..ExperimentView::default()
        });
        self.progress = Some((
            Progress::new(&experiment),
            experiment.config.robustness.enabled,
        ));
        *cx.error = None;
        // Written as headless mode writes it: the same summary, controllers, history and
        // checkpoint, so it loads again and resumes headless.
        let sinks = Sinks {
            out_dir: Some(home.dir.clone()),
            rerun: self.rerun.clone(),
            ..Sinks::default()
        };
        let mut warnings = Vec::new();
        let session = Session::open(experiment, &sinks, |n| {
            if let Notice::Warning(w) = n {
                warnings.push(w);
            }
        })
        .map_err(|e| {
            if !home.saved {
                let _ = std::fs::remove_dir_all(&home.dir);
            }
            e.to_string()
        })?;
        let wake = cx.wake.clone();
        let interval = cx.settings.live_refresh_interval();
        let worker = Worker::start(session, paused, move || wake(interval))
            .map_err(|e| format!("cannot start the evolution thread: {e}"))?;
        self.worker = Some(worker);
        if home.saved {
            // Used: the field names where the next experiment goes.
            cx.settings.results_path.clear();
        }
        self.home = Some(home);
        if !warnings.is_empty() {
            *cx.error = Some(warnings.join("; "));
        }
        Ok(vec![Command::Evaluate(EvaluateCommand::DefaultsFrom(
            Box::new(config),
        ))])
    }

    /// Starts driving the view's controllers that have no path, in the background; a job
    /// already running for this view is waited for first (its results join the view), so no
    /// controller is driven twice.
    fn replay_trajectories(
        &mut self,
        source: TrajectorySource,
        cx: &mut EvolutionContext<'_>,
    ) -> Result<(), String> {
        if let Some(job) = self.trajectories.take() {
            self.finish_trajectories(job.epoch, job.wait(), cx.error);
        }
        let todo = self.view.missing_trajectories();
        if todo.is_empty() {
            self.finish_trajectories(self.view.epoch, Ok(Vec::new()), cx.error);
            return Ok(());
        }
        let wake = cx.wake.clone();
        self.trajectories = Some(
            TrajectoryJob::start(self.view.epoch, source, todo, move || {
                wake(std::time::Duration::ZERO);
            })
            .map_err(|e| format!("cannot start the thread replaying the trajectories: {e}"))?,
        );
        Ok(())
    }

    /// Gives the view the paths driven for it (none if it was replaced meanwhile) and says
    /// what came of it.
    fn finish_trajectories(
        &mut self,
        epoch: u64,
        outcome: crate::frontend::gui::trajectories::JobOutcome,
        error: &mut Option<String>,
    ) {
        if epoch != self.view.epoch {
            return;
        }
        let driven = match outcome {
            Ok(driven) => driven,
            Err(e) => {
                *error = Some(e);
                return;
            }
        };
        let (replayed, problems) = self.view.apply_trajectories(driven);
        if let Some(status) = self.status.strip_suffix("; replaying their trajectories…") {
            self.status = format!("{status}; trajectories replayed.");
        }
        if !problems.is_empty() {
            *error = Some(format!(
                "{} of {} controllers could not be replayed: {}",
                problems.len(),
                replayed + problems.len(),
                problems.join("; ")
            ));
        }
    }

    /// Takes what the background threads sent since the last frame: the worker's events, the
    /// trajectories driven. `frames` is the app's frame count (for the frame rate logged at
    /// the end). Returns the commands that follow.
    pub fn poll(&mut self, frames: u64, error: &mut Option<String>) -> Vec<Command> {
        if let Some(job) = &mut self.trajectories
            && let Some(outcome) = job.finished()
        {
            let epoch = job.epoch;
            self.trajectories = None;
            self.finish_trajectories(epoch, outcome, error);
        }
        let mut out = Vec::new();
        let Some(w) = &self.worker else {
            return out;
        };
        for msg in w.drain() {
            match msg {
                WorkerMsg::Event(e) => {
                    if let Some((p, testing_next)) = &mut self.progress {
                        p.apply(&e, *testing_next);
                    }
                    self.view.apply(&e);
                    // Hall-of-fame members chosen on validation carry no episodes: drive
                    // them once in the evolution maze.
                    if let (Event::Validated(_), Some(config)) = (&e, &self.live_config)
                        && !config.evolution.mazes.is_empty()
                    {
                        out.push(Command::Evolution(EvolutionCommand::ReplayTrajectories(
                            Box::new(TrajectorySource::Config(config.clone())),
                        )));
                    }
                }
                WorkerMsg::Warning(w) => *error = Some(w),
                WorkerMsg::Finished(Ok(o)) => {
                    let frames = frames - self.frames_at_start;
                    let secs = o.wall_time_secs.max(1e-9);
                    eprintln!(
                        "evolution {}: {} episodes in {:.1} s ({:.0} episodes/s), {frames} frames drawn meanwhile ({:.1} frames/s)",
                        if o.interrupted { "stopped" } else { "finished" },
                        o.episodes,
                        o.wall_time_secs,
                        o.episodes as f64 / secs,
                        frames as f64 / secs,
                    );
                    self.status = format!(
                        "{} after {} runs, {} episodes.",
                        if o.interrupted { "Stopped" } else { "Finished" },
                        o.runs.len(),
                        o.episodes
                    );
                }
                WorkerMsg::Finished(Err(e)) => {
                    self.status = "The experiment failed.".to_owned();
                    *error = Some(e);
                }
            }
        }
        out
    }
}

impl Drop for EvolutionController {
    fn drop(&mut self) {
        self.stop_worker();
        // Closing was asked about: what is not saved by now was let go.
        self.discard_home();
    }
}

/// What a question says when loading would replace settings edited and saved nowhere.
pub const SETTINGS_EDITED: &str = "The settings were edited and are saved to no file: loading \
     replaces them (Save TOML keeps them first).";

/// The experiment the settings describe, checked as headless mode checks a config (its
/// values, its mazes, its initial population).
///
/// # Errors
/// What is wrong, naming the setting or the file.
fn experiment_from(settings: &Settings) -> Result<Experiment, String> {
    let mut experiment = Experiment::from_config(settings.config.clone(), ConfigSource::Settings)
        .map_err(|e| e.to_string())?;
    crate::session::load_initial_population(&mut experiment).map_err(|e| e.to_string())?;
    Ok(experiment)
}
