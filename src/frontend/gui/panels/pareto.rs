//! The Pareto plot and its key: the population, each run's front, the global front, a reference front and the selection in (hidden neurons, F1); hover a point for the controllers there, click one to select it.

use egui::Color32;
use egui_plot::{AxisHints, Line, MarkerShape, Plot, PlotPoints, Points};

use crate::experiment::records::{ControllerKey, Score};
use crate::frontend::gui::canvas::palette;
use crate::frontend::gui::command::Command;
use crate::frontend::gui::layout::room_for_y_title;
use crate::frontend::gui::view::{ExperimentView, ReferenceFront};
use crate::output::style::run_color;

use super::plot_key::{KeyMark, Y_AXIS_MIN_W, key_run_colors, key_ui, nice_grid, tick_label};

/// A click selects the nearest front point within this many pixels.
const SELECT_RADIUS_PX: f32 = 14.0;
/// A score's point in the Pareto plot: (hidden neurons, F1).
fn plot_point(score: &Score) -> [f64; 2] {
    [score.hidden_neurons as f64, score.f1]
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

/// The Pareto plot's y and x axis titles: the homing task's F1 and F2, or, for Kheperax's
/// policies, Kheperax's fitness and the hidden neurons switched on.
pub fn axis_titles(view: &ExperimentView) -> (&'static str, &'static str) {
    if view.is_kheperax() {
        (
            "Kheperax fitness (maximised)",
            "hidden neurons switched on (minimised)",
        )
    } else {
        (
            "F1 (homing fitness, maximised)",
            "hidden neurons (F2, minimised)",
        )
    }
}

pub(super) fn pareto_ui(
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
    let (y_title, x_title) = axis_titles(view);
    let plot = Plot::new("pareto")
        .show_background(false)
        // Wide enough for every F1's digits: the plot does not move when they grow.
        .y_axis_min_width(Y_AXIS_MIN_W)
        // F2 counts neurons: a line at each, numbered at each where there is room, else at
        // each fifth (egui_plot's default numbers only 0 and 10 of the 16).
        .x_grid_spacer(egui_plot::uniform_grid_spacer(|_| F2_GRID_STEPS))
        .y_grid_spacer(nice_grid(0.0))
        .y_axis_formatter(tick_label)
        .custom_x_axes(vec![
            AxisHints::new_x()
                .label(x_title)
                .label_spacing(F2_LABEL_SPACING_PX),
        ])
        .y_axis_label(y_title)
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
            out.push(Command::select(key));
        }
    }
    response.transform
}
