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
#[derive(Clone, Debug, PartialEq)]
pub struct Network {
    w_hidden: SMatrix<f64, MAX_HIDDEN, NUM_INPUTS>,
    b_hidden: SVector<f64, MAX_HIDDEN>,
    w_out: SMatrix<f64, NUM_OUTPUTS, MAX_HIDDEN>,
    b_out: SVector<f64, NUM_OUTPUTS>,
    /// 1.0 for a switched-on neuron, 0.0 for a switched-off one.
    mask: SVector<f64, MAX_HIDDEN>,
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
        let mut k = 0;
        let mut take = |n: usize| {
            let s = &reals[k..k + n];
            k += n;
            s
        };
        let w_hidden =
            SMatrix::<f64, MAX_HIDDEN, NUM_INPUTS>::from_row_slice(take(MAX_HIDDEN * NUM_INPUTS));
        let b_hidden = SVector::<f64, MAX_HIDDEN>::from_column_slice(take(MAX_HIDDEN));
        let w_out =
            SMatrix::<f64, NUM_OUTPUTS, MAX_HIDDEN>::from_row_slice(take(NUM_OUTPUTS * MAX_HIDDEN));
        let b_out = SVector::<f64, NUM_OUTPUTS>::from_column_slice(take(NUM_OUTPUTS));
        let mask = SVector::<f64, MAX_HIDDEN>::from_iterator(
            bits.iter().map(|&b| if b { 1.0 } else { 0.0 }),
        );
        Ok(Self {
            w_hidden,
            b_hidden,
            w_out,
            b_out,
            mask,
        })
    }

    /// The number of switched-on hidden neurons (the objective F2).
    pub fn active_hidden(&self) -> usize {
        self.mask.iter().filter(|&&m| m > 0.0).count()
    }

    /// Whether hidden neuron `h` is switched on.
    pub fn is_active(&self, h: usize) -> bool {
        self.mask.get(h).is_some_and(|&m| m > 0.0)
    }

    /// The hidden activations (0 for switched-off neurons) and the two outputs in [0, 1].
    pub fn forward_full(
        &self,
        inputs: &[f64; NUM_INPUTS],
    ) -> (SVector<f64, MAX_HIDDEN>, [f64; NUM_OUTPUTS]) {
        let x = SVector::<f64, NUM_INPUTS>::from_column_slice(inputs);
        let hidden = (self.w_hidden * x + self.b_hidden)
            .map(sigmoid)
            .component_mul(&self.mask);
        let out = (self.w_out * hidden + self.b_out).map(sigmoid);
        (hidden, [out[0], out[1]])
    }

    /// The two outputs in [0, 1].
    pub fn forward(&self, inputs: &[f64; NUM_INPUTS]) -> [f64; NUM_OUTPUTS] {
        self.forward_full(inputs).1
    }

    /// Input → hidden weight.
    pub fn weight_in(&self, hidden: usize, input: usize) -> f64 {
        self.w_hidden[(hidden, input)]
    }

    /// Hidden → output weight.
    pub fn weight_out(&self, output: usize, hidden: usize) -> f64 {
        self.w_out[(output, hidden)]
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
