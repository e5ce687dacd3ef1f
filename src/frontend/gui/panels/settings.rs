//! The settings panel: the run controls (always in the same places), progress and the status line, the experiment's settings (bounded as the validation bounds them; loaded from and saved to the same TOML as headless mode), loading results.

use egui::{Color32, vec2};

use crate::experiment::config::ProgressMeasure;
use crate::experiment::config::{AlgorithmName, ExperimentConfig, bounds};
use crate::frontend::gui::command::Command;
use crate::frontend::gui::fields::{FieldNotes, bounded};
use crate::frontend::gui::layout::in_rect;
use crate::frontend::gui::settings::{LIVE_REFRESH_HZ_RANGE, LineSmoothing, Settings};
use crate::model::brain::NetworkKind;
use crate::model::maze::PAPER_TIME_LIMIT_SECS;
use crate::model::maze::generate::MazeKind;

/// The crossover and mutation rates' bounds: what `PdeParams::problems` accepts.
pub const RATE: std::ops::RangeInclusive<f64> = 0.0..=1.0;

/// The field note's margin from the window's bottom-left corner, and its least width, points.
const FIELD_NOTE_MARGIN_PX: f32 = 8.0;
const FIELD_NOTE_MIN_W: f32 = 160.0;

/// The narrowest and widest a combo box of the *Beyond the paper* section is, points.
const COMBO_MIN_W: f32 = 60.0;
const COMBO_MAX_W: f32 = 110.0;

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
        field_note_ui(ui, n, out);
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
            out.push(Command::LoadConfig);
        }
        if ui.button("Save TOML").clicked() {
            out.push(Command::SaveConfig);
        }
    });
    if let Some(n) = run.config_note {
        ui.add(egui::Label::new(egui::RichText::new(n).weak()).wrap());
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
fn row(ui: &mut egui::Ui, label: &str, add: impl FnOnce(&mut egui::Ui, egui::Id)) {
    let id = ui.label(label).id;
    add(ui, id);
    ui.end_row();
}

/// A row whose label says on hover what its widget says (`add` gives the widget the same
/// `hint`): terse labels such as "guard" explain themselves wherever the pointer rests.
fn hint_row(
    ui: &mut egui::Ui,
    label: &str,
    hint: &str,
    add: impl FnOnce(&mut egui::Ui, egui::Id, &str),
) {
    let id = ui.label(label).on_hover_text(hint).id;
    add(ui, id, hint);
    ui.end_row();
}

/// What the experiment grid's rows say on hover (their labels and their widgets).
const HINT_SEED: &str = "the experiment's seed: every run's seed, noise and generated maze derive from it (the \
     same seed and settings give the same results on any number of threads)";
const HINT_RUNS: &str = "independent runs of evolution (the paper: 10); each keeps its own front, merged into the \
     global front";
const HINT_GENERATIONS: &str = "generations per run after the initial population (the paper: 100)";
const HINT_ALGORITHM: &str = "PDE: the paper's Pareto-frontier Differential Evolution; NSGA-II: the usual baseline, on \
     the same objectives";
const HINT_CROSSOVER: &str = "the probability that a child's gene comes from the differential step rather than its \
     parent (the paper: 0.7)";
const HINT_MUTATION: &str = "the probability of a Gaussian mutation per gene, and its standard deviation (the paper: \
     0.01)";
const HINT_CHILD_ATTEMPTS: &str = "children PDE tries for an empty slot before it keeps the last, dominated or not (our \
     choice: 2)";
const HINT_THREADS: &str = "evaluation threads; 0: every core (results do not depend on it)";
const HINT_TIME_LIMIT: &str =
    "simulated seconds per episode, in evolution and the tests (the paper: 60)";

/// A row of one bounded number whose label is also the name its notes give, saying `hint` on
/// hover (label and field) when there is one.
fn bounded_row<Num: egui::emath::Numeric>(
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

fn experiment_grid_ui(
    ui: &mut egui::Ui,
    settings: &mut Settings,
    software_renderer: bool,
    notes: &FieldNotes,
) {
    let cfg = &mut settings.config;
    egui::Grid::new("settings").num_columns(2).show(ui, |ui| {
        hint_row(ui, "seed", HINT_SEED, |ui, l, hint| {
            ui.add(egui::DragValue::new(&mut cfg.seed))
                .labelled_by(l)
                .on_hover_text(hint);
        });
        bounded_row(
            ui,
            "runs",
            Some(HINT_RUNS),
            &mut cfg.runs,
            bounds::RUNS,
            notes,
        );
        bounded_row(
            ui,
            "generations",
            Some(HINT_GENERATIONS),
            &mut cfg.generations,
            bounds::GENERATIONS,
            notes,
        );
        hint_row(ui, "algorithm", HINT_ALGORITHM, |ui, l, hint| {
            egui::ComboBox::from_id_salt("algorithm")
                .selected_text(cfg.algorithm.label())
                .show_ui(ui, |ui| {
                    ui.selectable_value(&mut cfg.algorithm, AlgorithmName::Pde, "PDE");
                    ui.selectable_value(&mut cfg.algorithm, AlgorithmName::Nsga2, "NSGA-II");
                })
                .response
                .labelled_by(l)
                .on_hover_text(hint);
        });
        match cfg.algorithm {
            AlgorithmName::Pde => {
                bounded_row(
                    ui,
                    "population",
                    None,
                    &mut cfg.pde.population,
                    bounds::POPULATION,
                    notes,
                );
                hint_row(ui, "crossover", HINT_CROSSOVER, |ui, l, hint| {
                    ui.add(
                        bounded(&mut cfg.pde.crossover_rate, RATE, "crossover", notes).speed(0.01),
                    )
                    .labelled_by(l)
                    .on_hover_text(hint);
                });
                hint_row(ui, "mutation", HINT_MUTATION, |ui, l, hint| {
                    ui.add(
                        bounded(&mut cfg.pde.mutation_rate, RATE, "mutation", notes).speed(0.001),
                    )
                    .labelled_by(l)
                    .on_hover_text(hint);
                });
                bounded_row(
                    ui,
                    "child attempts",
                    Some(HINT_CHILD_ATTEMPTS),
                    &mut cfg.pde.max_child_attempts,
                    bounds::CHILD_ATTEMPTS,
                    notes,
                );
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
            AlgorithmName::MapElites | AlgorithmName::Mome => {
                let qd = if cfg.algorithm == AlgorithmName::Mome {
                    &mut cfg.mome
                } else {
                    &mut cfg.map_elites
                };
                bounded_row(
                    ui,
                    "batch",
                    None,
                    &mut qd.batch_size,
                    crate::model::evo::qd::bounds::BATCH_SIZE,
                    notes,
                );
            }
        }
        bounded_row(
            ui,
            "threads",
            Some(HINT_THREADS),
            &mut cfg.threads,
            bounds::THREADS,
            notes,
        );
        row(ui, "evolution maze", |ui, l| {
            let mut m = cfg.evolution.mazes.first().cloned().unwrap_or_default();
            maze_choice_ui(ui, "evo-maze", &mut m, l);
            if cfg.evolution.mazes.first() != Some(&m) {
                cfg.evolution.mazes = vec![m];
            }
        });
        hint_row(ui, "time limit s", HINT_TIME_LIMIT, |ui, l, hint| {
            let mut t = cfg.episode.time_limit_secs.unwrap_or(PAPER_TIME_LIMIT_SECS);
            if ui
                .add(bounded(
                    &mut t,
                    bounds::TIME_LIMIT_SECS,
                    "time limit s",
                    notes,
                ))
                .labelled_by(l)
                .on_hover_text(hint)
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

/// What each row of the *Beyond the paper* section says on hover (its label and its widget).
const HINT_NETWORK: &str = "feed-forward: the paper's network; recurrent (Elman): each hidden neuron also sees every \
     hidden neuron's last output (memory); CTRNN: the same links, continuous-time neurons \
     with evolved time constants. F2 still counts the switched-on hidden neurons.";
const HINT_DIRECT_LINKS: &str = "input-to-output links beside the hidden layer: the sensors steer the wheels at once, the \
     hidden neurons add memory (a recurrent or CTRNN network only)";
const HINT_MIN_HIDDEN: &str = "the fewest switched-on hidden neurons: a new genome with fewer is repaired before it is \
     evaluated (0: the empty network, a constant arc, is allowed)";
const HINT_NOVELTY: &str = "a third objective: how far the robot's positions at fixed times lie from the \
     population's and an archive's (the front and its hypervolume stay on F1, F2)";
const HINT_PROGRESS_BONUS: &str = "F1 points for the share of the shortest way to the emitter covered (0: the paper's F1); \
     never used in the tests";
const HINT_PROGRESS_MEASURE: &str = "furthest: the share of the way covered by the end; over time: that share averaged over \
     the episode (sooner scores more)";
const HINT_GENERATED_MAZES: &str =
    "train in generated mazes too, drawn afresh from each run's seed (domain randomisation)";
const HINT_RESAMPLE_EVERY: &str = "generations between two samples of training mazes";
const HINT_EPISODES_MAZE: &str =
    "episodes per training maze, each with its own noise, F1 aggregated over them";
const HINT_VALIDATION: &str =
    "choose each run's final front on success in generated mazes no run trains on";
const HINT_HALL_EVERY: &str = "a hall of fame: also validate the fronts of every k-th generation (0: the last \
     population only)";
const HINT_GUARD: &str = "the arena's guard: a controller's validation success is the lower of the generated \
     mazes' and the named training mazes'";

/// How many of the settings beyond the paper are on (the section's header says it, so a
/// loaded configuration's extras show while it is closed).
fn extras_on(cfg: &ExperimentConfig) -> usize {
    let e = &cfg.evolution;
    [
        !cfg.controller.kind.is_feed_forward(),
        cfg.controller.min_hidden_neurons > 0,
        cfg.controller.direct_links,
        cfg.novelty.is_some(),
        e.progress_bonus > 0.0,
        e.progress_bonus > 0.0 && e.progress_measure != ProgressMeasure::default(),
        e.generated.is_some(),
        e.episodes_per_maze > 1,
        e.validation.is_some(),
    ]
    .into_iter()
    .filter(|on| *on)
    .count()
}

fn network_name(kind: NetworkKind) -> &'static str {
    match kind {
        NetworkKind::FeedForward => "feed-forward",
        NetworkKind::Recurrent => "recurrent",
        NetworkKind::Ctrnn => "CTRNN",
        NetworkKind::KheperaxMlp => "Kheperax MLP",
    }
}

fn progress_measure_name(m: ProgressMeasure) -> &'static str {
    match m {
        ProgressMeasure::Furthest => "furthest",
        ProgressMeasure::OverTime => "over time",
    }
}

fn maze_kind_combo(ui: &mut egui::Ui, id: &str, kind: &mut MazeKind, label: egui::Id) {
    egui::ComboBox::from_id_salt(id)
        .selected_text(kind.name())
        .width(ui.available_width().clamp(COMBO_MIN_W, COMBO_MAX_W))
        .show_ui(ui, |ui| {
            for k in MazeKind::LAYOUTS.into_iter().chain([MazeKind::Mixed]) {
                ui.selectable_value(kind, k, k.name());
            }
        })
        .response
        .labelled_by(label);
}

/// The settings beyond the paper (`generalise.toml`'s ingredients, REPRODUCTION.md): the
/// network and its direct links, the floor of hidden neurons, novelty, the progress bonus and
/// its measure, generated training mazes, episodes per maze and validation. The sections
/// switched on by a tick (novelty, generated mazes, validation) take their values from the
/// bundled `generalise.toml`; the paper's settings are every one off.
fn beyond_paper_ui(ui: &mut egui::Ui, cfg: &mut ExperimentConfig, notes: &FieldNotes) {
    let on = extras_on(cfg);
    egui::CollapsingHeader::new(format!("Beyond the paper ({on} on)"))
        .id_salt("beyond-the-paper")
        .show(ui, |ui| {
            egui::Grid::new("beyond").num_columns(2).show(ui, |ui| {
                hint_row(ui, "network", HINT_NETWORK, |ui, l, hint| {
                    let before = cfg.controller.kind;
                    let kind = &mut cfg.controller.kind;
                    egui::ComboBox::from_id_salt("network")
                        .selected_text(network_name(*kind))
                        .width(ui.available_width().clamp(COMBO_MIN_W, COMBO_MAX_W))
                        .show_ui(ui, |ui| {
                            for k in [
                                NetworkKind::FeedForward,
                                NetworkKind::Recurrent,
                                NetworkKind::Ctrnn,
                            ] {
                                ui.selectable_value(kind, k, network_name(k));
                            }
                        })
                        .response
                        .labelled_by(l)
                        .on_hover_text(hint);
                    // The paper's network has no direct links.
                    if cfg.controller.kind != before && !cfg.controller.kind.supports_direct_links()
                    {
                        cfg.controller.direct_links = false;
                    }
                });
                hint_row(ui, "direct links", HINT_DIRECT_LINKS, |ui, l, hint| {
                    ui.add_enabled(
                        cfg.controller.kind.supports_direct_links(),
                        egui::Checkbox::new(&mut cfg.controller.direct_links, "on"),
                    )
                    .labelled_by(l)
                    .on_hover_text(hint);
                });
                bounded_row(
                    ui,
                    "min hidden",
                    Some(HINT_MIN_HIDDEN),
                    &mut cfg.controller.min_hidden_neurons,
                    bounds::MIN_HIDDEN_NEURONS,
                    notes,
                );
                hint_row(ui, "novelty", HINT_NOVELTY, |ui, l, hint| {
                    let mut novelty = cfg.novelty.is_some();
                    if ui
                        .checkbox(&mut novelty, "on")
                        .labelled_by(l)
                        .on_hover_text(hint)
                        .changed()
                    {
                        cfg.novelty = novelty
                            .then(|| ExperimentConfig::generalise().novelty.unwrap_or_default());
                    }
                });
                hint_row(ui, "progress bonus", HINT_PROGRESS_BONUS, |ui, l, hint| {
                    ui.add(
                        bounded(
                            &mut cfg.evolution.progress_bonus,
                            bounds::PROGRESS_BONUS,
                            "progress bonus",
                            notes,
                        )
                        .speed(10.0),
                    )
                    .labelled_by(l)
                    .on_hover_text(hint);
                });
                if cfg.evolution.progress_bonus > 0.0 {
                    hint_row(
                        ui,
                        "progress measure",
                        HINT_PROGRESS_MEASURE,
                        |ui, l, hint| {
                            let m = &mut cfg.evolution.progress_measure;
                            egui::ComboBox::from_id_salt("progress-measure")
                                .selected_text(progress_measure_name(*m))
                                .width(ui.available_width().clamp(COMBO_MIN_W, COMBO_MAX_W))
                                .show_ui(ui, |ui| {
                                    for k in [ProgressMeasure::Furthest, ProgressMeasure::OverTime]
                                    {
                                        ui.selectable_value(m, k, progress_measure_name(k));
                                    }
                                })
                                .response
                                .labelled_by(l)
                                .on_hover_text(hint);
                        },
                    );
                }
                hint_row(
                    ui,
                    "generated mazes",
                    HINT_GENERATED_MAZES,
                    |ui, l, hint| {
                        let mut generated = cfg.evolution.generated.is_some();
                        if ui
                            .checkbox(&mut generated, "on")
                            .labelled_by(l)
                            .on_hover_text(hint)
                            .changed()
                        {
                            // Clamped to this experiment's generations, as the field would be.
                            let generations = cfg.generations.max(1);
                            cfg.evolution.generated = generated
                                .then(|| ExperimentConfig::generalise().evolution.generated)
                                .flatten()
                                .map(|mut g| {
                                    g.resample_every = g.resample_every.min(generations);
                                    g
                                });
                        }
                    },
                );
                let max_every = cfg.generations.max(1);
                if let Some(g) = &mut cfg.evolution.generated {
                    bounded_row(
                        ui,
                        "per evaluation",
                        None,
                        &mut g.count,
                        bounds::GENERATED_MAZES,
                        notes,
                    );
                    bounded_row(
                        ui,
                        "resample every",
                        Some(HINT_RESAMPLE_EVERY),
                        &mut g.resample_every,
                        1..=max_every,
                        notes,
                    );
                    row(ui, "layout", |ui, l| {
                        maze_kind_combo(ui, "generated-kind", &mut g.spec.kind, l);
                    });
                }
                bounded_row(
                    ui,
                    "episodes/maze",
                    Some(HINT_EPISODES_MAZE),
                    &mut cfg.evolution.episodes_per_maze,
                    bounds::EPISODES_PER_MAZE,
                    notes,
                );
                hint_row(ui, "validation", HINT_VALIDATION, |ui, l, hint| {
                    let mut validated = cfg.evolution.validation.is_some();
                    if ui
                        .checkbox(&mut validated, "on")
                        .labelled_by(l)
                        .on_hover_text(hint)
                        .changed()
                    {
                        let named = !cfg.evolution.mazes.is_empty();
                        let generations = cfg.generations;
                        cfg.evolution.validation = validated
                            .then(|| ExperimentConfig::generalise().evolution.validation)
                            .flatten()
                            .map(|mut v| {
                                v.with_training_mazes &= named;
                                v.hall_of_fame_every = v.hall_of_fame_every.min(generations);
                                v
                            });
                    }
                });
                let generations = cfg.generations;
                let named = !cfg.evolution.mazes.is_empty();
                if let Some(v) = &mut cfg.evolution.validation {
                    bounded_row(
                        ui,
                        "validation mazes",
                        None,
                        &mut v.count,
                        bounds::VALIDATION_MAZES,
                        notes,
                    );
                    bounded_row(
                        ui,
                        "hall every",
                        Some(HINT_HALL_EVERY),
                        &mut v.hall_of_fame_every,
                        0..=generations,
                        notes,
                    );
                    hint_row(ui, "guard", HINT_GUARD, |ui, l, hint| {
                        ui.add_enabled(
                            named,
                            egui::Checkbox::new(&mut v.with_training_mazes, "on"),
                        )
                        .labelled_by(l)
                        .on_hover_text(hint);
                    });
                }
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
            for m in crate::experiment::bundled::PAPER_MAZES {
                ui.selectable_value(value, m.stem.to_owned(), m.stem);
            }
        })
        .response
        .labelled_by(label);
}
