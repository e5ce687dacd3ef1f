//! A controller's network of any kind — the paper's feed-forward one, the Elman recurrent one or the continuous-time one (CTRNN) — as every consumer holds and drives it: decoding a genome of its kind, its hidden neurons and weights for drawing, and a controller that carries the recurrent state through an episode.

use serde::{Deserialize, Serialize};

use super::ann::{MAX_HIDDEN, NUM_INPUTS, NUM_OUTPUTS, NUM_REAL_GENES, Network};
use super::recurrent::{
    HiddenState, NUM_CTRNN_REAL_GENES, NUM_DIRECT_REAL_GENES, NUM_RECURRENT_REAL_GENES,
    RecurrentNetwork, TIME_CONSTANT_GENE_RANGE, time_constant_steps,
};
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
    /// Continuous-time (CTRNN): the Elman network's links, and each hidden neuron's evolved
    /// time constant (`model::recurrent`'s module doc).
    Ctrnn,
    /// Kheperax's policy (`model::kheperax::policy`): its robot's 5 inputs, 8 ReLU hidden
    /// neurons (with or without on/off genes), 2 tanh outputs; it drives Kheperax's robot only.
    #[serde(rename = "kheperax-mlp")]
    KheperaxMlp,
}

impl NetworkKind {
    /// Real genes of a genome of this kind.
    pub fn num_reals(self) -> usize {
        match self {
            Self::FeedForward => NUM_REAL_GENES,
            Self::Recurrent => NUM_RECURRENT_REAL_GENES,
            Self::Ctrnn => NUM_CTRNN_REAL_GENES,
            Self::KheperaxMlp => crate::model::kheperax::NUM_PARAMS,
        }
    }

    /// Whether its genomes may end with direct input → output links (`model::recurrent`'s
    /// module doc): the recurrent kinds.
    pub fn supports_direct_links(self) -> bool {
        matches!(self, Self::Recurrent | Self::Ctrnn)
    }

    /// Whether it drives Kheperax's robot (else the homing task's Khepera).
    pub fn is_kheperax(self) -> bool {
        self == Self::KheperaxMlp
    }

    /// Real genes of a genome of this kind, with or without direct links.
    pub fn num_reals_with(self, direct_links: bool) -> usize {
        self.num_reals()
            + if direct_links {
                NUM_DIRECT_REAL_GENES
            } else {
                0
            }
    }

    /// Whether `reals` genes make a genome of this kind with direct links (`Some(true)`),
    /// without (`Some(false)`), or neither.
    pub fn direct_links_for_len(self, reals: usize) -> Option<bool> {
        if reals == self.num_reals() {
            Some(false)
        } else if self.supports_direct_links() && reals == self.num_reals_with(true) {
            Some(true)
        } else {
            None
        }
    }

    /// Its name in files and reports.
    pub fn name(self) -> &'static str {
        match self {
            Self::FeedForward => "feedforward",
            Self::Recurrent => "recurrent",
            Self::Ctrnn => "ctrnn",
            Self::KheperaxMlp => "kheperax-mlp",
        }
    }

    /// Whether it is the paper's.
    pub fn is_feed_forward(&self) -> bool {
        *self == Self::FeedForward
    }

    /// The real genes of the same controller as a genome of kind `into`. Each layout extends
    /// the one before (feed-forward ⊂ Elman ⊂ CTRNN), so a genome is lifted by appending
    /// genes that change nothing — zero recurrent weights, time constants of one step — and
    /// drives exactly as before: a curriculum can start recurrent runs from a feed-forward
    /// front. The other way, only genes that change nothing may be dropped (anything else
    /// would drop memory). Direct links (`into_direct`) are kept, added as zero weights, or
    /// dropped when every one is zero.
    ///
    /// # Errors
    /// When `reals` does not fit this kind's layout (with or without direct links), when
    /// memory or non-zero direct links would be dropped, or when `into` has no direct links
    /// to give.
    pub fn convert_reals(
        self,
        reals: &[f64],
        into: Self,
        into_direct: bool,
    ) -> Result<Vec<f64>, ConvertError> {
        if self.is_kheperax() != into.is_kheperax() {
            return Err(ConvertError::OtherRobot { from: self, into });
        }
        let Some(direct) = self.direct_links_for_len(reals.len()) else {
            return Err(ConvertError::Length {
                kind: self,
                reals: reals.len(),
            });
        };
        let (core, tail) = reals.split_at(self.num_reals());
        if into_direct && !into.supports_direct_links() {
            return Err(ConvertError::NoDirectLinks(into));
        }
        if direct && !into_direct && tail.iter().any(|&w| w != 0.0) {
            return Err(ConvertError::DirectLinksDropped(self));
        }
        let mut out = self.convert_core(core, into)?;
        if into_direct {
            if direct {
                out.extend_from_slice(tail);
            } else {
                out.resize(out.len() + NUM_DIRECT_REAL_GENES, 0.0);
            }
        }
        Ok(out)
    }

    /// [`NetworkKind::convert_reals`] of the genes before any direct links (`reals` holds
    /// exactly this kind's: `convert_reals` checked the length and split them off).
    fn convert_core(self, reals: &[f64], into: Self) -> Result<Vec<f64>, ConvertError> {
        debug_assert_eq!(reals.len(), self.num_reals());
        if self == into {
            return Ok(reals.to_vec());
        }
        if into.num_reals() >= self.num_reals() {
            let mut out = reals.to_vec();
            out.resize(NUM_REAL_GENES.max(out.len()), 0.0);
            out.resize(NUM_RECURRENT_REAL_GENES.max(out.len()), 0.0);
            out.resize(
                NUM_CTRNN_REAL_GENES.max(out.len()),
                TIME_CONSTANT_GENE_RANGE.0,
            );
            out.truncate(into.num_reals());
            return Ok(out);
        }
        let end = into.num_reals();
        let dropped_weights_are_zero = reals
            [end.min(NUM_RECURRENT_REAL_GENES)..NUM_RECURRENT_REAL_GENES.min(reals.len())]
            .iter()
            .all(|&w| w == 0.0);
        let dropped_times_are_one_step = reals[NUM_RECURRENT_REAL_GENES.min(reals.len())..]
            .iter()
            .all(|&g| time_constant_steps(g) == 1.0);
        if !dropped_weights_are_zero {
            return Err(ConvertError::MemoryDropped {
                from: self,
                into,
                what: "non-zero recurrent weights",
            });
        }
        if !dropped_times_are_one_step {
            return Err(ConvertError::MemoryDropped {
                from: self,
                into,
                what: "time constants of more than one step",
            });
        }
        Ok(reals[..end].to_vec())
    }
}

/// A genome that cannot become one of another kind ([`NetworkKind::convert_reals`]).
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum ConvertError {
    /// It does not fit its own kind's layout.
    #[error("a {} genome has {} real genes{}, not {reals}", kind.name(), kind.num_reals(), if kind.supports_direct_links() { format!(" ({} with direct links)", kind.num_reals_with(true)) } else { String::new() })]
    Length {
        /// Its kind.
        kind: NetworkKind,
        /// Its real genes.
        reals: usize,
    },
    /// Direct links asked of a kind that has none.
    #[error("a {} network has no direct links", .0.name())]
    NoDirectLinks(NetworkKind),
    /// Non-zero direct links that the target would drop.
    #[error("a {} genome with (non-zero) direct links cannot become one without (controller.direct_links = false)", .0.name())]
    DirectLinksDropped(NetworkKind),
    /// A network of one robot cannot drive the other.
    #[error("a {} genome cannot become a {} one: they drive different robots", from.name(), into.name())]
    OtherRobot {
        /// Its kind.
        from: NetworkKind,
        /// The kind asked for.
        into: NetworkKind,
    },
    /// Memory that the target kind would drop.
    #[error("a {} genome with memory ({what}) cannot become a {} one", from.name(), into.name())]
    MemoryDropped {
        /// Its kind.
        from: NetworkKind,
        /// The kind asked for.
        into: NetworkKind,
        /// What would be lost.
        what: &'static str,
    },
}

/// A genome that does not fit its kind's layout.
#[derive(Debug, thiserror::Error, PartialEq, Eq)]
#[error(
    "a {} controller genome needs {expected} real genes{} and {MAX_HIDDEN} bits, got {reals} and {bits}",
    kind.name(),
    or_with_direct_links.map_or_else(String::new, |n| format!(" (or {n} with direct links)"))
)]
pub struct BrainShapeError {
    /// The kind asked for.
    pub kind: NetworkKind,
    /// Real genes it needs.
    pub expected: usize,
    /// The other length it would take: the kind's with direct links, where either is
    /// accepted.
    pub or_with_direct_links: Option<usize>,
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
    /// The continuous-time recurrent network.
    Ctrnn(RecurrentNetwork),
    /// Kheperax's policy.
    KheperaxMlp(crate::model::kheperax::Mlp),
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
            or_with_direct_links: kind
                .supports_direct_links()
                .then(|| kind.num_reals_with(true)),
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
            NetworkKind::Ctrnn => RecurrentNetwork::from_ctrnn_genome(reals, bits)
                .map(Self::Ctrnn)
                .ok_or_else(shape),
            NetworkKind::KheperaxMlp => crate::model::kheperax::Mlp::from_params(reals, bits)
                .map(Self::KheperaxMlp)
                .ok_or_else(shape),
        }
    }

    /// Kheperax's policy, if it is one.
    pub fn kheperax(&self) -> Option<&crate::model::kheperax::Mlp> {
        match self {
            Self::KheperaxMlp(m) => Some(m),
            _ => None,
        }
    }

    /// Its kind.
    pub fn kind(&self) -> NetworkKind {
        match self {
            Self::FeedForward(_) => NetworkKind::FeedForward,
            Self::Recurrent(_) => NetworkKind::Recurrent,
            Self::Ctrnn(_) => NetworkKind::Ctrnn,
            Self::KheperaxMlp(_) => NetworkKind::KheperaxMlp,
        }
    }

    /// Switched-on hidden neurons (F2).
    pub fn active_hidden(&self) -> usize {
        match self {
            Self::FeedForward(n) => n.active_hidden(),
            Self::Recurrent(n) | Self::Ctrnn(n) => n.active_hidden(),
            Self::KheperaxMlp(m) => m.active_hidden(),
        }
    }

    /// Whether hidden neuron `h` is switched on.
    pub fn is_active(&self, h: usize) -> bool {
        match self {
            Self::FeedForward(n) => n.is_active(h),
            Self::Recurrent(n) | Self::Ctrnn(n) => n.is_active(h),
            Self::KheperaxMlp(m) => m.is_active(h),
        }
    }

    /// Input → hidden weight.
    pub fn weight_in(&self, hidden: usize, input: usize) -> f64 {
        match self {
            Self::FeedForward(n) => n.weight_in(hidden, input),
            Self::Recurrent(n) | Self::Ctrnn(n) => n.weight_in(hidden, input),
            Self::KheperaxMlp(m) => m.weight_in(hidden, input),
        }
    }

    /// Hidden → output weight.
    pub fn weight_out(&self, output: usize, hidden: usize) -> f64 {
        match self {
            Self::FeedForward(n) => n.weight_out(output, hidden),
            Self::Recurrent(n) | Self::Ctrnn(n) => n.weight_out(output, hidden),
            Self::KheperaxMlp(m) => m.weight_out(output, hidden),
        }
    }

    /// Whether it has direct input → output links.
    pub fn has_direct_links(&self) -> bool {
        match self {
            Self::FeedForward(_) | Self::KheperaxMlp(_) => false,
            Self::Recurrent(n) | Self::Ctrnn(n) => n.has_direct_links(),
        }
    }

    /// The direct weight into `output` from `input` (`None` without direct links).
    pub fn weight_direct(&self, output: usize, input: usize) -> Option<f64> {
        match self {
            Self::FeedForward(_) | Self::KheperaxMlp(_) => None,
            Self::Recurrent(n) | Self::Ctrnn(n) => n.weight_direct(output, input),
        }
    }

    /// The real genes of a genome of its shape: its kind's, with its direct links.
    pub fn num_reals(&self) -> usize {
        self.kind().num_reals_with(self.has_direct_links())
    }

    /// The recurrent weight into `to` from `from` (`None` for a feed-forward network).
    pub fn weight_recurrent(&self, to: usize, from: usize) -> Option<f64> {
        match self {
            Self::FeedForward(_) | Self::KheperaxMlp(_) => None,
            Self::Recurrent(n) | Self::Ctrnn(n) => Some(n.weight_recurrent(to, from)),
        }
    }

    /// Hidden neuron `h`'s time constant, control steps (`None` but for a CTRNN).
    pub fn time_constant_steps(&self, h: usize) -> Option<f64> {
        match self {
            Self::Ctrnn(n) => Some(n.time_constant_steps(h)),
            Self::FeedForward(_) | Self::Recurrent(_) | Self::KheperaxMlp(_) => None,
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

/// The output that stops a wheel ((2·o − 1)·limit = 0).
const REST_OUTPUT: f64 = 0.5;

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
            Brain::Recurrent(n) | Brain::Ctrnn(n) => {
                let out = n.step(inputs, &mut self.state);
                (self.state, out)
            }
            // Kheperax's policy takes its own robot's five inputs, not these nine: it rests.
            Brain::KheperaxMlp(_) => (self.state, [REST_OUTPUT; NUM_OUTPUTS]),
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
            Brain::Recurrent(n) | Brain::Ctrnn(n) => {
                n.step(&observation.network_inputs(), &mut self.state)
            }
            // Never asked: every front-end refuses to drive the Khepera with Kheperax's policy
            // (`NetworkKind::is_kheperax`); should one, the robot stays where it is.
            Brain::KheperaxMlp(_) => [REST_OUTPUT; NUM_OUTPUTS],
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
        genome_with(kind, false)
    }

    /// A genome of `kind` (with direct links or not) whose genes all differ from their
    /// neighbours, and every third hidden neuron switched off.
    pub(super) fn genome_with(kind: NetworkKind, direct: bool) -> (Vec<f64>, Vec<bool>) {
        let reals = (0..kind.num_reals_with(direct))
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
            .convert_reals(&reals, NetworkKind::Recurrent, false)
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
            NetworkKind::Recurrent.convert_reals(&lifted, NetworkKind::FeedForward, false),
            Ok(reals.clone())
        );
        // Memory is never dropped silently, and a genome of the wrong length is refused.
        let (with_memory, _) = genome(NetworkKind::Recurrent);
        let e = NetworkKind::Recurrent
            .convert_reals(&with_memory, NetworkKind::FeedForward, false)
            .expect_err("memory");
        assert!(e.to_string().contains("memory"), "{e}");
        assert!(
            NetworkKind::Recurrent
                .convert_reals(&reals, NetworkKind::FeedForward, false)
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

    #[test]
    fn a_ctrnn_of_one_step_time_constants_is_the_elman_network_and_slow_neurons_remember() {
        let (reals, bits) = genome(NetworkKind::Recurrent);
        let elman = Brain::from_genome(NetworkKind::Recurrent, &reals, &bits).expect("rec");
        let lifted = NetworkKind::Recurrent
            .convert_reals(&reals, NetworkKind::Ctrnn, false)
            .expect("lift");
        assert_eq!(lifted.len(), NetworkKind::Ctrnn.num_reals());
        let fast = Brain::from_genome(NetworkKind::Ctrnn, &lifted, &bits).expect("ctrnn");
        assert_eq!(fast.kind(), NetworkKind::Ctrnn);
        assert_eq!(fast.time_constant_steps(0), Some(1.0));
        assert_eq!(elman.time_constant_steps(0), None);
        let (mut a, mut b) = (elman.controller(10.0), fast.controller(10.0));
        for step in 0..6 {
            let inputs = [0.15 * f64::from(step) - 0.2; NUM_INPUTS];
            assert_eq!(a.think(&inputs), b.think(&inputs), "step {step}");
        }
        // Back down only while nothing would be lost.
        assert_eq!(
            NetworkKind::Ctrnn.convert_reals(&lifted, NetworkKind::Recurrent, false),
            Ok(reals.clone())
        );
        let mut slow = lifted.clone();
        let (_, hi) = TIME_CONSTANT_GENE_RANGE;
        for g in &mut slow[NUM_RECURRENT_REAL_GENES..] {
            *g = hi;
        }
        let e = NetworkKind::Ctrnn
            .convert_reals(&slow, NetworkKind::Recurrent, false)
            .expect_err("memory");
        assert!(e.to_string().contains("time constants"), "{e}");

        // A neuron of τ steps moves 1/τ of the way to its Elman value each step: from rest,
        // h₁ = σ(a)/τ for a network whose recurrent weights are zero.
        let mut no_links = slow.clone();
        for w in &mut no_links[NUM_REAL_GENES..NUM_RECURRENT_REAL_GENES] {
            *w = 0.0;
        }
        let net = Brain::from_genome(NetworkKind::Ctrnn, &no_links, &bits).expect("ctrnn");
        let tau = net.time_constant_steps(1).expect("τ");
        assert!((tau - crate::model::recurrent::MAX_TIME_CONSTANT_STEPS).abs() < 1e-9);
        let ff = Brain::from_genome(NetworkKind::FeedForward, &no_links[..NUM_REAL_GENES], &bits)
            .expect("ff");
        let inputs = [0.4; NUM_INPUTS];
        let (instant, _) = ff.controller(10.0).think(&inputs);
        let mut c = net.controller(10.0);
        let (h1, _) = c.think(&inputs);
        let (h2, _) = c.think(&inputs);
        for h in (0..MAX_HIDDEN).filter(|&h| net.is_active(h)) {
            assert!((h1[h] - instant[h] / tau).abs() < 1e-12, "neuron {h}");
            assert!(h2[h] > h1[h] && h2[h] < instant[h], "still on its way");
        }
        // The gene's range maps onto 1 … MAX steps, log-uniformly.
        let (lo, hi) = TIME_CONSTANT_GENE_RANGE;
        assert_eq!(time_constant_steps(lo), 1.0);
        assert_eq!(time_constant_steps(lo - 3.0), 1.0);
        assert!((time_constant_steps((lo + hi) / 2.0) - 300f64.sqrt()).abs() < 1e-9);
        assert_eq!(time_constant_steps(f64::NAN), 1.0);
    }
}

#[cfg(test)]
mod direct_link_tests {
    use super::tests::genome_with as genome;
    use super::*;

    fn outputs(brain: &Brain, steps: usize) -> Vec<[f64; NUM_OUTPUTS]> {
        let mut c = brain.controller(10.0);
        (0..steps)
            .map(|k| {
                let mut inputs = [0.0; NUM_INPUTS];
                for (i, x) in inputs.iter_mut().enumerate() {
                    *x = ((i + k) % 4) as f64 / 3.0;
                }
                c.think(&inputs).1
            })
            .collect()
    }

    #[test]
    fn zero_direct_links_are_the_network_without_them_and_others_steer_the_wheels() {
        for kind in [NetworkKind::Recurrent, NetworkKind::Ctrnn] {
            let (reals, bits) = genome(kind, false);
            let without = Brain::from_genome(kind, &reals, &bits).expect("without");
            assert!(!without.has_direct_links());
            let lifted = kind.convert_reals(&reals, kind, true).expect("lift");
            assert_eq!(lifted.len(), kind.num_reals() + NUM_DIRECT_REAL_GENES);
            let zero = Brain::from_genome(kind, &lifted, &bits).expect("zero links");
            assert!(zero.has_direct_links());
            assert_eq!(zero.num_reals(), lifted.len());
            assert_eq!(outputs(&without, 6), outputs(&zero, 6), "{}", kind.name());
            // Back without them: the zero links are dropped, the rest kept.
            assert_eq!(kind.convert_reals(&lifted, kind, false), Ok(reals.clone()));
            // Non-zero links change what the wheels do, and are never dropped silently.
            let (linked, _) = genome(kind, true);
            let with = Brain::from_genome(kind, &linked, &bits).expect("with");
            assert_eq!(
                with.weight_direct(1, 2),
                Some(linked[kind.num_reals() + NUM_INPUTS + 2])
            );
            assert_ne!(outputs(&with, 6), outputs(&without, 6));
            let e = kind
                .convert_reals(&linked, kind, false)
                .expect_err("links dropped");
            assert!(e.to_string().contains("direct links"), "{e}");
        }
        // A feed-forward network has none: refused both ways, and named in the shape error.
        let (reals, bits) = genome(NetworkKind::FeedForward, false);
        assert!(
            NetworkKind::FeedForward
                .convert_reals(&reals, NetworkKind::FeedForward, true)
                .is_err()
        );
        let longer = [reals.clone(), vec![0.0; NUM_DIRECT_REAL_GENES]].concat();
        assert!(Brain::from_genome(NetworkKind::FeedForward, &longer, &bits).is_err());
        let e = Brain::from_genome(NetworkKind::Recurrent, &reals, &bits).expect_err("short");
        assert!(
            e.to_string().contains(&format!(
                "(or {} with direct links)",
                NetworkKind::Recurrent.num_reals_with(true)
            )),
            "{e}"
        );
        // A feed-forward front lifted into a recurrent network with direct links drives as
        // before.
        let ff = Brain::from_genome(NetworkKind::FeedForward, &reals, &bits).expect("ff");
        let lifted = NetworkKind::FeedForward
            .convert_reals(&reals, NetworkKind::Ctrnn, true)
            .expect("lift");
        let ctrnn = Brain::from_genome(NetworkKind::Ctrnn, &lifted, &bits).expect("ctrnn");
        assert_eq!(outputs(&ff, 6), outputs(&ctrnn, 6));
    }
}
