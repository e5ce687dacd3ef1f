//! The settings panel: the run controls (always in the same places), progress and the status line, loading results, the experiment's settings (the paper's grid and *Beyond the paper*, bounded as the validation bounds them) and the TOML file they load from and save to.

mod beyond;
mod experiment;
pub mod qd;

use egui::{Color32, vec2};

use crate::frontend::gui::command::{Command, EvolutionCommand};
use crate::frontend::gui::fields::{FieldNotes, bounded};
use crate::frontend::gui::layout::in_rect;
use crate::frontend::gui::settings::Settings;

use beyond::beyond_paper_ui;
use experiment::experiment_grid_ui;

/// The crossover and mutation rates' bounds: what `PdeParams::problems` accepts.
pub const RATE: std::ops::RangeInclusive<f64> = 0.0..=1.0;

/// The field note's margin from the window's bottom-left corner, and its least width, points.
const FIELD_NOTE_MARGIN_PX: f32 = 8.0;
const FIELD_NOTE_MIN_W: f32 = 160.0;

/// Width of each run-control button, so that none moves when another changes its label.
const RUN_BUTTON_W: f32 = 54.0;

/// What the panel shows of the app's runtime state.
pub struct RunStatus<'a> {
    /// Evolution is running in the background (paused or not).
    pub running: bool,
    /// It is paused between generations.
    pub paused: bool,
    /// How far it got: the bar's fraction, its text and its hover text.
    pub progress: (f32, String, String),
    /// The status line.
    pub status: &'a str,
    /// The error to show, if any.
    pub error: Option<&'a str>,
    /// A note on a field that changed what was typed.
    pub field_note: Option<&'a str>,
    /// What the last Load TOML or Save TOML did, shown under those buttons.
    pub config_note: Option<&'a str>,
    /// A reference front is drawn.
    pub has_reference: bool,
    /// Where the experiment evolved here is written, in words.
    pub results_note: Option<&'a str>,
    /// The experiment evolved here is in a temporary folder and has ended: Save results can
    /// move it.
    pub can_save_results: bool,
    /// What the evolution maze's list offers.
    pub evolution_mazes: Vec<crate::frontend::gui::panels::maze_choice::MazeChoice>,
    /// wgpu runs on a CPU.
    pub software_renderer: bool,
}

fn run_button(ui: &mut egui::Ui, enabled: bool, label: &str, hover: &str) -> bool {
    ui.add_enabled(
        enabled,
        egui::Button::new(label).min_size(vec2(RUN_BUTTON_W, 0.0)),
    )
    .on_hover_text(hover)
    .on_disabled_hover_text(hover)
    .clicked()
}

/// The run controls: Start, Pause (Resume while paused), Step and Stop, always in this order
/// and at the same places whatever the state (Reset sits apart, beside the progress bar).
fn run_controls_ui(ui: &mut egui::Ui, run: &RunStatus<'_>, out: &mut Vec<Command>) {
    ui.horizontal_wrapped(|ui| {
        ui.spacing_mut().item_spacing.x = 4.0;
        if run_button(
            ui,
            !run.running,
            "Start",
            "Start a new experiment from these settings",
        ) {
            out.push(Command::Evolution(EvolutionCommand::Start));
        }
        let (label, command) = if run.paused {
            ("Resume", Command::Evolution(EvolutionCommand::Resume))
        } else {
            ("Pause", Command::Evolution(EvolutionCommand::Pause))
        };
        if run_button(
            ui,
            run.running,
            label,
            "Pause or resume between generations",
        ) {
            out.push(command);
        }
        if run_button(
            ui,
            true,
            "Step",
            "One generation, then pause (with nothing running: a new experiment, paused)",
        ) {
            out.push(Command::Evolution(EvolutionCommand::Step));
        }
        if run_button(ui, run.running, "Stop", "Stop after the current generation") {
            out.push(Command::Evolution(EvolutionCommand::Stop));
        }
    });
}

/// The panel's head, which never scrolls away: the run controls, progress and Reset, the
/// status and error lines, and where the experiment is written.
pub fn run_panel_ui(
    ui: &mut egui::Ui,
    settings: &mut Settings,
    run: &RunStatus<'_>,
    out: &mut Vec<Command>,
) {
    ui.heading("Experiment");
    run_controls_ui(ui, run, out);
    let (fraction, text, hover) = &run.progress;
    ui.horizontal(|ui| {
        let reset_w = 50.0;
        ui.add(
            egui::ProgressBar::new(*fraction)
                .text(text.as_str())
                .desired_width((ui.available_width() - reset_w - 8.0).max(60.0)),
        )
        .on_hover_text(hover.as_str());
        if ui
            .add(egui::Button::new("Reset").min_size(vec2(reset_w, 0.0)))
            .on_hover_text("Forget the experiment shown")
            .clicked()
        {
            out.push(Command::Evolution(EvolutionCommand::Reset));
        }
    });
    // Two lines, whatever the text: the buttons below stay where they are when it changes.
    let status_h = 2.0 * ui.text_style_height(&egui::TextStyle::Body) + 2.0;
    let status_rect =
        egui::Rect::from_min_size(ui.cursor().min, vec2(ui.available_width(), status_h));
    ui.allocate_rect(status_rect, egui::Sense::hover())
        .on_hover_text(run.status);
    in_rect(ui, status_rect, |ui| {
        ui.add(egui::Label::new(egui::RichText::new(run.status).weak()).wrap());
    });
    if let Some(e) = run.error {
        ui.add(egui::Label::new(
            egui::RichText::new(format!("Error: {e}")).color(Color32::from_rgb(220, 60, 60)),
        ));
        if ui.small_button("dismiss").clicked() {
            out.push(Command::DismissError);
        }
    }
    if let Some(n) = run.field_note {
        field_note_ui(ui, n, out);
    }
    results_folder_ui(ui, settings, run, out);
}

/// The panel's body, under its head (it scrolls): loading results, the experiment's settings
/// and their TOML file.
pub fn settings_ui(
    ui: &mut egui::Ui,
    settings: &mut Settings,
    run: &RunStatus<'_>,
    out: &mut Vec<Command>,
) {
    let l = ui.label("results folder or controller file").id;
    ui.add(egui::TextEdit::singleline(&mut settings.load_path).desired_width(f32::INFINITY))
        .labelled_by(l);
    ui.horizontal_wrapped(|ui| {
        if ui
            .add_enabled(!run.running, egui::Button::new("Load results / controller"))
            .on_disabled_hover_text("stop the evolution first")
            .clicked()
        {
            out.push(Command::Evolution(EvolutionCommand::Load));
        }
        if ui
            .button("Load as reference front")
            .on_hover_text(
                "draw that folder's global front beside this one, e.g. NSGA-II beside PDE",
            )
            .clicked()
        {
            out.push(Command::Evolution(EvolutionCommand::LoadReference));
        }
        if run.has_reference && ui.button("Clear reference").clicked() {
            out.push(Command::Evolution(EvolutionCommand::ClearReference));
        }
    });
    ui.separator();
    let notes = FieldNotes::new();
    experiment_grid_ui(
        ui,
        settings,
        run.software_renderer,
        &run.evolution_mazes,
        &notes,
    );
    beyond_paper_ui(ui, &mut settings.config, &notes);
    if let Some(n) = notes.take() {
        out.push(Command::FieldNote(n));
    }
    ui.separator();
    let l = ui.label("config file").id;
    ui.add(egui::TextEdit::singleline(&mut settings.config_path).desired_width(f32::INFINITY))
        .labelled_by(l);
    ui.horizontal_wrapped(|ui| {
        if ui.button("Load TOML").clicked() {
            out.push(Command::Evolution(EvolutionCommand::LoadConfig {
                discard: false,
            }));
        }
        if ui.button("Save TOML").clicked() {
            out.push(Command::Evolution(EvolutionCommand::SaveConfig {
                overwrite: false,
            }));
        }
    });
    if let Some(n) = run.config_note {
        ui.add(egui::Label::new(egui::RichText::new(n).weak()).wrap());
    }
}

/// Where the next experiment is written (chosen at Start, as `--out`), and Save results for
/// one kept in a temporary folder.
fn results_folder_ui(
    ui: &mut egui::Ui,
    settings: &mut Settings,
    run: &RunStatus<'_>,
    out: &mut Vec<Command>,
) {
    let l = ui.label("results folder").id;
    ui.horizontal(|ui| {
        let save_w = 90.0;
        ui.add(
            egui::TextEdit::singleline(&mut settings.results_path)
                .hint_text("empty: save later")
                .desired_width((ui.available_width() - save_w - 8.0).max(60.0)),
        )
        .labelled_by(l)
        .on_hover_text(
            "where Start writes the experiment, as headless mode's --out: summary.json, \
             controllers, history.csv, the checkpoint (a new or empty folder); empty, it is \
             kept in a temporary folder until Save results",
        );
        let why_not = if run.running {
            "the experiment is still running: Stop it (or let it finish) first"
        } else {
            "nothing unsaved: the experiment is written to its results folder already"
        };
        if ui
            .add_enabled(
                run.can_save_results,
                egui::Button::new("Save results").min_size(vec2(save_w, 0.0)),
            )
            .on_hover_text("move the experiment evolved here to the results folder typed")
            .on_disabled_hover_text(why_not)
            .clicked()
        {
            out.push(Command::Evolution(EvolutionCommand::SaveResults));
        }
    });
    if let Some(n) = run.results_note {
        ui.add(egui::Label::new(egui::RichText::new(n).weak().small()).truncate())
            .on_hover_text(n);
    }
}

/// A note on a field that changed what was typed: over the panel's foot, where it shows
/// whatever the panel is scrolled to, and where it moves no field when it comes or goes.
fn field_note_ui(ui: &egui::Ui, note: &str, out: &mut Vec<Command>) {
    let width = ui.available_width().max(FIELD_NOTE_MIN_W);
    egui::Area::new(egui::Id::unique("field-note"))
        .order(egui::Order::Foreground)
        .anchor(
            egui::Align2::LEFT_BOTTOM,
            vec2(FIELD_NOTE_MARGIN_PX, -FIELD_NOTE_MARGIN_PX),
        )
        .show(ui.ctx(), |ui| {
            egui::Frame::popup(ui.style()).show(ui, |ui| {
                ui.set_max_width(width);
                ui.add(egui::Label::new(
                    egui::RichText::new(format!("Note: {note}"))
                        .color(Color32::from_rgb(220, 170, 40)),
                ));
                if ui.small_button("ok").clicked() {
                    out.push(Command::DismissNote);
                }
            });
        });
}

/// A labelled row of the settings grid.
pub(super) fn row(ui: &mut egui::Ui, label: &str, add: impl FnOnce(&mut egui::Ui, egui::Id)) {
    let id = ui.label(label).id;
    add(ui, id);
    ui.end_row();
}

/// A row whose label says on hover what its widget says (`add` gives the widget the same
/// `hint`): a label says what its row is, and the hint says more wherever the pointer rests.
pub(super) fn hint_row(
    ui: &mut egui::Ui,
    label: &str,
    hint: &str,
    add: impl FnOnce(&mut egui::Ui, egui::Id, &str),
) {
    let id = ui.label(label).on_hover_text(hint).id;
    add(ui, id, hint);
    ui.end_row();
}

/// A row of one bounded number whose label is also the name its notes give, saying `hint` on
/// hover (label and field) when there is one.
pub(super) fn bounded_row<Num: egui::emath::Numeric>(
    ui: &mut egui::Ui,
    label: &str,
    hint: Option<&str>,
    value: &mut Num,
    range: std::ops::RangeInclusive<Num>,
    notes: &FieldNotes,
) {
    let field =
        |ui: &mut egui::Ui, l: egui::Id| ui.add(bounded(value, range, label, notes)).labelled_by(l);
    match hint {
        Some(hint) => hint_row(ui, label, hint, |ui, l, hint| {
            field(ui, l).on_hover_text(hint);
        }),
        None => row(ui, label, |ui, l| {
            field(ui, l);
        }),
    }
}
