//! The controller: a feed-forward ANN (9 inputs, up to 15 switchable hidden neurons, 2 sigmoid outputs) and its genome layout.
//!
//! # Genome layout
//! The real genes, in this order (`H` = [`MAX_HIDDEN`], `I` = [`NUM_INPUTS`], `O` = [`NUM_OUTPUTS`]):
//! 1. input → hidden weights, row-major `H × I` (row h holds the weights into hidden neuron h);
//! 2. the `H` hidden biases;
//! 3. hidden → output weights, row-major `O × H` (row 0: left wheel, row 1: right wheel);
//! 4. the `O` output biases.
//!
//! Then `H` bits, one per hidden neuron: 1 = switched on. A switched-off neuron takes no part:
//! its output is 0 whatever its weights.

use nalgebra::{SMatrix, SVector};

use crate::model::sim::{Controller, Observation, WheelSpeeds};

/// Network inputs: 8 IR sensors and the RF receiver.
pub const NUM_INPUTS: usize = 9;
/// The most hidden neurons a network can have (the paper's Table 1: 15).
pub const MAX_HIDDEN: usize = 15;
/// Outputs: left and right wheel.
pub const NUM_OUTPUTS: usize = 2;
/// Real genes in a genome.
pub const NUM_REAL_GENES: usize =
    MAX_HIDDEN * NUM_INPUTS + MAX_HIDDEN + NUM_OUTPUTS * MAX_HIDDEN + NUM_OUTPUTS;

/// The logistic sigmoid.
pub fn sigmoid(x: f64) -> f64 {
    1.0 / (1.0 + (-x).exp())
}

/// A decoded network.
///
/// Kept as nalgebra's fixed-size matrices (row-major copies of the weights sit beside them for
/// the forward pass) plus the list of switched-on neurons, so that a forward pass computes
/// only those: a switched-off neuron's output is exactly 0, and leaving its zero product out of
/// a sum does not change the sum's bits (see [`Network::forward_full`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Network {
    layers: Layers,
    /// The switched-on neurons.
    active: SwitchedOn,
}

/// The paper's layers, decoded from the front of a genome (the recurrent networks' genomes
/// begin with the same layout).
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Layers {
    pub w_hidden: SMatrix<f64, MAX_HIDDEN, NUM_INPUTS>,
    pub b_hidden: SVector<f64, MAX_HIDDEN>,
    pub w_out: SMatrix<f64, NUM_OUTPUTS, MAX_HIDDEN>,
    pub b_out: SVector<f64, NUM_OUTPUTS>,
}

impl Layers {
    /// Decodes the first [`NUM_REAL_GENES`] of `reals`, which must hold at least that many;
    /// returns the layers and the genes after them.
    pub(crate) fn decode(reals: &[f64]) -> (Self, &[f64]) {
        let (w_hidden, rest) = reals.split_at(MAX_HIDDEN * NUM_INPUTS);
        let (b_hidden, rest) = rest.split_at(MAX_HIDDEN);
        let (w_out, rest) = rest.split_at(NUM_OUTPUTS * MAX_HIDDEN);
        let (b_out, rest) = rest.split_at(NUM_OUTPUTS);
        let layers = Self {
            w_hidden: SMatrix::from_row_slice(w_hidden),
            b_hidden: SVector::from_column_slice(b_hidden),
            w_out: SMatrix::from_row_slice(w_out),
            b_out: SVector::from_column_slice(b_out),
        };
        (layers, rest)
    }
}

/// The switched-on hidden neurons of a genome, in increasing order: what the forward passes
/// loop over, and the one record of which neurons are on (the feed-forward and recurrent
/// networks both keep it).
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct SwitchedOn {
    /// The first `count` entries are the neurons; the rest are 0.
    ids: [u8; MAX_HIDDEN],
    count: usize,
}

impl SwitchedOn {
    /// From a genome's switch bits (at most [`MAX_HIDDEN`]).
    pub(crate) fn from_bits(bits: &[bool]) -> Self {
        let mut ids = [0u8; MAX_HIDDEN];
        let mut count = 0;
        for (h, _) in bits.iter().enumerate().filter(|(_, b)| **b) {
            ids[count] = h as u8;
            count += 1;
        }
        Self { ids, count }
    }

    /// The neurons, increasing.
    #[inline]
    pub(crate) fn as_slice(&self) -> &[u8] {
        &self.ids[..self.count]
    }

    /// How many (the objective F2).
    pub(crate) fn len(&self) -> usize {
        self.count
    }

    /// Whether neuron `h` is one of them.
    pub(crate) fn contains(&self, h: usize) -> bool {
        self.as_slice().iter().any(|&a| usize::from(a) == h)
    }

    /// As a mask: 1.0 for a switched-on neuron, 0.0 for a switched-off one (the matrix
    /// references of the tests).
    #[cfg(test)]
    pub(crate) fn mask(&self) -> SVector<f64, MAX_HIDDEN> {
        SVector::from_fn(|h, _| if self.contains(h) { 1.0 } else { 0.0 })
    }
}

/// A genome that does not fit the layout.
#[derive(Debug, thiserror::Error, PartialEq, Eq)]
#[error(
    "a controller genome needs {NUM_REAL_GENES} real genes and {MAX_HIDDEN} bits, got {reals} and {bits}"
)]
pub struct GenomeShapeError {
    /// Real genes given.
    pub reals: usize,
    /// Bits given.
    pub bits: usize,
}

impl Network {
    /// Decodes a genome laid out as the module doc says.
    ///
    /// # Errors
    /// When the genome has the wrong number of genes.
    pub fn from_genome(reals: &[f64], bits: &[bool]) -> Result<Self, GenomeShapeError> {
        if reals.len() != NUM_REAL_GENES || bits.len() != MAX_HIDDEN {
            return Err(GenomeShapeError {
                reals: reals.len(),
                bits: bits.len(),
            });
        }
        let (layers, _) = Layers::decode(reals);
        Ok(Self {
            layers,
            active: SwitchedOn::from_bits(bits),
        })
    }

    /// The number of switched-on hidden neurons (the objective F2).
    pub fn active_hidden(&self) -> usize {
        self.active.len()
    }

    /// Whether hidden neuron `h` is switched on.
    pub fn is_active(&self, h: usize) -> bool {
        self.active.contains(h)
    }

    /// The hidden activations (0 for switched-off neurons) and the two outputs in [0, 1].
    ///
    /// The same arithmetic, bit for bit, as nalgebra's `(W·x + b).map(σ) ∘ mask` then
    /// `σ(W_out·h + b_out)`: nalgebra sums each row's products from the first column on
    /// (`W[i,0]·x[0]`, then `+ W[i,j]·x[j]`), and so do these loops. A switched-off neuron's
    /// output is exactly +0 (σ is finite and positive, times 0), so its products in the output
    /// sums are ±0 and adding them changes no bit of a sum that has any other term (and a sum
    /// of zeros only in its sign, which σ(0 + b) does not see); they are left out, and so are
    /// its σ and its row of input weights.
    pub fn forward_full(
        &self,
        inputs: &[f64; NUM_INPUTS],
    ) -> (SVector<f64, MAX_HIDDEN>, [f64; NUM_OUTPUTS]) {
        let mut hidden = SVector::<f64, MAX_HIDDEN>::zeros();
        for &h in self.active.as_slice() {
            let h = usize::from(h);
            let mut sum = self.layers.w_hidden[(h, 0)] * inputs[0];
            for (j, x) in inputs.iter().enumerate().skip(1) {
                sum += self.layers.w_hidden[(h, j)] * x;
            }
            hidden[h] = sigmoid(sum + self.layers.b_hidden[h]);
        }
        let mut out = [0.0; NUM_OUTPUTS];
        for (k, o) in out.iter_mut().enumerate() {
            let mut sum = None;
            for &h in self.active.as_slice() {
                let h = usize::from(h);
                let term = self.layers.w_out[(k, h)] * hidden[h];
                sum = Some(sum.map_or(term, |s| term + s));
            }
            *o = sigmoid(sum.unwrap_or(0.0) + self.layers.b_out[k]);
        }
        (hidden, out)
    }

    /// The two outputs in [0, 1].
    pub fn forward(&self, inputs: &[f64; NUM_INPUTS]) -> [f64; NUM_OUTPUTS] {
        self.forward_full(inputs).1
    }

    /// Input → hidden weight.
    pub fn weight_in(&self, hidden: usize, input: usize) -> f64 {
        self.layers.w_hidden[(hidden, input)]
    }

    /// Hidden → output weight.
    pub fn weight_out(&self, output: usize, hidden: usize) -> f64 {
        self.layers.w_out[(output, hidden)]
    }
}

/// A network driving the robot: outputs o ∈ [0, 1] become wheel speeds (2·o − 1)·limit.
#[derive(Clone, Debug)]
pub struct AnnController {
    /// The network.
    pub network: Network,
    /// The motor limit, rad/s.
    pub limit_rad_per_s: f64,
}

impl Controller for AnnController {
    fn wheel_speeds(&mut self, observation: &Observation) -> WheelSpeeds {
        let [l, r] = self.network.forward(&observation.network_inputs());
        WheelSpeeds {
            left_rad_per_s: (2.0 * l - 1.0) * self.limit_rad_per_s,
            right_rad_per_s: (2.0 * r - 1.0) * self.limit_rad_per_s,
        }
    }
}
