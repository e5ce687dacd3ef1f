//! Replay: a selected controller (or the built-in baseline) drives the robot in any maze, animated with play, pause, scrub and speed, with its sensor values and its network.

use std::sync::Arc;

use egui::{Color32, Pos2, Stroke, pos2, vec2};

use crate::experiment::records::FrontController;
use crate::experiment::task::ann_controller;
use crate::model::ann::{MAX_HIDDEN, NUM_INPUTS, NUM_OUTPUTS};
use crate::model::brain::{Brain, BrainController};
use crate::model::maze::Maze;
use crate::model::recurrent::HiddenState;
use crate::model::robot::{RadioModel, RobotModel};
use crate::model::sim::{BaselineKind, Controller, Episode, Pose2, StepRecord, WheelSpeeds};

use super::settings::{DEFAULT_REPLAY_SPEED, REPLAY_SPEED_RANGE};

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
    /// The step shown.
    pub cursor: usize,
    /// Animating.
    pub playing: bool,
    /// Simulated seconds per wall second.
    pub speed: f32,
    carry_secs: f64,
    step_secs: f64,
}

impl Replay {
    /// Runs the whole episode up front (a few milliseconds) so scrubbing is free; plays at
    /// `speed` simulated seconds per wall-clock second.
    pub fn new(
        driver: Driver,
        maze_name: String,
        maze: Arc<Maze>,
        model: &RobotModel,
        seed: u64,
        speed: f32,
    ) -> Self {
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
            cursor: 0,
            playing: true,
            speed: if speed.is_finite() {
                speed.clamp(*REPLAY_SPEED_RANGE.start(), *REPLAY_SPEED_RANGE.end())
            } else {
                DEFAULT_REPLAY_SPEED
            },
            carry_secs: 0.0,
            step_secs: model.control_step_secs,
            maze,
        }
    }

    /// Advances the animation by a frame's wall time.
    pub fn advance(&mut self, dt_secs: f64) {
        if !self.playing || self.records.is_empty() {
            return;
        }
        self.carry_secs += dt_secs * f64::from(self.speed);
        let steps = (self.carry_secs / self.step_secs).floor();
        self.carry_secs -= steps * self.step_secs;
        self.cursor = (self.cursor + steps as usize).min(self.records.len() - 1);
        if self.cursor + 1 >= self.records.len() {
            self.playing = false;
        }
    }

    /// The path up to the cursor.
    pub fn path_so_far(&self) -> Vec<Pose2> {
        self.records
            .iter()
            .take(self.cursor + 1)
            .map(|r| r.pose)
            .collect()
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
                if !self.playing && self.cursor + 1 >= self.records.len() {
                    self.cursor = 0;
                }
                self.playing = !self.playing;
            }
            let last = self.records.len().saturating_sub(1);
            let mut c = self.cursor;
            let t = self.step_secs;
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
        // As wide as the column, a little less high: it grows with the window.
        let w = ui.available_width().max(160.0);
        let (rect, _) = ui.allocate_exact_size(
            vec2(w, (w * 0.75).clamp(230.0, 480.0)),
            egui::Sense::hover(),
        );
        let painter = ui.painter_at(rect);
        let inputs = self
            .current()
            .map(|r| r.observation.network_inputs())
            .unwrap_or([0.0; NUM_INPUTS]);
        let (hidden, outputs) = self
            .activations
            .get(self.cursor)
            .copied()
            .unwrap_or((HiddenState::zeros(), [0.5; NUM_OUTPUTS]));
        // Room for the input and output names outside their nodes.
        let inner = rect.shrink2(vec2(34.0, 0.0));
        let col = |k: f32| inner.left() + inner.width() * k;
        // Direct links pass in a band of their own under the columns.
        let band = if net.has_direct_links() {
            DIRECT_LOWEST_INSET_PX + DIRECT_NEST_PX * NUM_INPUTS as f32
        } else {
            0.0
        };
        let node = |x: f32, i: usize, n: usize| -> Pos2 {
            pos2(
                x,
                rect.top() + 12.0 + (rect.height() - 24.0 - band) * (i as f32 + 0.5) / n as f32,
            )
        };
        let (xi, xh, xo) = (col(0.0), col(0.5), col(1.0));
        for h in (0..MAX_HIDDEN).filter(|&h| net.is_active(h)) {
            for i in 0..NUM_INPUTS {
                painter.line_segment(
                    [node(xi, i, NUM_INPUTS), node(xh, h, MAX_HIDDEN)],
                    weight_stroke(net.weight_in(h, i)),
                );
            }
            for o in 0..NUM_OUTPUTS {
                painter.line_segment(
                    [node(xh, h, MAX_HIDDEN), node(xo, o, NUM_OUTPUTS)],
                    weight_stroke(net.weight_out(o, h)),
                );
            }
        }
        let recurrent_links = self.recurrent_links_ui(&painter, net, |h| node(xh, h, MAX_HIDDEN));
        // Direct input → output links: curves sagging under the hidden column.
        let mut direct_links = 0;
        for i in 0..NUM_INPUTS {
            for o in 0..NUM_OUTPUTS {
                let Some(w) = net.weight_direct(o, i).filter(|&w| w != 0.0) else {
                    continue;
                };
                let (a, b) = (node(xi, i, NUM_INPUTS), node(xo, o, NUM_OUTPUTS));
                // Each input's curves pass at their own depth (the lowest input's lowest),
                // inside the bottom edge where the painter clips. A quadratic curve from a to
                // b with control c has its extreme at (ab − c²)/(a + b − 2c): for a lowest
                // point L, c = L + √((L − a)(L − b)).
                let lowest = rect.bottom()
                    - DIRECT_LOWEST_INSET_PX
                    - DIRECT_NEST_PX * (NUM_INPUTS - 1 - i) as f32;
                let reach = ((lowest - a.y).max(0.0) * (lowest - b.y).max(0.0)).sqrt();
                let control = pos2(xh, lowest + reach);
                painter.add(egui::epaint::QuadraticBezierShape::from_points_stroke(
                    [a, control, b],
                    false,
                    Color32::TRANSPARENT,
                    weight_stroke(w),
                ));
                direct_links += 1;
            }
        }
        let shade = |v: f64| Color32::from_gray((40.0 + 200.0 * v.clamp(0.0, 1.0)) as u8);
        let names = ["ds0", "ds1", "ds2", "ds3", "ds4", "ds5", "ds6", "ds7", "RF"];
        for (i, name) in names.iter().enumerate() {
            let p = node(xi, i, NUM_INPUTS);
            painter.circle(p, 6.0, shade(inputs[i]), Stroke::new(1.0, Color32::BLACK));
            painter.text(
                p - vec2(10.0, 0.0),
                egui::Align2::RIGHT_CENTER,
                *name,
                egui::FontId::proportional(10.0),
                ui.visuals().text_color(),
            );
        }
        for h in 0..MAX_HIDDEN {
            let p = node(xh, h, MAX_HIDDEN);
            if net.is_active(h) {
                painter.circle(p, 5.0, shade(hidden[h]), Stroke::new(1.0, Color32::BLACK));
            } else {
                painter.circle_stroke(p, 4.0, Stroke::new(1.0, Color32::from_gray(170)));
            }
        }
        for (o, name) in ["left", "right"].iter().enumerate() {
            let p = node(xo, o, NUM_OUTPUTS);
            painter.circle(p, 7.0, shade(outputs[o]), Stroke::new(1.0, Color32::BLACK));
            painter.text(
                p + vec2(10.0, 0.0),
                egui::Align2::LEFT_CENTER,
                *name,
                egui::FontId::proportional(10.0),
                ui.visuals().text_color(),
            );
        }
        let memory = match recurrent_links {
            Some(n) => format!(
                "; {} recurrent links (last step's hidden state), drawn as arcs right of the hidden column",
                n
            ),
            None => String::new(),
        };
        let memory = if net.has_direct_links() {
            format!(
                "{memory}; {direct_links} direct input-to-output links, drawn as curves under the hidden column"
            )
        } else {
            memory
        };
        // A CTRNN's time constants, top to bottom.
        let times: Vec<String> = (0..MAX_HIDDEN)
            .filter(|&h| net.is_active(h))
            .filter_map(|h| net.time_constant_steps(h))
            .map(|t| format!("{t:.1}"))
            .collect();
        let memory = if times.is_empty() {
            memory
        } else {
            format!(
                "{memory}; time constants, top to bottom: {} control steps",
                times.join(", ")
            )
        };
        ui.add(
            egui::Label::new(format!(
                "{} network: {} of {MAX_HIDDEN} hidden neurons switched on (hollow: off); blue +, red − weights{memory}",
                net.kind().name(),
                net.active_hidden(),
            ))
            .wrap(),
        );
    }

    /// A recurrent network's links between its switched-on hidden neurons (the non-zero
    /// weights): a loop for a neuron's own, an arc bulging right (wider the further apart) for
    /// a lateral one. Returns how many it drew, or `None` for a feed-forward network.
    fn recurrent_links_ui(
        &self,
        painter: &egui::Painter,
        net: &Brain,
        hidden_node: impl Fn(usize) -> Pos2,
    ) -> Option<usize> {
        if net.kind().is_feed_forward() {
            return None;
        }
        let active: Vec<usize> = (0..MAX_HIDDEN).filter(|&h| net.is_active(h)).collect();
        let mut drawn = 0;
        for &to in &active {
            for &from in &active {
                // A zero weight is no link (a feed-forward genome lifted into a recurrent one
                // has only those).
                let Some(w) = net.weight_recurrent(to, from).filter(|&w| w != 0.0) else {
                    continue;
                };
                let stroke = weight_stroke(w);
                let (a, b) = (hidden_node(from), hidden_node(to));
                if to == from {
                    painter.circle_stroke(
                        a + vec2(SELF_LOOP_OFFSET_PX, 0.0),
                        SELF_LOOP_RADIUS_PX,
                        stroke,
                    );
                } else {
                    let bulge = ARC_BULGE_PX + ARC_BULGE_PER_PX * (b.y - a.y).abs();
                    let control = pos2(a.x + bulge, (a.y + b.y) / 2.0);
                    painter.add(egui::epaint::QuadraticBezierShape::from_points_stroke(
                        [a, control, b],
                        false,
                        Color32::TRANSPARENT,
                        stroke,
                    ));
                }
                drawn += 1;
            }
        }
        Some(drawn)
    }
}

/// How far above the network's bottom edge the lowest input's direct links pass at their
/// lowest, and how much higher each input above it passes, points.
const DIRECT_LOWEST_INSET_PX: f32 = 4.0;
const DIRECT_NEST_PX: f32 = 5.0;

/// A self-connection's loop: its centre right of the neuron, and its radius, points.
const SELF_LOOP_OFFSET_PX: f32 = 9.0;
const SELF_LOOP_RADIUS_PX: f32 = 4.5;
/// A lateral link's arc bulges right of the hidden column by this much, plus a share of the
/// distance between its two neurons (so nested arcs do not overlap), points.
const ARC_BULGE_PX: f32 = 12.0;
const ARC_BULGE_PER_PX: f32 = 0.35;

/// A link's stroke: blue for a positive weight, red for a negative one, bolder the larger.
fn weight_stroke(w: f64) -> Stroke {
    let a = (w.abs() / 3.0).min(1.0) as f32;
    let c = if w >= 0.0 {
        Color32::from_rgba_unmultiplied(30, 120, 220, (a * 200.0) as u8)
    } else {
        Color32::from_rgba_unmultiplied(220, 60, 40, (a * 200.0) as u8)
    };
    Stroke::new(0.5 + a * 1.5, c)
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
        Replay::new(driver, "arena".into(), maze, &RobotModel::default(), 3, 1.0)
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
