//! Hand-written baseline controllers: a Braitenberg-style obstacle avoider (the built-in baseline) and a wall follower, the classic maze strategy, as a yardstick for what a reactive robot can do in a maze.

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

/// Which hand the wall is kept on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WallSide {
    /// The wall on the robot's right (ds4, ds5).
    Right,
    /// The wall on the robot's left (ds0, ds1).
    Left,
}

/// Follows a wall at full speed with a proportional law on the side sensors: turns away when
/// the wall is nearer than `target_reading`, towards it when farther, arcs towards it when it
/// sees nothing, and turns away on the spot from a wall ahead. It uses only what the ANN sees
/// (the IR sensors), so it shows what a purely reactive controller can reach in a maze within
/// the time limit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WallFollower {
    /// The motor limit, rad/s.
    pub limit_rad_per_s: f64,
    /// The hand the wall is on.
    pub side: WallSide,
    /// The side reading held (normalised IR, 0–1; 0.4 ≈ 3 cm from the wall).
    pub target_reading: f64,
    /// Turn per unit of reading error, as a fraction of the limit.
    pub gain: f64,
    /// How much slower the inner wheel turns while looking for a wall, as a fraction of the limit.
    pub search_turn: f64,
    /// A front reading (ds2, ds3, or the forward-diagonal sensor on the wall's side, weighted
    /// by `diagonal_weight`) above this turns the robot away on the spot.
    pub front_threshold: f64,
    /// Weight of the forward-diagonal sensor in the front reading.
    pub diagonal_weight: f64,
    /// Side readings below this count as no wall.
    pub lost_threshold: f64,
}

impl WallFollower {
    /// A follower with the gains that did best in our mazes, for a given motor limit.
    pub fn new(limit_rad_per_s: f64, side: WallSide) -> Self {
        Self {
            limit_rad_per_s,
            side,
            target_reading: 0.4,
            gain: 2.0,
            search_turn: 0.4,
            front_threshold: 0.05,
            diagonal_weight: 0.8,
            lost_threshold: 0.02,
        }
    }
}

impl Controller for WallFollower {
    fn wheel_speeds(&mut self, observation: &Observation) -> WheelSpeeds {
        let ir = &observation.ir_norm;
        // (side sensor, diagonal sensor) on the wall's hand.
        let (side, diagonal) = match self.side {
            WallSide::Right => (ir[5], ir[4]),
            WallSide::Left => (ir[0], ir[1]),
        };
        let front = ir[2].max(ir[3]).max(self.diagonal_weight * diagonal);
        let wall = side.max(diagonal);
        // (outer wheel, inner wheel) as fractions of the limit; the inner wheel is on the wall's side.
        let (outer, inner) = if front > self.front_threshold {
            (-0.3, 1.0) // spin away from the wall ahead: the outer wheel backs off
        } else if wall < self.lost_threshold {
            (1.0, 1.0 - self.search_turn) // arc towards where the wall was
        } else {
            let error = wall - self.target_reading; // > 0: too close
            (1.0 - self.gain * error, 1.0 + self.gain * error)
        };
        let (outer, inner) = (outer.clamp(-1.0, 1.0), inner.clamp(-1.0, 1.0));
        // The inner wheel (the wall's side) is the right one for a right-hand follower.
        let (left, right) = match self.side {
            WallSide::Right => (outer, inner),
            WallSide::Left => (inner, outer),
        };
        WheelSpeeds {
            left_rad_per_s: left * self.limit_rad_per_s,
            right_rad_per_s: right * self.limit_rad_per_s,
        }
    }
}

/// A wall follower with one bit of memory: it searches with a wide arc (wide enough to find
/// the walls of an open arena) until it has seen a wall, then with the tight arc that keeps
/// to a winding wall — for good (`hold_steps: None`, a latch) or for `hold_steps` control
/// steps after the last wall seen. The yardstick for what memory adds to a reactive
/// controller: a purely reactive follower has to choose one arc for both (see REPRODUCTION.md).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WallFollowerWithMemory {
    /// The follower (its `search_turn` is set before every step).
    pub follower: WallFollower,
    /// The search arc before a wall is seen (or once the memory has faded).
    pub wide_search_turn: f64,
    /// The search arc after a wall is seen.
    pub tight_search_turn: f64,
    /// How long a wall is remembered, control steps (`None`: for the rest of the episode).
    pub hold_steps: Option<u32>,
    /// Control steps since a wall was last seen (`None`: not yet).
    since_wall_steps: Option<u32>,
}

impl WallFollowerWithMemory {
    /// A follower that remembers a wall for `hold_steps` (`None`: for good), with the
    /// default follower's tight arc and the wide-search yardstick's arc.
    pub fn new(limit_rad_per_s: f64, side: WallSide, hold_steps: Option<u32>) -> Self {
        let follower = WallFollower::new(limit_rad_per_s, side);
        Self {
            tight_search_turn: follower.search_turn,
            wide_search_turn: WIDE_SEARCH_TURN,
            follower,
            hold_steps,
            since_wall_steps: None,
        }
    }
}

/// The IR sensors ds0–ds5 (the front and both sides; ds6, ds7 look behind): what counts as
/// seeing a wall for the memory.
pub const FRONT_AND_SIDE_SENSORS: usize = 6;

/// The wide search arc (inner wheel 15 % slower): circles of about a third of a metre, wide
/// enough to find walls in the open arena.
pub const WIDE_SEARCH_TURN: f64 = 0.15;

impl Controller for WallFollowerWithMemory {
    fn wheel_speeds(&mut self, observation: &Observation) -> WheelSpeeds {
        // Any of the front and side sensors counts (the rear pair sees what is behind).
        let seen = observation.ir_norm[..FRONT_AND_SIDE_SENSORS]
            .iter()
            .any(|&r| r > self.follower.lost_threshold);
        self.since_wall_steps = if seen {
            Some(0)
        } else {
            self.since_wall_steps.map(|n| n.saturating_add(1))
        };
        let remembered = match (self.since_wall_steps, self.hold_steps) {
            (None, _) => false,
            (Some(_), None) => true,
            (Some(n), Some(hold)) => n < hold,
        };
        self.follower.search_turn = if remembered {
            self.tight_search_turn
        } else {
            self.wide_search_turn
        };
        self.follower.wheel_speeds(observation)
    }
}

/// The hand-written controllers, by name: for replays and yardsticks.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum BaselineKind {
    /// The Braitenberg obstacle avoider.
    #[default]
    Avoider,
    /// The wall follower keeping the wall on its left.
    LeftWallFollower,
    /// The wall follower keeping the wall on its right.
    RightWallFollower,
}

impl BaselineKind {
    /// Every kind, in menu order.
    pub const ALL: [Self; 3] = [
        Self::Avoider,
        Self::LeftWallFollower,
        Self::RightWallFollower,
    ];

    /// A short label (the GUI's menu and replay caption).
    pub fn label(self) -> &'static str {
        match self {
            Self::Avoider => "baseline avoider",
            Self::LeftWallFollower => "left-hand wall follower",
            Self::RightWallFollower => "right-hand wall follower",
        }
    }

    /// The controller, for a motor limit.
    pub fn controller(self, limit_rad_per_s: f64) -> Box<dyn Controller> {
        match self {
            Self::Avoider => Box::new(BraitenbergAvoider::new(limit_rad_per_s)),
            Self::LeftWallFollower => Box::new(WallFollower::new(limit_rad_per_s, WallSide::Left)),
            Self::RightWallFollower => {
                Box::new(WallFollower::new(limit_rad_per_s, WallSide::Right))
            }
        }
    }
}
