//! Which algorithm: the name of each one the project has, its parameters, and building it — the one list of the algorithms, which configs, results and the command line name.

use serde::{Deserialize, Serialize};

use super::algorithm::Algorithm;
use super::{Problem, nsga2, pde};

/// Which optimiser, by name: the one algorithm type of configs, results and the command line.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum AlgorithmName {
    /// The paper's Pareto-frontier Differential Evolution.
    #[default]
    Pde,
    /// NSGA-II.
    Nsga2,
}

impl AlgorithmName {
    /// Every algorithm, in the order menus list them.
    pub const ALL: [Self; 2] = [Self::Pde, Self::Nsga2];

    /// Its name in files and on the command line (`pde`, `nsga2`).
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Pde => "pde",
            Self::Nsga2 => "nsga2",
        }
    }

    /// Its name for people (`PDE`, `NSGA-II`).
    pub fn label(self) -> &'static str {
        match self {
            Self::Pde => "PDE",
            Self::Nsga2 => "NSGA-II",
        }
    }
}

impl std::fmt::Display for AlgorithmName {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// Which algorithm, with its parameters.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "algorithm", rename_all = "lowercase")]
pub enum AlgorithmConfig {
    /// Pareto-frontier Differential Evolution (the paper's).
    Pde(pde::PdeParams),
    /// NSGA-II.
    Nsga2(nsga2::Nsga2Params),
}

impl AlgorithmConfig {
    /// Which algorithm it is.
    pub fn name(&self) -> AlgorithmName {
        match self {
            Self::Pde(_) => AlgorithmName::Pde,
            Self::Nsga2(_) => AlgorithmName::Nsga2,
        }
    }

    /// The population size.
    pub fn population(&self) -> usize {
        match self {
            Self::Pde(p) => p.population,
            Self::Nsga2(p) => p.population,
        }
    }

    /// Problems with the parameters, in words.
    pub fn problems(&self) -> Vec<String> {
        match self {
            Self::Pde(p) => p.problems(),
            Self::Nsga2(p) => p.problems(),
        }
    }

    /// The algorithm these parameters describe.
    pub fn build<P: Problem>(&self) -> Box<dyn Algorithm<P>> {
        match self {
            Self::Pde(p) => Box::new(pde::Pde::new(p.clone())),
            Self::Nsga2(p) => Box::new(nsga2::Nsga2::new(p.clone())),
        }
    }
}
