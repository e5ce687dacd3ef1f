//! The maze canvas: walls, obstacles, the emitter and its range, the start pose, trajectories and the robot with its IR rays, with pan (drag) and zoom (scroll), shared by the viewer and the editor.

use egui::{Color32, Pos2, Rect, Sense, Shape, Stroke, Vec2, pos2, vec2};

use crate::model::maze::Maze;
use crate::model::robot::{IrTable, KheperaGeometry, NUM_IR_SENSORS, khepera_ir_mounts};
use crate::model::sim::{Observation, Pose2};

/// Pan and zoom of one canvas, kept between frames.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CanvasView {
    /// Zoom factor over "fit the arena".
    pub zoom: f32,
    /// Pan in screen pixels.
    pub pan_px: [f32; 2],
}

impl Default for CanvasView {
    fn default() -> Self {
        Self {
            zoom: 1.0,
            pan_px: [0.0, 0.0],
        }
    }
}

/// The transform between the maze frame (metres, y up) and the screen (pixels, y down).
#[derive(Clone, Copy, Debug)]
pub struct ScreenFromMaze {
    origin: Pos2,
    px_per_m: f32,
}

impl ScreenFromMaze {
    /// The transform that fits the whole arena of `maze` in `rect`, centred.
    pub fn fit(maze: &Maze, rect: Rect) -> Self {
        let w = maze.arena.width_m.max(0.01) as f32;
        let h = maze.arena.height_m.max(0.01) as f32;
        let px_per_m = (rect.width() / w).min(rect.height() / h);
        let c = rect.center();
        Self {
            origin: pos2(c.x - w * px_per_m / 2.0, c.y + h * px_per_m / 2.0),
            px_per_m,
        }
    }

    /// A maze point on screen.
    pub fn apply(&self, p_m: [f64; 2]) -> Pos2 {
        pos2(
            self.origin.x + p_m[0] as f32 * self.px_per_m,
            self.origin.y - p_m[1] as f32 * self.px_per_m,
        )
    }

    /// A screen point in the maze frame.
    pub fn invert(&self, p: Pos2) -> [f64; 2] {
        [
            f64::from((p.x - self.origin.x) / self.px_per_m),
            f64::from((self.origin.y - p.y) / self.px_per_m),
        ]
    }

    /// Metres to pixels.
    pub fn scale(&self, m: f64) -> f32 {
        m as f32 * self.px_per_m
    }

    /// Where the maze's origin is on screen, points.
    pub fn origin_px(&self) -> [f32; 2] {
        [self.origin.x, self.origin.y]
    }
}

/// A trajectory to draw.
pub struct TrajectoryLayer<'a> {
    /// The poses.
    pub poses: &'a [Pose2],
    /// Its colour.
    pub color: Color32,
    /// Line width, pixels.
    pub width: f32,
}

/// The robot to draw.
pub struct RobotLayer {
    /// Its pose.
    pub pose: Pose2,
    /// Its sensors' readings, for the rays.
    pub observation: Option<Observation>,
}

/// Colours.
pub mod palette {
    use egui::Color32;
    /// Walls.
    pub const WALL: Color32 = Color32::from_rgb(70, 70, 70);
    /// Obstacles.
    pub const OBSTACLE: Color32 = Color32::from_rgb(150, 105, 70);
    /// The emitter.
    pub const EMITTER: Color32 = Color32::from_rgb(215, 45, 45);
    /// The robot.
    pub const ROBOT: Color32 = Color32::from_rgb(40, 90, 200);
    /// The floor.
    pub const FLOOR: Color32 = Color32::from_rgb(246, 244, 238);
    /// Selection.
    pub const SELECTED: Color32 = Color32::from_rgb(255, 170, 0);
}

/// How to move a maze view, for hover texts.
pub const CANVAS_HINT: &str = "Drag to pan, scroll to zoom, double-click to fit the maze again.";

/// Allocates the canvas and handles pan and zoom (a double-click fits the maze again), drawing
/// nothing; returns the response and the transform.
pub fn maze_canvas_input_ui(
    ui: &mut egui::Ui,
    maze: &Maze,
    view: &mut CanvasView,
    pan_with_primary: bool,
) -> (egui::Response, ScreenFromMaze) {
    let size = ui.available_size().max(vec2(200.0, 200.0));
    let (rect, response) = ui.allocate_exact_size(size, Sense::click_and_drag());
    if response.double_clicked() {
        *view = CanvasView::default();
    }
    let pan_button = if pan_with_primary {
        response.dragged_by(egui::PointerButton::Primary)
    } else {
        false
    } || response.dragged_by(egui::PointerButton::Secondary)
        || response.dragged_by(egui::PointerButton::Middle);
    if pan_button {
        view.pan_px[0] += response.drag_delta().x;
        view.pan_px[1] += response.drag_delta().y;
    }
    let margin = 0.06;
    let w = maze.arena.width_m.max(0.01) as f32;
    let h = maze.arena.height_m.max(0.01) as f32;
    let fit = ((rect.width() * (1.0 - margin)) / w).min((rect.height() * (1.0 - margin)) / h);
    if let Some(hover) = response.hover_pos() {
        let scroll = ui.input(|i| i.smooth_scroll_delta.y);
        if scroll != 0.0 {
            let old = view.zoom;
            view.zoom = (view.zoom * (1.0 + scroll * 0.002)).clamp(0.2, 20.0);
            // Keep the point under the cursor fixed.
            let centre = rect.center() + Vec2::from(view.pan_px);
            let k = view.zoom / old;
            let new_centre = hover + (centre - hover) * k;
            let d = new_centre - centre;
            view.pan_px[0] += d.x;
            view.pan_px[1] += d.y;
        }
    }
    let px_per_m = fit * view.zoom;
    let centre = rect.center() + Vec2::from(view.pan_px);
    let origin = pos2(centre.x - w * px_per_m / 2.0, centre.y + h * px_per_m / 2.0);
    (response, ScreenFromMaze { origin, px_per_m })
}

/// A small picture of a maze, fitted in `size` (no pan, no zoom; hover and click only).
pub fn maze_thumbnail_ui(ui: &mut egui::Ui, maze: &Maze, size: Vec2) -> egui::Response {
    let (rect, response) = ui.allocate_exact_size(size, Sense::click());
    let t = ScreenFromMaze::fit(maze, rect.shrink(2.0));
    ui.painter_at(rect).extend(maze_shapes(maze, &t));
    response
}

/// Allocates the canvas, handles pan and zoom (a double-click fits the maze again), draws the
/// maze; returns the response and the transform, for layers and editing on top.
pub fn maze_canvas_ui(
    ui: &mut egui::Ui,
    maze: &Maze,
    view: &mut CanvasView,
    pan_with_primary: bool,
) -> (egui::Response, ScreenFromMaze) {
    let (response, t) = maze_canvas_input_ui(ui, maze, view, pan_with_primary);
    ui.painter_at(response.rect).extend(maze_shapes(maze, &t));
    (response, t)
}

/// The line segments of an arrow, as egui's `Painter::arrow` draws it.
fn arrow_shapes(origin: Pos2, vec: Vec2, stroke: Stroke) -> [Shape; 3] {
    let rot = egui::emath::Rot2::from_angle(std::f32::consts::TAU / 10.0);
    let tip_length = vec.length() * 0.25;
    let tip = origin + vec;
    let dir = vec.normalized();
    [
        Shape::line_segment([origin, tip], stroke),
        Shape::line_segment([tip, tip - tip_length * (rot * dir)], stroke),
        Shape::line_segment([tip, tip - tip_length * (rot.inverse() * dir)], stroke),
    ]
}

/// Segments of the emitter's range circle as drawn (enough for a smooth circle at any zoom a
/// maze view allows).
const RANGE_SEGMENTS: usize = 96;

/// The emitter's range, a circle of `radius_px` about `centre`, cut to the arena's rectangle
/// (the signal is heard beyond a wall, but there is no floor there to hear it on): the disc
/// filled, the arc stroked only where it lies inside.
pub fn range_shapes(
    centre: Pos2,
    radius_px: f32,
    arena: Rect,
    fill: Color32,
    stroke: Stroke,
) -> Vec<Shape> {
    let points: Vec<Pos2> = (0..RANGE_SEGMENTS)
        .map(|i| {
            let a = std::f32::consts::TAU * i as f32 / RANGE_SEGMENTS as f32;
            centre + radius_px * Vec2::angled(a)
        })
        .collect();
    // Clamping a circle's points to a rectangle around its centre traces their intersection.
    let clamped: Vec<Pos2> = points
        .iter()
        .map(|p| p.clamp(arena.min, arena.max))
        .collect();
    let mut shapes = vec![Shape::convex_polygon(clamped, fill, Stroke::NONE)];
    let inside: Vec<bool> = points.iter().map(|p| arena.contains(*p)).collect();
    if inside.iter().all(|i| *i) {
        shapes.push(Shape::closed_line(points, stroke));
        return shapes;
    }
    // The arcs inside, each from the first point inside after one outside.
    let n = points.len();
    let Some(first_out) = inside.iter().position(|i| !i) else {
        return shapes;
    };
    let mut arc: Vec<Pos2> = Vec::new();
    for k in 1..=n {
        let i = (first_out + k) % n;
        if inside[i] {
            arc.push(points[i]);
        } else if arc.len() >= 2 {
            shapes.push(Shape::line(std::mem::take(&mut arc), stroke));
        } else {
            arc.clear();
        }
    }
    if arc.len() >= 2 {
        shapes.push(Shape::line(arc, stroke));
    }
    shapes
}

/// The maze on screen: floor, walls, obstacles, the emitter and its range, the start pose.
pub fn maze_shapes(maze: &Maze, t: &ScreenFromMaze) -> Vec<Shape> {
    // No background of its own beyond the floor: every pixel filled costs time on a software
    // rasteriser, and the panel's colour frames the arena well enough.
    let arena = Rect::from_two_pos(
        t.apply([0.0, 0.0]),
        t.apply([maze.arena.width_m, maze.arena.height_m]),
    );
    let mut shapes = vec![
        Shape::rect_filled(arena, 0.0, palette::FLOOR),
        Shape::rect_stroke(
            arena,
            0.0,
            Stroke::new(3.0, palette::WALL),
            egui::StrokeKind::Outside,
        ),
    ];
    for o in &maze.obstacles {
        let pts: Vec<Pos2> = o.corners_m().iter().map(|c| t.apply(*c)).collect();
        shapes.push(Shape::convex_polygon(
            pts,
            palette::OBSTACLE,
            Stroke::new(1.0, Color32::from_rgb(90, 60, 40)),
        ));
    }
    for w in &maze.walls {
        shapes.push(Shape::line_segment(
            [t.apply(w.from_m), t.apply(w.to_m)],
            Stroke::new(2.0, palette::WALL),
        ));
    }
    let e = maze.emitter;
    let ec = t.apply(e.position_m);
    shapes.extend(range_shapes(
        ec,
        t.scale(e.range_m),
        arena,
        Color32::from_rgba_unmultiplied(215, 45, 45, 28),
        Stroke::new(1.5, palette::EMITTER),
    ));
    shapes.push(Shape::circle_filled(ec, 5.0, palette::EMITTER));
    let s = maze.robot_start;
    let sp = t.apply(s.position_m);
    let hd = s.heading_deg.to_radians();
    let tip = t.apply([
        s.position_m[0] + 0.07 * hd.cos(),
        s.position_m[1] + 0.07 * hd.sin(),
    ]);
    let start = Color32::from_rgb(40, 40, 160);
    shapes.push(Shape::circle_stroke(
        sp,
        t.scale(KheperaGeometry::default().body_radius_m),
        Stroke::new(1.5, start),
    ));
    shapes.extend(arrow_shapes(sp, tip - sp, Stroke::new(2.0, start)));
    shapes
}

/// Trajectories on screen, each a polyline without its invisible segments ([`decimate_px`]).
pub fn trajectory_shapes(t: &ScreenFromMaze, layers: &[TrajectoryLayer<'_>]) -> Vec<Shape> {
    layers
        .iter()
        .filter(|l| l.poses.len() >= 2)
        .map(|l| {
            let pts = decimate_px(l.poses.iter().map(|p| t.apply([p.x_m, p.y_m])));
            Shape::line(pts, Stroke::new(l.width, l.color))
        })
        .collect()
}

/// Draws trajectories.
pub fn draw_trajectories(
    painter: &egui::Painter,
    t: &ScreenFromMaze,
    layers: &[TrajectoryLayer<'_>],
) {
    painter.extend(trajectory_shapes(t, layers));
}

/// Screen points closer than this to the last one drawn are skipped: invisible at this size,
/// and each segment costs triangles (software rasterisers pay per triangle as well as per pixel).
pub const MIN_SEGMENT_PX: f32 = 2.0;

/// A polyline with every point within [`MIN_SEGMENT_PX`] of the previous kept one dropped;
/// the first and the last point are always kept.
pub fn decimate_px(points: impl IntoIterator<Item = Pos2>) -> Vec<Pos2> {
    let mut out: Vec<Pos2> = Vec::new();
    let mut last_skipped = None;
    for p in points {
        match out.last() {
            Some(q) if q.distance(p) < MIN_SEGMENT_PX => last_skipped = Some(p),
            _ => {
                out.push(p);
                last_skipped = None;
            }
        }
    }
    out.extend(last_skipped);
    out
}

/// Draws the robot: body, heading and its eight IR rays (each as long as what it sees).
pub fn draw_robot(painter: &egui::Painter, t: &ScreenFromMaze, robot: &RobotLayer) {
    let g = KheperaGeometry::default();
    let table = IrTable::default();
    let p = robot.pose;
    let (s, c) = p.heading_rad.sin_cos();
    let centre = t.apply([p.x_m, p.y_m]);
    for (i, m) in khepera_ir_mounts().iter().enumerate().take(NUM_IR_SENSORS) {
        let [fx, ly] = m.position_in_robot_m;
        let origin = [p.x_m + c * fx - s * ly, p.y_m + s * fx + c * ly];
        let a = p.heading_rad + m.angle_rad;
        let reading = robot.observation.map_or(0.0, |o| o.ir_norm[i]);
        let length = if reading > 0.0 {
            table.range_m * (1.0 - reading)
        } else {
            table.range_m
        };
        let end = [origin[0] + length * a.cos(), origin[1] + length * a.sin()];
        let color = if reading > 0.0 {
            Color32::from_rgb(230, 60, 30)
        } else {
            Color32::from_rgba_unmultiplied(230, 150, 30, 110)
        };
        painter.line_segment([t.apply(origin), t.apply(end)], Stroke::new(1.5, color));
    }
    painter.circle(
        centre,
        t.scale(g.body_radius_m),
        palette::ROBOT,
        Stroke::new(1.0, Color32::BLACK),
    );
    let nose = t.apply([p.x_m + g.body_radius_m * c, p.y_m + g.body_radius_m * s]);
    painter.line_segment([centre, nose], Stroke::new(2.5, Color32::WHITE));
}
