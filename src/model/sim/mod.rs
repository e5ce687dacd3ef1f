//! The simulation core: a rapier2d world, the robot's sensors and wheels, and the episode runner that scores a controller.

pub mod baseline;
pub mod episode;
pub mod sensors;
pub mod world;

pub use baseline::{
    BaselineKind, BraitenbergAvoider, WIDE_SEARCH_TURN, WallFollower, WallFollowerWithMemory,
    WallSide,
};
pub use episode::{Episode, EpisodeOutcome, NEAR_WALL_IR_NORM, StepRecord, run_episode};
pub use sensors::Observation;
pub use world::{ContactModel, Pose2, World};

/// Wheel speed commands, rad/s (positive drives forward).
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct WheelSpeeds {
    /// Left wheel, rad/s.
    pub left_rad_per_s: f64,
    /// Right wheel, rad/s.
    pub right_rad_per_s: f64,
}

/// Anything that turns sensor readings into wheel speeds once per control step.
pub trait Controller {
    /// The wheel speeds for this step (the simulation clamps them to the motor limit).
    fn wheel_speeds(&mut self, observation: &Observation) -> WheelSpeeds;
}
