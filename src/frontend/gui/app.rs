//! The workbench app: persisted settings beside the runtime state (the worker, the experiment's view, the selection, the replay, the editor); each frame lays out the panels, which collect commands, and then runs them.

use std::path::PathBuf;
use std::sync::Arc;

use egui::Color32;

use crate::experiment::config::{ConfigSource, Experiment, ExperimentConfig, bounds};
use crate::experiment::mazes::{NamedMaze, resolve_maze};
use crate::experiment::records::FrontController;
use crate::experiment::runner::Event;
use crate::experiment::task::{homing_task, robot_model};
use crate::model::evo::RunState;
use crate::model::maze::Maze;
use crate::output::controllers::load_controller;
use crate::output::results::load_results;
use crate::session::evaluate::Evaluation;
use crate::session::{Launch, Notice, Progress, Session, Sinks};

use super::command::{Command, EditorCommand};
use super::evaluate::{EvaluateState, EvaluateTarget, EvaluationJob, describe, extra_mazes};
use super::panels::editor::{EDITOR_MAZE, MazeEditor};
use super::panels::evaluate::evaluate_ui;
use super::panels::evolution::{EvolutionDrawn, EvolutionPanel, ReferenceFront, evolution_ui};
use super::panels::replay::replay_ui;
use super::panels::settings::{RunStatus, settings_ui};
use super::raster::RasterLayer;
use super::replay::{Driver, Replay};
use super::settings::{Settings, Tab};
use super::view::{ExperimentView, Plan, ViewOrigin};
use super::worker::{Worker, WorkerMsg};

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

    /// The maze as last resolved.
    fn get(&self) -> Option<Arc<Maze>> {
        self.maze.clone()
    }
}

/// A command that would discard the experiment evolved here, waiting for the user's answer.
#[derive(Clone, Debug)]
pub struct Confirmation {
    /// What the dialog asks.
    pub question: String,
    /// The label of the button that goes ahead.
    pub verb: &'static str,
    /// What runs when the user goes ahead.
    pub command: Command,
}

/// The app.
pub struct WorkbenchApp {
    /// Persisted settings.
    pub settings: Settings,
    /// The experiment's state as drawn.
    pub view: ExperimentView,
    /// The selected controller (always one of `view`'s: cleared when the view is replaced).
    pub selected: Option<FrontController>,
    /// A results folder's global front, drawn beside the live one.
    pub reference: Option<ReferenceFront>,
    /// The replay, if any.
    pub replay: Option<Replay>,
    /// The maze editor.
    pub editor: MazeEditor,
    /// The evaluate tab: the evaluation running or last shown.
    pub evaluate: EvaluateState,
    /// The worker, while one exists.
    pub worker: Option<Worker>,
    /// The outcome of the last thing done, shown while nothing runs (while something runs the
    /// status line says what it does: [`WorkbenchApp::status_line`]).
    pub status: String,
    /// Errors to show.
    pub error: Option<String>,
    /// A field changed what was typed into it (out of its bounds, not a number).
    pub field_note: Option<String>,
    /// What the last Load TOML or Save TOML did (the full path), shown under those buttons.
    pub config_note: Option<String>,
    /// A command waiting for the user to confirm that it may discard the experiment shown.
    pub confirmation: Option<Confirmation>,
    /// Where the evolution tab drew its views last (tests aim the pointer with it).
    pub evolution_drawn: Option<EvolutionDrawn>,
    /// The evolution tab's maze and trajectories as last drawn.
    pub evolution_raster: RasterLayer,
    /// Frames drawn (for the FPS readout).
    pub frames: u64,
    /// Show the frame rate.
    pub show_fps: bool,
    launch: Launch,
    commands: Vec<Command>,
    /// Frames drawn per wall-clock second, over the last full second.
    fps: f32,
    /// When the current one-second frame count began, and `frames` then.
    fps_window: (std::time::Instant, u64),
    /// Whether wgpu runs on a CPU (lavapipe, llvmpipe…); `None` until known or where there is
    /// no wgpu (tests).
    software_renderer: Option<bool>,
    /// `frames` when the current experiment started (for the frame rate while evolving).
    frames_at_start: u64,
    /// The running experiment's progress, as headless mode counts it (runs, robustness tests),
    /// and whether robustness tests follow the runs.
    progress: Option<(Progress, bool)>,
    /// The running or loaded experiment's evolution maze.
    evolution_maze: Option<Arc<Maze>>,
    /// The configuration the live experiment runs (the settings may change meanwhile): its
    /// validated fronts' paths are replayed with it.
    live_config: Option<Box<ExperimentConfig>>,
    preview: MazePreview,
}

impl WorkbenchApp {
    /// A new app for what the command line asked; `storage` brings back the last settings.
    pub fn new(launch: Launch, storage: Option<&dyn eframe::Storage>) -> Self {
        let mut settings: Settings = storage
            .and_then(|s| eframe::get_value(s, eframe::APP_KEY))
            .unwrap_or_default();
        let mut error = None;
        // A config named on the command line wins over the remembered one.
        if launch.config.is_some() || launch.overrides != Default::default() {
            match launch.experiment() {
                Ok(e) => {
                    settings.config = e.config;
                    if let Some(p) = &launch.config {
                        settings.config_path = p.display().to_string();
                    }
                }
                Err(e) => error = Some(e.to_string()),
            }
        }
        let mut app = Self {
            editor: MazeEditor::new(settings.editor_path.clone()),
            evaluate: EvaluateState::default(),
            settings,
            view: ExperimentView::default(),
            selected: None,
            reference: None,
            replay: None,
            worker: None,
            status: "Ready. Press Start to evolve.".to_owned(),
            error,
            field_note: None,
            config_note: None,
            confirmation: None,
            evolution_drawn: None,
            evolution_raster: RasterLayer::default(),
            frames: 0,
            commands: Vec::new(),
            fps: 0.0,
            fps_window: (std::time::Instant::now(), 0),
            frames_at_start: 0,
            software_renderer: None,
            show_fps: std::env::var_os("RF_HOMING_SHOW_FPS").is_some(),
            progress: None,
            evolution_maze: None,
            preview: MazePreview::default(),
            live_config: None,
            launch,
        };
        app.preview.refresh(&app.settings.config);
        if app.launch.start {
            app.commands.push(Command::Start);
        }
        app
    }

    /// Queues a command as if a panel had asked for it (tests drive the app this way too).
    pub fn push(&mut self, c: Command) {
        self.commands.push(c);
    }

    /// Whether evolution is running in the background (paused or not).
    pub fn is_running(&self) -> bool {
        self.worker.as_ref().is_some_and(|w| !w.is_finished())
    }

    /// The running worker's state, if one runs.
    fn run_state(&self) -> Option<RunState> {
        self.worker
            .as_ref()
            .filter(|w| !w.is_finished())
            .map(|w| w.control().state())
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
    pub fn progress(&self) -> (f32, String, String) {
        let plan = self.view.plan.unwrap_or(Plan {
            runs: self.settings.config.runs,
            generations: self.settings.config.generations,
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

    /// The question to ask before `c` runs, when it would discard the experiment evolved here
    /// (kept nowhere else).
    fn confirmation_for(&self, c: &Command) -> Option<Confirmation> {
        let verb = c.discarding_verb()?;
        let discards = match c {
            Command::Step => !self.is_running(),
            // A controller file joins the view; only a folder replaces it.
            Command::Load => PathBuf::from(&self.settings.load_path).is_dir(),
            _ => true,
        };
        if !discards || !self.view.holds_unsaved_result() {
            return None;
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
            question: format!(
                "The experiment evolved here {state} ({} generations, {controllers} front \
                 controllers{tested}) and is kept only in this window. Discard it?",
                self.view.generations_done()
            ),
            verb,
            command: c.clone(),
        })
    }

    /// Runs what the panels asked for, after the frame was laid out; the next frame (asked
    /// for at once) shows the outcome.
    fn run_commands(&mut self, ctx: &egui::Context) {
        let commands = std::mem::take(&mut self.commands);
        if commands.is_empty() {
            return;
        }
        for c in commands {
            let c = match c {
                Command::Confirmed(c) => {
                    self.confirmation = None;
                    *c
                }
                c => match self.confirmation_for(&c) {
                    Some(q) => {
                        self.confirmation = Some(q);
                        continue;
                    }
                    None => c,
                },
            };
            if let Err(e) = self.run_command(c, ctx) {
                self.error = Some(e);
            }
        }
        ctx.request_repaint();
    }

    /// Shows a new view in place of the old one: the selection belonged to the old one.
    fn replace_view(&mut self, view: ExperimentView) {
        self.view = view;
        self.selected = None;
    }

    fn start(&mut self, ctx: &egui::Context, paused: bool) -> Result<(), String> {
        let mut experiment =
            Experiment::from_config(self.settings.config.clone(), ConfigSource::Settings)
                .map_err(|e| e.to_string())?;
        crate::session::load_initial_population(&mut experiment).map_err(|e| e.to_string())?;
        if let Some(mut w) = self.worker.take() {
            w.stop_and_join();
        }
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
        self.error = None;
        self.field_note = None;
        let sinks = Sinks {
            rerun: self.launch.rerun.clone(),
            ..Sinks::default()
        };
        let mut warnings = Vec::new();
        let session = Session::open(experiment, &sinks, |n| {
            if let Notice::Warning(w) = n {
                warnings.push(w);
            }
        })
        .map_err(|e| e.to_string())?;
        let ctx = ctx.clone();
        let interval = self.settings.live_refresh_interval();
        let worker = Worker::start(session, paused, move || {
            ctx.request_repaint_after(interval);
        })
        .map_err(|e| format!("cannot start the evolution thread: {e}"))?;
        self.worker = Some(worker);
        self.frames_at_start = self.frames;
        if !warnings.is_empty() {
            self.error = Some(warnings.join("; "));
        }
        Ok(())
    }

    fn run_command(&mut self, c: Command, ctx: &egui::Context) -> Result<(), String> {
        match c {
            Command::Start => self.start(ctx, false)?,
            Command::Pause => {
                if let Some(w) = &self.worker {
                    w.control().pause();
                }
            }
            Command::Resume => {
                if let Some(w) = &self.worker {
                    w.control().run();
                }
            }
            Command::Step => match &self.worker {
                Some(w) if !w.is_finished() => w.control().step(),
                _ => {
                    self.start(ctx, true)?;
                    if let Some(w) = &self.worker {
                        w.control().step();
                    }
                }
            },
            Command::Stop => {
                if let Some(w) = &self.worker {
                    w.control().stop();
                }
            }
            Command::Reset => {
                if let Some(mut w) = self.worker.take() {
                    w.stop_and_join();
                }
                self.replace_view(ExperimentView::default());
                self.progress = None;
                self.replay = None;
                self.status = "Reset.".to_owned();
            }
            Command::Confirmed(c) => self.run_command(*c, ctx)?,
            Command::CancelConfirmation => self.confirmation = None,
            Command::LoadConfig => {
                let p = PathBuf::from(&self.settings.config_path);
                let cfg = ExperimentConfig::load_file(&p).map_err(|e| e.to_string())?;
                // The same checks as headless mode: values, then the mazes it names.
                Experiment::from_config(cfg.clone(), ConfigSource::File(p.clone()))
                    .map_err(|e| e.to_string())?;
                self.settings.config = cfg;
                self.error = None;
                self.status = format!("Loaded {}", file_name(&p));
                self.config_note = Some(format!("Loaded {}", p.display()));
            }
            Command::SaveConfig => {
                let p = PathBuf::from(&self.settings.config_path);
                let text =
                    toml::to_string_pretty(&self.settings.config).map_err(|e| e.to_string())?;
                crate::output::files::write_atomically(&p, text.as_bytes())
                    .map_err(|e| e.to_string())?;
                self.status = format!("Saved {}", file_name(&p));
                self.config_note = Some(format!("Saved {}", p.display()));
            }
            Command::Load => self.load()?,
            Command::ReplayTrajectories(config) => self.replay_trajectories(&config)?,
            Command::LoadReference => {
                let p = PathBuf::from(&self.settings.load_path);
                let loaded = load_results(&p).map_err(|e| e.to_string())?;
                let front = ExperimentView::from_loaded(&loaded, &p).global_front();
                self.reference = Some(ReferenceFront {
                    label: format!(
                        "{} ({})",
                        loaded.summary.config.name, loaded.summary.algorithm
                    ),
                    front,
                });
                self.status = format!("Reference front from {}", p.display());
                self.error = None;
                report_problems(&mut self.error, &loaded.problems);
            }
            Command::ClearReference => self.reference = None,
            Command::DismissError => self.error = None,
            Command::FieldNote(n) => self.field_note = Some(n),
            Command::DismissNote => self.field_note = None,
            Command::Select(key) => {
                let entry = self
                    .view
                    .find(key)
                    .cloned()
                    .ok_or_else(|| format!("no controller {key}"))?;
                self.selected = Some(entry.clone());
                self.replay_with(Driver::Ann(Box::new(entry)))?;
            }
            Command::ReplaySelected => {
                let entry = self.selected.clone().ok_or_else(|| {
                    "no controller selected: pick one in the Evolution tab first".to_owned()
                })?;
                self.replay_with(Driver::Ann(Box::new(entry)))?;
            }
            Command::ReplayBaseline => {
                self.replay_with(Driver::Baseline(self.settings.baseline))?;
            }
            Command::ReplayAgain => {
                if let Some(driver) = self.replay.as_ref().map(|r| r.driver.clone()) {
                    self.replay_with(driver)?;
                }
            }
            Command::UseForEvolution(path) => {
                self.settings.config.evolution.mazes = vec![path.clone()];
                self.status = format!("Evolution will use {path}");
            }
            Command::UseForTests(path) => {
                if !self.settings.config.robustness.mazes.contains(&path) {
                    self.settings.config.robustness.mazes.push(path.clone());
                }
                self.status = format!("Robustness tests will include {path}");
            }
            Command::Editor(EditorCommand::Open) => self.editor.open(),
            Command::Editor(EditorCommand::Save { force }) => {
                self.editor.save(force);
            }
            Command::Evaluate => {
                if let Err(e) = self.start_evaluation(ctx) {
                    self.evaluate.error = Some(e);
                }
            }
            Command::StopEvaluation => {
                if let Some(job) = &self.evaluate.job {
                    job.stop();
                }
            }
            Command::SaveEvaluation => {
                if let Some(shown) = &self.evaluate.shown {
                    let dir = PathBuf::from(&self.settings.eval_save_path);
                    let (evaluation, evaluated) = &*shown.evaluated;
                    match evaluation.save(evaluated, &dir, crate::session::OutMode::Fresh) {
                        Ok(()) => {
                            self.evaluate.saved = Some(format!(
                                "saved to {} (summary.json, REPORT.md, figures)",
                                dir.display()
                            ));
                            self.evaluate.error = None;
                        }
                        Err(e) => self.evaluate.error = Some(e.to_string()),
                    }
                }
            }
            Command::TryEditorMaze { baseline } => {
                // Checked before leaving the editor: an invalid maze stays in view with why.
                if let Err(e) = self.editor.valid_maze() {
                    self.editor.error = Some(e);
                    return Ok(());
                }
                let driver = match (&self.selected, baseline) {
                    (_, true) => Driver::Baseline(self.settings.baseline),
                    (Some(s), false) => Driver::Ann(Box::new(s.clone())),
                    (None, false) => {
                        self.editor.error = Some(
                            "no controller selected: pick one in the Evolution tab first"
                                .to_owned(),
                        );
                        return Ok(());
                    }
                };
                let previous_maze =
                    std::mem::replace(&mut self.settings.replay_maze, EDITOR_MAZE.to_owned());
                if let Err(e) = self.replay_with(driver) {
                    self.settings.replay_maze = previous_maze;
                    self.editor.error = Some(e);
                    return Ok(());
                }
                self.editor.error = None;
                self.settings.tab = Tab::Replay;
            }
        }
        Ok(())
    }

    /// The evaluate tab's mazes: the bundled ones ticked, the editor's if ticked, then the
    /// files and folders typed, each with its own time limit or the tab's override.
    fn evaluation_mazes(&self) -> Result<Vec<NamedMaze>, String> {
        let time_limit = self.settings.eval_time_limit_secs;
        let mut mazes = Vec::new();
        for name in &self.settings.eval_mazes {
            if name == EDITOR_MAZE {
                let mut maze = self
                    .editor
                    .valid_maze()
                    .map_err(|e| format!("the editor's maze: {e}"))?;
                if let Some(t) = time_limit {
                    maze.time_limit_secs = t;
                }
                mazes.push(NamedMaze {
                    stem: "editor".to_owned(),
                    maze: Arc::new(maze),
                });
            } else {
                mazes.push(resolve_maze(name, None, time_limit).map_err(|e| e.to_string())?);
            }
        }
        mazes.extend(extra_mazes(&self.settings.eval_extra_mazes, time_limit)?);
        crate::experiment::mazes::check_distinct_stems(&mazes).map_err(|e| e.to_string())?;
        if !bounds::MAZES.contains(&mazes.len()) {
            return Err(format!(
                "{} mazes chosen: tick or name between {} and {}",
                mazes.len(),
                bounds::MAZES.start(),
                bounds::MAZES.end()
            ));
        }
        Ok(mazes)
    }

    /// Starts the evaluate tab's evaluation in the background (the one running, if any, is
    /// stopped first).
    fn start_evaluation(&mut self, ctx: &egui::Context) -> Result<(), String> {
        let controllers: Vec<FrontController> = match self.settings.eval_target {
            EvaluateTarget::Front => self.view.all_fronts().into_iter().cloned().collect(),
            EvaluateTarget::Selected => self.selected.iter().cloned().collect(),
        };
        if controllers.is_empty() {
            return Err(self.settings.eval_target.missing().to_owned());
        }
        let mazes = self.evaluation_mazes()?;
        let config = &self.settings.config;
        let trials = self
            .settings
            .eval_trials
            .clamp(*bounds::TRIALS.start(), *bounds::TRIALS.end());
        let what = describe(&controllers);
        let source = self.view.source.clone();
        let evaluation = Evaluation {
            controllers: controllers
                .into_iter()
                .map(|c| (c, source.clone()))
                .collect(),
            mazes,
            trials,
            seed: self.settings.eval_seed,
            noise: config.noise,
            stride_steps: config.episode.trajectory_stride_steps,
            threads: config.threads,
        };
        self.evaluate.job = None; // stops and joins the one running, if any
        let ctx = ctx.clone();
        self.evaluate.job = Some(
            EvaluationJob::start(
                evaluation,
                what,
                self.settings.eval_time_limit_secs,
                move || ctx.request_repaint(),
            )
            .map_err(|e| format!("cannot start the evaluation thread: {e}"))?,
        );
        self.evaluate.error = None;
        Ok(())
    }

    /// Takes the evaluation's outcome once it ended; while it runs, redraws a few times a
    /// second for its count of trials.
    fn poll_evaluation(&mut self, ctx: &egui::Context) {
        let Some(job) = &mut self.evaluate.job else {
            return;
        };
        if self.settings.tab == Tab::Evaluate {
            ctx.request_repaint_after(EVALUATION_PROGRESS_INTERVAL);
        }
        if let Some(outcome) = job.finished() {
            self.evaluate.job = None;
            match outcome {
                Ok(shown) => {
                    self.evaluate.shown = Some(shown);
                    self.evaluate.error = None;
                    self.evaluate.saved = None;
                }
                Err(e) => self.evaluate.error = Some(e),
            }
        }
    }

    /// The replay maze: a bundled name, a path, or the editor's maze, with the experiment's
    /// time-limit override.
    fn replay_maze(&self) -> Result<(String, Arc<Maze>), String> {
        let name = self.settings.replay_maze.clone();
        let time_limit = self.settings.config.episode.time_limit_secs;
        if name == EDITOR_MAZE {
            let mut maze = self.editor.valid_maze()?;
            if let Some(t) = time_limit {
                maze.time_limit_secs = t;
            }
            return Ok((name, Arc::new(maze)));
        }
        resolve_maze(&name, None, time_limit)
            .map(|m| (name, m.maze))
            .map_err(|e| e.to_string())
    }

    fn replay_with(&mut self, driver: Driver) -> Result<(), String> {
        let (name, maze) = self.replay_maze()?;
        let model = robot_model(self.settings.config.noise);
        let speed = self
            .replay
            .as_ref()
            .map_or(self.settings.replay_speed, |r| r.speed);
        self.replay = Some(Replay::new(
            driver,
            name,
            maze,
            &model,
            self.settings.replay_seed,
            speed,
        ));
        Ok(())
    }

    fn load(&mut self) -> Result<(), String> {
        let p = PathBuf::from(&self.settings.load_path);
        if p.is_dir() {
            let loaded = load_results(&p).map_err(|e| e.to_string())?;
            if let Some(mut w) = self.worker.take() {
                w.stop_and_join();
            }
            self.progress = None;
            self.settings.config = loaded.summary.config.clone();
            // Its settings are no longer the file named before: Save TOML writes them beside
            // the folder, never over another experiment's file.
            let folder: PathBuf = p.components().collect();
            self.settings.config_path = format!("{}.toml", folder.display());
            // The evaluate tab starts from the folder's own test: its trials, seed, time limit
            // and bundled test mazes, as `rf-homing evaluate` on the folder does.
            let c = &loaded.summary.config;
            self.settings.eval_trials = c.robustness.trials;
            self.settings.eval_seed = c.seed;
            self.settings.eval_time_limit_secs = c.episode.time_limit_secs;
            let bundled: Vec<String> = c
                .robustness
                .mazes
                .iter()
                .filter(|m| {
                    crate::experiment::bundled::PAPER_MAZES
                        .iter()
                        .any(|b| b.stem == m.as_str())
                })
                .cloned()
                .collect();
            if !bundled.is_empty() {
                self.settings.eval_mazes = bundled;
            }
            self.live_config = None;
            self.replace_view(ExperimentView::from_loaded(&loaded, &p));
            self.preview.refresh(&self.settings.config);
            self.evolution_maze = self.preview.get();
            let controllers: usize = loaded.fronts.iter().map(|(_, f)| f.len()).sum();
            self.status = format!(
                "Loaded {} runs ({controllers} controllers) from {}; replaying their trajectories…",
                loaded.summary.runs.len(),
                p.display()
            );
            self.error = None;
            report_problems(&mut self.error, &loaded.problems);
            // Next frame: the status above shows first.
            self.commands.push(Command::ReplayTrajectories(Box::new(
                loaded.summary.config.clone(),
            )));
        } else {
            let c = load_controller(&p).map_err(|e| e.to_string())?;
            if self.view.origin == ViewOrigin::Empty {
                self.view.origin = ViewOrigin::Loaded;
            }
            self.view
                .runs
                .entry(c.key.run)
                .or_default()
                .loaded_front
                .push(c.clone());
            self.view.touch();
            self.selected = Some(c.clone());
            self.replay_with(Driver::Ann(Box::new(c)))?;
            self.status = format!("Loaded controller {}", p.display());
            self.error = None;
            let config = self.settings.config.clone();
            self.commands
                .push(Command::ReplayTrajectories(Box::new(config)));
        }
        Ok(())
    }

    /// Replays the loaded controllers that have no trajectory, in the evolution mazes of
    /// `config` (with its noise and time limit).
    fn replay_trajectories(&mut self, config: &ExperimentConfig) -> Result<(), String> {
        let t = config.episode.time_limit_secs;
        let evolution_mazes = config
            .evolution
            .mazes
            .iter()
            .map(|r| resolve_maze(r, None, t))
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| format!("cannot replay the front's trajectories: {e}"))?;
        let experiment = Experiment {
            config: config.clone(),
            source: ConfigSource::Settings,
            evolution_mazes,
            test_mazes: Vec::new(),
            initial_genomes: Vec::new(),
        };
        let (replayed, problems) = self
            .view
            .replay_missing_trajectories(&homing_task(&experiment));
        if let Some(status) = self.status.strip_suffix("; replaying their trajectories…") {
            self.status = format!("{status}; trajectories replayed.");
        }
        if !problems.is_empty() {
            return Err(format!(
                "{} of {} controllers could not be replayed: {}",
                problems.len(),
                replayed + problems.len(),
                problems.join("; ")
            ));
        }
        Ok(())
    }

    fn drain_worker(&mut self) {
        let Some(w) = &self.worker else { return };
        for msg in w.drain() {
            match msg {
                WorkerMsg::Event(e) => {
                    if let Some((p, testing_next)) = &mut self.progress {
                        p.apply(&e, *testing_next);
                    }
                    self.view.apply(&e);
                    // Hall-of-fame members chosen on validation carry no episodes: drive
                    // them once in the evolution maze, next frame.
                    if let (Event::Validated(_), Some(config)) = (&e, &self.live_config)
                        && !config.evolution.mazes.is_empty()
                    {
                        self.commands
                            .push(Command::ReplayTrajectories(config.clone()));
                    }
                }
                WorkerMsg::Warning(w) => self.error = Some(w),
                WorkerMsg::Finished(Ok(o)) => {
                    let frames = self.frames - self.frames_at_start;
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
                    self.error = Some(e);
                }
            }
        }
    }
}

/// A path's file name, for the status line (the whole path where there is room for it).
fn file_name(p: &std::path::Path) -> String {
    p.file_name().map_or_else(
        || p.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    )
}

/// Shows what could not be loaded from a results folder (every file named).
fn report_problems(error: &mut Option<String>, problems: &[impl ToString]) {
    if !problems.is_empty() {
        let problems: Vec<String> = problems.iter().map(ToString::to_string).collect();
        *error = Some(format!(
            "{} could not be loaded: {}",
            if problems.len() == 1 {
                "1 file".to_owned()
            } else {
                format!("{} files", problems.len())
            },
            problems.join("; ")
        ));
    }
}

/// The panels' background colour of egui's dark or light theme. The panels themselves are
/// painted transparent and this is the frame's clear colour instead: a software rasteriser
/// such as lavapipe pays for every pixel a shape covers, and a clear is nearly free.
pub fn panel_fill(dark_mode: bool) -> Color32 {
    if dark_mode {
        egui::Visuals::dark().panel_fill
    } else {
        egui::Visuals::light().panel_fill
    }
}

/// How often the evaluate tab redraws its count of trials while an evaluation runs.
const EVALUATION_PROGRESS_INTERVAL: std::time::Duration = std::time::Duration::from_millis(250);

/// The settings panel's width at first, and the range it can be dragged to, points.
pub const SIDE_PANEL_DEFAULT_W: f32 = 270.0;
/// The narrowest the settings panel can be dragged (narrower, it collapses).
pub const SIDE_PANEL_MIN_W: f32 = 200.0;
/// The widest the settings panel can be dragged.
pub const SIDE_PANEL_MAX_W: f32 = 600.0;

impl WorkbenchApp {
    /// The dialog of a command that would discard the experiment shown.
    fn confirmation_ui(&mut self, ctx: &egui::Context) {
        let Some(c) = &self.confirmation else {
            return;
        };
        let mut answer = None;
        let modal = egui::Modal::new(egui::Id::unique("confirm-discard")).show(ctx, |ui| {
            ui.set_max_width(360.0);
            ui.heading("Discard the experiment?");
            ui.add(egui::Label::new(c.question.as_str()).wrap());
            ui.horizontal(|ui| {
                if ui.button(c.verb).clicked() {
                    answer = Some(Command::Confirmed(Box::new(c.command.clone())));
                }
                if ui.button("Cancel").clicked() {
                    answer = Some(Command::CancelConfirmation);
                }
            });
        });
        if answer.is_none() && modal.should_close() {
            answer = Some(Command::CancelConfirmation);
        }
        if let Some(a) = answer {
            self.commands.push(a);
        }
    }
}

impl eframe::App for WorkbenchApp {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        let ctx = ui.ctx().clone();
        if self.software_renderer.is_none() {
            self.software_renderer = frame
                .wgpu_render_state()
                .map(|r| r.adapter.get_info().device_type == eframe::wgpu::DeviceType::Cpu);
        }
        let smooth = self
            .settings
            .line_smoothing
            .enabled(self.software_renderer.unwrap_or(false));
        if ctx.tessellation_options(|o| o.feathering) != smooth {
            ctx.tessellation_options_mut(|o| o.feathering = smooth);
        }
        if self.frames == 0 {
            // The panels paint nothing; `clear_color` gives their colour (see `panel_fill`).
            ctx.all_styles_mut(|s| s.visuals.panel_fill = Color32::TRANSPARENT);
        }
        if ctx.current_pass_index() == 0 {
            // A frame may take a second layout pass; count frames shown, not passes.
            self.frames += 1;
        }
        let dt = ctx.input(|i| i.stable_dt).clamp(0.0, 0.25);
        let window = self.fps_window.0.elapsed().as_secs_f32();
        if window >= 1.0 {
            self.fps = (self.frames - self.fps_window.1) as f32 / window;
            self.fps_window = (std::time::Instant::now(), self.frames);
        }
        self.drain_worker();
        self.poll_evaluation(&ctx);
        if let Some(r) = &mut self.replay {
            r.advance(f64::from(dt));
            if r.playing {
                ctx.request_repaint();
            }
        }
        egui::Panel::top("tabs").show(ui, |ui| {
            ui.horizontal(|ui| {
                ui.toggle_value(&mut self.settings.side_panel_open, "Settings")
                    .on_hover_text("show or hide the settings panel (drag its edge to resize it)");
                ui.separator();
                ui.selectable_value(&mut self.settings.tab, Tab::Evolution, "Evolution");
                ui.selectable_value(&mut self.settings.tab, Tab::Replay, "Replay");
                ui.selectable_value(&mut self.settings.tab, Tab::Editor, "Maze editor");
                ui.selectable_value(&mut self.settings.tab, Tab::Evaluate, "Evaluate")
                    .on_hover_text("test the front or the selected controller in any mazes");
                ui.separator();
                ui.add(egui::Label::new(egui::RichText::new(&self.view.source).weak()).truncate());
            });
        });
        let status = self.status_line();
        let run = RunStatus {
            running: self.is_running(),
            paused: matches!(self.run_state(), Some(RunState::Paused { .. })),
            progress: self.progress(),
            status: &status,
            error: self.error.as_deref(),
            field_note: self.field_note.as_deref(),
            config_note: self.config_note.as_deref(),
            has_reference: self.reference.is_some(),
            software_renderer: self.software_renderer.unwrap_or(false),
        };
        let commands = &mut self.commands;
        let settings = &mut self.settings;
        let mut open = settings.side_panel_open;
        egui::Panel::left("controls")
            .resizable(true)
            .default_size(SIDE_PANEL_DEFAULT_W)
            .size_range(SIDE_PANEL_MIN_W..=SIDE_PANEL_MAX_W)
            .show_collapsible(ui, &mut open, |ui| {
                egui::ScrollArea::vertical()
                    .id_salt("controls-scroll")
                    .show(ui, |ui| settings_ui(ui, settings, &run, commands));
            });
        settings.side_panel_open = open;
        let selected = self.selected.as_ref().map(|c| (c.key, c.score));
        egui::CentralPanel::default().show(ui, |ui| match self.settings.tab {
            Tab::Evolution => {
                let maze = self.evolution_maze.clone().or_else(|| self.preview.get());
                self.evolution_drawn = Some(evolution_ui(
                    ui,
                    EvolutionPanel {
                        view: &self.view,
                        selected,
                        reference: self.reference.as_ref(),
                        maze: maze.as_deref(),
                        canvas: &mut self.settings.evolution_canvas,
                        show_fps: &mut self.show_fps,
                        fps: self.fps,
                        lower_view: &mut self.settings.lower_view,
                        raster: &mut self.evolution_raster,
                    },
                    &mut self.commands,
                ));
            }
            Tab::Replay => replay_ui(
                ui,
                &mut self.settings,
                self.replay.as_mut(),
                selected.map(|s| s.0),
                &mut self.commands,
            ),
            Tab::Editor => {
                let out = self.editor.ui(ui, self.settings.baseline.label());
                self.commands.extend(out);
            }
            Tab::Evaluate => evaluate_ui(
                ui,
                &mut self.settings,
                &mut self.evaluate,
                self.view.all_fronts().len(),
                self.selected.is_some(),
                &mut self.commands,
            ),
        });
        if let Some(r) = &self.replay {
            self.settings.replay_speed = r.speed;
        }
        self.confirmation_ui(&ctx);

        self.run_commands(&ctx);
        if self.preview.refresh(&self.settings.config) {
            ctx.request_repaint();
        }
    }

    fn clear_color(&self, visuals: &egui::Visuals) -> [f32; 4] {
        panel_fill(visuals.dark_mode).to_normalized_gamma_f32()
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        self.settings.editor_path = self.editor.path.clone();
        eframe::set_value(storage, eframe::APP_KEY, &self.settings);
    }
}

impl Drop for WorkbenchApp {
    fn drop(&mut self) {
        if let Some(mut w) = self.worker.take() {
            w.stop_and_join();
        }
    }
}
