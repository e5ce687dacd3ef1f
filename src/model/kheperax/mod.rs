//! Kheperax (QDax's Khepera maze benchmark, `kheperax==0.2.0`), the field's reference maze task for quality-diversity, re-implemented exactly: its robot (a disc of radius 0.015 with three lasers and two bumpers), its policy (an MLP of one hidden layer of 8), its episode, fitness and descriptor — float32 throughout, with the numerics of its XLA:CPU build (docs/kheperax.md), so that the same policy ends at the same place bit for bit.
//!
//! `world` holds the walls and the sensors, `policy` the MLP, `episode` the step and the two
//! contacts (Kheperax's own, and a sliding one), whole or a step at a time, `numerics` XLA's float32 rules,
//! `fused` the episode's second build for CPUs with fused multiply-add.

pub mod episode;
mod fused;
pub mod numerics;
pub mod policy;
pub mod world;

pub use episode::{
    Contact, DEFAULT_EPISODE_STEPS, KheperaxOutcome, LONG_EPISODE_STEPS, MAX_WHEEL_STEP,
    StepOutcome, Stepper, run_episode,
};
pub use policy::{Mlp, NUM_HIDDEN, NUM_PARAMS, initial_params};
pub use world::{KheperaxWorld, LaserCodegen, Pose32, Segment};

/// Kheperax's QD-score offset (`default_qd_metrics(qd_offset = 0.5)`): every filled cell adds
/// its fitness plus this, so that the score grows with coverage (fitness is at most 0).
pub const QD_OFFSET: f64 = 0.5;
