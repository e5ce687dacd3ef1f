//! The layouts' integer grid of 0.1 mm ticks: lengths in ticks, the regions where points may go, the blocks a layout is made of.

use crate::model::maze::Obstacle;
use crate::model::rng::SimRng;
use rand::RngExt;

use super::spec::*;

/// Ticks (layout units) per metre: layouts are built on whole ticks of 0.1 mm.
pub(super) const TICKS_PER_M: f64 = 10_000.0;

pub(super) fn metres(ticks: i64) -> f64 {
    ticks as f64 / TICKS_PER_M
}

/// A length in whole ticks, rounded to an even number so that a rectangle between two such
/// edges has its centre on a whole tick.
pub(super) fn even_ticks(length_m: f64) -> i64 {
    2 * (length_m * TICKS_PER_M / 2.0).round() as i64
}

/// An even tick drawn uniformly from `[lo, hi]`; `None` when there is none.
pub(super) fn even_in(rng: &mut SimRng, lo: i64, hi: i64) -> Option<i64> {
    let (lo, hi) = ((lo + 1).div_euclid(2), hi.div_euclid(2));
    (lo <= hi).then(|| 2 * rng.random_range(lo..=hi))
}

/// An even length drawn uniformly from a range in metres.
pub(super) fn even_length(rng: &mut SimRng, range_m: &std::ops::RangeInclusive<f64>) -> i64 {
    let (lo, hi) = (even_ticks(*range_m.start()), even_ticks(*range_m.end()));
    even_in(rng, lo, hi).unwrap_or(lo)
}

/// Where the start or the emitter may go: the rectangle `[lo, hi]`, ticks.
#[derive(Clone, Copy, Debug)]
pub(super) struct Region {
    pub(super) lo_t: [i64; 2],
    pub(super) hi_t: [i64; 2],
}

/// An obstacle of the layout, ticks.
#[derive(Clone, Copy, Debug)]
pub(super) struct Block {
    /// Centre, ticks.
    pub(super) center_t: [i64; 2],
    /// Full sides, ticks.
    pub(super) size_t: [i64; 2],
    /// Rotation, whole degrees counter-clockwise.
    pub(super) rotation_deg: u32,
}

impl Block {
    /// The axis-aligned rectangle `[x0, x1] × [y0, y1]` (edges on even ticks).
    pub(super) fn from_edges(x0: i64, y0: i64, x1: i64, y1: i64) -> Self {
        Self {
            center_t: [(x0 + x1) / 2, (y0 + y1) / 2],
            size_t: [x1 - x0, y1 - y0],
            rotation_deg: 0,
        }
    }

    /// Half its diagonal: the radius of its circumscribed circle, ticks.
    pub(super) fn circumradius_t(&self) -> f64 {
        0.5 * norm(self.size_t[0] as f64, self.size_t[1] as f64)
    }

    /// A lower bound on the distance from a point to it, ticks: exact when it is not rotated,
    /// the distance to its circumscribed circle when it is (no trigonometry).
    pub(super) fn clearance_t(&self, point_t: [f64; 2]) -> f64 {
        let dx = point_t[0] - self.center_t[0] as f64;
        let dy = point_t[1] - self.center_t[1] as f64;
        if self.rotation_deg == 0 {
            let qx = (dx.abs() - self.size_t[0] as f64 / 2.0).max(0.0);
            let qy = (dy.abs() - self.size_t[1] as f64 / 2.0).max(0.0);
            norm(qx, qy)
        } else {
            (norm(dx, dy) - self.circumradius_t()).max(0.0)
        }
    }

    pub(super) fn obstacle(&self) -> Obstacle {
        Obstacle {
            center_m: self.center_t.map(metres),
            size_m: self.size_t.map(metres),
            rotation_deg: f64::from(self.rotation_deg),
        }
    }
}

/// A layout before the start and the emitter are placed.
pub(super) struct Layout {
    /// Arena sides, ticks (even).
    pub(super) arena_t: [i64; 2],
    /// The obstacles.
    pub(super) blocks: Vec<Block>,
    /// Where the emitter may go.
    pub(super) emitter_region: Region,
    /// Where the start may go.
    pub(super) start_region: Region,
    /// What was drawn, in words, for the description.
    pub(super) summary: String,
}

impl Layout {
    /// Distance from a point to the nearest wall or obstacle (a lower bound), ticks.
    pub(super) fn clearance_t(&self, p: [f64; 2]) -> f64 {
        let to_wall = p[0]
            .min(p[1])
            .min(self.arena_t[0] as f64 - p[0])
            .min(self.arena_t[1] as f64 - p[1]);
        self.blocks
            .iter()
            .map(|b| b.clearance_t(p))
            .fold(to_wall, f64::min)
    }
}

/// A point of whole ticks drawn uniformly in a region until `accept` takes one, at most `tries`
/// times.
pub(super) fn place_point(
    rng: &mut SimRng,
    region: &Region,
    tries: u32,
    accept: impl Fn([f64; 2]) -> bool,
) -> Option<[i64; 2]> {
    let Region { lo_t: lo, hi_t: hi } = *region;
    if lo[0] > hi[0] || lo[1] > hi[1] {
        return None;
    }
    (0..tries).find_map(|_| {
        let p = [
            rng.random_range(lo[0]..=hi[0]),
            rng.random_range(lo[1]..=hi[1]),
        ];
        accept(p.map(|v| v as f64)).then_some(p)
    })
}
