//! The maze generator: valid and solvable mazes, their recorded way checked against an exact visibility-graph path, determinism over hundreds of seeds, and the `generate-mazes` files.

#![allow(clippy::expect_used, clippy::unwrap_used)] // a panic is how a test reports failure

use std::path::{Path, PathBuf};
use std::process::Command;

use rf_homing::model::maze::generate::{
    GenerateError, GeneratedMaze, GeneratorSpec, MAX_ATTEMPTS, MazeKind, generate, generate_set,
    maze_seed,
};
use rf_homing::model::maze::{Maze, Obstacle};
use rf_homing::model::rng::derive_seed;
use rf_homing::model::robot::KheperaGeometry;

/// The independent yardstick: the shortest way for a disc among rectangles, on a visibility
/// graph of the obstacles grown by the robot's radius.
mod exact {
    use super::{Maze, Obstacle};

    /// Geometric tolerance, metres: a segment touching or sliding along an obstacle's edge
    /// closer than this is not blocked.
    const EPS_M: f64 = 1e-9;

    /// Sides of the regular polygon standing in for the robot's disc (a multiple of 4, so it
    /// has sides facing ±x and ±y).
    const DISC_SIDES: usize = 16;

    type P = [f64; 2];

    fn sub(a: P, b: P) -> P {
        [a[0] - b[0], a[1] - b[1]]
    }

    fn cross(a: P, b: P) -> f64 {
        a[0] * b[1] - a[1] * b[0]
    }

    fn dist(a: P, b: P) -> f64 {
        (a[0] - b[0]).hypot(a[1] - b[1])
    }

    /// A convex polygon, counter-clockwise, with its bounding box.
    pub struct Polygon {
        pts: Vec<P>,
        lo: P,
        hi: P,
    }

    impl Polygon {
        fn new(pts: Vec<P>) -> Self {
            let lo = pts
                .iter()
                .fold([f64::INFINITY; 2], |m, p| [m[0].min(p[0]), m[1].min(p[1])]);
            let hi = pts.iter().fold([f64::NEG_INFINITY; 2], |m, p| {
                [m[0].max(p[0]), m[1].max(p[1])]
            });
            Self { pts, lo, hi }
        }

        /// Signed distances of `p` to each edge's line, positive inside.
        fn edge_distance(&self, i: usize, p: P) -> f64 {
            let a = self.pts[i];
            let b = self.pts[(i + 1) % self.pts.len()];
            cross(sub(b, a), sub(p, a)) / dist(a, b)
        }

        fn strictly_contains(&self, p: P) -> bool {
            (0..self.pts.len()).all(|i| self.edge_distance(i, p) > EPS_M)
        }

        /// Whether the segment `a`–`b` runs through the interior (Cyrus–Beck clipping against
        /// the open polygon shrunk by `EPS_M`).
        fn blocks(&self, a: P, b: P) -> bool {
            if a[0].max(b[0]) < self.lo[0]
                || a[0].min(b[0]) > self.hi[0]
                || a[1].max(b[1]) < self.lo[1]
                || a[1].min(b[1]) > self.hi[1]
            {
                return false;
            }
            let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
            for i in 0..self.pts.len() {
                let fa = self.edge_distance(i, a) - EPS_M;
                let fb = self.edge_distance(i, b) - EPS_M;
                // f(t) = fa + t (fb − fa) > 0.
                if fa <= 0.0 && fb <= 0.0 {
                    return false;
                }
                if fa <= 0.0 {
                    t0 = t0.max(fa / (fa - fb));
                } else if fb <= 0.0 {
                    t1 = t1.min(fa / (fa - fb));
                }
                if t1 - t0 <= 1e-12 {
                    return false;
                }
            }
            true
        }
    }

    /// The rectangle grown by `radius_m` (its Minkowski sum with a disc), the disc replaced by
    /// a regular polygon: circumscribed (`outer`, containing the true shape) or inscribed.
    pub fn grown(o: &Obstacle, radius_m: f64, outer: bool) -> Polygon {
        let n = DISC_SIDES;
        let step = std::f64::consts::TAU / n as f64;
        // Circumscribed: vertices between the axis directions, at r / cos(π/n); inscribed:
        // vertices on the circle, on the axis directions.
        let (phase, r) = if outer {
            (step / 2.0, radius_m / (step / 2.0).cos())
        } else {
            (0.0, radius_m)
        };
        let (hx, hy) = (o.size_m[0] / 2.0, o.size_m[1] / 2.0);
        let mut local = Vec::new();
        for (cx, cy) in [(-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy)] {
            for j in 0..n {
                let a = phase + step * j as f64;
                local.push([cx + r * a.cos(), cy + r * a.sin()]);
            }
        }
        let (s, c) = o.rotation_deg.to_radians().sin_cos();
        let pts: Vec<P> = local
            .into_iter()
            .map(|[x, y]| [o.center_m[0] + c * x - s * y, o.center_m[1] + s * x + c * y])
            .collect();
        Polygon::new(convex_hull(pts))
    }

    /// Andrew's monotone chain, counter-clockwise, collinear points dropped.
    fn convex_hull(mut pts: Vec<P>) -> Vec<P> {
        pts.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
        let mut hull: Vec<P> = Vec::new();
        for pass in 0..2 {
            let start = hull.len();
            let iter: Box<dyn Iterator<Item = &P>> = if pass == 0 {
                Box::new(pts.iter())
            } else {
                Box::new(pts.iter().rev())
            };
            for &p in iter {
                while hull.len() >= start + 2
                    && cross(
                        sub(hull[hull.len() - 1], hull[hull.len() - 2]),
                        sub(p, hull[hull.len() - 2]),
                    ) <= 1e-15
                {
                    hull.pop();
                }
                hull.push(p);
            }
            hull.pop();
        }
        hull
    }

    /// The shortest way from the robot's start into the emitter's range for a disc of
    /// `radius_m`, metres (∞ when there is none): Dijkstra over the start and the grown
    /// obstacles' corners, ending with a straight segment to the range circle — either towards
    /// the emitter or to where the circle meets an obstacle or a wall.
    pub fn shortest_way_m(maze: &Maze, radius_m: f64, outer: bool) -> f64 {
        let polys: Vec<Polygon> = maze
            .obstacles
            .iter()
            .map(|o| grown(o, radius_m, outer))
            .collect();
        let (w, h) = (maze.arena.width_m, maze.arena.height_m);
        let in_box = |p: P| {
            p[0] >= radius_m - EPS_M
                && p[0] <= w - radius_m + EPS_M
                && p[1] >= radius_m - EPS_M
                && p[1] <= h - radius_m + EPS_M
        };
        let free = |p: P| in_box(p) && !polys.iter().any(|q| q.strictly_contains(p));
        let visible = |a: P, b: P| !polys.iter().any(|q| q.blocks(a, b));
        let e = maze.emitter.position_m;
        let range = maze.emitter.range_m;
        let start = maze.robot_start.position_m;
        if dist(start, e) <= range {
            return 0.0;
        }
        // Nodes: the start, then each polygon's free corners outside the range, with their
        // neighbours on the polygon (for the tangent test).
        let mut nodes: Vec<(P, Option<(P, P)>)> = vec![(start, None)];
        for q in &polys {
            let n = q.pts.len();
            for i in 0..n {
                let p = q.pts[i];
                if free(p) && dist(p, e) > range {
                    nodes.push((p, Some((q.pts[(i + n - 1) % n], q.pts[(i + 1) % n]))));
                }
            }
        }
        // Where the range circle meets an obstacle's or the free box's edges.
        let mut edges: Vec<(P, P)> = Vec::new();
        for q in &polys {
            for i in 0..q.pts.len() {
                edges.push((q.pts[i], q.pts[(i + 1) % q.pts.len()]));
            }
        }
        let (x0, y0, x1, y1) = (radius_m, radius_m, w - radius_m, h - radius_m);
        edges.extend([
            ([x0, y0], [x1, y0]),
            ([x1, y0], [x1, y1]),
            ([x1, y1], [x0, y1]),
            ([x0, y1], [x0, y0]),
        ]);
        let mut circle_points: Vec<P> = Vec::new();
        for (a, b) in edges {
            let d = sub(b, a);
            let f = sub(a, e);
            let (qa, qb, qc) = (
                d[0] * d[0] + d[1] * d[1],
                2.0 * (f[0] * d[0] + f[1] * d[1]),
                f[0] * f[0] + f[1] * f[1] - range * range,
            );
            let disc = qb * qb - 4.0 * qa * qc;
            if disc < 0.0 || qa == 0.0 {
                continue;
            }
            for t in [
                (-qb - disc.sqrt()) / (2.0 * qa),
                (-qb + disc.sqrt()) / (2.0 * qa),
            ] {
                let p = [a[0] + t * d[0], a[1] + t * d[1]];
                if (0.0..=1.0).contains(&t) && free(p) {
                    circle_points.push(p);
                }
            }
        }
        let to_range = |u: P| -> f64 {
            let d = dist(u, e);
            let radial = [
                e[0] + (u[0] - e[0]) * range / d,
                e[1] + (u[1] - e[1]) * range / d,
            ];
            let mut best = if free(radial) && visible(u, radial) {
                d - range
            } else {
                f64::INFINITY
            };
            for &p in &circle_points {
                let l = dist(u, p);
                if l < best && visible(u, p) {
                    best = l;
                }
            }
            best
        };
        // A bend at a corner is useful only where the way is tangent to the polygon there.
        let tangent = |at: P, towards: P, around: Option<(P, P)>| match around {
            None => true,
            Some((prev, next)) => {
                let d = sub(towards, at);
                let (s1, s2) = (cross(d, sub(prev, at)), cross(d, sub(next, at)));
                !(s1 > 1e-12 && s2 < -1e-12 || s1 < -1e-12 && s2 > 1e-12)
            }
        };
        let mut cost = vec![f64::INFINITY; nodes.len()];
        let mut done = vec![false; nodes.len()];
        cost[0] = 0.0;
        let mut best = f64::INFINITY;
        // Dijkstra, nearest unsettled node first, until none can beat the best way found.
        while let Some(u) = (0..nodes.len())
            .filter(|&k| !done[k] && cost[k] < best)
            .min_by(|&a, &b| cost[a].total_cmp(&cost[b]))
        {
            done[u] = true;
            let (pu, around_u) = nodes[u];
            best = best.min(cost[u] + to_range(pu));
            for (v, &(pv, around_v)) in nodes.iter().enumerate() {
                if done[v] {
                    continue;
                }
                let c = cost[u] + dist(pu, pv);
                if c < cost[v]
                    && tangent(pu, pv, around_u)
                    && tangent(pv, pu, around_v)
                    && visible(pu, pv)
                {
                    cost[v] = c;
                }
            }
        }
        best
    }
}

fn spec(kind: MazeKind) -> GeneratorSpec {
    GeneratorSpec {
        kind,
        ..GeneratorSpec::default()
    }
}

fn robot_radius_m() -> f64 {
    KheperaGeometry::default().body_radius_m
}

/// Every kind the generator takes, the mixed one last.
const KINDS: [MazeKind; 4] = [
    MazeKind::Partitions,
    MazeKind::Pillars,
    MazeKind::Rooms,
    MazeKind::Mixed,
];

/// `n` seeds: the extremes, then seeds spread by the project's derivation rule.
fn seeds(n: u64) -> impl Iterator<Item = u64> {
    [0, u64::MAX]
        .into_iter()
        .chain((0..n.saturating_sub(2)).map(|k| derive_seed(0x5eed_2013, &[k])))
}

fn generated(spec: &GeneratorSpec, seed: u64) -> GeneratedMaze {
    generate(spec, seed).unwrap_or_else(|e| panic!("{} seed {seed}: {e}", spec.kind))
}

/// The geometry of a maze (what differs between two draws), as text.
fn geometry(maze: &Maze) -> String {
    serde_json::to_string(&(&maze.obstacles, &maze.emitter, &maze.robot_start)).unwrap()
}

fn on_tenth_mm_grid(v: f64) -> bool {
    (v * 1e4).round() / 1e4 == v
}

/// The octile metric of an eight-connected grid is at most this much longer than the straight
/// line (at 22.5° from an axis): √(4 − 2√2).
const OCTILE_STRETCH: f64 = 1.082_392_200_292_394;

/// How much shorter than the exact way the grid's may be, metres: one cell (the start's and the
/// range's cells are entered anywhere within them).
const GRID_SHORTER_BY_AT_MOST_M: f64 = 0.02;

/// How much longer than the octile stretch of the exact way the grid's may be, metres: its
/// free cells' centres keep the robot's radius from a wall's end, so each turn round one costs
/// up to about a cell more (measured: at most 7.1 cm over 900 mazes).
const GRID_LONGER_BY_AT_MOST_M: f64 = 0.1;

/// The most the grid's way may exceed the exact one on average over many mazes, as a share.
const MEAN_GRID_EXCESS_AT_MOST: f64 = 0.12;

#[test]
fn every_kind_gives_valid_mazes_solvable_within_the_bound_and_the_same_maze_for_the_same_seed() {
    for kind in KINDS {
        let spec = spec(kind);
        let mut seen = std::collections::HashSet::new();
        let mut layouts = std::collections::BTreeSet::new();
        for seed in seeds(300) {
            let g = generated(&spec, seed);
            let m = &g.maze;
            assert_eq!(m.problems(), Vec::<String>::new(), "{kind} seed {seed}");
            assert!(
                (spec.min_way_m..=spec.max_way_m()).contains(&g.way_m()),
                "{kind} seed {seed}: way {} m",
                g.way_m()
            );
            assert_eq!(m.shortest_way_to_range_m(robot_radius_m()), g.way_m());
            let recorded = m.shortest_way_m.expect("the way is recorded");
            assert_eq!(recorded, g.way_m(), "{}", m.description);
            let json = rf_homing::model::maze::json::to_json(m).expect("json");
            let again = rf_homing::model::maze::Maze::from_json_str(
                std::str::from_utf8(&json).expect("utf-8"),
                std::path::Path::new("generated.json"),
            )
            .expect("the file reads back");
            assert_eq!(
                again.shortest_way_m,
                Some(recorded),
                "written and read back"
            );
            assert!(
                m.distance_to_emitter_m(m.robot_start.position_m)
                    >= spec.min_start_emitter_distance_m
            );
            assert!(g.attempts >= 1 && g.attempts <= MAX_ATTEMPTS);
            let numbers = m
                .obstacles
                .iter()
                .flat_map(|o| o.center_m.into_iter().chain(o.size_m))
                .chain(m.emitter.position_m)
                .chain(m.robot_start.position_m);
            for v in numbers {
                assert!(
                    on_tenth_mm_grid(v),
                    "{kind} seed {seed}: {v} is not on 0.1 mm"
                );
            }
            if kind == MazeKind::Mixed {
                layouts.insert(g.layout.name());
            } else {
                assert_eq!(g.layout, kind);
            }
            assert_eq!(generated(&spec, seed), g, "same seed, same maze");
            assert!(
                seen.insert(geometry(m)),
                "{kind} seed {seed} repeats an earlier maze"
            );
        }
        if kind == MazeKind::Mixed {
            assert_eq!(layouts.len(), 3, "mixed drew {layouts:?}");
        }
    }
}

#[test]
fn recorded_way_matches_an_exact_visibility_graph_path_within_the_grids_accuracy() {
    for kind in MazeKind::LAYOUTS {
        let mut relative = Vec::new();
        for seed in seeds(100) {
            let g = generated(&spec(kind), seed);
            let inner = exact::shortest_way_m(&g.maze, robot_radius_m(), false);
            let outer = exact::shortest_way_m(&g.maze, robot_radius_m(), true);
            // The true way of the rounded shapes lies between the two polygonal ones.
            assert!(
                inner <= outer + 1e-9 && outer - inner < 0.005,
                "{kind} seed {seed}: {inner} vs {outer}"
            );
            let recorded = g.way_m();
            assert!(
                recorded >= inner - GRID_SHORTER_BY_AT_MOST_M
                    && recorded <= OCTILE_STRETCH * outer + GRID_LONGER_BY_AT_MOST_M,
                "{kind} seed {seed}: recorded {recorded} m, exact {inner:.4}–{outer:.4} m"
            );
            relative.push((recorded - outer) / outer);
        }
        // On average the grid's way is longer by the octile metric's mean stretch over all
        // directions (5.5 %) and a few per cent for the turns and the cells at either end
        // (measured over these seeds: partitions 9.4 %, pillars 6.9 %, rooms 8.9 %).
        let mean = relative.iter().sum::<f64>() / relative.len() as f64;
        assert!(
            (0.0..MEAN_GRID_EXCESS_AT_MOST).contains(&mean),
            "{kind}: the grid's way is {:.1} % longer on average",
            100.0 * mean
        );
    }
}

/// A 1 m arena with one obstacle and the start and emitter where given.
fn hand_maze(obstacles: Vec<Obstacle>, start_m: [f64; 2], emitter_m: [f64; 2]) -> Maze {
    let mut maze = generated(&spec(MazeKind::Pillars), 1).maze;
    maze.obstacles = obstacles;
    maze.robot_start.position_m = start_m;
    maze.emitter.position_m = emitter_m;
    maze.emitter.range_m = 0.3;
    maze
}

#[test]
fn exact_check_finds_the_straight_line_the_way_round_a_wall_end_and_no_way_through_a_wall() {
    let r = robot_radius_m();
    // Open floor: the straight line into the range.
    let open = hand_maze(vec![], [0.1, 0.1], [0.9, 0.7]);
    for outer in [false, true] {
        assert!((exact::shortest_way_m(&open, r, outer) - 0.7).abs() < 1e-9);
    }
    // A wall x ∈ [0.49, 0.51], y ∈ [0, 0.6]: the way hugs its grown end, two quarter-ish arcs
    // of radius r round the corners (0.49, 0.6) and (0.51, 0.6) joined by 2 cm along the top,
    // then aims at the emitter. By symmetry both arcs turn the same angle.
    let wall = Obstacle {
        center_m: [0.5, 0.3],
        size_m: [0.02, 0.6],
        rotation_deg: 0.0,
    };
    let (start, emitter) = ([0.2, 0.2], [0.8, 0.2]);
    let maze = hand_maze(vec![wall], start, emitter);
    let v = [start[0] - 0.49, start[1] - 0.6];
    let d = v[0].hypot(v[1]);
    let tangent_angle = v[1].atan2(v[0]) - (r / d).acos() + std::f64::consts::TAU;
    let arc = tangent_angle - std::f64::consts::FRAC_PI_2;
    let expected = 2.0 * (d * d - r * r).sqrt() + 2.0 * r * arc + 0.02 - 0.3;
    let inner = exact::shortest_way_m(&maze, r, false);
    let outer = exact::shortest_way_m(&maze, r, true);
    assert!(
        inner <= expected + 1e-9 && expected <= outer + 1e-9 && outer - inner < 0.002,
        "expected {expected}, polygons give {inner}–{outer}"
    );
    let grid = maze.shortest_way_to_range_m(r);
    assert!(grid >= inner - GRID_SHORTER_BY_AT_MOST_M);
    assert!(grid <= OCTILE_STRETCH * outer + GRID_LONGER_BY_AT_MOST_M);
    // The same wall from floor to ceiling: no way.
    let closed = Obstacle {
        center_m: [0.5, 0.5],
        size_m: [0.02, 1.0],
        rotation_deg: 0.0,
    };
    let maze = hand_maze(vec![closed], start, emitter);
    assert_eq!(exact::shortest_way_m(&maze, r, true), f64::INFINITY);
    assert_eq!(maze.shortest_way_to_range_m(r), f64::INFINITY);
}

#[test]
fn a_mixed_maze_is_the_maze_of_the_layout_it_draws_with_the_same_seed() {
    for seed in seeds(60) {
        let mixed = generated(&spec(MazeKind::Mixed), seed);
        assert_eq!(generated(&spec(mixed.layout), seed), mixed);
    }
}

#[test]
fn maze_k_of_a_set_does_not_depend_on_the_sets_size() {
    let spec = spec(MazeKind::Mixed);
    let few = generate_set(&spec, 5, 3).unwrap();
    let more = generate_set(&spec, 5, 6).unwrap();
    assert_eq!(few[..], more[..3]);
    for (k, g) in more.iter().enumerate() {
        assert_eq!(*g, generated(&spec, maze_seed(5, k as u64)));
    }
    assert_ne!(generate_set(&spec, 6, 3).unwrap()[0], few[0]);
}

#[test]
fn a_spec_no_draw_can_meet_fails_after_a_bounded_number_of_draws() {
    // A way of exactly the longest length allowed: no draw meets it.
    let mut spec = spec(MazeKind::Rooms);
    spec.min_way_m = spec.max_way_m();
    assert!(spec.problems().is_empty(), "{:?}", spec.problems());
    let started = std::time::Instant::now();
    match generate(&spec, 9) {
        Err(GenerateError::Unsolvable { attempts, seed, .. }) => {
            assert_eq!((attempts, seed), (MAX_ATTEMPTS, 9));
        }
        other => panic!("expected Unsolvable, got {other:?}"),
    }
    assert!(started.elapsed().as_secs() < 30);
}

#[test]
fn bad_specs_are_refused_naming_the_field() {
    let refused = |change: &dyn Fn(&mut GeneratorSpec), field: &str| {
        let mut spec = GeneratorSpec::default();
        change(&mut spec);
        let problems = spec.problems();
        assert!(
            problems.iter().any(|p| p.contains(field)),
            "{field}: {problems:?}"
        );
        assert!(matches!(
            generate(&spec, 1),
            Err(GenerateError::InvalidSpec { .. })
        ));
    };
    refused(&|s| s.width_m = 0.3, "width_m");
    refused(&|s| s.height_m = 11.0, "height_m");
    refused(&|s| s.time_limit_secs = f64::NAN, "time_limit_secs");
    refused(&|s| s.emitter_range_m = 0.0, "emitter_range_m");
    refused(
        &|s| s.min_start_emitter_distance_m = 0.2,
        "min_start_emitter_distance_m",
    );
    refused(&|s| s.min_start_emitter_distance_m = 1.4, "arena allows");
    refused(&|s| s.time_limit_secs = 4.0, "time_limit_secs");
    refused(&|s| s.min_way_m = 3.0, "min_way_m");
    assert!(GeneratorSpec::default().problems().is_empty());

    // As a TOML table: defaults for what is left out, unknown keys and kinds refused.
    let spec: GeneratorSpec = toml::from_str("kind = \"rooms\"\nwidth_m = 2.0\n").unwrap();
    assert_eq!(
        spec,
        GeneratorSpec {
            kind: MazeKind::Rooms,
            width_m: 2.0,
            ..GeneratorSpec::default()
        }
    );
    assert!(toml::from_str::<GeneratorSpec>("colour = \"red\"\n").is_err());
    assert!(toml::from_str::<GeneratorSpec>("kind = \"caves\"\n").is_err());
}

#[test]
fn arenas_from_the_smallest_to_large_ones_generate() {
    let cases = [
        // (width, height, time limit, least way)
        (0.8, 0.8, 60.0, 0.3),
        (2.0, 1.0, 60.0, 0.5),
        (1.0, 2.0, 60.0, 0.5),
        (4.0, 3.0, 120.0, 0.5),
    ];
    for (width_m, height_m, time_limit_secs, min_way_m) in cases {
        for kind in MazeKind::LAYOUTS {
            let spec = GeneratorSpec {
                kind,
                width_m,
                height_m,
                time_limit_secs,
                min_way_m,
                ..GeneratorSpec::default()
            };
            let count = if width_m * height_m > 4.0 { 4 } else { 20 };
            for seed in seeds(count) {
                let g = generated(&spec, seed);
                assert_eq!(g.maze.problems(), Vec::<String>::new());
                assert_eq!(
                    (g.maze.arena.width_m, g.maze.arena.height_m),
                    (width_m, height_m)
                );
                assert!(g.way_m() <= spec.max_way_m());
            }
        }
    }
}

fn rf_homing(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_rf-homing"))
        .args(args)
        .output()
        .expect("the binary runs")
}

fn fresh_dir(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("generate-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// The files of a folder, sorted, with their bytes.
fn files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut out: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let e = e.unwrap();
            (
                e.file_name().to_string_lossy().into_owned(),
                std::fs::read(e.path()).unwrap(),
            )
        })
        .collect();
    out.sort();
    out
}

#[test]
fn generate_mazes_writes_the_same_files_for_the_same_seed_and_check_maze_accepts_them() {
    let (a, b, c) = (fresh_dir("a"), fresh_dir("b"), fresh_dir("c"));
    for (dir, count) in [(&a, "14"), (&b, "14"), (&c, "3")] {
        let out = rf_homing(&[
            "generate-mazes",
            "--count",
            count,
            "--seed",
            "2008",
            "--kind",
            "mixed",
            "--out",
            dir.to_str().unwrap(),
        ]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    let (in_a, in_b) = (files(&a), files(&b));
    assert_eq!(in_a.len(), 15, "14 mazes and the contact sheet");
    assert!(in_a == in_b, "two runs wrote different bytes");
    // Maze k is the same whatever the count.
    for (name, bytes) in files(&c) {
        if name.ends_with(".json") {
            assert!(in_a.contains(&(name, bytes)));
        }
    }
    let sheet = image_size(&a.join("contact-sheet.png"));
    assert!(sheet.0 > 1000 && sheet.1 > 800, "contact sheet {sheet:?}");

    let paths: Vec<String> = (0..14)
        .map(|k| a.join(format!("mixed-2008-{k}.json")).display().to_string())
        .collect();
    let mut args = vec!["check-maze"];
    args.extend(paths.iter().map(String::as_str));
    let out = rf_homing(&args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let spec = spec(MazeKind::Mixed);
    for (k, path) in paths.iter().enumerate() {
        let loaded = Maze::load(Path::new(path)).unwrap();
        let mut expected = generated(&spec, maze_seed(2008, k as u64)).maze;
        expected.name = format!("mixed-2008-{k}");
        assert_eq!(loaded, expected, "{path} reads back as generated");
        let text = std::fs::read_to_string(path).unwrap();
        assert!(text.contains("\n  \"obstacles\": ["), "{text}");
        assert!(!text.contains("0000000"), "float noise in {path}");
    }
}

#[test]
fn generate_mazes_refuses_bad_arguments_with_exit_code_2() {
    let dir = fresh_dir("bad");
    for bad in [
        &["--size", "0.3", "1"][..],
        &["--count", "0"],
        &["--time-limit", "2"],
    ] {
        let mut args = vec!["generate-mazes", "--out", dir.to_str().unwrap()];
        args.extend_from_slice(bad);
        let out = rf_homing(&args);
        assert_eq!(out.status.code(), Some(2), "{bad:?}");
        assert!(String::from_utf8_lossy(&out.stderr).contains("error"));
    }
}

/// Width and height of a PNG, from its header.
fn image_size(path: &Path) -> (u32, u32) {
    let bytes = std::fs::read(path).unwrap();
    assert_eq!(&bytes[1..4], b"PNG");
    let be = |at: usize| u32::from_be_bytes(bytes[at..at + 4].try_into().unwrap());
    (be(16), be(20))
}
