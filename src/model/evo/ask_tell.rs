//! Ask/tell over any [`super::Algorithm`]: the engine runs on objectives computed elsewhere (in Python, say) — each ask gives the genomes the algorithm would evaluate next, in parallel, each tell their objectives.
//!
//! The algorithms evaluate inside their generation step (PDE tries a second child for a slot
//! only when its first did not dominate), so ask/tell replays the step: an evaluation whose
//! objectives are not known yet is recorded and fails; the step, failing, leaves the engine
//! as it was; the recorded genomes are asked for; once told, the step runs again — its draws
//! come from seeded streams, so it makes the same genomes — and goes further, until it ends.
//! A generation of PDE is two asks (first children, then the second tries), of NSGA-II one.
//! The results are those of the engine on a problem that computes the same objectives, bit
//! for bit, and no evaluation is asked for that the algorithm would not have made.

use std::collections::HashMap;
use std::sync::{Arc, Mutex, PoisonError};

use super::engine::{Engine, EngineError, GenerationReport};
use super::{AlgorithmConfig, Evaluation, EvaluationError, Genome, Individual, Problem, Sense};

/// The problem's shape as the asker gives it.
#[derive(Clone, Debug, PartialEq)]
pub struct ExternalSpec {
    /// Real genes.
    pub num_reals: usize,
    /// Binary genes.
    pub num_bits: usize,
    /// Bounds of every real gene.
    pub real_bounds: (f64, f64),
    /// The objectives' senses.
    pub senses: Vec<Sense>,
    /// The hypervolume's reference point (two objectives), in the objectives' senses.
    pub reference_point: Vec<f64>,
}

/// What a tell gives for one genome: its objectives, and a descriptor of its behaviour (for
/// novelty or quality-diversity algorithms; may be empty).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Told {
    /// Objectives, in the spec's senses.
    pub objectives: Vec<f64>,
    /// A behaviour descriptor.
    pub descriptor: Vec<f64>,
}

type Key = (Vec<u64>, Vec<bool>, u64);

fn key(genome: &Genome, seed: u64) -> Key {
    (
        genome.reals.iter().map(|r| r.to_bits()).collect(),
        genome.bits.clone(),
        seed,
    )
}

/// A problem whose objectives come from outside: known ones from the tells, unknown ones
/// recorded for the next ask.
#[derive(Debug)]
pub struct ExternalProblem {
    spec: ExternalSpec,
    known: Mutex<HashMap<Key, Told>>,
    wanted: Mutex<Vec<(Genome, u64)>>,
}

const NOT_TOLD: &str = "objectives not told yet";

impl Problem for ExternalProblem {
    type Artifact = Vec<f64>;
    fn num_reals(&self) -> usize {
        self.spec.num_reals
    }
    fn num_bits(&self) -> usize {
        self.spec.num_bits
    }
    fn real_bounds(&self) -> (f64, f64) {
        self.spec.real_bounds
    }
    fn senses(&self) -> Vec<Sense> {
        self.spec.senses.clone()
    }
    fn objective_names(&self) -> Vec<String> {
        (0..self.spec.senses.len())
            .map(|k| format!("f{k}"))
            .collect()
    }
    fn reference_point(&self) -> Vec<f64> {
        self.spec.reference_point.clone()
    }
    fn evaluate(
        &self,
        genome: &Genome,
        seed: u64,
    ) -> Result<Evaluation<Vec<f64>>, EvaluationError> {
        let k = key(genome, seed);
        if let Some(t) = self
            .known
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .get(&k)
        {
            return Ok(Evaluation {
                objectives: t.objectives.clone(),
                artifact: t.descriptor.clone(),
            });
        }
        self.wanted
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .push((genome.clone(), seed));
        Err(EvaluationError(NOT_TOLD.to_owned()))
    }
    fn behaviour(&self, artifact: &Vec<f64>) -> Vec<f64> {
        artifact.clone()
    }
}

/// Why an ask or a tell was refused.
#[derive(Debug, thiserror::Error)]
pub enum AskTellError {
    /// The engine failed (bad parameters, or a bug).
    #[error(transparent)]
    Engine(#[from] EngineError),
    /// A spec that cannot be optimised.
    #[error("ask/tell: {0}")]
    Spec(String),
    /// A tell that does not answer the ask.
    #[error("tell: {0}")]
    Tell(String),
}

/// One run of an algorithm, driven by asks and tells.
pub struct AskTell {
    engine: Engine<ExternalProblem>,
    problem: Arc<ExternalProblem>,
    asked: Vec<(Genome, u64)>,
    last: Option<GenerationReport<Vec<f64>>>,
}

impl AskTell {
    /// A run of `algorithm` on a problem of `spec`, seeded by `seed`.
    ///
    /// # Errors
    /// A spec with no objective or bad bounds, or bad algorithm parameters.
    pub fn new(
        spec: ExternalSpec,
        algorithm: AlgorithmConfig,
        seed: u64,
    ) -> Result<Self, AskTellError> {
        if spec.senses.is_empty() {
            return Err(AskTellError::Spec(
                "at least one objective is needed".into(),
            ));
        }
        let (lo, hi) = spec.real_bounds;
        if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
            return Err(AskTellError::Spec(format!("bad bounds ({lo}, {hi})")));
        }
        if spec.num_reals + spec.num_bits == 0 {
            return Err(AskTellError::Spec(
                "a genome needs at least one gene".into(),
            ));
        }
        let problem = Arc::new(ExternalProblem {
            spec,
            known: Mutex::default(),
            wanted: Mutex::default(),
        });
        // One thread: the evaluations are look-ups; the order of results never depends on it.
        let engine = Engine::new(problem.clone(), algorithm, seed, 1)?;
        Ok(Self {
            engine,
            problem,
            asked: Vec::new(),
            last: None,
        })
    }

    /// The genomes to evaluate next, each with the seed the algorithm gives its evaluation
    /// (for a noisy objective; a deterministic one ignores it). Asking again before a tell
    /// gives the same genomes. A generation that every tell so far completes is made first.
    ///
    /// # Errors
    /// The engine's failure.
    pub fn ask(&mut self) -> Result<&[(Genome, u64)], AskTellError> {
        while self.asked.is_empty() {
            self.problem
                .wanted
                .lock()
                .unwrap_or_else(PoisonError::into_inner)
                .clear();
            match self.engine.step() {
                Ok(report) => {
                    self.last = Some(report);
                    self.problem
                        .known
                        .lock()
                        .unwrap_or_else(PoisonError::into_inner)
                        .clear();
                }
                Err(e) => {
                    let mut wanted = std::mem::take(
                        &mut *self
                            .problem
                            .wanted
                            .lock()
                            .unwrap_or_else(PoisonError::into_inner),
                    );
                    if wanted.is_empty()
                        || !matches!(&e, EngineError::Evaluation(x) if x.0 == NOT_TOLD)
                    {
                        return Err(e.into());
                    }
                    // Recorded from the evaluation threads in any order: sorted by seed (one
                    // per slot and attempt), so an ask is the same for any run.
                    wanted.sort_by_key(|(_, seed)| *seed);
                    wanted.dedup_by(|a, b| key(&a.0, a.1) == key(&b.0, b.1));
                    self.asked = wanted;
                }
            }
        }
        Ok(&self.asked)
    }

    /// The objectives (and descriptors) of the genomes of the last ask, in its order; a
    /// generation they complete is made at once (its population and report are then the
    /// latest), and the next ask made ready.
    ///
    /// # Errors
    /// No ask pending, a count that is not the ask's, a count of objectives that is not the
    /// spec's, or a NaN (infinities are allowed: an infeasible genome).
    pub fn tell(&mut self, told: Vec<Told>) -> Result<(), AskTellError> {
        let bad = |m: String| Err(AskTellError::Tell(m));
        if self.asked.is_empty() {
            return bad("nothing was asked".into());
        }
        if told.len() != self.asked.len() {
            return bad(format!(
                "{} genomes were asked, {} answers told",
                self.asked.len(),
                told.len()
            ));
        }
        let m = self.problem.spec.senses.len();
        for (k, t) in told.iter().enumerate() {
            if t.objectives.len() != m {
                return bad(format!(
                    "answer {k} has {} objectives, the problem {m}",
                    t.objectives.len()
                ));
            }
            if t.objectives.iter().chain(&t.descriptor).any(|v| v.is_nan()) {
                return bad(format!("answer {k} has a NaN"));
            }
        }
        {
            let mut known = self
                .problem
                .known
                .lock()
                .unwrap_or_else(PoisonError::into_inner);
            for ((genome, seed), t) in self.asked.drain(..).zip(told) {
                known.insert(key(&genome, seed), t);
            }
        }
        // Goes as far as the tells allow: a generation they complete is made now, and the
        // next ask is ready.
        self.ask().map(|_| ())
    }

    /// Generations completed (the initial population is generation 0).
    pub fn generation(&self) -> Option<usize> {
        self.engine.generation()
    }

    /// Evaluations the completed generations counted.
    pub fn evaluations(&self) -> u64 {
        self.engine.evaluations()
    }

    /// The population after the last completed generation.
    pub fn population(&self) -> &[Individual<Vec<f64>>] {
        self.engine.population()
    }

    /// The last completed generation's report (its front, hypervolume, counts).
    pub fn last_report(&self) -> Option<&GenerationReport<Vec<f64>>> {
        self.last.as_ref()
    }

    /// The spec.
    pub fn spec(&self) -> &ExternalSpec {
        &self.problem.spec
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::evo::pde::PdeParams;
    use crate::model::evo::zdt::{Zdt, ZdtKind};

    fn run_ask_tell(algorithm: AlgorithmConfig, generations: usize) -> (Vec<Vec<f64>>, u64) {
        let zdt = Zdt::new(ZdtKind::Zdt1);
        let spec = ExternalSpec {
            num_reals: zdt.num_reals(),
            num_bits: 0,
            real_bounds: zdt.real_bounds(),
            senses: zdt.senses(),
            reference_point: zdt.reference_point(),
        };
        let mut at = AskTell::new(spec, algorithm, 7).expect("spec");
        while at.generation() != Some(generations) {
            let asked = at.ask().expect("ask").to_vec();
            let told = asked
                .iter()
                .map(|(g, _)| Told {
                    objectives: zdt.objectives(&g.reals).to_vec(),
                    descriptor: Vec::new(),
                })
                .collect();
            at.tell(told).expect("tell");
        }
        let objectives = at
            .population()
            .iter()
            .map(|i| i.objectives.clone())
            .collect();
        (objectives, at.evaluations())
    }

    #[test]
    fn ask_tell_gives_the_engines_run_bit_for_bit() {
        for algorithm in [
            AlgorithmConfig::Pde(PdeParams::zdt()),
            AlgorithmConfig::Pde(PdeParams {
                population: 20,
                ..PdeParams::default()
            }),
            AlgorithmConfig::Nsga2(crate::model::evo::nsga2::Nsga2Params {
                population: 20,
                ..Default::default()
            }),
        ] {
            let mut engine =
                Engine::new(Arc::new(Zdt::new(ZdtKind::Zdt1)), algorithm.clone(), 7, 2)
                    .expect("engine");
            for _ in 0..=5 {
                engine.step().expect("step");
            }
            let direct: Vec<Vec<f64>> = engine
                .population()
                .iter()
                .map(|i| i.objectives.clone())
                .collect();
            let asked = run_ask_tell(algorithm.clone(), 5);
            assert_eq!(asked, (direct, engine.evaluations()), "{algorithm:?}");
        }
    }

    #[test]
    fn a_tell_must_answer_the_ask() {
        let spec = ExternalSpec {
            num_reals: 3,
            num_bits: 0,
            real_bounds: (0.0, 1.0),
            senses: vec![Sense::Minimize],
            reference_point: vec![1.0],
        };
        let mut at =
            AskTell::new(spec, AlgorithmConfig::Pde(PdeParams::default()), 1).expect("spec");
        assert!(at.tell(Vec::new()).is_err(), "nothing asked");
        let n = at.ask().expect("ask").len();
        assert_eq!(n, PdeParams::default().population);
        assert_eq!(at.ask().expect("again").len(), n, "the same ask again");
        assert!(at.tell(vec![Told::default(); n]).is_err(), "no objectives");
        let nan = Told {
            objectives: vec![f64::NAN],
            descriptor: Vec::new(),
        };
        assert!(at.tell(vec![nan; n]).is_err());
        let ok = Told {
            objectives: vec![1.0],
            descriptor: Vec::new(),
        };
        at.tell(vec![ok; n]).expect("tell");
        assert!(at.ask().is_ok());
        assert_eq!(at.generation(), Some(0));
        assert_eq!(at.evaluations(), n as u64);
    }
}
