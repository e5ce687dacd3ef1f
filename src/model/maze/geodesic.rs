//! Shortest-path distance through a maze (around its walls and obstacles, for a robot of a given radius) from any point to the emitter or to its range, on a grid: the yardstick of the progress bonus, and the reachability check of maze validation.

use super::Maze;

/// Grid cell size, metres (2 cm: finer than the robot's 5.7 cm body, coarse enough that a
/// 2 m × 1 m maze has 5,000 cells).
pub const GEODESIC_CELL_M: f64 = 0.02;

/// The most cells along one side of the grid.
const MAX_CELLS_PER_SIDE: usize = 4_096;

/// Distances, metres, from each grid cell's centre to the emitter along free cells (8-connected,
/// diagonal steps √2 cells); a cell is free when its centre is at least the robot's radius from
/// every wall and obstacle. `f64::INFINITY` where the emitter cannot be reached.
#[derive(Clone, Debug)]
pub struct DistanceField {
    cols: usize,
    rows: usize,
    cell_m: f64,
    distance_m: Vec<f64>,
}

impl DistanceField {
    /// The field of a maze for a robot of `radius_m`: distances to the emitter itself (from
    /// the free cell nearest to it), as the progress bonus measures the way.
    pub fn new(maze: &Maze, radius_m: f64) -> Self {
        let grid = Grid::new(maze, radius_m);
        let e = maze.emitter.position_m;
        let start = (0..grid.len()).filter(|&k| grid.free[k]).min_by(|&a, &b| {
            let d = |k: usize| {
                let p = grid.centre(k);
                (p[0] - e[0]).hypot(p[1] - e[1])
            };
            d(a).total_cmp(&d(b))
        });
        let sources: Vec<(usize, f64)> = start
            .map(|s| {
                let p = grid.centre(s);
                (s, (p[0] - e[0]).hypot(p[1] - e[1]))
            })
            .into_iter()
            .collect();
        grid.dijkstra(&sources)
    }

    /// The field of distances to the emitter's *range*: 0 in every free cell within it, and
    /// the shortest way there (for a robot of `radius_m`) elsewhere. Finite at the start if and
    /// only if a robot can reach the range at all.
    ///
    /// A range can hold no free cell's centre where the robot still fits — one narrower than
    /// half a cell's diagonal (1.4 cm) falls between the centres, a range against a wall or an
    /// obstacle may hold only centres too close to it. The range's targets are then the free
    /// cells round it from which the robot reaches it straight — the point of the range
    /// nearest the cell's centre is clear of every wall and obstacle by the robot's radius —
    /// at the length of that last stretch.
    pub fn to_range(maze: &Maze, radius_m: f64) -> Self {
        let grid = Grid::new(maze, radius_m);
        let e = maze.emitter.position_m;
        let range_m = maze.emitter.range_m;
        let to_emitter = |k: usize| {
            let p = grid.centre(k);
            (p[0] - e[0]).hypot(p[1] - e[1])
        };
        let mut sources: Vec<(usize, f64)> = (0..grid.len())
            .filter(|&k| grid.free[k] && to_emitter(k) <= range_m)
            .map(|k| (k, 0.0))
            .collect();
        if sources.is_empty() {
            let reach_m = range_m + grid.cell_m * std::f64::consts::FRAC_1_SQRT_2;
            sources = (0..grid.len())
                .filter(|&k| grid.free[k] && to_emitter(k) <= reach_m)
                .filter_map(|k| {
                    let (p, d) = (grid.centre(k), to_emitter(k));
                    let t = range_m / d;
                    let nearest = [e[0] + (p[0] - e[0]) * t, e[1] + (p[1] - e[1]) * t];
                    clear_of_walls(maze, nearest, radius_m).then_some((k, d - range_m))
                })
                .collect();
        }
        grid.dijkstra(&sources)
    }

    /// The distance from a point to the emitter, metres: that of the nearest reachable cell
    /// within one cell of it (a robot touching a wall sits in a cell that is not free), plus
    /// the way to that cell's centre.
    pub fn distance_m(&self, point_m: [f64; 2]) -> f64 {
        let c = ((point_m[0] / self.cell_m).floor() as i64).clamp(0, self.cols as i64 - 1);
        let r = ((point_m[1] / self.cell_m).floor() as i64).clamp(0, self.rows as i64 - 1);
        let mut best = f64::INFINITY;
        for dr in -1..=1 {
            for dc in -1..=1 {
                let (nc, nr) = (c + dc, r + dr);
                if nc < 0 || nr < 0 || nc >= self.cols as i64 || nr >= self.rows as i64 {
                    continue;
                }
                let k = nr as usize * self.cols + nc as usize;
                // The way to the centre is at least 0, and a float sum is at least either
                // term of it when the other is at least 0: a cell whose own distance is no
                // shorter than the best so far cannot lower it (nor can an unreachable one).
                if self.distance_m[k] >= best {
                    continue;
                }
                let centre = [
                    (nc as f64 + 0.5) * self.cell_m,
                    (nr as f64 + 0.5) * self.cell_m,
                ];
                let to_centre = (centre[0] - point_m[0]).hypot(centre[1] - point_m[1]);
                best = best.min(self.distance_m[k] + to_centre);
            }
        }
        best
    }

    /// How far along the way to the emitter a trajectory got: 1 − (nearest geodesic distance
    /// reached) / (distance at its start), in [0, 1]; 0 for an empty trajectory or an
    /// unreachable emitter.
    pub fn progress(&self, path_m: impl IntoIterator<Item = [f64; 2]>) -> f64 {
        let mut path = path_m.into_iter();
        let Some(d0) = self.start_distance_m(&mut path) else {
            return 0.0;
        };
        let nearest = path.map(|p| self.distance_m(p)).fold(d0, f64::min);
        (1.0 - nearest / d0).clamp(0.0, 1.0)
    }

    /// How far along the way a trajectory got, on average over its poses (evenly spaced in
    /// time): the mean of [`DistanceField::progress`] of each of its beginnings, so that a
    /// robot that gets there sooner scores more; in [0, 1], 0 as `progress`'s.
    pub fn progress_over_time(&self, path_m: impl IntoIterator<Item = [f64; 2]>) -> f64 {
        let mut path = path_m.into_iter();
        let Some(d0) = self.start_distance_m(&mut path) else {
            return 0.0;
        };
        let (mut nearest, mut sum, mut poses) = (d0, 0.0, 1usize);
        for p in path {
            nearest = nearest.min(self.distance_m(p));
            sum += (1.0 - nearest / d0).clamp(0.0, 1.0);
            poses += 1;
        }
        sum / poses as f64
    }

    /// The way from a path's first pose (taken from it), when there is one to cover: `None`
    /// for an empty path, an unreachable emitter or a start already there.
    fn start_distance_m(&self, path: &mut impl Iterator<Item = [f64; 2]>) -> Option<f64> {
        let d0 = self.distance_m(path.next()?);
        (d0.is_finite() && d0 > 0.0).then_some(d0)
    }
}

/// Whether a robot of `radius_m` centred at `p` is clear of the arena's walls and every
/// obstacle (a grid cell is free when its centre is).
fn clear_of_walls(maze: &Maze, p: [f64; 2], radius_m: f64) -> bool {
    let to_wall = p[0]
        .min(p[1])
        .min(maze.arena.width_m - p[0])
        .min(maze.arena.height_m - p[1]);
    to_wall >= radius_m && maze.solids().all(|o| o.distance_to_m(p) >= radius_m)
}

/// The maze on a grid of [`GEODESIC_CELL_M`] cells, each free or not for a robot of a radius.
struct Grid {
    cols: usize,
    rows: usize,
    cell_m: f64,
    free: Vec<bool>,
}

impl Grid {
    fn new(maze: &Maze, radius_m: f64) -> Self {
        let cell_m = GEODESIC_CELL_M;
        // Validated arenas (at most 10 m a side) need 500 cells; the cap keeps an unvalidated
        // one from asking for an impossible grid.
        let cells = |side_m: f64| ((side_m / cell_m).ceil() as usize).clamp(1, MAX_CELLS_PER_SIDE);
        let (cols, rows) = (cells(maze.arena.width_m), cells(maze.arena.height_m));
        let mut grid = Self {
            cols,
            rows,
            cell_m,
            free: Vec::new(),
        };
        grid.free = (0..rows * cols)
            .map(|k| clear_of_walls(maze, grid.centre(k), radius_m))
            .collect();
        grid
    }

    fn len(&self) -> usize {
        self.rows * self.cols
    }

    fn centre(&self, k: usize) -> [f64; 2] {
        let (c, r) = (k % self.cols, k / self.cols);
        [
            (c as f64 + 0.5) * self.cell_m,
            (r as f64 + 0.5) * self.cell_m,
        ]
    }

    /// Dijkstra over the free cells (8-connected, no corner cutting) from `(cell, distance)`
    /// sources.
    fn dijkstra(self, sources: &[(usize, f64)]) -> DistanceField {
        let (cols, rows, cell_m) = (self.cols, self.rows, self.cell_m);
        let free = &self.free;
        let mut distance_m = vec![f64::INFINITY; rows * cols];
        let mut heap = std::collections::BinaryHeap::new();
        for &(s, d) in sources {
            distance_m[s] = d;
            heap.push(Visit(d, s));
        }
        while let Some(Visit(d, k)) = heap.pop() {
            if d > distance_m[k] {
                continue;
            }
            let (c, r) = ((k % cols) as i64, (k / cols) as i64);
            for (dc, dr) in [
                (-1, 0),
                (1, 0),
                (0, -1),
                (0, 1),
                (-1, -1),
                (-1, 1),
                (1, -1),
                (1, 1),
            ] {
                let (nc, nr) = (c + dc, r + dr);
                if nc < 0 || nr < 0 || nc >= cols as i64 || nr >= rows as i64 {
                    continue;
                }
                let n = nr as usize * cols + nc as usize;
                // No corner cutting: a diagonal step needs both side cells free.
                let side_free =
                    free[r as usize * cols + nc as usize] && free[nr as usize * cols + c as usize];
                if !free[n] || (dc != 0 && dr != 0 && !side_free) {
                    continue;
                }
                let step = if dc != 0 && dr != 0 {
                    std::f64::consts::SQRT_2
                } else {
                    1.0
                } * cell_m;
                if d + step < distance_m[n] {
                    distance_m[n] = d + step;
                    heap.push(Visit(d + step, n));
                }
            }
        }
        DistanceField {
            cols,
            rows,
            cell_m,
            distance_m,
        }
    }
}

/// A cell waiting in Dijkstra's queue, nearest first.
#[derive(PartialEq)]
struct Visit(f64, usize);

impl Eq for Visit {}

impl PartialOrd for Visit {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Visit {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        other.0.total_cmp(&self.0).then(other.1.cmp(&self.1))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::rng::rng_from_seed;
    use rand::RngExt;

    /// [`DistanceField::distance_m`] over all nine cells, none skipped.
    fn distance_over_every_cell(f: &DistanceField, p: [f64; 2]) -> f64 {
        let c = ((p[0] / f.cell_m).floor() as i64).clamp(0, f.cols as i64 - 1);
        let r = ((p[1] / f.cell_m).floor() as i64).clamp(0, f.rows as i64 - 1);
        let mut best = f64::INFINITY;
        for nr in r - 1..=r + 1 {
            for nc in c - 1..=c + 1 {
                if nc < 0 || nr < 0 || nc >= f.cols as i64 || nr >= f.rows as i64 {
                    continue;
                }
                let centre = [(nc as f64 + 0.5) * f.cell_m, (nr as f64 + 0.5) * f.cell_m];
                let to_centre = (centre[0] - p[0]).hypot(centre[1] - p[1]);
                best = best.min(f.distance_m[nr as usize * f.cols + nc as usize] + to_centre);
            }
        }
        best
    }

    #[test]
    fn skipping_cells_that_cannot_be_nearer_changes_no_distance() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/mazes/s-maze.json");
        let maze = Maze::load(std::path::Path::new(path)).expect("s-maze");
        let field = DistanceField::new(&maze, 0.0285);
        let mut rng = rng_from_seed(11);
        let (mut finite, mut unreachable) = (0, 0);
        for _ in 0..20_000 {
            // Over the arena and a little beyond it (the clamped edge cells).
            let p = [
                rng.random_range(-0.05..maze.arena.width_m + 0.05),
                rng.random_range(-0.05..maze.arena.height_m + 0.05),
            ];
            let (d, reference) = (field.distance_m(p), distance_over_every_cell(&field, p));
            assert_eq!(d.to_bits(), reference.to_bits(), "{p:?}");
            if d.is_finite() {
                finite += 1;
            } else {
                unreachable += 1;
            }
        }
        assert!(
            finite > 10_000 && unreachable > 100,
            "{finite}, {unreachable}"
        );
    }
}
