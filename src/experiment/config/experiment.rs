//! A configuration with its mazes loaded and checked — the experiment that runs — and its identity, the fingerprint that tells parts of one experiment (a checkpoint, the shards) from another's.

use std::path::Path;

use serde::Serialize;

use super::overrides::Overrides;
use super::schema::{ConfigError, ConfigSource, ExperimentConfig};
use crate::experiment::mazes::{NamedMaze, resolve_maze};
use crate::model::maze::Maze;

/// A configuration with its mazes loaded and checked: ready to run.
#[derive(Clone, Debug)]
pub struct Experiment {
    /// The configuration as used (overrides applied).
    pub config: ExperimentConfig,
    /// Where it came from.
    pub source: ConfigSource,
    /// Evolution mazes.
    pub evolution_mazes: Vec<NamedMaze>,
    /// Robustness mazes.
    pub test_mazes: Vec<NamedMaze>,
    /// The genomes every run's initial population starts with (`evolution.init_from`'s front,
    /// loaded by the session layer; the rest of the population is random).
    pub initial_genomes: Vec<crate::model::evo::Genome>,
}

impl Experiment {
    /// A fingerprint of the experiment as run: its configuration (all but `threads` and
    /// `concurrent_runs`, which do not change results) and the contents of its mazes, as a
    /// 16-digit hex FNV-1a hash of their JSON. Folders with the same identity hold parts of
    /// the same experiment (a checkpoint to resume, the shards to merge).
    pub fn identity(&self) -> String {
        #[derive(Serialize)]
        struct Identity<'a> {
            config: &'a ExperimentConfig,
            evolution_mazes: Vec<(&'a str, &'a Maze)>,
            test_mazes: Vec<(&'a str, &'a Maze)>,
            #[serde(skip_serializing_if = "<[_]>::is_empty")]
            initial_genomes: &'a [crate::model::evo::Genome],
        }
        let mut config = self.config.clone();
        config.threads = 0;
        config.concurrent_runs = 0;
        let mazes = |list: &[NamedMaze]| -> Vec<(String, Maze)> {
            list.iter()
                .map(|m| (m.stem.clone(), (*m.maze).clone()))
                .collect()
        };
        let (evolution, test) = (mazes(&self.evolution_mazes), mazes(&self.test_mazes));
        let identity = Identity {
            config: &config,
            evolution_mazes: evolution.iter().map(|(s, m)| (s.as_str(), m)).collect(),
            test_mazes: test.iter().map(|(s, m)| (s.as_str(), m)).collect(),
            initial_genomes: &self.initial_genomes,
        };
        let json = serde_json::to_string(&identity).unwrap_or_default();
        format!("{:016x}", fnv1a64(json.as_bytes()))
    }

    /// An experiment from a configuration and mazes already in hand (a checkpoint's): both
    /// are checked as if loaded from files.
    ///
    /// # Errors
    /// A [`ConfigError`] naming `source`.
    pub fn from_parts(
        config: ExperimentConfig,
        source: ConfigSource,
        evolution_mazes: Vec<NamedMaze>,
        test_mazes: Vec<NamedMaze>,
    ) -> Result<Self, ConfigError> {
        let mut problems = config.problems();
        for m in evolution_mazes.iter().chain(&test_mazes) {
            problems.extend(
                m.maze
                    .problems()
                    .into_iter()
                    .map(|p| format!("maze {}: {p}", m.stem)),
            );
        }
        if !problems.is_empty() {
            return Err(ConfigError::Invalid {
                source_of: source,
                problems,
            });
        }
        Ok(Self::assemble(config, source, evolution_mazes, test_mazes))
    }

    /// An experiment of parts already checked, its initial population random.
    fn assemble(
        config: ExperimentConfig,
        source: ConfigSource,
        evolution_mazes: Vec<NamedMaze>,
        test_mazes: Vec<NamedMaze>,
    ) -> Self {
        Self {
            config,
            source,
            evolution_mazes,
            test_mazes,
            initial_genomes: Vec::new(),
        }
    }

    /// Every maze it uses, evolution mazes first, each stem once.
    pub fn all_mazes(&self) -> Vec<NamedMaze> {
        let mut all = self.evolution_mazes.clone();
        for m in &self.test_mazes {
            if !all.iter().any(|e| e.stem == m.stem) {
                all.push(m.clone());
            }
        }
        all
    }

    /// Loads a config file (or the bundled paper config when `None`), applies overrides and
    /// loads its mazes.
    ///
    /// # Errors
    /// A [`ConfigError`] naming the file and the problem.
    pub fn load(path: Option<&Path>, overrides: &Overrides) -> Result<Self, ConfigError> {
        let (mut config, source) = match path {
            Some(p) => (
                ExperimentConfig::load_file(p)?,
                ConfigSource::File(p.to_owned()),
            ),
            None => (ExperimentConfig::paper(), ConfigSource::Bundled),
        };
        let mut problems = overrides.problems();
        // A maze file given by `--maze` is the command line's: a bad one is said to be the
        // flag's, not the configuration's it replaces.
        if let Some(m) = &overrides.maze
            && crate::experiment::bundled::maze_json(&m.display().to_string()).is_none()
            && let Err(e) = crate::model::maze::Maze::load(m)
        {
            problems.push(format!("--maze: {e}"));
        }
        if !problems.is_empty() {
            return Err(ConfigError::Invalid {
                source_of: ConfigSource::CommandLine,
                problems,
            });
        }
        config.apply(overrides);
        Self::from_config(config, source)
    }

    /// Checks a configuration and loads its mazes; `source` names it in errors and gives the
    /// folder relative maze paths start from.
    ///
    /// # Errors
    /// A [`ConfigError`].
    pub fn from_config(
        config: ExperimentConfig,
        source: ConfigSource,
    ) -> Result<Self, ConfigError> {
        let problems = config.problems();
        if !problems.is_empty() {
            return Err(ConfigError::Invalid {
                source_of: source,
                problems,
            });
        }
        let t = config.episode.time_limit_secs;
        let load_all = |refs: &[String]| -> Result<Vec<NamedMaze>, ConfigError> {
            refs.iter()
                .map(|r| {
                    resolve_maze(r, source.base_dir(), t).map_err(|error| ConfigError::Maze {
                        source_of: source.clone(),
                        error,
                    })
                })
                .collect()
        };
        let evolution_mazes = load_all(&config.evolution.mazes)?;
        let test_mazes = if config.robustness.enabled {
            load_all(&config.robustness.mazes)?
        } else {
            Vec::new()
        };
        Ok(Self::assemble(config, source, evolution_mazes, test_mazes))
    }
}

/// The 64-bit FNV-1a hash: simple, stable across platforms and versions.
fn fnv1a64(bytes: &[u8]) -> u64 {
    const OFFSET: u64 = 0xcbf2_9ce4_8422_2325;
    const PRIME: u64 = 0x0000_0100_0000_01b3;
    bytes
        .iter()
        .fold(OFFSET, |h, &b| (h ^ u64::from(b)).wrapping_mul(PRIME))
}
