//! The recurrent controllers: Elman-style hidden neurons with self and lateral connections (each hidden neuron also sees every hidden neuron's output of the last control step), and continuous-time ones (CTRNN) that also have evolved time constants; both with the feed-forward network's 15 switch bits and its layout extended.
//!
//! # Continuous-time neurons
//! A CTRNN hidden neuron follows τ_h dh/dt = −h + σ(W_in x + W_rec h + b) (the firing-rate
//! form of a continuous-time recurrent network, Beer 1995), Euler-integrated at the control
//! step: h ← h + α_h (σ(…) − h) with α_h = 1 / τ_h, τ_h in control steps. So a neuron of
//! τ = 1 step is an Elman neuron, and a slow one remembers for about τ steps — how long ago it
//! last saw a wall, say. τ_h is drawn log-uniformly from its gene: τ = `MAX_TIME_CONSTANT_STEPS`
//! ^ ((g − g_min) / (g_max − g_min)) over the genes' range (so g = 0 gives √300 ≈ 17 steps).
//!
//! # Genome layout
//! The feed-forward network's real genes in its order (`model::ann`'s module doc), then the
//! `H × H` recurrent weights row-major (row h holds the weights into hidden neuron h from each
//! hidden neuron's previous output; the diagonal is the self-connections). So a feed-forward
//! genome with zero recurrent weights is the same controller. Then the `H` switch bits: a
//! switched-off neuron takes no part, neither forward nor through the recurrent links, and F2
//! is still the number switched on.
//!
//! # Direct links
//! A recurrent or CTRNN genome may end with `O × I` more genes, row-major: direct input →
//! output weights (shortcut links past the hidden layer, as in Braitenberg's vehicles and the
//! perceptron controllers of early evolutionary robotics), so that the sensors steer the wheels
//! at once and the hidden neurons add memory and non-linearity. The genome's length says
//! whether it has them; zero direct weights are the same controller as none.

use nalgebra::{SMatrix, SVector};

use super::ann::{
    Layers, MAX_HIDDEN, NUM_INPUTS, NUM_OUTPUTS, NUM_REAL_GENES, SwitchedOn, sigmoid,
};

/// Real genes of a recurrent genome: the feed-forward ones and the recurrent weights.
pub const NUM_RECURRENT_REAL_GENES: usize = NUM_REAL_GENES + MAX_HIDDEN * MAX_HIDDEN;

/// Real genes of a CTRNN genome: the recurrent ones, then one time-constant gene per hidden
/// neuron.
pub const NUM_CTRNN_REAL_GENES: usize = NUM_RECURRENT_REAL_GENES + MAX_HIDDEN;

/// Real genes of the direct input → output links a recurrent or CTRNN genome may end with.
pub const NUM_DIRECT_REAL_GENES: usize = NUM_OUTPUTS * NUM_INPUTS;

/// The slowest time constant a CTRNN neuron may have, control steps (our choice: 300 steps,
/// 9.6 s at the 32-ms step, a sixth of the paper's 60-s episode).
pub const MAX_TIME_CONSTANT_STEPS: f64 = 300.0;

/// The range of a time-constant gene (the genes' bounds, `experiment::task::WEIGHT_LIMIT`):
/// its lower end is τ = 1 step (an Elman neuron), its upper end `MAX_TIME_CONSTANT_STEPS`.
pub const TIME_CONSTANT_GENE_RANGE: (f64, f64) = (-5.0, 5.0);

/// A neuron's time constant, control steps, from its gene (clamped to the gene's range).
pub fn time_constant_steps(gene: f64) -> f64 {
    let (lo, hi) = TIME_CONSTANT_GENE_RANGE;
    let share = ((gene - lo) / (hi - lo)).clamp(0.0, 1.0);
    if share.is_nan() {
        return 1.0;
    }
    MAX_TIME_CONSTANT_STEPS.powf(share)
}

/// The state a recurrent network carries from one control step to the next: each hidden
/// neuron's last output (0 for switched-off neurons, and at the start of an episode).
pub type HiddenState = SVector<f64, MAX_HIDDEN>;

/// A decoded recurrent network.
#[derive(Clone, Debug, PartialEq)]
pub struct RecurrentNetwork {
    /// The feed-forward network's layers.
    layers: Layers,
    w_recurrent: SMatrix<f64, MAX_HIDDEN, MAX_HIDDEN>,
    /// Direct input → output weights, when the genome has them.
    w_direct: Option<SMatrix<f64, NUM_OUTPUTS, NUM_INPUTS>>,
    /// The switched-on neurons.
    active: SwitchedOn,
    /// Each neuron's α = 1/τ (1 for every neuron of an Elman network).
    rate: SVector<f64, MAX_HIDDEN>,
}

impl RecurrentNetwork {
    /// Decodes an Elman genome laid out as the module doc says, with or without direct links
    /// (its length says which); `None` for another shape.
    pub fn from_genome(reals: &[f64], bits: &[bool]) -> Option<Self> {
        let (core, direct) = split_direct(reals, NUM_RECURRENT_REAL_GENES)?;
        let mut net = Self::decode(core, bits)?;
        net.w_direct = direct;
        Some(net)
    }

    /// Decodes a CTRNN genome (the Elman layout, then the time-constant genes, then the
    /// direct links if it has them); `None` for another shape.
    pub fn from_ctrnn_genome(reals: &[f64], bits: &[bool]) -> Option<Self> {
        let (core, direct) = split_direct(reals, NUM_CTRNN_REAL_GENES)?;
        let mut net = Self::decode(&core[..NUM_RECURRENT_REAL_GENES], bits)?;
        net.rate = SVector::<f64, MAX_HIDDEN>::from_iterator(
            core[NUM_RECURRENT_REAL_GENES..]
                .iter()
                .map(|&g| time_constant_steps(g).recip()),
        );
        net.w_direct = direct;
        Some(net)
    }

    fn decode(reals: &[f64], bits: &[bool]) -> Option<Self> {
        if reals.len() != NUM_RECURRENT_REAL_GENES || bits.len() != MAX_HIDDEN {
            return None;
        }
        // The feed-forward layout first, then the recurrent weights.
        let (layers, recurrent) = Layers::decode(reals);
        let w_recurrent = SMatrix::<f64, MAX_HIDDEN, MAX_HIDDEN>::from_row_slice(recurrent);
        Some(Self {
            layers,
            w_recurrent,
            w_direct: None,
            active: SwitchedOn::from_bits(bits),
            rate: SVector::<f64, MAX_HIDDEN>::repeat(1.0),
        })
    }

    /// The number of switched-on hidden neurons (F2).
    pub fn active_hidden(&self) -> usize {
        self.active.len()
    }

    /// Whether hidden neuron `h` is switched on.
    pub fn is_active(&self, h: usize) -> bool {
        self.active.contains(h)
    }

    /// One control step: the hidden outputs from the inputs and the last step's hidden outputs
    /// (`state`, which becomes this step's), and the two outputs in [0, 1]. A neuron of
    /// α = 1 (every Elman neuron) takes its new value outright; a slower one moves the share α
    /// of the way towards it. `state` is what the last step left (zeros at an episode's
    /// start): a switched-off neuron's entry is 0.
    ///
    /// The same arithmetic, bit for bit, as nalgebra's `σ(W_in·x + W_rec·h + b)`, the
    /// blend, the mask, then `σ(W_out·h + W_direct·x + b_out)` (kept as the test's
    /// reference): nalgebra sums each row's products from the first column on, and so do these
    /// loops, over the switched-on neurons only. A switched-off neuron's state is exactly 0, so
    /// its products are ±0 and leave out no bit of a sum but the sign of an all-zero one, which
    /// σ does not see (`Network::forward_full` says the same of the feed-forward network).
    pub fn step(&self, inputs: &[f64; NUM_INPUTS], state: &mut HiddenState) -> [f64; NUM_OUTPUTS] {
        let active = self.active.as_slice();
        let mut target = [0.0; MAX_HIDDEN];
        for &h in active {
            let h = usize::from(h);
            let mut feed = self.layers.w_hidden[(h, 0)] * inputs[0];
            for (j, x) in inputs.iter().enumerate().skip(1) {
                feed += self.layers.w_hidden[(h, j)] * x;
            }
            let mut recurrent = None;
            for &j in active {
                let j = usize::from(j);
                let term = self.w_recurrent[(h, j)] * state[j];
                recurrent = Some(recurrent.map_or(term, |s| s + term));
            }
            target[h] = sigmoid(feed + recurrent.unwrap_or(0.0) + self.layers.b_hidden[h]);
        }
        let mut hidden = HiddenState::zeros();
        for &h in active {
            let h = usize::from(h);
            let (t, a) = (target[h], self.rate[h]);
            hidden[h] = if a == 1.0 {
                t
            } else {
                state[h] + a * (t - state[h])
            };
        }
        *state = hidden;
        let mut out = [0.0; NUM_OUTPUTS];
        for (k, o) in out.iter_mut().enumerate() {
            let mut sum = None;
            for &h in active {
                let h = usize::from(h);
                let term = self.layers.w_out[(k, h)] * hidden[h];
                sum = Some(sum.map_or(term, |s| s + term));
            }
            let mut net = sum.unwrap_or(0.0);
            if let Some(w) = &self.w_direct {
                let mut direct = w[(k, 0)] * inputs[0];
                for (j, x) in inputs.iter().enumerate().skip(1) {
                    direct += w[(k, j)] * x;
                }
                net += direct;
            }
            *o = sigmoid(net + self.layers.b_out[k]);
        }
        out
    }

    /// [`Self::step`] as nalgebra's matrix products compute it over every neuron, the
    /// reference its loops are tested against.
    #[cfg(test)]
    fn step_by_matrices(
        &self,
        inputs: &[f64; NUM_INPUTS],
        state: &mut HiddenState,
    ) -> [f64; NUM_OUTPUTS] {
        let x = SVector::<f64, NUM_INPUTS>::from_column_slice(inputs);
        let target = (self.layers.w_hidden * x + self.w_recurrent * *state + self.layers.b_hidden)
            .map(sigmoid);
        let hidden = state
            .zip_zip_map(&target, &self.rate, |h, t, a| {
                if a == 1.0 { t } else { h + a * (t - h) }
            })
            .component_mul(&self.active.mask());
        *state = hidden;
        let net_out = match &self.w_direct {
            Some(w) => self.layers.w_out * hidden + w * x + self.layers.b_out,
            None => self.layers.w_out * hidden + self.layers.b_out,
        };
        let out = net_out.map(sigmoid);
        [out[0], out[1]]
    }

    /// Input → hidden weight.
    pub fn weight_in(&self, hidden: usize, input: usize) -> f64 {
        self.layers.w_hidden[(hidden, input)]
    }

    /// Hidden → output weight.
    pub fn weight_out(&self, output: usize, hidden: usize) -> f64 {
        self.layers.w_out[(output, hidden)]
    }

    /// Hidden neuron `h`'s time constant, control steps (1 for an Elman neuron).
    pub fn time_constant_steps(&self, h: usize) -> f64 {
        self.rate.get(h).map_or(1.0, |a| a.recip())
    }

    /// Whether it has direct input → output links.
    pub fn has_direct_links(&self) -> bool {
        self.w_direct.is_some()
    }

    /// The direct weight into output `output` from input `input` (`None` without direct
    /// links).
    pub fn weight_direct(&self, output: usize, input: usize) -> Option<f64> {
        self.w_direct.as_ref().map(|w| w[(output, input)])
    }

    /// The recurrent weight into hidden neuron `to` from `from`'s last output.
    pub fn weight_recurrent(&self, to: usize, from: usize) -> f64 {
        self.w_recurrent[(to, from)]
    }
}

/// A genome's genes before the direct links and the direct links' weights, when its length is
/// `core` (none) or `core` + [`NUM_DIRECT_REAL_GENES`]; `None` for any other length.
fn split_direct(
    reals: &[f64],
    core: usize,
) -> Option<(&[f64], Option<SMatrix<f64, NUM_OUTPUTS, NUM_INPUTS>>)> {
    match reals.len() {
        n if n == core => Some((reals, None)),
        n if n == core + NUM_DIRECT_REAL_GENES => Some((
            &reals[..core],
            Some(SMatrix::<f64, NUM_OUTPUTS, NUM_INPUTS>::from_row_slice(
                &reals[core..],
            )),
        )),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::rng::rng_from_seed;
    use rand::RngExt;

    #[test]
    fn the_step_over_switched_on_neurons_is_the_matrix_products_bit_for_bit() {
        let mut rng = rng_from_seed(28);
        for case in 0..400 {
            let ctrnn = case % 2 == 1;
            let direct = case % 4 >= 2;
            let core = if ctrnn {
                NUM_CTRNN_REAL_GENES
            } else {
                NUM_RECURRENT_REAL_GENES
            };
            let n = core + if direct { NUM_DIRECT_REAL_GENES } else { 0 };
            // Weights up to ±5 (the genes' bounds) and, in one case of eight, up to ±60, so
            // that some sigmoids saturate to exactly 0 or 1.
            let scale = if case % 8 == 5 { 60.0 } else { 5.0 };
            let reals: Vec<f64> = (0..n).map(|_| rng.random_range(-scale..scale)).collect();
            // From every neuron off to every neuron on.
            let on_share = f64::from(case % 5) / 4.0;
            let bits: Vec<bool> = (0..MAX_HIDDEN).map(|_| rng.random_bool(on_share)).collect();
            let net = if ctrnn {
                RecurrentNetwork::from_ctrnn_genome(&reals, &bits)
            } else {
                RecurrentNetwork::from_genome(&reals, &bits)
            }
            .expect("genome");
            let (mut fast, mut reference) = (HiddenState::zeros(), HiddenState::zeros());
            for step in 0..60 {
                let inputs: [f64; NUM_INPUTS] =
                    std::array::from_fn(|_| rng.random_range(-1.0..2.0));
                let a = net.step(&inputs, &mut fast);
                let b = net.step_by_matrices(&inputs, &mut reference);
                assert_eq!(
                    a.map(f64::to_bits),
                    b.map(f64::to_bits),
                    "case {case}, step {step}: outputs"
                );
                assert_eq!(
                    fast.map(f64::to_bits),
                    reference.map(f64::to_bits),
                    "case {case}, step {step}: state"
                );
            }
        }
    }
}
