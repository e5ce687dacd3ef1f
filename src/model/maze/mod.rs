//! Maze files: the arena, its obstacles, the RF emitter and the robot's start, loaded from JSON and validated.
//!
//! Frame: the maze frame has its origin at the arena's bottom-left corner, x to the right, y up,
//! lengths in metres; headings are in degrees, 0° along +x, counter-clockwise positive.

use std::path::{Path, PathBuf};

pub mod generate;
pub mod geodesic;
pub mod json;
pub mod walls;

use serde::{Deserialize, Serialize};

pub use walls::Wall;

use crate::model::robot::KheperaGeometry;

/// The paper's wall height (30 mm); kept for the record, the simulation is planar.
pub const PAPER_WALL_HEIGHT_M: f64 = 0.03;
/// The paper's emitter range (0.3 m): the receiver hears nothing farther away.
pub const PAPER_EMITTER_RANGE_M: f64 = 0.3;
/// The paper's evaluation time (60 s of simulated time).
pub const PAPER_TIME_LIMIT_SECS: f64 = 60.0;

/// How far beyond the emitter's range, relative to it, a point is surely out of range whatever
/// the rounding of its distance ([`Maze::distance_to_emitter_for_receiver_m`]): a billionth,
/// some ten million times the few units in the last place that the distance may err by.
pub const OUT_OF_RANGE_SURE_REL: f64 = 1e-9;

/// The bounds every maze is checked against before anything runs, so that no accepted file
/// can exhaust time or memory: an hour of simulated time is 112,500 control steps (about a
/// tenth of a second of CPU), a 10 m side is 500 cells of the reachability grid, and 200
/// obstacles keep a ray cast's cost in the tens of nanoseconds.
pub mod bounds {
    use std::ops::RangeInclusive;

    /// Arena side, metres: at least two robot diameters, at most 10 m.
    pub const ARENA_SIDE_M: RangeInclusive<f64> = 0.12..=10.0;
    /// Episode length, simulated seconds.
    pub const TIME_LIMIT_SECS: RangeInclusive<f64> = 1.0..=3600.0;
    /// Emitter range, metres.
    pub const EMITTER_RANGE_M: RangeInclusive<f64> = 0.01..=10.0;
    /// Wall height, metres (informative only).
    pub const WALL_HEIGHT_M: RangeInclusive<f64> = 0.0..=10.0;
    /// Obstacles in one maze.
    pub const MAX_OBSTACLES: usize = 200;
    /// Obstacle side, metres.
    pub const OBSTACLE_SIDE_M: RangeInclusive<f64> = 0.001..=10.0;
}

/// A whole environment: what one maze file holds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Maze {
    /// Short name shown in the UI and the reports.
    pub name: String,
    /// How the layout was derived (for bundled mazes: how it follows the paper's text).
    #[serde(default)]
    pub description: String,
    /// The arena's size and its boundary walls.
    pub arena: Arena,
    /// Rectangular obstacles inside the arena.
    #[serde(default)]
    pub obstacles: Vec<Obstacle>,
    /// Walls of no thickness (Kheperax's mazes are made of them); absent: none.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub walls: Vec<Wall>,
    /// The RF emitter.
    pub emitter: Emitter,
    /// Where and how the robot starts.
    pub robot_start: StartPose,
    /// The length of an episode in simulated seconds.
    #[serde(default = "default_time_limit")]
    pub time_limit_secs: f64,
    /// The shortest way from the start into the emitter's range on the geodesic grid, metres,
    /// as the generator that drew the maze recorded it (`generate-mazes`; absent otherwise).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shortest_way_m: Option<f64>,
    /// Where the arena's corner (0, 0) lies in the frame the maze was first drawn in, metres
    /// (absent: the same frame). Kheperax's quad mazes are drawn on [−1, 1]²: (−1, −1). Its
    /// robot ([`crate::model::kheperax`]) computes in that frame, in float32, so that its
    /// roundings are the reference's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub frame_origin_m: Option<[f64; 2]>,
}

fn default_time_limit() -> f64 {
    PAPER_TIME_LIMIT_SECS
}

fn default_wall_height() -> f64 {
    PAPER_WALL_HEIGHT_M
}

fn default_range() -> f64 {
    PAPER_EMITTER_RANGE_M
}

/// The arena: a rectangle `[0, width_m] × [0, height_m]` closed by four boundary walls.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Arena {
    /// Inner width along x, in metres.
    pub width_m: f64,
    /// Inner height along y, in metres.
    pub height_m: f64,
    /// Height of the boundary walls (the paper: 0.03 m); informative only in a planar simulation.
    #[serde(default = "default_wall_height")]
    pub wall_height_m: f64,
}

/// A rectangular obstacle.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Obstacle {
    /// Centre in the maze frame, metres.
    pub center_m: [f64; 2],
    /// Full size (along its own x, along its own y), metres.
    pub size_m: [f64; 2],
    /// Rotation about its centre, degrees counter-clockwise.
    #[serde(default)]
    pub rotation_deg: f64,
}

/// The RF emitter.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Emitter {
    /// Position in the maze frame, metres.
    pub position_m: [f64; 2],
    /// Radio range: nothing is received beyond it (the paper: 0.3 m).
    #[serde(default = "default_range")]
    pub range_m: f64,
}

/// The robot's start pose.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StartPose {
    /// Centre of the robot in the maze frame, metres.
    pub position_m: [f64; 2],
    /// Heading, degrees counter-clockwise from +x.
    pub heading_deg: f64,
}

/// A maze that could not be read or is not valid; its message names the file and the problem.
#[derive(Debug, thiserror::Error)]
pub enum MazeError {
    /// The file could not be read.
    #[error("maze file '{path}': cannot read it: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The file is not a maze in JSON (syntax, types, unknown or missing fields).
    #[error("maze file '{path}': {source}")]
    Parse {
        /// The file.
        path: PathBuf,
        /// What serde said, with line and column.
        source: serde_json::Error,
    },
    /// The maze parsed but breaks a rule.
    #[error("maze file '{path}': {problems}", problems = .problems.join("; "))]
    Invalid {
        /// The file.
        path: PathBuf,
        /// Every rule it breaks.
        problems: Vec<String>,
    },
}

impl Obstacle {
    /// The four corners in the maze frame, counter-clockwise.
    pub fn corners_m(&self) -> [[f64; 2]; 4] {
        let (s, c) = self.rotation_deg.to_radians().sin_cos();
        let hx = self.size_m[0] / 2.0;
        let hy = self.size_m[1] / 2.0;
        [[-hx, -hy], [hx, -hy], [hx, hy], [-hx, hy]].map(|[x, y]| {
            [
                self.center_m[0] + c * x - s * y,
                self.center_m[1] + s * x + c * y,
            ]
        })
    }

    /// Distance from a point to the obstacle's boundary (0 inside).
    pub fn distance_to_m(&self, point_m: [f64; 2]) -> f64 {
        let (s, c) = self.rotation_deg.to_radians().sin_cos();
        let dx = point_m[0] - self.center_m[0];
        let dy = point_m[1] - self.center_m[1];
        // Into the obstacle's own frame.
        let lx = c * dx + s * dy;
        let ly = -s * dx + c * dy;
        let qx = (lx.abs() - self.size_m[0] / 2.0).max(0.0);
        let qy = (ly.abs() - self.size_m[1] / 2.0).max(0.0);
        qx.hypot(qy)
    }
}

impl Maze {
    /// Every solid a rigid body meets: the obstacles, then each wall of no thickness as the
    /// thin box that stands in its place ([`Wall::as_obstacle`]).
    pub fn solids(&self) -> impl Iterator<Item = Obstacle> + '_ {
        self.obstacles
            .iter()
            .copied()
            .chain(self.walls.iter().map(Wall::as_obstacle))
    }

    /// Reads and validates a maze file.
    ///
    /// # Errors
    /// A [`MazeError`] naming the file when it cannot be read, parsed or validated.
    pub fn load(path: &Path) -> Result<Self, MazeError> {
        let text = crate::model::input::read_input(path).map_err(|source| MazeError::Io {
            path: path.to_owned(),
            source,
        })?;
        Self::from_json_str(&text, path)
    }

    /// Parses and validates a maze from JSON text; `path` names it in errors.
    ///
    /// # Errors
    /// A [`MazeError`] when the text is not a valid maze.
    pub fn from_json_str(text: &str, path: &Path) -> Result<Self, MazeError> {
        let maze: Self = serde_json::from_str(text).map_err(|source| MazeError::Parse {
            path: path.to_owned(),
            source,
        })?;
        let problems = maze.problems();
        if problems.is_empty() {
            Ok(maze)
        } else {
            Err(MazeError::Invalid {
                path: path.to_owned(),
                problems,
            })
        }
    }

    /// Every rule the maze breaks, in words (empty when valid). The same rules serve
    /// `check-maze`, loading, and the editor's live validation.
    pub fn problems(&self) -> Vec<String> {
        let mut out = self.geometry_problems();
        if out.is_empty()
            && let Some(p) = self.reachability_problem()
        {
            out.push(p);
        }
        out
    }

    /// Every rule of sizes and places the maze breaks (everything but reachability).
    fn geometry_problems(&self) -> Vec<String> {
        let mut out = Vec::new();
        let robot_radius_m = KheperaGeometry::default().body_radius_m;
        let a = self.arena;
        if self.name.trim().is_empty() {
            out.push("name is empty".to_owned());
        }
        if let Some(o) = self.frame_origin_m {
            check_finite2(&mut out, "frame_origin_m", o);
        }
        if let Some(w) = self.shortest_way_m
            && !(w.is_finite() && w >= 0.0)
        {
            out.push(format!(
                "shortest_way_m must be a length of 0 m or more, got {w}"
            ));
        }
        check_range(
            &mut out,
            "arena.width_m",
            a.width_m,
            bounds::ARENA_SIDE_M,
            "m",
        );
        check_range(
            &mut out,
            "arena.height_m",
            a.height_m,
            bounds::ARENA_SIDE_M,
            "m",
        );
        check_range(
            &mut out,
            "arena.wall_height_m",
            a.wall_height_m,
            bounds::WALL_HEIGHT_M,
            "m",
        );
        check_range(
            &mut out,
            "time_limit_secs",
            self.time_limit_secs,
            bounds::TIME_LIMIT_SECS,
            "s",
        );
        check_range(
            &mut out,
            "emitter.range_m",
            self.emitter.range_m,
            bounds::EMITTER_RANGE_M,
            "m",
        );
        if self.obstacles.len() + self.walls.len() > bounds::MAX_OBSTACLES {
            out.push(format!(
                "{} obstacles and walls: at most {} are allowed",
                self.obstacles.len() + self.walls.len(),
                bounds::MAX_OBSTACLES
            ));
            return out;
        }
        let arena_ok =
            bounds::ARENA_SIDE_M.contains(&a.width_m) && bounds::ARENA_SIDE_M.contains(&a.height_m);
        for (i, o) in self.obstacles.iter().enumerate() {
            let centre_ok =
                check_finite2(&mut out, &format!("obstacles[{i}].center_m"), o.center_m);
            let size_ok = [0, 1].iter().all(|&k| {
                check_range(
                    &mut out,
                    &format!("obstacles[{i}].size_m[{k}]"),
                    o.size_m[k],
                    bounds::OBSTACLE_SIDE_M,
                    "m",
                )
            });
            if !o.rotation_deg.is_finite() {
                out.push(format!(
                    "obstacles[{i}].rotation_deg is not a finite number"
                ));
            }
            if arena_ok && centre_ok && size_ok && o.rotation_deg.is_finite() {
                // Every corner inside the arena (a hair of rounding allowed).
                let slack = 1e-9;
                if let Some(c) = o.corners_m().into_iter().find(|&c| !inside(a, c, -slack)) {
                    out.push(format!(
                        "obstacles[{i}] reaches outside the {:.3} × {:.3} m arena (a corner at ({:.3}, {:.3}) m)",
                        a.width_m, a.height_m, c[0], c[1]
                    ));
                }
            }
        }
        if arena_ok {
            for (i, w) in self.walls.iter().enumerate() {
                out.extend(w.problems(i, a));
            }
        }
        let e = self.emitter.position_m;
        if check_finite2(&mut out, "emitter.position_m", e) && arena_ok {
            if !inside(a, e, 0.0) {
                out.push(format!(
                    "the emitter at ({:.3}, {:.3}) m is outside the {:.3} × {:.3} m arena",
                    e[0], e[1], a.width_m, a.height_m
                ));
            }
            // The emitter stands on the floor: one inside an obstacle (or on its edge) would
            // be heard through it, and no robot could reach it.
            for (i, o) in self.obstacles.iter().enumerate() {
                if o.center_m.iter().chain(&o.size_m).all(|v| v.is_finite())
                    && o.distance_to_m(e) <= 0.0
                {
                    out.push(format!(
                        "the emitter at ({:.3}, {:.3}) m is inside obstacles[{i}]",
                        e[0], e[1]
                    ));
                }
            }
        }
        let r = self.robot_start.position_m;
        let r_ok = check_finite2(&mut out, "robot_start.position_m", r);
        if !self.robot_start.heading_deg.is_finite() {
            out.push("robot_start.heading_deg is not a finite number".to_owned());
        }
        if r_ok && arena_ok {
            if !inside(a, r, 0.0) {
                out.push(format!(
                    "the robot's start ({:.3}, {:.3}) m is outside the {:.3} × {:.3} m arena",
                    r[0], r[1], a.width_m, a.height_m
                ));
            } else if !inside(a, r, robot_radius_m) {
                out.push(format!(
                    "the robot's start ({:.3}, {:.3}) m overlaps a boundary wall (its body is {robot_radius_m} m in radius)",
                    r[0], r[1]
                ));
            }
            for (i, o) in self.obstacles.iter().enumerate() {
                if o.center_m.iter().chain(&o.size_m).all(|v| v.is_finite())
                    && o.distance_to_m(r) < robot_radius_m
                {
                    out.push(format!(
                        "the robot's start ({:.3}, {:.3}) m overlaps obstacles[{i}]",
                        r[0], r[1]
                    ));
                }
            }
            for (i, w) in self.walls.iter().enumerate() {
                if w.distance_to_m(r) < robot_radius_m {
                    out.push(format!(
                        "the robot's start ({:.3}, {:.3}) m overlaps walls[{i}]",
                        r[0], r[1]
                    ));
                }
            }
        }
        out
    }

    /// Whether a robot can get from its start into the emitter's range round the walls and
    /// obstacles (on the 2 cm grid of [`geodesic`]); `None` when it can.
    pub fn reachability_problem(&self) -> Option<String> {
        let radius_m = KheperaGeometry::default().body_radius_m;
        let way_m = self.shortest_way_to_range_m(radius_m);
        (!way_m.is_finite()).then(|| {
            format!(
                "the emitter's range cannot be reached from the robot's start: walls and obstacles close every way (for a robot of {radius_m} m radius)"
            )
        })
    }

    /// The length of the shortest way from the robot's start into the emitter's range for a
    /// robot of `radius_m`, metres (0 when it starts in range, ∞ when there is none).
    pub fn shortest_way_to_range_m(&self, radius_m: f64) -> f64 {
        if self.distance_to_emitter_m(self.robot_start.position_m) <= self.emitter.range_m {
            return 0.0;
        }
        geodesic::DistanceField::to_range(self, radius_m).distance_m(self.robot_start.position_m)
    }

    /// Distance from the emitter to a point, metres.
    pub fn distance_to_emitter_m(&self, point_m: [f64; 2]) -> f64 {
        (point_m[0] - self.emitter.position_m[0]).hypot(point_m[1] - self.emitter.position_m[1])
    }

    /// [`Self::distance_to_emitter_m`] as the receiver needs it, for a step's sensing: the
    /// same bits wherever the point may be within the emitter's range, and beyond
    /// `(1 + OUT_OF_RANGE_SURE_REL)` times the range `√(dx² + dy²)`, a cheaper root within a
    /// few units in the last place of it that is out of range all the same (`hypot` errs by
    /// less than one unit, the sum of squares by under three: far less than the margin).
    pub fn distance_to_emitter_for_receiver_m(&self, point_m: [f64; 2]) -> f64 {
        let (dx, dy) = (
            point_m[0] - self.emitter.position_m[0],
            point_m[1] - self.emitter.position_m[1],
        );
        let squared_m2 = dx * dx + dy * dy;
        let sure_m = self.emitter.range_m * (1.0 + OUT_OF_RANGE_SURE_REL);
        if squared_m2 > sure_m * sure_m {
            squared_m2.sqrt()
        } else {
            dx.hypot(dy)
        }
    }
}

fn inside(a: Arena, p: [f64; 2], margin: f64) -> bool {
    p[0] >= margin && p[0] <= a.width_m - margin && p[1] >= margin && p[1] <= a.height_m - margin
}

/// Checks a value against its bounds; `true` when it is within them.
fn check_range(
    out: &mut Vec<String>,
    field: &str,
    v: f64,
    range: std::ops::RangeInclusive<f64>,
    unit: &str,
) -> bool {
    if !v.is_finite() {
        out.push(format!("{field} is not a finite number"));
        false
    } else if !range.contains(&v) {
        out.push(format!(
            "{field} must be from {} to {} {unit}, got {v}",
            range.start(),
            range.end()
        ));
        false
    } else {
        true
    }
}

fn check_finite2(out: &mut Vec<String>, field: &str, v: [f64; 2]) -> bool {
    let ok = v.iter().all(|x| x.is_finite());
    if !ok {
        out.push(format!("{field} is not a pair of finite numbers"));
    }
    ok
}

/// Checks maze files; returns one line per file, `Ok` or the error, in the order given.
pub fn check_files(paths: &[PathBuf]) -> Vec<Result<Maze, MazeError>> {
    paths.iter().map(|p| Maze::load(p)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn arena() -> Maze {
        let json = crate::experiment::bundled::maze_json("arena").unwrap_or_default();
        Maze::from_json_str(json, Path::new("mazes/arena.json")).unwrap_or_else(|e| panic!("{e}"))
    }

    #[test]
    fn the_receivers_distance_is_exact_near_the_range_and_out_of_range_beyond_it() {
        use crate::model::rng::rng_from_seed;
        use rand::RngExt;
        let maze = arena();
        let (e, range_m) = (maze.emitter.position_m, maze.emitter.range_m);
        let mut rng = rng_from_seed(5);
        let (mut exact, mut beyond) = (0, 0);
        for k in 0..100_000 {
            // Uniform over the arena, and on the range's circle within a few ulps of it.
            let p = if k % 2 == 0 {
                [rng.random_range(0.0..1.0), rng.random_range(0.0..1.0)]
            } else {
                let a: f64 = rng.random_range(0.0..std::f64::consts::TAU);
                let r = range_m * (1.0 + rng.random_range(-3e-9..3e-9));
                [e[0] + r * a.cos(), e[1] + r * a.sin()]
            };
            let (fast, reference) = (
                maze.distance_to_emitter_for_receiver_m(p),
                maze.distance_to_emitter_m(p),
            );
            assert_eq!(fast > range_m, reference > range_m, "{p:?}");
            if fast.to_bits() == reference.to_bits() {
                exact += 1;
            } else {
                assert!(
                    reference > range_m * (1.0 + 0.5 * OUT_OF_RANGE_SURE_REL),
                    "{p:?}"
                );
                assert!(
                    (fast - reference).abs() <= 4.0 * f64::EPSILON * reference,
                    "{p:?}"
                );
                beyond += 1;
            }
        }
        // Both paths taken.
        assert!(exact > 50_000 && beyond > 100, "{exact}, {beyond}");
    }

    #[test]
    fn an_emitter_inside_an_obstacle_breaks_a_rule() {
        let mut maze = arena();
        assert_eq!(maze.problems(), Vec::<String>::new());
        let e = maze.emitter.position_m;
        // Around the emitter, with room for the robot's way into its range.
        maze.obstacles.push(Obstacle {
            center_m: e,
            size_m: [0.04, 0.04],
            rotation_deg: 30.0,
        });
        let problems = maze.problems();
        assert!(
            problems
                .iter()
                .any(|p| p.contains("the emitter at") && p.contains("inside obstacles[0]")),
            "{problems:?}"
        );
        // Just inside its edge is inside too; just clear of it is on the floor.
        maze.obstacles[0] = Obstacle {
            center_m: [e[0] + 0.01, e[1]],
            size_m: [0.04, 0.04],
            rotation_deg: 0.0,
        };
        assert!(
            maze.problems()
                .iter()
                .any(|p| p.contains("inside obstacles[0]"))
        );
        maze.obstacles[0].center_m[0] = e[0] + 0.03;
        assert!(
            !maze
                .problems()
                .iter()
                .any(|p| p.contains("inside obstacles")),
            "{:?}",
            maze.problems()
        );
    }
}
