//! Command-line overrides of a configuration (`--runs`, `--seed`, `--maze`, …): their bounds and how they apply.

use std::path::PathBuf;

use super::bounds;
use super::schema::ExperimentConfig;
use crate::model::bounds::check_count;
use crate::model::evo::AlgorithmName;

/// Command-line overrides of a configuration.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Overrides {
    /// `--runs`.
    pub runs: Option<usize>,
    /// `--generations`.
    pub generations: Option<usize>,
    /// `--population` (of the selected algorithm).
    pub population: Option<usize>,
    /// `--seed`.
    pub seed: Option<u64>,
    /// `--maze`: the evolution maze.
    pub maze: Option<PathBuf>,
    /// `--algorithm`.
    pub algorithm: Option<AlgorithmName>,
    /// `--threads`.
    pub threads: Option<usize>,
    /// `--init-from`: a results folder whose front seeds the initial populations.
    pub init_from: Option<PathBuf>,
}

impl Overrides {
    /// Every out-of-range value given on the command line, naming its flag.
    pub fn problems(&self) -> Vec<String> {
        let mut out = Vec::new();
        for (flag, v, range) in [
            ("--runs", self.runs, bounds::RUNS),
            ("--generations", self.generations, bounds::GENERATIONS),
            ("--population", self.population, bounds::POPULATION),
            ("--threads", self.threads, bounds::THREADS),
        ] {
            if let Some(v) = v {
                check_count(&mut out, flag, v, range);
            }
        }
        out
    }
}

impl ExperimentConfig {
    /// Applies command-line overrides.
    pub fn apply(&mut self, o: &Overrides) {
        if let Some(v) = o.runs {
            self.runs = v;
        }
        if let Some(v) = o.generations {
            self.generations = v;
        }
        if let Some(v) = o.seed {
            self.seed = v;
        }
        if let Some(v) = o.algorithm {
            self.algorithm = v;
        }
        if let Some(v) = o.threads {
            self.threads = v;
        }
        if let Some(v) = o.population {
            match self.algorithm {
                AlgorithmName::Pde => self.pde.population = v,
                AlgorithmName::Nsga2 => self.nsga2.population = v,
                AlgorithmName::MapElites => self.map_elites.batch_size = v,
                AlgorithmName::Mome => self.mome.batch_size = v,
            }
        }
        if let Some(dir) = &o.init_from {
            let absolute =
                std::env::current_dir().map_or_else(|_| dir.clone(), |cwd| cwd.join(dir));
            self.evolution.init_from = Some(absolute.display().to_string());
        }
        if let Some(m) = &o.maze {
            // A path on the command line is relative to the working folder, not to the file.
            let name = m.display().to_string();
            let reference = match std::env::current_dir() {
                Ok(cwd)
                    if m.is_relative()
                        && crate::experiment::bundled::maze_json(&name).is_none() =>
                {
                    cwd.join(m).display().to_string()
                }
                _ => name,
            };
            self.evolution.mazes = vec![reference];
        }
    }
}
