//! A hand-written Braitenberg-style obstacle avoider: the built-in baseline controller.

use super::{Controller, Observation, WheelSpeeds};

/// Drives ahead at `cruise` of the motor limit, slows down as the front sensors light up,
/// and turns away from whatever the side sensors see: a reading on the left (ds0–ds2) speeds
/// the left wheel up and slows the right one, and the other way round. A wall met head-on turns
/// it to the right (`front_turn`) so that it never stalls facing a wall or a corner.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BraitenbergAvoider {
    /// The motor limit, rad/s.
    pub limit_rad_per_s: f64,
    /// Cruise speed as a fraction of the limit.
    pub cruise: f64,
    /// Turn gain per sensor ds0..ds5, as a fraction of the limit per unit of normalised reading
    /// (the rear sensors take no part).
    pub side_gains: [f64; 6],
    /// How much the front reading (the larger of ds2, ds3) brakes, per unit.
    pub front_brake: f64,
    /// Extra right turn per unit of front reading.
    pub front_turn: f64,
}

impl BraitenbergAvoider {
    /// The baseline with its default gains for a given motor limit.
    pub fn new(limit_rad_per_s: f64) -> Self {
        Self {
            limit_rad_per_s,
            cruise: 0.8,
            side_gains: [0.6, 1.2, 1.2, 1.2, 1.2, 0.6],
            front_brake: 1.5,
            front_turn: 1.0,
        }
    }
}

impl Controller for BraitenbergAvoider {
    fn wheel_speeds(&mut self, observation: &Observation) -> WheelSpeeds {
        let ir = &observation.ir_norm;
        let g = &self.side_gains;
        let left_seen: f64 = (0..3).map(|k| g[k] * ir[k]).sum();
        let right_seen: f64 = (3..6).map(|k| g[k] * ir[k]).sum();
        let front = ir[2].max(ir[3]);
        let forward = self.cruise * (1.0 - self.front_brake * front);
        // Positive turn: clockwise (to the right).
        let turn = left_seen - right_seen + self.front_turn * front;
        WheelSpeeds {
            left_rad_per_s: (forward + turn).clamp(-1.0, 1.0) * self.limit_rad_per_s,
            right_rad_per_s: (forward - turn).clamp(-1.0, 1.0) * self.limit_rad_per_s,
        }
    }
}
