//! Which algorithm: the name of each one the project has, its parameters, and building it — the one list of the algorithms, which configs, results and the command line name.

use serde::{Deserialize, Serialize};

use super::algorithm::Algorithm;
use super::{Problem, nsga2, pde, qd};

/// Which optimiser, by name: the one algorithm type of configs, results and the command line.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum AlgorithmName {
    /// The paper's Pareto-frontier Differential Evolution.
    #[default]
    Pde,
    /// NSGA-II.
    Nsga2,
    /// MAP-Elites (quality-diversity).
    #[serde(rename = "map-elites")]
    MapElites,
    /// Multi-objective MAP-Elites (quality-diversity with a front per cell).
    Mome,
}

impl AlgorithmName {
    /// Every algorithm, in the order menus list them.
    pub const ALL: [Self; 4] = [Self::Pde, Self::Nsga2, Self::MapElites, Self::Mome];

    /// Its name in files and on the command line (`pde`, `nsga2`, `map-elites`, `mome`).
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Pde => "pde",
            Self::Nsga2 => "nsga2",
            Self::MapElites => "map-elites",
            Self::Mome => "mome",
        }
    }

    /// Its name for people (`PDE`, `NSGA-II`, `MAP-Elites`, `MOME`).
    pub fn label(self) -> &'static str {
        match self {
            Self::Pde => "PDE",
            Self::Nsga2 => "NSGA-II",
            Self::MapElites => "MAP-Elites",
            Self::Mome => "MOME",
        }
    }

    /// Whether it is a quality-diversity algorithm (its population is an archive).
    pub fn is_qd(self) -> bool {
        matches!(self, Self::MapElites | Self::Mome)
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
    /// MAP-Elites.
    #[serde(rename = "map-elites")]
    MapElites(qd::QdSetup),
    /// MOME.
    Mome(qd::QdSetup),
}

impl AlgorithmConfig {
    /// Which algorithm it is.
    pub fn name(&self) -> AlgorithmName {
        match self {
            Self::Pde(_) => AlgorithmName::Pde,
            Self::Nsga2(_) => AlgorithmName::Nsga2,
            Self::MapElites(_) => AlgorithmName::MapElites,
            Self::Mome(_) => AlgorithmName::Mome,
        }
    }

    /// The initial population's size (a QD algorithm's archive then grows and shrinks).
    pub fn population(&self) -> usize {
        match self {
            Self::Pde(p) => p.population,
            Self::Nsga2(p) => p.population,
            Self::MapElites(q) | Self::Mome(q) => q.params.initial_size(),
        }
    }

    /// The population every generation keeps, if it is fixed (`None`: an archive's).
    pub fn fixed_population(&self) -> Option<usize> {
        match self {
            Self::Pde(_) | Self::Nsga2(_) => Some(self.population()),
            Self::MapElites(_) | Self::Mome(_) => None,
        }
    }

    /// Evaluations a generation makes at most, per maze and episode.
    pub fn evaluations_per_generation(&self) -> f64 {
        match self {
            Self::Pde(p) => p.population as f64 * f64::from(p.max_child_attempts.max(1)),
            Self::Nsga2(p) => p.population as f64,
            Self::MapElites(q) | Self::Mome(q) => q.params.batch_size as f64,
        }
    }

    /// Problems with the parameters, in words.
    pub fn problems(&self) -> Vec<String> {
        match self {
            Self::Pde(p) => p.problems(),
            Self::Nsga2(p) => p.problems(),
            Self::MapElites(q) => q.params.problems("map_elites"),
            Self::Mome(q) => q.params.problems("mome"),
        }
    }

    /// The algorithm these parameters describe.
    pub fn build<P: Problem>(&self) -> Box<dyn Algorithm<P>> {
        match self {
            Self::Pde(p) => Box::new(pde::Pde::new(p.clone())),
            Self::Nsga2(p) => Box::new(nsga2::Nsga2::new(p.clone())),
            Self::MapElites(q) => Box::new(qd::map_elites::MapElites::new(q.clone())),
            Self::Mome(q) => Box::new(qd::mome::Mome::new(q.clone())),
        }
    }
}
