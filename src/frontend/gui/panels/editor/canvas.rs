//! The editor's canvas: the maze with its grid, its problems where they are, the selection's handles, and the presses and drags that edit it.

use egui::{Color32, Pos2, Stroke};

use crate::frontend::gui::canvas::{maze_canvas_ui, palette};
use crate::frontend::gui::controller::editor::EditorController;
use crate::model::maze::Obstacle;
use crate::model::robot::KheperaGeometry;

use super::EditorPanel;
use super::geometry::{
    Drag, GRID_M, HEADING_ARROW_M, MIN_SIDE_M, Selection, Tool, apply_drag, handles_m, hit, rotate,
    snap_m,
};

impl EditorPanel {
    /// The maze drawn with its grid, its problems and the selection's handles; presses and
    /// drags on it select, move, resize, rotate and draw out obstacles.
    pub(super) fn canvas_ui(&mut self, doc: &mut EditorController, ui: &mut egui::Ui) {
        let maze = doc.maze.clone();
        let (response, t) = maze_canvas_ui(ui, &maze, &mut self.canvas, false);
        self.last_transform = Some(t);
        let painter = ui.painter_at(response.rect);
        if self.snap {
            let (w, h) = (maze.arena.width_m, maze.arena.height_m);
            let faint = Stroke::new(0.5, Color32::from_black_alpha(25));
            let mut x = 0.0;
            while x <= w + 1e-9 {
                painter.line_segment([t.apply([x, 0.0]), t.apply([x, h])], faint);
                x += GRID_M;
            }
            let mut y = 0.0;
            while y <= h + 1e-9 {
                painter.line_segment([t.apply([0.0, y]), t.apply([w, y])], faint);
                y += GRID_M;
            }
        }
        // Problems where they are: obstacles the robot overlaps, things outside.
        let r = KheperaGeometry::default().body_radius_m;
        for (i, o) in maze.obstacles.iter().enumerate() {
            if o.distance_to_m(maze.robot_start.position_m) < r {
                let pts: Vec<Pos2> = o.corners_m().iter().map(|c| t.apply(*c)).collect();
                painter.add(egui::Shape::closed_line(
                    pts,
                    Stroke::new(3.0, Color32::RED),
                ));
                painter.text(
                    t.apply(o.center_m),
                    egui::Align2::CENTER_CENTER,
                    format!("obstacles[{i}] overlaps the robot"),
                    egui::FontId::proportional(11.0),
                    Color32::RED,
                );
            }
        }
        if !doc.problems().is_empty() {
            painter.circle_stroke(
                t.apply(maze.robot_start.position_m),
                t.scale(r) + 4.0,
                Stroke::new(2.0, Color32::RED),
            );
        }
        let s = maze.robot_start;
        let hd = s.heading_deg.to_radians();
        let tip = [
            s.position_m[0] + HEADING_ARROW_M * hd.cos(),
            s.position_m[1] + HEADING_ARROW_M * hd.sin(),
        ];
        painter.circle(
            t.apply(tip),
            5.0,
            Color32::from_rgb(40, 40, 160),
            Stroke::new(1.0, Color32::WHITE),
        );
        if let Some(sel) = self.selection {
            match sel {
                Selection::Obstacle(i) => {
                    if let Some(o) = maze.obstacles.get(i) {
                        let (corners, rot) = handles_m(o);
                        let pts: Vec<Pos2> = corners.iter().map(|c| t.apply(*c)).collect();
                        painter.add(egui::Shape::closed_line(
                            pts.clone(),
                            Stroke::new(2.0, palette::SELECTED),
                        ));
                        for p in pts {
                            painter.rect_filled(
                                egui::Rect::from_center_size(p, egui::vec2(8.0, 8.0)),
                                1.0,
                                palette::SELECTED,
                            );
                        }
                        let top = rotate([0.0, o.size_m[1] / 2.0], o.rotation_deg);
                        painter.line_segment(
                            [
                                t.apply([o.center_m[0] + top[0], o.center_m[1] + top[1]]),
                                t.apply(rot),
                            ],
                            Stroke::new(1.5, palette::SELECTED),
                        );
                        painter.circle_filled(t.apply(rot), 5.0, palette::SELECTED);
                    }
                }
                Selection::Emitter => {
                    painter.circle_stroke(
                        t.apply(maze.emitter.position_m),
                        9.0,
                        Stroke::new(2.0, palette::SELECTED),
                    );
                }
                Selection::Start => {
                    painter.circle_stroke(
                        t.apply(s.position_m),
                        t.scale(r) + 3.0,
                        Stroke::new(2.0, palette::SELECTED),
                    );
                }
            }
        }
        if response.drag_started_by(egui::PointerButton::Primary)
            && let Some(pos) = ui
                .input(|i| i.pointer.press_origin())
                .or_else(|| response.interact_pointer_pos())
        {
            let p_m = t.invert(pos);
            if let Some((sel, drag)) = hit(&doc.maze, self.selection, &t, pos) {
                doc.checkpoint();
                self.selection = Some(sel);
                self.drag = Some((sel, drag));
            } else if self.tool == Tool::AddObstacle {
                let anchor_m = [snap_m(p_m[0], self.snap), snap_m(p_m[1], self.snap)];
                self.add_obstacle(
                    doc,
                    Obstacle {
                        center_m: anchor_m,
                        size_m: [MIN_SIDE_M, MIN_SIDE_M],
                        rotation_deg: 0.0,
                    },
                );
                let i = doc.maze.obstacles.len() - 1;
                self.drag = Some((Selection::Obstacle(i), Drag::Create { anchor_m }));
            } else {
                self.selection = None;
            }
        }
        if let Some((sel, drag)) = self.drag
            && let Some(pos) = response
                .interact_pointer_pos()
                .or_else(|| ui.input(|i| i.pointer.latest_pos()))
            && response.dragged_by(egui::PointerButton::Primary)
        {
            apply_drag(&mut doc.maze, sel, drag, t.invert(pos), self.snap);
        }
        if response.drag_stopped() {
            if let (Some((sel, drag)), Some(pos)) =
                (self.drag, ui.input(|i| i.pointer.latest_pos()))
            {
                apply_drag(&mut doc.maze, sel, drag, t.invert(pos), self.snap);
            }
            self.drag = None;
        }
        if response.clicked()
            && let Some(pos) = response.interact_pointer_pos()
        {
            self.selection = hit(&doc.maze, self.selection, &t, pos).map(|(s, _)| s);
        }
    }
}
