//! Multi-objective evolution and quality-diversity with no UI in it: the problem trait, individuals, Pareto tools, the algorithm trait with PDE, NSGA-II, MAP-Elites and MOME, the steppable engine, and ask/tell over it for objectives computed elsewhere.

pub mod algorithm;
pub mod archive;
pub mod ask_tell;
pub mod choice;
pub mod control;
pub mod engine;
pub mod novelty;
pub mod nsga2;
pub mod pareto;
pub mod pde;
pub mod qd;
pub mod zdt;

use std::sync::Arc;

use serde::{Deserialize, Serialize};

pub use algorithm::{Algorithm, Breeding, Evaluated, Evaluator, Generation, Slot};
pub use choice::{AlgorithmConfig, AlgorithmName};
pub use control::{RunControl, RunState};
pub use engine::{
    Engine, EngineError, EngineState, FrontMember, GenerationReport, IndividualState,
    IndividualSummary,
};

/// Whether an objective is minimised or maximised.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Sense {
    /// Smaller is better.
    Minimize,
    /// Larger is better.
    Maximize,
}

impl Sense {
    /// The value in minimisation form.
    pub fn to_min(self, v: f64) -> f64 {
        match self {
            Self::Minimize => v,
            Self::Maximize => -v,
        }
    }
}

/// A genome: real genes and binary genes.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Genome {
    /// Real-valued genes.
    pub reals: Vec<f64>,
    /// Binary genes.
    pub bits: Vec<bool>,
}

/// What one evaluation returns.
#[derive(Clone, Debug)]
pub struct Evaluation<A> {
    /// Objective values in the problem's own senses.
    pub objectives: Vec<f64>,
    /// Whatever else the problem wants to keep (the robot task: its episode's trajectory).
    pub artifact: A,
}

/// An evaluation that could not be made: the genome does not fit the problem, or the problem
/// failed on it. The engine ends the run with it; nothing is substituted.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("evaluation failed: {0}")]
pub struct EvaluationError(pub String);

/// An optimisation problem: genes, objectives and their senses, and an evaluation that may be
/// noisy (the seed fixes the noise).
pub trait Problem: Send + Sync {
    /// Extra data kept with each evaluated individual.
    type Artifact: Clone + Send + Sync + 'static;
    /// Number of real genes.
    fn num_reals(&self) -> usize;
    /// Number of binary genes.
    fn num_bits(&self) -> usize;
    /// Bounds of every real gene (children are clamped into them).
    fn real_bounds(&self) -> (f64, f64);
    /// The objectives' senses; their count is the number of objectives.
    fn senses(&self) -> Vec<Sense>;
    /// The objectives' names, for reports.
    fn objective_names(&self) -> Vec<String>;
    /// The hypervolume's reference point, in the problem's own senses.
    fn reference_point(&self) -> Vec<f64>;
    /// Evaluates a genome; `seed` fixes any noise.
    ///
    /// # Errors
    /// When the genome cannot be evaluated (a shape the problem does not take).
    fn evaluate(
        &self,
        genome: &Genome,
        seed: u64,
    ) -> Result<Evaluation<Self::Artifact>, EvaluationError>;

    /// Makes a new genome feasible before it is evaluated (for example, switches on as many
    /// binary genes as the problem needs); the algorithms call it on every initial genome and
    /// every child. The default leaves it as it is.
    fn repair(&self, _genome: &mut Genome) {}

    /// Novelty search: the index of the objective that is an individual's novelty (the engine
    /// computes it from [`Problem::behaviour`]; the evaluation's own value there is ignored),
    /// and how it is measured. `None` (the default): no novelty.
    fn novelty(&self) -> Option<(usize, novelty::NoveltySettings)> {
        None
    }

    /// The behaviour an evaluation showed, as a point of a descriptor space (for novelty).
    fn behaviour(&self, _artifact: &Self::Artifact) -> Vec<f64> {
        Vec::new()
    }

    /// How many leading objectives define the reported front and its hypervolume (default:
    /// all; a problem with novelty reports the front of the others).
    fn reported_objectives(&self) -> usize {
        self.senses().len()
    }

    /// The dimensions of [`Problem::behaviour`] (default: 0, no behaviour).
    fn behaviour_dims(&self) -> usize {
        0
    }

    /// A genome drawn as the problem's own domain draws its initial solutions (Kheperax's
    /// policies: its initialisation), or `None` for the algorithm's own draw (the default).
    fn initial_genome(&self, _rng: &mut crate::model::rng::SimRng) -> Option<Genome> {
        None
    }
}

/// An evaluated member of a population.
#[derive(Clone, Debug)]
pub struct Individual<A> {
    /// Unique within its run, in order of creation.
    pub id: u64,
    /// Its genes.
    pub genome: Genome,
    /// Its objectives, in the problem's senses.
    pub objectives: Vec<f64>,
    /// The generation it was created in.
    pub born: usize,
    /// The seed its evaluation was made with (evaluating the genome again with it gives the
    /// same objectives and artifact: how a checkpoint is restored).
    pub eval_seed: u64,
    /// What its evaluation kept.
    pub artifact: Arc<A>,
    /// The behaviour its evaluation showed ([`Problem::behaviour`] of the artifact).
    pub behaviour: Vec<f64>,
}

/// Whether `a` Pareto-dominates `b`: no worse in every objective, better in one.
pub fn dominates(a: &[f64], b: &[f64], senses: &[Sense]) -> bool {
    let mut better = false;
    for ((&x, &y), &s) in a.iter().zip(b).zip(senses) {
        let (x, y) = (s.to_min(x), s.to_min(y));
        if x > y {
            return false;
        }
        if x < y {
            better = true;
        }
    }
    better
}
