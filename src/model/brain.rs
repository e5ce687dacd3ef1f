//! A controller's network of either kind — the paper's feed-forward one or the recurrent one — as every consumer holds and drives it: decoding a genome of its kind, its hidden neurons and weights for drawing, and a controller that carries the recurrent state through an episode.

use serde::{Deserialize, Serialize};

use super::ann::{MAX_HIDDEN, NUM_INPUTS, NUM_OUTPUTS, NUM_REAL_GENES, Network};
use super::recurrent::{HiddenState, NUM_RECURRENT_REAL_GENES, RecurrentNetwork};
use super::sim::{Controller, Observation, WheelSpeeds};

/// Which kind of network a genome encodes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum NetworkKind {
    /// The paper's: inputs → switchable hidden neurons → outputs.
    #[default]
    FeedForward,
    /// Elman-style: the hidden neurons also see their own and each other's last outputs.
    Recurrent,
}

impl NetworkKind {
    /// Real genes of a genome of this kind.
    pub fn num_reals(self) -> usize {
        match self {
            Self::FeedForward => NUM_REAL_GENES,
            Self::Recurrent => NUM_RECURRENT_REAL_GENES,
        }
    }

    /// Its name in files and reports.
    pub fn name(self) -> &'static str {
        match self {
            Self::FeedForward => "feedforward",
            Self::Recurrent => "recurrent",
        }
    }

    /// Whether it is the paper's.
    pub fn is_feed_forward(&self) -> bool {
        *self == Self::FeedForward
    }

    /// The real genes of the same controller as a genome of kind `into`: a feed-forward
    /// genome becomes a recurrent one with zero recurrent weights (the recurrent layout
    /// extends the feed-forward one, so it drives exactly as before), which lets a curriculum
    /// start recurrent runs from a feed-forward front. The other way, only a recurrent genome
    /// whose recurrent weights are all zero converts (anything else would drop its memory).
    ///
    /// # Errors
    /// When `reals` does not fit this kind's layout, or when memory would be dropped.
    pub fn convert_reals(self, reals: &[f64], into: Self) -> Result<Vec<f64>, String> {
        if reals.len() != self.num_reals() {
            return Err(format!(
                "a {} genome has {} real genes, not {}",
                self.name(),
                self.num_reals(),
                reals.len()
            ));
        }
        match (self, into) {
            (Self::FeedForward, Self::FeedForward) | (Self::Recurrent, Self::Recurrent) => {
                Ok(reals.to_vec())
            }
            (Self::FeedForward, Self::Recurrent) => {
                let mut out = reals.to_vec();
                out.resize(NUM_RECURRENT_REAL_GENES, 0.0);
                Ok(out)
            }
            (Self::Recurrent, Self::FeedForward) => {
                if reals[NUM_REAL_GENES..].iter().any(|&w| w != 0.0) {
                    return Err(
                        "a recurrent genome with memory (non-zero recurrent weights) cannot \
                         become a feed-forward one"
                            .to_owned(),
                    );
                }
                Ok(reals[..NUM_REAL_GENES].to_vec())
            }
        }
    }
}

/// A genome that does not fit its kind's layout.
#[derive(Debug, thiserror::Error, PartialEq, Eq)]
#[error(
    "a {} controller genome needs {expected} real genes and {MAX_HIDDEN} bits, got {reals} and {bits}",
    kind.name()
)]
pub struct BrainShapeError {
    /// The kind asked for.
    pub kind: NetworkKind,
    /// Real genes it needs.
    pub expected: usize,
    /// Real genes given.
    pub reals: usize,
    /// Bits given.
    pub bits: usize,
}

/// A decoded network of either kind.
#[derive(Clone, Debug, PartialEq)]
#[allow(clippy::large_enum_variant)] // a few per controller, copied per episode: no box to allocate
pub enum Brain {
    /// The paper's feed-forward network.
    FeedForward(Network),
    /// The recurrent network.
    Recurrent(RecurrentNetwork),
}

impl Brain {
    /// Decodes a genome of `kind`.
    ///
    /// # Errors
    /// When the genome does not fit the kind's layout.
    pub fn from_genome(
        kind: NetworkKind,
        reals: &[f64],
        bits: &[bool],
    ) -> Result<Self, BrainShapeError> {
        let shape = || BrainShapeError {
            kind,
            expected: kind.num_reals(),
            reals: reals.len(),
            bits: bits.len(),
        };
        match kind {
            NetworkKind::FeedForward => Network::from_genome(reals, bits)
                .map(Self::FeedForward)
                .map_err(|_| shape()),
            NetworkKind::Recurrent => RecurrentNetwork::from_genome(reals, bits)
                .map(Self::Recurrent)
                .ok_or_else(shape),
        }
    }

    /// Its kind.
    pub fn kind(&self) -> NetworkKind {
        match self {
            Self::FeedForward(_) => NetworkKind::FeedForward,
            Self::Recurrent(_) => NetworkKind::Recurrent,
        }
    }

    /// Switched-on hidden neurons (F2).
    pub fn active_hidden(&self) -> usize {
        match self {
            Self::FeedForward(n) => n.active_hidden(),
            Self::Recurrent(n) => n.active_hidden(),
        }
    }

    /// Whether hidden neuron `h` is switched on.
    pub fn is_active(&self, h: usize) -> bool {
        match self {
            Self::FeedForward(n) => n.is_active(h),
            Self::Recurrent(n) => n.is_active(h),
        }
    }

    /// Input → hidden weight.
    pub fn weight_in(&self, hidden: usize, input: usize) -> f64 {
        match self {
            Self::FeedForward(n) => n.weight_in(hidden, input),
            Self::Recurrent(n) => n.weight_in(hidden, input),
        }
    }

    /// Hidden → output weight.
    pub fn weight_out(&self, output: usize, hidden: usize) -> f64 {
        match self {
            Self::FeedForward(n) => n.weight_out(output, hidden),
            Self::Recurrent(n) => n.weight_out(output, hidden),
        }
    }

    /// The recurrent weight into `to` from `from` (`None` for a feed-forward network).
    pub fn weight_recurrent(&self, to: usize, from: usize) -> Option<f64> {
        match self {
            Self::FeedForward(_) => None,
            Self::Recurrent(n) => Some(n.weight_recurrent(to, from)),
        }
    }

    /// A controller that drives the robot with it, its state fresh (as at an episode's start).
    pub fn controller(&self, limit_rad_per_s: f64) -> BrainController {
        BrainController {
            brain: self.clone(),
            state: HiddenState::zeros(),
            limit_rad_per_s,
        }
    }
}

/// A network driving the robot: outputs o ∈ [0, 1] become wheel speeds (2·o − 1)·limit; a
/// recurrent network's hidden state is carried from step to step.
#[derive(Clone, Debug)]
pub struct BrainController {
    brain: Brain,
    state: HiddenState,
    limit_rad_per_s: f64,
}

impl BrainController {
    /// One step of the network: this step's hidden outputs and the two outputs in [0, 1].
    pub fn think(&mut self, inputs: &[f64; NUM_INPUTS]) -> (HiddenState, [f64; NUM_OUTPUTS]) {
        match &self.brain {
            Brain::FeedForward(n) => {
                let (hidden, out) = n.forward_full(inputs);
                (hidden, out)
            }
            Brain::Recurrent(n) => {
                let out = n.step(inputs, &mut self.state);
                (self.state, out)
            }
        }
    }

    /// The network.
    pub fn brain(&self) -> &Brain {
        &self.brain
    }
}

impl Controller for BrainController {
    fn wheel_speeds(&mut self, observation: &Observation) -> WheelSpeeds {
        let [l, r] = match &self.brain {
            // The feed-forward path as the paper's controller computes it, bit for bit.
            Brain::FeedForward(n) => n.forward(&observation.network_inputs()),
            Brain::Recurrent(n) => n.step(&observation.network_inputs(), &mut self.state),
        };
        WheelSpeeds {
            left_rad_per_s: (2.0 * l - 1.0) * self.limit_rad_per_s,
            right_rad_per_s: (2.0 * r - 1.0) * self.limit_rad_per_s,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn genome(kind: NetworkKind) -> (Vec<f64>, Vec<bool>) {
        let reals = (0..kind.num_reals())
            .map(|k| ((k * 7) % 11) as f64 / 5.0 - 1.0)
            .collect();
        (reals, (0..MAX_HIDDEN).map(|h| h % 3 != 0).collect())
    }

    #[test]
    fn a_recurrent_network_with_zero_recurrent_weights_is_the_feed_forward_one() {
        let (mut reals, bits) = genome(NetworkKind::FeedForward);
        let ff = Brain::from_genome(NetworkKind::FeedForward, &reals, &bits).expect("ff");
        reals.extend(std::iter::repeat_n(0.0, MAX_HIDDEN * MAX_HIDDEN));
        let rec = Brain::from_genome(NetworkKind::Recurrent, &reals, &bits).expect("rec");
        assert_eq!(ff.active_hidden(), rec.active_hidden());
        let (mut a, mut b) = (ff.controller(10.0), rec.controller(10.0));
        for step in 0..5 {
            let inputs = [0.1 * f64::from(step); NUM_INPUTS];
            assert_eq!(a.think(&inputs).1, b.think(&inputs).1, "step {step}");
        }
    }

    #[test]
    fn a_feed_forward_genome_converts_to_the_same_recurrent_controller_and_back() {
        let (reals, bits) = genome(NetworkKind::FeedForward);
        let lifted = NetworkKind::FeedForward
            .convert_reals(&reals, NetworkKind::Recurrent)
            .expect("lift");
        assert_eq!(lifted.len(), NetworkKind::Recurrent.num_reals());
        let ff = Brain::from_genome(NetworkKind::FeedForward, &reals, &bits).expect("ff");
        let rec = Brain::from_genome(NetworkKind::Recurrent, &lifted, &bits).expect("rec");
        let (mut a, mut b) = (ff.controller(10.0), rec.controller(10.0));
        for step in 0..5 {
            let inputs = [0.2 * f64::from(step) - 0.3; NUM_INPUTS];
            assert_eq!(a.think(&inputs).1, b.think(&inputs).1, "step {step}");
        }
        assert_eq!(
            NetworkKind::Recurrent.convert_reals(&lifted, NetworkKind::FeedForward),
            Ok(reals.clone())
        );
        // Memory is never dropped silently, and a genome of the wrong length is refused.
        let (with_memory, _) = genome(NetworkKind::Recurrent);
        let e = NetworkKind::Recurrent
            .convert_reals(&with_memory, NetworkKind::FeedForward)
            .expect_err("memory");
        assert!(e.contains("memory"), "{e}");
        assert!(
            NetworkKind::Recurrent
                .convert_reals(&reals, NetworkKind::FeedForward)
                .is_err()
        );
    }

    #[test]
    fn recurrent_state_changes_what_the_same_inputs_give() {
        let (reals, bits) = genome(NetworkKind::Recurrent);
        let rec = Brain::from_genome(NetworkKind::Recurrent, &reals, &bits).expect("rec");
        let mut c = rec.controller(10.0);
        let inputs = [0.3; NUM_INPUTS];
        let first = c.think(&inputs).1;
        let second = c.think(&inputs).1;
        assert_ne!(
            first, second,
            "memory: the second step sees the first's hidden outputs"
        );
        let mut fresh = rec.controller(10.0);
        assert_eq!(
            fresh.think(&inputs).1,
            first,
            "a fresh controller starts from zero"
        );
        // Switched-off neurons take no part, through the recurrent links either.
        let (hidden, _) = c.think(&inputs);
        for h in 0..MAX_HIDDEN {
            if !rec.is_active(h) {
                assert_eq!(hidden[h], 0.0);
            }
        }
        assert!(Brain::from_genome(NetworkKind::Recurrent, &reals[1..], &bits).is_err());
    }
}
