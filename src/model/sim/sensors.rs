//! Sensing: the eight IR rays through rapier's query pipeline with Webots' lookup table and noise, and the RF receiver's 1/r² signal.

use rand_distr::{Distribution, StandardNormal};

use crate::model::maze::Maze;
use crate::model::rng::SimRng;
use crate::model::robot::{NUM_IR_SENSORS, RobotModel, khepera_ir_mounts};

use super::world::{Pose2, World};

/// What the robot senses in one control step.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Observation {
    /// IR readings in lookup-table units (0 = nothing within 5 cm, 1023 = touching).
    pub ir_raw: [f64; NUM_IR_SENSORS],
    /// IR readings normalised to [0, 1].
    pub ir_norm: [f64; NUM_IR_SENSORS],
    /// The receiver's S ∈ [1, 50] (1: nothing received).
    pub rf_signal: f64,
    /// S normalised to [0, 1].
    pub rf_norm: f64,
}

impl Observation {
    /// The highest normalised IR activity (the fitness' `i`).
    pub fn max_ir_norm(&self) -> f64 {
        self.ir_norm.iter().copied().fold(0.0, f64::max)
    }

    /// The network's nine inputs: eight IR values then the receiver, all in [0, 1].
    pub fn network_inputs(&self) -> [f64; NUM_IR_SENSORS + 1] {
        let mut x = [0.0; NUM_IR_SENSORS + 1];
        x[..NUM_IR_SENSORS].copy_from_slice(&self.ir_norm);
        x[NUM_IR_SENSORS] = self.rf_norm;
        x
    }
}

/// The IR mounts with their looking directions as unit vectors, computed once.
struct IrRays {
    position_in_robot_m: [[f64; 2]; NUM_IR_SENSORS],
    direction_in_robot: [[f64; 2]; NUM_IR_SENSORS],
}

fn ir_rays() -> &'static IrRays {
    static RAYS: std::sync::OnceLock<IrRays> = std::sync::OnceLock::new();
    RAYS.get_or_init(|| {
        let mounts = khepera_ir_mounts();
        IrRays {
            position_in_robot_m: mounts.map(|m| m.position_in_robot_m),
            direction_in_robot: mounts.map(|m| [m.angle_rad.cos(), m.angle_rad.sin()]),
        }
    })
}

/// Reads every sensor at a pose whose heading is given as (cos, sin); `rng` draws the noise
/// when sensor noise is on.
pub fn sense(
    world: &World,
    maze: &Maze,
    model: &RobotModel,
    pose: Pose2,
    rng: &mut SimRng,
) -> Observation {
    let (c, s) = (pose.heading_rad.cos(), pose.heading_rad.sin());
    sense_with_heading(world, maze, model, [pose.x_m, pose.y_m], (c, s), rng)
}

/// [`sense`] with the heading as (cos, sin), as the episode loop has it.
pub fn sense_with_heading(
    world: &World,
    maze: &Maze,
    model: &RobotModel,
    position_m: [f64; 2],
    heading: (f64, f64),
    rng: &mut SimRng,
) -> Observation {
    let distance_m = maze.distance_to_emitter_m(position_m);
    sense_at(world, maze, model, position_m, heading, distance_m, rng)
}

/// [`sense_with_heading`] with the distance to the emitter already known (the episode loop
/// computes it once per step).
pub(crate) fn sense_at(
    world: &World,
    maze: &Maze,
    model: &RobotModel,
    position_m: [f64; 2],
    (c, s): (f64, f64),
    distance_m: f64,
    rng: &mut SimRng,
) -> Observation {
    let mut obs = Observation::default();
    let table = &model.ir_table;
    let max_value = table.max_value();
    let rays = ir_rays();
    let origins_m: [[f64; 2]; NUM_IR_SENSORS] = std::array::from_fn(|i| {
        let [fx, ly] = rays.position_in_robot_m[i];
        [
            position_m[0] + c * fx - s * ly,
            position_m[1] + s * fx + c * ly,
        ]
    });
    let directions: [[f64; 2]; NUM_IR_SENSORS] = std::array::from_fn(|i| {
        let [dx, dy] = rays.direction_in_robot[i];
        [c * dx - s * dy, s * dx + c * dy]
    });
    let hits = world.cast_rays_m(&origins_m, &directions, table.range_m);
    for (i, hit) in hits.into_iter().enumerate() {
        let (value, noise_rel) = table.lookup(hit);
        let noisy = if model.noise.sensors && noise_rel > 0.0 {
            let z: f64 = StandardNormal.sample(rng);
            value * (1.0 + noise_rel * z)
        } else {
            value
        };
        obs.ir_raw[i] = noisy.clamp(0.0, max_value);
        obs.ir_norm[i] = obs.ir_raw[i] / max_value;
    }
    let radio = &model.radio;
    let mut signal = radio.signal(distance_m, maze.emitter.range_m);
    if model.noise.sensors && radio.noise_rel > 0.0 && distance_m <= maze.emitter.range_m {
        let z: f64 = StandardNormal.sample(rng);
        signal = (signal * (1.0 + radio.noise_rel * z)).clamp(radio.signal_min, radio.signal_max);
    }
    obs.rf_signal = signal;
    obs.rf_norm = radio.normalise(signal);
    obs
}
