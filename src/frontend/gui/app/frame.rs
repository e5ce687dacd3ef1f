//! One frame of the workbench: what the background threads sent, the top bar, the settings panel, the tab shown and the dialogs, each laid out from the app's state, collecting commands.

use egui::Color32;

use crate::frontend::gui::command::{CloseChoice, Command};
use crate::frontend::gui::controller::evolution::CloseQuestion;
use crate::frontend::gui::evaluate::EvaluateTarget;
use crate::frontend::gui::panels::evaluate::evaluate_ui;
use crate::frontend::gui::panels::evolution::{EvolutionPanel, evolution_ui};
use crate::frontend::gui::panels::maze_choice::{
    MazeChoice, generated_choices, maze_choices, recent_choices,
};
use crate::frontend::gui::panels::replay::replay_ui;
use crate::frontend::gui::panels::settings::{RunStatus, run_panel_ui, settings_ui};
use crate::frontend::gui::settings::{EDITOR_MAZE, Tab};
use crate::session::evaluate::protocol_refusal;

use super::{SIDE_PANEL_DEFAULT_W, SIDE_PANEL_MAX_W, SIDE_PANEL_MIN_W, WorkbenchApp};

/// How often the evaluate tab redraws its count of trials while an evaluation runs.
const EVALUATION_PROGRESS_INTERVAL: std::time::Duration = std::time::Duration::from_millis(250);

impl WorkbenchApp {
    /// The dialog of a command that would lose or replace something.
    pub(super) fn confirmation_ui(&mut self, ctx: &egui::Context) {
        let Some(c) = &self.confirmation else {
            return;
        };
        let mut answer = None;
        let modal = egui::Modal::new(egui::Id::unique("confirm-discard")).show(ctx, |ui| {
            ui.set_max_width(360.0);
            ui.heading(c.title);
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

    /// The dialog of what closing the window would lose, or of the stop it waits for.
    pub(super) fn close_ui(&mut self, ctx: &egui::Context) {
        if self.close_after.is_some() {
            egui::Modal::new(egui::Id::unique("closing")).show(ctx, |ui| {
                ui.horizontal(|ui| {
                    ui.spinner();
                    ui.label("Stopping after the current generation, then closing…");
                });
            });
            return;
        }
        let Some(q) = self.closing.clone() else {
            return;
        };
        let mut answer = None;
        let modal = egui::Modal::new(egui::Id::unique("close-question")).show(ctx, |ui| {
            ui.set_max_width(420.0);
            ui.heading("Close the window?");
            ui.add(egui::Label::new(q.text()).wrap());
            match q {
                CloseQuestion::StopRunning { .. } => {
                    ui.horizontal(|ui| {
                        if ui.button("Stop and close").clicked() {
                            answer = Some(CloseChoice::StopAndClose);
                        }
                        if ui.button("Keep evolving").clicked() {
                            answer = Some(CloseChoice::Cancel);
                        }
                    });
                }
                CloseQuestion::NotSaved { .. } => {
                    let l = ui.label("save to").id;
                    ui.add(
                        egui::TextEdit::singleline(&mut self.settings.results_path)
                            .hint_text("a new or empty folder")
                            .desired_width(f32::INFINITY),
                    )
                    .labelled_by(l);
                    ui.horizontal(|ui| {
                        let named = !self.settings.results_path.trim().is_empty();
                        if ui
                            .add_enabled(named, egui::Button::new("Save results and close"))
                            .on_disabled_hover_text("type the folder to save it to first")
                            .clicked()
                        {
                            answer = Some(CloseChoice::SaveAndClose);
                        }
                        if ui.button("Close without saving").clicked() {
                            answer = Some(CloseChoice::CloseWithoutSaving);
                        }
                        if ui.button("Cancel").clicked() {
                            answer = Some(CloseChoice::Cancel);
                        }
                    });
                }
            }
        });
        if answer.is_none() && modal.should_close() {
            answer = Some(CloseChoice::Cancel);
        }
        if let Some(a) = answer {
            self.commands.push(Command::Close(a));
        }
    }

    /// Once per frame: the frame rate, the drawing settings, what the background threads sent.
    pub(super) fn begin_frame(&mut self, ctx: &egui::Context, frame: &eframe::Frame) {
        if self.frames == 0 {
            let ctx = ctx.clone();
            self.wake = std::sync::Arc::new(move |after| ctx.request_repaint_after(after));
        }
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
        let window = self.fps_window.0.elapsed().as_secs_f32();
        if window >= 1.0 {
            self.fps = (self.frames - self.fps_window.1) as f32 / window;
            self.fps_window = (std::time::Instant::now(), self.frames);
        }
        let follow = self.evolution.poll(self.frames, &mut self.error);
        self.commands.extend(follow);
        if self.evaluate.poll() && self.settings.tab == Tab::Evaluate {
            ctx.request_repaint_after(EVALUATION_PROGRESS_INTERVAL);
        }
        // A replay plays only while its tab is shown: hidden, it stands still and asks for
        // no frames (it goes on where it was when the tab comes back).
        let dt = ctx.input(|i| i.stable_dt).clamp(0.0, 0.25);
        if self.settings.tab == Tab::Replay && self.replay.advance(f64::from(dt)) {
            ctx.request_repaint();
        }
    }

    /// The top bar: the settings panel's toggle, the tabs, where the data came from.
    pub(super) fn tabs_ui(&mut self, ui: &mut egui::Ui) {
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
                ui.add(
                    egui::Label::new(egui::RichText::new(&self.evolution.view.source).weak())
                        .truncate(),
                );
            });
        });
    }

    /// The settings panel at the left, collapsible and resizable.
    pub(super) fn side_panel_ui(&mut self, ui: &mut egui::Ui) {
        let status = self.evolution.status_line();
        let results_note = self.evolution.results_note();
        let run = RunStatus {
            running: self.evolution.is_running(),
            paused: matches!(
                self.evolution.run_state(),
                Some(crate::model::evo::RunState::Paused { .. })
            ),
            progress: self.evolution.progress(&self.settings),
            status: &status,
            error: self.error.as_deref(),
            field_note: self.field_note.as_deref(),
            config_note: self.evolution.config_note.as_deref(),
            has_reference: self.evolution.reference.is_some(),
            results_note: results_note.as_deref(),
            can_save_results: !self.evolution.is_running()
                && self.evolution.home().is_some_and(|h| !h.saved),
            evolution_mazes: maze_choices(
                self.editor
                    .file()
                    .map(|f| MazeChoice {
                        value: f.to_owned(),
                        label: format!("editor's maze: {f}"),
                    })
                    .into_iter()
                    .chain(recent_choices(&self.settings.recent_mazes)),
            ),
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
                // The run controls stay in view, whatever the settings are scrolled to.
                run_panel_ui(ui, settings, &run, commands);
                ui.separator();
                egui::ScrollArea::vertical()
                    .id_salt("controls-scroll")
                    .show(ui, |ui| settings_ui(ui, settings, &run, commands));
            });
        settings.side_panel_open = open;
    }

    /// The tab shown.
    pub(super) fn central_ui(&mut self, ui: &mut egui::Ui) {
        let selected = self.evolution.selected.as_ref().map(|c| (c.key, c.score));
        egui::CentralPanel::default().show(ui, |ui| match self.settings.tab {
            Tab::Evolution => {
                let maze = self.evolution.maze();
                let config = self.evolution.shown_config(&self.settings.config);
                let keeps_archive =
                    config.qd_params().is_some() || !self.evolution.view.archive_runs().is_empty();
                let plane = config.descriptor().plane();
                self.evolution_drawn = Some(evolution_ui(
                    ui,
                    EvolutionPanel {
                        view: &self.evolution.view,
                        selected,
                        reference: self.evolution.reference.as_ref(),
                        maze: maze.as_deref(),
                        canvas: &mut self.settings.evolution_canvas,
                        show_fps: &mut self.show_fps,
                        fps: self.fps,
                        lower_view: &mut self.settings.lower_view,
                        raster: &mut self.evolution_raster,
                        archive: keeps_archive.then_some((&mut self.archive_panel, plane)),
                        maze_view: &mut self.settings.maze_view,
                        export_path: &mut self.settings.export_path,
                        export_note: self.evolution.export_note.as_ref(),
                    },
                    &mut self.commands,
                ));
            }
            Tab::Replay => {
                let sample = self.evolution.view.current_sample();
                let mazes = maze_choices(
                    std::iter::once(MazeChoice {
                        value: EDITOR_MAZE.to_owned(),
                        label: format!("editor's maze ({})", self.editor.stem()),
                    })
                    .chain(recent_choices(&self.settings.recent_mazes))
                    .chain(
                        sample
                            .as_ref()
                            .map(|s| generated_choices(&s.mazes).collect::<Vec<_>>())
                            .unwrap_or_default(),
                    ),
                );
                replay_ui(
                    ui,
                    &mut self.settings,
                    self.replay.shown.as_mut(),
                    selected.map(|s| s.0),
                    &mazes,
                    &mut self.commands,
                );
            }
            Tab::Editor => {
                let out =
                    self.editor_panel
                        .ui(&mut self.editor, ui, self.settings.baseline.label());
                self.commands.extend(out);
            }
            Tab::Evaluate => {
                let front = self.evolution.view.all_fronts();
                let refusal = match self.settings.eval_target {
                    EvaluateTarget::Front => front.iter().find_map(|c| protocol_refusal(c)),
                    EvaluateTarget::Selected => {
                        self.evolution.selected.as_ref().and_then(protocol_refusal)
                    }
                };
                evaluate_ui(
                    ui,
                    &mut self.settings,
                    &mut self.evaluate,
                    (front.len(), self.evolution.selected.is_some()),
                    refusal.as_deref(),
                    &mut self.commands,
                );
            }
        });
    }
}
