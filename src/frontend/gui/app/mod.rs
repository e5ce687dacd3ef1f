//! The workbench app: the persisted settings beside the tabs' controllers (evolution, evaluation, replay, editor); each frame lays out the panels (`frame`: the tabs, the settings panel, the tab shown, the dialogs), which collect commands, and then routes each command to the controller of its tab.

mod frame;

use std::collections::VecDeque;

use egui::Color32;

use crate::session::Launch;

use super::command::{CloseChoice, Command, Confirmation, EvolutionCommand, ReplayCommand};
use super::controller::Wake;
use super::controller::editor::EditorController;
use super::controller::evaluation::{EvaluateInputs, EvaluationController};
use super::controller::evolution::{
    CloseQuestion, EvolutionContext, EvolutionController, resume_command,
};
use super::controller::replay::{NO_SELECTION, ReplayController, ReplayInputs, maze_for};
use super::panels::archive::ArchivePanel;
use super::panels::editor::EditorPanel;
use super::panels::evolution::EvolutionDrawn;
use super::raster::RasterLayer;
use super::replay::Driver;
use super::settings::EDITOR_MAZE;
use super::settings::{Settings, Tab};

/// The app.
pub struct WorkbenchApp {
    /// Persisted settings.
    pub settings: Settings,
    /// The evolution tab: the experiment shown, the selection, the worker.
    pub evolution: EvolutionController,
    /// The replay tab: the episode shown.
    pub replay: ReplayController,
    /// The maze editor's document.
    pub editor: EditorController,
    /// The maze editor's own view state (selection, tool, canvas).
    pub editor_panel: EditorPanel,
    /// The evaluate tab: the evaluation running or last shown.
    pub evaluate: EvaluationController,
    /// Errors to show.
    pub error: Option<String>,
    /// A field changed what was typed into it (out of its bounds, not a number).
    pub field_note: Option<String>,
    /// A command waiting for the user to confirm that it may discard the experiment shown.
    pub confirmation: Option<Confirmation>,
    /// Where the evolution tab drew its views last (tests aim the pointer with it).
    pub evolution_drawn: Option<EvolutionDrawn>,
    /// The evolution tab's maze and trajectories as last drawn.
    pub evolution_raster: RasterLayer,
    /// The archive view's state (the run shown, the cell listed, its picture).
    pub archive_panel: ArchivePanel,
    /// Frames drawn (for the FPS readout).
    pub frames: u64,
    /// Show the frame rate.
    pub show_fps: bool,
    commands: Vec<Command>,
    /// Frames drawn per wall-clock second, over the last full second.
    fps: f32,
    /// When the current one-second frame count began, and `frames` then.
    fps_window: (std::time::Instant, u64),
    /// Whether wgpu runs on a CPU (lavapipe, llvmpipe…); `None` until known or where there is
    /// no wgpu (tests).
    software_renderer: Option<bool>,
    /// Asks the window for a frame (set on the first frame, when the context is known).
    wake: Wake,
    /// What closing the window asks, while the dialog is shown.
    pub closing: Option<CloseQuestion>,
    /// The answer to it, carried out once the experiment running has stopped.
    close_after: Option<CloseChoice>,
    /// Closing was answered: the next close request goes through.
    may_close: bool,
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
            editor: EditorController::restore(
                settings.editor.take(),
                super::settings::DEFAULT_EDITOR_PATH,
            ),
            editor_panel: EditorPanel::default(),
            evaluate: EvaluationController::default(),
            evolution: EvolutionController::new(launch.rerun.clone(), &settings.config),
            replay: ReplayController::default(),
            settings,
            error,
            field_note: None,
            confirmation: None,
            evolution_drawn: None,
            evolution_raster: RasterLayer::default(),
            archive_panel: ArchivePanel::default(),
            frames: 0,
            commands: Vec::new(),
            fps: 0.0,
            fps_window: (std::time::Instant::now(), 0),
            software_renderer: None,
            show_fps: std::env::var_os("RF_HOMING_SHOW_FPS").is_some(),
            wake: super::controller::no_wake(),
            closing: None,
            close_after: None,
            may_close: false,
        };
        if let Some(p) = &launch.config
            && app.error.is_none()
        {
            app.evolution.config_file = super::files::LoadedToml::read(p);
        }
        app.evolution.config_baseline = app.settings.config_baseline.take();
        if launch.config.is_some() || launch.overrides != Default::default() {
            // The settings are the command line's: nothing edited yet.
            app.evolution.config_baseline = Some(app.settings.config.clone());
        }
        if launch.start {
            app.commands
                .push(Command::Evolution(EvolutionCommand::Start));
        }
        app
    }

    /// Names the results folder the next experiment is written to (`--run --out DIR`).
    #[must_use]
    pub fn with_results_folder(mut self, out: Option<std::path::PathBuf>) -> Self {
        if let Some(dir) = out {
            self.settings.results_path = dir.display().to_string();
        }
        self
    }

    /// Queues a command as if a panel had asked for it (tests drive the app this way too).
    pub fn push(&mut self, c: Command) {
        self.commands.push(c);
    }

    /// Whether evolution is running in the background (paused or not).
    pub fn is_running(&self) -> bool {
        self.evolution.is_running()
    }

    /// What the status line says: what the running experiment does now, else the outcome of
    /// the last thing done.
    pub fn status_line(&self) -> String {
        self.evolution.status_line()
    }

    /// Runs what the panels asked for, after the frame was laid out, and what follows from
    /// it; the next frame (asked for at once) shows the outcome.
    fn run_commands(&mut self, ctx: &egui::Context) {
        let mut queue: VecDeque<Command> = std::mem::take(&mut self.commands).into();
        if queue.is_empty() {
            return;
        }
        while let Some(c) = queue.pop_front() {
            let c = match c {
                Command::Confirmed(c) => {
                    self.confirmation = None;
                    *c
                }
                Command::Evolution(e) => match self.evolution.before(&e, &self.settings) {
                    Ok(Some(q)) => {
                        self.confirmation = Some(q);
                        continue;
                    }
                    Ok(None) => Command::Evolution(e),
                    Err(e) => {
                        self.error = Some(e);
                        continue;
                    }
                },
                c => c,
            };
            match self.run_command(c) {
                Ok(follow) => queue.extend(follow),
                Err(e) => self.error = Some(e),
            }
        }
        ctx.request_repaint();
    }

    /// Routes one command to the controller of its tab; returns the commands that follow.
    fn run_command(&mut self, c: Command) -> Result<Vec<Command>, String> {
        match c {
            Command::Evolution(c) => {
                if let EvolutionCommand::UseForEvolution(f) | EvolutionCommand::UseForTests(f) = &c
                {
                    self.settings.remember_maze(f);
                }
                let starts = matches!(c, EvolutionCommand::Start | EvolutionCommand::Step);
                let follow = self.evolution.handle(
                    c,
                    &mut EvolutionContext {
                        settings: &mut self.settings,
                        error: &mut self.error,
                        wake: &self.wake,
                    },
                );
                if starts {
                    self.evolution.set_frames_at_start(self.frames);
                }
                follow
            }
            Command::Replay(c) => {
                if c == ReplayCommand::Selected
                    && let Some(m) = self
                        .evolution
                        .selected
                        .as_ref()
                        .and_then(|s| maze_for(s, &self.settings.replay_maze))
                {
                    self.settings.replay_maze = m;
                }
                let sample = self.evolution.view.current_sample();
                let inputs = ReplayInputs {
                    settings: &self.settings,
                    selected: self.evolution.selected.as_ref(),
                    editor: &self.editor,
                    generated: sample.as_ref().map_or(&[], |s| s.mazes.as_slice()),
                };
                self.replay.handle(c, &inputs).map(|()| Vec::new())
            }
            Command::Evaluate(c) => {
                let mut inputs = EvaluateInputs {
                    settings: &mut self.settings,
                    front: self.evolution.view.all_fronts(),
                    selected: self.evolution.selected.as_ref(),
                    source: &self.evolution.view.source,
                    editor: &self.editor,
                };
                self.evaluate.handle(c, &mut inputs, &self.wake);
                Ok(Vec::new())
            }
            Command::Editor(c) => {
                self.editor.handle(c);
                if let Some(f) = self.editor.file() {
                    self.settings.remember_maze(f);
                }
                Ok(Vec::new())
            }
            Command::TryEditorMaze { baseline } => {
                self.try_editor_maze(baseline);
                Ok(Vec::new())
            }
            Command::Confirmed(c) => self.run_command(*c),
            Command::Ask(q) => {
                self.confirmation = Some(*q);
                Ok(Vec::new())
            }
            Command::CancelConfirmation => {
                self.confirmation = None;
                Ok(Vec::new())
            }
            Command::DismissError => {
                self.error = None;
                Ok(Vec::new())
            }
            Command::FieldNote(n) => {
                self.field_note = Some(n);
                Ok(Vec::new())
            }
            Command::DismissNote => {
                self.field_note = None;
                Ok(Vec::new())
            }
            Command::Close(choice) => {
                self.closing = None;
                if choice != CloseChoice::Cancel {
                    self.evolution.request_stop();
                    self.close_after = Some(choice);
                }
                Ok(Vec::new())
            }
        }
    }

    /// Asked to close: the window stays open, with a question, while closing would lose an
    /// experiment not saved or cut one short.
    fn close_requested(&mut self, ctx: &egui::Context) {
        if !ctx.input(|i| i.viewport().close_requested()) || self.may_close {
            return;
        }
        if let Some(q) = self.evolution.close_question() {
            ctx.send_viewport_cmd(egui::ViewportCommand::CancelClose);
            self.closing = Some(q);
        }
    }

    /// Carries out the answer to closing once the experiment has stopped: saves it if asked,
    /// says where it is, and closes.
    fn close_when_stopped(&mut self, ctx: &egui::Context) {
        let Some(choice) = self.close_after else {
            return;
        };
        if self.evolution.is_running() {
            ctx.request_repaint_after(std::time::Duration::from_millis(100));
            return;
        }
        self.close_after = None;
        if choice == CloseChoice::SaveAndClose
            && let Err(e) = self.evolution.save_results(&mut self.settings)
        {
            self.error = Some(e);
            return;
        }
        if let Some(h) = self.evolution.home().filter(|h| h.saved) {
            eprintln!(
                "rf-homing: the experiment is in {}; {} goes on from its checkpoint if it was stopped",
                h.dir.display(),
                resume_command(&h.dir)
            );
        }
        self.may_close = true;
        ctx.send_viewport_cmd(egui::ViewportCommand::Close);
    }

    /// Drives in the editor's maze and shows it in the replay tab; an invalid maze, or no
    /// controller to drive, stays in the editor with why.
    fn try_editor_maze(&mut self, baseline: bool) {
        // Checked before leaving the editor: an invalid maze stays in view with why.
        if let Err(e) = self.editor.valid_maze() {
            self.editor.error = Some(e);
            return;
        }
        let driver = match (&self.evolution.selected, baseline) {
            (_, true) => Driver::Baseline(self.settings.baseline),
            (Some(s), false) => Driver::Ann(Box::new(s.clone())),
            (None, false) => {
                self.editor.error = Some(NO_SELECTION.to_owned());
                return;
            }
        };
        let previous_maze =
            std::mem::replace(&mut self.settings.replay_maze, EDITOR_MAZE.to_owned());
        let inputs = ReplayInputs {
            settings: &self.settings,
            selected: self.evolution.selected.as_ref(),
            editor: &self.editor,
            generated: &[],
        };
        if let Err(e) = self.replay.start(driver, &inputs) {
            self.settings.replay_maze = previous_maze;
            self.editor.error = Some(e);
            return;
        }
        self.editor.error = None;
        self.settings.tab = Tab::Replay;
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

/// The settings panel's width at first, and the range it can be dragged to, points.
pub const SIDE_PANEL_DEFAULT_W: f32 = 270.0;
/// The narrowest the settings panel can be dragged (narrower, it collapses).
pub const SIDE_PANEL_MIN_W: f32 = 200.0;
/// The widest the settings panel can be dragged.
pub const SIDE_PANEL_MAX_W: f32 = 600.0;

impl eframe::App for WorkbenchApp {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        let ctx = ui.ctx().clone();
        self.begin_frame(&ctx, frame);
        self.close_requested(&ctx);
        self.close_when_stopped(&ctx);
        self.tabs_ui(ui);
        self.side_panel_ui(ui);
        self.central_ui(ui);
        if let Some(r) = &self.replay.shown {
            self.settings.replay_speed = r.speed;
        }
        self.confirmation_ui(&ctx);
        self.close_ui(&ctx);

        self.run_commands(&ctx);
        if self.evolution.refresh_preview(&self.settings.config) {
            ctx.request_repaint();
        }
    }

    fn clear_color(&self, visuals: &egui::Visuals) -> [f32; 4] {
        panel_fill(visuals.dark_mode).to_normalized_gamma_f32()
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        self.settings.editor = Some(self.editor.memory());
        self.settings.config_baseline = self.evolution.config_baseline.clone();
        eframe::set_value(storage, eframe::APP_KEY, &self.settings);
    }
}
