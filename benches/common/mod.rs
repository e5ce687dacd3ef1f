//! What the benchmarks share: the bundled mazes and the paper protocol's front, timing (medians, paired 1- and 2-thread figures), the scenarios' commands, the IR rays from a pose, and the two simulation loops timed against each other (ours and a bare rapier2d loop).

#![allow(dead_code)] // each benchmark uses the part it needs
#![allow(clippy::expect_used, clippy::unwrap_used)] // a panic is how a benchmark reports failure

use std::path::{Path, PathBuf};
use std::time::Instant;

use rapier2d::prelude::*;
use rf_homing::experiment::records::FrontController;
use rf_homing::model::maze::Maze;
use rf_homing::model::robot::{KheperaGeometry, NUM_IR_SENSORS, RobotModel, khepera_ir_mounts};
use rf_homing::model::sim::world::{WALL_THICKNESS_M, robot_builders};
use rf_homing::model::sim::{ContactModel, World};

/// Steps per timed repetition.
pub const STEPS: usize = 4000;
/// Timed repetitions (the median is reported).
pub const REPS: usize = 9;
/// The control step, seconds.
pub const DT_SECS: f64 = 0.032;

pub fn maze(stem: &str) -> Maze {
    Maze::load(Path::new(&format!(
        "{}/mazes/{stem}.json",
        env!("CARGO_MANIFEST_DIR")
    )))
    .expect("bundled maze")
}

pub fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Seconds `f` takes, the median of `reps` runs.
pub fn time<F: FnMut()>(reps: usize, mut f: F) -> f64 {
    median(
        (0..reps)
            .map(|_| {
                let t = Instant::now();
                f();
                t.elapsed().as_secs_f64()
            })
            .collect(),
    )
}

/// Of (1-thread, 2-thread) timings taken in alternation: the median of each and the median
/// of their paired ratios (the speed-up).
pub fn paired_medians(pairs: &[(f64, f64)]) -> (f64, f64, f64) {
    (
        median(pairs.iter().map(|p| p.0).collect()),
        median(pairs.iter().map(|p| p.1).collect()),
        median(pairs.iter().map(|p| p.0 / p.1).collect()),
    )
}

/// The paper protocol's front (`benches/data/paper-front`), sorted by file name.
pub fn paper_front() -> Vec<FrontController> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("benches/data/paper-front");
    let mut paths: Vec<PathBuf> = std::fs::read_dir(&dir)
        .expect("benches/data/paper-front")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "json"))
        .collect();
    paths.sort();
    paths
        .iter()
        .map(|p| rf_homing::output::controllers::load_controller(p).expect("controller"))
        .collect()
}

/// Nanoseconds per step, median over repetitions of `STEPS` steps.
pub fn ns_per_step(mut run: impl FnMut() -> f64) -> f64 {
    let mut sink = 0.0;
    let t: Vec<f64> = (0..REPS)
        .map(|_| {
            let t = Instant::now();
            sink += run();
            t.elapsed().as_secs_f64() / STEPS as f64 * 1e9
        })
        .collect();
    std::hint::black_box(sink);
    median(t)
}

/// A scenario: where the robot starts and what it is told each step.
pub struct Scenario {
    /// What it is, in words.
    pub name: &'static str,
    /// Where (the start pose is the maze's).
    pub maze: Maze,
    /// The forward speed (m/s) and turn rate (rad/s) at each step.
    pub command: fn(usize) -> (f64, f64),
}

/// A circle of 0.1 m radius in the middle of the arena: never within 8 cm of a wall.
pub fn circling(_: usize) -> (f64, f64) {
    (0.05, 0.5)
}

/// Full speed into the bottom wall at 30°, then along it; turned back up every 300 steps.
pub fn along_a_wall(k: usize) -> (f64, f64) {
    if k % 300 < 280 {
        (0.075, 0.0)
    } else {
        (0.0, 2.0)
    }
}

/// Pseudo-random commands changed every 10 steps (a fixed hash of the step, no RNG state).
pub fn random_driving(k: usize) -> (f64, f64) {
    let h = ((k / 10) as u64)
        .wrapping_mul(0x9e37_79b9_7f4a_7c15)
        .rotate_left(17);
    let u = (h >> 11) as f64 / (1u64 << 53) as f64;
    let w = ((h.wrapping_mul(0xbf58_476d_1ce4_e5b9) >> 11) as f64) / (1u64 << 53) as f64;
    (0.09 * (2.0 * u - 1.0), 3.0 * (2.0 * w - 1.0))
}

/// The IR mounts as (origin in robot frame, unit direction in robot frame).
pub type Mounts = [([f64; 2], [f64; 2]); NUM_IR_SENSORS];

pub fn mounts() -> Mounts {
    khepera_ir_mounts().map(|m| {
        (
            m.position_in_robot_m,
            [m.angle_rad.cos(), m.angle_rad.sin()],
        )
    })
}

/// The eight rays from a pose, in the maze frame.
pub fn rays_at(m: &Mounts, x: f64, y: f64, (c, s): (f64, f64)) -> ([[f64; 2]; 8], [[f64; 2]; 8]) {
    (
        m.map(|([fx, ly], _)| [x + c * fx - s * ly, y + s * fx + c * ly]),
        m.map(|(_, [dx, dy])| [c * dx - s * dy, s * dx + c * dy]),
    )
}

/// Ours: `World::step` + the eight rays.
pub fn ours(s: &Scenario, contact: ContactModel) -> f64 {
    let g = KheperaGeometry::default();
    let range = RobotModel::default().ir_table.range_m;
    let m = mounts();
    ns_per_step(|| {
        let mut world = World::with_contact_model(&s.maze, &g, DT_SECS, contact);
        let mut sum = 0.0;
        for k in 0..STEPS {
            let [x, y] = world.robot_position_m();
            let (o, d) = rays_at(&m, x, y, world.robot_heading_cos_sin());
            sum += world
                .cast_rays_m(&o, &d, range)
                .iter()
                .flatten()
                .sum::<f64>();
            let (v, w) = (s.command)(k);
            world.step(v, w);
        }
        sum
    })
}

/// A bare rapier2d loop: the maze's boxes, a dynamic ball, a pipeline step and eight query
/// pipeline ray casts every step.
pub fn bare_rapier(s: &Scenario) -> f64 {
    let g = KheperaGeometry::default();
    let range = RobotModel::default().ir_table.range_m as Real;
    let m = mounts();
    ns_per_step(|| {
        let mut physics = PhysicsWorld {
            gravity: Vector::ZERO,
            ..PhysicsWorld::default()
        };
        physics.integration_parameters.dt = DT_SECS as Real;
        for (cx, cy, hx, hy, rot) in boxes(&s.maze) {
            physics.insert_collider(
                ColliderBuilder::cuboid(hx as Real, hy as Real)
                    .translation(Vector::new(cx as Real, cy as Real))
                    .rotation(rot as Real)
                    .friction(0.0),
                None,
            );
        }
        let (body, collider) = robot_builders(&s.maze.robot_start, g.body_radius_m);
        let (body, _) = physics.insert(body, collider);
        let mut sum = 0.0;
        for k in 0..STEPS {
            let b = &physics.bodies[body];
            let (p, rot) = (b.translation(), *b.rotation());
            let (o, d) = rays_at(
                &m,
                f64::from(p.x),
                f64::from(p.y),
                (f64::from(rot.cos()), f64::from(rot.sin())),
            );
            let filter = QueryFilter::default().exclude_rigid_body(body);
            for (o, d) in o.iter().zip(&d) {
                let ray = Ray::new(
                    Vector::new(o[0] as Real, o[1] as Real),
                    Vector::new(d[0] as Real, d[1] as Real),
                );
                if let Some((_, t)) = physics.cast_ray(&ray, range, true, filter) {
                    sum += f64::from(t);
                }
            }
            let (v, w) = (s.command)(k);
            let b = &mut physics.bodies[body];
            b.set_linvel(
                Vector::new(
                    (v * f64::from(rot.cos())) as Real,
                    (v * f64::from(rot.sin())) as Real,
                ),
                true,
            );
            b.set_angvel(w as Real, true);
            physics.step();
        }
        sum
    })
}

/// The maze's walls and obstacles as (centre x, centre y, half x, half y, rotation rad).
pub fn boxes(maze: &Maze) -> Vec<(f64, f64, f64, f64, f64)> {
    let (w, h, t) = (maze.arena.width_m, maze.arena.height_m, WALL_THICKNESS_M);
    let mut out = vec![
        (w / 2.0, -t / 2.0, w / 2.0 + t, t / 2.0, 0.0),
        (w / 2.0, h + t / 2.0, w / 2.0 + t, t / 2.0, 0.0),
        (-t / 2.0, h / 2.0, t / 2.0, h / 2.0 + t, 0.0),
        (w + t / 2.0, h / 2.0, t / 2.0, h / 2.0 + t, 0.0),
    ];
    out.extend(maze.obstacles.iter().map(|o| {
        (
            o.center_m[0],
            o.center_m[1],
            o.size_m[0] / 2.0,
            o.size_m[1] / 2.0,
            o.rotation_deg.to_radians(),
        )
    }));
    out
}
