//! The rapier2d world of one episode: the maze's walls and obstacles as fixed cuboids, the robot as a driven disc.

use rapier2d::prelude::*;

use crate::model::maze::Maze;
use crate::model::robot::KheperaGeometry;

/// Thickness of the boundary walls, metres; they lie outside the arena's inner rectangle, so
/// their thickness only has to stop the robot (any value ≫ one step's travel of 2.4 mm).
pub const WALL_THICKNESS_M: f64 = 0.05;

/// Rapier's solver iterations per step (its default is 4).
pub const SOLVER_ITERATIONS: usize = 1;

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
}

/// Clearance, beyond the body and one step's travel, within which rapier's solver runs the
/// step. Farther from every wall and obstacle no contact can arise, so the disc's motion at the
/// commanded velocities is integrated directly (what the solver would do for a free body) and
/// the solver's cost is saved; `tests/simulation.rs` holds both paths to the same geometry.
pub const FREE_MOTION_CLEARANCE_M: f64 = 0.01;

impl World {
    /// Builds the world for a maze with the robot at its start pose.
    pub fn new(maze: &Maze, geometry: &KheperaGeometry, step_secs: f64) -> Self {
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
        for (cx, cy, hx, hy) in walls {
            physics.insert_collider(
                ColliderBuilder::cuboid(hx as Real, hy as Real)
                    .translation(Vector::new(cx as Real, cy as Real))
                    .friction(0.0),
                None,
            );
        }
        for o in &maze.obstacles {
            physics.insert_collider(
                ColliderBuilder::cuboid((o.size_m[0] / 2.0) as Real, (o.size_m[1] / 2.0) as Real)
                    .translation(Vector::new(o.center_m[0] as Real, o.center_m[1] as Real))
                    .rotation(o.rotation_deg.to_radians() as Real)
                    .friction(0.0),
                None,
            );
        }
        let start = maze.robot_start;
        let (robot_body, robot_collider) = physics.insert(
            RigidBodyBuilder::dynamic()
                .translation(Vector::new(
                    start.position_m[0] as Real,
                    start.position_m[1] as Real,
                ))
                .rotation(start.heading_deg.to_radians() as Real)
                .can_sleep(false),
            ColliderBuilder::ball(geometry.body_radius_m as Real)
                .friction(0.0)
                .restitution(0.0),
        );
        // Build the broad phase now, so that the very first sensor reading sees the walls.
        physics.detect_collisions(&(), &());
        Self {
            physics,
            robot_body,
            robot_collider,
            body_radius_m: geometry.body_radius_m,
            last_step_free: false,
        }
    }

    /// The robot's pose now.
    pub fn robot_pose(&self) -> Pose2 {
        let body = &self.physics.bodies[self.robot_body];
        let p = body.translation();
        Pose2 {
            x_m: f64::from(p.x),
            y_m: f64::from(p.y),
            heading_rad: f64::from(body.rotation().angle()),
        }
    }

    /// The robot's heading as (cos, sin), without an `atan2`.
    pub fn robot_heading_cos_sin(&self) -> (f64, f64) {
        let rot = self.physics.bodies[self.robot_body].rotation();
        (f64::from(rot.cos()), f64::from(rot.sin()))
    }

    /// Drives the robot with a forward speed and a turn rate for one step, letting contacts
    /// stop it or make it slide along walls.
    pub fn step(&mut self, forward_m_per_s: f64, turn_rad_per_s: f64) {
        let (c, s) = self.robot_heading_cos_sin();
        let dt = self.physics.integration_parameters.dt;
        let position = self.physics.bodies[self.robot_body].translation();
        let reach_m =
            self.body_radius_m + forward_m_per_s.abs() * f64::from(dt) + FREE_MOTION_CLEARANCE_M;
        let filter = QueryFilter::default().exclude_rigid_body(self.robot_body);
        let near = self
            .physics
            .project_point(position, reach_m as Real, true, filter)
            .is_some();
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
    }

    /// Whether the robot touches a wall or an obstacle after the last step.
    pub fn robot_in_contact(&self) -> bool {
        !self.last_step_free
            && self
                .physics
                .narrow_phase
                .contact_pairs_with(self.robot_collider)
                .any(|pair| pair.has_any_active_contact())
    }

    /// Distance along a ray from `origin_m` along the unit vector `direction` (maze frame) to
    /// the first wall or obstacle, if within `max_m`.
    pub fn cast_ray_m(&self, origin_m: [f64; 2], direction: [f64; 2], max_m: f64) -> Option<f64> {
        let ray = Ray::new(
            Vector::new(origin_m[0] as Real, origin_m[1] as Real),
            Vector::new(direction[0] as Real, direction[1] as Real),
        );
        let filter = QueryFilter::default().exclude_rigid_body(self.robot_body);
        self.physics
            .cast_ray(&ray, max_m as Real, true, filter)
            .map(|(_, toi)| f64::from(toi))
    }
}
