//! What the generator is asked — the layout kind, the arena, the time limit and the ways it must allow — with every parameter of the layouts named, and what it gives back or why it failed.

use serde::{Deserialize, Serialize};

use crate::model::maze::geodesic::GEODESIC_CELL_M;
use crate::model::maze::{Maze, PAPER_EMITTER_RANGE_M, PAPER_TIME_LIMIT_SECS, bounds, check_range};
use crate::model::robot::KheperaGeometry;

/// The longest accepted way into the emitter's range, as a share of the distance the robot
/// covers in the time limit at full wheel speed (0.5: 2.25 m for 60 s at 0.075 m/s), so that a
/// controller has time to spare for turning and searching.
pub const MAX_WAY_FRACTION_OF_REACH: f64 = 0.5;

/// Draws of one maze before [`generate`] gives up (each from a seed derived from the maze's
/// seed and the draw's number). With the default spec about half the draws are accepted, so
/// 64 rejections in a row have a chance below 1e-15.
pub const MAX_ATTEMPTS: u32 = 64;

/// How much the conditioning check widens the emitter's range, metres (two grid cells): a
/// maze's way must not shorten by more than [`CONDITIONING_MAX_SHORTENING_M`] when the range
/// grows by this much. Where a wall cuts the range so that its free part is a sliver thinner
/// than the grid's cells, the grid misses the sliver and its way goes round to the rest of the
/// range, much longer than the robot's true way; such mazes are rejected, so that every
/// recorded way is the true one within the grid's accuracy.
pub const CONDITIONING_RANGE_STEP_M: f64 = 2.0 * GEODESIC_CELL_M;

/// The most a maze's way may shorten when its range grows by [`CONDITIONING_RANGE_STEP_M`],
/// metres: twice the step (the way ends by a straight run into the range, which shortens by
/// the step, stretched by at most 8 % by the grid's eight directions, plus a cell or two of
/// the grid's noise).
pub const CONDITIONING_MAX_SHORTENING_M: f64 = 2.0 * CONDITIONING_RANGE_STEP_M;

/// Tries to place the start or the emitter in its region before the draw is rejected.
pub const POINT_PLACEMENT_TRIES: u32 = 200;

/// Extra clearance between the robot's body at its start and any wall or obstacle, metres (the
/// rules ask only for no overlap).
pub const START_CLEARANCE_M: f64 = 0.02;

/// Least distance from the emitter to any wall or obstacle, metres (it stands on open floor).
pub const EMITTER_CLEARANCE_M: f64 = 0.03;

/// Thickness of partitions and room walls, metres.
pub const WALL_THICKNESS_M: f64 = 0.04;

/// Partitions: the most in one maze.
pub const PARTITION_MAX_COUNT: u32 = 8;
/// Partitions: least distance between neighbouring partitions' centre lines, and from the
/// first and last to the arena's walls, metres (corridors at least 0.21 m wide).
pub const PARTITION_MIN_PITCH_M: f64 = 0.25;
/// Partitions: the gap each leaves at the wall it does not touch, metres (at least twice the
/// robot's 0.057 m diameter).
pub const PARTITION_GAP_M: std::ops::RangeInclusive<f64> = 0.12..=0.2;

/// Pillars: how many per square metre of arena (drawn uniformly; at least one pillar).
pub const PILLAR_DENSITY_PER_M2: std::ops::RangeInclusive<f64> = 3.0..=9.0;
/// Pillars: the most in one maze (below the rules' 200 obstacles).
pub const PILLAR_MAX_COUNT: u32 = 150;
/// Pillars: each side of a pillar, metres (drawn independently: squares and bars).
pub const PILLAR_SIDE_M: std::ops::RangeInclusive<f64> = 0.05..=0.2;
/// Pillars: rotation, whole degrees from 0 up to this (exclusive).
pub const PILLAR_MAX_ROTATION_DEG: u32 = 90;
/// Pillars: least gap between two pillars' circumscribed circles, and between a circle and the
/// arena's walls, metres (the robot passes between any two).
pub const PILLAR_CLEARANCE_M: f64 = 0.1;
/// Pillars: tries to place one pillar before it is left out.
pub const PILLAR_PLACEMENT_TRIES: u32 = 50;

/// Rooms: the least side of a room, metres (sets how many rooms fit along a side).
pub const ROOM_MIN_SIDE_M: f64 = 0.3;
/// Rooms: the most rooms along one side (a 4 × 4 grid has at most 30 wall pieces).
pub const ROOM_MAX_PER_SIDE: u32 = 4;
/// Rooms: how far each inner wall line may move from even spacing, as a share of the even
/// room side.
pub const ROOM_JITTER_FRACTION: f64 = 0.1;
/// Rooms: the chance that a wall between two rooms has a door even though the rooms are
/// already connected (doors on a random spanning tree connect them all; these add loops).
pub const ROOM_EXTRA_DOOR_PROBABILITY: f64 = 0.25;
/// Rooms: door width, metres (narrowed to fit a short wall).
pub const DOOR_WIDTH_M: std::ops::RangeInclusive<f64> = 0.12..=0.18;
/// Rooms: least distance from a door to the crossing wall at the end of its wall, metres.
pub const DOOR_CORNER_MARGIN_M: f64 = 0.01;

/// The text before the way's length in a generated maze's description (see
/// [`Maze::shortest_way_m`]).
pub(super) const WAY_LABEL: &str = "shortest way into the emitter's range: ";

/// The bounds a [`GeneratorSpec`] is checked against (besides the consistency rules of
/// [`GeneratorSpec::problems`]).
pub mod spec_bounds {
    use std::ops::RangeInclusive;

    use super::bounds;

    /// Arena side, metres: from 0.8 m (two rooms or corridors, and room for the default
    /// start–emitter distance) up to the maze rules' largest.
    pub const SIDE_M: RangeInclusive<f64> = 0.8..=*bounds::ARENA_SIDE_M.end();
    /// Episode length, simulated seconds: the maze rules' bounds.
    pub const TIME_LIMIT_SECS: RangeInclusive<f64> = bounds::TIME_LIMIT_SECS;
    /// Emitter range, metres: the maze rules' bounds.
    pub const EMITTER_RANGE_M: RangeInclusive<f64> = bounds::EMITTER_RANGE_M;
    /// Least distance between start and emitter, metres.
    pub const MIN_START_EMITTER_DISTANCE_M: RangeInclusive<f64> = 0.0..=15.0;
    /// Least way into the emitter's range, metres.
    pub const MIN_WAY_M: RangeInclusive<f64> = 0.0..=100.0;
}

/// Which layout.
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize, clap::ValueEnum,
)]
#[serde(rename_all = "lowercase")]
pub enum MazeKind {
    /// Parallel partitions across the arena, each from one wall with a gap at the other (the
    /// S-maze's kind); the start and the emitter are in different corridors.
    Partitions,
    /// Rectangular pillars, rotated, scattered over open floor.
    Pillars,
    /// A grid of rooms whose walls have doors on a random spanning tree (every room reachable)
    /// and a few more; the start and the emitter are in different rooms.
    Rooms,
    /// One of the three above per maze, drawn from the maze's seed.
    #[default]
    Mixed,
}

impl MazeKind {
    /// The layouts `Mixed` draws from, in the order of its draw.
    pub const LAYOUTS: [Self; 3] = [Self::Partitions, Self::Pillars, Self::Rooms];

    /// The name used in files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Self::Partitions => "partitions",
            Self::Pillars => "pillars",
            Self::Rooms => "rooms",
            Self::Mixed => "mixed",
        }
    }
}

impl std::fmt::Display for MazeKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// What to generate: a layout kind, the arena, the episode and the emitter. In an experiment
/// file it is a TOML table (`[evolution.generated]`); unknown keys are refused and every
/// number is checked by [`GeneratorSpec::problems`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GeneratorSpec {
    /// The layout (default: mixed).
    #[serde(default)]
    pub kind: MazeKind,
    /// Arena width along x, metres (default 1 m, the paper's; [`spec_bounds::SIDE_M`]; rounded
    /// to 0.2 mm).
    #[serde(default = "default_side_m")]
    pub width_m: f64,
    /// Arena height along y, metres (as `width_m`).
    #[serde(default = "default_side_m")]
    pub height_m: f64,
    /// The mazes' episode length, simulated seconds (default 60 s, the paper's); it bounds the
    /// way (see [`GeneratorSpec::max_way_m`]).
    #[serde(default = "default_time_limit_secs")]
    pub time_limit_secs: f64,
    /// The emitter's range, metres (default 0.3 m, the paper's).
    #[serde(default = "default_emitter_range_m")]
    pub emitter_range_m: f64,
    /// Least straight-line distance from the robot's start to the emitter, metres (default
    /// 0.6 m: out of hearing by as much again as the paper's range); more than the emitter's
    /// range.
    #[serde(default = "default_min_start_emitter_distance_m")]
    pub min_start_emitter_distance_m: f64,
    /// Least length of the way into the emitter's range, metres (default 0.5 m: the layout has
    /// to matter; at most [`GeneratorSpec::max_way_m`]).
    #[serde(default = "default_min_way_m")]
    pub min_way_m: f64,
}

fn default_side_m() -> f64 {
    1.0
}

fn default_time_limit_secs() -> f64 {
    PAPER_TIME_LIMIT_SECS
}

fn default_emitter_range_m() -> f64 {
    PAPER_EMITTER_RANGE_M
}

fn default_min_start_emitter_distance_m() -> f64 {
    0.6
}

fn default_min_way_m() -> f64 {
    0.5
}

impl Default for GeneratorSpec {
    fn default() -> Self {
        Self {
            kind: MazeKind::default(),
            width_m: default_side_m(),
            height_m: default_side_m(),
            time_limit_secs: default_time_limit_secs(),
            emitter_range_m: default_emitter_range_m(),
            min_start_emitter_distance_m: default_min_start_emitter_distance_m(),
            min_way_m: default_min_way_m(),
        }
    }
}

impl GeneratorSpec {
    /// The longest accepted way into the emitter's range, metres:
    /// [`MAX_WAY_FRACTION_OF_REACH`] × time limit × the Khepera's top speed.
    pub fn max_way_m(&self) -> f64 {
        MAX_WAY_FRACTION_OF_REACH
            * self.time_limit_secs
            * KheperaGeometry::default().max_speed_m_per_s()
    }

    /// Every rule the spec breaks, in words naming the field (empty when it can be used).
    pub fn problems(&self) -> Vec<String> {
        let mut out = Vec::new();
        let sides_ok = check_range(&mut out, "width_m", self.width_m, spec_bounds::SIDE_M, "m")
            & check_range(
                &mut out,
                "height_m",
                self.height_m,
                spec_bounds::SIDE_M,
                "m",
            );
        let time_ok = check_range(
            &mut out,
            "time_limit_secs",
            self.time_limit_secs,
            spec_bounds::TIME_LIMIT_SECS,
            "s",
        );
        let range_ok = check_range(
            &mut out,
            "emitter_range_m",
            self.emitter_range_m,
            spec_bounds::EMITTER_RANGE_M,
            "m",
        );
        let distance_ok = check_range(
            &mut out,
            "min_start_emitter_distance_m",
            self.min_start_emitter_distance_m,
            spec_bounds::MIN_START_EMITTER_DISTANCE_M,
            "m",
        );
        let min_way_ok = check_range(
            &mut out,
            "min_way_m",
            self.min_way_m,
            spec_bounds::MIN_WAY_M,
            "m",
        );
        if time_ok && min_way_ok && self.min_way_m > self.max_way_m() {
            out.push(format!(
                "min_way_m ({} m) is more than the {:.3} m a time limit of {} s allows; raise time_limit_secs",
                self.min_way_m,
                self.max_way_m(),
                self.time_limit_secs
            ));
        }
        let d = self.min_start_emitter_distance_m;
        if range_ok && distance_ok && d <= self.emitter_range_m {
            out.push(format!(
                "min_start_emitter_distance_m ({d} m) must be more than emitter_range_m ({} m): the robot starts out of the emitter's range",
                self.emitter_range_m
            ));
        }
        if sides_ok && distance_ok {
            let margin_m = start_clearance_m();
            let diagonal_m = norm(
                self.width_m - 2.0 * margin_m,
                self.height_m - 2.0 * margin_m,
            );
            if d > diagonal_m {
                out.push(format!(
                    "min_start_emitter_distance_m ({d} m) is more than a {} × {} m arena allows ({diagonal_m:.3} m)",
                    self.width_m, self.height_m
                ));
            }
        }
        if time_ok && range_ok && distance_ok && d - self.emitter_range_m > self.max_way_m() {
            out.push(format!(
                "no way can be short enough: a start {d} m from the emitter is {:.3} m from its range, more than the {:.3} m allowed by a time limit of {} s ({MAX_WAY_FRACTION_OF_REACH} × the limit × {} m/s); raise time_limit_secs",
                d - self.emitter_range_m,
                self.max_way_m(),
                self.time_limit_secs,
                KheperaGeometry::default().max_speed_m_per_s()
            ));
        }
        out
    }
}

/// One generated maze and what the generator knows of it.
#[derive(Clone, Debug, PartialEq)]
pub struct GeneratedMaze {
    /// The maze, named `<layout>-<seed>`, its description saying how it was drawn, its
    /// shortest way recorded in [`Maze::shortest_way_m`].
    pub maze: Maze,
    /// The layout it has (for a mixed spec: the one drawn).
    pub layout: MazeKind,
    /// Draws it took (1 when the first was accepted).
    pub attempts: u32,
}

impl GeneratedMaze {
    /// Its shortest way into the emitter's range on the geodesic grid, metres.
    pub fn way_m(&self) -> f64 {
        self.maze.shortest_way_m.unwrap_or(f64::NAN)
    }
}

/// Why no maze came out.
#[derive(Debug, thiserror::Error)]
pub enum GenerateError {
    /// The spec breaks a rule.
    #[error("maze generator: {problems}", problems = .problems.join("; "))]
    InvalidSpec {
        /// Every rule it breaks.
        problems: Vec<String>,
    },
    /// Every draw was rejected.
    #[error(
        "maze generator: no {layout} maze of seed {seed} passed in {attempts} draws (the last: {last_rejection}); a longer time limit, a larger arena or a shorter start–emitter distance may help"
    )]
    Unsolvable {
        /// The layout tried.
        layout: MazeKind,
        /// The maze's seed.
        seed: u64,
        /// Draws made ([`MAX_ATTEMPTS`]).
        attempts: u32,
        /// Why the last draw was rejected.
        last_rejection: String,
    },
}

/// The clearance the start needs from every obstacle and wall: the robot's radius and a margin.
pub(super) fn start_clearance_m() -> f64 {
    KheperaGeometry::default().body_radius_m + START_CLEARANCE_M
}

/// `√(dx² + dy²)` with IEEE's correctly rounded square root (unlike `hypot`, the same on
/// every platform).
pub(super) fn norm(dx: f64, dy: f64) -> f64 {
    (dx * dx + dy * dy).sqrt()
}
