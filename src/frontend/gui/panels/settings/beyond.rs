//! The settings beyond the paper: the network and its direct links, the floor of hidden neurons, novelty, the progress bonus and its measure, generated training mazes, episodes per maze, validation (switched on with `generalise-pde.toml`'s values) and which controllers the tests take.

use crate::experiment::config::{ExperimentConfig, bounds};
use crate::experiment::config::{MazeFamily, ProgressMeasure, TestedControllers};
use crate::frontend::gui::fields::{FieldNotes, bounded};
use crate::frontend::gui::panels::choice_combo;
use crate::model::brain::NetworkKind;
use crate::model::maze::generate::MazeKind;

use super::{bounded_row, hint_row, row};

/// The narrowest and widest a combo box of the *Beyond the paper* section is, points.
const COMBO_MIN_W: f32 = 60.0;
const COMBO_MAX_W: f32 = 110.0;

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
const HINT_TESTED: &str = "which controllers the robustness tests (and Evaluate) take: every run's final front \
     (the paper's protocol) or the global front alone, chosen across the runs (on validation \
     success when validation is on)";
const HINT_GUARD: &str = "the arena's guard: a controller's validation success is the lower of the generated \
     mazes' and the named training mazes'";

/// How many of the settings beyond the paper are on (the section's header says it, so a
/// loaded configuration's extras show while it is closed).
fn extras_on(cfg: &ExperimentConfig) -> usize {
    let e = &cfg.evolution;
    [
        !cfg.controller.kind.is_feed_forward() && !cfg.controller.kind.is_kheperax(),
        cfg.controller.min_hidden_neurons > 0,
        cfg.controller.direct_links,
        cfg.novelty.is_some(),
        e.progress_bonus > 0.0,
        e.progress_bonus > 0.0 && e.progress_measure != ProgressMeasure::default(),
        e.generated.is_some(),
        e.episodes_per_maze > 1,
        e.validation.is_some(),
        cfg.robustness.controllers != TestedControllers::default(),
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
    let combo = egui::ComboBox::from_id_salt(id)
        .width(ui.available_width().clamp(COMBO_MIN_W, COMBO_MAX_W));
    let kinds = MazeKind::LAYOUTS.into_iter().chain([MazeKind::Mixed]);
    choice_combo(ui, combo, kind, kinds, MazeKind::name).labelled_by(label);
}

/// The settings beyond the paper (`generalise-pde.toml`'s ingredients, REPRODUCTION.md): the
/// network and its direct links, the floor of hidden neurons, novelty, the progress bonus and
/// its measure, generated training mazes, episodes per maze and validation. The sections
/// switched on by a tick (novelty, generated mazes, validation) take their values from the
/// bundled `generalise-pde.toml`; the paper's settings are every one off.
pub(super) fn beyond_paper_ui(ui: &mut egui::Ui, cfg: &mut ExperimentConfig, notes: &FieldNotes) {
    let on = extras_on(cfg);
    egui::CollapsingHeader::new(format!("Beyond the paper ({on} on)"))
        .id_salt("beyond-the-paper")
        .show(ui, |ui| {
            egui::Grid::new("beyond").num_columns(2).show(ui, |ui| {
                hint_row(ui, "network", HINT_NETWORK, |ui, l, hint| {
                    if cfg.controller.kind.is_kheperax() {
                        // Kheperax's task drives with its own policy only.
                        ui.label("Kheperax MLP (the task's)")
                            .labelled_by(l)
                            .on_hover_text(hint);
                        return;
                    }
                    let before = cfg.controller.kind;
                    let kind = &mut cfg.controller.kind;
                    let combo = egui::ComboBox::from_id_salt("network")
                        .width(ui.available_width().clamp(COMBO_MIN_W, COMBO_MAX_W));
                    let kinds = [
                        NetworkKind::FeedForward,
                        NetworkKind::Recurrent,
                        NetworkKind::Ctrnn,
                    ];
                    choice_combo(ui, combo, kind, kinds, network_name)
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
                        cfg.novelty = novelty.then(|| {
                            ExperimentConfig::generalise_pde()
                                .novelty
                                .unwrap_or_default()
                        });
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
                            let combo = egui::ComboBox::from_id_salt("progress-measure")
                                .width(ui.available_width().clamp(COMBO_MIN_W, COMBO_MAX_W));
                            let measures = [ProgressMeasure::Furthest, ProgressMeasure::OverTime];
                            choice_combo(ui, combo, m, measures, progress_measure_name)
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
                                .then(|| ExperimentConfig::generalise_pde().evolution.generated)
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
                    families_row(ui, &g.families);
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
                            .then(|| ExperimentConfig::generalise_pde().evolution.validation)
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
                    families_row(ui, &v.families);
                    bounded_row(
                        ui,
                        "hall of fame every (generations)",
                        Some(HINT_HALL_EVERY),
                        &mut v.hall_of_fame_every,
                        0..=generations,
                        notes,
                    );
                    hint_row(
                        ui,
                        "training mazes as a guard",
                        HINT_GUARD,
                        |ui, l, hint| {
                            ui.add_enabled(
                                named,
                                egui::Checkbox::new(&mut v.with_training_mazes, "on"),
                            )
                            .labelled_by(l)
                            .on_hover_text(hint);
                        },
                    );
                }
                hint_row(ui, "tested controllers", HINT_TESTED, |ui, l, hint| {
                    let combo = egui::ComboBox::from_id_salt("tested-controllers")
                        .width(ui.available_width().clamp(COMBO_MIN_W, COMBO_MAX_W));
                    choice_combo(
                        ui,
                        combo,
                        &mut cfg.robustness.controllers,
                        TestedControllers::ALL,
                        tested_name,
                    )
                    .labelled_by(l)
                    .on_hover_text(hint);
                });
            });
        });
}

/// A choice of tested controllers as the menu says it.
fn tested_name(t: TestedControllers) -> &'static str {
    match t {
        TestedControllers::Runs => "every run's front",
        TestedControllers::Global => "the global front",
    }
}

/// The families of generated mazes beside the first (training or validation), one line each:
/// "2 × partitions, 2 × 1 m". They are edited in the experiment file; the row shows them so
/// that the count above is not read as the whole.
fn families_row(ui: &mut egui::Ui, families: &[MazeFamily]) {
    if families.is_empty() {
        return;
    }
    let text = families
        .iter()
        .map(MazeFamily::to_string)
        .collect::<Vec<_>>()
        .join("\n");
    row(ui, "and", |ui, l| {
        ui.label(text).labelled_by(l);
    });
}
