//! Kheperax's maze and sensors in float32: the walls as segments (inside walls, then the four borders), the collision test, the two bumpers and the three lasers, each computed as Kheperax's XLA:CPU build computes it (docs/kheperax.md §2, §3.2, §9).

use std::f32::consts::{FRAC_PI_2, FRAC_PI_4, PI};

use super::numerics::floored_mod;
use crate::model::maze::Maze;

/// The robot's radius (`Robot.create_default_robot`).
pub const ROBOT_RADIUS: f32 = 0.015;

/// The three lasers' directions relative to the heading, radians.
pub const LASER_ANGLES_RAD: [f32; 3] = [-FRAC_PI_4, 0.0, FRAC_PI_4];

/// The lasers' reach, from the robot's centre (maze units).
pub const LASER_RANGE: f32 = 0.2;

/// What a laser reads with nothing within its reach in every Kheperax example
/// (`lasers_return_minus_one_if_out_of_range = True`).
pub const LASER_OUT_OF_RANGE: f32 = -1.0;

/// What a bumper reads when it fires, and when it does not.
pub const BUMPER_ON: f32 = 1.0;
/// See [`BUMPER_ON`].
pub const BUMPER_OFF: f32 = -1.0;

/// How far beyond the reach of a test a wall's bounding box must lie for the test to skip
/// the wall (maze units): a wall whose box is further than a laser's reach, or the robot's
/// radius, plus this from the robot's centre cannot be hit or touched, and the float32 tests
/// err by some 10⁻⁷ — so skipping it changes no bit.
const CULL_MARGIN: f32 = 1e-3;

/// A wall from `(x1, y1)` to `(x2, y2)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment {
    /// One end.
    pub x1: f32,
    /// One end.
    pub y1: f32,
    /// The other end.
    pub x2: f32,
    /// The other end.
    pub y2: f32,
}

/// A pose: the centre and the heading (radians, counter-clockwise from +x).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose32 {
    /// Centre.
    pub x: f32,
    /// Centre.
    pub y: f32,
    /// Heading.
    pub angle: f32,
}

/// How XLA compiled the laser kernel: in every Kheperax maze but `quad_standard` only the ray
/// end's y is fused and the squared distance's two squares are rounded apart; in
/// `quad_standard` (40 walls, a loop generated otherwise) both ends and the distance are fused.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum LaserCodegen {
    /// The common case.
    #[default]
    Narrow,
    /// `quad_standard`'s.
    Wide,
}

/// The most walls XLA compiled the narrow laser loop for in Kheperax's mazes (`quad_snake`'s
/// 32); `quad_standard`'s 40 got the wide one. Where between 33 and 40 the switch happens is
/// not known: no Kheperax maze has such a count.
pub const NARROW_LASER_LOOP_MAX_WALLS: usize = 32;

impl LaserCodegen {
    /// The laser loop XLA generates for a maze of `walls` walls, borders included.
    pub fn for_walls(walls: usize) -> Self {
        if walls > NARROW_LASER_LOOP_MAX_WALLS {
            Self::Wide
        } else {
            Self::Narrow
        }
    }
}

/// A maze as Kheperax's robot meets it.
#[derive(Clone, Debug, PartialEq)]
pub struct KheperaxWorld {
    /// Every wall: the inside walls in order, then the borders (bottom, left, top, right).
    walls: Vec<Segment>,
    /// The walls each test may reach from each part of the maze.
    near: NearWalls,
    /// Every wall in chunks of [`WALL_LANES`], for the lasers off the grid.
    lanes: Vec<WallLanes>,
    /// Where the robot starts.
    pub start: Pose32,
    /// What a laser reads beyond its reach.
    pub out_of_range: f32,
    /// The laser kernel's numerics.
    pub laser_codegen: LaserCodegen,
    /// Where this world's origin lies in the maze frame, metres: a position `(x, y)` here is
    /// `(x + origin_m[0], y + origin_m[1])` in the maze (zero but for a maze drawn in another
    /// frame, [`Maze::frame_origin_m`]).
    pub origin_m: [f64; 2],
}

impl Segment {
    /// Whether this wall's bounding box lies further than `reach` from `(x, y)` along x or y.
    #[inline(always)]
    fn beyond(&self, x: f32, y: f32, reach: f32) -> bool {
        x + reach < self.x1.min(self.x2)
            || x - reach > self.x1.max(self.x2)
            || y + reach < self.y1.min(self.y2)
            || y - reach > self.y1.max(self.y2)
    }
}

impl KheperaxWorld {
    /// A world of inside walls and the borders of the box `[min, max]` (Kheperax's `limits`).
    pub fn new(inside: Vec<Segment>, min: [f32; 2], max: [f32; 2], start: Pose32) -> Self {
        let mut walls = inside;
        let [x0, y0] = min;
        let [x1, y1] = max;
        walls.extend([
            Segment {
                x1: x0,
                y1: y0,
                x2: x1,
                y2: y0,
            },
            Segment {
                x1: x0,
                y1: y0,
                x2: x0,
                y2: y1,
            },
            Segment {
                x1: x0,
                y1,
                x2: x1,
                y2: y1,
            },
            Segment {
                x1,
                y1,
                x2: x1,
                y2: y0,
            },
        ]);
        Self {
            near: NearWalls::new(&walls),
            lanes: WallLanes::chunks(&walls),
            walls,
            start,
            out_of_range: LASER_OUT_OF_RANGE,
            laser_codegen: LaserCodegen::default(),
            origin_m: [0.0, 0.0],
        }
    }

    /// A maze file as Kheperax's robot meets it: its walls of no thickness, each obstacle's
    /// four sides, and the arena's borders, in the frame the maze was drawn in
    /// ([`Maze::frame_origin_m`]; positions go back to the maze frame with
    /// [`Self::to_maze_m`]).
    pub fn from_maze(maze: &Maze) -> Self {
        let [ox, oy] = maze.frame_origin_m.unwrap_or([0.0, 0.0]);
        let at = |p: [f64; 2]| [(p[0] + ox) as f32, (p[1] + oy) as f32];
        let seg = |a: [f64; 2], b: [f64; 2]| {
            let ([x1, y1], [x2, y2]) = (at(a), at(b));
            Segment { x1, y1, x2, y2 }
        };
        let mut inside: Vec<Segment> = maze.walls.iter().map(|w| seg(w.from_m, w.to_m)).collect();
        for o in &maze.obstacles {
            let c = o.corners_m();
            for k in 0..4 {
                inside.push(seg(c[k], c[(k + 1) % 4]));
            }
        }
        let s = maze.robot_start;
        let [x, y] = at(s.position_m);
        let mut world = Self::new(
            inside,
            at([0.0, 0.0]),
            at([maze.arena.width_m, maze.arena.height_m]),
            Pose32 {
                x,
                y,
                angle: s.heading_deg.to_radians() as f32,
            },
        );
        world.origin_m = [-ox, -oy];
        world.laser_codegen = LaserCodegen::for_walls(world.walls.len());
        world
    }

    /// Every wall: the inside walls in order, then the borders (bottom, left, top, right).
    pub fn walls(&self) -> &[Segment] {
        &self.walls
    }

    /// The walls the robot's disc may touch at `p`: a list that holds, in their order, every
    /// wall within the robot's radius of `p` (and perhaps a few more; every wall off the grid).
    #[inline(always)]
    pub(super) fn touchable_walls(&self, p: Pose32) -> &[Segment] {
        self.near.touch(&self.walls, p)
    }

    /// A position of this world in the maze frame, metres.
    pub fn to_maze_m(&self, x: f32, y: f32) -> [f64; 2] {
        [
            f64::from(x) + self.origin_m[0],
            f64::from(y) + self.origin_m[1],
        ]
    }

    /// Whether the disc at `p` touches a wall (`distance ≤ radius`, Kheperax's
    /// `Disk.collides`), and the two bumpers there (`distance < radius`, at a relative angle in
    /// `(−π/2, 0]` for the first, `[0, π/2)` for the second).
    #[inline(always)]
    pub fn collides_and_bumpers(&self, p: Pose32) -> (bool, [f32; 2]) {
        let mut collides = false;
        let (mut first, mut second) = (false, false);
        for w in self.touchable_walls(p) {
            if w.beyond(p.x, p.y, ROBOT_RADIUS + CULL_MARGIN) {
                continue;
            }
            let (ex, ey) = (w.x2 - w.x1, w.y2 - w.y1);
            let num = (p.x - w.x1).mul_add(ex, (p.y - w.y1) * ey);
            let den = ex.mul_add(ex, ey * ey);
            let u = (num / den).clamp(0.0, 1.0);
            let (qx, qy) = (u.mul_add(ex, w.x1), u.mul_add(ey, w.y1));
            let (vx, vy) = (qx - p.x, qy - p.y);
            let dist = (vx * vx + vy * vy).sqrt();
            collides |= dist <= ROBOT_RADIUS;
            if dist < ROBOT_RADIUS {
                let diff = floored_mod(vy.atan2(vx) - p.angle + PI, 2.0 * PI) - PI;
                first |= diff <= 0.0 && diff > -FRAC_PI_2; // (−π/2, 0]
                second |= (0.0..FRAC_PI_2).contains(&diff);
            }
        }
        let bumper = |on: bool| if on { BUMPER_ON } else { BUMPER_OFF };
        (collides, [bumper(first), bumper(second)])
    }

    /// The three lasers at `p`: the distance from the centre to the nearest wall each ray
    /// crosses within [`LASER_RANGE`], or [`Self::out_of_range`]. Only the walls of the
    /// pose's cell are tested, [`WALL_LANES`] at a time, and the side of each wall the centre
    /// lies on, the same for the three rays, is found once: the same bits as testing every wall
    /// with every ray (a wall out of reach is never crossed, and a minimum does not depend on
    /// the order).
    #[inline(always)]
    pub fn lasers(&self, p: Pose32) -> [f32; 3] {
        let (x1, y1) = (p.x, p.y);
        // Indexed loops, not array maps or iterator adapters: they inline into the episode's
        // FMA build (`super::fused`), where an outlined closure would call `fmaf` again.
        let mut rays = [(0.0, 0.0, 0.0, 0.0, 0.0); 3];
        let mut r = 0;
        while r < rays.len() {
            rays[r] = self.ray(p, r);
            r += 1;
        }
        let mut nearest = [f32::INFINITY; 3];
        for c in self.near.seen_lanes(&self.lanes, p) {
            // Lane by lane, so that the compiler tests a chunk of walls in one vector
            // instruction each; `&`, not `&&`, to leave it no branch.
            let mut start_side = [false; WALL_LANES];
            let mut l = 0;
            while l < WALL_LANES {
                start_side[l] = ccw(x1, y1, c.x1[l], c.y1[l], c.x2[l], c.y2[l]);
                l += 1;
            }
            let mut r = 0;
            while r < rays.len() {
                let (x2, y2, ..) = rays[r];
                let mut hit = [false; WALL_LANES];
                let mut any = false;
                for l in 0..WALL_LANES {
                    let (x3, y3, x4, y4) = (c.x1[l], c.y1[l], c.x2[l], c.y2[l]);
                    hit[l] = (start_side[l] != ccw(x2, y2, x3, y3, x4, y4))
                        & (ccw(x1, y1, x2, y2, x3, y3) != ccw(x1, y1, x2, y2, x4, y4));
                    any |= hit[l];
                }
                // The few lanes that cross, one by one.
                let mut l = 0;
                while any && l < WALL_LANES {
                    if hit[l] {
                        let wall = Segment {
                            x1: c.x1[l],
                            y1: c.y1[l],
                            x2: c.x2[l],
                            y2: c.y2[l],
                        };
                        let d = self.crossing_distance(rays[r], x1, y1, &wall);
                        nearest[r] = nearest[r].min(d);
                    }
                    l += 1;
                }
                r += 1;
            }
        }
        let mut out = [self.out_of_range; 3];
        let mut r = 0;
        while r < out.len() {
            let m = nearest[r].max(0.0);
            if !(m.is_infinite() || m > LASER_RANGE) {
                out[r] = m;
            }
            r += 1;
        }
        out
    }

    /// Laser `r` at `p`: its end, its start minus its end, and its cross term
    /// `x1·y2 − y1·x2`, as XLA compiled them for this maze.
    #[inline(always)]
    fn ray(&self, p: Pose32, r: usize) -> (f32, f32, f32, f32, f32) {
        let (x1, y1) = (p.x, p.y);
        let a = p.angle + LASER_ANGLES_RAD[r];
        let (x2, y2) = match self.laser_codegen {
            LaserCodegen::Narrow => (x1 + LASER_RANGE * a.cos(), LASER_RANGE.mul_add(a.sin(), y1)),
            LaserCodegen::Wide => (
                LASER_RANGE.mul_add(a.cos(), x1),
                LASER_RANGE.mul_add(a.sin(), y1),
            ),
        };
        (x2, y2, x1 - x2, y1 - y2, x1.mul_add(y2, -(y1 * x2)))
    }

    /// The distance from the ray's start `(x1, y1)` to where it crosses `wall` (a wall the
    /// crossing test found it crosses), as Kheperax's XLA:CPU build computes the intersection;
    /// `ray` as [`Self::ray`] gives it.
    #[inline(always)]
    fn crossing_distance(
        &self,
        (_, _, dx12, dy12, c12): (f32, f32, f32, f32, f32),
        x1: f32,
        y1: f32,
        wall: &Segment,
    ) -> f32 {
        let (x3, y3, x4, y4) = (wall.x1, wall.y1, wall.x2, wall.y2);
        let (dx34, dy34) = (x3 - x4, y3 - y4);
        let d = dx12.mul_add(dy34, -(dy12 * dx34));
        let c34 = x3.mul_add(y4, -(y3 * x4));
        let ix = c12.mul_add(dx34, -(dx12 * c34)) / d;
        let iy = c12.mul_add(dy34, -(dy12 * c34)) / d;
        let (vx, vy) = (x1 - ix, y1 - iy);
        let squared = match self.laser_codegen {
            LaserCodegen::Narrow => vx * vx + vy * vy,
            LaserCodegen::Wide => vx.mul_add(vx, vy * vy),
        };
        squared.sqrt()
    }
}

/// Walls the lasers test at once: eight float32 lanes, one AVX register (two SSE ones).
pub const WALL_LANES: usize = 8;

/// [`WALL_LANES`] walls, each end's coordinates side by side; a chunk's unused lanes hold a
/// wall of no length, which no ray crosses (its two ends lie on the same side of every ray).
#[derive(Clone, Copy, Debug, PartialEq)]
struct WallLanes {
    x1: [f32; WALL_LANES],
    y1: [f32; WALL_LANES],
    x2: [f32; WALL_LANES],
    y2: [f32; WALL_LANES],
}

/// What a chunk's unused lanes hold: a wall of no length.
const NO_WALL: Segment = Segment {
    x1: 0.0,
    y1: 0.0,
    x2: 0.0,
    y2: 0.0,
};

impl WallLanes {
    /// The walls in chunks, in their order, the last one filled up with [`NO_WALL`].
    fn chunks(walls: &[Segment]) -> Vec<Self> {
        walls
            .chunks(WALL_LANES)
            .map(|chunk| {
                let at = |l: usize| chunk.get(l).copied().unwrap_or(NO_WALL);
                Self {
                    x1: std::array::from_fn(|l| at(l).x1),
                    y1: std::array::from_fn(|l| at(l).y1),
                    x2: std::array::from_fn(|l| at(l).x2),
                    y2: std::array::from_fn(|l| at(l).y2),
                }
            })
            .collect()
    }
}

impl KheperaxWorld {
    /// [`Self::lasers`] as Kheperax computes them: every ray against every wall, one at a
    /// time, none culled (the reference the lanes are tested against).
    #[cfg(test)]
    fn lasers_every_wall(&self, p: Pose32) -> [f32; 3] {
        let (x1, y1) = (p.x, p.y);
        let mut out = [self.out_of_range; 3];
        for (r, o) in out.iter_mut().enumerate() {
            let ray = self.ray(p, r);
            let (x2, y2) = (ray.0, ray.1);
            let mut nearest = f32::INFINITY;
            for w in &self.walls {
                let (x3, y3, x4, y4) = (w.x1, w.y1, w.x2, w.y2);
                let crosses = ccw(x1, y1, x3, y3, x4, y4) != ccw(x2, y2, x3, y3, x4, y4)
                    && ccw(x1, y1, x2, y2, x3, y3) != ccw(x1, y1, x2, y2, x4, y4);
                if crosses {
                    nearest = nearest.min(self.crossing_distance(ray, x1, y1, w));
                }
            }
            let m = nearest.max(0.0);
            if !(m.is_infinite() || m > LASER_RANGE) {
                *o = m;
            }
        }
        out
    }
}

/// Cells along each side of [`NearWalls`]' grid.
const NEAR_CELLS_PER_SIDE: usize = 16;

/// How much a cell of [`NearWalls`] is widened when its walls are listed (maze units): far
/// more than the float32 error of finding a pose's cell, so that a pose near a cell's edge
/// still finds every wall it could reach among its cell's.
const NEAR_CELL_SLACK: f32 = 1e-4;

/// The walls that the lasers and the collision test may reach from each cell of a grid over
/// the walls' bounding box: a wall left out of a cell's list lies [`Segment::beyond`] the
/// test's reach from every point of the cell, so a test over the list finds what one over
/// every wall finds, the same bits (its minimum and its flags do not depend on the order), in
/// fewer walls. A pose outside the grid tests every wall.
#[derive(Clone, Debug, PartialEq)]
struct NearWalls {
    /// The grid's lower corner.
    origin: [f32; 2],
    /// Cells per maze unit along x and y.
    per_unit: [f32; 2],
    /// Each cell's walls within the lasers' reach, in chunks of [`WALL_LANES`].
    seen: CellLists<WallLanes>,
    /// Each cell's walls within the robot's radius.
    touch: CellLists<Segment>,
}

/// A list of walls (or of chunks of walls) for each cell of [`NearWalls`]' grid (row by row),
/// kept as ranges into one list of every cell's, cell after cell.
#[derive(Clone, Debug, PartialEq)]
struct CellLists<T> {
    at: Vec<std::ops::Range<usize>>,
    items: Vec<T>,
}

impl<T> CellLists<T> {
    /// No cell listed.
    fn new() -> Self {
        Self {
            at: Vec::new(),
            items: Vec::new(),
        }
    }

    /// Lists the next cell's.
    fn push(&mut self, items: impl IntoIterator<Item = T>) {
        let start = self.items.len();
        self.items.extend(items);
        self.at.push(start..self.items.len());
    }

    /// Cell `k`'s.
    #[inline(always)]
    fn get(&self, k: usize) -> &[T] {
        &self.items[self.at[k].clone()]
    }
}

impl NearWalls {
    fn new(walls: &[Segment]) -> Self {
        let (mut lo, mut hi) = ([f32::INFINITY; 2], [f32::NEG_INFINITY; 2]);
        for w in walls {
            lo = [lo[0].min(w.x1.min(w.x2)), lo[1].min(w.y1.min(w.y2))];
            hi = [hi[0].max(w.x1.max(w.x2)), hi[1].max(w.y1.max(w.y2))];
        }
        let n = NEAR_CELLS_PER_SIDE;
        let side = |k: usize| (hi[k] - lo[k]).max(f32::MIN_POSITIVE) / n as f32;
        let (cell, per_unit) = if walls.is_empty() || !(lo[0].is_finite() && lo[1].is_finite()) {
            ([0.0; 2], [0.0; 2])
        } else {
            ([side(0), side(1)], [1.0 / side(0), 1.0 / side(1)])
        };
        let mut out = Self {
            origin: lo,
            per_unit,
            seen: CellLists::new(),
            touch: CellLists::new(),
        };
        if per_unit == [0.0; 2] {
            return out;
        }
        for row in 0..n {
            for col in 0..n {
                let x0 = lo[0] + cell[0] * col as f32 - NEAR_CELL_SLACK;
                let y0 = lo[1] + cell[1] * row as f32 - NEAR_CELL_SLACK;
                let (x1, y1) = (
                    x0 + cell[0] + 2.0 * NEAR_CELL_SLACK,
                    y0 + cell[1] + 2.0 * NEAR_CELL_SLACK,
                );
                // Beyond `reach` from every point of the cell: beyond it from the cell's
                // nearest edge (float32 sums are monotonic in their terms).
                let reachable = |w: &Segment, reach: f32| {
                    !(x1 + reach < w.x1.min(w.x2)
                        || x0 - reach > w.x1.max(w.x2)
                        || y1 + reach < w.y1.min(w.y2)
                        || y0 - reach > w.y1.max(w.y2))
                };
                let within =
                    |reach: f32| walls.iter().copied().filter(move |w| reachable(w, reach));
                let seen: Vec<Segment> = within(LASER_RANGE + CULL_MARGIN).collect();
                out.seen.push(WallLanes::chunks(&seen));
                out.touch.push(within(ROBOT_RADIUS + CULL_MARGIN));
            }
        }
        out
    }

    /// The index of the cell holding `p`, if it is in the grid.
    #[inline(always)]
    fn cell(&self, p: Pose32) -> Option<usize> {
        let n = NEAR_CELLS_PER_SIDE;
        let col = (p.x - self.origin[0]) * self.per_unit[0];
        let row = (p.y - self.origin[1]) * self.per_unit[1];
        // Also false for NaN and for an empty grid (`per_unit` 0 gives 0 for every pose, but
        // then no cell was listed).
        let inside = col >= 0.0 && col < n as f32 && row >= 0.0 && row < n as f32;
        let k = row as usize * n + col as usize;
        (inside && k < self.seen.at.len()).then_some(k)
    }

    /// The walls the lasers may reach from `p`, in chunks of [`WALL_LANES`] (`all`: every
    /// wall's chunks).
    #[inline(always)]
    fn seen_lanes<'a>(&'a self, all: &'a [WallLanes], p: Pose32) -> &'a [WallLanes] {
        self.cell(p).map_or(all, |k| self.seen.get(k))
    }

    /// [`Self::seen_lanes`]' walls one by one, the unused lanes left out.
    #[cfg(test)]
    fn seen(&self, all: &[WallLanes], p: Pose32) -> Vec<Segment> {
        let mut out = Vec::new();
        for c in self.seen_lanes(all, p) {
            for l in 0..WALL_LANES {
                let w = Segment {
                    x1: c.x1[l],
                    y1: c.y1[l],
                    x2: c.x2[l],
                    y2: c.y2[l],
                };
                if w != NO_WALL {
                    out.push(w);
                }
            }
        }
        out
    }

    /// The walls the robot's disc may touch at `p`.
    #[inline(always)]
    fn touch<'a>(&'a self, all: &'a [Segment], p: Pose32) -> &'a [Segment] {
        self.cell(p).map_or(all, |k| self.touch.get(k))
    }
}

/// Whether `c` lies strictly counter-clockwise of the line from `a` to `b` (a point on it
/// counts as clockwise), as Kheperax's segment-intersection test computes it.
#[inline(always)]
fn ccw(ax: f32, ay: f32, bx: f32, by: f32, cx: f32, cy: f32) -> bool {
    (cy - ay) * (bx - ax) > (by - ay) * (cx - ax)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::rng::rng_from_seed;
    use rand::RngExt;

    /// Kheperax's quad standard maze (40 walls), from its maze file.
    fn quad_standard() -> KheperaxWorld {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/mazes/kheperax/quad-standard.json"
        );
        KheperaxWorld::from_maze(&Maze::load(std::path::Path::new(path)).expect("maze"))
    }

    #[test]
    fn the_lasers_by_cell_and_lanes_read_what_every_wall_one_by_one_reads() {
        let mut rng = rng_from_seed(26);
        let (mut hits, mut more_than_a_chunk) = (0, 0);
        for m in &crate::experiment::bundled::KHEPERAX_MAZES {
            let maze = Maze::from_json_str(m.json, std::path::Path::new(m.file)).expect("maze");
            let world = KheperaxWorld::from_maze(&maze);
            more_than_a_chunk += usize::from(world.walls().len() > WALL_LANES);
            let name = m.stem;
            for _ in 0..20_000 {
                // Over the maze, a little beyond its borders (every wall), and NaN-free.
                let p = Pose32 {
                    x: rng.random_range(-0.1..1.1_f32),
                    y: rng.random_range(-0.1..1.1_f32),
                    angle: rng.random_range(-PI..PI),
                };
                let (lanes, reference) = (world.lasers(p), world.lasers_every_wall(p));
                assert_eq!(
                    lanes.map(f32::to_bits),
                    reference.map(f32::to_bits),
                    "{name} at {p:?}"
                );
                hits += reference.iter().filter(|&&d| d >= 0.0).count();
            }
        }
        assert!(hits > 100_000, "the lasers hit walls: {hits}");
        assert!(
            more_than_a_chunk >= 3,
            "mazes of several chunks: {more_than_a_chunk}"
        );
    }

    #[test]
    fn every_wall_within_reach_of_a_pose_is_in_its_cells_list() {
        let world = quad_standard();
        assert!(world.walls().len() >= 40);
        let mut rng = rng_from_seed(3);
        let cell = 1.0 / (NEAR_CELLS_PER_SIDE as f32 * world.near.per_unit[0]);
        let mut shorter = 0;
        for k in 0..20_000 {
            // Uniform poses, and poses on the cells' edges (within float32 error of them).
            let (x, y) = if k % 2 == 0 {
                (
                    rng.random_range(0.0..1.0_f32),
                    rng.random_range(0.0..1.0_f32),
                )
            } else {
                let edge = |rng: &mut crate::model::rng::SimRng, axis: usize| {
                    let i = rng.random_range(0..=NEAR_CELLS_PER_SIDE) as f32;
                    let t = world.near.origin[axis] + i * cell;
                    f32::from_bits((t.to_bits() as i64 + rng.random_range(-2..=2)) as u32)
                };
                (edge(&mut rng, 0), edge(&mut rng, 1))
            };
            let p = Pose32 { x, y, angle: 0.0 };
            for (listed, reach) in [
                (world.near.seen(&world.lanes, p), LASER_RANGE + CULL_MARGIN),
                (
                    world.near.touch(world.walls(), p).to_vec(),
                    ROBOT_RADIUS + CULL_MARGIN,
                ),
            ] {
                for w in world.walls().iter().filter(|w| !w.beyond(x, y, reach)) {
                    assert!(
                        listed.contains(w),
                        "{w:?} missing at ({x}, {y}), reach {reach}"
                    );
                }
                shorter += usize::from(listed.len() < world.walls().len());
            }
        }
        assert!(shorter > 30_000, "the lists leave walls out: {shorter}");
        // Off the grid (and NaN), every wall.
        for p in [(-10.0, 0.5), (0.5, 10.0), (f32::NAN, 0.5)] {
            let p = Pose32 {
                x: p.0,
                y: p.1,
                angle: 0.0,
            };
            assert_eq!(world.near.seen(&world.lanes, p).len(), world.walls().len());
        }
    }
}
