//! Replay: a selected controller (or the built-in baseline) drives the robot in any maze, animated with play, pause, scrub and speed, with its sensor values and its network — the Khepera by the simulation, a Kheperax policy by Kheperax's own episode (`kheperax`); `network` draws a Khepera controller's network.

pub mod kheperax;
pub mod network;

use std::sync::Arc;

use crate::experiment::config::KheperaxSettings;
use crate::experiment::records::FrontController;
use crate::experiment::task::ann_controller;
use crate::model::ann::{NUM_INPUTS, NUM_OUTPUTS};
use crate::model::brain::{Brain, BrainController};
use crate::model::maze::Maze;
use crate::model::recurrent::HiddenState;
use crate::model::robot::{RadioModel, RobotModel};
use crate::model::sim::{BaselineKind, Controller, Episode, Pose2, StepRecord, WheelSpeeds};

use super::settings::{DEFAULT_REPLAY_SPEED, REPLAY_SPEED_RANGE};
use kheperax::KheperaxTrace;

/// What the replay's two F1s are, on hover: the paper's formula (REFERENCE.md) with this
/// model's signal range.
pub fn f1_hover(radio: &RadioModel, range_m: f64) -> String {
    format!(
        "F1 = (1/T) × the sum over control steps of (1 − i)·S·V·W_L·W_R. The receiver's \
         signal S is {:.0} out of the emitter's range ({range_m} m) and {:.1} to {:.0} within \
         it, so F1 is earned mostly near the emitter, the more the faster and straighter the \
         robot drives clear of walls (i: the highest IR activity; V: the mean wheel speed; \
         W_L, W_R: each wheel's speed from full reverse to full ahead, in [0, 1]); the sooner \
         it arrives, the more steps it earns there. The episode's F1 is this drive's; the \
         evolved F1 is what evolution scored (over its training mazes, with the progress \
         bonus when one is set).",
        radio.signal_min,
        radio.signal(range_m, range_m),
        radio.signal_max,
    )
}

/// What a Kheperax replay's fitness is, on hover.
pub const KHEPERAX_FITNESS_HOVER: &str = "Kheperax's fitness: minus the sum over the \
     episode's steps of the squared wheel moves (each wheel moves at most 0.025 a step), so \
     at most 0, the nearer the less the robot moved. Its descriptor is where the robot was \
     before the last step. The policy drives Kheperax's robot (three lasers, two bumpers), \
     never the Khepera.";

/// Who drives.
#[derive(Clone, Debug)]
pub enum Driver {
    /// An evolved network.
    Ann(Box<FrontController>),
    /// A hand-written controller.
    Baseline(BaselineKind),
}

impl Driver {
    /// A short label.
    pub fn label(&self) -> String {
        match self {
            Self::Ann(c) if c.network.kind().is_kheperax() => format!(
                "{} ({} hidden, evolved fitness {:.4})",
                c.key, c.score.hidden_neurons, c.score.f1
            ),
            Self::Ann(c) => format!(
                "{} ({} hidden, evolved F1 {:.1})",
                c.key, c.score.hidden_neurons, c.score.f1
            ),
            Self::Baseline(kind) => kind.label().to_owned(),
        }
    }
}

/// A network controller that keeps each step's activations for the network view.
struct Thinking {
    inner: BrainController,
    limit_rad_per_s: f64,
    log: Vec<(HiddenState, [f64; NUM_OUTPUTS])>,
}

impl Controller for Thinking {
    fn wheel_speeds(&mut self, observation: &crate::model::sim::Observation) -> WheelSpeeds {
        let (hidden, [l, r]) = self.inner.think(&observation.network_inputs());
        self.log.push((hidden, [l, r]));
        WheelSpeeds {
            left_rad_per_s: (2.0 * l - 1.0) * self.limit_rad_per_s,
            right_rad_per_s: (2.0 * r - 1.0) * self.limit_rad_per_s,
        }
    }
}

/// One precomputed episode, animated.
pub struct Replay {
    /// Who drives.
    pub driver: Driver,
    /// The maze's name.
    pub maze_name: String,
    /// The maze.
    pub maze: Arc<Maze>,
    /// Every control step.
    pub records: Vec<StepRecord>,
    /// The pose after the last step.
    pub final_pose: Pose2,
    /// When the emitter's range was reached.
    pub reached_at_secs: Option<f64>,
    /// F1 of this episode.
    pub fitness_f1: f64,
    /// The part of it earned while the receiver heard the emitter.
    pub fitness_f1_heard: f64,
    /// What the two F1s are (the summary's hover).
    pub f1_hover: String,
    /// The network, for drawing.
    pub network: Option<Brain>,
    /// Its hidden and output activations at every step (a recurrent network's depend on the
    /// steps before, so they are kept as the episode ran).
    pub activations: Vec<(HiddenState, [f64; NUM_OUTPUTS])>,
    /// A Kheperax policy's episode, driven by Kheperax's own robot (then `records` is empty:
    /// the Khepera never drove).
    pub kheperax: Option<KheperaxTrace>,
    /// The step shown.
    pub cursor: usize,
    /// Animating.
    pub playing: bool,
    /// Simulated seconds per wall second.
    pub speed: f32,
    carry_secs: f64,
    step_secs: f64,
}

/// The replay speed asked for, within the speeds offered.
fn clamped_speed(speed: f32) -> f32 {
    if speed.is_finite() {
        speed.clamp(*REPLAY_SPEED_RANGE.start(), *REPLAY_SPEED_RANGE.end())
    } else {
        DEFAULT_REPLAY_SPEED
    }
}

impl Replay {
    /// Runs the whole episode up front (a few milliseconds) so scrubbing is free; plays at
    /// `speed` simulated seconds per wall-clock second. A Kheperax policy drives Kheperax's
    /// robot in the maze, for `kheperax`'s steps with its contact (never the Khepera, which
    /// it cannot drive); any other driver, the Khepera of `model` with the noise seed `seed`.
    pub fn new(
        driver: Driver,
        maze_name: String,
        maze: Arc<Maze>,
        model: &RobotModel,
        (seed, speed): (u64, f32),
        kheperax: KheperaxSettings,
    ) -> Self {
        if let Driver::Ann(c) = &driver
            && let Some(policy) = c.network.kheperax()
        {
            let trace = KheperaxTrace::drive(&maze, policy, kheperax);
            let final_pose = kheperax::pose_in_maze(&trace.world, trace.final_pose);
            return Self {
                fitness_f1: f64::from(trace.fitness),
                fitness_f1_heard: 0.0,
                f1_hover: KHEPERAX_FITNESS_HOVER.to_owned(),
                network: Some(c.network.clone()),
                driver,
                maze_name,
                records: Vec::new(),
                final_pose,
                reached_at_secs: None,
                activations: Vec::new(),
                kheperax: Some(trace),
                cursor: 0,
                playing: true,
                speed: clamped_speed(speed),
                carry_secs: 0.0,
                step_secs: 1.0 / kheperax::REPLAY_STEPS_PER_SEC,
                maze,
            };
        }
        let limit = model.geometry.wheel_speed_limit_rad_per_s;
        let network = match &driver {
            Driver::Ann(c) => Some(c.network.clone()),
            Driver::Baseline(_) => None,
        };
        let mut episode = Episode::new(&maze, model, seed);
        let mut records = Vec::with_capacity(episode.total_steps());
        let activations = match &driver {
            Driver::Ann(c) => {
                let mut thinking = Thinking {
                    inner: ann_controller(&c.network, model),
                    limit_rad_per_s: limit,
                    log: Vec::with_capacity(episode.total_steps()),
                };
                while !episode.is_done() {
                    records.push(episode.step(&mut thinking));
                }
                thinking.log
            }
            Driver::Baseline(kind) => {
                let mut controller = kind.controller(limit);
                while !episode.is_done() {
                    records.push(episode.step(controller.as_mut()));
                }
                Vec::new()
            }
        };
        let final_pose = episode.pose();
        let reached_at_secs = episode.reached_at_secs();
        let fitness_f1 = episode.fitness_f1();
        let fitness_f1_heard = records
            .iter()
            .filter(|r| r.observation.rf_norm > 0.0)
            // From +0.0: an empty f64 sum is −0.0, which would print as "-0.0".
            .fold(0.0, |sum, r| sum + r.fitness_term)
            / maze.time_limit_secs;
        let f1_hover = f1_hover(&model.radio, maze.emitter.range_m);
        Self {
            driver,
            maze_name,
            records,
            final_pose,
            reached_at_secs,
            fitness_f1,
            fitness_f1_heard,
            f1_hover,
            network,
            activations,
            kheperax: None,
            cursor: 0,
            playing: true,
            speed: clamped_speed(speed),
            carry_secs: 0.0,
            step_secs: model.control_step_secs,
            maze,
        }
    }

    /// Advances the animation by a frame's wall time.
    pub fn advance(&mut self, dt_secs: f64) {
        let len = self.len();
        if !self.playing || len == 0 {
            return;
        }
        self.carry_secs += dt_secs * f64::from(self.speed);
        let steps = (self.carry_secs / self.step_secs).floor();
        self.carry_secs -= steps * self.step_secs;
        self.cursor = (self.cursor + steps as usize).min(len - 1);
        if self.cursor + 1 >= len {
            self.playing = false;
        }
    }

    /// The steps of the episode (the Khepera's control steps, or Kheperax's).
    pub fn len(&self) -> usize {
        self.kheperax
            .as_ref()
            .map_or(self.records.len(), |k| k.steps.len())
    }

    /// Whether the episode has no step.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The path up to the cursor (the poses before each step), in the maze frame.
    pub fn path_so_far(&self) -> Vec<Pose2> {
        match &self.kheperax {
            Some(k) => k
                .steps
                .iter()
                .take(self.cursor + 1)
                .map(|s| s.pose_m)
                .collect(),
            None => self
                .records
                .iter()
                .take(self.cursor + 1)
                .map(|r| r.pose)
                .collect(),
        }
    }

    /// Kheperax's step under the cursor, for a Kheperax policy's replay.
    pub fn kheperax_step(&self) -> Option<&kheperax::KheperaxStep> {
        self.kheperax.as_ref()?.steps.get(self.cursor)
    }

    /// The step under the cursor.
    pub fn current(&self) -> Option<&StepRecord> {
        self.records.get(self.cursor)
    }

    /// Play, pause, scrub (the time slider) and speed.
    pub fn controls_ui(&mut self, ui: &mut egui::Ui) {
        ui.horizontal_wrapped(|ui| {
            if ui
                .button(if self.playing {
                    "Pause replay"
                } else {
                    "Play replay"
                })
                .clicked()
            {
                if !self.playing && self.cursor + 1 >= self.len() {
                    self.cursor = 0;
                }
                self.playing = !self.playing;
            }
            let last = self.len().saturating_sub(1);
            let mut c = self.cursor;
            let t = self.step_secs;
            if self.kheperax.is_some() {
                // Kheperax's steps have no duration: the slider counts them.
                ui.add(egui::Slider::new(&mut c, 0..=last).text("step"));
            } else {
                ui.add(
                    egui::Slider::new(&mut c, 0..=last)
                        .text("time")
                        .custom_formatter(move |v, _| format!("{:.1} s", v * t))
                        .custom_parser(move |s| {
                            s.trim()
                                .trim_end_matches('s')
                                .trim()
                                .parse::<f64>()
                                .ok()
                                .map(|secs| (secs / t).round())
                        }),
                );
            }
            if c != self.cursor {
                self.cursor = c;
                self.playing = false;
            }
            ui.add(
                egui::Slider::new(&mut self.speed, REPLAY_SPEED_RANGE)
                    .logarithmic(true)
                    .suffix("×")
                    .text("speed"),
            );
        });
        if let Some(k) = &self.kheperax {
            ui.add(
                egui::Label::new(format!(
                    "{} in {}: {}",
                    self.driver.label(),
                    self.maze_name,
                    k.summary()
                ))
                .wrap(),
            )
            .on_hover_text(&self.f1_hover);
            return;
        }
        ui.add(
            egui::Label::new(format!(
                "{} in {}: this episode's F1 {:.1} ({:.1} of it while the emitter was heard), {}",
                self.driver.label(),
                self.maze_name,
                self.fitness_f1,
                self.fitness_f1_heard,
                self.reached_at_secs
                    .map_or("emitter not reached".to_owned(), |s| format!(
                        "reached the emitter at {s:.1} s"
                    ))
            ))
            .wrap(),
        )
        .on_hover_text(&self.f1_hover);
    }

    /// Sensor values as bars.
    pub fn sensors_ui(&self, ui: &mut egui::Ui) {
        if let Some(step) = self.kheperax_step() {
            kheperax::sensors_ui(ui, step, self.cursor);
            return;
        }
        let Some(r) = self.current() else { return };
        ui.label(format!("t = {:.2} s", r.time_secs));
        egui::Grid::new("sensors").num_columns(2).show(ui, |ui| {
            for (k, v) in r.observation.ir_norm.iter().enumerate() {
                ui.label(format!("ds{k}"));
                ui.add(
                    egui::ProgressBar::new(*v as f32)
                        .desired_width(120.0)
                        .text(format!("{:.0}", r.observation.ir_raw[k])),
                );
                ui.end_row();
            }
            ui.label("RF signal S");
            ui.add(
                egui::ProgressBar::new(r.observation.rf_norm as f32)
                    .desired_width(120.0)
                    .text(format!("{:.1}", r.observation.rf_signal)),
            );
            ui.end_row();
            // S is at its floor out of the emitter's range, where the network hears 0.
            ui.label("RF input");
            ui.label(if r.observation.rf_norm > 0.0 {
                format!("{:.2}: the emitter is heard", r.observation.rf_norm)
            } else {
                "out of range: the network hears 0".to_owned()
            });
            ui.end_row();
            ui.label("wheels");
            ui.label(format!(
                "L {:+.1}  R {:+.1} rad/s",
                r.command.left_rad_per_s, r.command.right_rad_per_s
            ));
            ui.end_row();
        });
    }

    /// The network with its active hidden neurons and this step's activations.
    pub fn network_ui(&self, ui: &mut egui::Ui) {
        let Some(net) = &self.network else {
            ui.label(format!(
                "The {} is hand-written: it has no network.",
                self.driver.label()
            ));
            return;
        };
        if let Some(policy) = net.kheperax() {
            kheperax::network_ui(ui, policy, self.kheperax_step());
            return;
        }
        let inputs = self
            .current()
            .map(|r| r.observation.network_inputs())
            .unwrap_or([0.0; NUM_INPUTS]);
        let (hidden, outputs) = self
            .activations
            .get(self.cursor)
            .copied()
            .unwrap_or((HiddenState::zeros(), [0.5; NUM_OUTPUTS]));
        network::network_ui(ui, net, inputs, hidden, outputs);
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::expect_used)] // a panic is how a test reports failure

    use super::*;

    fn arena(range_m: Option<f64>) -> Arc<Maze> {
        let json = crate::experiment::bundled::maze_json("arena").expect("bundled");
        let mut maze = Maze::from_json_str(json, std::path::Path::new("arena.json"))
            .expect("the arena parses");
        if let Some(r) = range_m {
            maze.emitter.range_m = r;
        }
        Arc::new(maze)
    }

    fn replay(maze: Arc<Maze>) -> Replay {
        let driver = Driver::Baseline(BaselineKind::Avoider);
        Replay::new(
            driver,
            "arena".into(),
            maze,
            &RobotModel::default(),
            (3, 1.0),
            KheperaxSettings::default(),
        )
    }

    #[test]
    fn the_f1_earned_while_the_emitter_is_heard_is_split_out() {
        // With a range over the whole arena every step is heard: all of F1 is earned in it.
        let heard_everywhere = replay(arena(Some(5.0)));
        assert!(heard_everywhere.fitness_f1 > 0.0);
        assert!(
            (heard_everywhere.fitness_f1_heard - heard_everywhere.fitness_f1).abs() < 1e-9,
            "{} of {}",
            heard_everywhere.fitness_f1_heard,
            heard_everywhere.fitness_f1
        );
        // From the arena's start the avoider earns F1 out of range too (S is 1 there).
        let from_start = replay(arena(None));
        let out_of_range: f64 = from_start
            .records
            .iter()
            .take_while(|r| r.observation.rf_norm == 0.0)
            .map(|r| r.fitness_term)
            .sum();
        assert!(out_of_range > 0.0);
        assert!(
            from_start.fitness_f1_heard < from_start.fitness_f1,
            "{} of {}",
            from_start.fitness_f1_heard,
            from_start.fitness_f1
        );
        // Never heard: none of it, printed as 0.0.
        let never = replay(arena(Some(1e-3)));
        assert!(never.fitness_f1 > 0.0);
        assert_eq!(format!("{:.1}", never.fitness_f1_heard), "0.0");
        assert!(
            from_start
                .f1_hover
                .contains("S is 1 out of the emitter's range (0.3 m)")
        );
    }
}
