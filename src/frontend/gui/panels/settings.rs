//! The settings panel: the experiment's settings (loaded from and saved to the same TOML as headless mode), the run controls, progress, loading results, the status line.

use egui::Color32;

use crate::experiment::config::AlgorithmName;
use crate::frontend::gui::command::Command;
use crate::frontend::gui::settings::{LIVE_REFRESH_HZ_RANGE, LineSmoothing, Settings};
use crate::model::maze::PAPER_TIME_LIMIT_SECS;

/// What the panel shows of the app's runtime state.
pub struct RunStatus<'a> {
    /// Evolution is running in the background.
    pub running: bool,
    /// It is paused between generations.
    pub paused: bool,
    /// Generation reports seen.
    pub reports_seen: usize,
    /// The status line.
    pub status: &'a str,
    /// The error to show, if any.
    pub error: Option<&'a str>,
    /// A reference front is drawn.
    pub has_reference: bool,
    /// wgpu runs on a CPU.
    pub software_renderer: bool,
}

/// The panel.
pub fn settings_ui(
    ui: &mut egui::Ui,
    settings: &mut Settings,
    run: &RunStatus<'_>,
    out: &mut Vec<Command>,
) {
    ui.heading("Experiment");
    ui.horizontal_wrapped(|ui| {
        if ui
            .add_enabled(!run.running, egui::Button::new("Start"))
            .clicked()
        {
            out.push(Command::Start);
        }
        if run.running && !run.paused && ui.button("Pause").clicked() {
            out.push(Command::Pause);
        }
        if run.running && run.paused && ui.button("Resume").clicked() {
            out.push(Command::Resume);
        }
        if ui.button("Step").clicked() {
            out.push(Command::Step);
        }
        if ui
            .add_enabled(run.running, egui::Button::new("Stop"))
            .clicked()
        {
            out.push(Command::Stop);
        }
        if ui.button("Reset").clicked() {
            out.push(Command::Reset);
        }
    });
    let cfg = &settings.config;
    let total = cfg.runs * (cfg.generations + 1);
    let done = run.reports_seen;
    ui.add(
        egui::ProgressBar::new(done as f32 / total.max(1) as f32)
            .text(format!("{done}/{total} generations")),
    );
    ui.separator();
    experiment_grid_ui(ui, settings, run.software_renderer);
    ui.horizontal(|ui| {
        let l = ui.label("config").id;
        ui.add(egui::TextEdit::singleline(&mut settings.config_path).desired_width(120.0))
            .labelled_by(l);
        if ui.button("Load TOML").clicked() {
            out.push(Command::LoadConfig);
        }
        if ui.button("Save TOML").clicked() {
            out.push(Command::SaveConfig);
        }
    });
    ui.horizontal(|ui| {
        let l = ui.label("load").id;
        ui.add(egui::TextEdit::singleline(&mut settings.load_path).desired_width(120.0))
            .labelled_by(l);
        if ui.button("Load results / controller").clicked() {
            out.push(Command::Load);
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
            out.push(Command::LoadReference);
        }
        if run.has_reference && ui.button("Clear reference").clicked() {
            out.push(Command::ClearReference);
        }
    });
    ui.separator();
    ui.label(egui::RichText::new(run.status).weak());
    if let Some(e) = run.error {
        ui.colored_label(Color32::from_rgb(200, 40, 40), format!("Error: {e}"));
        if ui.small_button("dismiss").clicked() {
            out.push(Command::DismissError);
        }
    }
}

/// A labelled row of the settings grid.
fn row(ui: &mut egui::Ui, label: &str, add: impl FnOnce(&mut egui::Ui, egui::Id)) {
    let id = ui.label(label).id;
    add(ui, id);
    ui.end_row();
}

fn experiment_grid_ui(ui: &mut egui::Ui, settings: &mut Settings, software_renderer: bool) {
    let cfg = &mut settings.config;
    egui::Grid::new("settings").num_columns(2).show(ui, |ui| {
        row(ui, "seed", |ui, l| {
            ui.add(egui::DragValue::new(&mut cfg.seed)).labelled_by(l);
        });
        row(ui, "runs", |ui, l| {
            ui.add(egui::DragValue::new(&mut cfg.runs).range(1..=100))
                .labelled_by(l);
        });
        row(ui, "generations", |ui, l| {
            ui.add(egui::DragValue::new(&mut cfg.generations).range(1..=1_000_000))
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
                    ui.add(egui::DragValue::new(&mut cfg.pde.population).range(4..=1000))
                        .labelled_by(l);
                });
                row(ui, "crossover", |ui, l| {
                    ui.add(
                        egui::DragValue::new(&mut cfg.pde.crossover_rate)
                            .range(0.0..=1.0)
                            .speed(0.01),
                    )
                    .labelled_by(l);
                });
                row(ui, "mutation", |ui, l| {
                    ui.add(
                        egui::DragValue::new(&mut cfg.pde.mutation_rate)
                            .range(0.0..=1.0)
                            .speed(0.001),
                    )
                    .labelled_by(l);
                });
                row(ui, "child attempts", |ui, l| {
                    ui.add(egui::DragValue::new(&mut cfg.pde.max_child_attempts).range(1..=20))
                        .labelled_by(l);
                });
            }
            AlgorithmName::Nsga2 => {
                row(ui, "population", |ui, l| {
                    ui.add(egui::DragValue::new(&mut cfg.nsga2.population).range(4..=1000))
                        .labelled_by(l);
                });
            }
        }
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
                .add(egui::DragValue::new(&mut t).range(1.0..=600.0))
                .labelled_by(l)
                .changed()
            {
                cfg.episode.time_limit_secs = Some(t);
            }
        });
        ui.label("noise");
        ui.horizontal(|ui| {
            ui.checkbox(&mut cfg.noise.sensors, "sensors");
            ui.checkbox(&mut cfg.noise.wheels, "wheels");
        });
        ui.end_row();
        row(ui, "robustness trials", |ui, l| {
            ui.add(egui::DragValue::new(&mut cfg.robustness.trials).range(0..=100))
                .labelled_by(l);
        });
        row(ui, "live refresh Hz", |ui, l| {
            ui.add(
                egui::DragValue::new(&mut settings.live_refresh_hz)
                    .range(LIVE_REFRESH_HZ_RANGE)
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
            let auto = format!(
                "auto ({})",
                if software_renderer {
                    "off: software renderer"
                } else {
                    "on"
                }
            );
            egui::ComboBox::from_id_salt("line-smoothing")
                .selected_text(match settings.line_smoothing {
                    LineSmoothing::Auto => auto.clone(),
                    LineSmoothing::On => "on".to_owned(),
                    LineSmoothing::Off => "off".to_owned(),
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
                    "Anti-aliased edges. A software renderer (lavapipe) spends about a quarter \
                     of each frame on them.",
                );
        });
    });
}

/// A combo box of the bundled mazes, or a path typed in.
pub fn maze_choice_ui(ui: &mut egui::Ui, id: &str, value: &mut String, label: egui::Id) {
    egui::ComboBox::from_id_salt(id)
        .selected_text(value.as_str())
        .show_ui(ui, |ui| {
            for (stem, _) in crate::experiment::bundled::MAZES {
                ui.selectable_value(value, stem.to_owned(), stem);
            }
        })
        .response
        .labelled_by(label);
}
