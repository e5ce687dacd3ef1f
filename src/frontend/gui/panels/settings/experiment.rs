//! The paper's settings grid: seed, runs, generations, the task, the algorithm and its parameters (with the descriptor and the archive of the QD ones), threads, the evolution maze, the time limit, noise, robustness tests, and the two drawing settings.

use crate::experiment::config::{AlgorithmName, bounds};
use crate::frontend::gui::fields::{FieldNotes, bounded};
use crate::frontend::gui::panels::choice_combo;
use crate::frontend::gui::panels::maze_choice::{MazeChoice, maze_choice_ui};
use crate::frontend::gui::settings::{LIVE_REFRESH_HZ_RANGE, LineSmoothing, Settings};
use crate::model::maze::PAPER_TIME_LIMIT_SECS;

use super::{RATE, bounded_row, hint_row, qd, row};

/// What the experiment grid's rows say on hover (their labels and their widgets).
const HINT_SEED: &str = "the experiment's seed: every run's seed, noise and generated maze derive from it (the \
     same seed and settings give the same results on any number of threads)";
const HINT_RUNS: &str = "independent runs of evolution (the paper: 10); each keeps its own front, merged into the \
     global front";
const HINT_GENERATIONS: &str = "generations per run after the initial population (the paper: 100)";
const HINT_ALGORITHM: &str = "PDE: the paper's Pareto-frontier Differential Evolution; NSGA-II: the usual baseline, on \
     the same objectives; MAP-Elites: an archive of the best controller of each cell of \
     behaviour; MOME: a front of (F1, hidden neurons) in each cell";
const HINT_CROSSOVER: &str = "the probability that a child's gene comes from the differential step rather than its \
     parent (the paper: 0.7)";
const HINT_MUTATION: &str = "the probability of a Gaussian mutation per gene, and its standard deviation (the paper: \
     0.01)";
const HINT_CHILD_ATTEMPTS: &str = "children PDE tries for an empty slot before it keeps the last, dominated or not (our \
     choice: 2)";
const HINT_THREADS: &str = "evaluation threads; 0: every core (results do not depend on it)";
const HINT_TIME_LIMIT: &str =
    "simulated seconds per episode, in evolution and the tests (the paper: 60)";

pub(super) fn experiment_grid_ui(
    ui: &mut egui::Ui,
    settings: &mut Settings,
    software_renderer: bool,
    evolution_mazes: &[MazeChoice],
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
        qd::task_rows_ui(ui, cfg, notes);
        hint_row(ui, "algorithm", HINT_ALGORITHM, |ui, l, hint| {
            let before = cfg.algorithm;
            let combo = egui::ComboBox::from_id_salt("algorithm");
            choice_combo(ui, combo, &mut cfg.algorithm, AlgorithmName::ALL, |a| {
                a.label()
            })
            .labelled_by(l)
            .on_hover_text(hint);
            if cfg.algorithm != before {
                qd::after_algorithm_change(cfg);
            }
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
            AlgorithmName::MapElites | AlgorithmName::Mome => qd::qd_rows_ui(ui, cfg, notes),
        }
        if cfg.algorithm.is_qd() || cfg.novelty.is_some() {
            qd::descriptor_rows_ui(ui, cfg, notes);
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
            maze_choice_ui(ui, "evo-maze", &mut m, l, evolution_mazes);
            if cfg.evolution.mazes.first() != Some(&m) {
                cfg.evolution.mazes = vec![m];
            }
        });
        // Kheperax's episode is counted in steps (the task's row), not seconds.
        if cfg.task.is_homing() {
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
        }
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
            let name = |s| match s {
                LineSmoothing::Auto => auto,
                LineSmoothing::On => "on",
                LineSmoothing::Off => "off",
            };
            let choices = [LineSmoothing::Auto, LineSmoothing::On, LineSmoothing::Off];
            let combo = egui::ComboBox::from_id_salt("line-smoothing");
            choice_combo(ui, combo, &mut settings.line_smoothing, choices, name)
                .labelled_by(l)
                .on_hover_text(
                    "Anti-aliased edges: auto is on with a GPU, off on a software renderer \
                     (lavapipe), which spends about a quarter of each frame on them.",
                );
        });
    });
}
