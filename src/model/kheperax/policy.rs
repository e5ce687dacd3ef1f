//! Kheperax's policy: QDax's MLP of 5 inputs (three lasers, two bumpers), 8 ReLU hidden neurons and 2 tanh outputs (the wheels), its 66 parameters in `ravel_pytree` order, its initialisation, and its float32 arithmetic as XLA:CPU computes it — with an optional on/off gene per hidden neuron, which a multi-objective run counts as the workbench's F2.

use rand::RngExt;

use super::numerics::xla_tanh;
use crate::model::rng::SimRng;

/// Inputs: the three lasers, then the two bumpers.
pub const NUM_INPUTS: usize = 5;
/// Hidden neurons (Kheperax's example: one hidden layer of 8).
pub const NUM_HIDDEN: usize = 8;
/// Outputs: the left and the right wheel.
pub const NUM_OUTPUTS: usize = 2;
/// Parameters: `b0` (8), `K0` (5 × 8), `b1` (2), `K1` (8 × 2).
pub const NUM_PARAMS: usize =
    NUM_HIDDEN + NUM_INPUTS * NUM_HIDDEN + NUM_OUTPUTS + NUM_HIDDEN * NUM_OUTPUTS;

/// Where `K0[i][j]` starts in the flat parameters (after `b0`).
const K0_AT: usize = NUM_HIDDEN;
/// Where `b1` starts.
const B1_AT: usize = K0_AT + NUM_INPUTS * NUM_HIDDEN;
/// Where `K1[j][k]` starts.
const K1_AT: usize = B1_AT + NUM_OUTPUTS;

/// The MLP, its parameters in float32.
#[derive(Clone, Debug, PartialEq)]
pub struct Mlp {
    b0: [f32; NUM_HIDDEN],
    k0: [[f32; NUM_HIDDEN]; NUM_INPUTS],
    b1: [f32; NUM_OUTPUTS],
    k1: [[f32; NUM_OUTPUTS]; NUM_HIDDEN],
    hidden_on: [bool; NUM_HIDDEN],
}

impl Mlp {
    /// The network of flat parameters (`ravel_pytree` order: `b0[j]` at `j`, `K0[i][j]` at
    /// `8 + 8i + j`, `b1[k]` at `48 + k`, `K1[j][k]` at `50 + 2j + k`), each rounded to
    /// float32, with hidden neuron `j` switched off where `hidden_on[j]` is false (no genes:
    /// all on, as in Kheperax). `None` for another number of parameters or switches.
    pub fn from_params(params: &[f64], hidden_on: &[bool]) -> Option<Self> {
        if params.len() != NUM_PARAMS || !(hidden_on.is_empty() || hidden_on.len() == NUM_HIDDEN) {
            return None;
        }
        let p = |k: usize| params[k] as f32;
        Some(Self {
            b0: std::array::from_fn(p),
            k0: std::array::from_fn(|i| std::array::from_fn(|j| p(K0_AT + NUM_HIDDEN * i + j))),
            b1: std::array::from_fn(|k| p(B1_AT + k)),
            k1: std::array::from_fn(|j| std::array::from_fn(|k| p(K1_AT + NUM_OUTPUTS * j + k))),
            hidden_on: std::array::from_fn(|j| hidden_on.get(j).copied().unwrap_or(true)),
        })
    }

    /// Hidden neurons switched on.
    pub fn active_hidden(&self) -> usize {
        self.hidden_on.iter().filter(|&&on| on).count()
    }

    /// Whether hidden neuron `j` is on.
    pub fn is_active(&self, j: usize) -> bool {
        self.hidden_on.get(j).copied().unwrap_or(false)
    }

    /// `K0[input][hidden]` (0 beyond the shape).
    pub fn weight_in(&self, hidden: usize, input: usize) -> f64 {
        self.k0
            .get(input)
            .and_then(|r| r.get(hidden))
            .map_or(0.0, |&w| f64::from(w))
    }

    /// `K1[hidden][output]` (0 beyond the shape).
    pub fn weight_out(&self, output: usize, hidden: usize) -> f64 {
        self.k1
            .get(hidden)
            .and_then(|r| r.get(output))
            .map_or(0.0, |&w| f64::from(w))
    }

    /// The actions for an observation, in `[−1, 1]`, as XLA's `col_major_gemv` computes them:
    /// the hidden layer accumulated with fused multiply-adds, the first output with rounded
    /// products and sums, the second with fused multiply-adds.
    #[inline(always)]
    pub fn act(&self, obs: &[f32; NUM_INPUTS]) -> [f32; NUM_OUTPUTS] {
        self.act_from_hidden(&self.hidden(obs))
    }

    /// The hidden layer's outputs for an observation (ReLU, so each at least 0; a switched-off
    /// neuron's 0), as [`Self::act`] computes them on its way to the actions.
    #[inline(always)]
    pub fn hidden(&self, obs: &[f32; NUM_INPUTS]) -> [f32; NUM_HIDDEN] {
        // Plain indexed loops, not iterator adapters: they inline into the episode's FMA
        // build (`fused`), where an outlined adapter would call `fmaf` again.
        let mut h = [0.0; NUM_HIDDEN];
        let mut j = 0;
        while j < NUM_HIDDEN {
            if self.hidden_on[j] {
                let mut acc = obs[0] * self.k0[0][j];
                let mut i = 1;
                while i < NUM_INPUTS {
                    acc = obs[i].mul_add(self.k0[i][j], acc);
                    i += 1;
                }
                h[j] = (acc + self.b0[j]).max(0.0);
            }
            j += 1;
        }
        h
    }

    /// The actions from the hidden layer's outputs ([`Self::hidden`]).
    #[inline(always)]
    pub fn act_from_hidden(&self, h: &[f32; NUM_HIDDEN]) -> [f32; NUM_OUTPUTS] {
        let mut left = h[0] * self.k1[0][0];
        let mut right = h[0] * self.k1[0][1];
        let mut j = 1;
        while j < NUM_HIDDEN {
            left += h[j] * self.k1[j][0];
            right = h[j].mul_add(self.k1[j][1], right);
            j += 1;
        }
        [xla_tanh(left + self.b1[0]), xla_tanh(right + self.b1[1])]
    }
}

/// Parameters drawn as Kheperax's example initialises its policies (flax's `lecun_uniform`
/// kernels, `U(±√(3 / fan_in))`, and zero biases).
pub fn initial_params(rng: &mut SimRng) -> Vec<f64> {
    let mut out = vec![0.0; NUM_PARAMS];
    let (limit0, limit1) = (
        (3.0 / NUM_INPUTS as f64).sqrt(),
        (3.0 / NUM_HIDDEN as f64).sqrt(),
    );
    for v in &mut out[K0_AT..B1_AT] {
        *v = rng.random_range(-limit0..limit0);
    }
    for v in &mut out[K1_AT..] {
        *v = rng.random_range(-limit1..limit1);
    }
    out
}
