//! The Khepera I as Webots models it: body and wheel geometry, the eight IR sensors and their lookup table, the RF receiver, noise.
//!
//! Robot frame: x forward, y to the left, metres; angles in radians, counter-clockwise.
//! Every number comes from `REFERENCE.md` (Webots' `k-team/khepera1` proto and radio model);
//! where a value is our own reading it says so.

use serde::{Deserialize, Serialize};

/// Number of IR distance sensors.
pub const NUM_IR_SENSORS: usize = 8;

/// Body and wheels.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct KheperaGeometry {
    /// Body radius (the real robot is 55 mm across; Webots' cylinder is 0.0285 m).
    pub body_radius_m: f64,
    /// Wheel radius.
    pub wheel_radius_m: f64,
    /// Distance between the wheels' contact points (wheels at x = ±0.026 m).
    pub axle_length_m: f64,
    /// Motor speed limit (Webots' default `maxVelocity`), rad/s: 0.075 m/s at the rim.
    pub wheel_speed_limit_rad_per_s: f64,
}

impl Default for KheperaGeometry {
    fn default() -> Self {
        Self {
            body_radius_m: 0.0285,
            wheel_radius_m: 0.0075,
            axle_length_m: 0.052,
            wheel_speed_limit_rad_per_s: 10.0,
        }
    }
}

impl KheperaGeometry {
    /// The rim speed at the motor limit, m/s.
    pub fn max_speed_m_per_s(&self) -> f64 {
        self.wheel_radius_m * self.wheel_speed_limit_rad_per_s
    }
}

/// One IR sensor's mounting in the robot frame.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct IrMount {
    /// Webots' name.
    pub name: &'static str,
    /// Position, robot frame (forward, left), metres.
    pub position_in_robot_m: [f64; 2],
    /// Looking direction, radians from straight ahead, positive to the left.
    pub angle_rad: f64,
}

/// The eight sensors of `k-team/khepera1`, converted from Webots' frame (REFERENCE.md's table,
/// whose positions are (to the right, forward)).
pub fn khepera_ir_mounts() -> [IrMount; NUM_IR_SENSORS] {
    // (name, angle in degrees, right m, forward m), exactly as REFERENCE.md lists them.
    const TABLE: [(&str, f64, f64, f64); NUM_IR_SENSORS] = [
        ("ds0", 85.0, -0.0245, 0.012),
        ("ds1", 45.0, -0.0185, 0.021),
        ("ds2", 0.0, -0.0075, 0.027),
        ("ds3", 0.0, 0.0075, 0.027),
        ("ds4", -45.0, 0.0185, 0.021),
        ("ds5", -85.0, 0.0245, 0.012),
        ("ds6", 180.0, 0.009, -0.026),
        ("ds7", 180.0, -0.009, -0.026),
    ];
    TABLE.map(|(name, deg, right_m, forward_m)| IrMount {
        name,
        position_in_robot_m: [forward_m, -right_m],
        angle_rad: deg.to_radians(),
    })
}

/// The IR lookup table of the SFH900 sensor in Webots: `distance → value` linear between the
/// two rows, with Gaussian noise whose standard deviation is `noise_rel × value`, itself
/// interpolated between the rows.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IrTable {
    /// Reading at contact (0 m).
    pub value_at_contact: f64,
    /// Relative noise at contact.
    pub noise_rel_at_contact: f64,
    /// Distance at which the reading falls to 0 (the ray's length), metres.
    pub range_m: f64,
    /// Reading at `range_m`.
    pub value_at_range: f64,
    /// Relative noise at `range_m`.
    pub noise_rel_at_range: f64,
    /// Webots' reflection factor f: the distance is divided by it (≈1 for plain walls).
    pub reflection_factor: f64,
}

impl Default for IrTable {
    fn default() -> Self {
        Self {
            value_at_contact: 1023.0,
            noise_rel_at_contact: 0.0,
            range_m: 0.05,
            value_at_range: 0.0,
            noise_rel_at_range: 0.01,
            reflection_factor: 1.0,
        }
    }
}

impl IrTable {
    /// Noise-free reading and the relative noise at a hit distance (`None`: nothing in range).
    pub fn lookup(&self, distance_m: Option<f64>) -> (f64, f64) {
        let Some(d) = distance_m else {
            return (self.value_at_range, 0.0);
        };
        let d = (d / self.reflection_factor).clamp(0.0, self.range_m);
        let t = d / self.range_m;
        let value = self.value_at_contact + t * (self.value_at_range - self.value_at_contact);
        let noise =
            self.noise_rel_at_contact + t * (self.noise_rel_at_range - self.noise_rel_at_contact);
        (value, noise)
    }

    /// The highest reading the table gives, used to normalise readings to [0, 1].
    pub fn max_value(&self) -> f64 {
        self.value_at_contact.max(self.value_at_range)
    }
}

/// The RF receiver as the paper reads Webots' radio: s = 1/r² inside the range, clamped to
/// `[signal_min, signal_max]`; `signal_min` when nothing is received.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RadioModel {
    /// The value S takes when nothing is received (the paper's S ∈ [1, 50]: 1).
    pub signal_min: f64,
    /// The cap on S (50, reached within 0.141 m).
    pub signal_max: f64,
    /// Gaussian noise proportional to s (Webots' optional radio noise); the paper names none: 0.
    pub noise_rel: f64,
}

impl Default for RadioModel {
    fn default() -> Self {
        Self {
            signal_min: 1.0,
            signal_max: 50.0,
            noise_rel: 0.0,
        }
    }
}

impl RadioModel {
    /// Noise-free S at distance `r` from an emitter of the given range.
    pub fn signal(&self, distance_m: f64, range_m: f64) -> f64 {
        if distance_m > range_m {
            return self.signal_min;
        }
        let s = 1.0 / distance_m.max(f64::MIN_POSITIVE).powi(2);
        s.clamp(self.signal_min, self.signal_max)
    }

    /// S mapped to [0, 1] as the network's receiver input.
    pub fn normalise(&self, s: f64) -> f64 {
        ((s - self.signal_min) / (self.signal_max - self.signal_min)).clamp(0.0, 1.0)
    }
}

/// Noise switches and levels.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NoiseConfig {
    /// Sensor noise (IR lookup-table noise, radio noise) on or off.
    pub sensors: bool,
    /// Wheel noise on or off.
    pub wheels: bool,
    /// Wheel slip: each wheel's speed is multiplied by (1 + N(0, this)) every step. Our reading of
    /// Webots' `DifferentialWheels.slipNoise`, whose default is 0.1.
    pub wheel_slip_rel: f64,
}

impl Default for NoiseConfig {
    fn default() -> Self {
        Self {
            sensors: true,
            wheels: true,
            wheel_slip_rel: 0.1,
        }
    }
}

impl NoiseConfig {
    /// No noise at all.
    pub fn off() -> Self {
        Self {
            sensors: false,
            wheels: false,
            ..Self::default()
        }
    }
}

/// Everything about the robot that the simulation needs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotModel {
    /// Body and wheels.
    pub geometry: KheperaGeometry,
    /// IR lookup table.
    pub ir_table: IrTable,
    /// Radio.
    pub radio: RadioModel,
    /// Noise.
    pub noise: NoiseConfig,
    /// The control step (Webots' default basic time step, 32 ms).
    pub control_step_secs: f64,
}

impl Default for RobotModel {
    fn default() -> Self {
        Self {
            geometry: KheperaGeometry::default(),
            ir_table: IrTable::default(),
            radio: RadioModel::default(),
            noise: NoiseConfig::default(),
            control_step_secs: 0.032,
        }
    }
}
