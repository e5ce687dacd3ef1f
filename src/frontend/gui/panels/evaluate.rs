//! The evaluate tab: choose controllers (the front or the selected one), mazes (bundled, files, folders, the editor's) and trials; run the robustness protocol without evolving again; read the tables and see every trial's path.

use egui::Color32;

use crate::experiment::config::bounds;
use crate::experiment::paper::display_name as paper_name;
use crate::frontend::gui::canvas::{
    CanvasView, TrajectoryLayer, maze_canvas_input_ui, maze_shapes, trajectory_shapes,
};
use crate::frontend::gui::command::{Command, EvaluateCommand};
use crate::frontend::gui::controller::evaluation::EvaluationController;
use crate::frontend::gui::evaluate::{EvaluateTarget, EvaluationShown};
use crate::frontend::gui::fields::{FieldNotes, bounded};
use crate::frontend::gui::raster::{RasterLayer, content_key};
use crate::frontend::gui::settings::Settings;

use super::robustness::robustness_table_ui;
use crate::frontend::gui::settings::EDITOR_MAZE;

/// The label of the button that saves the evaluation shown.
pub const SAVE_LABEL: &str = "Save report";

/// The label of the button that starts an evaluation.
pub const EVALUATE_LABEL: &str = "Run evaluation";

/// Colours of a trial's path: reached the emitter within the limit, or not.
const SUCCESS_COLOR: Color32 = Color32::from_rgba_premultiplied(20, 140, 60, 170);
const FAILURE_COLOR: Color32 = Color32::from_rgba_premultiplied(180, 40, 30, 110);

/// The width of a trial's path, points.
const TRIAL_PATH_WIDTH_PX: f32 = 1.5;

/// The tab. `front` is how many front controllers the view holds; `has_selection`, whether
/// one is selected.
pub fn evaluate_ui(
    ui: &mut egui::Ui,
    settings: &mut Settings,
    state: &mut EvaluationController,
    (front, has_selection): (usize, bool),
    refusal: Option<&str>,
    out: &mut Vec<Command>,
) {
    let before = asked(settings);
    egui::Panel::top("evaluate-controls").show(ui, |ui| {
        controls_ui(ui, settings, state, (front, has_selection), refusal, out);
    });
    if asked(settings) != before {
        // The problem shown was with what was asked before.
        state.error = None;
    }
    egui::CentralPanel::default().show(ui, |ui| match &state.shown {
        None => {
            ui.add(
                egui::Label::new(
                    "The paper's robustness protocol on controllers you already have: every \
                     trial of every controller in each maze, with the success within the \
                     maze's limit and within three times it. Load a results folder or evolve \
                     one, pick the mazes above, and press Run evaluation.",
                )
                .wrap(),
            );
        }
        Some(shown) => results_ui(
            ui,
            shown,
            &mut state.maze_shown,
            &mut state.canvas,
            &mut state.raster,
        ),
    });
}

/// What the controls ask for (to see when it changes).
fn asked(s: &Settings) -> impl PartialEq + use<> {
    (
        s.eval_target,
        s.eval_mazes.clone(),
        s.eval_extra_mazes.clone(),
        s.eval_trials,
        s.eval_seed,
        s.eval_time_limit_secs.map(f64::to_bits),
    )
}

fn controls_ui(
    ui: &mut egui::Ui,
    settings: &mut Settings,
    state: &EvaluationController,
    (front, has_selection): (usize, bool),
    refusal: Option<&str>,
    out: &mut Vec<Command>,
) {
    ui.horizontal_wrapped(|ui| {
        ui.label("controllers");
        ui.radio_value(
            &mut settings.eval_target,
            EvaluateTarget::Front,
            format!("the front ({front})"),
        );
        ui.add_enabled_ui(has_selection, |ui| {
            ui.radio_value(
                &mut settings.eval_target,
                EvaluateTarget::Selected,
                "the selected one",
            )
            .on_disabled_hover_text("select a front controller first (Evolution tab)");
        });
    });
    ui.horizontal_wrapped(|ui| {
        ui.label("mazes");
        let names = crate::experiment::bundled::PAPER_MAZES
            .iter()
            .map(|m| m.stem)
            .chain([EDITOR_MAZE]);
        for name in names {
            let mut on = settings.eval_mazes.iter().any(|m| m == name);
            let label = if name == EDITOR_MAZE {
                "editor's maze"
            } else {
                name
            };
            if ui.checkbox(&mut on, label).changed() {
                if on {
                    settings.eval_mazes.push(name.to_owned());
                } else {
                    settings.eval_mazes.retain(|m| m != name);
                }
            }
        }
    });
    ui.horizontal_wrapped(|ui| {
        ui.label("Kheperax's mazes");
        for m in &crate::experiment::bundled::KHEPERAX_MAZES {
            let mut on = settings.eval_mazes.iter().any(|s| s == m.stem);
            let label = m.stem.strip_prefix("kheperax-").unwrap_or(m.stem);
            if ui.checkbox(&mut on, label).changed() {
                if on {
                    settings.eval_mazes.push(m.stem.to_owned());
                } else {
                    settings.eval_mazes.retain(|s| s != m.stem);
                }
            }
        }
    });
    ui.horizontal_wrapped(|ui| {
        let label = ui.label("more mazes").id;
        ui.add(
            egui::TextEdit::singleline(&mut settings.eval_extra_mazes)
                .hint_text("files or folders, e.g. mazes/held-out")
                .desired_width(260.0),
        )
        .labelled_by(label)
        .on_hover_text("maze files and folders of them (every *.json), separated by commas");
        let notes = FieldNotes::new();
        let label = ui.label("trials per maze").id;
        ui.add(bounded(
            &mut settings.eval_trials,
            bounds::TRIALS,
            "trials per maze",
            &notes,
        ))
        .labelled_by(label)
        .on_hover_text("trials of each controller in each maze (the table's trials column counts them over the controllers)");
        let label = ui.label("evaluation seed").id;
        ui.add(egui::DragValue::new(&mut settings.eval_seed))
            .labelled_by(label)
            .on_hover_text("the trials' noise derives from it, as an experiment's tests derive theirs from its seed (loading a results folder sets its seed)");
        let mut fixed = settings.eval_time_limit_secs.is_some();
        if ui
            .checkbox(&mut fixed, "one time limit")
            .on_hover_text("off: each maze's own limit, as `rf-homing evaluate`; on: this limit for every maze, as its --time-limit")
            .changed()
        {
            settings.eval_time_limit_secs = fixed.then(|| {
                settings
                    .config
                    .episode
                    .time_limit_secs
                    .unwrap_or(crate::model::maze::PAPER_TIME_LIMIT_SECS)
            });
        }
        if let Some(t) = &mut settings.eval_time_limit_secs {
            let label = ui.label("time limit s").id;
            ui.add(bounded(t, bounds::TIME_LIMIT_SECS, "time limit", &notes))
                .labelled_by(label);
        }
        if let Some(n) = notes.take() {
            out.push(Command::FieldNote(n));
        }
    });
    ui.horizontal_wrapped(|ui| match &state.job {
        Some(job) if job.is_stopping() => {
            ui.spinner();
            ui.label("Stopping after the trials in progress…");
        }
        Some(job) => {
            ui.spinner();
            ui.label(format!(
                "Evaluating {}… {} of {} trials",
                job.what,
                job.done_trials(),
                job.total_trials
            ));
            if ui.button("Stop evaluation").clicked() {
                out.push(Command::Evaluate(EvaluateCommand::Stop));
            }
        }
        None => {
            let ready = refusal.is_none()
                && match settings.eval_target {
                    EvaluateTarget::Front => front > 0,
                    EvaluateTarget::Selected => has_selection,
                };
            let why_not = refusal.unwrap_or(settings.eval_target.missing());
            if ui
                .add_enabled(ready, egui::Button::new(EVALUATE_LABEL))
                .on_disabled_hover_text(why_not)
                .clicked()
            {
                out.push(Command::Evaluate(EvaluateCommand::Run));
            }
            if state.shown.is_some() {
                ui.separator();
                let label = ui.label("save to").id;
                ui.add(
                    egui::TextEdit::singleline(&mut settings.eval_save_path)
                        .desired_width(180.0),
                )
                .labelled_by(label)
                .on_hover_text("a new or empty folder: summary.json, REPORT.md and the figures, as rf-homing evaluate --out writes them");
                if ui.button(SAVE_LABEL).clicked() {
                    out.push(Command::Evaluate(EvaluateCommand::Save));
                }
                if let Some(s) = &state.saved {
                    ui.weak(s);
                }
            }
            if let Some(e) = &state.error {
                ui.colored_label(ui.visuals().error_fg_color, e);
            } else if let Some(r) = refusal {
                ui.add(egui::Label::new(egui::RichText::new(r).weak()).wrap());
            }
        }
    });
}

/// Below this width the tables sit above the trials' view instead of beside it, points.
const SIDE_BY_SIDE_MIN_W: f32 = 900.0;
/// Narrow: the share of the height the tables take above the trials' view.
const NARROW_TABLES_SHARE: f32 = 0.45;
/// Narrow: the tables' least height, points.
const NARROW_TABLES_MIN_H: f32 = 80.0;

fn results_ui(
    ui: &mut egui::Ui,
    shown: &EvaluationShown,
    maze_shown: &mut usize,
    canvas: &mut CanvasView,
    raster: &mut RasterLayer,
) {
    let r = &shown.results;
    ui.heading(format!(
        "{}: {} trials in {:.1} s{}",
        shown.what,
        r.trials.len(),
        shown.wall_time_secs,
        if shown.interrupted {
            " (stopped before every trial ran)"
        } else {
            ""
        }
    ));
    ui.label(format!(
        "{} mazes · {} trials per controller and maze · seed {} · {}",
        shown.mazes.len(),
        shown.trials_per_maze,
        shown.seed,
        match shown.time_limit_secs {
            Some(t) => format!("every maze limited to {t} s"),
            None => "each maze's own time limit".to_owned(),
        }
    ));
    if ui.available_width() >= SIDE_BY_SIDE_MIN_W {
        ui.columns(2, |cols| {
            egui::ScrollArea::both()
                .id_salt("evaluate-tables")
                .auto_shrink(false)
                .show(&mut cols[0], |ui| tables_ui(ui, shown));
            trials_ui(&mut cols[1], shown, maze_shown, canvas, raster);
        });
    } else {
        // Narrow: the tables (scrolling) over the trials' view.
        let tables_h = (ui.available_height() * NARROW_TABLES_SHARE).max(NARROW_TABLES_MIN_H);
        egui::ScrollArea::both()
            .id_salt("evaluate-tables")
            .max_height(tables_h)
            .auto_shrink([false, true])
            .show(ui, |ui| tables_ui(ui, shown));
        ui.separator();
        trials_ui(ui, shown, maze_shown, canvas, raster);
    }
}

/// The per-maze and per-controller tables.
fn tables_ui(ui: &mut egui::Ui, shown: &EvaluationShown) {
    let r = &shown.results;
    ui.strong("Per maze");
    robustness_table_ui(ui, "evaluate-per-maze", &r.per_maze, false);
    ui.separator();
    ui.strong("Per controller (every maze)");
    egui::Grid::new("evaluate-per-controller")
        .striped(true)
        .show(ui, |ui| {
            for h in ["controller", "hidden", "F1", "success %", "within 3× %"] {
                ui.strong(h);
            }
            ui.end_row();
            for c in &r.per_controller {
                ui.label(c.controller.to_string());
                ui.label(c.evolved.hidden_neurons.to_string());
                ui.label(format!("{:.1}", c.evolved.f1));
                ui.label(format!("{:.1}", c.success_rate));
                ui.label(format!("{:.1}", c.extended_success_rate));
                ui.end_row();
            }
        });
}

/// One maze (picked from a list) with every trial's path in it.
fn trials_ui(
    ui: &mut egui::Ui,
    shown: &EvaluationShown,
    maze_shown: &mut usize,
    canvas: &mut CanvasView,
    raster: &mut RasterLayer,
) {
    if shown.mazes.is_empty() {
        return;
    }
    *maze_shown = (*maze_shown).min(shown.mazes.len() - 1);
    let maze = &shown.mazes[*maze_shown];
    ui.horizontal(|ui| {
        let label = ui.label("trials in").id;
        egui::ComboBox::from_id_salt("evaluate-maze")
            .selected_text(paper_name(&maze.stem))
            .show_ui(ui, |ui| {
                for (k, m) in shown.mazes.iter().enumerate() {
                    ui.selectable_value(maze_shown, k, paper_name(&m.stem));
                }
            })
            .response
            .labelled_by(label);
        ui.colored_label(SUCCESS_COLOR, "reached");
        ui.colored_label(FAILURE_COLOR, "did not");
    });
    let maze = &shown.mazes[*maze_shown];
    let (response, t) = maze_canvas_input_ui(ui, &maze.maze, canvas, true);
    // Drawn on the CPU into one texture, again only when the evaluation, the maze or the
    // view changed ([`RasterLayer`]): hundreds of paths cost a software renderer every frame
    // otherwise.
    let key = content_key((
        shown.revision,
        *maze_shown,
        t.origin_px().map(f32::to_bits),
        t.scale(1.0).to_bits(),
        ui.visuals().dark_mode,
    ));
    raster.paint(ui, response.rect, key, || {
        let layers: Vec<TrajectoryLayer<'_>> = shown
            .results
            .trials
            .iter()
            .filter(|trial| trial.maze == maze.stem)
            .map(|trial| TrajectoryLayer {
                poses: &trial.trajectory,
                color: if trial.success {
                    SUCCESS_COLOR
                } else {
                    FAILURE_COLOR
                },
                width: TRIAL_PATH_WIDTH_PX,
            })
            .collect();
        let mut shapes = maze_shapes(&maze.maze, &t);
        shapes.extend(trajectory_shapes(&t, &layers));
        shapes
    });
}
