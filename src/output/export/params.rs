//! A network's parameters decoded from its genome for export (switched-off neurons left out), and the robot's facts that both formats state: the inputs' scaling, the outputs' mapping, the control period.

use crate::experiment::records::FrontController;
use crate::model::ann::{MAX_HIDDEN, NUM_INPUTS, NUM_OUTPUTS, NUM_REAL_GENES};
use crate::model::brain::NetworkKind;
use crate::model::recurrent::{NUM_RECURRENT_REAL_GENES, time_constant_steps};
use crate::model::robot::RobotModel;

/// One switched-on hidden neuron's parameters, in the genome's order of neurons.
#[derive(Clone, Debug, PartialEq)]
pub struct HiddenNeuron {
    /// Its index among the 15 of the genome.
    pub index: usize,
    /// Input → neuron weights.
    pub w_in: [f64; NUM_INPUTS],
    /// Its bias.
    pub bias: f64,
    /// Recurrent weights from each kept neuron's last output, in the kept neurons' order
    /// (empty for a feed-forward network).
    pub w_recurrent: Vec<f64>,
    /// α = 1/τ of a CTRNN neuron (1 for an Elman or feed-forward one), exactly as the
    /// simulation computes it.
    pub rate: f64,
}

/// A network's parameters, decoded from a genome by the layouts of `model::ann` and
/// `model::recurrent`, switched-off neurons left out.
#[derive(Clone, Debug, PartialEq)]
pub struct NetworkParams {
    /// The kind.
    pub kind: NetworkKind,
    /// The switched-on hidden neurons, increasing.
    pub hidden: Vec<HiddenNeuron>,
    /// Neuron → output weights, per output, in the kept neurons' order.
    pub w_out: [Vec<f64>; NUM_OUTPUTS],
    /// Output biases.
    pub b_out: [f64; NUM_OUTPUTS],
    /// Direct input → output weights, when the network has them.
    pub w_direct: Option<[[f64; NUM_INPUTS]; NUM_OUTPUTS]>,
}

/// A genome that does not fit its kind.
#[derive(Debug, thiserror::Error)]
#[error("cannot export: a {kind} genome with {reals} real genes and {bits} bits does not fit its layout", kind = .kind.name())]
pub struct LayoutError {
    /// The kind.
    pub kind: NetworkKind,
    /// Real genes given.
    pub reals: usize,
    /// Bits given.
    pub bits: usize,
}

impl NetworkParams {
    /// Decodes `reals` and `bits` of a genome of `kind`.
    ///
    /// # Errors
    /// When they do not fit the kind's layout (with or without direct links).
    pub fn decode(kind: NetworkKind, reals: &[f64], bits: &[bool]) -> Result<Self, LayoutError> {
        let err = || LayoutError {
            kind,
            reals: reals.len(),
            bits: bits.len(),
        };
        let direct = kind.direct_links_for_len(reals.len()).ok_or_else(err)?;
        if bits.len() != MAX_HIDDEN || kind.is_kheperax() {
            return Err(err());
        }
        let (h, i, o) = (MAX_HIDDEN, NUM_INPUTS, NUM_OUTPUTS);
        let w_in_at = |n: usize, j: usize| reals[n * i + j];
        let b_hidden_at = |n: usize| reals[h * i + n];
        let w_out_at = |k: usize, n: usize| reals[h * i + h + k * h + n];
        let b_out_at = |k: usize| reals[h * i + h + o * h + k];
        let w_rec_at = |to: usize, from: usize| reals[NUM_REAL_GENES + to * h + from];
        let active: Vec<usize> = (0..h).filter(|&n| bits[n]).collect();
        let hidden = active
            .iter()
            .map(|&n| HiddenNeuron {
                index: n,
                w_in: std::array::from_fn(|j| w_in_at(n, j)),
                bias: b_hidden_at(n),
                w_recurrent: if kind.is_feed_forward() {
                    Vec::new()
                } else {
                    active.iter().map(|&m| w_rec_at(n, m)).collect()
                },
                rate: match kind {
                    NetworkKind::Ctrnn => {
                        time_constant_steps(reals[NUM_RECURRENT_REAL_GENES + n]).recip()
                    }
                    _ => 1.0,
                },
            })
            .collect();
        let core = kind.num_reals();
        Ok(Self {
            kind,
            hidden,
            w_out: std::array::from_fn(|k| active.iter().map(|&n| w_out_at(k, n)).collect()),
            b_out: std::array::from_fn(b_out_at),
            w_direct: direct
                .then(|| std::array::from_fn(|k| std::array::from_fn(|j| reals[core + k * i + j]))),
        })
    }

    /// A controller's network.
    ///
    /// # Errors
    /// As [`NetworkParams::decode`].
    pub fn of(controller: &FrontController) -> Result<Self, LayoutError> {
        Self::decode(
            controller.network.kind(),
            &controller.genome.reals,
            &controller.genome.bits,
        )
    }

    /// Whether it carries a state from one control step to the next.
    pub fn is_recurrent(&self) -> bool {
        !self.kind.is_feed_forward()
    }

    /// The size of the exported state: one value per kept neuron of a recurrent network, and
    /// never less than 1 (C has no empty arrays; the spare value stays 0).
    pub fn state_size(&self) -> usize {
        if self.is_recurrent() {
            self.hidden.len().max(1)
        } else {
            1
        }
    }
}

/// The robot's model as an exported controller's comments spell it out: how raw sensor
/// values become the network's inputs, and its outputs wheel speeds.
#[derive(Clone, Debug)]
pub struct RobotNotes {
    /// The simulated robot.
    pub model: RobotModel,
    /// The emitter's range the receiver was evolved with, metres.
    pub emitter_range_m: f64,
}

impl Default for RobotNotes {
    fn default() -> Self {
        Self {
            model: crate::experiment::task::robot_model(crate::model::robot::NoiseConfig::default()),
            emitter_range_m: 0.3,
        }
    }
}

/// The network in words: kind, neurons, links.
pub fn describe(p: &NetworkParams) -> String {
    format!(
        "{} network, {} hidden neuron{}{}",
        p.kind.name(),
        p.hidden.len(),
        if p.hidden.len() == 1 { "" } else { "s" },
        if p.w_direct.is_some() {
            ", direct input-to-output links"
        } else {
            ""
        }
    )
}

/// The robot-side facts both formats state: the inputs' scaling and the outputs' mapping.
pub fn io_notes(notes: &RobotNotes) -> Vec<String> {
    let m = &notes.model;
    let t = &m.ir_table;
    let r = &m.radio;
    let g = &m.geometry;
    vec![
        format!(
            "Control period: {} s (call step once per period; a recurrent network's state assumes it).",
            m.control_step_secs
        ),
        "Inputs (9 doubles, each in [0, 1]): inputs[0..7] = IR sensors ds0..ds7, inputs[8] = RF receiver.".to_owned(),
        format!(
            "  IR: the simulated Khepera's lookup table reads {} at contact falling linearly to {} at {} m (SFH900, Webots' khepera1); input = raw / {}. ds0 left side (85 deg), ds1 front-left (45), ds2 and ds3 front, ds4 front-right (-45), ds5 right side (-85), ds6 and ds7 rear (180).",
            t.value_at_contact, t.value_at_range, t.range_m, t.max_value()
        ),
        format!(
            "  RF: S = 1 / r^2 (r in metres to the emitter) clamped to [{}, {}] within the emitter's range ({} m), {} outside it; input = (S - {}) / {}.",
            r.signal_min, r.signal_max, notes.emitter_range_m, r.signal_min, r.signal_min, r.signal_max - r.signal_min
        ),
        format!(
            "Outputs (2 doubles in [0, 1]): outputs[0] left wheel, outputs[1] right wheel; wheel speed = (2 * output - 1) * {} rad/s (wheel radius {} m: {} m/s at the rim at full speed; axle {} m).",
            g.wheel_speed_limit_rad_per_s, g.wheel_radius_m, g.max_speed_m_per_s(), g.axle_length_m
        ),
    ]
}
