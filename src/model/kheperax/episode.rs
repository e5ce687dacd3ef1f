//! One Kheperax episode: the policy sees the lasers and bumpers, its actions become wheel moves clipped to the per-step limit, the robot moves by the differential-drive arc, and the reward is minus the squared move — with Kheperax's own contact (the collision tested at the pose before the move, so a robot that enters a wall sticks there) or a sliding one that tests the new pose.

use std::f32::consts::FRAC_PI_2;
use std::sync::Arc;

use serde::{Deserialize, Serialize};

use super::fused::with_fused_multiply_add;
use super::numerics::{normalize_angle, xla_sum};
use super::policy::{Mlp, NUM_INPUTS};
use super::world::{KheperaxWorld, Pose32, ROBOT_RADIUS};

/// The distance between the wheels: they sit on the rim (`2 × radius`).
pub const WHEELS_DISTANCE: f32 = 2.0 * ROBOT_RADIUS;

/// A wheel moves at most this far in one step (the action's scale and its clip).
pub const MAX_WHEEL_STEP: f32 = 0.025;

/// Below this rotation a step is a straight line, not an arc.
const STRAIGHT_BELOW_RAD: f32 = 1e-10;

/// Steps of an episode in Kheperax's MAP-Elites example.
pub const DEFAULT_EPISODE_STEPS: usize = 250;

/// Steps of an episode by Kheperax's own default (`KheperaxConfig`).
pub const LONG_EPISODE_STEPS: usize = 1000;

/// How the robot meets a wall.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Contact {
    /// Kheperax's own (`Robot.move`): the collision is tested at the pose *before* the move;
    /// a robot whose pose touches a wall does not move again, so one that moved into a wall
    /// stays there for the rest of the episode. For parity with the reference.
    KheperaxExact,
    /// The new pose is tested, as libfastsim does: a move that would touch a wall slides along
    /// it instead (the displacement projected on the wall), or, if the slide touches one
    /// too, leaves the robot where it was; the heading turns either way, so a robot against a
    /// wall can turn away. The bumpers report the walls the move would have touched.
    #[default]
    Sliding,
}

impl KheperaxOutcome {
    /// Kheperax's descriptor: the position before the last step (its last transition's
    /// state), not clipped to the maze.
    pub fn descriptor(&self) -> [f32; 2] {
        [self.before_last.x, self.before_last.y]
    }
}

/// What one episode produced.
#[derive(Clone, Debug, PartialEq)]
pub struct KheperaxOutcome {
    /// The pose before the last step, where Kheperax takes its descriptor.
    pub before_last: Pose32,
    /// Kheperax's fitness: minus the sum over steps of the squared wheel moves, in
    /// `[−2 · steps · 0.025², 0]`, summed in XLA's order.
    pub fitness: f32,
    /// The pose after the last step.
    pub final_pose: Pose32,
    /// Poses before every `stride`-th step, and the final pose.
    pub trajectory: Vec<Pose32>,
    /// The first step that began touching a wall (under [`Contact::KheperaxExact`], the
    /// robot never moved after it).
    pub first_contact_step: Option<usize>,
    /// Steps whose move was blocked by a wall.
    pub blocked_steps: u32,
}

/// The pose after moving the left wheel `d_l` and the right `d_r` along their arcs, as XLA
/// computes Kheperax's `Posture.move` (`d_l / α` rewritten as `d_l·L / (d_r − d_l)`).
#[inline(always)]
pub fn moved(p: Pose32, d_l: f32, d_r: f32) -> Pose32 {
    let alpha = (d_r - d_l) / WHEELS_DISTANCE;
    let (dx, dy, turn) = if alpha.abs() > STRAIGHT_BELOW_RAD {
        let r = (d_l * WHEELS_DISTANCE) / (d_r - d_l) + WHEELS_DISTANCE * 0.5;
        let ddx = (alpha.cos() - 1.0) * r;
        let ddy = alpha.sin() * r;
        let phi = p.angle + -FRAC_PI_2;
        let (sp, cp) = (phi.sin(), phi.cos());
        (
            ddx.mul_add(cp, -(ddy * sp)),
            ddx.mul_add(sp, ddy * cp),
            normalize_angle(alpha),
        )
    } else {
        (d_l * p.angle.cos(), d_l * p.angle.sin(), 0.0)
    };
    Pose32 {
        x: p.x + dx,
        y: p.y + dy,
        angle: normalize_angle(p.angle + turn),
    }
}

/// One step's reward: minus the squared norm of the wheel moves, as XLA computes it.
#[inline(always)]
fn reward(d_l: f32, d_r: f32) -> f32 {
    let n = d_r.mul_add(d_r, d_l * d_l).sqrt();
    -(n * n)
}

/// A policy's actions clipped to `[−1, 1]` and scaled to wheel moves clipped to the limit.
#[inline(always)]
fn wheel_moves(action: [f32; 2]) -> (f32, f32) {
    let wheel =
        |a: f32| (a.clamp(-1.0, 1.0) * MAX_WHEEL_STEP).clamp(-MAX_WHEEL_STEP, MAX_WHEEL_STEP);
    (wheel(action[0]), wheel(action[1]))
}

/// The observation: the lasers at `lasers_at`, the bumpers given.
#[inline(always)]
fn observation(world: &KheperaxWorld, lasers_at: Pose32, bumpers: [f32; 2]) -> [f32; NUM_INPUTS] {
    let l = world.lasers(lasers_at);
    [l[0], l[1], l[2], bumpers[0], bumpers[1]]
}

/// The sliding contact's move from `from` towards `to`: `to` if it is clear, else the
/// displacement along the wall it would touch, else no displacement; the heading is `to`'s.
/// Returns the pose, whether the move was blocked, and the bumpers of the pose tried.
#[inline(always)]
fn slide(world: &KheperaxWorld, from: Pose32, to: Pose32) -> (Pose32, bool, [f32; 2]) {
    let (touches, bumpers) = world.collides_and_bumpers(to);
    if !touches {
        return (to, false, bumpers);
    }
    let (dx, dy) = (to.x - from.x, to.y - from.y);
    // The wall nearest to the new pose gives the direction to slide along. It touches the
    // disc, so it is among the touchable walls, which keep their order: the first nearest of
    // them is the first nearest of all.
    let nearest = world
        .touchable_walls(to)
        .iter()
        .min_by(|a, b| segment_distance(a, to).total_cmp(&segment_distance(b, to)));
    if let Some(w) = nearest {
        let (ex, ey) = (w.x2 - w.x1, w.y2 - w.y1);
        let len2 = ex.mul_add(ex, ey * ey);
        if len2 > 0.0 {
            let along = dx.mul_add(ex, dy * ey) / len2;
            let slid = Pose32 {
                x: along.mul_add(ex, from.x),
                y: along.mul_add(ey, from.y),
                angle: to.angle,
            };
            if !world.collides_and_bumpers(slid).0 {
                return (slid, true, bumpers);
            }
        }
    }
    (
        Pose32 {
            angle: to.angle,
            ..from
        },
        true,
        bumpers,
    )
}

/// Distance from a pose's centre to a wall.
#[inline(always)]
fn segment_distance(w: &super::world::Segment, p: Pose32) -> f32 {
    let (ex, ey) = (w.x2 - w.x1, w.y2 - w.y1);
    let den = ex.mul_add(ex, ey * ey);
    let u = ((p.x - w.x1).mul_add(ex, (p.y - w.y1) * ey) / den).clamp(0.0, 1.0);
    let (vx, vy) = (u.mul_add(ex, w.x1) - p.x, u.mul_add(ey, w.y1) - p.y);
    (vx * vx + vy * vy).sqrt()
}

/// Runs one episode of `steps` steps (at least one), keeping the pose before every
/// `stride`-th step.
pub fn run_episode(
    world: &KheperaxWorld,
    policy: &Mlp,
    steps: usize,
    contact: Contact,
    stride: usize,
) -> KheperaxOutcome {
    // The loop in a closure inlined into both builds of `with_fused_multiply_add`.
    with_fused_multiply_add(
        #[inline(always)]
        || {
            let steps = steps.max(1);
            let stride = stride.max(1);
            let mut pose = world.start;
            let mut obs = {
                let (_, bumpers) = world.collides_and_bumpers(pose);
                observation(world, pose, bumpers)
            };
            let mut rewards = Vec::with_capacity(steps);
            let mut trajectory = Vec::with_capacity(steps / stride + 2);
            let mut before_last = pose;
            let mut first_contact_step = None;
            let mut blocked_steps = 0;
            let mut t = 0;
            while t < steps {
                if t + 1 == steps {
                    before_last = pose;
                }
                if t % stride == 0 {
                    trajectory.push(pose);
                }
                let (d_l, d_r) = wheel_moves(policy.act(&obs));
                match contact {
                    Contact::KheperaxExact => {
                        let (touches, bumpers) = world.collides_and_bumpers(pose);
                        if touches {
                            // Stuck for good: the pose never changes again, so from the next step on
                            // the observation, the action and the reward are the same every step.
                            first_contact_step.get_or_insert(t);
                            rewards.push(reward(d_l, d_r));
                            obs = observation(world, pose, bumpers);
                            let (d_l, d_r) = wheel_moves(policy.act(&obs));
                            let r = reward(d_l, d_r);
                            for k in t + 1..steps {
                                if k % stride == 0 {
                                    trajectory.push(pose);
                                }
                                rewards.push(r);
                            }
                            blocked_steps += (steps - t) as u32;
                            before_last = pose;
                            break;
                        }
                        pose = moved(pose, d_l, d_r);
                        obs = observation(world, pose, bumpers);
                    }
                    Contact::Sliding => {
                        let (next, blocked, bumpers) = slide(world, pose, moved(pose, d_l, d_r));
                        if blocked {
                            first_contact_step.get_or_insert(t);
                            blocked_steps += 1;
                        }
                        pose = next;
                        obs = observation(world, pose, bumpers);
                    }
                }
                rewards.push(reward(d_l, d_r));
                t += 1;
            }
            trajectory.push(pose);
            KheperaxOutcome {
                before_last,
                fitness: xla_sum(&rewards),
                final_pose: pose,
                trajectory,
                first_contact_step,
                blocked_steps,
            }
        },
    )
}

/// What one step of a [`Stepper`] did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepOutcome {
    /// The step's reward (minus the squared wheel moves); an episode's fitness is their sum in
    /// XLA's order ([`super::numerics::xla_sum`]).
    pub reward: f32,
    /// The move was blocked by a wall.
    pub blocked: bool,
}

/// One Kheperax episode a step at a time, for a policy outside the loop (the GUI's replay,
/// Python's environment): the same poses, observations and rewards as [`run_episode`], step
/// by step.
#[derive(Clone, Debug)]
pub struct Stepper {
    world: Arc<KheperaxWorld>,
    contact: Contact,
    pose: Pose32,
    obs: [f32; NUM_INPUTS],
    steps: usize,
    first_contact_step: Option<usize>,
}

impl Stepper {
    /// An episode at the world's start.
    pub fn new(world: Arc<KheperaxWorld>, contact: Contact) -> Self {
        let pose = world.start;
        let (_, bumpers) = world.collides_and_bumpers(pose);
        let obs = observation(&world, pose, bumpers);
        Self {
            world,
            contact,
            pose,
            obs,
            steps: 0,
            first_contact_step: None,
        }
    }

    /// What the policy sees now: the three lasers (left, front, right; the range, or the
    /// out-of-range value, when they hit nothing) and the two bumpers (±1).
    pub fn observation(&self) -> [f32; NUM_INPUTS] {
        self.obs
    }

    /// The robot's pose now.
    pub fn pose(&self) -> Pose32 {
        self.pose
    }

    /// Steps made.
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// The first step that began touching a wall.
    pub fn first_contact_step(&self) -> Option<usize> {
        self.first_contact_step
    }

    /// The world it runs in.
    pub fn world(&self) -> &KheperaxWorld {
        &self.world
    }

    /// One step with the policy's `action` (each clipped to `[−1, 1]`, then scaled to a wheel
    /// move).
    pub fn step(&mut self, action: [f32; 2]) -> StepOutcome {
        with_fused_multiply_add(
            #[inline(always)]
            || self.step_inlined(action),
        )
    }

    /// [`Self::step`], inlined into both of its builds.
    #[inline(always)]
    fn step_inlined(&mut self, action: [f32; 2]) -> StepOutcome {
        let (d_l, d_r) = wheel_moves(action);
        let world = &*self.world;
        let blocked = match self.contact {
            Contact::KheperaxExact => {
                let (touches, bumpers) = world.collides_and_bumpers(self.pose);
                if !touches {
                    self.pose = moved(self.pose, d_l, d_r);
                }
                self.obs = observation(world, self.pose, bumpers);
                touches
            }
            Contact::Sliding => {
                let (next, blocked, bumpers) = slide(world, self.pose, moved(self.pose, d_l, d_r));
                self.pose = next;
                self.obs = observation(world, self.pose, bumpers);
                blocked
            }
        };
        if blocked {
            self.first_contact_step.get_or_insert(self.steps);
        }
        self.steps += 1;
        StepOutcome {
            reward: reward(d_l, d_r),
            blocked,
        }
    }
}
