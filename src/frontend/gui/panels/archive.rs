//! The evolution tab's archive view (MAP-Elites, MOME): the cells over the descriptor plane — laid on the maze's picture for a positional descriptor — coloured by their value under a colour key; hovering a cell lists its elites, clicking one selects (and so replays) it, and the cell's elites stay listed under the picture to pick another.

use egui::{Color32, Pos2, Rect, Sense, Shape, Stroke, pos2, vec2};

use crate::experiment::archive::ArchiveSnapshot;
use crate::experiment::config::DescriptorPlane;
use crate::experiment::config::{descriptor_position_m, position_descriptor};
use crate::experiment::records::ControllerKey;
use crate::frontend::gui::archive::{
    ArchiveLayer, OVER_MAZE_ALPHA, cell_at, cell_color, tessellation_of, value_range,
};
use crate::frontend::gui::canvas::{
    CanvasView, ScreenFromMaze, maze_canvas_input_ui, maze_shapes, palette,
};
use crate::frontend::gui::command::Command;
use crate::frontend::gui::view::ExperimentView;
use crate::model::maze::Maze;
use crate::output::style::value_color;

/// The colour key's row under the picture, points.
const KEY_H: f32 = 20.0;
/// The row of the pinned cell's elites under the key, points.
const ELITES_H: f32 = 24.0;
/// The picture's least height, points.
const MIN_PICTURE_H: f32 = 80.0;
/// Room left of and under a plane of shares for its axis names, points.
const AXIS_ROOM_PX: f32 = 18.0;
/// How near an elite's mark a pointer must be to hover it, in a projection, points.
const PROJECTED_HOVER_PX: f32 = 8.0;

/// What the archive view keeps between frames: the run shown, the cell whose elites are
/// listed, its pan and zoom over the maze, and the picture's texture.
#[derive(Debug, Default)]
pub struct ArchivePanel {
    /// The run whose archive is shown (the last one with an archive, when `None` or gone).
    pub run: Option<usize>,
    /// The cell clicked last, with its run: its elites are listed under the picture.
    pub pinned: Option<(usize, usize)>,
    /// Pan and zoom over the maze.
    pub canvas: CanvasView,
    /// The cells' picture.
    pub layer: ArchiveLayer,
}

/// What the archive view is lent for one frame.
pub struct ArchiveShown<'a> {
    /// The experiment's state.
    pub view: &'a ExperimentView,
    /// The first evolution maze (the plane of a positional descriptor).
    pub maze: Option<&'a Maze>,
    /// What the descriptor's first two coordinates are.
    pub plane: DescriptorPlane,
    /// The selected controller.
    pub selected: Option<ControllerKey>,
}

/// Where the archive view drew this frame (tests aim the pointer with it).
#[derive(Clone, Copy, Debug)]
pub struct ArchiveDrawn {
    /// The run shown.
    pub run: usize,
    /// The descriptor plane's square `[0, 1]²` on screen (its first coordinate rightwards,
    /// its second upwards).
    pub plane_rect: Rect,
    /// The maze's transform, when the archive lies on the maze.
    pub maze: Option<ScreenFromMaze>,
    /// The descriptor has more than two dimensions: its elites are drawn by their first two.
    pub projected: bool,
}

impl ArchiveDrawn {
    /// A point of the descriptor plane on screen.
    pub fn to_screen(&self, d: [f64; 2]) -> Pos2 {
        let r = self.plane_rect;
        pos2(
            r.left() + d[0] as f32 * r.width(),
            r.bottom() - d[1] as f32 * r.height(),
        )
    }

    /// A point of the screen on the descriptor plane.
    pub fn to_plane(&self, p: Pos2) -> [f64; 2] {
        let r = self.plane_rect;
        [
            f64::from((p.x - r.left()) / r.width().max(1e-6)),
            f64::from((r.bottom() - p.y) / r.height().max(1e-6)),
        ]
    }
}

/// What a cell's value is, for the key.
pub fn value_name(archive: &ArchiveSnapshot) -> &'static str {
    if archive.metrics().moqd_score.is_some() {
        "front hypervolume"
    } else if archive.kind.is_kheperax() {
        "best fitness"
    } else {
        "best F1"
    }
}

/// One elite as the lists name it: its id, its objectives.
pub fn elite_text(archive: &ArchiveSnapshot, k: usize) -> String {
    let (Some(id), Some(s)) = (archive.ids.get(k), archive.scores.get(k)) else {
        return String::new();
    };
    if archive.kind.is_kheperax() {
        format!(
            "id {id} · fitness {:.4} · {} hidden",
            s.f1, s.hidden_neurons
        )
    } else {
        format!("id {id} · F1 {:.1} · {} hidden", s.f1, s.hidden_neurons)
    }
}

/// The elites of a cell, best first (by the first objective).
pub fn cell_elites(archive: &ArchiveSnapshot, cell: usize) -> Vec<usize> {
    let mut elites = archive.in_cell(cell);
    elites.sort_by(|&a, &b| {
        let f = |k: usize| archive.scores.get(k).map_or(f64::NEG_INFINITY, |s| s.f1);
        f(b).total_cmp(&f(a))
    });
    elites
}

/// The view; `None` when no run has an archive yet.
pub fn archive_ui(
    ui: &mut egui::Ui,
    panel: &mut ArchivePanel,
    shown: &ArchiveShown<'_>,
    out: &mut Vec<Command>,
) -> Option<ArchiveDrawn> {
    let runs = shown.view.archive_runs();
    let Some(&last) = runs.last() else {
        ui.add(
            egui::Label::new(
                "No archive yet: it appears with the first generation of MAP-Elites or MOME.",
            )
            .wrap(),
        );
        return None;
    };
    let run = panel.run.filter(|r| runs.contains(r)).unwrap_or(last);
    let archive = shown.view.archive_of(run)?.clone();
    let m = archive.metrics();
    ui.horizontal(|ui| {
        if runs.len() > 1 {
            let mut chosen = run;
            egui::ComboBox::from_id_salt("archive-run")
                .selected_text(format!("run {run}"))
                .width(64.0)
                .show_ui(ui, |ui| {
                    for r in &runs {
                        ui.selectable_value(&mut chosen, *r, format!("run {r}"));
                    }
                });
            if chosen != run {
                panel.run = Some(chosen);
            }
        }
        let moqd = m
            .moqd_score
            .map_or_else(String::new, |s| format!(" · MOQD-score {s:.3}"));
        ui.add(
            egui::Label::new(
                egui::RichText::new(format!(
                    "generation {} · {} elites · coverage {:.1} % · QD-score {:.2}{moqd}",
                    archive.generation,
                    archive.len(),
                    m.coverage_pct,
                    m.qd_score
                ))
                .small(),
            )
            .truncate(),
        )
        .on_hover_text(format!(
            "{} of {} cells filled; QD-score: the filled cells' values plus {} each",
            m.filled_cells, m.cells, m.qd_offset
        ));
    });
    let dims = archive.report.descriptors.first().map_or(2, Vec::len);
    let projected = dims != 2;
    let picture_h = (ui.available_height() - KEY_H - ELITES_H).max(MIN_PICTURE_H);
    let size = vec2(ui.available_width(), picture_h);
    let drawn = ui
        .allocate_ui(size, |ui| {
            plane_ui(ui, panel, shown, &archive, run, projected, out)
        })
        .inner;
    key_ui(ui, &archive);
    pinned_ui(ui, panel, &archive, run, shown.selected, out);
    Some(drawn)
}

/// The plane with the cells on it, hover and click.
fn plane_ui(
    ui: &mut egui::Ui,
    panel: &mut ArchivePanel,
    shown: &ArchiveShown<'_>,
    archive: &std::sync::Arc<ArchiveSnapshot>,
    run: usize,
    projected: bool,
    out: &mut Vec<Command>,
) -> ArchiveDrawn {
    let (response, plane_rect, maze_t) = match (shown.plane, shown.maze) {
        (DescriptorPlane::MazePosition, Some(maze)) => {
            let (response, t) = maze_canvas_input_ui(ui, maze, &mut panel.canvas, true);
            let arena = [maze.arena.width_m, maze.arena.height_m];
            let rect = Rect::from_two_pos(
                t.apply(descriptor_position_m([0.0, 0.0], arena)),
                t.apply(descriptor_position_m([1.0, 1.0], arena)),
            );
            ui.painter_at(response.rect).extend(maze_shapes(maze, &t));
            (response, rect, Some(t))
        }
        (plane, _) => {
            let avail = ui.available_size().max(vec2(120.0, 120.0));
            let (rect, response) = ui.allocate_exact_size(avail, Sense::click());
            let side = (rect.width() - AXIS_ROOM_PX)
                .min(rect.height() - AXIS_ROOM_PX)
                .max(40.0);
            let square = Rect::from_min_size(
                pos2(
                    rect.center().x - side / 2.0 + AXIS_ROOM_PX / 2.0,
                    rect.top() + 2.0,
                ),
                vec2(side, side),
            );
            let painter = ui.painter_at(rect);
            painter.rect_filled(square, 0.0, palette::FLOOR);
            painter.rect_stroke(
                square,
                0.0,
                Stroke::new(1.0, Color32::GRAY),
                egui::StrokeKind::Outside,
            );
            let (x, y) = match plane {
                DescriptorPlane::Shares { x, y } => (x, y),
                DescriptorPlane::MazePosition => ("x (share of the arena)", "y"),
            };
            let font = egui::FontId::proportional(11.0);
            let text = ui.visuals().text_color();
            // (The default fonts have no arrows: the axes are named in words, x under the
            // square from 0 on the left to 1 on the right, y inside its top left corner.)
            painter.text(
                pos2(square.center().x, square.bottom() + 2.0),
                egui::Align2::CENTER_TOP,
                format!("x: {x}, 0 to 1"),
                font.clone(),
                text,
            );
            painter.text(
                pos2(square.left() + 3.0, square.top() + 2.0),
                egui::Align2::LEFT_TOP,
                format!("y: {y}, 0 to 1 upwards"),
                font,
                Color32::from_gray(90),
            );
            (response, square, None)
        }
    };
    let drawn = ArchiveDrawn {
        run,
        plane_rect,
        maze: maze_t,
        projected,
    };
    let painter = ui.painter_at(response.rect);
    let range = value_range(archive).unwrap_or((0.0, 1.0));
    if projected {
        for (k, d) in archive.report.descriptors.iter().enumerate() {
            let (Some(&x), Some(&y)) = (d.first(), d.get(1)) else {
                continue;
            };
            let v = archive
                .report
                .member_cells
                .get(k)
                .and_then(|&c| archive.report.cell_values.get(c).copied().flatten());
            if let Some(v) = v {
                painter.circle_filled(drawn.to_screen([x, y]), 2.5, cell_color(range, v, 255));
            }
        }
    } else {
        let alpha = if maze_t.is_some() {
            OVER_MAZE_ALPHA
        } else {
            255
        };
        if let Some(t) = panel.layer.texture(ui.ctx(), archive, alpha) {
            painter.image(
                t.id(),
                plane_rect,
                Rect::from_min_max(pos2(0.0, 0.0), pos2(1.0, 1.0)),
                Color32::WHITE,
            );
        }
        if let (Some(maze), Some(t)) = (shown.maze, maze_t) {
            // The walls over the cells, so that the maze reads through them.
            for w in &maze.walls {
                painter.line_segment(
                    [t.apply(w.from_m), t.apply(w.to_m)],
                    Stroke::new(2.0, palette::WALL),
                );
            }
            for o in &maze.obstacles {
                let pts: Vec<Pos2> = o.corners_m().iter().map(|c| t.apply(*c)).collect();
                painter.add(Shape::closed_line(pts, Stroke::new(1.0, palette::WALL)));
            }
        }
    }
    // The selected controller, where it lies, if it is one of this archive's elites.
    if let Some(k) = shown
        .selected
        .filter(|s| s.run == run)
        .and_then(|s| archive.ids.iter().position(|&id| id == s.id))
        && let Some(d) = archive.report.descriptors.get(k)
        && let (Some(&x), Some(&y)) = (d.first(), d.get(1))
    {
        let p = drawn.to_screen([x, y]);
        painter.circle_stroke(p, 6.0, Stroke::new(2.5, palette::SELECTED));
        painter.circle_stroke(p, 7.5, Stroke::new(1.0, Color32::BLACK));
    }
    let hovered = response
        .hover_pos()
        .and_then(|p| cell_under(&drawn, shown.maze, archive, p));
    if let Some(cell) = hovered {
        outline_cell(&painter, &drawn, archive, cell);
        let elites = cell_elites(archive, cell);
        let mut text = format!(
            "cell {cell}: {} — click to select and replay the best",
            match elites.len() {
                0 => "empty".to_owned(),
                1 => "1 elite".to_owned(),
                n => format!("{n} elites"),
            }
        );
        for &k in &elites {
            text.push('\n');
            text.push_str(&elite_text(archive, k));
        }
        response.clone().on_hover_text_at_pointer(text);
    }
    if response.clicked()
        && let Some(cell) = response
            .interact_pointer_pos()
            .and_then(|p| cell_under(&drawn, shown.maze, archive, p))
    {
        panel.pinned = Some((run, cell));
        if let Some(&best) = cell_elites(archive, cell).first()
            && let Some(&id) = archive.ids.get(best)
        {
            out.push(Command::select(ControllerKey { run, id }));
        }
    }
    drawn
}

/// The cell under a point of the screen: by the descriptor there (a positional one through
/// the maze's arena), or, in a projection, the cell of the nearest elite's mark.
fn cell_under(
    drawn: &ArchiveDrawn,
    maze: Option<&Maze>,
    archive: &ArchiveSnapshot,
    p: Pos2,
) -> Option<usize> {
    if drawn.projected {
        let (k, dist) = archive
            .report
            .descriptors
            .iter()
            .enumerate()
            .filter_map(|(k, d)| {
                let q = drawn.to_screen([*d.first()?, *d.get(1)?]);
                Some((k, q.distance(p)))
            })
            .min_by(|a, b| a.1.total_cmp(&b.1))?;
        return (dist <= PROJECTED_HOVER_PX)
            .then(|| archive.report.member_cells.get(k).copied())
            .flatten();
    }
    let d = match (drawn.maze, maze) {
        (Some(t), Some(maze)) => {
            position_descriptor(t.invert(p), [maze.arena.width_m, maze.arena.height_m])
        }
        _ => drawn.to_plane(p),
    };
    cell_at(
        &tessellation_of(archive),
        archive.report.cell_values.len(),
        d,
    )
}

/// A hovered cell's outline: its grid bin, or a ring at its CVT centroid.
fn outline_cell(
    painter: &egui::Painter,
    drawn: &ArchiveDrawn,
    archive: &ArchiveSnapshot,
    cell: usize,
) {
    let stroke = Stroke::new(1.5, Color32::BLACK);
    match &archive.report.grid_bins {
        Some(bins) if bins.len() == 2 && !drawn.projected => {
            let (bx, by) = (bins[0].max(1), bins[1].max(1));
            let (i, j) = (cell % bx, cell / bx);
            let a = drawn.to_screen([i as f64 / bx as f64, j as f64 / by as f64]);
            let b = drawn.to_screen([(i + 1) as f64 / bx as f64, (j + 1) as f64 / by as f64]);
            painter.rect_stroke(
                Rect::from_two_pos(a, b),
                0.0,
                stroke,
                egui::StrokeKind::Middle,
            );
        }
        _ => {
            if let Some(c) = archive.report.centres.get(cell)
                && let (Some(&x), Some(&y)) = (c.first(), c.get(1))
            {
                painter.circle_stroke(drawn.to_screen([x, y]), 5.0, stroke);
            }
        }
    }
}

/// The colour key: what a cell's colour says, from the lowest value to the highest.
fn key_ui(ui: &mut egui::Ui, archive: &ArchiveSnapshot) {
    let (rect, _) = ui.allocate_exact_size(vec2(ui.available_width(), KEY_H), Sense::hover());
    let painter = ui.painter_at(rect);
    let font = egui::FontId::proportional(11.0);
    let text = ui.visuals().text_color();
    let Some((lo, hi)) = value_range(archive) else {
        painter.text(
            rect.left_center(),
            egui::Align2::LEFT_CENTER,
            "every cell is empty",
            font,
            text,
        );
        return;
    };
    let name = painter.text(
        rect.left_center(),
        egui::Align2::LEFT_CENTER,
        format!("{}:", value_name(archive)),
        font.clone(),
        text,
    );
    let digits = if archive.kind.is_kheperax() { 4 } else { 2 };
    let low = painter.text(
        pos2(name.right() + 6.0, rect.center().y),
        egui::Align2::LEFT_CENTER,
        format!("{lo:.digits$}"),
        font.clone(),
        text,
    );
    let high = painter.text(
        rect.right_center(),
        egui::Align2::RIGHT_CENTER,
        format!("{hi:.digits$}"),
        font,
        text,
    );
    let bar = Rect::from_min_max(
        pos2(low.right() + 6.0, rect.center().y - 5.0),
        pos2(high.left() - 6.0, rect.center().y + 5.0),
    );
    if bar.width() < 8.0 {
        return;
    }
    const STEPS: usize = 32;
    for s in 0..STEPS {
        let [r, g, b] = value_color((s as f64 + 0.5) / STEPS as f64);
        let x0 = bar.left() + bar.width() * s as f32 / STEPS as f32;
        let x1 = bar.left() + bar.width() * (s + 1) as f32 / STEPS as f32;
        painter.rect_filled(
            Rect::from_min_max(pos2(x0, bar.top()), pos2(x1 + 0.5, bar.bottom())),
            0.0,
            Color32::from_rgb(r, g, b),
        );
    }
}

/// The pinned cell's elites, each a button that selects (and replays) it.
fn pinned_ui(
    ui: &mut egui::Ui,
    panel: &ArchivePanel,
    archive: &ArchiveSnapshot,
    run: usize,
    selected: Option<ControllerKey>,
    out: &mut Vec<Command>,
) {
    let cell = panel.pinned.filter(|(r, _)| *r == run).map(|(_, c)| c);
    egui::ScrollArea::horizontal()
        .id_salt("archive-elites")
        .max_height(ELITES_H)
        .auto_shrink(false)
        .show(ui, |ui| {
            ui.horizontal(|ui| {
                let Some(cell) = cell else {
                    ui.weak("Hover a cell for its elites; click it to select and replay its best.");
                    return;
                };
                let elites = cell_elites(archive, cell);
                ui.label(format!("cell {cell}:"));
                if elites.is_empty() {
                    ui.weak("empty");
                }
                for k in elites {
                    let Some(&id) = archive.ids.get(k) else {
                        continue;
                    };
                    let key = ControllerKey { run, id };
                    if ui
                        .selectable_label(selected == Some(key), elite_text(archive, k))
                        .on_hover_text("select it and replay it in the Replay tab")
                        .clicked()
                    {
                        out.push(Command::select(key));
                    }
                }
            });
        });
}
