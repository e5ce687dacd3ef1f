//! Walls of no thickness: segments between two points, the walls Kheperax's mazes are made of, beside the rectangular obstacles; their rules, and the thin box the rigid-body simulation and the reachability grid see in their place.

use serde::{Deserialize, Serialize};

use super::{Arena, Obstacle};

/// How thick a wall of no thickness is for the rigid-body simulation and the reachability
/// grid, metres: the thinnest box the obstacle bounds allow, so that the homing robot (whose
/// body is 27.5 mm in radius) meets it where a line would stop it, give or take half a
/// millimetre.
pub const SEGMENT_WALL_THICKNESS_M: f64 = 0.001;

/// The shortest wall accepted, metres (a shorter one would be a point: its direction, and so
/// Kheperax's projection on it, is undefined).
pub const MIN_WALL_LENGTH_M: f64 = 0.001;

/// A wall of no thickness from one point to another, in the maze frame.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Wall {
    /// One end, metres.
    pub from_m: [f64; 2],
    /// The other end, metres.
    pub to_m: [f64; 2],
}

impl Wall {
    /// Its length, metres.
    pub fn length_m(&self) -> f64 {
        (self.to_m[0] - self.from_m[0]).hypot(self.to_m[1] - self.from_m[1])
    }

    /// Distance from a point to the segment, metres.
    pub fn distance_to_m(&self, p: [f64; 2]) -> f64 {
        let (ex, ey) = (self.to_m[0] - self.from_m[0], self.to_m[1] - self.from_m[1]);
        let len2 = ex * ex + ey * ey;
        let u = if len2 > 0.0 {
            (((p[0] - self.from_m[0]) * ex + (p[1] - self.from_m[1]) * ey) / len2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        (self.from_m[0] + u * ex - p[0]).hypot(self.from_m[1] + u * ey - p[1])
    }

    /// The box a rigid-body world puts in its place: centred on it, as long, and
    /// [`SEGMENT_WALL_THICKNESS_M`] thick.
    pub fn as_obstacle(&self) -> Obstacle {
        let (ex, ey) = (self.to_m[0] - self.from_m[0], self.to_m[1] - self.from_m[1]);
        Obstacle {
            center_m: [
                (self.from_m[0] + self.to_m[0]) / 2.0,
                (self.from_m[1] + self.to_m[1]) / 2.0,
            ],
            size_m: [self.length_m(), SEGMENT_WALL_THICKNESS_M],
            rotation_deg: ey.atan2(ex).to_degrees(),
        }
    }

    /// Every rule the wall breaks, in words (`walls[i]` names it).
    pub(super) fn problems(&self, i: usize, arena: Arena) -> Vec<String> {
        let mut out = Vec::new();
        if !self.from_m.iter().chain(&self.to_m).all(|v| v.is_finite()) {
            out.push(format!(
                "walls[{i}] has an end that is not a pair of finite numbers"
            ));
            return out;
        }
        // Both ends within the arena, its boundary included (a hair of rounding allowed).
        let slack = 1e-9;
        for (end, p) in [("from_m", self.from_m), ("to_m", self.to_m)] {
            if p[0] < -slack
                || p[1] < -slack
                || p[0] > arena.width_m + slack
                || p[1] > arena.height_m + slack
            {
                out.push(format!(
                    "walls[{i}].{end} ({:.3}, {:.3}) m is outside the {:.3} × {:.3} m arena",
                    p[0], p[1], arena.width_m, arena.height_m
                ));
            }
        }
        if self.length_m() < MIN_WALL_LENGTH_M {
            out.push(format!(
                "walls[{i}] is {:.4} m long: at least {MIN_WALL_LENGTH_M} m",
                self.length_m()
            ));
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_wall_measures_distances_as_a_segment_and_stands_as_a_thin_box() {
        let w = Wall {
            from_m: [0.0, 0.0],
            to_m: [1.0, 1.0],
        };
        assert!((w.distance_to_m([1.0, 0.0]) - 0.5_f64.sqrt()).abs() < 1e-12);
        assert!(
            (w.distance_to_m([2.0, 2.0]) - 2.0_f64.sqrt()).abs() < 1e-12,
            "beyond an end"
        );
        let o = w.as_obstacle();
        assert_eq!(o.center_m, [0.5, 0.5]);
        assert!((o.rotation_deg - 45.0).abs() < 1e-12);
        assert!((o.size_m[0] - 2.0_f64.sqrt()).abs() < 1e-12);
        assert!(
            (o.distance_to_m([1.0, 0.0]) - (0.5_f64.sqrt() - SEGMENT_WALL_THICKNESS_M / 2.0)).abs()
                < 1e-12
        );
    }
}
