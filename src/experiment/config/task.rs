//! The task an experiment evolves for — the paper's homing task or Kheperax's maze benchmark — and the behaviour descriptor that novelty search and the quality-diversity archive share.

use serde::{Deserialize, Serialize};

use crate::model::kheperax::{Contact, DEFAULT_EPISODE_STEPS};

/// The bounds of the task settings.
pub mod bounds {
    use std::ops::RangeInclusive;
    /// Steps of a Kheperax episode.
    pub const KHEPERAX_EPISODE_STEPS: RangeInclusive<usize> = 1..=100_000;
    /// Positions sampled per episode for the `positions` descriptor.
    pub const DESCRIPTOR_SAMPLES: RangeInclusive<usize> = 1..=64;
}

/// Which task.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum TaskSettings {
    /// The paper's: the Khepera homes in on the RF emitter; F1 and F2.
    #[default]
    Homing,
    /// Kheperax's: its robot (three lasers, two bumpers), its policy (`controller.kind =
    /// "kheperax-mlp"`), its episode; fitness minus the sum of the squared wheel moves,
    /// descriptor the final position.
    Kheperax(KheperaxSettings),
}

impl TaskSettings {
    /// Whether it is the paper's (then it is left out of the files it would otherwise change).
    pub fn is_homing(&self) -> bool {
        *self == Self::Homing
    }
}

/// Kheperax's episode.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct KheperaxSettings {
    /// Steps per episode (Kheperax's example: 250; its own default: 1000).
    pub episode_steps: usize,
    /// How the robot meets walls: `sliding` (the default: the new pose is tested) or
    /// `kheperax-exact` (Kheperax's own rule, for parity with it).
    pub contact: Contact,
    /// An on/off gene per hidden neuron, counted as a second objective (the switched-on
    /// neurons, minimised): MOME's trade-off between fitness and network size. Off (the
    /// default): Kheperax's policy, every neuron on, one objective.
    pub hidden_neuron_genes: bool,
}

impl Default for KheperaxSettings {
    fn default() -> Self {
        Self {
            episode_steps: DEFAULT_EPISODE_STEPS,
            contact: Contact::default(),
            hidden_neuron_genes: false,
        }
    }
}

/// What describes a behaviour, for novelty search and for the quality-diversity archive. Every
/// coordinate is in `[0, 1]` (positions as fractions of the maze's size).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Descriptor {
    /// Where the robot ends in the first maze (Kheperax's, and Lehman & Stanley's): 2-D.
    FinalPosition,
    /// Where it is at `samples` evenly spaced times of each episode, in every maze
    /// (novelty's default): 2 × samples × mazes dimensions.
    Positions {
        /// Positions per episode.
        samples: usize,
    },
    /// The share of control steps with a wall near (some IR sensor at least
    /// [`crate::model::sim::NEAR_WALL_IR_NORM`]) and the share with the emitter heard, over
    /// every episode: 2-D (the homing task only).
    WallsAndSignal,
}

impl Descriptor {
    /// Its name in files and menus.
    pub fn name(self) -> &'static str {
        match self {
            Self::FinalPosition => "final_position",
            Self::Positions { .. } => "positions",
            Self::WallsAndSignal => "walls_and_signal",
        }
    }

    /// Its dimensions for `mazes` mazes.
    pub fn dims(self, mazes: usize) -> usize {
        match self {
            Self::FinalPosition | Self::WallsAndSignal => 2,
            Self::Positions { samples } => 2 * samples * mazes,
        }
    }

    /// Where in the first maze (of `size_m`, metres in its frame) a descriptor places the
    /// robot, when its first two coordinates are a position there ([`Self::plane`]); `None`
    /// for the others.
    pub fn position_m(self, descriptor: &[f64], size_m: [f64; 2]) -> Option<[f64; 2]> {
        match (self.plane(), descriptor) {
            (DescriptorPlane::MazePosition, [x, y, ..]) => {
                Some(descriptor_position_m([*x, *y], size_m))
            }
            _ => None,
        }
    }

    /// The names of its first two dimensions, for a plot's axes.
    pub fn axis_labels(self) -> [&'static str; 2] {
        match (self, self.plane()) {
            (_, DescriptorPlane::Shares { x, y }) => [x, y],
            (Self::Positions { .. }, _) => {
                ["x at the first sample time", "y at the first sample time"]
            }
            _ => [
                "final x (share of the arena)",
                "final y (share of the arena)",
            ],
        }
    }
}

/// What a descriptor's first two coordinates are: the plane an archive over it is drawn on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DescriptorPlane {
    /// A position in the first evolution maze, as fractions of its arena
    /// ([`descriptor_position_m`] gives the point in metres): the
    /// archive lies on the maze's picture.
    MazePosition,
    /// Two shares of the episode's control steps, each in `[0, 1]`.
    Shares {
        /// What the first coordinate counts.
        x: &'static str,
        /// What the second counts.
        y: &'static str,
    },
}

impl Descriptor {
    /// What its first two coordinates are: the final position; the first maze's position at
    /// the first sampled time (`positions`, the final position when it samples once); the
    /// shares of steps near a wall and heard. A descriptor of more than two dimensions
    /// ([`Self::dims`]) shows on this plane only as a projection.
    pub fn plane(self) -> DescriptorPlane {
        match self {
            Self::FinalPosition | Self::Positions { .. } => DescriptorPlane::MazePosition,
            Self::WallsAndSignal => DescriptorPlane::Shares {
                x: "share of steps near a wall",
                y: "share of steps the emitter is heard",
            },
        }
    }
}

/// A position's descriptor coordinates: the point of the maze frame as fractions of the
/// arena's size (`arena_m`), so that `[0, 1]²` is the arena. Both tasks' positions are in the
/// maze frame (Kheperax's episodes are brought there by
/// [`crate::model::kheperax::KheperaxWorld::to_maze_m`], which
/// undoes a maze's `frame_origin_m`), so this is the one mapping of both.
pub fn position_descriptor(p_m: [f64; 2], arena_m: [f64; 2]) -> [f64; 2] {
    [
        p_m[0] / arena_m[0].max(f64::MIN_POSITIVE),
        p_m[1] / arena_m[1].max(f64::MIN_POSITIVE),
    ]
}

/// The point of the maze frame, metres, that a position's descriptor coordinates `d` stand
/// for in an arena of `arena_m`: the inverse of [`position_descriptor`] (what draws an
/// archive over the maze it was evolved in).
pub fn descriptor_position_m(d: [f64; 2], arena_m: [f64; 2]) -> [f64; 2] {
    [
        d[0] * arena_m[0].max(f64::MIN_POSITIVE),
        d[1] * arena_m[1].max(f64::MIN_POSITIVE),
    ]
}
