//! The settings panel: the run controls (always in the same places), progress and the status line, the experiment's settings (bounded as the validation bounds them; loaded from and saved to the same TOML as headless mode), loading results.

use egui::{Color32, vec2};

use crate::experiment::config::{AlgorithmName, bounds};
use crate::frontend::gui::command::Command;
use crate::frontend::gui::fields::{FieldNotes, bounded};
use crate::frontend::gui::layout::in_rect;
use crate::frontend::gui::settings::{LIVE_REFRESH_HZ_RANGE, LineSmoothing, Settings};
use crate::model::maze::PAPER_TIME_LIMIT_SECS;

/// The crossover and mutation rates' bounds: what `PdeParams::problems` accepts.
pub const RATE: std::ops::RangeInclusive<f64> = 0.0..=1.0;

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
    /// A reference front is drawn.
    pub has_reference: bool,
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
            out.push(Command::Start);
        }
        let (label, command) = if run.paused {
            ("Resume", Command::Resume)
        } else {
            ("Pause", Command::Pause)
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
            out.push(Command::Step);
        }
        if run_button(ui, run.running, "Stop", "Stop after the current generation") {
            out.push(Command::Stop);
        }
    });
}

/// The panel.
pub fn settings_ui(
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
            out.push(Command::Reset);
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
        ui.add(egui::Label::new(
            egui::RichText::new(format!("Note: {n}")).color(Color32::from_rgb(220, 170, 40)),
        ));
        if ui.small_button("ok").clicked() {
            out.push(Command::DismissNote);
        }
    }
    ui.separator();
    let l = ui.label("results folder or controller file").id;
    ui.add(egui::TextEdit::singleline(&mut settings.load_path).desired_width(f32::INFINITY))
        .labelled_by(l);
    ui.horizontal_wrapped(|ui| {
        if ui
            .add_enabled(!run.running, egui::Button::new("Load results / controller"))
            .on_disabled_hover_text("stop the evolution first")
            .clicked()
        {
            out.push(Command::Load);
        }
        if ui
            .button("Load as reference front")
            .on_hover_text(
                "draw that folder's global front beside this one, e.g. NSGA-II beside PDE",
            )
            .clicked()
        {
            out.push(Command::LoadReference);
        }
        if run.has_reference && ui.button("Clear reference").clicked() {
            out.push(Command::ClearReference);
        }
    });
    ui.separator();
    let notes = FieldNotes::new();
    experiment_grid_ui(ui, settings, run.software_renderer, &notes);
    if let Some(n) = notes.take() {
        out.push(Command::FieldNote(n));
    }
    ui.separator();
    let l = ui.label("config file").id;
    ui.add(egui::TextEdit::singleline(&mut settings.config_path).desired_width(f32::INFINITY))
        .labelled_by(l);
    ui.horizontal_wrapped(|ui| {
        if ui.button("Load TOML").clicked() {
            out.push(Command::LoadConfig);
        }
        if ui.button("Save TOML").clicked() {
            out.push(Command::SaveConfig);
        }
    });
}

/// A labelled row of the settings grid.
fn row(ui: &mut egui::Ui, label: &str, add: impl FnOnce(&mut egui::Ui, egui::Id)) {
    let id = ui.label(label).id;
    add(ui, id);
    ui.end_row();
}

fn experiment_grid_ui(
    ui: &mut egui::Ui,
    settings: &mut Settings,
    software_renderer: bool,
    notes: &FieldNotes,
) {
    let cfg = &mut settings.config;
    egui::Grid::new("settings").num_columns(2).show(ui, |ui| {
        row(ui, "seed", |ui, l| {
            ui.add(egui::DragValue::new(&mut cfg.seed)).labelled_by(l);
        });
        row(ui, "runs", |ui, l| {
            ui.add(bounded(&mut cfg.runs, bounds::RUNS, "runs", notes))
                .labelled_by(l);
        });
        row(ui, "generations", |ui, l| {
            ui.add(bounded(
                &mut cfg.generations,
                bounds::GENERATIONS,
                "generations",
                notes,
            ))
            .labelled_by(l);
        });
        row(ui, "algorithm", |ui, l| {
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
                .labelled_by(l);
        });
        match cfg.algorithm {
            AlgorithmName::Pde => {
                row(ui, "population", |ui, l| {
                    ui.add(bounded(
                        &mut cfg.pde.population,
                        bounds::POPULATION,
                        "population",
                        notes,
                    ))
                    .labelled_by(l);
                });
                row(ui, "crossover", |ui, l| {
                    ui.add(
                        bounded(&mut cfg.pde.crossover_rate, RATE, "crossover", notes).speed(0.01),
                    )
                    .labelled_by(l);
                });
                row(ui, "mutation", |ui, l| {
                    ui.add(
                        bounded(&mut cfg.pde.mutation_rate, RATE, "mutation", notes).speed(0.001),
                    )
                    .labelled_by(l);
                });
                row(ui, "child attempts", |ui, l| {
                    ui.add(bounded(
                        &mut cfg.pde.max_child_attempts,
                        bounds::CHILD_ATTEMPTS,
                        "child attempts",
                        notes,
                    ))
                    .labelled_by(l);
                });
            }
            AlgorithmName::Nsga2 => {
                row(ui, "population", |ui, l| {
                    ui.add(
                        bounded(
                            &mut cfg.nsga2.population,
                            bounds::POPULATION,
                            "population",
                            notes,
                        )
                        .speed(2.0),
                    )
                    .labelled_by(l)
                    .on_hover_text("NSGA-II needs an even number");
                });
            }
        }
        row(ui, "threads", |ui, l| {
            ui.add(bounded(&mut cfg.threads, bounds::THREADS, "threads", notes))
                .labelled_by(l)
                .on_hover_text("evaluation threads; 0: every core (results do not depend on it)");
        });
        row(ui, "evolution maze", |ui, l| {
            let mut m = cfg.evolution.mazes.first().cloned().unwrap_or_default();
            maze_choice_ui(ui, "evo-maze", &mut m, l);
            if cfg.evolution.mazes.first() != Some(&m) {
                cfg.evolution.mazes = vec![m];
            }
        });
        row(ui, "time limit s", |ui, l| {
            let mut t = cfg.episode.time_limit_secs.unwrap_or(PAPER_TIME_LIMIT_SECS);
            if ui
                .add(bounded(
                    &mut t,
                    bounds::TIME_LIMIT_SECS,
                    "time limit s",
                    notes,
                ))
                .labelled_by(l)
                .changed()
            {
                cfg.episode.time_limit_secs = Some(t);
            }
        });
        ui.label("noise");
        ui.horizontal_wrapped(|ui| {
            ui.checkbox(&mut cfg.noise.sensors, "sensors");
            ui.checkbox(&mut cfg.noise.wheels, "wheels");
        });
        ui.end_row();
        row(ui, "robustness trials", |ui, l| {
            ui.horizontal(|ui| {
                ui.add_enabled(
                    cfg.robustness.enabled,
                    bounded(
                        &mut cfg.robustness.trials,
                        bounds::TRIALS,
                        "robustness trials",
                        notes,
                    ),
                )
                .labelled_by(l);
                ui.checkbox(&mut cfg.robustness.enabled, "on")
                    .on_hover_text("test every front controller in each test maze after the runs");
            });
        });
        row(ui, "live refresh Hz", |ui, l| {
            ui.add(
                bounded(
                    &mut settings.live_refresh_hz,
                    LIVE_REFRESH_HZ_RANGE,
                    "live refresh Hz",
                    notes,
                )
                .speed(0.1),
            )
            .labelled_by(l)
            .on_hover_text(
                "How often the views redraw for new generations while evolving (input always \
                 redraws at once). On a software renderer every frame takes CPU from evolution; \
                 on a GPU, raise it freely.",
            );
        });
        row(ui, "smooth lines", |ui, l| {
            let auto = if software_renderer {
                "auto (off)"
            } else {
                "auto (on)"
            };
            egui::ComboBox::from_id_salt("line-smoothing")
                .selected_text(match settings.line_smoothing {
                    LineSmoothing::Auto => auto,
                    LineSmoothing::On => "on",
                    LineSmoothing::Off => "off",
                })
                .show_ui(ui, |ui| {
                    let s = &mut settings.line_smoothing;
                    ui.selectable_value(s, LineSmoothing::Auto, auto);
                    ui.selectable_value(s, LineSmoothing::On, "on");
                    ui.selectable_value(s, LineSmoothing::Off, "off");
                })
                .response
                .labelled_by(l)
                .on_hover_text(
                    "Anti-aliased edges: auto is on with a GPU, off on a software renderer \
                     (lavapipe), which spends about a quarter of each frame on them.",
                );
        });
    });
}

/// A combo box of the bundled mazes, or a path typed in.
pub fn maze_choice_ui(ui: &mut egui::Ui, id: &str, value: &mut String, label: egui::Id) {
    egui::ComboBox::from_id_salt(id)
        .selected_text(value.as_str())
        .width(ui.available_width().clamp(60.0, 160.0))
        .truncate()
        .show_ui(ui, |ui| {
            for (stem, _) in crate::experiment::bundled::MAZES {
                ui.selectable_value(value, stem.to_owned(), stem);
            }
        })
        .response
        .labelled_by(label);
}
