//! The floor, side by side (`cargo bench --bench floor`): our simulation step (disc motion + eight IR rays) against a bare rapier2d loop and against pure kinematics with analytic ray casts, the physical limit of this model, in free motion, along a wall and in random driving through the S-maze.
//!
//! Every contender does the same work per step: move the disc at a commanded forward speed and
//! turn rate, then cast the eight IR rays (5 cm) from their mounts. The bare rapier2d loop is
//! a `PhysicsWorld` with the maze's boxes and a dynamic ball, stepped every step, its rays
//! through rapier's query pipeline; the kinematic floor integrates x += v·cos θ·dt, … and
//! casts the rays analytically (slab test) against the boxes their segments' bounding boxes
//! reach, with no contacts at all (so along a wall it is a floor for the arithmetic only, not a
//! valid simulation). Ours is `World::step` + `World::cast_rays_m` under both contact models.
//! A whole episode step (sensing with noise, an evolved network, F1) is timed beside them for
//! context. Figures are medians of repetitions, ns per step, and the ratio to the kinematic
//! floor.

#![allow(clippy::expect_used, clippy::unwrap_used)] // a panic is how a test or a benchmark reports failure

mod common;

use std::path::Path;

use common::{
    DT_SECS, REPS, STEPS, Scenario, along_a_wall, bare_rapier, boxes, circling, maze, mounts,
    ns_per_step, ours, random_driving, rays_at,
};
use rf_homing::model::ann::Network;
use rf_homing::model::brain::Brain;
use rf_homing::model::robot::{KheperaGeometry, RobotModel};
use rf_homing::model::sim::{ContactModel, Controller, Episode, Observation, WheelSpeeds};
use rf_homing::output::controllers::load_controller;

/// The kinematic floor: exact differential-drive kinematics, no contacts, the eight rays cast
/// analytically (into the box's frame, then a slab test) against the boxes whose bounding box
/// the ray's segment reaches (a linear scan of the maze's boxes).
fn kinematic_floor(s: &Scenario) -> f64 {
    let range = RobotModel::default().ir_table.range_m;
    let m = mounts();
    // (centre, half sizes, cos, sin, bounding box min, max)
    let boxes: Vec<_> = boxes(&s.maze)
        .into_iter()
        .map(|(cx, cy, hx, hy, r)| {
            let (c, sn) = (r.cos(), r.sin());
            let (ex, ey) = (c.abs() * hx + sn.abs() * hy, sn.abs() * hx + c.abs() * hy);
            (
                cx,
                cy,
                hx,
                hy,
                c,
                sn,
                [cx - ex, cy - ey],
                [cx + ex, cy + ey],
            )
        })
        .collect();
    ns_per_step(|| {
        let start = s.maze.robot_start;
        let (mut x, mut y) = (start.position_m[0], start.position_m[1]);
        let mut heading = start.heading_deg.to_radians();
        let mut sum = 0.0;
        for k in 0..STEPS {
            let (sin_h, cos_h) = heading.sin_cos();
            let (o, d) = rays_at(&m, x, y, (cos_h, sin_h));
            for (o, d) in o.iter().zip(&d) {
                let end = [o[0] + d[0] * range, o[1] + d[1] * range];
                let (lo, hi) = (
                    [o[0].min(end[0]), o[1].min(end[1])],
                    [o[0].max(end[0]), o[1].max(end[1])],
                );
                let mut best = range;
                for &(cx, cy, hx, hy, c, sn, bmin, bmax) in &boxes {
                    if bmin[0] > hi[0] || bmax[0] < lo[0] || bmin[1] > hi[1] || bmax[1] < lo[1] {
                        continue;
                    }
                    // Into the box's frame.
                    let (px, py) = (o[0] - cx, o[1] - cy);
                    let (lx, ly) = (c * px + sn * py, -sn * px + c * py);
                    let (dx, dy) = (c * d[0] + sn * d[1], -sn * d[0] + c * d[1]);
                    let (mut t0, mut t1) = (0.0_f64, best);
                    for (p, dir, half) in [(lx, dx, hx), (ly, dy, hy)] {
                        if dir == 0.0 {
                            if p.abs() > half {
                                t0 = f64::INFINITY;
                            }
                        } else {
                            let (a, b) = ((-half - p) / dir, (half - p) / dir);
                            t0 = t0.max(a.min(b));
                            t1 = t1.min(a.max(b));
                        }
                    }
                    if t0 <= t1 && t0 < best {
                        best = t0;
                    }
                }
                sum += best;
            }
            let (v, w) = (s.command)(k);
            x += v * cos_h * DT_SECS;
            y += v * sin_h * DT_SECS;
            heading += w * DT_SECS;
        }
        sum
    })
}

/// A controller that replays a scenario's commands as wheel speeds, after running an evolved
/// network (6 hidden neurons, the paper front's largest) on the readings, as a controller
/// would: the step then costs what an evolved controller's does, on a path fixed in advance.
struct Replay {
    k: usize,
    command: fn(usize) -> (f64, f64),
    geometry: KheperaGeometry,
    network: Network,
}

impl Controller for Replay {
    fn wheel_speeds(&mut self, observation: &Observation) -> WheelSpeeds {
        std::hint::black_box(self.network.forward(&observation.network_inputs()));
        let (v, w) = (self.command)(self.k);
        self.k += 1;
        let g = &self.geometry;
        // v = r (ωL + ωR)/2, ω = r (ωR − ωL)/axle.
        let sum = 2.0 * v / g.wheel_radius_m;
        let diff = w * g.axle_length_m / g.wheel_radius_m;
        WheelSpeeds {
            left_rad_per_s: (sum - diff) / 2.0,
            right_rad_per_s: (sum + diff) / 2.0,
        }
    }
}

/// A whole episode step (noise, the eight rays, the receiver, the commands, F1).
fn episode_step(s: &Scenario) -> f64 {
    let model = RobotModel::default();
    let mut maze = s.maze.clone();
    maze.time_limit_secs = STEPS as f64 * model.control_step_secs + 1.0;
    let network = load_controller(Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/benches/data/paper-front/run7-id1572.json"
    )))
    .expect("controller")
    .network;
    let Brain::FeedForward(network) = network else {
        panic!("the benchmark's controller is the paper's feed-forward kind");
    };
    ns_per_step(|| {
        let mut e = Episode::new(&maze, &model, 1);
        let mut c = Replay {
            k: 0,
            command: s.command,
            geometry: model.geometry,
            network: network.clone(),
        };
        for _ in 0..STEPS {
            e.step(&mut c);
        }
        e.fitness_f1()
    })
}

fn main() {
    let mut open = maze("arena");
    open.robot_start.position_m = [0.5, 0.4];
    open.robot_start.heading_deg = 0.0;
    let mut wall = maze("arena");
    wall.robot_start.position_m = [0.3, 0.1];
    wall.robot_start.heading_deg = -30.0;
    let scenarios = [
        Scenario {
            name: "free motion (circling in the open arena)",
            maze: open,
            command: circling,
        },
        Scenario {
            name: "along a wall (arena)",
            maze: wall,
            command: along_a_wall,
        },
        Scenario {
            name: "random driving (S-maze)",
            maze: maze("s-maze"),
            command: random_driving,
        },
    ];
    println!(
        "rf-homing floor: ns per step (disc motion + 8 IR rays), median of {REPS} × {STEPS} steps, one thread"
    );
    for s in &scenarios {
        let floor = kinematic_floor(s);
        let ours_parry = ours(s, ContactModel::ParryProjection);
        let ours_rapier = ours(s, ContactModel::RapierSolver);
        let bare = bare_rapier(s);
        let episode = episode_step(s);
        println!("{}:", s.name);
        println!("  pure kinematics + analytic rays (floor): {floor:8.0} ns");
        println!(
            "  ours, parry projection (default):       {ours_parry:8.0} ns = {:.2}× the floor",
            ours_parry / floor
        );
        println!(
            "  ours, rapier solver model:              {ours_rapier:8.0} ns = {:.2}× the floor",
            ours_rapier / floor
        );
        println!(
            "  bare rapier2d loop (step + 8 casts):    {bare:8.0} ns = {:.2}× the floor",
            bare / floor
        );
        println!(
            "  whole episode step (noise, network, F1): {episode:7.0} ns = {:.2}× the floor",
            episode / floor
        );
    }
}
