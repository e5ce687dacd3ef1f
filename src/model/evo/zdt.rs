//! The ZDT benchmark problems (Zitzler, Deb & Thiele 2000), both objectives minimised, for validating the optimisers on known fronts.

use serde::{Deserialize, Serialize};

use super::{Evaluation, EvaluationError, Genome, Problem, Sense};

/// Which ZDT problem.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum ZdtKind {
    /// Convex front f2 = 1 − √f1.
    Zdt1,
    /// Concave front f2 = 1 − f1².
    Zdt2,
    /// Five disconnected pieces.
    Zdt3,
}

/// A ZDT problem with `n` variables in [0, 1] (standard: 30).
#[derive(Clone, Copy, Debug)]
pub struct Zdt {
    /// Which one.
    pub kind: ZdtKind,
    /// Number of variables.
    pub num_vars: usize,
}

impl Zdt {
    /// The standard 30-variable problem.
    pub fn new(kind: ZdtKind) -> Self {
        Self { kind, num_vars: 30 }
    }

    /// Objectives of a point.
    pub fn objectives(&self, x: &[f64]) -> [f64; 2] {
        let f1 = x[0];
        let g = 1.0 + 9.0 * x[1..].iter().sum::<f64>() / (x.len() - 1) as f64;
        let h = match self.kind {
            ZdtKind::Zdt1 => 1.0 - (f1 / g).sqrt(),
            ZdtKind::Zdt2 => 1.0 - (f1 / g).powi(2),
            ZdtKind::Zdt3 => {
                1.0 - (f1 / g).sqrt() - (f1 / g) * (10.0 * std::f64::consts::PI * f1).sin()
            }
        };
        [f1, g * h]
    }

    /// The true front's f2 at f1 (ZDT3: on its defining curve, of which only pieces are optimal).
    pub fn true_front_f2(&self, f1: f64) -> f64 {
        self.objectives(&{
            let mut x = vec![0.0; self.num_vars];
            x[0] = f1;
            x
        })[1]
    }
}

impl Problem for Zdt {
    type Artifact = ();
    fn num_reals(&self) -> usize {
        self.num_vars
    }
    fn num_bits(&self) -> usize {
        0
    }
    fn real_bounds(&self) -> (f64, f64) {
        (0.0, 1.0)
    }
    fn senses(&self) -> Vec<Sense> {
        vec![Sense::Minimize, Sense::Minimize]
    }
    fn objective_names(&self) -> Vec<String> {
        vec!["f1".into(), "f2".into()]
    }
    fn reference_point(&self) -> Vec<f64> {
        vec![1.0, 1.0]
    }
    fn evaluate(&self, genome: &Genome, _seed: u64) -> Result<Evaluation<()>, EvaluationError> {
        if genome.reals.len() != self.num_vars || genome.reals.is_empty() {
            return Err(EvaluationError(format!(
                "{:?} takes {} variables, got {}",
                self.kind,
                self.num_vars,
                genome.reals.len()
            )));
        }
        Ok(Evaluation {
            objectives: self.objectives(&genome.reals).to_vec(),
            artifact: (),
        })
    }
}
