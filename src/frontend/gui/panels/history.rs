//! The history plots: best F1, hypervolume and evaluations per generation, one line per run, under one key of the runs' colours.

use egui::Color32;
use egui_plot::{AxisHints, Line, Plot, PlotPoints};

use crate::experiment::generation::HistoryRow;
use crate::frontend::gui::layout::room_for_y_title;
use crate::frontend::gui::view::ExperimentView;
use crate::output::style::run_color;

use super::plot_key::{KeyMark, Y_AXIS_MIN_W, key_ui, nice_grid};

/// What a history plot shows of a row.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HistoryMetric {
    /// The best F1 on the run's front.
    BestF1,
    /// The front's hypervolume.
    Hypervolume,
    /// Evaluations so far.
    Evaluations,
}

impl HistoryMetric {
    /// The plot's axis label.
    pub fn title(self) -> &'static str {
        match self {
            Self::BestF1 => "best F1",
            Self::Hypervolume => "hypervolume",
            Self::Evaluations => "evaluations",
        }
    }

    /// The finest step its axis is numbered in: whole evaluations, any fraction of F1 or
    /// hypervolume.
    fn least_step(self) -> f64 {
        match self {
            Self::BestF1 | Self::Hypervolume => 0.0,
            Self::Evaluations => 1.0,
        }
    }

    /// The value of a row.
    pub fn of(self, row: &HistoryRow) -> f64 {
        match self {
            Self::BestF1 => row.best_f1,
            Self::Hypervolume => row.hypervolume,
            Self::Evaluations => row.evaluations as f64,
        }
    }
}

/// Each run's points of a history plot, in run order: what the plot draws.
pub fn history_series(view: &ExperimentView, metric: HistoryMetric) -> Vec<(usize, Vec<[f64; 2]>)> {
    view.runs
        .iter()
        .map(|(&run, r)| {
            (
                run,
                r.history
                    .iter()
                    .map(|h| [h.generation as f64, metric.of(h)])
                    .collect(),
            )
        })
        .collect()
}

/// The runs' colours, as one key for the three history plots (a legend in each would cover
/// their newest data).
fn run_key_ui(ui: &mut egui::Ui, view: &ExperimentView) {
    let runs: Vec<usize> = match view.plan {
        Some(p) if p.runs >= view.runs.len() => (0..p.runs).collect(),
        _ => view.runs.keys().copied().collect(),
    };
    let entries: Vec<(KeyMark, Color32, String)> = runs
        .into_iter()
        .map(|run| {
            let [r, g, b] = run_color(run);
            (
                KeyMark::Swatch,
                Color32::from_rgb(r, g, b),
                format!("run {run}"),
            )
        })
        .collect();
    key_ui(ui, &entries);
}

pub(super) fn metrics_ui(ui: &mut egui::Ui, view: &ExperimentView, show_fps: &mut bool, fps: f32) {
    let evals: u64 = view
        .runs
        .values()
        .filter_map(|r| r.history.last().map(|h| h.evaluations))
        .sum();
    ui.horizontal(|ui| {
        ui.checkbox(show_fps, "fps");
        if *show_fps {
            ui.label(format!("{fps:.0} frames/s"));
        }
        ui.add(
            egui::Label::new(format!(
                "{evals} evaluations so far (PDE's rejected children included)"
            ))
            .truncate(),
        );
    });
    run_key_ui(ui, view);
    let metrics = [
        HistoryMetric::BestF1,
        HistoryMetric::Hypervolume,
        HistoryMetric::Evaluations,
    ];
    let height = ui.available_height().max(60.0);
    // From generation 0 to the last planned (or seen): an empty plot starts at 0 too, and
    // the axis does not move while generations arrive.
    let last_generation = view
        .runs
        .values()
        .flat_map(|r| r.history.iter().map(|h| h.generation))
        .chain(view.plan.map(|p| p.generations))
        .max()
        .unwrap_or(0)
        .max(1);
    let empty = view.runs.values().all(|r| r.history.is_empty());
    ui.columns(metrics.len(), |cols| {
        for (col, metric) in cols.iter_mut().zip(metrics) {
            let title = metric.title();
            // Small plots: tick labels closer together than egui_plot's defaults (60 px on x,
            // 20 px on y), or a plot a few lines high shows no numbers at all.
            room_for_y_title(col, |col| {
                let mut plot = Plot::new(format!("metric-{title}"));
                if empty {
                    // An empty plot spans 0 to 1; one with data spans its values alone, so
                    // that a best F1 creeping from 13.6 to 14.8 shows how it creeps.
                    plot = plot.include_y(0.0).include_y(1.0);
                }
                plot.show_background(false)
                    .height(height)
                    .include_x(0.0)
                    .include_x(last_generation as f64)
                    .x_grid_spacer(nice_grid(1.0))
                    .y_grid_spacer(nice_grid(if empty { 1.0 } else { metric.least_step() }))
                    .custom_x_axes(vec![
                        AxisHints::new_x()
                            .label("generation")
                            .label_spacing(20.0..=36.0),
                    ])
                    .custom_y_axes(vec![
                        AxisHints::new_y()
                            .label(title)
                            .min_thickness(Y_AXIS_MIN_W)
                            .label_spacing(12.0..=20.0),
                    ])
                    .show(col, |plot_ui| {
                        for (run, pts) in history_series(view, metric) {
                            let [cr, cg, cb] = run_color(run);
                            plot_ui.line(
                                Line::new(format!("run {run}"), PlotPoints::from(pts))
                                    .color(Color32::from_rgb(cr, cg, cb)),
                            );
                        }
                    });
            });
        }
    });
}
