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
    /// The dimensions of the behaviour descriptor every tell gives; 0: none (a tell's
    /// descriptors are then free, as novelty takes them). A quality-diversity algorithm needs
    /// one, each value in [0, 1], to place genomes in its archive.
    pub descriptor_dims: usize,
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
    fn behaviour_dims(&self) -> usize {
        self.spec.descriptor_dims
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
    /// A quality-diversity algorithm: descriptors place genomes in its archive.
    archive: bool,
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
        if let AlgorithmConfig::MapElites(q) | AlgorithmConfig::Mome(q) = &algorithm {
            if spec.descriptor_dims == 0 {
                return Err(AskTellError::Spec(format!(
                    "{} places genomes by their behaviour: give descriptor_dims (1 or more) and a descriptor with each tell",
                    algorithm.name().label()
                )));
            }
            let problems = q.params.archive.problems("archive", spec.descriptor_dims);
            if !problems.is_empty() {
                return Err(AskTellError::Spec(problems.join("; ")));
            }
        }
        let archive = algorithm.name().is_qd();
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
            archive,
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
            let d = self.problem.spec.descriptor_dims;
            if d > 0 && t.descriptor.len() != d {
                return bad(format!(
                    "answer {k} has a descriptor of {} values, the problem {d}",
                    t.descriptor.len()
                ));
            }
            if self.archive && t.descriptor.iter().any(|v| !(0.0..=1.0).contains(v)) {
                return bad(format!("answer {k} has a descriptor value outside [0, 1]"));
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
            descriptor_dims: 0,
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
            descriptor_dims: 0,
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

    /// A problem with a behaviour: three genes in [0, 1], F1 (maximised) peaks at 0.3, F2
    /// (minimised) the third gene, the descriptor the first two genes.
    struct Bowl;

    impl Bowl {
        fn told(g: &Genome) -> Told {
            let f1 = -g.reals.iter().map(|x| (x - 0.3).powi(2)).sum::<f64>();
            Told {
                objectives: vec![f1, g.reals[2]],
                descriptor: g.reals[..2].to_vec(),
            }
        }
    }

    impl Problem for Bowl {
        type Artifact = Vec<f64>;
        fn num_reals(&self) -> usize {
            3
        }
        fn num_bits(&self) -> usize {
            0
        }
        fn real_bounds(&self) -> (f64, f64) {
            (0.0, 1.0)
        }
        fn senses(&self) -> Vec<Sense> {
            vec![Sense::Maximize, Sense::Minimize]
        }
        fn objective_names(&self) -> Vec<String> {
            vec!["f1".into(), "f2".into()]
        }
        fn reference_point(&self) -> Vec<f64> {
            vec![-3.0, 1.0]
        }
        fn evaluate(
            &self,
            genome: &Genome,
            _seed: u64,
        ) -> Result<Evaluation<Vec<f64>>, EvaluationError> {
            let t = Self::told(genome);
            Ok(Evaluation {
                objectives: t.objectives,
                artifact: t.descriptor,
            })
        }
        fn behaviour(&self, artifact: &Vec<f64>) -> Vec<f64> {
            artifact.clone()
        }
        fn behaviour_dims(&self) -> usize {
            2
        }
    }

    fn bowl_spec(descriptor_dims: usize) -> ExternalSpec {
        ExternalSpec {
            num_reals: 3,
            num_bits: 0,
            real_bounds: (0.0, 1.0),
            senses: Bowl.senses(),
            reference_point: Bowl.reference_point(),
            descriptor_dims,
        }
    }

    fn qd(mome: bool) -> AlgorithmConfig {
        use crate::model::evo::qd::{QdParams, QdSetup, TessellationSpec};
        let params = QdParams {
            batch_size: 16,
            archive: TessellationSpec::Grid { bins: vec![5, 5] },
            max_front: 3,
            ..QdParams::default()
        };
        let setup = QdSetup::resolve(params, &PdeParams::default(), &Default::default());
        if mome {
            AlgorithmConfig::Mome(setup)
        } else {
            AlgorithmConfig::MapElites(setup)
        }
    }

    #[test]
    fn ask_tell_gives_map_elites_and_mome_runs_bit_for_bit() {
        for algorithm in [qd(false), qd(true)] {
            let mut engine = Engine::new(Arc::new(Bowl), algorithm.clone(), 3, 2).expect("engine");
            for _ in 0..=6 {
                engine.step().expect("step");
            }
            let mut at = AskTell::new(bowl_spec(2), algorithm.clone(), 3).expect("spec");
            while at.generation() != Some(6) {
                let told = at
                    .ask()
                    .expect("ask")
                    .iter()
                    .map(|(g, _)| Bowl::told(g))
                    .collect();
                at.tell(told).expect("tell");
            }
            let genomes = |p: &[Individual<Vec<f64>>]| -> Vec<Genome> {
                p.iter().map(|i| i.genome.clone()).collect()
            };
            assert_eq!(at.evaluations(), engine.evaluations(), "{algorithm:?}");
            assert_eq!(genomes(at.population()), genomes(engine.population()));
            let cells = at
                .last_report()
                .and_then(|r| r.archive.clone())
                .expect("archive");
            assert!(cells.metrics.coverage_pct > 0.0, "an archive is reported");
        }
    }

    #[test]
    fn a_quality_diversity_ask_needs_descriptors_in_the_unit_box() {
        let refused = AskTell::new(bowl_spec(0), qd(false), 1)
            .err()
            .expect("no descriptor");
        assert!(refused.to_string().contains("descriptor_dims"), "{refused}");
        let wrong_bins = AskTell::new(bowl_spec(3), qd(false), 1)
            .err()
            .expect("bins");
        assert!(
            wrong_bins.to_string().contains("dimensions"),
            "{wrong_bins}"
        );
        let mut at = AskTell::new(bowl_spec(2), qd(false), 1).expect("spec");
        let asked = at.ask().expect("ask").to_vec();
        let mut short: Vec<Told> = asked.iter().map(|(g, _)| Bowl::told(g)).collect();
        short[0].descriptor.pop();
        assert!(at.tell(short).is_err(), "a descriptor of one value");
        let mut outside: Vec<Told> = asked.iter().map(|(g, _)| Bowl::told(g)).collect();
        outside[1].descriptor[0] = 1.5;
        assert!(at.tell(outside).is_err(), "outside [0, 1]");
        let told = asked.iter().map(|(g, _)| Bowl::told(g)).collect();
        at.tell(told).expect("good answers");
        assert_eq!(at.generation(), Some(0));
    }
}
