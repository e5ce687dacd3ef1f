//! The typed vocabulary of results that every consumer reads: objectives by name, a score, a controller's key and origin, a front controller (a generation's record, a history row and a run's record are `generation`'s).
//!
//! The evolution engine works on positional objective vectors; this module is the one place
//! that converts them ([`Objectives::score`], [`Objectives::values`]). Everything above it
//! (results, robustness, the Rerun logger, figures, the GUI) reads named fields.

use std::sync::Arc;

use serde::{Deserialize, Serialize};

use crate::model::ann::MAX_HIDDEN;
use crate::model::brain::{Brain, BrainShapeError, NetworkKind};
use crate::model::evo::{AlgorithmName, Genome, Sense};
use crate::model::maze::generate::MazeKind;
use crate::model::sim::EpisodeOutcome;

/// An objective of the homing task.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Objective {
    /// F1, the homing fitness: maximised.
    HomingFitness,
    /// F2, the number of switched-on hidden neurons: minimised.
    HiddenNeurons,
    /// Novelty of the behaviour against the population and an archive: maximised (a third
    /// objective for behavioural diversity; not part of the reported front).
    Novelty,
    /// Kheperax's fitness, minus the sum of the squared wheel moves: maximised (it is kept in
    /// a score's `f1`, the task's fitness).
    KheperaxFitness,
}

impl Objective {
    /// Whether it is maximised or minimised.
    pub fn sense(self) -> Sense {
        match self {
            Self::HomingFitness | Self::Novelty | Self::KheperaxFitness => Sense::Maximize,
            Self::HiddenNeurons => Sense::Minimize,
        }
    }

    /// Its name in reports.
    pub fn label(self) -> &'static str {
        match self {
            Self::HomingFitness => "F1 (homing fitness)",
            Self::HiddenNeurons => "F2 (hidden neurons)",
            Self::Novelty => "novelty",
            Self::KheperaxFitness => "fitness (Kheperax: −Σ squared wheel moves)",
        }
    }

    /// Its value in a score.
    pub fn value(self, score: &Score) -> f64 {
        match self {
            Self::HomingFitness | Self::KheperaxFitness => score.f1,
            Self::HiddenNeurons => score.hidden_neurons as f64,
            Self::Novelty => score.novelty.unwrap_or(0.0),
        }
    }
}

/// What one evaluation scored, by name.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Score {
    /// F1, the task's fitness (maximised): the homing fitness, or Kheperax's.
    pub f1: f64,
    /// F2, the switched-on hidden neurons (minimised).
    pub hidden_neurons: usize,
    /// Novelty, when the run measures it (maximised).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub novelty: Option<f64>,
}

/// An objective vector that is not a score of the homing task.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ScoreError {
    /// Not one value per objective.
    #[error("expected {expected} objective values, got {got}")]
    Count {
        /// Objectives switched on.
        expected: usize,
        /// Values given.
        got: usize,
    },
    /// F1 is not a finite number.
    #[error("F1 is not a finite number: {0}")]
    Fitness(f64),
    /// F2 is not a whole number of neurons in range.
    #[error("F2 must be a whole number of hidden neurons from 0 to {MAX_HIDDEN}, got {0}")]
    Neurons(f64),
    /// A novelty that is not a finite, non-negative number.
    #[error("novelty must be a finite number ≥ 0, got {0}")]
    Novelty(f64),
}

/// The objectives a run optimises, in the engine's order (the paper: F1, then F2), with the
/// hypervolume's reference point.
#[derive(Clone, Debug, PartialEq)]
pub struct Objectives {
    list: Vec<Objective>,
    reference: Vec<f64>,
    /// A score's hidden neurons when they are not an objective (a network without on/off genes
    /// has them all on).
    hidden_neurons_fixed: usize,
}

impl Default for Objectives {
    fn default() -> Self {
        Self::paper()
    }
}

/// The reference point's F2: one neuron more than the most a network can have.
const HIDDEN_REFERENCE: f64 = (MAX_HIDDEN + 1) as f64;

impl Objectives {
    /// The paper's two: F1 maximised, F2 minimised; the reference point (F1 = 0, F2 = 16).
    pub fn paper() -> Self {
        Self {
            list: vec![Objective::HomingFitness, Objective::HiddenNeurons],
            reference: vec![0.0, HIDDEN_REFERENCE],
            hidden_neurons_fixed: 0,
        }
    }

    /// The paper's two and novelty third.
    pub fn with_novelty() -> Self {
        Self {
            list: vec![
                Objective::HomingFitness,
                Objective::HiddenNeurons,
                Objective::Novelty,
            ],
            reference: vec![0.0, HIDDEN_REFERENCE, 0.0],
            hidden_neurons_fixed: 0,
        }
    }

    /// Kheperax's fitness over episodes of `steps` steps (its reference point the worst it can
    /// be, every wheel at its limit every step), and with `hidden_neuron_genes` the switched-on
    /// neurons as the second objective (reference: one more than its 8).
    pub fn kheperax(steps: usize, hidden_neuron_genes: bool) -> Self {
        let worst = -2.0 * steps as f64 * f64::from(crate::model::kheperax::MAX_WHEEL_STEP).powi(2);
        let hidden = crate::model::kheperax::NUM_HIDDEN;
        if hidden_neuron_genes {
            Self {
                list: vec![Objective::KheperaxFitness, Objective::HiddenNeurons],
                reference: vec![worst, (hidden + 1) as f64],
                hidden_neurons_fixed: 0,
            }
        } else {
            Self {
                list: vec![Objective::KheperaxFitness],
                reference: vec![worst],
                hidden_neurons_fixed: hidden,
            }
        }
    }

    /// The position of an objective, if it is one of these.
    pub fn index_of(&self, objective: Objective) -> Option<usize> {
        self.list.iter().position(|&o| o == objective)
    }

    /// The objectives in order.
    pub fn as_slice(&self) -> &[Objective] {
        &self.list
    }

    /// Their senses, in order.
    pub fn senses(&self) -> Vec<Sense> {
        self.list.iter().map(|o| o.sense()).collect()
    }

    /// Their names, in order.
    pub fn labels(&self) -> Vec<String> {
        self.list.iter().map(|o| o.label().to_owned()).collect()
    }

    /// The hypervolume's reference point, in order.
    pub fn reference_point(&self) -> Vec<f64> {
        self.reference.clone()
    }

    /// A score as the engine's objective vector.
    pub fn values(&self, score: &Score) -> Vec<f64> {
        self.list.iter().map(|o| o.value(score)).collect()
    }

    /// The engine's objective vector as a score.
    ///
    /// # Errors
    /// A vector of the wrong length, a non-finite F1, or an F2 that is not a neuron count.
    pub fn score(&self, values: &[f64]) -> Result<Score, ScoreError> {
        if values.len() != self.list.len() {
            return Err(ScoreError::Count {
                expected: self.list.len(),
                got: values.len(),
            });
        }
        let mut f1 = None;
        let mut hidden_neurons = None;
        let mut novelty = None;
        for (&o, &v) in self.list.iter().zip(values) {
            match o {
                Objective::HomingFitness | Objective::KheperaxFitness => {
                    if !v.is_finite() {
                        return Err(ScoreError::Fitness(v));
                    }
                    f1 = Some(v);
                }
                Objective::HiddenNeurons => hidden_neurons = Some(neuron_count(v)?),
                Objective::Novelty => {
                    if !(v.is_finite() && v >= 0.0) {
                        return Err(ScoreError::Novelty(v));
                    }
                    novelty = Some(v);
                }
            }
        }
        Ok(Score {
            f1: f1.unwrap_or(0.0),
            hidden_neurons: hidden_neurons.unwrap_or(self.hidden_neurons_fixed),
            novelty,
        })
    }
}

/// A hidden-neuron count from an objective value.
fn neuron_count(v: f64) -> Result<usize, ScoreError> {
    if v.is_finite() && v >= 0.0 && v <= MAX_HIDDEN as f64 && v.fract() == 0.0 {
        Ok(v as usize)
    } else {
        Err(ScoreError::Neurons(v))
    }
}

/// What the homing task keeps of an evaluation: each episode's outcome (trajectories for drawing).
#[derive(Clone, Debug, Default)]
pub struct HomingArtifact {
    /// One per maze, in the task's order.
    pub episodes: Vec<EpisodeOutcome>,
}

/// Which controller: its run and its id within the run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerKey {
    /// The run, 0-based.
    pub run: usize,
    /// The individual's id within its run.
    pub id: u64,
}

impl std::fmt::Display for ControllerKey {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "run {} id {}", self.run, self.id)
    }
}

/// Where a controller was evolved: by which algorithm, in which mazes, from which start.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Origin {
    /// The algorithm.
    pub algorithm: AlgorithmName,
    /// The named evolution mazes' stems, in the configuration's order.
    pub mazes: Vec<String>,
    /// The generated training mazes, when the experiment drew some (`evolution.generated`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub generated: Option<GeneratedOrigin>,
    /// The results folder whose front started the initial populations, if one did.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub init_from: Option<String>,
}

/// The generated training mazes a controller was evolved in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GeneratedOrigin {
    /// Mazes per evaluation (every family's).
    pub count: usize,
    /// What kind of maze (`[evolution.generated.spec]`'s, the first family).
    pub kind: MazeKind,
    /// Generations between two samples.
    pub resample_every: usize,
}

/// A controller of a front: which it is, where it came from, its score and its network.
/// Results, robustness, the Rerun logger, figures, the GUI and replay all use this record.
#[derive(Clone, Debug)]
pub struct FrontController {
    /// Its run and id.
    pub key: ControllerKey,
    /// The generation whose front it was taken from.
    pub generation: usize,
    /// Its run's seed.
    pub run_seed: u64,
    /// Its objectives as evolved.
    pub score: Score,
    /// Its genes.
    pub genome: Genome,
    /// The network they decode to (its kind is the experiment's).
    pub network: Brain,
    /// The algorithm and mazes it was evolved by and in.
    pub origin: Origin,
    /// The episodes of its evaluation, for drawing (empty when loaded from a file).
    pub episodes: Arc<HomingArtifact>,
    /// How it did on the validation mazes, when its run's front was chosen there
    /// (`evolution.validation`).
    pub validation: Option<ValidationScore>,
}

/// How a controller did on the validation mazes (`evolution.validation`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ValidationScore {
    /// Share of its validation episodes that reached the emitter's range within the limit, %.
    pub success_pct: f64,
    /// Its F1 there, as the training objective makes it (over the episodes by
    /// `evolution.aggregate`, the progress bonus included).
    pub f1: f64,
}

impl FrontController {
    /// A record whose network, of `kind`, is decoded from `genome`.
    ///
    /// # Errors
    /// When the genome does not fit the kind's layout.
    pub fn new(
        key: ControllerKey,
        generation: usize,
        run_seed: u64,
        score: Score,
        genome: Genome,
        kind: NetworkKind,
        origin: Origin,
    ) -> Result<Self, BrainShapeError> {
        let network = Brain::from_genome(kind, &genome.reals, &genome.bits)?;
        Ok(Self {
            key,
            generation,
            run_seed,
            score,
            genome,
            network,
            origin,
            episodes: Arc::default(),
            validation: None,
        })
    }

    /// What fronts are chosen and merged on: (validation success %, F2) `on_validation` (when
    /// every controller merged has a validation), else (F1, F2) — never the two scales
    /// together; both maximise the first and minimise the second ([`Objectives::paper`]'s
    /// senses).
    pub fn selection_values(&self, on_validation: bool) -> Vec<f64> {
        let first = match self.validation {
            Some(v) if on_validation => v.success_pct,
            _ => self.score.f1,
        };
        vec![first, self.score.hidden_neurons as f64]
    }

    /// Its path in its first evolution maze, if known.
    pub fn trajectory(&self) -> &[crate::model::sim::Pose2] {
        self.episodes
            .episodes
            .first()
            .map_or(&[], |e| e.trajectory.as_slice())
    }
}

/// A generation report whose objectives could not be read as scores, or whose genomes do not
/// decode.
#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    /// A bad objective vector.
    #[error("individual {id}: {source}")]
    Score {
        /// The individual.
        id: u64,
        /// What is wrong.
        source: ScoreError,
    },
    /// A genome that does not decode.
    #[error("individual {id}: {source}")]
    Genome {
        /// The individual.
        id: u64,
        /// What is wrong.
        source: BrainShapeError,
    },
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scores_round_trip_and_bad_vectors_are_refused() {
        let o = Objectives::paper();
        let s = Score {
            f1: 12.5,
            hidden_neurons: 3,
            novelty: None,
        };
        assert_eq!(o.values(&s), vec![12.5, 3.0]);
        assert_eq!(o.score(&o.values(&s)), Ok(s));
        assert!(matches!(o.score(&[1.0]), Err(ScoreError::Count { .. })));
        assert!(matches!(
            o.score(&[f64::NAN, 1.0]),
            Err(ScoreError::Fitness(_))
        ));
        for bad in [1.5, -1.0, 16.0, f64::INFINITY] {
            assert!(
                matches!(o.score(&[1.0, bad]), Err(ScoreError::Neurons(_))),
                "{bad}"
            );
        }
        assert_eq!(o.senses(), vec![Sense::Maximize, Sense::Minimize]);
        assert_eq!(o.reference_point(), vec![0.0, 16.0]);
    }
}
