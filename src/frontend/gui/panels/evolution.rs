//! The evolution tab: the front's trajectories in the maze and the generated-maze strip under them, the Pareto plot, the history plots, the front's controllers and the robustness table, each in the place the layout gives it.

use egui::Color32;

use crate::experiment::records::{ControllerKey, Score};
use crate::frontend::gui::canvas::{
    CANVAS_HINT, CanvasView, ScreenFromMaze, TrajectoryLayer, maze_canvas_input_ui, maze_shapes,
    maze_thumbnail_ui, palette, trajectory_shapes,
};
use crate::frontend::gui::command::{Command, EvolutionCommand};
use crate::frontend::gui::controller::evolution::ExportNote;
use crate::frontend::gui::layout::{EvolutionLayout, Lower, in_rect};
use crate::frontend::gui::raster::{RasterLayer, content_key};
use crate::frontend::gui::settings::{LowerView, MazeView};
use crate::frontend::gui::view::{CurrentSample, ExperimentView};
use crate::model::maze::Maze;
use crate::output::export::{ExportError, ExportFormat};

use super::archive::{ArchiveDrawn, ArchivePanel, ArchiveShown, archive_ui};
use super::heading_ui;
use super::history::metrics_ui;
use super::pareto::pareto_ui;
use super::robustness::robustness_ui;
use crate::frontend::gui::view::ReferenceFront;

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
    /// The archive view, with what the descriptor's plane is, when the experiment keeps an
    /// archive (MAP-Elites, MOME): it shares the maze's place with the trajectories.
    pub archive: Option<(
        &'a mut ArchivePanel,
        crate::experiment::config::DescriptorPlane,
    )>,
    /// Which of the two that place shows.
    pub maze_view: &'a mut MazeView,
    /// The folder the selected controller is exported to.
    pub export_path: &'a mut String,
    /// What the last export wrote, or why it failed.
    pub export_note: Option<&'a ExportNote>,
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
    /// Where the archive view drew, if it did.
    pub archive: Option<ArchiveDrawn>,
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
        archive,
        maze_view,
        export_path,
        export_note,
    } = panel;
    let export = Export {
        path: export_path,
        note: export_note,
    };
    let rect = ui.available_rect_before_wrap();
    ui.allocate_rect(rect, egui::Sense::hover());
    let layout = EvolutionLayout::new(rect);
    let selected_key = selected.map(|s| s.0);
    let (maze_t, archive_drawn) = in_rect(ui, layout.maze, |ui| {
        let Some((archive_panel, plane)) = archive else {
            let t = trajectories_ui(ui, view, maze, canvas, raster, selected_key, true);
            return (t, None);
        };
        ui.horizontal(|ui| {
            ui.selectable_value(maze_view, MazeView::Archive, heading_text("Archive"))
                .on_hover_text("the quality-diversity archive: its cells over the descriptor");
            ui.selectable_value(
                maze_view,
                MazeView::Trajectories,
                heading_text("Front trajectories"),
            )
            .on_hover_text(CANVAS_HINT);
        });
        match maze_view {
            MazeView::Archive => {
                let shown = ArchiveShown {
                    view,
                    maze,
                    plane,
                    selected: selected_key,
                };
                (None, archive_ui(ui, archive_panel, &shown, out))
            }
            MazeView::Trajectories => (
                trajectories_ui(ui, view, maze, canvas, raster, selected_key, false),
                None,
            ),
        }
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
                front_list_ui(ui, view, selected.map(|s| s.0), export, out);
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
                LowerView::Controllers => {
                    front_list_ui(ui, view, selected.map(|s| s.0), export, out);
                }
                LowerView::Robustness => robustness_ui(ui, view),
            });
        }
    }
    EvolutionDrawn {
        layout,
        maze: maze_t,
        pareto: Some(pareto_t),
        archive: archive_drawn,
    }
}

/// A heading's text, for a switch that stands as the view's heading.
fn heading_text(text: &str) -> egui::RichText {
    egui::RichText::new(text).heading()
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
    heading: bool,
) -> Option<ScreenFromMaze> {
    if heading {
        if view.trajectories_replayed {
            heading_ui(ui, "Front trajectories (replayed)")
                .on_hover_text(format!("{REPLAYED_NOTE}. {CANVAS_HINT}"));
        } else {
            heading_ui(ui, "Front trajectories").on_hover_text(CANVAS_HINT);
        }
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

/// The export row's folder and the note of what it last wrote.
struct Export<'a> {
    path: &'a mut String,
    note: Option<&'a ExportNote>,
}

/// The labels of the export buttons, by format.
pub const EXPORT_C_LABEL: &str = "Export C";
/// See [`EXPORT_C_LABEL`].
pub const EXPORT_ONNX_LABEL: &str = "Export ONNX";

/// The selected controller's export to C or ONNX, into the folder typed; `refused`: why
/// this experiment's controllers cannot be exported at all (Kheperax's policies), said on
/// the disabled buttons and under them.
fn export_ui(
    ui: &mut egui::Ui,
    selected: Option<ControllerKey>,
    refused: Option<&str>,
    export: Export<'_>,
    out: &mut Vec<Command>,
) {
    ui.horizontal(|ui| {
        let l = ui.label("export to").id;
        ui.add(
            egui::TextEdit::singleline(export.path)
                .hint_text("a folder")
                .desired_width((ui.available_width() - 190.0).clamp(60.0, 260.0)),
        )
        .labelled_by(l)
        .on_hover_text(
            "the folder the selected controller's network is written to, as rf-homing export \
             --out writes it (created if needed; files already there are not written over \
             unasked)",
        );
        let why_not = refused.unwrap_or(
            "select a controller first: click it in the Pareto plot, this list or the archive",
        );
        for (label, format) in [
            (EXPORT_C_LABEL, ExportFormat::C),
            (EXPORT_ONNX_LABEL, ExportFormat::Onnx),
        ] {
            if ui
                .add_enabled(
                    selected.is_some() && refused.is_none(),
                    egui::Button::new(label),
                )
                .on_hover_text(match format {
                    ExportFormat::C => {
                        "a C99 .c and .h with a step(inputs, state, outputs) function"
                    }
                    ExportFormat::Onnx => {
                        "an ONNX model, the recurrent state an explicit input and output"
                    }
                })
                .on_disabled_hover_text(why_not)
                .clicked()
            {
                out.push(Command::Evolution(EvolutionCommand::Export {
                    format,
                    overwrite: false,
                }));
            }
        }
    });
    let small = |text: &str| egui::RichText::new(text).small();
    if let Some(why) = refused {
        // Not an error of the user's: the experiment's kind, said once, in full.
        ui.add(egui::Label::new(small(why).weak()).wrap());
    } else if let Some(n) = export.note {
        if n.failed {
            ui.add(egui::Label::new(small(&n.text).color(ui.visuals().error_fg_color)).wrap());
        } else {
            // The files written: long paths, one line (the whole on hover).
            ui.add(egui::Label::new(small(&n.text).weak()).truncate())
                .on_hover_text(&n.text);
        }
    }
}

fn front_list_ui(
    ui: &mut egui::Ui,
    view: &ExperimentView,
    selected: Option<ControllerKey>,
    export: Export<'_>,
    out: &mut Vec<Command>,
) {
    heading_ui(ui, "Front controllers");
    let mut fronts = view.all_fronts();
    // One experiment, one task: Kheperax's policies drive Kheperax's robot, not a Khepera.
    let refused = fronts
        .iter()
        .any(|c| c.network.kind().is_kheperax())
        .then(|| ExportError::KheperaxPolicy.to_string());
    export_ui(ui, selected, refused.as_deref(), export, out);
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
                // Kheperax's fitness (minus the squared wheel moves) lies near 0.
                let fitness = if c.network.kind().is_kheperax() {
                    format!("fitness {:.4}", c.score.f1)
                } else {
                    format!("F1 {:.1}", c.score.f1)
                };
                let text = format!(
                    "run {} · id {} · {} hidden · {fitness}{}",
                    c.key.run,
                    c.key.id,
                    c.score.hidden_neurons,
                    c.validation.map_or_else(String::new, |v| format!(
                        " · validation {:.0} %",
                        v.success_pct
                    ))
                );
                // Ids by place in the list: a new front reuses them, and egui draws a widget
                // it has not seen before twice (an extra frame, and CPU, per generation).
                if ui.selectable_label(selected == Some(c.key), text).clicked() {
                    out.push(Command::select(c.key));
                }
            }
        });
}
