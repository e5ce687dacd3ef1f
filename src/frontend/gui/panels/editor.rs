//! The maze editor panel: new, open, save; obstacles added by dragging, moved, resized and rotated with handles; the emitter and the start pose dragged into place; undo and redo; live validation; try the maze at once.

use egui::{Color32, Key, Modifiers, Pos2, Stroke};

use crate::model::maze::{
    Arena, Emitter, Maze, Obstacle, PAPER_EMITTER_RANGE_M, PAPER_TIME_LIMIT_SECS,
    PAPER_WALL_HEIGHT_M, StartPose, bounds,
};
use crate::model::robot::KheperaGeometry;

use crate::frontend::gui::canvas::{CanvasView, ScreenFromMaze, maze_canvas_ui, palette};
use crate::frontend::gui::command::{Command, EditorCommand};
use crate::frontend::gui::fields::{FieldNotes, bounded};
use crate::frontend::gui::layout::side_width;

/// The replay-maze name that means "the maze open in the editor".
pub const EDITOR_MAZE: &str = "(editor)";
/// Grid cells per metre when snapping.
pub const GRID_CELLS_PER_M: f64 = 20.0;
/// Grid spacing when snapping, metres.
pub const GRID_M: f64 = 1.0 / GRID_CELLS_PER_M;
/// Saved lengths are rounded to this many decimals of a metre (a micrometre), angles to as
/// many of a degree: far below anything the simulation resolves, and the file reads `0.7`, not
/// `0.7000000000000001`.
pub const SAVED_DECIMALS: i32 = 6;
/// How close (pixels) the pointer must be to grab a handle.
const HANDLE_PX: f32 = 9.0;
/// Smallest obstacle side, metres.
const MIN_SIDE_M: f64 = 0.02;
/// Distance of the rotation handle beyond an obstacle's top edge, metres.
const ROTATE_HANDLE_M: f64 = 0.05;
/// Length of the start pose's heading arrow, metres.
const HEADING_ARROW_M: f64 = 0.09;

/// What is selected.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Selection {
    /// An obstacle, by index.
    Obstacle(usize),
    /// The emitter.
    Emitter,
    /// The robot's start.
    Start,
}

/// The canvas tool.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Tool {
    /// Select, move, resize, rotate.
    Select,
    /// Drag out a new obstacle.
    AddObstacle,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Drag {
    Move {
        grab_offset_m: [f64; 2],
    },
    Resize {
        fixed_corner_m: [f64; 2],
        corner_sign: [f64; 2],
    },
    Rotate,
    Heading,
    Create {
        anchor_m: [f64; 2],
    },
}

#[derive(Clone, Debug, PartialEq)]
enum Pending {
    New,
    Open,
    SaveInvalid,
}

/// The editor's state.
pub struct MazeEditor {
    /// The maze being edited.
    pub maze: Maze,
    /// Its file.
    pub path: String,
    /// The maze as last opened, saved or started: what "unsaved changes" compares against.
    saved: Maze,
    /// Where that came from: the file (none for a new maze), and the maze's name and
    /// description then (a maze saved under another name takes that name unless it was
    /// renamed meanwhile).
    origin: Origin,
    /// Selection.
    pub selection: Option<Selection>,
    /// Tool.
    pub tool: Tool,
    /// Snap to the grid.
    pub snap: bool,
    /// The last error (a bad file, a failed save, a maze that cannot be driven in).
    pub error: Option<String>,
    /// A field changed what was typed into it.
    pub note: Option<String>,
    /// Status line.
    pub status: String,
    /// The canvas transform of the last frame (tests use it to aim the pointer).
    pub last_transform: Option<ScreenFromMaze>,
    /// New-maze size, metres.
    pub new_size_m: [f64; 2],
    undo: Vec<Maze>,
    redo: Vec<Maze>,
    /// The maze as last validated and what was found (the reachability check walks a grid, so
    /// it runs when the maze changes, not every frame).
    validation: std::cell::RefCell<Option<(Maze, Vec<String>)>>,
    drag: Option<(Selection, Drag)>,
    pending: Option<Pending>,
    canvas: CanvasView,
}

/// Where the maze being edited came from.
#[derive(Clone, Debug, Default, PartialEq)]
struct Origin {
    /// The file it was opened from or last saved to (`None`: a new maze).
    path: Option<String>,
    /// Its name then.
    name: String,
    /// Its description then.
    description: String,
}

impl Origin {
    fn of(path: Option<String>, maze: &Maze) -> Self {
        Self {
            path,
            name: maze.name.clone(),
            description: maze.description.clone(),
        }
    }
}

/// Rounds every length and angle of a maze to [`SAVED_DECIMALS`] decimals.
pub fn tidy(maze: &mut Maze) {
    let k = 10f64.powi(SAVED_DECIMALS);
    let r = |v: &mut f64| {
        if v.is_finite() {
            *v = (*v * k).round() / k;
        }
    };
    r(&mut maze.arena.width_m);
    r(&mut maze.arena.height_m);
    r(&mut maze.arena.wall_height_m);
    for o in &mut maze.obstacles {
        o.center_m.iter_mut().for_each(r);
        o.size_m.iter_mut().for_each(r);
        r(&mut o.rotation_deg);
    }
    maze.emitter.position_m.iter_mut().for_each(r);
    r(&mut maze.emitter.range_m);
    maze.robot_start.position_m.iter_mut().for_each(r);
    r(&mut maze.robot_start.heading_deg);
    r(&mut maze.time_limit_secs);
}

fn blank_maze(width_m: f64, height_m: f64) -> Maze {
    Maze {
        name: "my-maze".to_owned(),
        description: "Authored in the rf-homing maze editor.".to_owned(),
        arena: Arena {
            width_m,
            height_m,
            wall_height_m: PAPER_WALL_HEIGHT_M,
        },
        obstacles: Vec::new(),
        walls: Vec::new(),
        emitter: Emitter {
            position_m: [width_m * 0.15, height_m * 0.85],
            range_m: PAPER_EMITTER_RANGE_M,
        },
        robot_start: StartPose {
            position_m: [width_m * 0.85, height_m * 0.15],
            heading_deg: 90.0,
        },
        time_limit_secs: PAPER_TIME_LIMIT_SECS,
        shortest_way_m: None,
        frame_origin_m: None,
    }
}

/// The nearest grid line when snapping: a whole number of cells divided by the cells per
/// metre, which is the double nearest the true value (`14 / 20` is `0.7`; `14 × 0.05` is not).
fn snap_m(v: f64, on: bool) -> f64 {
    if on {
        (v * GRID_CELLS_PER_M).round() / GRID_CELLS_PER_M
    } else {
        v
    }
}

fn rotate(v: [f64; 2], deg: f64) -> [f64; 2] {
    let (s, c) = deg.to_radians().sin_cos();
    [c * v[0] - s * v[1], s * v[0] + c * v[1]]
}

fn handles_m(o: &Obstacle) -> ([[f64; 2]; 4], [f64; 2]) {
    let rot = rotate([0.0, o.size_m[1] / 2.0 + ROTATE_HANDLE_M], o.rotation_deg);
    (
        o.corners_m(),
        [o.center_m[0] + rot[0], o.center_m[1] + rot[1]],
    )
}

impl MazeEditor {
    /// An editor with a blank 1 m arena, to be saved at `path`.
    pub fn new(path: String) -> Self {
        let maze = blank_maze(1.0, 1.0);
        Self {
            saved: maze.clone(),
            origin: Origin::of(None, &maze),
            maze,
            path,
            selection: None,
            tool: Tool::Select,
            snap: true,
            error: None,
            note: None,
            status: String::new(),
            last_transform: None,
            new_size_m: [1.0, 1.0],
            undo: Vec::new(),
            redo: Vec::new(),
            validation: std::cell::RefCell::new(None),
            drag: None,
            pending: None,
            canvas: CanvasView::default(),
        }
    }

    /// Whether the maze differs from the one last opened, saved or started (undoing back to
    /// it leaves nothing unsaved).
    pub fn is_dirty(&self) -> bool {
        self.maze != self.saved
    }

    /// Records the state before an edit.
    fn checkpoint(&mut self) {
        self.undo.push(self.maze.clone());
        self.redo.clear();
    }

    /// Undoes the last edit.
    pub fn undo(&mut self) {
        if let Some(prev) = self.undo.pop() {
            self.redo.push(std::mem::replace(&mut self.maze, prev));
            self.fix_selection();
        }
    }

    /// Redoes the last undone edit.
    pub fn redo(&mut self) {
        if let Some(next) = self.redo.pop() {
            self.undo.push(std::mem::replace(&mut self.maze, next));
            self.fix_selection();
        }
    }

    fn fix_selection(&mut self) {
        if let Some(Selection::Obstacle(i)) = self.selection
            && i >= self.maze.obstacles.len()
        {
            self.selection = None;
        }
    }

    /// Every rule the maze breaks (`check-maze`'s rules), validated again only after a change.
    pub fn problems(&self) -> Vec<String> {
        let mut cache = self.validation.borrow_mut();
        match &*cache {
            Some((m, p)) if *m == self.maze => p.clone(),
            _ => {
                let p = self.maze.problems();
                *cache = Some((self.maze.clone(), p.clone()));
                p
            }
        }
    }

    /// The maze if it is valid, else the problems.
    ///
    /// # Errors
    /// The validation problems, in words.
    pub fn valid_maze(&self) -> Result<Maze, String> {
        let p = self.problems();
        if p.is_empty() {
            Ok(self.maze.clone())
        } else {
            Err(format!("the editor's maze is not valid: {}", p.join("; ")))
        }
    }

    /// Starts a new blank maze (after the unsaved-changes guard).
    pub fn new_maze(&mut self) {
        self.maze = blank_maze(self.new_size_m[0], self.new_size_m[1]);
        self.saved = self.maze.clone();
        self.origin = Origin::of(None, &self.maze);
        self.undo.clear();
        self.redo.clear();
        self.selection = None;
        self.status = "New maze.".to_owned();
    }

    /// Opens `path`; a bad file leaves the open maze as it was and says why.
    pub fn open(&mut self) {
        match Maze::load(std::path::Path::new(&self.path)) {
            Ok(m) => {
                self.saved = m.clone();
                self.origin = Origin::of(Some(self.path.clone()), &m);
                self.maze = m;
                self.undo.clear();
                self.redo.clear();
                self.selection = None;
                self.error = None;
                self.status = format!("Opened {}", self.path);
            }
            Err(e) => self.error = Some(e.to_string()),
        }
    }

    /// Saved under another file than it came from with its name unchanged, the maze takes
    /// the file's stem as its name, and a maze opened from a file notes where it came from in
    /// place of a description left unchanged; returns what changed, in words.
    fn rename_for_new_file(&mut self) -> Option<String> {
        let path = std::path::Path::new(&self.path);
        let stem = path.file_stem()?.to_str()?.to_owned();
        if self.origin.path.as_deref() == Some(self.path.as_str())
            || self.maze.name != self.origin.name
            || stem == self.maze.name
        {
            return None;
        }
        let old = std::mem::replace(&mut self.maze.name, stem.clone());
        let mut what = format!("named '{stem}' after its file");
        if self.origin.path.is_some() && self.maze.description == self.origin.description {
            self.maze.description = format!("Edited in the rf-homing maze editor from '{old}'.");
            what.push_str(", its description says where it came from");
        }
        Some(what)
    }

    /// Saves to `path` (lengths rounded to [`SAVED_DECIMALS`]); an invalid maze needs `force`.
    pub fn save(&mut self, force: bool) -> bool {
        if !force && !self.problems().is_empty() {
            self.pending = Some(Pending::SaveInvalid);
            return false;
        }
        let before = self.maze.clone();
        let renamed = self.rename_for_new_file();
        tidy(&mut self.maze);
        match crate::output::files::save_maze(std::path::Path::new(&self.path), &self.maze) {
            Ok(()) => {
                if self.maze != before {
                    // Renaming and rounding are edits like others: undoable.
                    self.undo.push(before);
                    self.redo.clear();
                }
                self.saved = self.maze.clone();
                self.origin = Origin::of(Some(self.path.clone()), &self.maze);
                self.error = None;
                self.status = match renamed {
                    Some(what) => format!("Saved {} ({what})", self.path),
                    None => format!("Saved {}", self.path),
                };
                true
            }
            Err(e) => {
                self.maze = before;
                self.error = Some(e.to_string());
                false
            }
        }
    }

    /// Adds an obstacle (an edit, undoable).
    pub fn add_obstacle(&mut self, o: Obstacle) {
        self.checkpoint();
        self.maze.obstacles.push(o);
        self.selection = Some(Selection::Obstacle(self.maze.obstacles.len() - 1));
    }

    /// Deletes the selected obstacle.
    pub fn delete_selected(&mut self) {
        if let Some(Selection::Obstacle(i)) = self.selection {
            self.checkpoint();
            self.maze.obstacles.remove(i);
            self.selection = None;
        }
    }

    fn hit(&self, t: &ScreenFromMaze, pos: Pos2) -> Option<(Selection, Drag)> {
        let p_m = t.invert(pos);
        let near = |q: [f64; 2]| t.apply(q).distance(pos) <= HANDLE_PX;
        if let Some(Selection::Obstacle(i)) = self.selection
            && let Some(o) = self.maze.obstacles.get(i)
        {
            let (corners, rot) = handles_m(o);
            if near(rot) {
                return Some((Selection::Obstacle(i), Drag::Rotate));
            }
            let signs = [[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]];
            for k in 0..4 {
                if near(corners[k]) {
                    return Some((
                        Selection::Obstacle(i),
                        Drag::Resize {
                            fixed_corner_m: corners[(k + 2) % 4],
                            corner_sign: signs[k],
                        },
                    ));
                }
            }
        }
        let s = self.maze.robot_start;
        let hd = s.heading_deg.to_radians();
        let tip = [
            s.position_m[0] + HEADING_ARROW_M * hd.cos(),
            s.position_m[1] + HEADING_ARROW_M * hd.sin(),
        ];
        if near(tip) {
            return Some((Selection::Start, Drag::Heading));
        }
        let r = KheperaGeometry::default().body_radius_m;
        let offset = |c: [f64; 2]| [c[0] - p_m[0], c[1] - p_m[1]];
        if (s.position_m[0] - p_m[0]).hypot(s.position_m[1] - p_m[1])
            <= r.max(f64::from(HANDLE_PX / t.scale(1.0)))
        {
            return Some((
                Selection::Start,
                Drag::Move {
                    grab_offset_m: offset(s.position_m),
                },
            ));
        }
        let e = self.maze.emitter.position_m;
        if t.apply(e).distance(pos) <= HANDLE_PX + 3.0 {
            return Some((
                Selection::Emitter,
                Drag::Move {
                    grab_offset_m: offset(e),
                },
            ));
        }
        for (i, o) in self.maze.obstacles.iter().enumerate().rev() {
            if o.distance_to_m(p_m) <= 0.0 {
                return Some((
                    Selection::Obstacle(i),
                    Drag::Move {
                        grab_offset_m: offset(o.center_m),
                    },
                ));
            }
        }
        None
    }

    fn apply_drag(&mut self, sel: Selection, drag: Drag, p_m: [f64; 2]) {
        let snap = self.snap;
        match (sel, drag) {
            (Selection::Obstacle(i), Drag::Move { grab_offset_m }) => {
                if let Some(o) = self.maze.obstacles.get_mut(i) {
                    o.center_m = [
                        snap_m(p_m[0] + grab_offset_m[0], snap),
                        snap_m(p_m[1] + grab_offset_m[1], snap),
                    ];
                }
            }
            (
                Selection::Obstacle(i),
                Drag::Resize {
                    fixed_corner_m,
                    corner_sign,
                },
            ) => {
                if let Some(o) = self.maze.obstacles.get_mut(i) {
                    let p = [snap_m(p_m[0], snap), snap_m(p_m[1], snap)];
                    let d = rotate(
                        [p[0] - fixed_corner_m[0], p[1] - fixed_corner_m[1]],
                        -o.rotation_deg,
                    );
                    let w = (d[0] * corner_sign[0]).max(MIN_SIDE_M);
                    let h = (d[1] * corner_sign[1]).max(MIN_SIDE_M);
                    let half = rotate(
                        [corner_sign[0] * w / 2.0, corner_sign[1] * h / 2.0],
                        o.rotation_deg,
                    );
                    o.size_m = [w, h];
                    o.center_m = [fixed_corner_m[0] + half[0], fixed_corner_m[1] + half[1]];
                }
            }
            (Selection::Obstacle(i), Drag::Rotate) => {
                if let Some(o) = self.maze.obstacles.get_mut(i) {
                    let a = (p_m[1] - o.center_m[1])
                        .atan2(p_m[0] - o.center_m[0])
                        .to_degrees()
                        - 90.0;
                    let a = if snap { (a / 15.0).round() * 15.0 } else { a };
                    o.rotation_deg = a.rem_euclid(360.0);
                }
            }
            (Selection::Obstacle(i), Drag::Create { anchor_m }) => {
                if let Some(o) = self.maze.obstacles.get_mut(i) {
                    let p = [snap_m(p_m[0], snap), snap_m(p_m[1], snap)];
                    o.size_m = [
                        (p[0] - anchor_m[0]).abs().max(MIN_SIDE_M),
                        (p[1] - anchor_m[1]).abs().max(MIN_SIDE_M),
                    ];
                    o.center_m = [(p[0] + anchor_m[0]) / 2.0, (p[1] + anchor_m[1]) / 2.0];
                }
            }
            (Selection::Emitter, Drag::Move { grab_offset_m }) => {
                self.maze.emitter.position_m = [
                    snap_m(p_m[0] + grab_offset_m[0], snap),
                    snap_m(p_m[1] + grab_offset_m[1], snap),
                ];
            }
            (Selection::Start, Drag::Move { grab_offset_m }) => {
                self.maze.robot_start.position_m = [
                    snap_m(p_m[0] + grab_offset_m[0], snap),
                    snap_m(p_m[1] + grab_offset_m[1], snap),
                ];
            }
            (Selection::Start, Drag::Heading) => {
                let s = self.maze.robot_start.position_m;
                let a = (p_m[1] - s[1]).atan2(p_m[0] - s[0]).to_degrees();
                self.maze.robot_start.heading_deg = if snap {
                    ((a / 15.0).round() * 15.0).rem_euclid(360.0)
                } else {
                    a.rem_euclid(360.0)
                };
            }
            _ => {}
        }
    }

    fn canvas_ui(&mut self, ui: &mut egui::Ui) {
        let maze = self.maze.clone();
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
        if !self.problems().is_empty() {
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
            if let Some((sel, drag)) = self.hit(&t, pos) {
                self.checkpoint();
                self.selection = Some(sel);
                self.drag = Some((sel, drag));
            } else if self.tool == Tool::AddObstacle {
                let anchor_m = [snap_m(p_m[0], self.snap), snap_m(p_m[1], self.snap)];
                self.add_obstacle(Obstacle {
                    center_m: anchor_m,
                    size_m: [MIN_SIDE_M, MIN_SIDE_M],
                    rotation_deg: 0.0,
                });
                let i = self.maze.obstacles.len() - 1;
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
            self.apply_drag(sel, drag, t.invert(pos));
        }
        if response.drag_stopped() {
            if let (Some((sel, drag)), Some(pos)) =
                (self.drag, ui.input(|i| i.pointer.latest_pos()))
            {
                self.apply_drag(sel, drag, t.invert(pos));
            }
            self.drag = None;
        }
        if response.clicked()
            && let Some(pos) = response.interact_pointer_pos()
        {
            self.selection = self.hit(&t, pos).map(|(s, _)| s);
        }
    }

    fn properties_ui(&mut self, ui: &mut egui::Ui, notes: &FieldNotes) {
        let before = self.maze.clone();
        let mut m = self.maze.clone();
        let name_label = ui.label("name").id;
        ui.add(egui::TextEdit::singleline(&mut m.name).desired_width(f32::INFINITY))
            .labelled_by(name_label);
        let description_label = ui.label("description").id;
        // Four lines at most; a long description scrolls.
        let four_lines = 4.0 * ui.text_style_height(&egui::TextStyle::Body) + 8.0;
        egui::ScrollArea::vertical()
            .id_salt("maze-description")
            .max_height(four_lines)
            .show(ui, |ui| {
                ui.add(
                    egui::TextEdit::multiline(&mut m.description)
                        .desired_rows(2)
                        .desired_width(f32::INFINITY),
                )
                .labelled_by(description_label);
            });
        egui::Grid::new("maze-props").num_columns(2).show(ui, |ui| {
            let row_label = ui.label("arena m").id;
            ui.horizontal(|ui| {
                ui.add(
                    bounded(
                        &mut m.arena.width_m,
                        bounds::ARENA_SIDE_M,
                        "arena width",
                        notes,
                    )
                    .speed(0.01),
                )
                .labelled_by(row_label);
                ui.add(
                    bounded(
                        &mut m.arena.height_m,
                        bounds::ARENA_SIDE_M,
                        "arena height",
                        notes,
                    )
                    .speed(0.01),
                )
                .labelled_by(row_label);
            });
            ui.end_row();
            let row_label = ui.label("time limit s").id;
            ui.add(bounded(
                &mut m.time_limit_secs,
                bounds::TIME_LIMIT_SECS,
                "time limit",
                notes,
            ))
            .labelled_by(row_label);
            ui.end_row();
            let row_label = ui.label("emitter m").id;
            ui.horizontal(|ui| {
                ui.add(egui::DragValue::new(&mut m.emitter.position_m[0]).speed(0.005))
                    .labelled_by(row_label);
                ui.add(egui::DragValue::new(&mut m.emitter.position_m[1]).speed(0.005))
                    .labelled_by(row_label);
            });
            ui.end_row();
            let row_label = ui.label("emitter range m").id;
            ui.add(
                bounded(
                    &mut m.emitter.range_m,
                    bounds::EMITTER_RANGE_M,
                    "emitter range",
                    notes,
                )
                .speed(0.005),
            )
            .labelled_by(row_label);
            ui.end_row();
            let row_label = ui.label("start m").id;
            ui.horizontal(|ui| {
                ui.add(egui::DragValue::new(&mut m.robot_start.position_m[0]).speed(0.005))
                    .labelled_by(row_label);
                ui.add(egui::DragValue::new(&mut m.robot_start.position_m[1]).speed(0.005))
                    .labelled_by(row_label);
            });
            ui.end_row();
            let row_label = ui.label("heading °").id;
            ui.add(egui::DragValue::new(&mut m.robot_start.heading_deg).speed(1.0))
                .labelled_by(row_label);
            ui.end_row();
            if let Some(Selection::Obstacle(i)) = self.selection
                && let Some(o) = m.obstacles.get_mut(i)
            {
                ui.strong(format!("obstacle {i}"));
                ui.end_row();
                let row_label = ui.label("centre m").id;
                ui.horizontal(|ui| {
                    ui.add(egui::DragValue::new(&mut o.center_m[0]).speed(0.005))
                        .labelled_by(row_label);
                    ui.add(egui::DragValue::new(&mut o.center_m[1]).speed(0.005))
                        .labelled_by(row_label);
                });
                ui.end_row();
                let row_label = ui.label("size m").id;
                ui.horizontal(|ui| {
                    ui.add(
                        bounded(
                            &mut o.size_m[0],
                            bounds::OBSTACLE_SIDE_M,
                            "obstacle width",
                            notes,
                        )
                        .speed(0.005),
                    )
                    .labelled_by(row_label);
                    ui.add(
                        bounded(
                            &mut o.size_m[1],
                            bounds::OBSTACLE_SIDE_M,
                            "obstacle height",
                            notes,
                        )
                        .speed(0.005),
                    )
                    .labelled_by(row_label);
                });
                ui.end_row();
                let row_label = ui.label("rotation °").id;
                ui.add(egui::DragValue::new(&mut o.rotation_deg).speed(1.0))
                    .labelled_by(row_label);
                ui.end_row();
            }
        });
        if m != before {
            self.checkpoint();
            self.maze = m;
        }
    }

    /// The whole editor; returns commands for the app (opening and saving among them: the app
    /// runs them after the frame). `driver` names the hand-written controller chosen for
    /// replays.
    pub fn ui(&mut self, ui: &mut egui::Ui, driver: &str) -> Vec<Command> {
        let mut out = Vec::new();
        // Redo first: `consume_key` matches Ctrl+Z logically, so it would also eat Ctrl+Shift+Z.
        let (redo, undo, delete) = ui.input_mut(|i| {
            (
                i.consume_key(Modifiers::COMMAND | Modifiers::SHIFT, Key::Z),
                i.consume_key(Modifiers::COMMAND, Key::Z),
                i.consume_key(Modifiers::NONE, Key::Delete),
            )
        });
        if redo {
            self.redo();
        } else if undo {
            self.undo();
        }
        if delete {
            self.delete_selected();
        }
        egui::Panel::right("editor-side")
            .resizable(false)
            .exact_size(side_width(ui.available_width()))
            .show(ui, |ui| {
                egui::ScrollArea::vertical()
                    .id_salt("editor-side-scroll")
                    .auto_shrink(false)
                    .show(ui, |ui| self.side_ui(ui, driver, &mut out));
            });
        egui::CentralPanel::default().show(ui, |ui| self.canvas_ui(ui));
        self.pending_ui(ui, &mut out);
        out
    }

    fn side_ui(&mut self, ui: &mut egui::Ui, driver: &str, out: &mut Vec<Command>) {
        ui.heading("Maze");
        let row_label = ui.label("file").id;
        ui.add(egui::TextEdit::singleline(&mut self.path).desired_width(f32::INFINITY))
            .labelled_by(row_label);
        let notes = FieldNotes::new();
        ui.horizontal_wrapped(|ui| {
            if ui.button("New").clicked() {
                if self.is_dirty() {
                    self.pending = Some(Pending::New);
                } else {
                    self.new_maze();
                }
            }
            let size_label = ui.label("size").id;
            ui.add(
                bounded(
                    &mut self.new_size_m[0],
                    bounds::ARENA_SIDE_M,
                    "new maze width",
                    &notes,
                )
                .speed(0.05)
                .suffix(" m"),
            )
            .labelled_by(size_label);
            ui.label("×");
            ui.add(
                bounded(
                    &mut self.new_size_m[1],
                    bounds::ARENA_SIDE_M,
                    "new maze height",
                    &notes,
                )
                .speed(0.05)
                .suffix(" m"),
            )
            .labelled_by(size_label);
        });
        ui.horizontal_wrapped(|ui| {
            if ui.button("Open").clicked() {
                if self.is_dirty() {
                    self.pending = Some(Pending::Open);
                } else {
                    out.push(Command::Editor(EditorCommand::Open));
                }
            }
            if ui.button("Save").clicked() {
                out.push(Command::Editor(EditorCommand::Save { force: false }));
            }
            if ui
                .add_enabled(!self.undo.is_empty(), egui::Button::new("Undo"))
                .clicked()
            {
                self.undo();
            }
            if ui
                .add_enabled(!self.redo.is_empty(), egui::Button::new("Redo"))
                .clicked()
            {
                self.redo();
            }
        });
        ui.horizontal_wrapped(|ui| {
            ui.selectable_value(&mut self.tool, Tool::Select, "Select / move");
            ui.selectable_value(&mut self.tool, Tool::AddObstacle, "Add obstacle");
            ui.checkbox(&mut self.snap, "snap");
        });
        if ui
            .add_enabled(
                matches!(self.selection, Some(Selection::Obstacle(_))),
                egui::Button::new("Delete obstacle"),
            )
            .clicked()
        {
            self.delete_selected();
        }
        ui.separator();
        self.properties_ui(ui, &notes);
        if let Some(n) = notes.take() {
            self.note = Some(n);
        }
        if let Some(n) = self.note.clone() {
            ui.add(
                egui::Label::new(
                    egui::RichText::new(format!("Note: {n}"))
                        .color(Color32::from_rgb(220, 170, 40)),
                )
                .wrap(),
            );
            if ui.small_button("ok").clicked() {
                self.note = None;
            }
        }
        ui.separator();
        let problems = self.problems();
        if problems.is_empty() {
            ui.colored_label(Color32::from_rgb(30, 140, 60), "Valid maze");
        } else {
            ui.colored_label(Color32::RED, format!("{} problem(s):", problems.len()));
            for p in &problems {
                ui.colored_label(Color32::RED, format!("• {p}"));
            }
        }
        ui.separator();
        ui.label("Try it:");
        ui.horizontal_wrapped(|ui| {
            if ui.button(format!("Drive {driver} here")).clicked() {
                out.push(Command::TryEditorMaze { baseline: true });
            }
            if ui.button("Drive selected controller here").clicked() {
                out.push(Command::TryEditorMaze { baseline: false });
            }
        });
        ui.horizontal_wrapped(|ui| {
            let usable = problems.is_empty() && !self.is_dirty();
            if ui
                .add_enabled(usable, egui::Button::new("Use for evolution"))
                .on_disabled_hover_text("save a valid maze first")
                .clicked()
            {
                out.push(Command::UseForEvolution(self.path.clone()));
            }
            if ui
                .add_enabled(usable, egui::Button::new("Add to robustness tests"))
                .on_disabled_hover_text("save a valid maze first")
                .clicked()
            {
                out.push(Command::UseForTests(self.path.clone()));
            }
        });
        if let Some(e) = self.error.clone() {
            ui.add(
                egui::Label::new(egui::RichText::new(format!("Error: {e}")).color(Color32::RED))
                    .wrap(),
            );
        }
        ui.label(
            egui::RichText::new(format!(
                "{}{}",
                self.status,
                if self.is_dirty() {
                    " (unsaved changes)"
                } else {
                    ""
                }
            ))
            .weak(),
        );
        ui.label(
            egui::RichText::new(
                "Drag to move; corner handles resize, the round handle rotates, the blue dot \
                 sets the heading. Right-drag pans, scroll zooms, double-click fits the maze \
                 again. Ctrl+Z / Ctrl+Shift+Z.",
            )
            .small()
            .weak(),
        );
    }

    fn pending_ui(&mut self, ui: &mut egui::Ui, out: &mut Vec<Command>) {
        let Some(p) = self.pending.clone() else {
            return;
        };
        let text = match p {
            Pending::New | Pending::Open => "The maze has unsaved changes. Discard them?",
            Pending::SaveInvalid => "The maze is not valid. Save it anyway?",
        };
        egui::Window::new("Confirm")
            .collapsible(false)
            .resizable(false)
            .show(ui.ctx(), |ui| {
                ui.label(text);
                ui.horizontal(|ui| {
                    if ui
                        .button(if p == Pending::SaveInvalid {
                            "Save anyway"
                        } else {
                            "Discard"
                        })
                        .clicked()
                    {
                        self.pending = None;
                        match p {
                            Pending::New => self.new_maze(),
                            Pending::Open => out.push(Command::Editor(EditorCommand::Open)),
                            Pending::SaveInvalid => {
                                out.push(Command::Editor(EditorCommand::Save { force: true }));
                            }
                        }
                    }
                    if ui.button("Cancel").clicked() {
                        self.pending = None;
                    }
                });
            });
    }
}
