//! The rapier2d world of one episode: the maze's walls and obstacles as fixed cuboids, the robot as a driven disc whose contacts parry's point projections resolve (or rapier's solver, the reference model), and the walls near it kept at hand for its queries.

use rapier2d::parry::query::{PointQuery, RayCast};
use rapier2d::parry::shape::Cuboid;
use rapier2d::prelude::*;

use crate::model::maze::{Maze, StartPose};
use crate::model::robot::KheperaGeometry;

/// Thickness of the boundary walls, metres; they lie outside the arena's inner rectangle, so
/// their thickness only has to stop the robot (any value ≫ one step's travel of 2.4 mm).
pub const WALL_THICKNESS_M: f64 = 0.05;

/// Rapier's solver iterations per step under [`ContactModel::RapierSolver`] (its default is 4).
pub const SOLVER_ITERATIONS: usize = 1;

/// Radius around the robot's centre, metres, within which the sensors' queries are answered
/// from a short list of the walls and obstacles there instead of rapier's whole query pipeline.
/// It must cover the IR rays (mount ≤ 27.3 mm from the centre + 50 mm range) and the
/// free-motion test (body radius + one step's travel + [`FREE_MOTION_CLEARANCE_M`] ≈ 41 mm) for
/// the list to be used; a query reaching farther goes to rapier as before, so the value changes
/// speed only, never a result.
pub const LOCAL_QUERY_REACH_M: f64 = 0.08;

/// How far, metres, the robot may move before the wider list that the per-step list is
/// filtered from (every wall and obstacle within [`LOCAL_QUERY_REACH_M`] + this of where it was
/// built) is rebuilt from the whole maze: about every 20 steps at full speed.
pub const NEAR_LIST_SLACK_M: f64 = 0.05;

/// Added to every reach when a shape is listed or a query is checked against a list's cover,
/// metres: far more than the f32 rounding of positions within a 10-m arena (≈ 1 µm), so that
/// no shape a query could touch is ever left out.
const LIST_MARGIN_M: f64 = 1e-3;

/// How the disc meets the walls and obstacles.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ContactModel {
    /// The disc moves at the commanded velocities, then parry's point projection pushes it out
    /// of every box it overlaps, straight back along the box's normal (a frictionless, fully
    /// inelastic contact: the velocity into the wall is lost, the part along it kept, the turn
    /// untouched — what rapier's solver computes for this disc with friction and restitution
    /// 0). Far from every box this is exactly the free motion of [`ContactModel::RapierSolver`].
    #[default]
    ParryProjection,
    /// Near a wall or an obstacle (within [`FREE_MOTION_CLEARANCE_M`] beyond the body and one
    /// step's travel) rapier's whole pipeline steps the world with [`SOLVER_ITERATIONS`];
    /// elsewhere the free motion is integrated directly. The model of the results before
    /// issue 18, kept as the reference the projection is compared with.
    RapierSolver,
}

/// The most passes of pushes out of boxes in one step of [`ContactModel::ParryProjection`]: a
/// disc in a corner of two boxes needs two; more only where boxes meet at acute angles.
pub const MAX_CONTACT_PASSES: usize = 4;

/// A box pushes the disc out only when it overlaps it by more than this, metres: a disc left
/// exactly touching by the last push is not pushed again for its rounding (f32 positions are
/// good to ≈ 0.1 µm in a 1-m arena).
pub const CONTACT_SLOP_M: f64 = 1e-6;

/// Under [`ContactModel::ParryProjection`] the robot touches a box when a push moved it out
/// of one in the step or it ends within this gap of one, metres (a disc resting against a
/// wall without pressing into it sits at the radius, give or take rounding). Under
/// [`ContactModel::RapierSolver`] "in contact" is rapier's active contact on a solver step,
/// which its 2-cm prediction distance turns into "within about 12 mm of a wall" (the
/// free-motion reach): there, collisions count approaches, not touches.
pub const CONTACT_GAP_M: f64 = 1e-4;

/// A wall or an obstacle as parry sees it (rapier's own pose and cuboid of its collider), with
/// its bounding box in f64 for listing it.
#[derive(Clone, Copy, Debug)]
struct StaticBox {
    pose: Pose,
    cuboid: Cuboid,
    min_m: [f64; 2],
    max_m: [f64; 2],
}

impl StaticBox {
    /// The outward normal of the face nearest to a point inside the box (or on its boundary).
    fn nearest_face_normal(&self, p: Vector) -> Vector {
        let local = self.pose.inverse_transform_point(p);
        let he = self.cuboid.half_extents;
        let n_local = if he.x - local.x.abs() <= he.y - local.y.abs() {
            Vector::new(local.x.signum(), 0.0)
        } else {
            Vector::new(0.0, local.y.signum())
        };
        self.pose.rotation * n_local
    }

    /// Squared distance from a point to the bounding box, m² (0 inside).
    fn box_distance_sq_m2(&self, p: [f64; 2]) -> f64 {
        let dx = (self.min_m[0] - p[0]).max(p[0] - self.max_m[0]).max(0.0);
        let dy = (self.min_m[1] - p[1]).max(p[1] - self.max_m[1]).max(0.0);
        dx * dx + dy * dy
    }
}

/// A ray segment's bounding box, widened by [`LIST_MARGIN_M`]: a box it misses cannot be hit.
#[derive(Clone, Copy, Debug)]
struct SegmentBox {
    lo_m: [f64; 2],
    hi_m: [f64; 2],
}

impl SegmentBox {
    fn new(origin_m: [f64; 2], direction: [f64; 2], length_m: f64) -> Self {
        let end_m = [
            origin_m[0] + direction[0] * length_m,
            origin_m[1] + direction[1] * length_m,
        ];
        Self {
            lo_m: [
                origin_m[0].min(end_m[0]) - LIST_MARGIN_M,
                origin_m[1].min(end_m[1]) - LIST_MARGIN_M,
            ],
            hi_m: [
                origin_m[0].max(end_m[0]) + LIST_MARGIN_M,
                origin_m[1].max(end_m[1]) + LIST_MARGIN_M,
            ],
        }
    }

    fn misses(&self, b: &StaticBox) -> bool {
        b.min_m[0] > self.hi_m[0]
            || b.max_m[0] < self.lo_m[0]
            || b.min_m[1] > self.hi_m[1]
            || b.max_m[1] < self.lo_m[1]
    }
}

/// The walls and obstacles near the robot, rebuilt as it moves.
///
/// Rapier's `cast_ray` and `project_point` walk the BVH of every collider and call parry's
/// `RayCast::cast_ray` / `PointQuery::project_point` on each one whose box the query reaches,
/// keeping the nearest strictly within the limit. [`World`] calls the same parry functions, with
/// the same poses and shapes, on the listed boxes only, and keeps the nearest the same way; a
/// box left out of the list lies beyond the query's reach, so the answer is the same number.
#[derive(Clone, Debug, Default)]
struct NearList {
    /// Indices into `World::statics` within `LOCAL_QUERY_REACH_M + NEAR_LIST_SLACK_M` of `anchor_m`.
    wide: Vec<u32>,
    /// Where `wide` was built.
    anchor_m: [f64; 2],
    /// Indices within `LOCAL_QUERY_REACH_M` of `centre_m`, the robot's centre now.
    local: Vec<u32>,
    /// The robot's centre when `local` was built.
    centre_m: [f64; 2],
    /// `wide` has been built at least once.
    built: bool,
}

/// A robot pose in the maze frame.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Pose2 {
    /// Centre, metres.
    pub x_m: f64,
    /// Centre, metres.
    pub y_m: f64,
    /// Heading, radians counter-clockwise from +x.
    pub heading_rad: f64,
}

/// The physics of one episode.
pub struct World {
    physics: PhysicsWorld,
    robot_body: RigidBodyHandle,
    robot_collider: ColliderHandle,
    body_radius_m: f64,
    /// The last step was integrated as free motion (no solver, so no contacts).
    last_step_free: bool,
    /// How contacts are resolved.
    contact_model: ContactModel,
    /// The robot's pose. Under [`ContactModel::RapierSolver`] a copy of its rapier body's,
    /// taken after every step; under [`ContactModel::ParryProjection`] the pose itself (the
    /// body, which nothing then reads, keeps the start pose).
    pose: Pose,
    /// Under [`ContactModel::ParryProjection`]: the robot touched a box in the last step.
    last_step_touched: bool,
    /// Every wall and obstacle, in the order they were inserted.
    statics: Vec<StaticBox>,
    /// `0..statics.len()`: the list when the per-step one does not cover a query.
    all_statics: Vec<u32>,
    /// Those near the robot.
    near: NearList,
}

/// Under [`ContactModel::RapierSolver`]: clearance, beyond the body and one step's travel,
/// within which rapier's solver runs the step. Farther from every wall and obstacle no contact can arise, so the disc's motion at the
/// commanded velocities is integrated directly (what the solver would do for a free body) and
/// the solver's cost is saved; `tests/simulation.rs` holds both paths to the same geometry.
pub const FREE_MOTION_CLEARANCE_M: f64 = 0.01;

impl World {
    /// Builds the world for a maze with the robot at its start pose, contacts by the default
    /// [`ContactModel`].
    pub fn new(maze: &Maze, geometry: &KheperaGeometry, step_secs: f64) -> Self {
        Self::with_contact_model(maze, geometry, step_secs, ContactModel::default())
    }

    /// [`World::new`] with a chosen contact model.
    pub fn with_contact_model(
        maze: &Maze,
        geometry: &KheperaGeometry,
        step_secs: f64,
        contact_model: ContactModel,
    ) -> Self {
        let mut physics = PhysicsWorld {
            gravity: Vector::ZERO,
            ..PhysicsWorld::default()
        };
        physics.integration_parameters.dt = step_secs as Real;
        // One disc against fixed boxes needs no more: contacts resolve in one pass (the
        // no-escape test holds the result to 3 mm), and it saves a third of the step's cost.
        physics.integration_parameters.num_solver_iterations = SOLVER_ITERATIONS;
        let (w, h) = (maze.arena.width_m, maze.arena.height_m);
        let t = WALL_THICKNESS_M;
        // Boundary walls: (centre x, centre y, half x, half y), outside the inner rectangle.
        let walls = [
            (w / 2.0, -t / 2.0, w / 2.0 + t, t / 2.0),
            (w / 2.0, h + t / 2.0, w / 2.0 + t, t / 2.0),
            (-t / 2.0, h / 2.0, t / 2.0, h / 2.0 + t),
            (w + t / 2.0, h / 2.0, t / 2.0, h / 2.0 + t),
        ];
        let mut handles = Vec::with_capacity(walls.len() + maze.obstacles.len() + maze.walls.len());
        for (cx, cy, hx, hy) in walls {
            handles.push(
                physics.insert_collider(
                    ColliderBuilder::cuboid(hx as Real, hy as Real)
                        .translation(Vector::new(cx as Real, cy as Real))
                        .friction(0.0),
                    None,
                ),
            );
        }
        for o in maze.solids() {
            handles.push(
                physics.insert_collider(
                    ColliderBuilder::cuboid(
                        (o.size_m[0] / 2.0) as Real,
                        (o.size_m[1] / 2.0) as Real,
                    )
                    .translation(Vector::new(o.center_m[0] as Real, o.center_m[1] as Real))
                    .rotation(o.rotation_deg.to_radians() as Real)
                    .friction(0.0),
                    None,
                ),
            );
        }
        let statics: Vec<StaticBox> = handles
            .iter()
            .filter_map(|&h| {
                let co = physics.colliders.get(h)?;
                let cuboid = *co.shape().as_cuboid()?;
                let aabb = co.compute_aabb();
                Some(StaticBox {
                    pose: *co.position(),
                    cuboid,
                    min_m: [f64::from(aabb.mins.x), f64::from(aabb.mins.y)],
                    max_m: [f64::from(aabb.maxs.x), f64::from(aabb.maxs.y)],
                })
            })
            .collect();
        let (body, collider) = robot_builders(&maze.robot_start, geometry.body_radius_m);
        let (robot_body, robot_collider) = physics.insert(body, collider);
        // Build the broad phase now, so that the very first sensor reading sees the walls.
        physics.detect_collisions(&(), &());
        let pose = *physics.bodies[robot_body].position();
        let mut world = Self {
            pose,
            physics,
            robot_body,
            robot_collider,
            body_radius_m: geometry.body_radius_m,
            last_step_free: false,
            contact_model,
            last_step_touched: false,
            all_statics: (0..statics.len() as u32).collect(),
            statics,
            near: NearList::default(),
        };
        world.refresh_near_list();
        world
    }

    /// The robot's centre, metres, without computing its heading.
    pub fn robot_position_m(&self) -> [f64; 2] {
        let p = self.pose.translation;
        [f64::from(p.x), f64::from(p.y)]
    }

    /// Whether the last step was integrated as free motion: no box within reach, so neither
    /// rapier's solver ([`ContactModel::RapierSolver`]) nor a push
    /// ([`ContactModel::ParryProjection`]) took part.
    pub fn last_step_was_free(&self) -> bool {
        self.last_step_free
    }

    /// The contact model this world steps with.
    pub fn contact_model(&self) -> ContactModel {
        self.contact_model
    }

    /// Rebuilds the per-step list for the robot's centre now (and the wide list when the robot
    /// has moved more than [`NEAR_LIST_SLACK_M`] from where it was built).
    fn refresh_near_list(&mut self) {
        let p = self.robot_position_m();
        let near = &mut self.near;
        let (ax, ay) = (p[0] - near.anchor_m[0], p[1] - near.anchor_m[1]);
        if !near.built || ax * ax + ay * ay > NEAR_LIST_SLACK_M * NEAR_LIST_SLACK_M {
            let reach = LOCAL_QUERY_REACH_M + NEAR_LIST_SLACK_M + LIST_MARGIN_M;
            near.wide.clear();
            near.wide.extend(
                (0u32..)
                    .zip(&self.statics)
                    .filter(|(_, b)| b.box_distance_sq_m2(p) <= reach * reach)
                    .map(|(i, _)| i),
            );
            near.anchor_m = p;
            near.built = true;
        }
        let reach = LOCAL_QUERY_REACH_M + LIST_MARGIN_M;
        let statics = &self.statics;
        near.local.clear();
        near.local.extend(
            near.wide
                .iter()
                .copied()
                .filter(|&i| statics[i as usize].box_distance_sq_m2(p) <= reach * reach),
        );
        near.centre_m = p;
    }

    /// The per-step list, if it covers every point within `reach_m` of `point_m`.
    fn local_list_covering(&self, point_m: [f64; 2], reach_m: f64) -> Option<&[u32]> {
        let c = self.near.centre_m;
        let (dx, dy) = (point_m[0] - c[0], point_m[1] - c[1]);
        let room_m = LOCAL_QUERY_REACH_M - reach_m - LIST_MARGIN_M;
        (room_m >= 0.0 && dx * dx + dy * dy <= room_m * room_m)
            .then_some(self.near.local.as_slice())
    }

    /// Whether any wall or obstacle lies strictly within `max_m` of the point: rapier's
    /// `project_point(point, max, solid, filter).is_some()`, answered from the list.
    fn anything_within(&self, point: Vector, max_m: Real) -> bool {
        let point_m = [f64::from(point.x), f64::from(point.y)];
        match self.local_list_covering(point_m, f64::from(max_m)) {
            Some(list) => list.iter().any(|&i| {
                let b = &self.statics[i as usize];
                (b.cuboid.project_point(&b.pose, point, true).point - point).length() < max_m
            }),
            None => self.anything_within_by_pipeline(point, max_m),
        }
    }

    /// [`Self::anything_within`] through rapier's query pipeline.
    fn anything_within_by_pipeline(&self, point: Vector, max_m: Real) -> bool {
        let filter = QueryFilter::default().exclude_rigid_body(self.robot_body);
        self.physics
            .project_point(point, max_m, true, filter)
            .is_some()
    }

    /// [`Self::cast_ray_m`]'s ray through rapier's query pipeline.
    fn cast_ray_by_pipeline(&self, ray: &Ray, max: Real) -> Option<Real> {
        let filter = QueryFilter::default().exclude_rigid_body(self.robot_body);
        self.physics
            .cast_ray(ray, max, true, filter)
            .map(|(_, toi)| toi)
    }

    /// The robot's pose now.
    pub fn robot_pose(&self) -> Pose2 {
        let p = self.pose.translation;
        Pose2 {
            x_m: f64::from(p.x),
            y_m: f64::from(p.y),
            heading_rad: f64::from(self.pose.rotation.angle()),
        }
    }

    /// The robot's heading as (cos, sin), without an `atan2`.
    pub fn robot_heading_cos_sin(&self) -> (f64, f64) {
        let rot = self.pose.rotation;
        (f64::from(rot.cos()), f64::from(rot.sin()))
    }

    /// Drives the robot with a forward speed and a turn rate for one step, letting contacts
    /// stop it or make it slide along walls.
    pub fn step(&mut self, forward_m_per_s: f64, turn_rad_per_s: f64) {
        match self.contact_model {
            ContactModel::ParryProjection => self.step_projected(forward_m_per_s, turn_rad_per_s),
            ContactModel::RapierSolver => self.step_rapier(forward_m_per_s, turn_rad_per_s),
        }
        self.refresh_near_list();
    }

    /// [`ContactModel::RapierSolver`]'s step.
    fn step_rapier(&mut self, forward_m_per_s: f64, turn_rad_per_s: f64) {
        let (c, s) = self.robot_heading_cos_sin();
        let dt = self.physics.integration_parameters.dt;
        let position = self.physics.bodies[self.robot_body].translation();
        let reach_m =
            self.body_radius_m + forward_m_per_s.abs() * f64::from(dt) + FREE_MOTION_CLEARANCE_M;
        let near = self.anything_within(position, reach_m as Real);
        let v = Vector::new((forward_m_per_s * c) as Real, (forward_m_per_s * s) as Real);
        let body = &mut self.physics.bodies[self.robot_body];
        body.set_linvel(v, true);
        body.set_angvel(turn_rad_per_s as Real, true);
        if near {
            self.physics.step();
            self.last_step_free = false;
        } else {
            let angle = body.rotation().angle() + turn_rad_per_s as Real * dt;
            body.set_position(Pose::new(position + v * dt, angle), true);
            self.last_step_free = true;
        }
        self.pose = *self.physics.bodies[self.robot_body].position();
    }

    /// [`ContactModel::ParryProjection`]'s step: the free motion's pose (the same f32
    /// arithmetic as [`ContactModel::RapierSolver`]'s free steps), then up to
    /// [`MAX_CONTACT_PASSES`] passes over the boxes near it, each pushing the centre out of
    /// every box closer than the body radius to the radius' distance from the box's nearest
    /// point (parry's `PointQuery::project_point`).
    fn step_projected(&mut self, forward_m_per_s: f64, turn_rad_per_s: f64) {
        let (c, s) = self.robot_heading_cos_sin();
        let dt = self.physics.integration_parameters.dt;
        let position = self.pose.translation;
        let v = Vector::new((forward_m_per_s * c) as Real, (forward_m_per_s * s) as Real);
        let angle = self.pose.rotation.angle() + turn_rad_per_s as Real * dt;
        let mut p = position + v * dt;
        let radius = self.body_radius_m as Real;
        let slop = CONTACT_SLOP_M as Real;
        // Every box within the radius and the contact gap of where the centre can end: the
        // per-step list when it covers that disc, else every box.
        let travel_m = f64::from((v * dt).length());
        let reach_m = self.body_radius_m + CONTACT_GAP_M + 2.0 * travel_m;
        let list: &[u32] = match self.local_list_covering(self.robot_position_m(), reach_m) {
            Some(list) => list,
            None => &self.all_statics,
        };
        let mut pushed_any = false;
        let mut nearest = Real::MAX;
        for _ in 0..MAX_CONTACT_PASSES {
            let mut pushed = false;
            nearest = Real::MAX;
            for &i in list {
                let b = &self.statics[i as usize];
                let proj = b.cuboid.project_point(&b.pose, p, false);
                let out = p - proj.point;
                let d = out.length();
                if proj.is_inside || d < radius - slop {
                    // Out along the normal: away from the nearest point, or through it when
                    // the centre is inside the box (or exactly on its boundary).
                    let n = if proj.is_inside || d == 0.0 {
                        b.nearest_face_normal(p)
                    } else {
                        out / d
                    };
                    p = proj.point + n * radius;
                    pushed = true;
                    nearest = nearest.min(radius);
                } else {
                    nearest = nearest.min(d);
                }
            }
            pushed_any |= pushed;
            if !pushed {
                break;
            }
        }
        self.pose = Pose::new(p, angle);
        self.last_step_touched = pushed_any || nearest < radius + CONTACT_GAP_M as Real;
        self.last_step_free = !self.last_step_touched;
    }

    /// Whether the robot touches a wall or an obstacle after the last step.
    pub fn robot_in_contact(&self) -> bool {
        if self.contact_model == ContactModel::ParryProjection {
            return self.last_step_touched;
        }
        !self.last_step_free
            && self
                .physics
                .narrow_phase
                .contact_pairs_with(self.robot_collider)
                .any(|pair| pair.has_any_active_contact())
    }

    /// [`Self::cast_ray_m`] for several rays at once (the IR sensors' eight): the same
    /// numbers, with the per-step list walked once for all of them.
    pub fn cast_rays_m<const N: usize>(
        &self,
        origins_m: &[[f64; 2]; N],
        directions: &[[f64; 2]; N],
        max_m: f64,
    ) -> [Option<f64>; N] {
        if origins_m
            .iter()
            .any(|&o| self.local_list_covering(o, max_m).is_none())
        {
            return std::array::from_fn(|k| self.cast_ray_m(origins_m[k], directions[k], max_m));
        }
        let max = max_m as Real;
        let rays: [Ray; N] = std::array::from_fn(|k| {
            Ray::new(
                Vector::new(origins_m[k][0] as Real, origins_m[k][1] as Real),
                Vector::new(directions[k][0] as Real, directions[k][1] as Real),
            )
        });
        let boxes: [SegmentBox; N] =
            std::array::from_fn(|k| SegmentBox::new(origins_m[k], directions[k], max_m));
        let mut best: [Option<Real>; N] = [None; N];
        for &i in &self.near.local {
            let b = &self.statics[i as usize];
            for k in 0..N {
                if boxes[k].misses(b) {
                    continue;
                }
                if let Some(t) = b.cuboid.cast_ray(&b.pose, &rays[k], max, true)
                    && t < max
                    && best[k].is_none_or(|b| t < b)
                {
                    best[k] = Some(t);
                }
            }
        }
        best.map(|t| t.map(f64::from))
    }

    /// Distance along a ray from `origin_m` along the unit vector `direction` (maze frame) to
    /// the first wall or obstacle, if within `max_m`.
    ///
    /// The same number as rapier's `cast_ray` (solid, the robot excluded); answered from the
    /// walls near the robot when the ray lies within [`LOCAL_QUERY_REACH_M`] of its centre.
    pub fn cast_ray_m(&self, origin_m: [f64; 2], direction: [f64; 2], max_m: f64) -> Option<f64> {
        let ray = Ray::new(
            Vector::new(origin_m[0] as Real, origin_m[1] as Real),
            Vector::new(direction[0] as Real, direction[1] as Real),
        );
        let max = max_m as Real;
        let toi = match self.local_list_covering(origin_m, max_m) {
            Some(list) => {
                let segment = SegmentBox::new(origin_m, direction, max_m);
                let mut best: Option<Real> = None;
                for &i in list {
                    let b = &self.statics[i as usize];
                    if segment.misses(b) {
                        continue;
                    }
                    if let Some(t) = b.cuboid.cast_ray(&b.pose, &ray, max, true)
                        && t < max
                        && best.is_none_or(|b| t < b)
                    {
                        best = Some(t);
                    }
                }
                best
            }
            None => self.cast_ray_by_pipeline(&ray, max),
        };
        toi.map(f64::from)
    }
}

/// The robot as rapier2d builds it: a dynamic ball of radius `body_radius_m` at the start
/// pose, frictionless, with no bounce and never asleep (the benchmarks' bare rapier loop
/// builds the same).
pub fn robot_builders(
    start: &StartPose,
    body_radius_m: f64,
) -> (RigidBodyBuilder, ColliderBuilder) {
    (
        RigidBodyBuilder::dynamic()
            .translation(Vector::new(
                start.position_m[0] as Real,
                start.position_m[1] as Real,
            ))
            .rotation(start.heading_deg.to_radians() as Real)
            .can_sleep(false),
        ColliderBuilder::ball(body_radius_m as Real)
            .friction(0.0)
            .restitution(0.0),
    )
}

#[cfg(test)]
mod tests {
    //! The listed-walls queries against rapier's pipeline, bit for bit.

    #![allow(clippy::expect_used, clippy::unwrap_used)] // a panic is how a test reports failure

    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    use super::*;
    use crate::model::maze::Obstacle;

    fn bundled(stem: &str) -> Maze {
        let path =
            std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(format!("mazes/{stem}.json"));
        Maze::load(&path).expect("bundled maze")
    }

    /// The O-maze with 60 more small boxes at random places and angles.
    fn crowded(rng: &mut ChaCha8Rng) -> Maze {
        let mut maze = bundled("o-maze");
        for _ in 0..60 {
            maze.obstacles.push(Obstacle {
                center_m: [rng.random_range(0.0..1.0), rng.random_range(0.0..1.0)],
                size_m: [rng.random_range(0.005..0.1), rng.random_range(0.005..0.1)],
                rotation_deg: rng.random_range(0.0..360.0),
            });
        }
        maze
    }

    /// Compares both answers for rays and point tests around the robot's centre now.
    fn assert_same_answers(world: &World, rng: &mut ChaCha8Rng, what: &str) {
        let [x, y] = world.robot_position_m();
        for _ in 0..40 {
            let (r, a) = (rng.random_range(0.0..0.03), rng.random_range(0.0..6.3_f64));
            let origin_m = [x + r * a.cos(), y + r * a.sin()];
            let b: f64 = rng.random_range(0.0..6.3);
            let direction = [b.cos(), b.sin()];
            let max_m = rng.random_range(0.0..0.06);
            let ray = Ray::new(
                Vector::new(origin_m[0] as Real, origin_m[1] as Real),
                Vector::new(direction[0] as Real, direction[1] as Real),
            );
            let reference = world
                .cast_ray_by_pipeline(&ray, max_m as Real)
                .map(f64::from);
            assert_eq!(
                world
                    .cast_ray_m(origin_m, direction, max_m)
                    .map(f64::to_bits),
                reference.map(f64::to_bits),
                "{what}: ray from {origin_m:?} along {direction:?}, {max_m} m"
            );
            let [many] = world.cast_rays_m(&[origin_m], &[direction], max_m);
            assert_eq!(
                many.map(f64::to_bits),
                reference.map(f64::to_bits),
                "{what}: the batch's ray from {origin_m:?} along {direction:?}, {max_m} m"
            );
            let point = Vector::new(origin_m[0] as Real, origin_m[1] as Real);
            let within = rng.random_range(0.0..0.05) as Real;
            assert_eq!(
                world.anything_within(point, within),
                world.anything_within_by_pipeline(point, within),
                "{what}: anything within {within} m of {origin_m:?}"
            );
        }
    }

    #[test]
    fn listed_walls_answer_every_query_as_rapiers_pipeline_does() {
        let geometry = KheperaGeometry::default();
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let mut mazes: Vec<Maze> = ["arena", "o-maze", "t-maze", "8-maze", "s-maze"]
            .into_iter()
            .map(bundled)
            .collect();
        mazes.push(crowded(&mut rng));
        for (k, maze) in mazes.iter_mut().enumerate() {
            for start in 0..20 {
                maze.robot_start.position_m =
                    [rng.random_range(0.0..1.0), rng.random_range(0.0..1.0)];
                let mut world = World::new(maze, &geometry, 0.032);
                assert_same_answers(&world, &mut rng, &format!("maze {k}, start {start}"));
                // Drive on, so that the lists are rebuilt as the robot moves (and through walls'
                // contacts); every answer stays the pipeline's.
                for step in 0..60 {
                    world.step(rng.random_range(-0.1..0.1), rng.random_range(-3.0..3.0));
                    assert_same_answers(
                        &world,
                        &mut rng,
                        &format!("maze {k}, start {start}, step {step}"),
                    );
                }
            }
        }
    }
}
