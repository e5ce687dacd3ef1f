//! A Kheperax policy's episode for the replay: driven a step at a time by Kheperax's own [`Stepper`] in the replay maze's [`KheperaxWorld`], each step's pose, lasers, bumpers, hidden layer and actions kept; its robot (a disc of Kheperax's radius with its three lasers and two bumpers), its sensors and its network drawn.

use std::sync::Arc;

use egui::{Color32, Pos2, Shape, Stroke, pos2, vec2};

use crate::experiment::config::KheperaxSettings;
use crate::frontend::gui::canvas::{ScreenFromMaze, palette};
use crate::model::kheperax::numerics::xla_sum;
use crate::model::kheperax::policy::NUM_INPUTS;
use crate::model::kheperax::world::{BUMPER_ON, LASER_ANGLES_RAD, LASER_RANGE, ROBOT_RADIUS};
use crate::model::kheperax::{KheperaxWorld, Mlp, NUM_HIDDEN, Pose32, Stepper};
use crate::model::maze::Maze;
use crate::model::sim::Pose2;

use super::network::{network_area, weight_stroke};

/// Kheperax's steps have no duration: the replay shows this many a second at speed 1×.
pub const REPLAY_STEPS_PER_SEC: f64 = 10.0;

/// One step of the episode: where the robot was and what it saw, thought and did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KheperaxStep {
    /// The pose before the step, in Kheperax's frame (as the [`Stepper`] has it).
    pub pose: Pose32,
    /// The same pose in the maze frame, metres.
    pub pose_m: Pose2,
    /// What the policy saw: the three lasers, then the two bumpers.
    pub observation: [f32; NUM_INPUTS],
    /// Its hidden layer's outputs.
    pub hidden: [f32; NUM_HIDDEN],
    /// Its actions (each in `[−1, 1]`, the wheels' moves as shares of the per-step limit).
    pub action: [f32; 2],
    /// The step's reward (minus the squared wheel moves).
    pub reward: f32,
    /// A wall blocked the move.
    pub blocked: bool,
}

/// A whole Kheperax episode, precomputed so that scrubbing is free.
#[derive(Clone, Debug)]
pub struct KheperaxTrace {
    /// The world it ran in (the replay maze as Kheperax's robot meets it).
    pub world: Arc<KheperaxWorld>,
    /// The episode's settings (steps, contact).
    pub settings: KheperaxSettings,
    /// Every step.
    pub steps: Vec<KheperaxStep>,
    /// The pose after the last step.
    pub final_pose: Pose32,
    /// The episode's fitness: the rewards summed as Kheperax sums them.
    pub fitness: f32,
    /// The first step that began touching a wall.
    pub first_contact_step: Option<usize>,
}

impl KheperaxTrace {
    /// Drives `policy` in `maze` for the settings' steps (at least one) with their contact.
    pub fn drive(maze: &Maze, policy: &Mlp, settings: KheperaxSettings) -> Self {
        let world = Arc::new(KheperaxWorld::from_maze(maze));
        let mut stepper = Stepper::new(world.clone(), settings.contact);
        let total = settings.episode_steps.max(1);
        let mut steps = Vec::with_capacity(total);
        for _ in 0..total {
            let pose = stepper.pose();
            let observation = stepper.observation();
            let hidden = policy.hidden(&observation);
            let action = policy.act_from_hidden(&hidden);
            let out = stepper.step(action);
            steps.push(KheperaxStep {
                pose,
                pose_m: pose_in_maze(&world, pose),
                observation,
                hidden,
                action,
                reward: out.reward,
                blocked: out.blocked,
            });
        }
        let rewards: Vec<f32> = steps.iter().map(|s| s.reward).collect();
        Self {
            final_pose: stepper.pose(),
            fitness: xla_sum(&rewards),
            first_contact_step: stepper.first_contact_step(),
            world,
            settings,
            steps,
        }
    }

    /// The poses before each step, in Kheperax's frame.
    pub fn poses(&self) -> Vec<Pose32> {
        self.steps.iter().map(|s| s.pose).collect()
    }

    /// What the replay's summary says of the episode.
    pub fn summary(&self) -> String {
        format!(
            "Kheperax's robot, {} steps, {} contact: fitness {:.4}, {}",
            self.steps.len(),
            match self.settings.contact {
                crate::model::kheperax::Contact::KheperaxExact => "Kheperax's own",
                crate::model::kheperax::Contact::Sliding => "sliding",
            },
            self.fitness,
            self.first_contact_step
                .map_or("never touched a wall".to_owned(), |s| format!(
                    "first touched a wall at step {s}"
                ))
        )
    }
}

/// A pose of Kheperax's frame in the maze frame.
pub fn pose_in_maze(world: &KheperaxWorld, p: Pose32) -> Pose2 {
    let [x_m, y_m] = world.to_maze_m(p.x, p.y);
    Pose2 {
        x_m,
        y_m,
        heading_rad: f64::from(p.angle),
    }
}

/// The robot at a step: its lasers (each as long as what it reads, full length and faint when
/// it reads nothing), its body at Kheperax's radius, its heading, and a bumper that fires as
/// a red arc on its side of the rim.
pub fn robot_shapes(t: &ScreenFromMaze, step: &KheperaxStep) -> Vec<Shape> {
    let p = step.pose_m;
    let centre = t.apply([p.x_m, p.y_m]);
    let mut shapes = Vec::new();
    for (k, rel) in LASER_ANGLES_RAD.iter().enumerate() {
        let a = p.heading_rad + f64::from(*rel);
        let reading = step.observation[k];
        let hit = (0.0..=LASER_RANGE).contains(&reading);
        let length = f64::from(if hit { reading } else { LASER_RANGE });
        let end = t.apply([p.x_m + length * a.cos(), p.y_m + length * a.sin()]);
        let color = if hit {
            Color32::from_rgb(230, 60, 30)
        } else {
            Color32::from_rgba_unmultiplied(230, 150, 30, 110)
        };
        shapes.push(Shape::line_segment([centre, end], Stroke::new(1.5, color)));
    }
    let radius_px = t.scale(f64::from(ROBOT_RADIUS)).max(3.0);
    shapes.push(Shape::circle_filled(centre, radius_px, palette::ROBOT));
    shapes.push(Shape::circle_stroke(
        centre,
        radius_px,
        Stroke::new(1.0, Color32::BLACK),
    ));
    // The bumpers: the first covers (−π/2, 0] of the heading, the second [0, π/2).
    for (k, (from, to)) in [(-90.0_f64, 0.0_f64), (0.0, 90.0)].iter().enumerate() {
        if step.observation[3 + k] != BUMPER_ON {
            continue;
        }
        let arc: Vec<Pos2> = (0..=8)
            .map(|i| {
                let a = p.heading_rad + (from + (to - from) * f64::from(i) / 8.0).to_radians();
                centre + radius_px * vec2(a.cos() as f32, -(a.sin() as f32))
            })
            .collect();
        shapes.push(Shape::line(
            arc,
            Stroke::new(3.0, Color32::from_rgb(220, 30, 30)),
        ));
    }
    let nose = centre + radius_px * vec2(p.heading_rad.cos() as f32, -(p.heading_rad.sin() as f32));
    shapes.push(Shape::line_segment(
        [centre, nose],
        Stroke::new(2.0, Color32::WHITE),
    ));
    shapes
}

/// The names of the policy's inputs, in order.
pub const INPUT_NAMES: [&str; NUM_INPUTS] = [
    "laser −45°",
    "laser 0°",
    "laser +45°",
    "bumper 1",
    "bumper 2",
];

/// The step's sensors, actions and reward.
pub fn sensors_ui(ui: &mut egui::Ui, step: &KheperaxStep, index: usize) {
    ui.label(format!("step {index}"));
    egui::Grid::new("kheperax-sensors")
        .num_columns(2)
        .show(ui, |ui| {
            for (k, name) in INPUT_NAMES.iter().enumerate().take(3) {
                ui.label(*name);
                let v = step.observation[k];
                if (0.0..=LASER_RANGE).contains(&v) {
                    ui.add(
                        egui::ProgressBar::new(1.0 - v / LASER_RANGE)
                            .desired_width(120.0)
                            .text(format!("{v:.3} m")),
                    );
                } else {
                    ui.label(format!("nothing within {LASER_RANGE} m ({v})"));
                }
                ui.end_row();
            }
            for (k, name) in INPUT_NAMES.iter().enumerate().skip(3) {
                ui.label(*name);
                ui.label(if step.observation[k] == BUMPER_ON {
                    "on (touching)"
                } else {
                    "off"
                });
                ui.end_row();
            }
            ui.label("actions");
            ui.label(format!(
                "L {:+.3}  R {:+.3}",
                step.action[0], step.action[1]
            ));
            ui.end_row();
            ui.label("reward");
            ui.label(format!(
                "{:.6}{}",
                step.reward,
                if step.blocked { " (blocked)" } else { "" }
            ));
            ui.end_row();
        });
}

/// The policy's drawing: its height's bounds, pixels, and the room left and right for the
/// names of its inputs and outputs.
const POLICY_HEIGHT_PX: std::ops::RangeInclusive<f32> = 200.0..=420.0;
const POLICY_SIDE_PX: f32 = 60.0;

/// The policy (five inputs, eight ReLU hidden neurons, two tanh outputs) with the step's
/// activations.
pub fn network_ui(ui: &mut egui::Ui, policy: &Mlp, step: Option<&KheperaxStep>) {
    let (painter, rect, inner) = network_area(ui, POLICY_HEIGHT_PX, POLICY_SIDE_PX);
    let node = |x: f32, i: usize, n: usize| -> Pos2 {
        pos2(
            x,
            rect.top() + 12.0 + (rect.height() - 24.0) * (i as f32 + 0.5) / n as f32,
        )
    };
    let (xi, xh, xo) = (inner.left(), inner.center().x, inner.right());
    for h in (0..NUM_HIDDEN).filter(|&h| policy.is_active(h)) {
        for i in 0..NUM_INPUTS {
            painter.line_segment(
                [node(xi, i, NUM_INPUTS), node(xh, h, NUM_HIDDEN)],
                weight_stroke(policy.weight_in(h, i)),
            );
        }
        for o in 0..2 {
            painter.line_segment(
                [node(xh, h, NUM_HIDDEN), node(xo, o, 2)],
                weight_stroke(policy.weight_out(o, h)),
            );
        }
    }
    // Inputs and outputs from −1 to 1, hidden outputs from 0 (ReLU) to their largest.
    let shade = |v: f32| Color32::from_gray((40.0 + 200.0 * v.clamp(0.0, 1.0)) as u8);
    let signed = |v: f32| shade((v + 1.0) / 2.0);
    let text = ui.visuals().text_color();
    for (i, name) in INPUT_NAMES.iter().enumerate() {
        let p = node(xi, i, NUM_INPUTS);
        let v = step.map_or(-1.0, |s| s.observation[i]);
        painter.circle(p, 6.0, signed(v), Stroke::new(1.0, Color32::BLACK));
        painter.text(
            p - vec2(10.0, 0.0),
            egui::Align2::RIGHT_CENTER,
            *name,
            egui::FontId::proportional(10.0),
            text,
        );
    }
    let hidden = step.map_or([0.0; NUM_HIDDEN], |s| s.hidden);
    let top = hidden.iter().copied().fold(f32::MIN_POSITIVE, f32::max);
    for (h, v) in hidden.iter().enumerate() {
        let p = node(xh, h, NUM_HIDDEN);
        if policy.is_active(h) {
            painter.circle(p, 5.0, shade(v / top), Stroke::new(1.0, Color32::BLACK));
        } else {
            painter.circle_stroke(p, 4.0, Stroke::new(1.0, Color32::from_gray(170)));
        }
    }
    for (o, name) in ["left", "right"].iter().enumerate() {
        let p = node(xo, o, 2);
        let v = step.map_or(0.0, |s| s.action[o]);
        painter.circle(p, 7.0, signed(v), Stroke::new(1.0, Color32::BLACK));
        painter.text(
            p + vec2(10.0, 0.0),
            egui::Align2::LEFT_CENTER,
            *name,
            egui::FontId::proportional(10.0),
            text,
        );
    }
    ui.add(
        egui::Label::new(format!(
            "Kheperax's MLP: {} of {NUM_HIDDEN} ReLU hidden neurons switched on (hollow: off), \
             tanh outputs; blue +, red − weights",
            policy.active_hidden()
        ))
        .wrap(),
    );
}
