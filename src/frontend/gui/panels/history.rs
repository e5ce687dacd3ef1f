//! The history plots: best F1, hypervolume and evaluations per generation — or, for a quality-diversity run, the archive's coverage, QD-score and MOQD-score or best fitness over evaluations — one line per run, under one key of the runs' colours.

use egui::Color32;
use egui_plot::{AxisHints, Line, Plot, PlotPoints};

use crate::experiment::generation::HistoryRow;
use crate::frontend::gui::layout::room_for_y_title;
use crate::frontend::gui::view::ExperimentView;
use crate::output::style::run_color;

use super::plot_key::{KeyMark, Y_AXIS_MIN_W, key_ui, nice_grid, nice_x_grid, tick_label};

/// What a history plot shows of a row.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HistoryMetric {
    /// The best F1 on the run's front.
    BestF1,
    /// The front's hypervolume.
    Hypervolume,
    /// Evaluations so far.
    Evaluations,
    /// A QD archive's share of cells filled, per cent.
    Coverage,
    /// A QD archive's QD-score (the filled cells' best fitness plus the offset, summed).
    QdScore,
    /// A MOME archive's MOQD-score (the cells' fronts' hypervolumes, summed).
    MoqdScore,
    /// A QD archive's best fitness.
    MaxFitness,
}

impl HistoryMetric {
    /// The plots of a history: the archive's coverage, QD-score and MOQD-score (MOME) or best
    /// fitness (MAP-Elites) over evaluations when the rows carry QD metrics, else the best
    /// F1, the hypervolume and the evaluations over generations.
    pub fn shown(view: &ExperimentView) -> [Self; 3] {
        if !view.has_qd_history() {
            return [Self::BestF1, Self::Hypervolume, Self::Evaluations];
        }
        let mome = view.runs.values().any(|r| {
            r.history
                .iter()
                .any(|h| h.qd.is_some_and(|q| q.moqd_score.is_some()))
        });
        [
            Self::Coverage,
            Self::QdScore,
            if mome {
                Self::MoqdScore
            } else {
                Self::MaxFitness
            },
        ]
    }

    /// The plot's axis label (a Kheperax task's fitness is not F1).
    pub fn title(self, kheperax: bool) -> &'static str {
        match self {
            Self::BestF1 => "best F1",
            Self::Hypervolume => "hypervolume",
            Self::Evaluations => "evaluations",
            Self::Coverage => "coverage %",
            Self::QdScore => "QD-score",
            Self::MoqdScore => "MOQD-score",
            Self::MaxFitness if kheperax => "best fitness",
            Self::MaxFitness => "best F1",
        }
    }

    /// Whether its x axis counts evaluations (the QD metrics, as the field plots them), not
    /// generations.
    pub fn over_evaluations(self) -> bool {
        matches!(
            self,
            Self::Coverage | Self::QdScore | Self::MoqdScore | Self::MaxFitness
        )
    }

    /// The finest step its axis is numbered in: whole evaluations, any fraction of the rest.
    fn least_step(self) -> f64 {
        match self {
            Self::Evaluations => 1.0,
            _ => 0.0,
        }
    }

    /// The value of a row (`None`: a row without the archive's metrics).
    pub fn of(self, row: &HistoryRow) -> Option<f64> {
        let qd = row.qd;
        match self {
            Self::BestF1 => Some(row.best_f1),
            Self::Hypervolume => Some(row.hypervolume),
            Self::Evaluations => Some(row.evaluations as f64),
            Self::Coverage => qd.map(|q| q.coverage_pct),
            Self::QdScore => qd.map(|q| q.qd_score),
            Self::MoqdScore => qd.and_then(|q| q.moqd_score),
            Self::MaxFitness => qd.map(|q| q.max_fitness),
        }
    }

    /// The x of a row: its evaluations, or its generation.
    pub fn x_of(self, row: &HistoryRow) -> f64 {
        if self.over_evaluations() {
            row.evaluations as f64
        } else {
            row.generation as f64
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
                    .filter_map(|h| Some([metric.x_of(h), metric.of(h).filter(|v| v.is_finite())?]))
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

/// The span a plot of `series` shows when all its values are (nearly) one: that value plus
/// and minus half its size (at least [`FLAT_SPAN_MIN`]); `None` when the values vary.
pub fn flat_span(series: &[(usize, Vec<[f64; 2]>)]) -> Option<(f64, f64)> {
    let ys = series.iter().flat_map(|(_, pts)| pts.iter().map(|p| p[1]));
    let (lo, hi) = ys.fold(None, |r: Option<(f64, f64)>, y| match r {
        None => Some((y, y)),
        Some((lo, hi)) => Some((lo.min(y), hi.max(y))),
    })?;
    let half = (0.5 * lo.abs().max(hi.abs())).max(FLAT_SPAN_MIN);
    (hi - lo < 1e-3 * half).then_some((lo - half, hi + half))
}

/// The least half-span of a flat line's plot ([`flat_span`]).
pub const FLAT_SPAN_MIN: f64 = 1e-6;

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
        // PDE evaluates children it then rejects; an archive's batch is each generation's.
        let text = if view.has_qd_history() {
            format!("{evals} evaluations so far")
        } else {
            format!("{evals} evaluations so far (PDE's rejected children included)")
        };
        ui.add(egui::Label::new(text).truncate());
    });
    run_key_ui(ui, view);
    let metrics = HistoryMetric::shown(view);
    let kheperax = view.is_kheperax();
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
    // The QD plots run over evaluations, to the most seen (an archive's evaluations per
    // generation are its batch).
    let last_evaluations = view
        .runs
        .values()
        .flat_map(|r| r.history.iter().map(|h| h.evaluations))
        .max()
        .unwrap_or(0)
        .max(1);
    ui.columns(metrics.len(), |cols| {
        for (col, metric) in cols.iter_mut().zip(metrics) {
            let title = metric.title(kheperax);
            let (x_title, x_last) = if metric.over_evaluations() {
                ("evaluations", last_evaluations as f64)
            } else {
                ("generation", last_generation as f64)
            };
            // Small plots: tick labels closer together than egui_plot's defaults (60 px on x,
            // 20 px on y), or a plot a few lines high shows no numbers at all.
            room_for_y_title(col, |col| {
                let mut plot = Plot::new(format!("metric-{title}"));
                let series = history_series(view, metric);
                if empty {
                    // An empty plot spans 0 to 1; one with data spans its values alone, so
                    // that a best F1 creeping from 13.6 to 14.8 shows how it creeps.
                    plot = plot.include_y(0.0).include_y(1.0);
                } else if let Some((lo, hi)) = flat_span(&series) {
                    // A flat line (a best fitness that stays put) gets a span of its own:
                    // egui_plot's for a single value is far too wide for Kheperax's.
                    plot = plot.include_y(lo).include_y(hi);
                }
                plot.show_background(false)
                    .height(height)
                    .include_x(0.0)
                    .include_x(x_last)
                    .x_grid_spacer(nice_x_grid(1.0))
                    .y_grid_spacer(nice_grid(if empty { 1.0 } else { metric.least_step() }))
                    .custom_x_axes(vec![
                        AxisHints::new_x()
                            .label(x_title)
                            .label_spacing(20.0..=36.0)
                            .formatter(tick_label),
                    ])
                    .custom_y_axes(vec![
                        AxisHints::new_y()
                            .label(title)
                            .formatter(tick_label)
                            .min_thickness(Y_AXIS_MIN_W)
                            .label_spacing(12.0..=20.0),
                    ])
                    .show(col, |plot_ui| {
                        for (run, pts) in series {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_flat_line_gets_a_span_of_its_size_and_a_varying_one_none() {
        let flat = vec![(0, vec![[0.0, -1.3e-4], [1.0, -1.3e-4]])];
        let (lo, hi) = flat_span(&flat).expect("flat");
        assert!(
            (lo - -1.95e-4).abs() < 1e-12 && (hi - -0.65e-4).abs() < 1e-12,
            "{lo} {hi}"
        );
        let zero = vec![(0, vec![[0.0, 0.0]])];
        assert_eq!(flat_span(&zero), Some((-FLAT_SPAN_MIN, FLAT_SPAN_MIN)));
        let varying = vec![(0, vec![[0.0, 13.6]]), (1, vec![[0.0, 14.8]])];
        assert_eq!(flat_span(&varying), None);
        assert_eq!(flat_span(&[]), None);
    }
}
