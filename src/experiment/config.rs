//! Experiment configuration: the TOML file of headless mode and the GUI (algorithm and parameters, mazes, trials, noise, time limit, runs, seed), validated with errors that name the file and the key.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use serde::{Deserialize, Serialize};

use crate::experiment::task::Aggregate;
use crate::model::evo::AlgorithmConfig;
use crate::model::evo::nsga2::Nsga2Params;
use crate::model::evo::pde::PdeParams;
use crate::model::maze::{Maze, MazeError};
use crate::model::robot::NoiseConfig;

/// The bounds of every size, count and time an experiment accepts, checked before anything
/// starts; the GUI's fields use the same ranges. With the maze bounds
/// ([`crate::model::maze::bounds`]) they keep any accepted configuration within memory and
/// within days, not centuries, of CPU (the message of a value beyond them says what it
/// would cost).
pub mod bounds {
    use std::ops::RangeInclusive;

    /// Independent runs.
    pub const RUNS: RangeInclusive<usize> = 1..=10_000;
    /// Generations per run after the initial population.
    pub const GENERATIONS: RangeInclusive<usize> = 1..=100_000;
    /// Population size (PDE needs at least 4; NSGA-II an even number of at least 4).
    pub const POPULATION: RangeInclusive<usize> = 4..=10_000;
    /// Robustness trials per controller and maze.
    pub const TRIALS: RangeInclusive<usize> = 1..=1_000;
    /// Evaluation threads (0: every core).
    pub const THREADS: RangeInclusive<usize> = 0..=1_024;
    /// Runs evolved side by side.
    pub const CONCURRENT_RUNS: RangeInclusive<usize> = 1..=64;
    /// Mazes per evaluation or in the robustness tests.
    pub const MAZES: RangeInclusive<usize> = 1..=64;
    /// PDE's children tried per slot.
    pub const CHILD_ATTEMPTS: RangeInclusive<u32> = 1..=100;
    /// Control steps per kept trajectory pose.
    pub const TRAJECTORY_STRIDE_STEPS: RangeInclusive<usize> = 1..=100_000;
    /// The time-limit override, simulated seconds (the mazes' own bound).
    pub const TIME_LIMIT_SECS: RangeInclusive<f64> = crate::model::maze::bounds::TIME_LIMIT_SECS;
    /// Relative wheel slip (Webots' default 0.1; 1 is a wheel that may stop or double).
    pub const WHEEL_SLIP_REL: RangeInclusive<f64> = 0.0..=1.0;
    /// The progress bonus' weight, in F1 points (F1 itself is at most about 1,560).
    pub const PROGRESS_BONUS: RangeInclusive<f64> = 0.0..=10_000.0;
    /// Generated training mazes per evaluation.
    pub const GENERATED_MAZES: RangeInclusive<usize> = 1..=16;
    /// The floor of switched-on hidden neurons (at most every one of the network's).
    pub const MIN_HIDDEN_NEURONS: RangeInclusive<usize> = 0..=crate::model::ann::MAX_HIDDEN;
    /// Episodes per maze in an evaluation.
    pub const EPISODES_PER_MAZE: RangeInclusive<usize> = 1..=100;
    /// Generated validation mazes (`evolution.validation.count`).
    pub const VALIDATION_MAZES: RangeInclusive<usize> = 1..=100;
}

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
    /// to the emitter (around walls and obstacles, [`crate::model::maze::geodesic`]) the robot covered,
    /// in [0, 1]. Beyond the paper: it gives evolution a gradient in mazes where the emitter is
    /// heard only at the end of a long way. The robustness tests never use it.
    #[serde(default)]
    pub progress_bonus: f64,
    /// What the bonus measures: `furthest` (the default: the share of the way covered by the
    /// end) or `over_time` (that share averaged over the episode: getting there sooner
    /// scores more).
    #[serde(default, skip_serializing_if = "is_default")]
    pub progress_measure: super::task::ProgressMeasure,
    /// Episodes per maze in each evaluation, each with its own noise (1, the default: the
    /// paper's one episode). F1 is then aggregated over every episode (`aggregate`), so that a
    /// controller is kept for what it does, not for one lucky episode; it costs as many times
    /// the evaluations.
    #[serde(default = "one", skip_serializing_if = "is_one")]
    pub episodes_per_maze: usize,
    /// Generated training mazes (domain randomisation), beside or instead of `mazes`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub generated: Option<GeneratedTraining>,
    /// Model selection after evolution: each run's final front drawn afresh from its last
    /// population on generated validation mazes (`None`, the default: the paper's front, on
    /// training F1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub validation: Option<ValidationSettings>,
    /// An earlier results folder whose global front seeds every run's initial population (the
    /// rest random): incremental evolution, curricula (relative to the config file).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub init_from: Option<String>,
}

/// Generated training mazes: every evaluation runs in `count` mazes drawn from the run's own
/// seeded stream, drawn afresh every `resample_every` generations (the population is then
/// evaluated again in the new sample, so that survivors and children compare on the same
/// mazes; those evaluations are counted). The same seed gives the same mazes for any thread
/// count.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GeneratedTraining {
    /// Mazes per evaluation (K).
    pub count: usize,
    /// Generations between two samples (k).
    pub resample_every: usize,
    /// What to generate (kind, size, time limit…); the experiment's `episode.time_limit_secs`
    /// overrides its time limit when set.
    #[serde(default)]
    pub spec: crate::model::maze::generate::GeneratorSpec,
}

/// Validation mazes ([`crate::experiment::validation`], whose module doc has the rule): after a
/// run's last generation its candidates (the last population, and the hall of fame's others)
/// drive in `count` generated mazes that no run trains on (the same for every run, drawn from
/// the experiment's seed) and, with `with_training_mazes`, in the named training mazes; the
/// run's final front is the candidates' non-dominated set on (validation success, F2). It
/// costs (`count` + named mazes) × `episodes_per_maze` episodes per candidate, once per run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ValidationSettings {
    /// Validation mazes.
    pub count: usize,
    /// Episodes per validation maze (default 1).
    #[serde(default = "one", skip_serializing_if = "is_one")]
    pub episodes_per_maze: usize,
    /// Also validate every member of the run's front at each k-th generation (a hall of
    /// fame, kept in the checkpoints), not only the last population (0, the default).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub hall_of_fame_every: usize,
    /// Validate in the named training mazes (`evolution.mazes`) too, beside the generated
    /// ones, so that the chosen controllers still do what they were evolved for: a member's
    /// validation success is then the lower of its success in the generated mazes and in the
    /// named ones (default false).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub with_training_mazes: bool,
    /// What to generate (kind, size, time limit…); the experiment's `episode.time_limit_secs`
    /// overrides its time limit when set.
    #[serde(default)]
    pub spec: crate::model::maze::generate::GeneratorSpec,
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

/// The controller evolved.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerSettings {
    /// `feedforward` (the paper's, the default), `recurrent` (Elman-style memory: each
    /// hidden neuron also sees every hidden neuron's last output) or `ctrnn` (the same links,
    /// continuous-time neurons with evolved time constants of 1–300 control steps).
    #[serde(default)]
    pub kind: crate::model::brain::NetworkKind,
    /// The fewest hidden neurons a controller may have switched on (0, the default, allows
    /// the empty network, which drives at constant wheel speeds; the paper's Table 2 starts at
    /// one neuron, as if it excluded empty networks). A new genome with fewer is repaired
    /// before it is evaluated: the switched-off neurons with the largest output weights are
    /// switched on (`HomingTask::repair`), so F2 counts what the network uses.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub min_hidden_neurons: usize,
    /// Direct input → output links beside the hidden layer (`model::recurrent`'s module doc;
    /// a recurrent or CTRNN network only; false, the default: the paper's layers). F2 still
    /// counts the hidden neurons only.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub direct_links: bool,
}

fn is_default<T: Default + PartialEq>(v: &T) -> bool {
    *v == T::default()
}

fn is_zero(n: &usize) -> bool {
    *n == 0
}

fn one() -> usize {
    1
}

fn is_one(n: &usize) -> bool {
    *n == 1
}

impl ControllerSettings {
    /// Whether it is the paper's (then it is left out of the files it would otherwise
    /// change).
    pub fn is_paper(&self) -> bool {
        self.kind.is_feed_forward() && self.min_hidden_neurons == 0 && !self.direct_links
    }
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
    crate::model::sim::episode::DEFAULT_TRAJECTORY_STRIDE_STEPS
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
    /// The controller (default: the paper's feed-forward network).
    #[serde(default, skip_serializing_if = "ControllerSettings::is_paper")]
    pub controller: ControllerSettings,
    /// Behavioural diversity as a third objective (novelty against the population and an
    /// archive); absent: the paper's two objectives.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub novelty: Option<crate::model::evo::novelty::NoveltySettings>,
}

/// Where a configuration came from, as error messages name it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ConfigSource {
    /// A TOML file.
    File(PathBuf),
    /// The bundled paper configuration (no file given).
    Bundled,
    /// The settings edited in the GUI.
    Settings,
    /// The command line's overrides.
    CommandLine,
}

impl ConfigSource {
    /// The folder relative paths in it are resolved against: the file's own folder.
    pub fn base_dir(&self) -> Option<&Path> {
        match self {
            Self::File(p) => Some(p.parent().unwrap_or(Path::new(""))),
            Self::Bundled | Self::Settings | Self::CommandLine => None,
        }
    }
}

impl std::fmt::Display for ConfigSource {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::File(p) => write!(f, "config file '{}'", p.display()),
            Self::Bundled => write!(
                f,
                "the bundled paper configuration (assets/experiments/paper.toml)"
            ),
            Self::Settings => write!(f, "the experiment settings"),
            Self::CommandLine => write!(f, "the command line"),
        }
    }
}

/// A configuration that could not be used; the message names the file and the key.
#[derive(Debug, thiserror::Error)]
pub enum ConfigError {
    /// Unreadable file.
    #[error("{source_of}: cannot read it: {error}")]
    Io {
        /// The file.
        source_of: ConfigSource,
        /// Why.
        error: std::io::Error,
    },
    /// Not valid TOML for an experiment (syntax, unknown keys, wrong types).
    #[error("{source_of}: {message}")]
    Parse {
        /// The file.
        source_of: ConfigSource,
        /// What the parser said, with the key and position.
        message: String,
    },
    /// A value out of range.
    #[error("{source_of}: {}", problems.join("; "))]
    Invalid {
        /// The file.
        source_of: ConfigSource,
        /// Each problem, naming its key.
        problems: Vec<String>,
    },
    /// A maze it names is bad.
    #[error("{source_of}: {error}")]
    Maze {
        /// The config file.
        source_of: ConfigSource,
        /// The maze's own error (naming the maze file).
        error: MazeError,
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

impl ExperimentConfig {
    /// A generator spec as the experiment uses it: with the episode's time limit
    /// (`episode.time_limit_secs`), when set, instead of its own (generated training mazes
    /// and validation mazes alike).
    pub fn generator_spec(
        &self,
        mut spec: crate::model::maze::generate::GeneratorSpec,
    ) -> crate::model::maze::generate::GeneratorSpec {
        if let Some(t) = self.episode.time_limit_secs {
            spec.time_limit_secs = t;
        }
        spec
    }

    /// Parses TOML; `source` names it in errors.
    ///
    /// # Errors
    /// A [`ConfigError::Parse`] naming the file and the key.
    pub fn from_toml_str(text: &str, source: &ConfigSource) -> Result<Self, ConfigError> {
        toml::from_str(text).map_err(|e| ConfigError::Parse {
            source_of: source.clone(),
            message: e.to_string().trim_end().replace('\n', "\n  "),
        })
    }

    /// Reads and parses a TOML file (its values are checked by [`Experiment::from_config`]).
    ///
    /// # Errors
    /// A [`ConfigError`] naming the file.
    pub fn load_file(path: &Path) -> Result<Self, ConfigError> {
        let text = read_config_text(path)?;
        Self::from_toml_str(&text, &ConfigSource::File(path.to_owned()))
    }

    /// The bundled paper configuration.
    ///
    /// # Panics
    /// Never: the bundled file is checked by the tests.
    pub fn paper() -> Self {
        #[allow(clippy::expect_used)] // compiled-in asset, covered by tests
        Self::from_toml_str(
            crate::experiment::bundled::PAPER_TOML,
            &ConfigSource::Bundled,
        )
        .expect("bundled paper.toml parses")
    }

    /// The bundled `generalise.toml` (memory, novelty, generated mazes, validation): where the
    /// GUI takes each setting beyond the paper from when it is switched on.
    ///
    /// # Panics
    /// Never: the bundled file is checked by the tests.
    pub fn generalise() -> Self {
        #[allow(clippy::expect_used)] // compiled-in asset, covered by tests
        Self::from_toml_str(
            crate::experiment::bundled::GENERALISE_TOML,
            &ConfigSource::Bundled,
        )
        .expect("bundled generalise.toml parses")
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
        for (key, v, range) in [
            ("runs", self.runs, bounds::RUNS),
            ("generations", self.generations, bounds::GENERATIONS),
        ] {
            if !range.contains(&v) {
                let note = if v > *range.end() {
                    self.cost_note()
                } else {
                    String::new()
                };
                out.push(format!(
                    "{key} must be from {} to {}, got {v}{note}",
                    range.start(),
                    range.end()
                ));
            }
        }
        check_count(&mut out, "threads", self.threads, bounds::THREADS);
        check_count(
            &mut out,
            "concurrent_runs",
            self.concurrent_runs,
            bounds::CONCURRENT_RUNS,
        );
        let generated = self.evolution.generated.as_ref().map_or(0, |g| g.count);
        if self.evolution.mazes.is_empty() && generated == 0 {
            out.push(
                "evolution.mazes must name at least one maze (or ask for evolution.generated ones)"
                    .to_owned(),
            );
        } else {
            check_count(
                &mut out,
                "evolution.mazes (their number, generated ones included)",
                self.evolution.mazes.len() + generated,
                bounds::MAZES,
            );
        }
        if let Some(g) = &self.evolution.generated {
            check_count(
                &mut out,
                "evolution.generated.count",
                g.count,
                bounds::GENERATED_MAZES,
            );
            check_count(
                &mut out,
                "evolution.generated.resample_every",
                g.resample_every,
                1..=self.generations.max(1),
            );
            // Checked as it will be used: with the episode's time limit, when set.
            out.extend(
                self.generator_spec(g.spec)
                    .problems()
                    .into_iter()
                    .map(|p| format!("evolution.generated.spec: {p}")),
            );
        }
        if let Some(v) = &self.evolution.validation {
            check_count(
                &mut out,
                "evolution.validation.count",
                v.count,
                bounds::VALIDATION_MAZES,
            );
            check_count(
                &mut out,
                "evolution.validation.episodes_per_maze",
                v.episodes_per_maze,
                bounds::EPISODES_PER_MAZE,
            );
            check_count(
                &mut out,
                "evolution.validation.hall_of_fame_every",
                v.hall_of_fame_every,
                0..=self.generations,
            );
            out.extend(
                self.generator_spec(v.spec)
                    .problems()
                    .into_iter()
                    .map(|p| format!("evolution.validation.spec: {p}")),
            );
            if v.with_training_mazes && self.evolution.mazes.is_empty() {
                out.push(
                    "evolution.validation.with_training_mazes needs named evolution.mazes to validate in"
                        .to_owned(),
                );
            }
        }
        if self.robustness.enabled {
            check_count(
                &mut out,
                "robustness.mazes (their number)",
                self.robustness.mazes.len(),
                bounds::MAZES,
            );
            check_count(
                &mut out,
                "robustness.trials",
                self.robustness.trials,
                bounds::TRIALS,
            );
        }
        check_count(
            &mut out,
            "evolution.episodes_per_maze",
            self.evolution.episodes_per_maze,
            bounds::EPISODES_PER_MAZE,
        );
        check_real(
            &mut out,
            "evolution.progress_bonus",
            self.evolution.progress_bonus,
            bounds::PROGRESS_BONUS,
        );
        check_real(
            &mut out,
            "noise.wheel_slip_rel",
            self.noise.wheel_slip_rel,
            bounds::WHEEL_SLIP_REL,
        );
        if let Some(t) = self.episode.time_limit_secs {
            check_real(
                &mut out,
                "episode.time_limit_secs",
                t,
                bounds::TIME_LIMIT_SECS,
            );
        }
        check_count(
            &mut out,
            "episode.trajectory_stride_steps",
            self.episode.trajectory_stride_steps,
            bounds::TRAJECTORY_STRIDE_STEPS,
        );
        if let Some(n) = &self.novelty {
            out.extend(n.problems());
        }
        check_count(
            &mut out,
            "controller.min_hidden_neurons",
            self.controller.min_hidden_neurons,
            bounds::MIN_HIDDEN_NEURONS,
        );
        if self.controller.direct_links && !self.controller.kind.supports_direct_links() {
            out.push(format!(
                "controller.direct_links needs a recurrent network (kind = \"recurrent\" or \"ctrnn\"), not kind = \"{}\"",
                self.controller.kind.name()
            ));
        }
        let (key, population) = match self.algorithm {
            AlgorithmName::Pde => ("pde.population", self.pde.population),
            AlgorithmName::Nsga2 => ("nsga2.population", self.nsga2.population),
        };
        if population > *bounds::POPULATION.end() {
            out.push(format!(
                "{key} must be at most {}, got {population}{}",
                bounds::POPULATION.end(),
                self.cost_note()
            ));
        } else {
            out.extend(self.algorithm_config().problems());
        }
        if self.algorithm == AlgorithmName::Pde
            && self.pde.max_child_attempts > *bounds::CHILD_ATTEMPTS.end()
        {
            out.push(format!(
                "pde.max_child_attempts must be at most {}, got {}",
                bounds::CHILD_ATTEMPTS.end(),
                self.pde.max_child_attempts
            ));
        }
        out
    }

    /// What the experiment would cost, as a note for messages about sizes beyond their bounds.
    fn cost_note(&self) -> String {
        let population = self.algorithm_config().population() as f64;
        let attempts = match self.algorithm {
            AlgorithmName::Pde => f64::from(self.pde.max_child_attempts.max(1)),
            AlgorithmName::Nsga2 => 1.0,
        };
        let episodes = self.runs as f64
            * population
            * (1.0 + self.generations as f64 * attempts)
            * self.evolution.mazes.len().max(1) as f64
            * self.evolution.episodes_per_maze.max(1) as f64;
        // 60 s episodes cost about 2 ms of one core on this project's machine (BENCHMARKS.md).
        let core_years = episodes * 2e-3 / (365.25 * 24.0 * 3600.0);
        format!(
            " (it would simulate about {episodes:.1e} episodes, some {core_years:.1e} core-years)"
        )
    }
}

/// A config file's text, bounded as every input file is; a failure names the file.
///
/// # Errors
/// [`ConfigError::Io`] when it cannot be read.
pub fn read_config_text(path: &Path) -> Result<String, ConfigError> {
    crate::model::input::read_text(path, crate::model::input::MAX_INPUT_FILE_BYTES).map_err(
        |error| ConfigError::Io {
            source_of: ConfigSource::File(path.to_owned()),
            error,
        },
    )
}

/// The 64-bit FNV-1a hash: simple, stable across platforms and versions.
fn fnv1a64(bytes: &[u8]) -> u64 {
    const OFFSET: u64 = 0xcbf2_9ce4_8422_2325;
    const PRIME: u64 = 0x0000_0100_0000_01b3;
    bytes
        .iter()
        .fold(OFFSET, |h, &b| (h ^ u64::from(b)).wrapping_mul(PRIME))
}

/// Checks a count against its bounds.
fn check_count<T: PartialOrd + std::fmt::Display>(
    out: &mut Vec<String>,
    key: &str,
    v: T,
    range: std::ops::RangeInclusive<T>,
) {
    if !range.contains(&v) {
        out.push(format!(
            "{key} must be from {} to {}, got {v}",
            range.start(),
            range.end()
        ));
    }
}

/// Checks a real value against its bounds (NaN and infinities are out of every bound).
fn check_real(out: &mut Vec<String>, key: &str, v: f64, range: std::ops::RangeInclusive<f64>) {
    if !(v.is_finite() && range.contains(&v)) {
        out.push(format!(
            "{key} must be from {} to {}, got {v}",
            range.start(),
            range.end()
        ));
    }
}

/// Resolves a maze reference — a bundled name, or a path (relative ones against `base` when
/// given, as the config files document) — and applies a time-limit override: the one maze
/// lookup of the workbench.
///
/// # Errors
/// The maze's own error, naming its file.
pub fn resolve_maze(
    reference: &str,
    base: Option<&Path>,
    time_limit: Option<f64>,
) -> Result<NamedMaze, MazeError> {
    let (stem, mut maze) = if let Some(json) = crate::experiment::bundled::maze_json(reference) {
        (
            reference.to_owned(),
            Maze::from_json_str(json, Path::new(&format!("mazes/{reference}.json")))?,
        )
    } else {
        let p = Path::new(reference);
        let path = match base {
            Some(b) if p.is_relative() => b.join(p),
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
        Ok(Self {
            config,
            source,
            evolution_mazes,
            test_mazes,
            initial_genomes: Vec::new(),
        })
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
        let problems = overrides.problems();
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
        Ok(Self {
            config,
            source,
            evolution_mazes,
            test_mazes,
            initial_genomes: Vec::new(),
        })
    }
}
