//! Random mazes drawn from a seed — partitions, pillars, rooms with doors — each valid by the `check-maze` rules and solvable well within its time limit: for `generate-mazes` and for training on fresh mazes during evolution.
//!
//! A maze depends only on its [`GeneratorSpec`] and its seed ([`generate`]); a set of mazes
//! takes one seed per maze from a set seed ([`maze_seed`]). Layouts are built on a grid of
//! whole ticks of 0.1 mm from integer draws of ChaCha8 streams (no floating-point layout, no
//! trigonometry), so the same seed gives the same maze bit for bit on every machine (with the
//! one caveat below), and every number written is exact to 0.1 mm. A draw is accepted when it passes [`Maze::problems`] and
//! its shortest way into the emitter's range — on the 2 cm grid of [`super::geodesic`], for a
//! robot of the Khepera's radius — is at least the spec's `min_way_m`, at most
//! [`MAX_WAY_FRACTION_OF_REACH`] of what the robot covers in the time limit at full wheel
//! speed, and well-conditioned (see [`CONDITIONING_RANGE_STEP_M`]); a rejected draw is retried
//! with a derived seed, at most [`MAX_ATTEMPTS`] times, then [`generate`] returns
//! [`GenerateError::Unsolvable`].
//!
//! The layout uses no floating-point function beyond IEEE's correctly rounded `+ − × ÷ √`. The
//! checks it must pass are the maze rules' own (`Maze::problems`, the grid of `geodesic`),
//! which call the platform's `hypot`, `sin` and `cos`: a last-bit difference between two
//! platforms' libm could change a maze only if a grid cell's centre lay within about 1e-16 m
//! of the robot's radius from an obstacle or of the emitter's range.

use serde::{Deserialize, Serialize};

use super::{Arena, Emitter, Maze, Obstacle, PAPER_EMITTER_RANGE_M, PAPER_TIME_LIMIT_SECS};
use super::{PAPER_WALL_HEIGHT_M, StartPose, bounds, check_range, geodesic::GEODESIC_CELL_M};
use crate::model::rng::{SimRng, derive_seed, rng_from_seed};
use crate::model::robot::KheperaGeometry;
use rand::RngExt;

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
/// [`recorded_way_m`]).
pub const WAY_LABEL: &str = "shortest way into the emitter's range: ";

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
    /// The maze, named `<layout>-<seed>`, its description saying how it was drawn and its
    /// shortest way (see [`recorded_way_m`]).
    pub maze: Maze,
    /// The layout it has (for a mixed spec: the one drawn).
    pub layout: MazeKind,
    /// Its shortest way into the emitter's range on the 2 cm grid, metres.
    pub way_m: f64,
    /// Draws it took (1 when the first was accepted).
    pub attempts: u32,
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

/// The seed of maze `index` of a set drawn from `set_seed` (as `generate-mazes` numbers its
/// files): each maze depends on its own index only, whatever the set's size.
pub fn maze_seed(set_seed: u64, index: u64) -> u64 {
    derive_seed(set_seed, &[index])
}

/// Path element of the stream that picks a mixed spec's layout.
const KIND_STREAM: u64 = 0;
/// Path element of the streams of the draws (then the draw's number).
const DRAW_STREAM: u64 = 1;

/// One maze of `spec` from `seed`: valid by [`Maze::problems`] and solvable within
/// [`GeneratorSpec::max_way_m`]. The same spec and seed give the same maze on every machine. A
/// mixed spec draws its layout once per seed, so a mixed maze equals the maze of the drawn
/// layout with the same seed, and rejected draws do not tilt the mix towards easy layouts.
///
/// # Errors
/// [`GenerateError::InvalidSpec`] when the spec breaks a rule; [`GenerateError::Unsolvable`]
/// when [`MAX_ATTEMPTS`] draws are all rejected.
pub fn generate(spec: &GeneratorSpec, seed: u64) -> Result<GeneratedMaze, GenerateError> {
    let problems = spec.problems();
    if !problems.is_empty() {
        return Err(GenerateError::InvalidSpec { problems });
    }
    let layout = match spec.kind {
        MazeKind::Mixed => {
            let mut rng = rng_from_seed(derive_seed(seed, &[KIND_STREAM]));
            MazeKind::LAYOUTS[rng.random_range(0..MazeKind::LAYOUTS.len() as u32) as usize]
        }
        kind => kind,
    };
    let mut last_rejection = String::new();
    for attempt in 0..MAX_ATTEMPTS {
        let mut rng = rng_from_seed(derive_seed(seed, &[DRAW_STREAM, u64::from(attempt)]));
        match draw(spec, layout, seed, attempt, &mut rng) {
            Ok(generated) => return Ok(generated),
            Err(why) => last_rejection = why,
        }
    }
    Err(GenerateError::Unsolvable {
        layout,
        seed,
        attempts: MAX_ATTEMPTS,
        last_rejection,
    })
}

/// `count` mazes of `spec`, maze `k` from [`maze_seed`]`(set_seed, k)`, in index order.
///
/// # Errors
/// The first maze's error, as [`generate`].
pub fn generate_set(
    spec: &GeneratorSpec,
    set_seed: u64,
    count: usize,
) -> Result<Vec<GeneratedMaze>, GenerateError> {
    (0..count as u64)
        .map(|k| generate(spec, maze_seed(set_seed, k)))
        .collect()
}

/// The way's length a generated maze's description records, metres (`None` when it records
/// none).
pub fn recorded_way_m(description: &str) -> Option<f64> {
    let (_, after) = description.split_once(WAY_LABEL)?;
    after.split_once(" m")?.0.parse().ok()
}

/// Ticks (layout units) per metre: layouts are built on whole ticks of 0.1 mm.
const TICKS_PER_M: f64 = 10_000.0;

fn metres(ticks: i64) -> f64 {
    ticks as f64 / TICKS_PER_M
}

/// A length in whole ticks, rounded to an even number so that a rectangle between two such
/// edges has its centre on a whole tick.
fn even_ticks(length_m: f64) -> i64 {
    2 * (length_m * TICKS_PER_M / 2.0).round() as i64
}

/// An even tick drawn uniformly from `[lo, hi]`; `None` when there is none.
fn even_in(rng: &mut SimRng, lo: i64, hi: i64) -> Option<i64> {
    let (lo, hi) = ((lo + 1).div_euclid(2), hi.div_euclid(2));
    (lo <= hi).then(|| 2 * rng.random_range(lo..=hi))
}

/// An even length drawn uniformly from a range in metres.
fn even_length(rng: &mut SimRng, range_m: &std::ops::RangeInclusive<f64>) -> i64 {
    let (lo, hi) = (even_ticks(*range_m.start()), even_ticks(*range_m.end()));
    even_in(rng, lo, hi).unwrap_or(lo)
}

fn start_clearance_m() -> f64 {
    KheperaGeometry::default().body_radius_m + START_CLEARANCE_M
}

/// `√(dx² + dy²)` with IEEE's correctly rounded square root (unlike `hypot`, the same on
/// every platform).
fn norm(dx: f64, dy: f64) -> f64 {
    (dx * dx + dy * dy).sqrt()
}

/// Where the start or the emitter may go: the rectangle `[lo, hi]`, ticks.
#[derive(Clone, Copy, Debug)]
struct Region {
    lo_t: [i64; 2],
    hi_t: [i64; 2],
}

/// An obstacle of the layout, ticks.
#[derive(Clone, Copy, Debug)]
struct Block {
    /// Centre, ticks.
    center_t: [i64; 2],
    /// Full sides, ticks.
    size_t: [i64; 2],
    /// Rotation, whole degrees counter-clockwise.
    rotation_deg: u32,
}

impl Block {
    /// The axis-aligned rectangle `[x0, x1] × [y0, y1]` (edges on even ticks).
    fn from_edges(x0: i64, y0: i64, x1: i64, y1: i64) -> Self {
        Self {
            center_t: [(x0 + x1) / 2, (y0 + y1) / 2],
            size_t: [x1 - x0, y1 - y0],
            rotation_deg: 0,
        }
    }

    /// Half its diagonal: the radius of its circumscribed circle, ticks.
    fn circumradius_t(&self) -> f64 {
        0.5 * norm(self.size_t[0] as f64, self.size_t[1] as f64)
    }

    /// A lower bound on the distance from a point to it, ticks: exact when it is not rotated,
    /// the distance to its circumscribed circle when it is (no trigonometry).
    fn clearance_t(&self, point_t: [f64; 2]) -> f64 {
        let dx = point_t[0] - self.center_t[0] as f64;
        let dy = point_t[1] - self.center_t[1] as f64;
        if self.rotation_deg == 0 {
            let qx = (dx.abs() - self.size_t[0] as f64 / 2.0).max(0.0);
            let qy = (dy.abs() - self.size_t[1] as f64 / 2.0).max(0.0);
            norm(qx, qy)
        } else {
            (norm(dx, dy) - self.circumradius_t()).max(0.0)
        }
    }

    fn obstacle(&self) -> Obstacle {
        Obstacle {
            center_m: self.center_t.map(metres),
            size_m: self.size_t.map(metres),
            rotation_deg: f64::from(self.rotation_deg),
        }
    }
}

/// A layout before the start and the emitter are placed.
struct Layout {
    /// Arena sides, ticks (even).
    arena_t: [i64; 2],
    /// The obstacles.
    blocks: Vec<Block>,
    /// Where the emitter may go.
    emitter_region: Region,
    /// Where the start may go.
    start_region: Region,
    /// What was drawn, in words, for the description.
    summary: String,
}

impl Layout {
    /// Distance from a point to the nearest wall or obstacle (a lower bound), ticks.
    fn clearance_t(&self, p: [f64; 2]) -> f64 {
        let to_wall = p[0]
            .min(p[1])
            .min(self.arena_t[0] as f64 - p[0])
            .min(self.arena_t[1] as f64 - p[1]);
        self.blocks
            .iter()
            .map(|b| b.clearance_t(p))
            .fold(to_wall, f64::min)
    }
}

/// One draw: a layout, the emitter and the start placed in it, then the checks.
fn draw(
    spec: &GeneratorSpec,
    layout_kind: MazeKind,
    seed: u64,
    attempt: u32,
    rng: &mut SimRng,
) -> Result<GeneratedMaze, String> {
    let arena_t = [even_ticks(spec.width_m), even_ticks(spec.height_m)];
    let layout = match layout_kind {
        MazeKind::Partitions => partitions(arena_t, spec.max_way_m(), rng),
        MazeKind::Pillars => pillars(arena_t, rng),
        MazeKind::Rooms | MazeKind::Mixed => rooms(arena_t, rng),
    };
    let radius_m = KheperaGeometry::default().body_radius_m;
    let max_way_m = spec.max_way_m();
    let emitter_clearance_t = EMITTER_CLEARANCE_M * TICKS_PER_M;
    let emitter_t = place_point(rng, &layout.emitter_region, POINT_PLACEMENT_TRIES, |p| {
        layout.clearance_t(p) >= emitter_clearance_t
    })
    .ok_or("no free place for the emitter")?;
    let start_clearance_t = start_clearance_m() * TICKS_PER_M;
    let min_distance_t = spec.min_start_emitter_distance_m * TICKS_PER_M;
    let max_distance_t = (max_way_m + spec.emitter_range_m) * TICKS_PER_M;
    let start_t = place_point(rng, &layout.start_region, POINT_PLACEMENT_TRIES, |p| {
        let d = norm(p[0] - emitter_t[0] as f64, p[1] - emitter_t[1] as f64);
        (min_distance_t..=max_distance_t).contains(&d) && layout.clearance_t(p) >= start_clearance_t
    })
    .ok_or("no free place for the start at the distance asked from the emitter")?;
    let heading_deg = rng.random_range(0..360u32);
    let mut maze = Maze {
        name: format!("{layout_kind}-{seed}"),
        description: String::new(),
        arena: Arena {
            width_m: metres(arena_t[0]),
            height_m: metres(arena_t[1]),
            wall_height_m: PAPER_WALL_HEIGHT_M,
        },
        obstacles: layout.blocks.iter().map(Block::obstacle).collect(),
        emitter: Emitter {
            position_m: emitter_t.map(metres),
            range_m: spec.emitter_range_m,
        },
        robot_start: StartPose {
            position_m: start_t.map(metres),
            heading_deg: f64::from(heading_deg),
        },
        time_limit_secs: spec.time_limit_secs,
    };
    // The checks, cheapest and likeliest to reject first; each grid costs the same.
    let way_m = maze.shortest_way_to_range_m(radius_m);
    if way_m > max_way_m {
        return Err(format!(
            "its shortest way, {way_m:.3} m, is longer than {max_way_m:.3} m"
        ));
    }
    if way_m < spec.min_way_m {
        return Err(format!(
            "its shortest way, {way_m:.3} m, is shorter than {} m",
            spec.min_way_m
        ));
    }
    let mut wider = maze.clone();
    wider.emitter.range_m += CONDITIONING_RANGE_STEP_M;
    let shortening_m = way_m - wider.shortest_way_to_range_m(radius_m);
    if shortening_m > CONDITIONING_MAX_SHORTENING_M {
        return Err(format!(
            "its way is ill-conditioned: {shortening_m:.3} m shorter with a range {CONDITIONING_RANGE_STEP_M} m longer (a wall leaves a sliver of the range thinner than the grid)"
        ));
    }
    let problems = maze.problems();
    if !problems.is_empty() {
        return Err(problems.join("; "));
    }
    maze.description = format!(
        "Generated by rf-homing generate-mazes ({layout_kind}, seed {seed}, draw {} of at most {MAX_ATTEMPTS}): {}. The {WAY_LABEL}{way_m:.3} m for a robot of {radius_m} m radius ({} cm grid); drawn to be from {} m to {max_way_m:.3} m ({MAX_WAY_FRACTION_OF_REACH} × {} s × {} m/s).",
        attempt + 1,
        layout.summary,
        GEODESIC_CELL_M * 100.0,
        spec.min_way_m,
        spec.time_limit_secs,
        KheperaGeometry::default().max_speed_m_per_s(),
    );
    Ok(GeneratedMaze {
        maze,
        layout: layout_kind,
        way_m,
        attempts: attempt + 1,
    })
}

/// A point of whole ticks drawn uniformly in a region until `accept` takes one, at most `tries`
/// times.
fn place_point(
    rng: &mut SimRng,
    region: &Region,
    tries: u32,
    accept: impl Fn([f64; 2]) -> bool,
) -> Option<[i64; 2]> {
    let Region { lo_t: lo, hi_t: hi } = *region;
    if lo[0] > hi[0] || lo[1] > hi[1] {
        return None;
    }
    (0..tries).find_map(|_| {
        let p = [
            rng.random_range(lo[0]..=hi[0]),
            rng.random_range(lo[1]..=hi[1]),
        ];
        accept(p.map(|v| v as f64)).then_some(p)
    })
}

/// Partitions across the longer side (either, for a square), at random places at least
/// [`PARTITION_MIN_PITCH_M`] apart, each from a random one of the two walls it joins, leaving a
/// gap at the other; the emitter and the start in two different corridors, with no more
/// partitions between them than a way of `max_way_m` can go round (each crossing taken as half
/// the partitions' length).
fn partitions(arena_t: [i64; 2], max_way_m: f64, rng: &mut SimRng) -> Layout {
    // Work in (along, across): partitions stand at positions along the `along` axis.
    let along_axis = match arena_t[0].cmp(&arena_t[1]) {
        std::cmp::Ordering::Greater => 0,
        std::cmp::Ordering::Less => 1,
        std::cmp::Ordering::Equal => rng.random_range(0..2usize),
    };
    let (length_t, across_t) = (arena_t[along_axis], arena_t[1 - along_axis]);
    let pitch_t = even_ticks(PARTITION_MIN_PITCH_M);
    let fit = u32::try_from(length_t / pitch_t - 1).unwrap_or(0);
    let count = rng.random_range(1..=fit.clamp(1, PARTITION_MAX_COUNT));
    // Spread the slack beyond the least pitches at random: sorted draws in [0, slack].
    let slack_t = (length_t - i64::from(count + 1) * pitch_t).max(0);
    let mut offsets_t: Vec<i64> = (0..count)
        .map(|_| even_in(rng, 0, slack_t).unwrap_or(0))
        .collect();
    offsets_t.sort_unstable();
    let thickness_t = even_ticks(WALL_THICKNESS_M);
    let half_t = thickness_t / 2;
    let to_arena = |along: [i64; 2], across: [i64; 2]| {
        // Edges (lo, hi) along each axis, mapped back to (x, y).
        let (x, y) = if along_axis == 0 {
            (along, across)
        } else {
            (across, along)
        };
        Region {
            lo_t: [x[0], y[0]],
            hi_t: [x[1], y[1]],
        }
    };
    let mut blocks = Vec::new();
    let mut gaps_m = Vec::new();
    let mut positions_t = Vec::new();
    for (i, offset_t) in offsets_t.iter().enumerate() {
        let at_t = (i as i64 + 1) * pitch_t + offset_t;
        let gap_t = even_length(rng, &PARTITION_GAP_M);
        let across = if rng.random_bool(0.5) {
            [0, across_t - gap_t]
        } else {
            [gap_t, across_t]
        };
        let r = to_arena([at_t - half_t, at_t + half_t], across);
        blocks.push(Block::from_edges(
            r.lo_t[0], r.lo_t[1], r.hi_t[0], r.hi_t[1],
        ));
        gaps_m.push(format!("{:.3}", metres(gap_t)));
        positions_t.push(at_t);
    }
    // Corridors between the walls and partitions.
    let mut edges_t = vec![0];
    for at_t in &positions_t {
        edges_t.extend([at_t - half_t, at_t + half_t]);
    }
    edges_t.push(length_t);
    let corridors: Vec<Region> = edges_t
        .chunks(2)
        .map(|c| to_arena([c[0], c[1]], [0, across_t]))
        .collect();
    let most_between = ((2.0 * max_way_m / metres(across_t)).floor() as usize).max(1);
    let emitter_k = rng.random_range(0..corridors.len() as u32) as usize;
    let candidates: Vec<usize> = (0..corridors.len())
        .filter(|&k| k != emitter_k && k.abs_diff(emitter_k) <= most_between)
        .collect();
    let start_k = match candidates.len() {
        0 => (emitter_k + 1) % corridors.len(),
        n => candidates[rng.random_range(0..n as u32) as usize],
    };
    let axis_name = if along_axis == 0 { "x" } else { "y" };
    Layout {
        arena_t,
        blocks,
        emitter_region: corridors[emitter_k],
        start_region: corridors[start_k],
        summary: format!(
            "{count} partition{s} {WALL_THICKNESS_M} m thick across the arena at {axis_name} = {at} m, each from one wall leaving a gap at the other ({gaps} m), at least {PARTITION_MIN_PITCH_M} m apart; the start and the emitter in different corridors",
            s = if count == 1 { "" } else { "s" },
            at = positions_t
                .iter()
                .map(|&t| format!("{:.3}", metres(t)))
                .collect::<Vec<_>>()
                .join(", "),
            gaps = gaps_m.join(", "),
        ),
    }
}

/// Pillars at random places with random sides and rotations, kept
/// [`PILLAR_CLEARANCE_M`] apart and from the walls; the start and the emitter anywhere free.
fn pillars(arena_t: [i64; 2], rng: &mut SimRng) -> Layout {
    let area_m2 = metres(arena_t[0]) * metres(arena_t[1]);
    let fewest = ((PILLAR_DENSITY_PER_M2.start() * area_m2).ceil() as u32).max(1);
    let most = ((PILLAR_DENSITY_PER_M2.end() * area_m2).floor() as u32).max(fewest);
    let wanted = rng.random_range(fewest..=most).min(PILLAR_MAX_COUNT);
    let clearance_t = PILLAR_CLEARANCE_M * TICKS_PER_M;
    let mut blocks: Vec<Block> = Vec::new();
    for _ in 0..wanted {
        let size_t = [
            even_length(rng, &PILLAR_SIDE_M),
            even_length(rng, &PILLAR_SIDE_M),
        ];
        let rotation_deg = rng.random_range(0..PILLAR_MAX_ROTATION_DEG);
        let mut pillar = Block {
            center_t: [0, 0],
            size_t,
            rotation_deg,
        };
        let reach_t = (pillar.circumradius_t() + clearance_t).ceil() as i64;
        let region = Region {
            lo_t: [reach_t; 2],
            hi_t: [arena_t[0] - reach_t, arena_t[1] - reach_t],
        };
        let spot = place_point(rng, &region, PILLAR_PLACEMENT_TRIES, |p| {
            blocks.iter().all(|b| {
                let d = norm(p[0] - b.center_t[0] as f64, p[1] - b.center_t[1] as f64);
                d - b.circumradius_t() - pillar.circumradius_t() >= clearance_t
            })
        });
        if let Some(center_t) = spot {
            pillar.center_t = center_t;
            blocks.push(pillar);
        }
    }
    let whole = Region {
        lo_t: [0, 0],
        hi_t: arena_t,
    };
    Layout {
        arena_t,
        summary: format!(
            "{} pillars (sides {:.2}–{:.2} m, rotated 0–{PILLAR_MAX_ROTATION_DEG}°, their circumscribed circles at least {PILLAR_CLEARANCE_M} m apart and from the walls); the start and the emitter anywhere free",
            blocks.len(),
            PILLAR_SIDE_M.start(),
            PILLAR_SIDE_M.end(),
        ),
        blocks,
        emitter_region: whole,
        start_region: whole,
    }
}

/// Two different indices below `n` (n ≥ 2), uniformly.
fn two_distinct(rng: &mut SimRng, n: usize) -> (usize, usize) {
    let n = u32::try_from(n).unwrap_or(u32::MAX).max(2);
    let a = rng.random_range(0..n);
    let b = (a + rng.random_range(1..n)) % n;
    (a as usize, b as usize)
}

/// A grid of rooms (wall lines evenly spaced, moved by up to [`ROOM_JITTER_FRACTION`]), doors
/// on a random spanning tree of the rooms (randomised Kruskal) and, with
/// [`ROOM_EXTRA_DOOR_PROBABILITY`], in other walls; the emitter and the start in two different
/// rooms.
fn rooms(arena_t: [i64; 2], rng: &mut SimRng) -> Layout {
    let thickness_t = even_ticks(WALL_THICKNESS_M);
    let half_t = thickness_t / 2;
    let per_side = |side_t: i64| {
        u32::try_from((metres(side_t) / ROOM_MIN_SIDE_M).floor() as i64)
            .unwrap_or(1)
            .clamp(1, ROOM_MAX_PER_SIDE)
    };
    let (most_cols, most_rows) = (per_side(arena_t[0]), per_side(arena_t[1]));
    let mut cols = rng.random_range(1..=most_cols);
    let mut rows = rng.random_range(1..=most_rows);
    if cols * rows == 1 {
        if most_cols >= most_rows {
            cols = most_cols.max(2);
        } else {
            rows = most_rows.max(2);
        }
    }
    // Wall lines: 0, the inner lines, the side.
    let mut lines = |n: u32, side_t: i64| -> Vec<i64> {
        let room_t = side_t / i64::from(n);
        let jitter_t = (ROOM_JITTER_FRACTION * room_t as f64) as i64;
        let mut at = vec![0];
        for i in 1..i64::from(n) {
            let even = i * room_t;
            at.push(even_in(rng, even - jitter_t, even + jitter_t).unwrap_or(even - even % 2));
        }
        at.push(side_t);
        at
    };
    let xs = lines(cols, arena_t[0]);
    let ys = lines(rows, arena_t[1]);
    let (cols_u, rows_u) = (cols as usize, rows as usize);
    let room = |c: usize, r: usize| r * cols_u + c;
    // Inner walls between neighbouring rooms: (room a, room b, vertical wall?, line, cell).
    let mut walls: Vec<(usize, usize, bool, usize, usize)> = Vec::new();
    for r in 0..rows_u {
        for c in 1..cols_u {
            walls.push((room(c - 1, r), room(c, r), true, c, r));
        }
    }
    for r in 1..rows_u {
        for c in 0..cols_u {
            walls.push((room(c, r - 1), room(c, r), false, r, c));
        }
    }
    // Randomised Kruskal: shuffle (Fisher–Yates on u32 draws), join rooms not yet joined.
    for i in (1..walls.len()).rev() {
        let j = rng.random_range(0..=i as u32) as usize;
        walls.swap(i, j);
    }
    let mut parent: Vec<usize> = (0..cols_u * rows_u).collect();
    // Door intervals per wall line: (vertical?, line) → [(lo, hi)] along the line.
    let mut doors: std::collections::BTreeMap<(bool, usize), Vec<[i64; 2]>> =
        std::collections::BTreeMap::new();
    let margin_t = even_ticks(DOOR_CORNER_MARGIN_M);
    let mut door_count = 0;
    for &(a, b, vertical, line, cell) in &walls {
        let (ra, rb) = (find(&mut parent, a), find(&mut parent, b));
        let joined = ra == rb;
        if !joined {
            parent[ra] = rb;
        }
        if joined && !rng.random_bool(ROOM_EXTRA_DOOR_PROBABILITY) {
            continue;
        }
        let span = if vertical { &ys } else { &xs };
        let lo_t = span[cell] + half_t + margin_t;
        let hi_t = span[cell + 1] - half_t - margin_t;
        let width_t = even_length(rng, &DOOR_WIDTH_M).min((hi_t - lo_t) / 2 * 2);
        let door_lo_t = match even_in(rng, lo_t, hi_t - width_t) {
            Some(t) if width_t > 0 => t,
            // A wall too short for a door (not with the constants above): leave it closed.
            _ => continue,
        };
        doors
            .entry((vertical, line))
            .or_default()
            .push([door_lo_t, door_lo_t + width_t]);
        door_count += 1;
    }
    // Each inner wall line from wall to wall, cut at its doors.
    let mut blocks = Vec::new();
    for (vertical, n, at, side_t) in [
        (true, cols_u, &xs, arena_t[1]),
        (false, rows_u, &ys, arena_t[0]),
    ] {
        for (line, &line_t) in at.iter().enumerate().take(n).skip(1) {
            let mut cuts = doors.remove(&(vertical, line)).unwrap_or_default();
            cuts.sort_unstable();
            let mut from_t = 0;
            for [lo_t, hi_t] in cuts.into_iter().chain([[side_t, side_t]]) {
                if lo_t > from_t {
                    let across = [line_t - half_t, line_t + half_t];
                    blocks.push(if vertical {
                        Block::from_edges(across[0], from_t, across[1], lo_t)
                    } else {
                        Block::from_edges(from_t, across[0], lo_t, across[1])
                    });
                }
                from_t = hi_t;
            }
        }
    }
    let region = |k: usize| {
        let (c, r) = (k % cols_u, k / cols_u);
        let inset = |at: &[i64], i: usize, n: usize| {
            let lo = if i == 0 { at[0] } else { at[i] + half_t };
            let hi = if i + 1 == n {
                at[n]
            } else {
                at[i + 1] - half_t
            };
            [lo, hi]
        };
        let (x, y) = (inset(&xs, c, cols_u), inset(&ys, r, rows_u));
        Region {
            lo_t: [x[0], y[0]],
            hi_t: [x[1], y[1]],
        }
    };
    let (emitter_k, start_k) = two_distinct(rng, cols_u * rows_u);
    Layout {
        arena_t,
        blocks,
        emitter_region: region(emitter_k),
        start_region: region(start_k),
        summary: format!(
            "{cols} × {rows} rooms, walls {WALL_THICKNESS_M} m thick, {door_count} door{s} {:.2}–{:.2} m wide (a random spanning tree of the rooms, and each other wall with chance {ROOM_EXTRA_DOOR_PROBABILITY}); the start and the emitter in different rooms",
            DOOR_WIDTH_M.start(),
            DOOR_WIDTH_M.end(),
            s = if door_count == 1 { "" } else { "s" },
        ),
    }
}

/// The representative of `k`'s set in a union–find forest (halving the path).
fn find(parent: &mut [usize], mut k: usize) -> usize {
    while parent[k] != k {
        parent[k] = parent[parent[k]];
        k = parent[k];
    }
    k
}
