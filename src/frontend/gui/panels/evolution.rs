//! The evolution tab: the front's trajectories in the maze, the live Pareto front (population, each run's front, the global front, a reference front), the history plots, the front's controllers and the robustness table.

use egui::Color32;
use egui_plot::{AxisHints, Line, MarkerShape, Plot, PlotPoints, Points};

use crate::experiment::generation::HistoryRow;
use crate::experiment::paper;
use crate::experiment::records::{ControllerKey, FrontController, Score};
use crate::experiment::robustness::MazeSummary;
use crate::frontend::gui::canvas::{
    CANVAS_HINT, CanvasView, ScreenFromMaze, TrajectoryLayer, maze_canvas_input_ui, maze_shapes,
    maze_thumbnail_ui, palette, trajectory_shapes,
};
use crate::frontend::gui::command::Command;
use crate::frontend::gui::layout::{EvolutionLayout, Lower, in_rect, room_for_y_title};
use crate::frontend::gui::raster::{RasterLayer, content_key};
use crate::frontend::gui::settings::LowerView;
use crate::frontend::gui::view::{CurrentSample, ExperimentView};
use crate::model::maze::Maze;
use crate::output::style::run_color;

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
    /// The lower view shown when they do not all fit.
    pub lower_view: &'a mut LowerView,
    /// The maze and its trajectories as last drawn.
    pub raster: &'a mut RasterLayer,
}

/// The plots' y axes are at least this wide, points: room for five digits, so that a plot
/// keeps its place as its values grow.
const Y_AXIS_MIN_W: f32 = 60.0;

/// A click selects the nearest front point within this many pixels.
const SELECT_RADIUS_PX: f32 = 14.0;

/// A score's point in the Pareto plot: (hidden neurons, F1).
fn plot_point(score: &Score) -> [f64; 2] {
    [score.hidden_neurons as f64, score.f1]
}

/// A heading cut to its space rather than wrapped.
fn heading_ui(ui: &mut egui::Ui, text: &str) -> egui::Response {
    ui.add(egui::Label::new(egui::RichText::new(text).heading()).truncate())
}

/// Where the evolution tab drew its views this frame (tests aim the pointer with it).
#[derive(Clone, Copy, Debug)]
pub struct EvolutionDrawn {
    /// The places of the views.
    pub layout: EvolutionLayout,
    /// The maze view's transform, if a maze was drawn.
    pub maze: Option<ScreenFromMaze>,
    /// The Pareto plot's transform.
    pub pareto: Option<egui_plot::PlotTransform>,
}

/// The tab: the maze and the Pareto plot side by side above the history plots, the front's
/// controllers and the robustness table (one at a time, picked from a strip, when they do not
/// all fit). Every view has a place computed from the tab's size alone ([`EvolutionLayout`]).
pub fn evolution_ui(
    ui: &mut egui::Ui,
    panel: EvolutionPanel<'_>,
    out: &mut Vec<Command>,
) -> EvolutionDrawn {
    let EvolutionPanel {
        view,
        selected,
        reference,
        maze,
        canvas,
        show_fps,
        fps,
        lower_view,
        raster,
    } = panel;
    let rect = ui.available_rect_before_wrap();
    ui.allocate_rect(rect, egui::Sense::hover());
    let layout = EvolutionLayout::new(rect);
    let maze_t = in_rect(ui, layout.maze, |ui| {
        trajectories_ui(ui, view, maze, canvas, raster, selected.map(|s| s.0))
    });
    let pareto_t = in_rect(ui, layout.pareto, |ui| {
        heading_ui(ui, "Pareto front");
        pareto_ui(ui, view, selected, reference, out)
    });
    match layout.lower {
        Lower::AllAtOnce {
            history,
            controllers,
            robustness,
        } => {
            in_rect(ui, history, |ui| metrics_ui(ui, view, show_fps, fps));
            in_rect(ui, controllers, |ui| {
                front_list_ui(ui, view, selected.map(|s| s.0), out);
            });
            in_rect(ui, robustness, |ui| robustness_ui(ui, view));
        }
        Lower::Tabbed { strip, body } => {
            in_rect(ui, strip, |ui| {
                ui.horizontal(|ui| {
                    ui.selectable_value(lower_view, LowerView::History, "History");
                    ui.selectable_value(
                        lower_view,
                        LowerView::Controllers,
                        format!("Front controllers ({})", view.all_fronts().len()),
                    );
                    ui.selectable_value(lower_view, LowerView::Robustness, "Robustness");
                });
            });
            in_rect(ui, body, |ui| match lower_view {
                LowerView::History => metrics_ui(ui, view, show_fps, fps),
                LowerView::Controllers => front_list_ui(ui, view, selected.map(|s| s.0), out),
                LowerView::Robustness => robustness_ui(ui, view),
            });
        }
    }
    EvolutionDrawn {
        layout,
        maze: maze_t,
        pareto: Some(pareto_t),
    }
}

/// What the trajectory view says when its paths were replayed rather than recorded.
pub const REPLAYED_NOTE: &str = "replayed: a results folder keeps no trajectories, nor does a \
     controller chosen on validation from an earlier generation's front, so each of those was \
     driven once more in the evolution maze (noise seed from its run's seed and its id); its \
     path differs from evolution's by the noise";

fn trajectories_ui(
    ui: &mut egui::Ui,
    view: &ExperimentView,
    maze: Option<&Maze>,
    canvas: &mut CanvasView,
    raster: &mut RasterLayer,
    selected: Option<ControllerKey>,
) -> Option<ScreenFromMaze> {
    if view.trajectories_replayed {
        heading_ui(ui, "Front trajectories (replayed)")
            .on_hover_text(format!("{REPLAYED_NOTE}. {CANVAS_HINT}"));
    } else {
        heading_ui(ui, "Front trajectories").on_hover_text(CANVAS_HINT);
    }
    let Some(maze) = maze else {
        ui.label("No evolution maze.");
        return None;
    };
    let sample = view.current_sample();
    let strip_h = if sample.is_some() {
        SAMPLE_STRIP_H
    } else {
        0.0
    };
    let canvas_size = egui::vec2(
        ui.available_width(),
        (ui.available_height() - strip_h).max(MIN_CANVAS_H),
    );
    let (response, t) = ui
        .allocate_ui(canvas_size, |ui| {
            maze_canvas_input_ui(ui, maze, canvas, true)
        })
        .inner;
    // Drawn on the CPU into one texture, again only when the front, the selection or the view
    // changed ([`RasterLayer`]): a software renderer pays for every trajectory segment in
    // every frame otherwise.
    let key = content_key((
        view.revision,
        selected,
        std::ptr::from_ref(maze) as usize,
        t.origin_px().map(f32::to_bits),
        t.scale(1.0).to_bits(),
        ui.visuals().dark_mode,
    ));
    raster.paint(ui, response.rect, key, || {
        let mut fronts = view.all_fronts();
        // Best last so it is drawn on top; colour by rank so the best stand out.
        fronts.sort_by(|a, b| a.score.f1.total_cmp(&b.score.f1));
        let n = fronts.len().max(1);
        let layers: Vec<TrajectoryLayer<'_>> = fronts
            .iter()
            .enumerate()
            .map(|(k, c)| {
                let rank = k as f32 / n as f32;
                let is_sel = selected == Some(c.key);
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
                    // The three best a little wider; the rest are hairlines, which the
                    // CPU draws fast (`raster::HAIRLINE_MAX_PX`).
                    width: if is_sel {
                        3.0
                    } else if k + 3 >= n {
                        2.0
                    } else {
                        1.0
                    },
                }
            })
            .collect();
        let mut shapes = maze_shapes(maze, &t);
        shapes.extend(trajectory_shapes(&t, &layers));
        shapes
    });
    if let Some(sample) = sample {
        sample_strip_ui(ui, &sample);
    }
    Some(t)
}

/// The height of the strip of generated training mazes under the trajectory view, points.
const SAMPLE_STRIP_H: f32 = 74.0;
/// The strip's caption line and the room its scroll bar takes, points.
const SAMPLE_CAPTION_H: f32 = 22.0;
/// The smallest side of a maze's thumbnail, points.
const MIN_THUMBNAIL_SIDE: f32 = 24.0;
/// The range of widths to heights a thumbnail is drawn at (a very long maze is squeezed).
const THUMBNAIL_ASPECT: (f64, f64) = (0.5, 3.0);
/// The trajectory view's least height when the strip is shown, points.
const MIN_CANVAS_H: f32 = 120.0;

/// The generated training mazes the latest generation was evaluated in, as small pictures
/// (hover one for its name and its shortest way to the emitter).
fn sample_strip_ui(ui: &mut egui::Ui, sample: &CurrentSample) {
    ui.add(
        egui::Label::new(
            egui::RichText::new(format!(
                "run {} generation {}: also trained in {} generated mazes",
                sample.run,
                sample.generation,
                sample.mazes.len()
            ))
            .small(),
        )
        .truncate(),
    )
    .on_hover_text(
        "Domain randomisation: besides the named evolution mazes, every genome of this \
         generation was evaluated in these, drawn from the run's seed; a new sample is drawn \
         every few generations ([evolution.generated] resample_every).",
    );
    egui::ScrollArea::horizontal()
        .id_salt("sample-strip")
        .auto_shrink(false)
        .show(ui, |ui| {
            ui.horizontal(|ui| {
                let side = (SAMPLE_STRIP_H - SAMPLE_CAPTION_H).max(MIN_THUMBNAIL_SIDE);
                for m in sample.mazes.iter() {
                    let aspect = (m.maze.arena.width_m / m.maze.arena.height_m.max(0.01))
                        .clamp(THUMBNAIL_ASPECT.0, THUMBNAIL_ASPECT.1)
                        as f32;
                    maze_thumbnail_ui(ui, &m.maze, egui::vec2(side * aspect, side))
                        .on_hover_text(format!("{}: {}", m.stem, m.maze.description));
                }
            });
        });
}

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

fn metrics_ui(ui: &mut egui::Ui, view: &ExperimentView, show_fps: &mut bool, fps: f32) {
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
    ui.columns(metrics.len(), |cols| {
        for (col, metric) in cols.iter_mut().zip(metrics) {
            let title = metric.title();
            // Small plots: tick labels closer together than egui_plot's defaults (60 px on x,
            // 20 px on y), or a plot a few lines high shows no numbers at all.
            room_for_y_title(col, |col| {
                Plot::new(format!("metric-{title}"))
                    .show_background(false)
                    .height(height)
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

fn robustness_ui(ui: &mut egui::Ui, view: &ExperimentView) {
    heading_ui(ui, "Robustness (the paper's Table 3)");
    let Some(r) = &view.robustness else {
        ui.add(
            egui::Label::new(
                "After the last run, every front controller is tested in each test maze.",
            )
            .wrap(),
        );
        return;
    };
    egui::ScrollArea::both()
        .id_salt("robustness-scroll")
        .auto_shrink(false)
        .show(ui, |ui| {
            robustness_table_ui(ui, "robustness", &r.per_maze, true);
        });
}

/// The trials column's header and what it counts.
const TRIALS_HEADER: (&str, &str) = (
    "trials",
    "every front controller's trials in this maze, together (controllers × trials each)",
);

/// The header of a robustness table's second budget, and its hover text.
const EXTENDED_HEADER: (&str, &str) = (
    "within 3× %",
    "Success within three times the maze's time limit, from the same trials run on: \
     slow-but-right controllers show here. The limit that counts stays the maze's own.",
);

/// A per-maze robustness table: success within the limit and within 3× the limit, the mean
/// time of the successes, and (with `paper`) the paper's Table 3 beside it.
pub fn robustness_table_ui(ui: &mut egui::Ui, id: &str, per_maze: &[MazeSummary], paper: bool) {
    let mut headers = vec![
        "maze",
        "success %",
        EXTENDED_HEADER.0,
        "mean time s",
        TRIALS_HEADER.0,
    ];
    if paper {
        headers.extend(["paper %", "paper s"]);
    }
    egui::Grid::new(id)
        .striped(true)
        .num_columns(headers.len())
        .show(ui, |ui| {
            for h in &headers {
                let r = ui.strong(*h);
                if *h == EXTENDED_HEADER.0 {
                    r.on_hover_text(EXTENDED_HEADER.1);
                } else if *h == TRIALS_HEADER.0 {
                    r.on_hover_text(TRIALS_HEADER.1);
                }
            }
            ui.end_row();
            for m in per_maze {
                ui.label(paper::display_name(&m.maze));
                // A maze whose trials never ran (an evaluation stopped early) has no rate.
                let rate = |v: f64| {
                    if m.trials == 0 {
                        "–".to_owned()
                    } else {
                        format!("{v:.1}")
                    }
                };
                ui.label(rate(m.success_rate));
                ui.label(rate(m.extended_success_rate))
                    .on_hover_text(format!("within {:.0} s", m.extended_limit_secs));
                ui.label(m.mean_time_secs.map_or("–".into(), |t| format!("{t:.1}")));
                ui.label(m.trials.to_string());
                if paper {
                    let row = paper::environment(&m.maze);
                    ui.label(row.map_or("–".into(), |p| format!("{:.2}", p.success_pct)));
                    ui.label(row.map_or("–".into(), |p| format!("{:.2}", p.mean_time_secs)));
                }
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
    heading_ui(ui, "Front controllers");
    let mut fronts = view.all_fronts();
    fronts.sort_by(|a, b| {
        a.key
            .run
            .cmp(&b.key.run)
            .then(a.score.hidden_neurons.cmp(&b.score.hidden_neurons))
    });
    egui::ScrollArea::vertical()
        .id_salt("front-list")
        .auto_shrink(false)
        // A bar that comes and goes as the front grows and shrinks animates over frames.
        .scroll_bar_visibility(egui::scroll_area::ScrollBarVisibility::AlwaysVisible)
        .show(ui, |ui| {
            if fronts.is_empty() {
                ui.weak("None yet: start an experiment or load a results folder.");
            }
            for c in &fronts {
                let text = format!(
                    "run {} · id {} · {} hidden · F1 {:.1}{}",
                    c.key.run,
                    c.key.id,
                    c.score.hidden_neurons,
                    c.score.f1,
                    c.validation.map_or_else(String::new, |v| format!(
                        " · validation {:.0} %",
                        v.success_pct
                    ))
                );
                // Ids by place in the list: a new front reuses them, and egui draws a widget
                // it has not seen before twice (an extra frame, and CPU, per generation).
                if ui.selectable_label(selected == Some(c.key), text).clicked() {
                    out.push(Command::Select(c.key));
                }
            }
        });
}

/// The hover text at a plotted point: every controller there (front, population, reference).
pub fn hover_text(labels: &[([f64; 2], String)], position: [f64; 2]) -> String {
    let at: Vec<&str> = labels
        .iter()
        .filter(|(p, _)| *p == position)
        .map(|(_, l)| l.as_str())
        .collect();
    match at.as_slice() {
        [] => format!("{} hidden, F1 {:.1}", position[0], position[1]),
        [one] => (*one).to_owned(),
        many => {
            let shown = many.iter().take(3).copied().collect::<Vec<_>>().join("\n");
            if many.len() > 3 {
                format!("{shown}\n… and {} more here", many.len() - 3)
            } else {
                shown
            }
        }
    }
}

/// How many runs' colours a key's dots show at most.
const KEY_RUN_DOTS: usize = 3;

/// The colours of the first [`KEY_RUN_DOTS`] runs (fewer when the experiment has fewer).
fn key_run_colors(view: &ExperimentView, alpha: u8) -> [Option<Color32>; KEY_RUN_DOTS] {
    let runs = view
        .plan
        .map_or(view.runs.len(), |p| p.runs.max(view.runs.len()));
    std::array::from_fn(|i| {
        (i < runs.max(1)).then(|| {
            let [r, g, b] = run_color(i);
            Color32::from_rgba_unmultiplied(r, g, b, alpha)
        })
    })
}

/// A mark of the Pareto plot's key.
#[derive(Clone, Copy)]
enum KeyMark {
    /// Filled dots of this radius side by side, one in each colour given (the first runs'
    /// colours: each run's points are drawn in its own).
    Dots(f32, [Option<Color32>; KEY_RUN_DOTS]),
    /// A filled square: a run's colour.
    Swatch,
    /// A hollow diamond.
    Diamond,
    /// A hollow square.
    Square,
    /// A hollow circle.
    Ring,
}

/// A key of marks and names on wrapped rows; a mark and its name wrap together.
fn key_ui(ui: &mut egui::Ui, entries: &[(KeyMark, Color32, String)]) {
    ui.horizontal_wrapped(|ui| {
        ui.spacing_mut().item_spacing.x = 6.0;
        for (mark, color, name) in entries {
            let galley = egui::WidgetText::from(egui::RichText::new(name).small()).into_galley(
                ui,
                Some(egui::TextWrapMode::Extend),
                f32::INFINITY,
                egui::TextStyle::Small,
            );
            // Known before it is placed, the entry's size lets the row wrap before it.
            let mark_w = mark_width(*mark);
            let size = egui::vec2(mark_w + 3.0 + galley.size().x, MARK.max(galley.size().y));
            let (rect, response) = ui.allocate_exact_size(size, egui::Sense::hover());
            response.widget_info(|| {
                egui::WidgetInfo::labeled(egui::accesskit::Role::Label, true, name)
            });
            let c = egui::pos2(rect.left() + mark_w / 2.0, rect.center().y);
            paint_mark(ui.painter(), *mark, *color, c);
            ui.painter().galley(
                egui::pos2(
                    rect.left() + mark_w + 3.0,
                    rect.center().y - galley.size().y / 2.0,
                ),
                galley,
                ui.visuals().text_color(),
            );
        }
    });
}

/// A key mark's height, and the width of every mark but a row of dots.
const MARK: f32 = 14.0;

/// The distance between the centres of a key's dots, in their radii.
const DOT_SPACING_RADII: f32 = 2.4;

fn mark_width(mark: KeyMark) -> f32 {
    match mark {
        KeyMark::Dots(radius, colors) => {
            let n = colors.iter().flatten().count().max(1) as f32;
            MARK.max(2.0 * radius + (n - 1.0) * DOT_SPACING_RADII * radius)
        }
        _ => MARK,
    }
}

/// Paints `mark` centred on `c`; `color` is the mark's, unless the mark carries its own.
fn paint_mark(p: &egui::Painter, mark: KeyMark, color: Color32, c: egui::Pos2) {
    let stroke = egui::Stroke::new(1.5, color);
    match mark {
        KeyMark::Dots(radius, colors) => {
            let shown: Vec<Color32> = colors.iter().flatten().copied().collect();
            let step = DOT_SPACING_RADII * radius;
            let first = c.x - step * (shown.len().max(1) - 1) as f32 / 2.0;
            for (i, dot) in shown.iter().enumerate() {
                p.circle_filled(egui::pos2(first + step * i as f32, c.y), radius, *dot);
            }
        }
        KeyMark::Swatch => {
            p.rect_filled(
                egui::Rect::from_center_size(c, egui::vec2(10.0, 10.0)),
                2.0,
                color,
            );
        }
        KeyMark::Diamond => {
            let d = 5.5;
            p.add(egui::Shape::closed_line(
                vec![
                    c + egui::vec2(0.0, -d),
                    c + egui::vec2(d, 0.0),
                    c + egui::vec2(0.0, d),
                    c + egui::vec2(-d, 0.0),
                ],
                stroke,
            ));
        }
        KeyMark::Square => {
            p.rect_stroke(
                egui::Rect::from_center_size(c, egui::vec2(9.0, 9.0)),
                0.0,
                stroke,
                egui::StrokeKind::Middle,
            );
        }
        KeyMark::Ring => {
            p.circle_stroke(c, 5.5, stroke);
        }
    }
}

/// The Pareto plot's points of a run's front and of its population (radius in points, and
/// the population's opacity), in the plot and its key alike.
const FRONT_POINT_RADIUS: f32 = 4.5;
const POPULATION_POINT_RADIUS: f32 = 2.0;
const POPULATION_ALPHA: u8 = 90;

/// The Pareto plot's grid steps along F2 (neurons), and how far apart its numbers must be
/// to be drawn (points; faint below the range's end).
const F2_GRID_STEPS: [f64; 3] = [1.0, 5.0, 10.0];
const F2_LABEL_SPACING_PX: std::ops::RangeInclusive<f32> = 22.0..=34.0;

/// Names shared by every run's items.
const POPULATION: &str = "population members";
const RUN_FRONTS: &str = "runs' fronts";
const GLOBAL_FRONT: &str = "global front";
const SELECTED: &str = "selected";

fn pareto_ui(
    ui: &mut egui::Ui,
    view: &ExperimentView,
    selected: Option<(ControllerKey, Score)>,
    reference: Option<&ReferenceFront>,
    out: &mut Vec<Command>,
) -> egui_plot::PlotTransform {
    let mut labels = view.point_labels();
    if let Some(r) = reference {
        labels.extend(r.front.iter().map(|c| {
            (
                plot_point(&c.score),
                format!(
                    "{} of the reference {}\nF1 {:.2}, {} hidden",
                    c.key, r.label, c.score.f1, c.score.hidden_neurons
                ),
            )
        }));
    }
    let lookup = &labels;
    let ink = ui.visuals().strong_text_color();
    let grey = Color32::from_rgb(150, 150, 150);
    // The key sits above the plot, where it covers no data.
    // Once the runs' fronts have been chosen on the validation mazes, they (and the global
    // front merged from them) are drawn at their evolved F1 but were chosen on success.
    let validated = crate::experiment::validation::all_validated(
        &view
            .runs
            .values()
            .flat_map(|r| r.front())
            .collect::<Vec<_>>(),
    );
    let fronts_label = if validated {
        format!("{RUN_FRONTS} (chosen on validation success)")
    } else {
        RUN_FRONTS.to_owned()
    };
    let mut key = vec![
        (
            KeyMark::Dots(FRONT_POINT_RADIUS, key_run_colors(view, 255)),
            ink,
            fronts_label,
        ),
        (
            KeyMark::Dots(
                POPULATION_POINT_RADIUS,
                key_run_colors(view, POPULATION_ALPHA),
            ),
            ink,
            POPULATION.to_owned(),
        ),
        (
            KeyMark::Diamond,
            ink,
            if validated {
                format!("{GLOBAL_FRONT} (merged on validation success)")
            } else {
                GLOBAL_FRONT.to_owned()
            },
        ),
    ];
    if let Some(r) = reference {
        key.push((KeyMark::Square, grey, format!("reference: {}", r.label)));
    }
    if selected.is_some() {
        key.push((KeyMark::Ring, palette::SELECTED, SELECTED.to_owned()));
    }
    key_ui(ui, &key);
    let plot = Plot::new("pareto")
        .show_background(false)
        // Wide enough for every F1's digits: the plot does not move when they grow.
        .y_axis_min_width(Y_AXIS_MIN_W)
        // F2 counts neurons: a line at each, numbered at each where there is room, else at
        // each fifth (egui_plot's default numbers only 0 and 10 of the 16).
        .x_grid_spacer(egui_plot::uniform_grid_spacer(|_| F2_GRID_STEPS))
        .custom_x_axes(vec![
            AxisHints::new_x()
                .label("hidden neurons (F2, minimised)")
                .label_spacing(F2_LABEL_SPACING_PX),
        ])
        .y_axis_label("F1 (homing fitness, maximised)")
        .include_x(0.0)
        .include_x(15.0)
        .include_y(0.0)
        .label_formatter(move |pos| match pos {
            egui_plot::HoverPosition::NearDataPoint { position, .. } => {
                Some(hover_text(lookup, [position.x, position.y]))
            }
            egui_plot::HoverPosition::Elsewhere { .. } => None,
        });
    let global = view.global_front();
    let response = room_for_y_title(ui, |ui| {
        let plot = plot
            .width(ui.available_width())
            .height(ui.available_height().max(80.0));
        plot.show(ui, |plot_ui| {
            for (&run, r) in &view.runs {
                let [cr, cg, cb] = run_color(run);
                let pop: Vec<[f64; 2]> = r
                    .population()
                    .iter()
                    .map(|i| plot_point(&i.score))
                    .collect();
                if !pop.is_empty() {
                    plot_ui.points(
                        Points::new(POPULATION, PlotPoints::from(pop))
                            .radius(POPULATION_POINT_RADIUS)
                            .color(Color32::from_rgba_unmultiplied(
                                cr,
                                cg,
                                cb,
                                POPULATION_ALPHA,
                            )),
                    );
                }
            }
            for (&run, r) in &view.runs {
                let [cr, cg, cb] = run_color(run);
                let points: Vec<[f64; 2]> =
                    r.front().iter().map(|c| plot_point(&c.score)).collect();
                plot_ui.points(
                    Points::new(RUN_FRONTS, PlotPoints::from(points))
                        .radius(FRONT_POINT_RADIUS)
                        .color(Color32::from_rgb(cr, cg, cb))
                        .filled(true),
                );
            }
            if !global.is_empty() {
                let mut g: Vec<[f64; 2]> = global.iter().map(|c| plot_point(&c.score)).collect();
                g.sort_by(|a, b| a[0].total_cmp(&b[0]));
                // A staircase in (F2, F1) only when the front was merged on F1.
                if !validated {
                    plot_ui.line(
                        Line::new(GLOBAL_FRONT, PlotPoints::from(g.clone()))
                            .color(ink)
                            .style(egui_plot::LineStyle::dashed_dense()),
                    );
                }
                plot_ui.points(
                    Points::new(GLOBAL_FRONT, PlotPoints::from(g))
                        .radius(7.0)
                        .shape(MarkerShape::Diamond)
                        .filled(false)
                        .color(ink),
                );
            }
            if let Some(r) = reference {
                let name = format!("reference: {}", r.label);
                let mut g: Vec<[f64; 2]> = r.front.iter().map(|c| plot_point(&c.score)).collect();
                g.sort_by(|a, b| a[0].total_cmp(&b[0]));
                plot_ui.line(
                    Line::new(name.as_str(), PlotPoints::from(g.clone()))
                        .color(grey)
                        .style(egui_plot::LineStyle::dotted_dense()),
                );
                plot_ui.points(
                    Points::new(name.as_str(), PlotPoints::from(g))
                        .radius(6.0)
                        .shape(MarkerShape::Square)
                        .filled(false)
                        .color(grey),
                );
            }
            if let Some((_, score)) = selected {
                plot_ui.points(
                    Points::new(SELECTED, PlotPoints::from(vec![plot_point(&score)]))
                        .radius(9.0)
                        .shape(MarkerShape::Circle)
                        .filled(false)
                        .color(palette::SELECTED),
                );
            }
        })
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
    response.transform
}
