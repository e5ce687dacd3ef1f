//! The episode runner: a controller drives the robot through a maze for the time limit; out come the trajectory, F1, the homing time and the collisions.

use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};

use crate::model::maze::Maze;
use crate::model::rng::{SimRng, rng_from_seed};
use crate::model::robot::RobotModel;

use super::sensors::{Observation, sense_at};
use super::world::{ContactModel, Pose2, World};
use super::{Controller, WheelSpeeds};

/// How often a trajectory keeps a pose: every this many control steps (8 × 32 ms ≈ 0.26 s).
pub const DEFAULT_TRAJECTORY_STRIDE_STEPS: usize = 8;

/// The most poses a trajectory reserves room for up front (the validated bounds need at most
/// 112,502 at stride 1; more simply grow the vector).
const MAX_TRAJECTORY_PREALLOC: usize = 1 << 17;

/// What one episode produced.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EpisodeOutcome {
    /// Poses, down-sampled every `trajectory_stride_steps` (first and last pose always kept).
    pub trajectory: Vec<Pose2>,
    /// F1 = (1/T) Σ (1 − i)·S·V·W_L·W_R over the control steps, T in seconds.
    pub fitness_f1: f64,
    /// When the robot first came within the emitter's range, seconds (`None`: never).
    pub reached_at_secs: Option<f64>,
    /// How many times the robot started touching a wall or an obstacle.
    pub collisions: u32,
    /// Control steps spent touching a wall or an obstacle.
    pub steps_in_contact: u32,
    /// Control steps with a wall near: some IR sensor at [`NEAR_WALL_IR_NORM`] or more.
    pub steps_near_wall: u32,
    /// Control steps with the emitter heard (its signal above the receiver's floor,
    /// `RadioModel::signal_min`).
    pub steps_heard: u32,
    /// Control steps taken.
    pub steps: u32,
    /// Simulated time, seconds.
    pub duration_secs: f64,
}

/// A wall is near when an IR sensor reads at least this, normalised: half its top reading,
/// which the lookup table gives at about 2 cm (`model::robot`'s IR table).
pub const NEAR_WALL_IR_NORM: f64 = 0.5;

/// One control step, as the GUI's replay draws it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct StepRecord {
    /// Simulated time at the end of the step, seconds.
    pub time_secs: f64,
    /// Pose before the step (where the sensors read).
    pub pose: Pose2,
    /// What the sensors read.
    pub observation: Observation,
    /// What the controller asked for (clamped to the motor limit).
    pub command: WheelSpeeds,
    /// This step's term of F1's sum.
    pub fitness_term: f64,
}

/// One episode, steppable: the runner for evolution and the GUI's replay share it.
pub struct Episode<'a> {
    maze: &'a Maze,
    model: &'a RobotModel,
    world: World,
    rng: SimRng,
    step_index: usize,
    total_steps: usize,
    fitness_sum: f64,
    reached_at_secs: Option<f64>,
    collisions: u32,
    steps_in_contact: u32,
    steps_near_wall: u32,
    steps_heard: u32,
    was_in_contact: bool,
    /// From the robot's centre now to the emitter, metres (computed once per step: the
    /// receiver reads it and the arrival test uses it; exact within reach of the range,
    /// `Maze::distance_to_emitter_for_receiver_m`).
    distance_to_emitter_m: f64,
    /// A reading [`Episode::observe`] made that no [`Episode::act`] has used yet.
    sensed: Option<Observation>,
}

impl<'a> Episode<'a> {
    /// A fresh episode at the maze's start pose, its noise drawn from `seed`.
    pub fn new(maze: &'a Maze, model: &'a RobotModel, seed: u64) -> Self {
        Self::with_contact_model(maze, model, seed, ContactModel::default())
    }

    /// [`Episode::new`] with a chosen contact model.
    pub fn with_contact_model(
        maze: &'a Maze,
        model: &'a RobotModel,
        seed: u64,
        contact_model: ContactModel,
    ) -> Self {
        let world = World::with_contact_model(
            maze,
            &model.geometry,
            model.control_step_secs,
            contact_model,
        );
        let total_steps = (maze.time_limit_secs / model.control_step_secs).round() as usize;
        let distance_to_emitter_m = maze.distance_to_emitter_m(world.robot_position_m());
        let start = maze.robot_start.position_m;
        let reached_at_secs =
            (maze.distance_to_emitter_m(start) <= maze.emitter.range_m).then_some(0.0);
        Self {
            maze,
            model,
            world,
            rng: rng_from_seed(seed),
            step_index: 0,
            total_steps,
            fitness_sum: 0.0,
            reached_at_secs,
            collisions: 0,
            steps_in_contact: 0,
            steps_near_wall: 0,
            steps_heard: 0,
            was_in_contact: false,
            distance_to_emitter_m,
            sensed: None,
        }
    }

    /// Whether the time limit is reached.
    pub fn is_done(&self) -> bool {
        self.step_index >= self.total_steps
    }

    /// The number of control steps in the whole episode.
    pub fn total_steps(&self) -> usize {
        self.total_steps
    }

    /// Lets the episode run on to `total_steps` control steps in all (the robustness tests'
    /// second time budget); F1 still divides by the maze's own time limit.
    pub fn run_on_to(&mut self, total_steps: usize) {
        self.total_steps = self.total_steps.max(total_steps);
    }

    /// Control steps taken so far.
    pub fn steps_taken(&self) -> usize {
        self.step_index
    }

    /// The robot's pose now.
    pub fn pose(&self) -> Pose2 {
        self.world.robot_pose()
    }

    /// The physics world (for drawing rays).
    pub fn world(&self) -> &World {
        &self.world
    }

    /// One control step: sense, ask the controller, score, move.
    pub fn step(&mut self, controller: &mut dyn Controller) -> StepRecord {
        let pose = self.world.robot_pose();
        let (observation, command, fitness_term) = self.advance(controller);
        StepRecord {
            time_secs: self.step_index as f64 * self.model.control_step_secs,
            pose,
            observation,
            command,
            fitness_term,
        }
    }

    /// [`Self::step`] without the record's pose (whose heading costs an `atan2`). Inlined, so
    /// that a caller that drops the reading (the episode's own loop) does not copy it.
    #[inline]
    fn advance(&mut self, controller: &mut dyn Controller) -> (Observation, WheelSpeeds, f64) {
        let observation = match self.sensed.take() {
            Some(o) => o,
            None => self.sense_now(),
        };
        let asked = controller.wheel_speeds(&observation);
        let (command, fitness_term) = self.apply(&observation, asked);
        (observation, command, fitness_term)
    }

    /// The first half of a step, for a controller outside the episode's loop (the Python
    /// package's Gymnasium environments): what the sensors read now, their noise drawn.
    /// Asking again before [`Self::act`] gives the same reading.
    pub fn observe(&mut self) -> Observation {
        if let Some(o) = self.sensed {
            return o;
        }
        let o = self.sense_now();
        self.sensed = Some(o);
        o
    }

    /// The second half: the wheel speeds asked for the reading [`Self::observe`] gave (read
    /// now if it was not), scored and driven — the same draws and arithmetic as
    /// [`Self::step`] with a controller that asks for them. Gives the reading, the command
    /// (clamped to the motor limit) and this step's term of F1's sum.
    pub fn act(&mut self, asked: WheelSpeeds) -> (Observation, WheelSpeeds, f64) {
        let observation = match self.sensed.take() {
            Some(o) => o,
            None => self.sense_now(),
        };
        let (command, fitness_term) = self.apply(&observation, asked);
        (observation, command, fitness_term)
    }

    fn sense_now(&mut self) -> Observation {
        sense_at(
            &self.world,
            self.maze,
            self.model,
            self.world.robot_position_m(),
            self.world.robot_heading_cos_sin(),
            self.distance_to_emitter_m,
            &mut self.rng,
        )
    }

    /// Scores and drives the wheel speeds asked for `observation`: the command (clamped to
    /// the motor limit) and this step's term of F1's sum. The reading is borrowed, not
    /// copied: it is most of a step's data, and the step costs a quarter of a microsecond.
    fn apply(&mut self, observation: &Observation, asked: WheelSpeeds) -> (WheelSpeeds, f64) {
        let model = self.model;
        let limit = model.geometry.wheel_speed_limit_rad_per_s;
        let command = WheelSpeeds {
            left_rad_per_s: finite_or_zero(asked.left_rad_per_s).clamp(-limit, limit),
            right_rad_per_s: finite_or_zero(asked.right_rad_per_s).clamp(-limit, limit),
        };
        let fitness_term = fitness_term(observation, command, limit);
        self.fitness_sum += fitness_term;
        self.steps_near_wall += u32::from(observation.max_ir_norm() >= NEAR_WALL_IR_NORM);
        self.steps_heard += u32::from(observation.rf_signal > model.radio.signal_min);

        let (mut left, mut right) = (command.left_rad_per_s, command.right_rad_per_s);
        if model.noise.wheels && model.noise.wheel_slip_rel > 0.0 {
            let zl: f64 = StandardNormal.sample(&mut self.rng);
            let zr: f64 = StandardNormal.sample(&mut self.rng);
            left *= 1.0 + model.noise.wheel_slip_rel * zl;
            right *= 1.0 + model.noise.wheel_slip_rel * zr;
        }
        let g = &model.geometry;
        let forward_m_per_s = g.wheel_radius_m * (left + right) / 2.0;
        let turn_rad_per_s = g.wheel_radius_m * (right - left) / g.axle_length_m;
        self.world.step(forward_m_per_s, turn_rad_per_s);
        self.step_index += 1;
        let time_secs = self.step_index as f64 * model.control_step_secs;

        let in_contact = self.world.robot_in_contact();
        if in_contact {
            self.steps_in_contact += 1;
            if !self.was_in_contact {
                self.collisions += 1;
            }
        }
        self.was_in_contact = in_contact;
        self.distance_to_emitter_m = self
            .maze
            .distance_to_emitter_for_receiver_m(self.world.robot_position_m());
        if self.reached_at_secs.is_none() && self.distance_to_emitter_m <= self.maze.emitter.range_m
        {
            self.reached_at_secs = Some(time_secs);
        }
        (command, fitness_term)
    }

    /// F1 so far: the sum of the terms divided by the episode's full duration.
    pub fn fitness_f1(&self) -> f64 {
        self.fitness_sum / self.maze.time_limit_secs
    }

    /// When the robot first came within range, if it did.
    pub fn reached_at_secs(&self) -> Option<f64> {
        self.reached_at_secs
    }

    /// Collisions so far.
    pub fn collisions(&self) -> u32 {
        self.collisions
    }

    /// Control steps touching a wall or an obstacle so far.
    pub fn steps_in_contact(&self) -> u32 {
        self.steps_in_contact
    }

    /// The maze.
    pub fn maze(&self) -> &Maze {
        self.maze
    }

    fn outcome(&self, trajectory: Vec<Pose2>) -> EpisodeOutcome {
        EpisodeOutcome {
            trajectory,
            fitness_f1: self.fitness_f1(),
            reached_at_secs: self.reached_at_secs,
            collisions: self.collisions,
            steps_in_contact: self.steps_in_contact,
            steps_near_wall: self.steps_near_wall,
            steps_heard: self.steps_heard,
            steps: self.step_index as u32,
            duration_secs: self.step_index as f64 * self.model.control_step_secs,
        }
    }
}

fn finite_or_zero(v: f64) -> f64 {
    if v.is_finite() { v } else { 0.0 }
}

/// One step's term of F1: (1 − i)·S·V·W_L·W_R (REFERENCE.md's reading of the paper's eq. 1).
pub fn fitness_term(observation: &Observation, command: WheelSpeeds, limit_rad_per_s: f64) -> f64 {
    let i = observation.max_ir_norm();
    let (l, r) = (
        command.left_rad_per_s / limit_rad_per_s,
        command.right_rad_per_s / limit_rad_per_s,
    );
    let v = (l.abs() + r.abs()) / 2.0;
    let w_l = (l + 1.0) / 2.0;
    let w_r = (r + 1.0) / 2.0;
    (1.0 - i) * observation.rf_signal * v * w_l * w_r
}

/// Runs a whole episode and keeps every `stride_steps`-th pose of the trajectory.
pub fn run_episode(
    maze: &Maze,
    model: &RobotModel,
    controller: &mut dyn Controller,
    seed: u64,
    stride_steps: usize,
) -> EpisodeOutcome {
    let mut episode = Episode::new(maze, model, seed);
    let stride = stride_steps.max(1);
    // A hint only, capped: an unvalidated maze may ask for any number of steps.
    let mut trajectory =
        Vec::with_capacity((episode.total_steps() / stride + 2).min(MAX_TRAJECTORY_PREALLOC));
    while !episode.is_done() {
        if episode.step_index.is_multiple_of(stride) {
            trajectory.push(episode.pose());
        }
        episode.advance(controller);
    }
    trajectory.push(episode.pose());
    episode.outcome(trajectory)
}
