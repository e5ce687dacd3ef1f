//! A controller file's records: its format, its network kind, its provenance (the domain records of which controller, where from, what score) and its genes.

use serde::{Deserialize, Serialize};

use crate::experiment::records::{ControllerKey, Origin, Score, ValidationScore};
use crate::model::brain::NetworkKind;

/// The `format` tag of controller files (format 1, read by [`super::legacy`], spelled its
/// score `fitness_f1` and `hidden` and its origin as one `+`-joined string).
pub const CONTROLLER_FORMAT: &str = "rf-homing-controller/2";

/// Where a saved controller came from and what it scored, as the file holds it: the domain
/// records themselves.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Provenance {
    /// Its run and id.
    pub controller: ControllerKey,
    /// The generation whose front it was taken from.
    pub generation: usize,
    /// Its run's seed.
    pub run_seed: u64,
    /// Its objectives as evolved.
    pub score: Score,
    /// The algorithm and mazes it was evolved by and in.
    pub origin: Origin,
    /// How it did on the validation mazes that chose its run's front.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub validation: Option<ValidationScore>,
}

/// A controller file's schema.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerFile {
    /// [`CONTROLLER_FORMAT`].
    pub format: String,
    /// The kind of network (absent: the paper's feed-forward one).
    #[serde(default, skip_serializing_if = "NetworkKind::is_feed_forward")]
    pub network: NetworkKind,
    /// The genome ends with direct input → output links (`model::recurrent`'s module doc).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub direct_links: bool,
    /// Which controller, where it came from, what it scored.
    pub provenance: Provenance,
    /// Real genes, in `model::ann`'s layout (extended by `model::recurrent`'s).
    pub weights: Vec<f64>,
    /// Hidden-neuron switches.
    pub hidden_on: Vec<bool>,
}
