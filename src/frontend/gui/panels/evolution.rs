//! The evolution tab: the front's trajectories in the maze, the live Pareto front (population, each run's front, the global front, a reference front), the history plots, the front's controllers and the robustness table.

use egui::Color32;
use egui_plot::{Legend, Line, MarkerShape, Plot, PlotPoints, Points};

use crate::experiment::records::{ControllerKey, FrontController, HistoryRow, Score};
use crate::experiment::robustness::PAPER_TABLE3;
use crate::frontend::gui::canvas::{
    CanvasView, TrajectoryLayer, draw_trajectories, maze_canvas_ui, palette,
};
use crate::frontend::gui::command::Command;
use crate::frontend::gui::view::ExperimentView;
use crate::model::maze::Maze;
use crate::output::report::paper_name;
use crate::output::rerun_log::run_color;

/// A results folder's global front, drawn beside the live one.
#[derive(Clone, Debug)]
pub struct ReferenceFront {
    /// Its legend: the experiment's name and algorithm.
    pub label: String,
    /// The front.
    pub front: Vec<FrontController>,
}

/// What the evolution tab is lent for one frame.
pub struct EvolutionPanel<'a> {
    /// The experiment's state.
    pub view: &'a ExperimentView,
    /// The selected controller and its score.
    pub selected: Option<(ControllerKey, Score)>,
    /// The reference front, if any.
    pub reference: Option<&'a ReferenceFront>,
    /// The evolution maze, if one is known.
    pub maze: Option<&'a Maze>,
    /// The maze view's pan and zoom.
    pub canvas: &'a mut CanvasView,
    /// Show the frame rate.
    pub show_fps: &'a mut bool,
    /// Frames per second over the last second.
    pub fps: f32,
}

/// A click selects the nearest front point within this many pixels.
const SELECT_RADIUS_PX: f32 = 14.0;

/// A score's point in the Pareto plot: (hidden neurons, F1).
fn plot_point(score: &Score) -> [f64; 2] {
    [score.hidden_neurons as f64, score.f1]
}

/// The tab.
pub fn evolution_ui(ui: &mut egui::Ui, panel: EvolutionPanel<'_>, out: &mut Vec<Command>) {
    let EvolutionPanel {
        view,
        selected,
        reference,
        maze,
        canvas,
        show_fps,
        fps,
    } = panel;
    egui::Panel::bottom("metrics")
        .resizable(true)
        .default_size(260.0)
        .show(ui, |ui| {
            metrics_ui(ui, view, show_fps, fps);
            ui.columns(2, |cols| {
                front_list_ui(&mut cols[0], view, selected.map(|s| s.0), out);
                robustness_ui(&mut cols[1], view);
            });
        });
    egui::Panel::right("pareto-panel")
        .resizable(true)
        .default_size(ui.available_width() * 0.5)
        .show(ui, |ui| {
            ui.heading("Pareto front");
            pareto_ui(ui, view, selected, reference, out);
        });
    egui::CentralPanel::default().show(ui, |ui| {
        ui.heading("Front trajectories");
        let Some(maze) = maze else {
            ui.label("No evolution maze.");
            return;
        };
        let (response, t) = maze_canvas_ui(ui, maze, canvas, true);
        let mut fronts = view.all_fronts();
        // Best last so it is drawn on top; colour by rank so the best stand out.
        fronts.sort_by(|a, b| a.score.f1.total_cmp(&b.score.f1));
        let n = fronts.len().max(1);
        let layers: Vec<TrajectoryLayer<'_>> = fronts
            .iter()
            .enumerate()
            .map(|(k, c)| {
                let rank = k as f32 / n as f32;
                let is_sel = selected.is_some_and(|s| s.0 == c.key);
                TrajectoryLayer {
                    poses: c.trajectory(),
                    color: if is_sel {
                        palette::SELECTED
                    } else {
                        Color32::from_rgba_unmultiplied(
                            (40.0 + 200.0 * rank) as u8,
                            60,
                            (200.0 - 160.0 * rank) as u8,
                            (60.0 + 195.0 * rank) as u8,
                        )
                    },
                    width: if is_sel { 3.0 } else { 1.0 + 1.5 * rank },
                }
            })
            .collect();
        draw_trajectories(&ui.painter_at(response.rect), &t, &layers);
    });
}

/// What a history plot shows of a row.
#[derive(Clone, Copy)]
enum HistoryMetric {
    BestF1,
    Hypervolume,
    Evaluations,
}

impl HistoryMetric {
    fn title(self) -> &'static str {
        match self {
            Self::BestF1 => "best F1",
            Self::Hypervolume => "hypervolume",
            Self::Evaluations => "evaluations",
        }
    }

    fn of(self, row: &HistoryRow) -> f64 {
        match self {
            Self::BestF1 => row.best_f1,
            Self::Hypervolume => row.hypervolume,
            Self::Evaluations => row.evaluations as f64,
        }
    }
}

fn metrics_ui(ui: &mut egui::Ui, view: &ExperimentView, show_fps: &mut bool, fps: f32) {
    let metrics = [
        HistoryMetric::BestF1,
        HistoryMetric::Hypervolume,
        HistoryMetric::Evaluations,
    ];
    ui.columns(metrics.len(), |cols| {
        for (col, metric) in cols.iter_mut().zip(metrics) {
            let title = metric.title();
            Plot::new(format!("metric-{title}"))
                .show_background(false)
                .legend(Legend::default())
                .height(140.0)
                .x_axis_label("generation")
                .y_axis_label(title)
                .show(col, |plot_ui| {
                    for (&run, r) in &view.runs {
                        let [cr, cg, cb] = run_color(run);
                        let pts: Vec<[f64; 2]> = r
                            .history
                            .iter()
                            .map(|h| [h.generation as f64, metric.of(h)])
                            .collect();
                        plot_ui.line(
                            Line::new(format!("run {run}"), PlotPoints::from(pts))
                                .color(Color32::from_rgb(cr, cg, cb)),
                        );
                    }
                });
        }
    });
    let evals: u64 = view
        .runs
        .values()
        .filter_map(|r| r.history.last().map(|h| h.evaluations))
        .sum();
    ui.horizontal(|ui| {
        ui.label(format!(
            "{evals} evaluations so far (PDE's rejected children included)"
        ));
        ui.checkbox(show_fps, "fps");
        if *show_fps {
            ui.label(format!("{fps:.0} frames/s"));
        }
    });
}

fn robustness_ui(ui: &mut egui::Ui, view: &ExperimentView) {
    let Some(r) = &view.robustness else {
        ui.label("Robustness table: after the last run, every front controller is tested in each test maze.");
        return;
    };
    ui.heading("Robustness (the paper's Table 3)");
    egui::Grid::new("robustness")
        .striped(true)
        .num_columns(5)
        .show(ui, |ui| {
            for h in [
                "environment",
                "success %",
                "mean time s",
                "paper %",
                "paper s",
            ] {
                ui.strong(h);
            }
            ui.end_row();
            for m in &r.per_maze {
                let paper = PAPER_TABLE3.iter().find(|p| p.0 == m.maze);
                ui.label(paper_name(&m.maze));
                ui.label(format!("{:.1}", m.success_rate));
                ui.label(m.mean_time_secs.map_or("–".into(), |t| format!("{t:.1}")));
                ui.label(paper.map_or("–".into(), |p| format!("{:.2}", p.1)));
                ui.label(paper.map_or("–".into(), |p| format!("{:.2}", p.2)));
                ui.end_row();
            }
        });
}

fn front_list_ui(
    ui: &mut egui::Ui,
    view: &ExperimentView,
    selected: Option<ControllerKey>,
    out: &mut Vec<Command>,
) {
    ui.heading("Front controllers");
    let mut fronts = view.all_fronts();
    fronts.sort_by(|a, b| {
        a.key
            .run
            .cmp(&b.key.run)
            .then(a.score.hidden_neurons.cmp(&b.score.hidden_neurons))
    });
    egui::ScrollArea::vertical()
        .id_salt("front-list")
        .max_height(160.0)
        .show(ui, |ui| {
            for c in &fronts {
                let text = format!(
                    "run {} · id {} · {} hidden · F1 {:.1}",
                    c.key.run, c.key.id, c.score.hidden_neurons, c.score.f1
                );
                if ui.selectable_label(selected == Some(c.key), text).clicked() {
                    out.push(Command::Select(c.key));
                }
            }
        });
}

fn pareto_ui(
    ui: &mut egui::Ui,
    view: &ExperimentView,
    selected: Option<(ControllerKey, Score)>,
    reference: Option<&ReferenceFront>,
    out: &mut Vec<Command>,
) {
    let plot = Plot::new("pareto")
        .show_background(false)
        .legend(Legend::default())
        .x_axis_label("hidden neurons (F2, minimised)")
        .y_axis_label("F1 (homing fitness, maximised)")
        .include_x(0.0)
        .include_x(15.0)
        .include_y(0.0)
        .height(ui.available_height() * 0.55);
    // Each run's front once per frame: plotted, and looked up by the hover label.
    let fronts: Vec<(String, &[FrontController])> = view
        .runs
        .keys()
        .map(|&run| (format!("run {run} front"), view.front_of(run)))
        .collect();
    let global = view.global_front();
    let lookup = &fronts;
    let plot = plot.label_formatter(move |pos| match pos {
        egui_plot::HoverPosition::NearDataPoint {
            plot_name,
            index,
            position,
        } => lookup
            .iter()
            .find(|(n, _)| n == plot_name)
            .and_then(|(_, v)| v.get(*index))
            .map(|c| {
                format!(
                    "{}\nF1 {:.2}, {} hidden",
                    c.key, c.score.f1, c.score.hidden_neurons
                )
            })
            .or_else(|| {
                Some(format!(
                    "{plot_name}\n{} hidden, F1 {:.1}",
                    position.x, position.y
                ))
            }),
        egui_plot::HoverPosition::Elsewhere { .. } => None,
    });
    let response = plot.show(ui, |plot_ui| {
        // `fronts` was built from `view.runs` in the same (sorted) order.
        for ((&run, r), (name, front)) in view.runs.iter().zip(&fronts) {
            let [cr, cg, cb] = run_color(run);
            let pop: Vec<[f64; 2]> = r
                .population()
                .iter()
                .map(|i| plot_point(&i.score))
                .collect();
            if !pop.is_empty() {
                plot_ui.points(
                    Points::new(format!("run {run} population"), PlotPoints::from(pop))
                        .radius(2.0)
                        .color(Color32::from_rgba_unmultiplied(cr, cg, cb, 90)),
                );
            }
            let points: Vec<[f64; 2]> = front.iter().map(|c| plot_point(&c.score)).collect();
            plot_ui.points(
                Points::new(name.as_str(), PlotPoints::from(points))
                    .radius(4.5)
                    .color(Color32::from_rgb(cr, cg, cb))
                    .filled(true),
            );
        }
        if !global.is_empty() {
            let mut g: Vec<[f64; 2]> = global.iter().map(|c| plot_point(&c.score)).collect();
            g.sort_by(|a, b| a[0].total_cmp(&b[0]));
            plot_ui.line(
                Line::new("global front", PlotPoints::from(g.clone()))
                    .color(Color32::BLACK)
                    .style(egui_plot::LineStyle::dashed_dense()),
            );
            plot_ui.points(
                Points::new("global front points", PlotPoints::from(g))
                    .radius(7.0)
                    .shape(MarkerShape::Diamond)
                    .filled(false)
                    .color(Color32::BLACK),
            );
        }
        if let Some(r) = reference {
            let mut g: Vec<[f64; 2]> = r.front.iter().map(|c| plot_point(&c.score)).collect();
            g.sort_by(|a, b| a[0].total_cmp(&b[0]));
            plot_ui.line(
                Line::new(
                    format!("reference: {}", r.label),
                    PlotPoints::from(g.clone()),
                )
                .color(Color32::from_rgb(150, 150, 150))
                .style(egui_plot::LineStyle::dotted_dense()),
            );
            plot_ui.points(
                Points::new(
                    format!("reference: {} points", r.label),
                    PlotPoints::from(g),
                )
                .radius(6.0)
                .shape(MarkerShape::Square)
                .filled(false)
                .color(Color32::from_rgb(150, 150, 150)),
            );
        }
        if let Some((_, score)) = selected {
            plot_ui.points(
                Points::new("selected", PlotPoints::from(vec![plot_point(&score)]))
                    .radius(9.0)
                    .shape(MarkerShape::Circle)
                    .filled(false)
                    .color(palette::SELECTED),
            );
        }
    });
    if response.response.clicked()
        && let Some(pointer) = response.response.interact_pointer_pos()
    {
        let nearest = view
            .all_fronts()
            .into_iter()
            .map(|c| {
                let [x, y] = plot_point(&c.score);
                let p = response
                    .transform
                    .position_from_point(&egui_plot::PlotPoint::new(x, y));
                (p.distance(pointer), c.key)
            })
            .min_by(|a, b| a.0.total_cmp(&b.0));
        if let Some((d, key)) = nearest
            && d < SELECT_RADIUS_PX
        {
            out.push(Command::Select(key));
        }
    }
}
