//! Shortest-path distance through a maze (around its walls and obstacles) from any point to the emitter, on a grid: the yardstick of the optional progress bonus.

use crate::maze::Maze;

use super::Pose2;

/// Grid cell size, metres (2 cm: finer than the robot's 5.7 cm body, coarse enough that a
/// 2 m × 1 m maze has 5,000 cells).
pub const GEODESIC_CELL_M: f64 = 0.02;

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
    /// The field of a maze for a robot of `radius_m`.
    pub fn new(maze: &Maze, radius_m: f64) -> Self {
        let cell_m = GEODESIC_CELL_M;
        let cols = ((maze.arena.width_m / cell_m).ceil() as usize).max(1);
        let rows = ((maze.arena.height_m / cell_m).ceil() as usize).max(1);
        let centre = |c: usize, r: usize| [(c as f64 + 0.5) * cell_m, (r as f64 + 0.5) * cell_m];
        let free: Vec<bool> = (0..rows * cols)
            .map(|k| {
                let p = centre(k % cols, k / cols);
                let to_wall = p[0]
                    .min(p[1])
                    .min(maze.arena.width_m - p[0])
                    .min(maze.arena.height_m - p[1]);
                to_wall >= radius_m
                    && maze
                        .obstacles
                        .iter()
                        .all(|o| o.distance_to_m(p) >= radius_m)
            })
            .collect();
        let mut distance_m = vec![f64::INFINITY; rows * cols];
        // Dijkstra from the emitter's cell (or the free cell nearest to it).
        let e = maze.emitter.position_m;
        let start = (0..rows * cols).filter(|&k| free[k]).min_by(|&a, &b| {
            let d = |k: usize| {
                let p = centre(k % cols, k / cols);
                (p[0] - e[0]).hypot(p[1] - e[1])
            };
            d(a).total_cmp(&d(b))
        });
        let mut heap = std::collections::BinaryHeap::new();
        if let Some(s) = start {
            let p = centre(s % cols, s / cols);
            distance_m[s] = (p[0] - e[0]).hypot(p[1] - e[1]);
            heap.push(Visit(distance_m[s], s));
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
        Self {
            cols,
            rows,
            cell_m,
            distance_m,
        }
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
    pub fn progress(&self, trajectory: &[Pose2]) -> f64 {
        let Some(first) = trajectory.first() else {
            return 0.0;
        };
        let d0 = self.distance_m([first.x_m, first.y_m]);
        if !d0.is_finite() || d0 <= 0.0 {
            return 0.0;
        }
        let nearest = trajectory
            .iter()
            .map(|p| self.distance_m([p.x_m, p.y_m]))
            .fold(d0, f64::min);
        (1.0 - nearest / d0).clamp(0.0, 1.0)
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
