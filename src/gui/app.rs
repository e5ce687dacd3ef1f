//! The workbench app: settings and run controls, the live maze view and Pareto front, metrics, robustness, replay and the maze editor; panels collect commands, which run after the frame.

use std::path::PathBuf;
use std::sync::Arc;

use egui::Color32;
use egui_plot::{Legend, Line, MarkerShape, Plot, PlotPoints, Points};
use serde::{Deserialize, Serialize};

use crate::bundled;
use crate::cli::Cli;
use crate::config::{AlgorithmName, Experiment, ExperimentConfig};
use crate::maze::Maze;
use crate::rerun_log::run_color;
use crate::sim::BaselineKind;

use super::canvas::{
    CanvasView, RobotLayer, TrajectoryLayer, draw_robot, draw_trajectories, maze_canvas_ui, palette,
};
use super::editor::MazeEditor;
use super::replay::{Driver, Replay};
use super::view::{ControllerEntry, ExperimentView};
use super::worker::{Worker, WorkerMsg};

/// A front point for the hover label: (run, id, F1, hidden).
type FrontPoint = (usize, u64, f64, usize);

/// The workbench's tabs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Tab {
    /// Live evolution.
    #[default]
    Evolution,
    /// Replay a controller.
    Replay,
    /// Author mazes.
    Editor,
}

/// What the UI remembers between launches (a plain serde struct; runtime handles sit beside it).
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(default)]
pub struct Settings {
    /// The experiment being edited.
    pub config: ExperimentConfig,
    /// The TOML file for Load/Save.
    pub config_path: String,
    /// A results folder or controller file to load.
    pub load_path: String,
    /// The replay maze (bundled name or path).
    pub replay_maze: String,
    /// The replay's noise seed.
    pub replay_seed: u64,
    /// The tab shown.
    pub tab: Tab,
    /// The evolution view's pan and zoom.
    pub evolution_canvas: CanvasView,
    /// The replay view's pan and zoom.
    pub replay_canvas: CanvasView,
    /// The editor's file.
    pub editor_path: String,
    /// How often the live views redraw for new generations while evolving, per second. Input
    /// (hover, drag, clicks) always redraws at once; this only paces the data-driven frames,
    /// each of which costs the evaluations CPU time on a software rasteriser.
    pub live_refresh_hz: f32,
    /// Anti-aliased (feathered) edges.
    pub line_smoothing: LineSmoothing,
    /// The hand-written controller "Replay baseline" uses.
    pub baseline: BaselineKind,
}

/// Whether shapes get egui's anti-aliasing feather: a one-pixel soft edge on every line and
/// shape, which on a software rasteriser costs about a quarter of each frame.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum LineSmoothing {
    /// On with a GPU, off when wgpu runs on the CPU (lavapipe).
    #[default]
    Auto,
    /// Always smooth.
    On,
    /// Never: hard edges, faster frames.
    Off,
}

impl LineSmoothing {
    /// Whether to feather, given whether the renderer is a software one.
    pub fn enabled(self, software_renderer: bool) -> bool {
        match self {
            Self::Auto => !software_renderer,
            Self::On => true,
            Self::Off => false,
        }
    }
}

/// The default of [`Settings::live_refresh_hz`]. On lavapipe a frame of the evolution tab
/// costs about 70 ms of CPU, and egui adds a settling frame after most updates (new widgets
/// appear), so 2 updates a second (about 3 frames) leave about 90 % of two cores to evolution.
pub const DEFAULT_LIVE_REFRESH_HZ: f32 = 2.0;

/// The range offered for [`Settings::live_refresh_hz`].
pub const LIVE_REFRESH_HZ_RANGE: std::ops::RangeInclusive<f32> = 0.5..=60.0;

impl Settings {
    /// The pause between data-driven frames while evolving.
    pub fn live_refresh_interval(&self) -> std::time::Duration {
        let hz = if self.live_refresh_hz.is_finite() {
            self.live_refresh_hz
                .clamp(*LIVE_REFRESH_HZ_RANGE.start(), *LIVE_REFRESH_HZ_RANGE.end())
        } else {
            DEFAULT_LIVE_REFRESH_HZ
        };
        std::time::Duration::from_secs_f32(1.0 / hz)
    }
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            config: ExperimentConfig::paper(),
            config_path: "assets/experiments/paper.toml".to_owned(),
            load_path: "results/paper".to_owned(),
            replay_maze: "arena".to_owned(),
            replay_seed: 1,
            tab: Tab::Evolution,
            evolution_canvas: CanvasView::default(),
            replay_canvas: CanvasView::default(),
            editor_path: "mazes/my-maze.json".to_owned(),
            live_refresh_hz: DEFAULT_LIVE_REFRESH_HZ,
            line_smoothing: LineSmoothing::Auto,
            baseline: BaselineKind::Avoider,
        }
    }
}

/// What the panels asked for this frame.
#[derive(Clone, Debug)]
pub enum Command {
    /// Start a new experiment from the settings.
    Start,
    /// Pause between generations.
    Pause,
    /// Resume.
    Resume,
    /// One generation, then pause (starts paused if idle).
    Step,
    /// Stop after the current generation.
    Stop,
    /// Forget the results.
    Reset,
    /// Load the experiment TOML.
    LoadConfig,
    /// Save the experiment TOML.
    SaveConfig,
    /// Load a results folder or a controller file.
    Load,
    /// Load a results folder as a reference front, drawn beside the current one (PDE beside NSGA-II).
    LoadReference,
    /// Select a controller (and replay it).
    Select(usize, u64),
    /// Replay the baseline.
    ReplayBaseline,
    /// Use a maze file for evolution.
    UseForEvolution(String),
    /// Add a maze file to the robustness tests.
    UseForTests(String),
    /// Replay in the editor's maze (the baseline, or the selected controller).
    TryEditorMaze {
        /// Drive with the baseline.
        baseline: bool,
    },
}

/// The app.
pub struct WorkbenchApp {
    /// Persisted settings.
    pub settings: Settings,
    /// The experiment's state as drawn.
    pub view: ExperimentView,
    /// The selected controller.
    pub selected: Option<ControllerEntry>,
    /// A results folder's global front, drawn beside the live one: (label, front).
    pub reference: Option<(String, Vec<ControllerEntry>)>,
    /// The replay, if any.
    pub replay: Option<Replay>,
    /// The maze editor.
    pub editor: MazeEditor,
    /// The worker, while one exists.
    pub worker: Option<Worker>,
    /// The last message for the status bar.
    pub status: String,
    /// Errors to show.
    pub error: Option<String>,
    /// Frames drawn (for the FPS readout).
    pub frames: u64,
    cli: Cli,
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
    /// Show the frame rate.
    pub show_fps: bool,
    evolution_maze: Option<Arc<Maze>>,
}

impl WorkbenchApp {
    /// A new app; `storage` brings back the last settings.
    pub fn new(cli: Cli, storage: Option<&dyn eframe::Storage>) -> Self {
        let mut settings: Settings = storage
            .and_then(|s| eframe::get_value(s, eframe::APP_KEY))
            .unwrap_or_default();
        // A config named on the command line wins over the remembered one.
        if cli.config.is_some() || cli.overrides() != crate::config::Overrides::default() {
            match crate::headless::load_experiment(&cli) {
                Ok(e) => {
                    settings.config = e.config;
                    if let Some(p) = &cli.config {
                        settings.config_path = p.display().to_string();
                    }
                }
                Err(e) => eprintln!("error: {e}"),
            }
        }
        let mut app = Self {
            editor: MazeEditor::new(settings.editor_path.clone()),
            settings,
            view: ExperimentView::default(),
            selected: None,
            reference: None,
            replay: None,
            worker: None,
            status: "Ready. Press Start to evolve.".to_owned(),
            error: None,
            frames: 0,
            commands: Vec::new(),
            fps: 0.0,
            fps_window: (std::time::Instant::now(), 0),
            frames_at_start: 0,
            software_renderer: None,
            show_fps: std::env::var_os("RF_HOMING_SHOW_FPS").is_some(),
            evolution_maze: None,
            cli: cli.clone(),
        };
        if cli.run {
            app.commands.push(Command::Start);
        }
        app
    }

    /// Queues a command as if a panel had asked for it (tests drive the app this way too).
    pub fn push(&mut self, c: Command) {
        self.commands.push(c);
    }

    /// Whether evolution is running in the background.
    pub fn is_running(&self) -> bool {
        self.worker.as_ref().is_some_and(|w| !w.is_finished())
    }

    fn experiment(&self) -> Result<Experiment, String> {
        Experiment::from_config(
            self.settings.config.clone(),
            None,
            std::path::Path::new("the GUI's experiment settings"),
        )
        .map_err(|e| e.to_string())
    }

    fn run_commands(&mut self, ctx: &egui::Context) {
        for c in std::mem::take(&mut self.commands) {
            if let Err(e) = self.run_command(c, ctx) {
                self.error = Some(e);
            }
        }
    }

    fn start(&mut self, ctx: &egui::Context, paused: bool) -> Result<(), String> {
        let experiment = self.experiment()?;
        if let Some(mut w) = self.worker.take() {
            w.stop_and_join();
        }
        self.evolution_maze = experiment.evolution_mazes.first().map(|m| m.maze.clone());
        self.view = ExperimentView {
            source: format!("live: {}", experiment.config.name),
            ..ExperimentView::default()
        };
        let logger = crate::headless::open_logger(&self.cli)?;
        let ctx = ctx.clone();
        let interval = self.settings.live_refresh_interval();
        let worker = Worker::start(experiment, paused, logger, move || {
            ctx.request_repaint_after(interval);
        })
        .map_err(|e| format!("cannot start the evolution thread: {e}"))?;
        self.worker = Some(worker);
        self.frames_at_start = self.frames;
        self.status = "Evolving…".to_owned();
        Ok(())
    }

    fn run_command(&mut self, c: Command, ctx: &egui::Context) -> Result<(), String> {
        match c {
            Command::Start => self.start(ctx, false)?,
            Command::Pause => {
                if let Some(w) = &self.worker {
                    w.control().pause();
                    self.status = "Paused between generations.".to_owned();
                }
            }
            Command::Resume => {
                if let Some(w) = &self.worker {
                    w.control().run();
                    self.status = "Evolving…".to_owned();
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
                    self.status = "Stopping after the current generation…".to_owned();
                }
            }
            Command::Reset => {
                if let Some(mut w) = self.worker.take() {
                    w.stop_and_join();
                }
                self.view = ExperimentView::default();
                self.selected = None;
                self.replay = None;
                self.status = "Reset.".to_owned();
            }
            Command::LoadConfig => {
                let p = PathBuf::from(&self.settings.config_path);
                let text = std::fs::read_to_string(&p)
                    .map_err(|e| format!("config file '{}': cannot read it: {e}", p.display()))?;
                let cfg = ExperimentConfig::from_toml_str(&text, &p).map_err(|e| e.to_string())?;
                let problems = cfg.problems();
                if !problems.is_empty() {
                    return Err(format!(
                        "config file '{}': {}",
                        p.display(),
                        problems.join("; ")
                    ));
                }
                self.settings.config = cfg;
                self.status = format!("Loaded {}", p.display());
            }
            Command::SaveConfig => {
                let p = PathBuf::from(&self.settings.config_path);
                let text =
                    toml::to_string_pretty(&self.settings.config).map_err(|e| e.to_string())?;
                std::fs::write(&p, text)
                    .map_err(|e| format!("cannot write '{}': {e}", p.display()))?;
                self.status = format!("Saved {}", p.display());
            }
            Command::Load => self.load(ctx)?,
            Command::LoadReference => {
                let p = PathBuf::from(&self.settings.load_path);
                let summary = crate::results::load_summary(&p).map_err(|e| e.to_string())?;
                let front = ExperimentView::from_summary(&summary, &p).global_front();
                self.reference = Some((
                    format!("{} ({})", summary.config.name, summary.algorithm),
                    front,
                ));
                self.status = format!("Reference front from {}", p.display());
            }
            Command::Select(run, id) => {
                let entry = self
                    .view
                    .find(run, id)
                    .ok_or_else(|| format!("no controller run {run} id {id}"))?;
                self.selected = Some(entry.clone());
                self.replay_with(Driver::Ann(Box::new(entry)))?;
            }
            Command::ReplayBaseline => {
                self.replay_with(Driver::Baseline(self.settings.baseline))?
            }
            Command::UseForEvolution(path) => {
                self.settings.config.evolution.mazes = vec![path.clone()];
                self.status = format!("Evolution will use {path}");
            }
            Command::TryEditorMaze { baseline } => {
                self.settings.replay_maze = super::editor::EDITOR_MAZE.to_owned();
                self.settings.tab = Tab::Replay;
                match (&self.selected, baseline) {
                    (Some(s), false) => self.replay_with(Driver::Ann(Box::new(s.clone())))?,
                    (None, false) => {
                        return Err(
                            "no controller selected: pick one in the Evolution tab first"
                                .to_owned(),
                        );
                    }
                    (_, true) => self.replay_with(Driver::Baseline(self.settings.baseline))?,
                }
            }
            Command::UseForTests(path) => {
                if !self.settings.config.robustness.mazes.contains(&path) {
                    self.settings.config.robustness.mazes.push(path.clone());
                }
                self.status = format!("Robustness tests will include {path}");
            }
        }
        Ok(())
    }

    /// The replay maze: a bundled name, a path, or the editor's maze.
    fn replay_maze(&self) -> Result<(String, Arc<Maze>), String> {
        let (name, mut maze) = self.replay_maze_as_authored()?;
        if let Some(t) = self.settings.config.episode.time_limit_secs {
            Arc::make_mut(&mut maze).time_limit_secs = t;
        }
        Ok((name, maze))
    }

    /// The replay maze as its file has it (before the experiment's time-limit override).
    fn replay_maze_as_authored(&self) -> Result<(String, Arc<Maze>), String> {
        let name = self.settings.replay_maze.clone();
        if name == super::editor::EDITOR_MAZE {
            return self.editor.valid_maze().map(|m| (name, Arc::new(m)));
        }
        if let Some(json) = bundled::maze_json(&name) {
            let m = Maze::from_json_str(json, std::path::Path::new(&format!("mazes/{name}.json")))
                .map_err(|e| e.to_string())?;
            return Ok((name, Arc::new(m)));
        }
        Maze::load(std::path::Path::new(&name))
            .map(|m| (name, Arc::new(m)))
            .map_err(|e| e.to_string())
    }

    fn replay_with(&mut self, driver: Driver) -> Result<(), String> {
        let (name, maze) = self.replay_maze()?;
        let model = crate::robot::RobotModel {
            noise: self.settings.config.noise,
            ..crate::robot::RobotModel::default()
        };
        self.replay = Some(Replay::new(
            driver,
            name,
            maze,
            &model,
            self.settings.replay_seed,
        ));
        Ok(())
    }

    fn load(&mut self, _ctx: &egui::Context) -> Result<(), String> {
        let p = PathBuf::from(&self.settings.load_path);
        if p.is_dir() {
            let summary = crate::results::load_summary(&p).map_err(|e| e.to_string())?;
            self.settings.config = summary.config.clone();
            self.view = ExperimentView::from_summary(&summary, &p);
            self.evolution_maze = self
                .experiment()
                .ok()
                .and_then(|e| e.evolution_mazes.first().map(|m| m.maze.clone()));
            self.status = format!("Loaded {} runs from {}", summary.runs.len(), p.display());
        } else {
            let c = crate::ann::SavedController::load(&p).map_err(|e| e.to_string())?;
            let entry = ControllerEntry {
                run: c.provenance.run,
                id: c.provenance.id,
                fitness: c.provenance.fitness_f1,
                hidden: c.provenance.hidden,
                genome: crate::evo::Genome {
                    reals: c.weights,
                    bits: c.hidden_on,
                },
                trajectory: Vec::new(),
            };
            self.view
                .runs
                .entry(entry.run)
                .or_default()
                .loaded_front
                .push(entry.clone());
            self.selected = Some(entry.clone());
            self.replay_with(Driver::Ann(Box::new(entry)))?;
            self.status = format!("Loaded controller {}", p.display());
        }
        Ok(())
    }

    fn drain_worker(&mut self) {
        let Some(w) = &self.worker else { return };
        for msg in w.drain() {
            match msg {
                WorkerMsg::Event(e) => self.view.apply(&e),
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
                WorkerMsg::Finished(Err(e)) => self.error = Some(e),
            }
        }
    }

    fn controls_ui(&mut self, ui: &mut egui::Ui) {
        ui.heading("Experiment");
        let running = self.is_running();
        let paused = self
            .worker
            .as_ref()
            .is_some_and(|w| matches!(w.control().state(), crate::evo::RunState::Paused { .. }));
        ui.horizontal_wrapped(|ui| {
            if ui
                .add_enabled(!running, egui::Button::new("Start"))
                .clicked()
            {
                self.commands.push(Command::Start);
            }
            if running && !paused && ui.button("Pause").clicked() {
                self.commands.push(Command::Pause);
            }
            if running && paused && ui.button("Resume").clicked() {
                self.commands.push(Command::Resume);
            }
            if ui.button("Step").clicked() {
                self.commands.push(Command::Step);
            }
            if ui.add_enabled(running, egui::Button::new("Stop")).clicked() {
                self.commands.push(Command::Stop);
            }
            if ui.button("Reset").clicked() {
                self.commands.push(Command::Reset);
            }
        });
        let cfg = &self.settings.config;
        let total = cfg.runs * (cfg.generations + 1);
        let done = self.view.generations_seen;
        ui.add(
            egui::ProgressBar::new(done as f32 / total.max(1) as f32)
                .text(format!("{done}/{total} generations")),
        );
        ui.separator();
        let cfg = &mut self.settings.config;
        egui::Grid::new("settings").num_columns(2).show(ui, |ui| {
            let row_label = ui.label("seed").id;
            ui.add(egui::DragValue::new(&mut cfg.seed))
                .labelled_by(row_label);
            ui.end_row();
            let row_label = ui.label("runs").id;
            ui.add(egui::DragValue::new(&mut cfg.runs).range(1..=100))
                .labelled_by(row_label);
            ui.end_row();
            let row_label = ui.label("generations").id;
            ui.add(egui::DragValue::new(&mut cfg.generations).range(1..=1_000_000))
                .labelled_by(row_label);
            ui.end_row();
            let row_label = ui.label("algorithm").id;
            egui::ComboBox::from_id_salt("algorithm")
                .selected_text(match cfg.algorithm {
                    AlgorithmName::Pde => "PDE",
                    AlgorithmName::Nsga2 => "NSGA-II",
                })
                .show_ui(ui, |ui| {
                    ui.selectable_value(&mut cfg.algorithm, AlgorithmName::Pde, "PDE");
                    ui.selectable_value(&mut cfg.algorithm, AlgorithmName::Nsga2, "NSGA-II");
                })
                .response
                .labelled_by(row_label);
            ui.end_row();
            match cfg.algorithm {
                AlgorithmName::Pde => {
                    let row_label = ui.label("population").id;
                    ui.add(egui::DragValue::new(&mut cfg.pde.population).range(4..=1000))
                        .labelled_by(row_label);
                    ui.end_row();
                    let row_label = ui.label("crossover").id;
                    ui.add(
                        egui::DragValue::new(&mut cfg.pde.crossover_rate)
                            .range(0.0..=1.0)
                            .speed(0.01),
                    )
                    .labelled_by(row_label);
                    ui.end_row();
                    let row_label = ui.label("mutation").id;
                    ui.add(
                        egui::DragValue::new(&mut cfg.pde.mutation_rate)
                            .range(0.0..=1.0)
                            .speed(0.001),
                    )
                    .labelled_by(row_label);
                    ui.end_row();
                    let row_label = ui.label("child attempts").id;
                    ui.add(egui::DragValue::new(&mut cfg.pde.max_child_attempts).range(1..=20))
                        .labelled_by(row_label);
                    ui.end_row();
                }
                AlgorithmName::Nsga2 => {
                    let row_label = ui.label("population").id;
                    ui.add(egui::DragValue::new(&mut cfg.nsga2.population).range(4..=1000))
                        .labelled_by(row_label);
                    ui.end_row();
                }
            }
            let row_label = ui.label("evolution maze").id;
            let mut m = cfg.evolution.mazes.first().cloned().unwrap_or_default();
            maze_choice_ui(ui, "evo-maze", &mut m, row_label);
            if cfg.evolution.mazes.first() != Some(&m) {
                cfg.evolution.mazes = vec![m];
            }
            ui.end_row();
            let row_label = ui.label("time limit s").id;
            let mut t = cfg.episode.time_limit_secs.unwrap_or(60.0);
            if ui
                .add(egui::DragValue::new(&mut t).range(1.0..=600.0))
                .labelled_by(row_label)
                .changed()
            {
                cfg.episode.time_limit_secs = Some(t);
            }
            ui.end_row();
            ui.label("noise");
            ui.horizontal(|ui| {
                ui.checkbox(&mut cfg.noise.sensors, "sensors");
                ui.checkbox(&mut cfg.noise.wheels, "wheels");
            });
            ui.end_row();
            let row_label = ui.label("robustness trials").id;
            ui.add(egui::DragValue::new(&mut cfg.robustness.trials).range(0..=100))
                .labelled_by(row_label);
            ui.end_row();
            let row_label = ui.label("live refresh Hz").id;
            ui.add(
                egui::DragValue::new(&mut self.settings.live_refresh_hz)
                    .range(LIVE_REFRESH_HZ_RANGE)
                    .speed(0.1),
            )
            .labelled_by(row_label)
            .on_hover_text(
                "How often the views redraw for new generations while evolving (input always \
                 redraws at once). On a software renderer every frame takes CPU from evolution; \
                 on a GPU, raise it freely.",
            );
            ui.end_row();
            let row_label = ui.label("smooth lines").id;
            let software = self.software_renderer.unwrap_or(false);
            let auto = format!(
                "auto ({})",
                if software {
                    "off: software renderer"
                } else {
                    "on"
                }
            );
            egui::ComboBox::from_id_salt("line-smoothing")
                .selected_text(match self.settings.line_smoothing {
                    LineSmoothing::Auto => auto.clone(),
                    LineSmoothing::On => "on".to_owned(),
                    LineSmoothing::Off => "off".to_owned(),
                })
                .show_ui(ui, |ui| {
                    let s = &mut self.settings.line_smoothing;
                    ui.selectable_value(s, LineSmoothing::Auto, auto);
                    ui.selectable_value(s, LineSmoothing::On, "on");
                    ui.selectable_value(s, LineSmoothing::Off, "off");
                })
                .response
                .labelled_by(row_label)
                .on_hover_text(
                    "Anti-aliased edges. A software renderer (lavapipe) spends about a quarter \
                     of each frame on them.",
                );
            ui.end_row();
        });
        ui.horizontal(|ui| {
            let l = ui.label("config").id;
            ui.add(egui::TextEdit::singleline(&mut self.settings.config_path).desired_width(120.0))
                .labelled_by(l);
            if ui.button("Load TOML").clicked() {
                self.commands.push(Command::LoadConfig);
            }
            if ui.button("Save TOML").clicked() {
                self.commands.push(Command::SaveConfig);
            }
        });
        ui.horizontal(|ui| {
            let l = ui.label("load").id;
            ui.add(egui::TextEdit::singleline(&mut self.settings.load_path).desired_width(120.0))
                .labelled_by(l);
            if ui.button("Load results / controller").clicked() {
                self.commands.push(Command::Load);
            }
        });
        ui.horizontal(|ui| {
            if ui
                .button("Load as reference front")
                .on_hover_text(
                    "draw that folder's global front beside this one, e.g. NSGA-II beside PDE",
                )
                .clicked()
            {
                self.commands.push(Command::LoadReference);
            }
            if self.reference.is_some() && ui.button("Clear reference").clicked() {
                self.reference = None;
            }
        });
        ui.separator();
        ui.label(egui::RichText::new(&self.status).weak());
        if let Some(e) = self.error.clone() {
            ui.colored_label(Color32::from_rgb(200, 40, 40), format!("Error: {e}"));
            if ui.small_button("dismiss").clicked() {
                self.error = None;
            }
        }
    }

    fn front_list_ui(&mut self, ui: &mut egui::Ui) {
        ui.heading("Front controllers");
        let mut fronts = self.view.all_fronts();
        fronts.sort_by(|a, b| a.run.cmp(&b.run).then(a.hidden.cmp(&b.hidden)));
        egui::ScrollArea::vertical()
            .id_salt("front-list")
            .max_height(160.0)
            .show(ui, |ui| {
                for c in &fronts {
                    let selected = self
                        .selected
                        .as_ref()
                        .is_some_and(|s| s.run == c.run && s.id == c.id);
                    let text = format!(
                        "run {} · id {} · {} hidden · F1 {:.1}",
                        c.run, c.id, c.hidden, c.fitness
                    );
                    if ui.selectable_label(selected, text).clicked() {
                        self.commands.push(Command::Select(c.run, c.id));
                    }
                }
            });
    }

    fn pareto_ui(&mut self, ui: &mut egui::Ui) {
        let plot = Plot::new("pareto")
            .show_background(false)
            .legend(Legend::default())
            .x_axis_label("hidden neurons (F2, minimised)")
            .y_axis_label("F1 (homing fitness, maximised)")
            .include_x(0.0)
            .include_x(15.0)
            .include_y(0.0)
            .height(ui.available_height() * 0.55);
        let view = &self.view;
        // Each run's front once per frame: plotted, and looked up by the hover label.
        let fronts: Vec<(String, Vec<FrontPoint>)> = view
            .runs
            .keys()
            .map(|&run| {
                let points = view
                    .front_of(run)
                    .iter()
                    .map(|c| (c.run, c.id, c.fitness, c.hidden))
                    .collect();
                (format!("run {run} front"), points)
            })
            .collect();
        let global = view.global_front();
        let selected = self.selected.clone();
        let reference = self.reference.clone();
        let lookup = &fronts;
        let plot = plot.label_formatter(move |pos| match pos {
            egui_plot::HoverPosition::NearDataPoint {
                plot_name,
                index,
                position,
            } => lookup
                .iter()
                .find(|(n, _)| n == plot_name)
                .and_then(|(_, v)| v.get(*index))
                .map(|(run, id, f, h)| format!("run {run} id {id}\nF1 {f:.2}, {h} hidden"))
                .or_else(|| {
                    Some(format!(
                        "{plot_name}\n{} hidden, F1 {:.1}",
                        position.x, position.y
                    ))
                }),
            egui_plot::HoverPosition::Elsewhere { .. } => None,
        });
        let response = plot.show(ui, |plot_ui| {
            // `fronts` was built from `view.runs` in the same (sorted) order.
            for ((&run, r), (name, points)) in view.runs.iter().zip(&fronts) {
                let [cr, cg, cb] = run_color(run);
                let pop: Vec<[f64; 2]> = r
                    .population
                    .iter()
                    .map(|i| [i.objectives[1], i.objectives[0]])
                    .collect();
                if !pop.is_empty() {
                    plot_ui.points(
                        Points::new(format!("run {run} population"), PlotPoints::from(pop))
                            .radius(2.0)
                            .color(Color32::from_rgba_unmultiplied(cr, cg, cb, 90)),
                    );
                }
                let front: Vec<[f64; 2]> =
                    points.iter().map(|&(_, _, f, h)| [h as f64, f]).collect();
                plot_ui.points(
                    Points::new(name.as_str(), PlotPoints::from(front))
                        .radius(4.5)
                        .color(Color32::from_rgb(cr, cg, cb))
                        .filled(true),
                );
            }
            if !global.is_empty() {
                let mut g: Vec<[f64; 2]> = global
                    .iter()
                    .map(|c| [c.hidden as f64, c.fitness])
                    .collect();
                g.sort_by(|a, b| a[0].total_cmp(&b[0]));
                plot_ui.line(
                    Line::new("global front", PlotPoints::from(g.clone()))
                        .color(Color32::BLACK)
                        .style(egui_plot::LineStyle::dashed_dense()),
                );
                plot_ui.points(
                    Points::new("global front points", PlotPoints::from(g))
                        .radius(7.0)
                        .shape(MarkerShape::Diamond)
                        .filled(false)
                        .color(Color32::BLACK),
                );
            }
            if let Some((label, front)) = &reference {
                let mut g: Vec<[f64; 2]> =
                    front.iter().map(|c| [c.hidden as f64, c.fitness]).collect();
                g.sort_by(|a, b| a[0].total_cmp(&b[0]));
                plot_ui.line(
                    Line::new(format!("reference: {label}"), PlotPoints::from(g.clone()))
                        .color(Color32::from_rgb(150, 150, 150))
                        .style(egui_plot::LineStyle::dotted_dense()),
                );
                plot_ui.points(
                    Points::new(format!("reference: {label} points"), PlotPoints::from(g))
                        .radius(6.0)
                        .shape(MarkerShape::Square)
                        .filled(false)
                        .color(Color32::from_rgb(150, 150, 150)),
                );
            }
            if let Some(s) = &selected {
                plot_ui.points(
                    Points::new(
                        "selected",
                        PlotPoints::from(vec![[s.hidden as f64, s.fitness]]),
                    )
                    .radius(9.0)
                    .shape(MarkerShape::Circle)
                    .filled(false)
                    .color(palette::SELECTED),
                );
            }
        });
        if response.response.clicked()
            && let Some(pointer) = response.response.interact_pointer_pos()
        {
            let nearest = self
                .view
                .all_fronts()
                .into_iter()
                .map(|c| {
                    let p = response
                        .transform
                        .position_from_point(&egui_plot::PlotPoint::new(
                            c.hidden as f64,
                            c.fitness,
                        ));
                    (p.distance(pointer), c)
                })
                .min_by(|a, b| a.0.total_cmp(&b.0));
            if let Some((d, c)) = nearest
                && d < 14.0
            {
                self.commands.push(Command::Select(c.run, c.id));
            }
        }
    }

    fn metrics_ui(&mut self, ui: &mut egui::Ui) {
        ui.columns(3, |cols| {
            for (k, (title, pick)) in [("best F1", 1usize), ("hypervolume", 2), ("evaluations", 3)]
                .into_iter()
                .enumerate()
            {
                Plot::new(format!("metric-{title}"))
                    .show_background(false)
                    .legend(Legend::default())
                    .height(140.0)
                    .x_axis_label("generation")
                    .y_axis_label(title)
                    .show(&mut cols[k], |plot_ui| {
                        for (&run, r) in &self.view.runs {
                            let [cr, cg, cb] = run_color(run);
                            let pts: Vec<[f64; 2]> = r
                                .history
                                .iter()
                                .map(|h| {
                                    let y = match pick {
                                        1 => h.1,
                                        2 => h.2,
                                        _ => h.3 as f64,
                                    };
                                    [h.0 as f64, y]
                                })
                                .collect();
                            plot_ui.line(
                                Line::new(format!("run {run}"), PlotPoints::from(pts))
                                    .color(Color32::from_rgb(cr, cg, cb)),
                            );
                        }
                    });
            }
        });
        let evals: u64 = self
            .view
            .runs
            .values()
            .filter_map(|r| r.history.last().map(|h| h.3))
            .sum();
        ui.horizontal(|ui| {
            ui.label(format!(
                "{evals} evaluations so far (PDE's rejected children included)"
            ));
            ui.checkbox(&mut self.show_fps, "fps");
            if self.show_fps {
                ui.label(format!("{:.0} frames/s", self.fps));
            }
        });
    }

    fn robustness_ui(&self, ui: &mut egui::Ui) {
        let Some(r) = &self.view.robustness else {
            ui.label("Robustness table: after the last run, every front controller is tested in each test maze.");
            return;
        };
        ui.heading("Robustness (the paper's Table 3)");
        egui::Grid::new("robustness")
            .striped(true)
            .num_columns(5)
            .show(ui, |ui| {
                for h in [
                    "environment",
                    "success %",
                    "mean time s",
                    "paper %",
                    "paper s",
                ] {
                    ui.strong(h);
                }
                ui.end_row();
                for m in &r.per_maze {
                    let paper = crate::robustness::PAPER_TABLE3
                        .iter()
                        .find(|p| p.0 == m.maze);
                    ui.label(crate::report::paper_name(&m.maze));
                    ui.label(format!("{:.1}", m.success_rate));
                    ui.label(m.mean_time_secs.map_or("–".into(), |t| format!("{t:.1}")));
                    ui.label(paper.map_or("–".into(), |p| format!("{:.2}", p.1)));
                    ui.label(paper.map_or("–".into(), |p| format!("{:.2}", p.2)));
                    ui.end_row();
                }
            });
    }

    fn evolution_tab_ui(&mut self, ui: &mut egui::Ui) {
        egui::Panel::bottom("metrics")
            .resizable(true)
            .default_size(260.0)
            .show(ui, |ui| {
                self.metrics_ui(ui);
                ui.columns(2, |cols| {
                    self.front_list_ui(&mut cols[0]);
                    self.robustness_ui(&mut cols[1]);
                });
            });
        egui::Panel::right("pareto-panel")
            .resizable(true)
            .default_size(ui.available_width() * 0.5)
            .show(ui, |ui| {
                ui.heading("Pareto front");
                self.pareto_ui(ui);
            });
        egui::CentralPanel::default().show(ui, |ui| {
            ui.heading("Front trajectories");
            let maze = self.evolution_maze.clone().or_else(|| {
                self.experiment()
                    .ok()
                    .and_then(|e| e.evolution_mazes.first().map(|m| m.maze.clone()))
            });
            let Some(maze) = maze else {
                ui.label("No evolution maze.");
                return;
            };
            let (response, t) =
                maze_canvas_ui(ui, &maze, &mut self.settings.evolution_canvas, true);
            let mut fronts = self.view.all_fronts();
            // Best last so it is drawn on top; colour by rank so the best stand out.
            fronts.sort_by(|a, b| a.fitness.total_cmp(&b.fitness));
            let n = fronts.len().max(1);
            let layers: Vec<TrajectoryLayer<'_>> = fronts
                .iter()
                .enumerate()
                .map(|(k, c)| {
                    let rank = k as f32 / n as f32;
                    let is_sel = self
                        .selected
                        .as_ref()
                        .is_some_and(|s| s.run == c.run && s.id == c.id);
                    TrajectoryLayer {
                        poses: &c.trajectory,
                        color: if is_sel {
                            palette::SELECTED
                        } else {
                            Color32::from_rgba_unmultiplied(
                                (40.0 + 200.0 * rank) as u8,
                                60,
                                (200.0 - 160.0 * rank) as u8,
                                (60.0 + 195.0 * rank) as u8,
                            )
                        },
                        width: if is_sel { 3.0 } else { 1.0 + 1.5 * rank },
                    }
                })
                .collect();
            draw_trajectories(&ui.painter_at(response.rect), &t, &layers);
        });
    }

    fn replay_tab_ui(&mut self, ui: &mut egui::Ui) {
        egui::Panel::top("replay-controls").show(ui, |ui| {
            ui.horizontal(|ui| {
                let maze_label = ui.label("maze").id;
                let before = self.settings.replay_maze.clone();
                maze_choice_ui(ui, "replay-maze", &mut self.settings.replay_maze, maze_label);
                if ui.selectable_label(self.settings.replay_maze == super::editor::EDITOR_MAZE, "editor's maze").clicked() {
                    self.settings.replay_maze = super::editor::EDITOR_MAZE.to_owned();
                }
                let row_label = ui.label("noise seed").id;
                ui.add(egui::DragValue::new(&mut self.settings.replay_seed)).labelled_by(row_label);
                if ui.button("Replay selected").clicked()
                    && let Some(s) = &self.selected
                {
                    self.commands.push(Command::Select(s.run, s.id));
                }
                let before_baseline = self.settings.baseline;
                let baseline_label = ui.label("hand-written").id;
                egui::ComboBox::from_id_salt("baseline-kind")
                    .selected_text(self.settings.baseline.label())
                    .show_ui(ui, |ui| {
                        for kind in BaselineKind::ALL {
                            ui.selectable_value(&mut self.settings.baseline, kind, kind.label());
                        }
                    })
                    .response
                    .labelled_by(baseline_label);
                if ui.button("Replay baseline").clicked()
                    || before_baseline != self.settings.baseline
                {
                    self.commands.push(Command::ReplayBaseline);
                }
                if before != self.settings.replay_maze {
                    match &self.selected {
                        Some(s) => self.commands.push(Command::Select(s.run, s.id)),
                        None => self.commands.push(Command::ReplayBaseline),
                    }
                }
            });
            if let Some(r) = &mut self.replay {
                r.controls_ui(ui);
            } else {
                ui.label("Select a front controller (click it in the Pareto plot or the list), load one, or replay the baseline.");
            }
        });
        let Some(replay) = &mut self.replay else {
            return;
        };
        egui::Panel::right("replay-side")
            .default_size(340.0)
            .show(ui, |ui| {
                ui.heading("Sensors");
                replay.sensors_ui(ui);
                ui.separator();
                ui.heading("Network");
                replay.network_ui(ui);
            });
        egui::CentralPanel::default().show(ui, |ui| {
            let maze = replay.maze.clone();
            let (response, t) = maze_canvas_ui(ui, &maze, &mut self.settings.replay_canvas, true);
            let painter = ui.painter_at(response.rect);
            let path = replay.path_so_far();
            draw_trajectories(
                &painter,
                &t,
                &[TrajectoryLayer {
                    poses: &path,
                    color: Color32::from_rgb(40, 90, 200),
                    width: 2.0,
                }],
            );
            if let Some(rec) = replay.current() {
                draw_robot(
                    &painter,
                    &t,
                    &RobotLayer {
                        pose: rec.pose,
                        observation: Some(rec.observation),
                    },
                );
            }
        });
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

/// A combo box of the bundled mazes, or a path typed in.
pub fn maze_choice_ui(ui: &mut egui::Ui, id: &str, value: &mut String, label: egui::Id) {
    egui::ComboBox::from_id_salt(id)
        .selected_text(value.as_str())
        .show_ui(ui, |ui| {
            for (stem, _) in bundled::MAZES {
                ui.selectable_value(value, stem.to_owned(), stem);
            }
        })
        .response
        .labelled_by(label);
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
        if let Some(r) = &mut self.replay {
            r.advance(f64::from(dt));
            if r.playing {
                ctx.request_repaint();
            }
        }
        egui::Panel::top("tabs").show(ui, |ui| {
            ui.horizontal(|ui| {
                ui.strong("rf-homing");
                ui.separator();
                ui.selectable_value(&mut self.settings.tab, Tab::Evolution, "Evolution");
                ui.selectable_value(&mut self.settings.tab, Tab::Replay, "Replay");
                ui.selectable_value(&mut self.settings.tab, Tab::Editor, "Maze editor");
                ui.separator();
                ui.label(egui::RichText::new(&self.view.source).weak());
            });
        });
        egui::Panel::left("controls")
            .resizable(true)
            .default_size(300.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| self.controls_ui(ui));
            });
        egui::CentralPanel::default().show(ui, |ui| match self.settings.tab {
            Tab::Evolution => self.evolution_tab_ui(ui),
            Tab::Replay => self.replay_tab_ui(ui),
            Tab::Editor => {
                let out = self.editor.ui(ui);
                self.commands.extend(out);
            }
        });
        self.run_commands(&ctx);
        if self.is_running() {
            ctx.request_repaint_after(self.settings.live_refresh_interval());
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
