//! The editor's geometry: what is selected, what a press grabs (handles, the start, the emitter, obstacles) and how a drag moves, resizes or rotates it, on the grid when snapping.

use egui::Pos2;

use crate::frontend::gui::canvas::ScreenFromMaze;
use crate::model::maze::{Maze, Obstacle};
use crate::model::robot::KheperaGeometry;

/// Grid cells per metre when snapping.
pub const GRID_CELLS_PER_M: f64 = 20.0;
/// Grid spacing when snapping, metres.
pub const GRID_M: f64 = 1.0 / GRID_CELLS_PER_M;
/// How close (pixels) the pointer must be to grab a handle.
const HANDLE_PX: f32 = 9.0;
/// Smallest obstacle side, metres.
pub const MIN_SIDE_M: f64 = 0.02;
/// Distance of the rotation handle beyond an obstacle's top edge, metres.
const ROTATE_HANDLE_M: f64 = 0.05;
/// Length of the start pose's heading arrow, metres.
pub const HEADING_ARROW_M: f64 = 0.09;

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

/// How a drag edits the maze.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Drag {
    /// Moves a thing, held where it was grabbed.
    Move {
        /// From the pointer to the thing's centre, metres.
        grab_offset_m: [f64; 2],
    },
    /// Resizes an obstacle by one corner, the opposite one fixed.
    Resize {
        /// The corner that stays.
        fixed_corner_m: [f64; 2],
        /// The dragged corner's side on each axis (±1).
        corner_sign: [f64; 2],
    },
    /// Rotates an obstacle.
    Rotate,
    /// Turns the start pose.
    Heading,
    /// Draws out a new obstacle from a corner.
    Create {
        /// The corner pressed first.
        anchor_m: [f64; 2],
    },
}

/// The nearest grid line when snapping: a whole number of cells divided by the cells per
/// metre, which is the double nearest the true value (`14 / 20` is `0.7`; `14 × 0.05` is not).
pub fn snap_m(v: f64, on: bool) -> f64 {
    if on {
        (v * GRID_CELLS_PER_M).round() / GRID_CELLS_PER_M
    } else {
        v
    }
}

/// `v` turned by `deg` degrees counter-clockwise.
pub fn rotate(v: [f64; 2], deg: f64) -> [f64; 2] {
    let (s, c) = deg.to_radians().sin_cos();
    [c * v[0] - s * v[1], s * v[0] + c * v[1]]
}

/// An obstacle's corner handles and its rotation handle, metres.
pub fn handles_m(o: &Obstacle) -> ([[f64; 2]; 4], [f64; 2]) {
    let rot = rotate([0.0, o.size_m[1] / 2.0 + ROTATE_HANDLE_M], o.rotation_deg);
    (
        o.corners_m(),
        [o.center_m[0] + rot[0], o.center_m[1] + rot[1]],
    )
}

/// What a press at `pos` grabs: a handle of the selected obstacle, the heading arrow, the
/// start, the emitter or an obstacle (the topmost), and how dragging it edits the maze.
pub fn hit(
    maze: &Maze,
    selection: Option<Selection>,
    t: &ScreenFromMaze,
    pos: Pos2,
) -> Option<(Selection, Drag)> {
    let p_m = t.invert(pos);
    let near = |q: [f64; 2]| t.apply(q).distance(pos) <= HANDLE_PX;
    if let Some(Selection::Obstacle(i)) = selection
        && let Some(o) = maze.obstacles.get(i)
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
    let s = maze.robot_start;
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
    let e = maze.emitter.position_m;
    if t.apply(e).distance(pos) <= HANDLE_PX + 3.0 {
        return Some((
            Selection::Emitter,
            Drag::Move {
                grab_offset_m: offset(e),
            },
        ));
    }
    for (i, o) in maze.obstacles.iter().enumerate().rev() {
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

/// Moves what a drag holds to the pointer at `p_m` (snapped to the grid with `snap`).
pub fn apply_drag(maze: &mut Maze, sel: Selection, drag: Drag, p_m: [f64; 2], snap: bool) {
    match (sel, drag) {
        (Selection::Obstacle(i), Drag::Move { grab_offset_m }) => {
            if let Some(o) = maze.obstacles.get_mut(i) {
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
            if let Some(o) = maze.obstacles.get_mut(i) {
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
            if let Some(o) = maze.obstacles.get_mut(i) {
                let a = (p_m[1] - o.center_m[1])
                    .atan2(p_m[0] - o.center_m[0])
                    .to_degrees()
                    - 90.0;
                let a = if snap { (a / 15.0).round() * 15.0 } else { a };
                o.rotation_deg = a.rem_euclid(360.0);
            }
        }
        (Selection::Obstacle(i), Drag::Create { anchor_m }) => {
            if let Some(o) = maze.obstacles.get_mut(i) {
                let p = [snap_m(p_m[0], snap), snap_m(p_m[1], snap)];
                o.size_m = [
                    (p[0] - anchor_m[0]).abs().max(MIN_SIDE_M),
                    (p[1] - anchor_m[1]).abs().max(MIN_SIDE_M),
                ];
                o.center_m = [(p[0] + anchor_m[0]) / 2.0, (p[1] + anchor_m[1]) / 2.0];
            }
        }
        (Selection::Emitter, Drag::Move { grab_offset_m }) => {
            maze.emitter.position_m = [
                snap_m(p_m[0] + grab_offset_m[0], snap),
                snap_m(p_m[1] + grab_offset_m[1], snap),
            ];
        }
        (Selection::Start, Drag::Move { grab_offset_m }) => {
            maze.robot_start.position_m = [
                snap_m(p_m[0] + grab_offset_m[0], snap),
                snap_m(p_m[1] + grab_offset_m[1], snap),
            ];
        }
        (Selection::Start, Drag::Heading) => {
            let s = maze.robot_start.position_m;
            let a = (p_m[1] - s[1]).atan2(p_m[0] - s[0]).to_degrees();
            maze.robot_start.heading_deg = if snap {
                ((a / 15.0).round() * 15.0).rem_euclid(360.0)
            } else {
                a.rem_euclid(360.0)
            };
        }
        _ => {}
    }
}
