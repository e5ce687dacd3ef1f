//! Experiment configuration: the TOML file of headless mode and the GUI (algorithm and parameters, mazes, trials, noise, time limit, runs, seed), validated with errors that name the file and the key.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use serde::{Deserialize, Serialize};

use crate::evo::AlgorithmConfig;
use crate::evo::nsga2::Nsga2Params;
use crate::evo::pde::PdeParams;
use crate::maze::{Maze, MazeError};
use crate::robot::NoiseConfig;
use crate::task::Aggregate;

/// Which optimiser.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum AlgorithmName {
    /// The paper's Pareto-frontier Differential Evolution.
    #[default]
    Pde,
    /// NSGA-II.
    Nsga2,
}

/// Where evolution happens.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EvolutionSettings {
    /// Mazes every individual is evaluated in (one episode each): bundled names or paths.
    pub mazes: Vec<String>,
    /// How several episodes' F1 combine.
    #[serde(default)]
    pub aggregate: Aggregate,
    /// Weight of a progress bonus added to each episode's F1 (0, the default: the paper's F1).
    /// The bonus is `progress_bonus × progress`, progress being the share of the shortest way
    /// to the emitter (around walls and obstacles, [`crate::sim::geodesic`]) the robot covered,
    /// in [0, 1]. Beyond the paper: it gives evolution a gradient in mazes where the emitter is
    /// heard only at the end of a long way. The robustness tests never use it.
    #[serde(default)]
    pub progress_bonus: f64,
}

/// The robustness tests after evolution.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobustnessSettings {
    /// Mazes to test in: bundled names or paths.
    pub mazes: Vec<String>,
    /// Trials per controller and maze, each with fresh noise (the paper: 3).
    pub trials: usize,
    /// Run them at all.
    #[serde(default = "yes")]
    pub enabled: bool,
}

fn default_concurrent_runs() -> usize {
    2
}

fn yes() -> bool {
    true
}

/// Episode settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EpisodeSettings {
    /// Overrides every maze's time limit when set, seconds (the paper: 60).
    #[serde(default)]
    pub time_limit_secs: Option<f64>,
    /// Control steps per kept trajectory pose.
    #[serde(default = "default_stride")]
    pub trajectory_stride_steps: usize,
}

fn default_stride() -> usize {
    crate::sim::episode::DEFAULT_TRAJECTORY_STRIDE_STEPS
}

impl Default for EpisodeSettings {
    fn default() -> Self {
        Self {
            time_limit_secs: None,
            trajectory_stride_steps: default_stride(),
        }
    }
}

/// One experiment, as the TOML file holds it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExperimentConfig {
    /// Short name.
    pub name: String,
    /// What it is for.
    #[serde(default)]
    pub description: String,
    /// The experiment's seed; each run's seed is derived from it.
    pub seed: u64,
    /// Independent runs (the paper: 10).
    pub runs: usize,
    /// Generations per run after the initial population (the paper: 100).
    pub generations: usize,
    /// The optimiser.
    #[serde(default)]
    pub algorithm: AlgorithmName,
    /// Evaluation threads; 0 = every core. Results do not depend on it.
    #[serde(default)]
    pub threads: usize,
    /// Runs evolved at the same time, sharing the threads (keeps every core busy while one
    /// run waits at its generation's end). Results do not depend on it.
    #[serde(default = "default_concurrent_runs")]
    pub concurrent_runs: usize,
    /// PDE's parameters.
    #[serde(default)]
    pub pde: PdeParams,
    /// NSGA-II's parameters.
    #[serde(default)]
    pub nsga2: Nsga2Params,
    /// Where evolution happens.
    pub evolution: EvolutionSettings,
    /// The robustness tests.
    pub robustness: RobustnessSettings,
    /// Noise.
    #[serde(default)]
    pub noise: NoiseConfig,
    /// Episodes.
    #[serde(default)]
    pub episode: EpisodeSettings,
}

/// A configuration that could not be used; the message names the file and the key.
#[derive(Debug, thiserror::Error)]
pub enum ConfigError {
    /// Unreadable file.
    #[error("config file '{path}': cannot read it: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// Not valid TOML for an experiment (syntax, unknown keys, wrong types).
    #[error("config file '{path}': {message}")]
    Parse {
        /// The file.
        path: PathBuf,
        /// What the parser said, with the key and position.
        message: String,
    },
    /// A value out of range.
    #[error("config file '{path}': {}", problems.join("; "))]
    Invalid {
        /// The file.
        path: PathBuf,
        /// Each problem, naming its key.
        problems: Vec<String>,
    },
    /// A maze it names is bad.
    #[error("config file '{path}': {source}")]
    Maze {
        /// The config file.
        path: PathBuf,
        /// The maze's own error (naming the maze file).
        source: MazeError,
    },
}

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
}

/// A maze in use, with where it came from.
#[derive(Clone, Debug)]
pub struct NamedMaze {
    /// The file's stem (`arena`, `o-maze`, …) or the bundled name.
    pub stem: String,
    /// The maze (time limit already overridden if the config says so).
    pub maze: Arc<Maze>,
}

/// A configuration with its mazes loaded and checked: ready to run.
#[derive(Clone, Debug)]
pub struct Experiment {
    /// The configuration as used (overrides applied).
    pub config: ExperimentConfig,
    /// Where it came from (`None`: the bundled default).
    pub source: Option<PathBuf>,
    /// Evolution mazes.
    pub evolution_mazes: Vec<NamedMaze>,
    /// Robustness mazes.
    pub test_mazes: Vec<NamedMaze>,
}

impl ExperimentConfig {
    /// Parses TOML; `path` names it in errors.
    ///
    /// # Errors
    /// A [`ConfigError::Parse`] naming the file and the key.
    pub fn from_toml_str(text: &str, path: &Path) -> Result<Self, ConfigError> {
        toml::from_str(text).map_err(|e| ConfigError::Parse {
            path: path.to_owned(),
            message: e.to_string().trim_end().replace('\n', "\n  "),
        })
    }

    /// The bundled paper configuration.
    ///
    /// # Panics
    /// Never: the bundled file is checked by the tests.
    pub fn paper() -> Self {
        #[allow(clippy::expect_used)] // compiled-in asset, covered by tests
        Self::from_toml_str(
            crate::bundled::PAPER_TOML,
            Path::new("assets/experiments/paper.toml"),
        )
        .expect("bundled paper.toml parses")
    }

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
            }
        }
        if let Some(m) = &o.maze {
            self.evolution.mazes = vec![m.display().to_string()];
        }
    }

    /// The selected algorithm with its parameters.
    pub fn algorithm_config(&self) -> AlgorithmConfig {
        match self.algorithm {
            AlgorithmName::Pde => AlgorithmConfig::Pde(self.pde.clone()),
            AlgorithmName::Nsga2 => AlgorithmConfig::Nsga2(self.nsga2.clone()),
        }
    }

    /// Every out-of-range value, naming its key.
    pub fn problems(&self) -> Vec<String> {
        let mut out = Vec::new();
        if self.runs == 0 {
            out.push("runs must be at least 1".to_owned());
        }
        if self.generations == 0 {
            out.push("generations must be at least 1".to_owned());
        }
        if self.evolution.mazes.is_empty() {
            out.push("evolution.mazes must name at least one maze".to_owned());
        }
        if self.robustness.enabled && self.robustness.mazes.is_empty() {
            out.push(
                "robustness.mazes must name at least one maze (or set robustness.enabled = false)"
                    .to_owned(),
            );
        }
        if self.robustness.enabled && self.robustness.trials == 0 {
            out.push("robustness.trials must be at least 1".to_owned());
        }
        let bonus = self.evolution.progress_bonus;
        if !(bonus.is_finite() && bonus >= 0.0) {
            out.push(format!(
                "evolution.progress_bonus must be finite and ≥ 0, got {bonus}"
            ));
        }
        if !(self.noise.wheel_slip_rel.is_finite() && self.noise.wheel_slip_rel >= 0.0) {
            out.push(format!(
                "noise.wheel_slip_rel must be finite and ≥ 0, got {}",
                self.noise.wheel_slip_rel
            ));
        }
        if let Some(t) = self.episode.time_limit_secs
            && !(t.is_finite() && t > 0.0)
        {
            out.push(format!("episode.time_limit_secs must be positive, got {t}"));
        }
        if self.episode.trajectory_stride_steps == 0 {
            out.push("episode.trajectory_stride_steps must be at least 1".to_owned());
        }
        out.extend(self.algorithm_config().problems());
        out
    }
}

/// Resolves a maze reference: a bundled name, or a path relative to `base`.
fn load_maze(
    reference: &str,
    base: Option<&Path>,
    time_limit: Option<f64>,
) -> Result<NamedMaze, MazeError> {
    let (stem, mut maze) = if let Some(json) = crate::bundled::maze_json(reference) {
        (
            reference.to_owned(),
            Maze::from_json_str(json, Path::new(&format!("mazes/{reference}.json")))?,
        )
    } else {
        let p = Path::new(reference);
        let path = match base {
            Some(b) if p.is_relative() && !p.exists() => b.join(p),
            _ => p.to_owned(),
        };
        let stem = path.file_stem().map_or_else(
            || reference.to_owned(),
            |s| s.to_string_lossy().into_owned(),
        );
        (stem, Maze::load(&path)?)
    };
    if let Some(t) = time_limit {
        maze.time_limit_secs = t;
    }
    Ok(NamedMaze {
        stem,
        maze: Arc::new(maze),
    })
}

impl Experiment {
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
        let (mut config, shown) = match path {
            Some(p) => {
                let text = std::fs::read_to_string(p).map_err(|source| ConfigError::Io {
                    path: p.to_owned(),
                    source,
                })?;
                (ExperimentConfig::from_toml_str(&text, p)?, p.to_owned())
            }
            None => (
                ExperimentConfig::paper(),
                PathBuf::from("assets/experiments/paper.toml"),
            ),
        };
        config.apply(overrides);
        Self::from_config(config, path.map(Path::to_owned), &shown)
    }

    /// Checks a configuration and loads its mazes; `shown` names it in errors.
    ///
    /// # Errors
    /// A [`ConfigError`].
    pub fn from_config(
        config: ExperimentConfig,
        source: Option<PathBuf>,
        shown: &Path,
    ) -> Result<Self, ConfigError> {
        let problems = config.problems();
        if !problems.is_empty() {
            return Err(ConfigError::Invalid {
                path: shown.to_owned(),
                problems,
            });
        }
        let base = source.as_deref().and_then(Path::parent);
        let t = config.episode.time_limit_secs;
        let load_all = |refs: &[String]| -> Result<Vec<NamedMaze>, ConfigError> {
            refs.iter()
                .map(|r| {
                    load_maze(r, base, t).map_err(|source| ConfigError::Maze {
                        path: shown.to_owned(),
                        source,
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
        Ok(Self {
            config,
            source,
            evolution_mazes,
            test_mazes,
        })
    }
}
