//! The experiment TOML's schema: every table and key, with its defaults and its documentation, and where a configuration came from and what can go wrong with it.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::task::{Descriptor, TaskSettings};
use crate::experiment::records::Objectives;
use crate::model::evo::nsga2::Nsga2Params;
use crate::model::evo::pde::PdeParams;
use crate::model::evo::qd::{QdParams, QdSetup};
use crate::model::evo::{AlgorithmConfig, AlgorithmName};
use crate::model::maze::MazeError;
use crate::model::robot::NoiseConfig;

/// How an individual is scored when evaluated in several environments.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Aggregate {
    /// The mean F1 over the episodes (the paper has one episode: the same thing).
    #[default]
    Mean,
    /// The worst F1 over the episodes: rewards controllers that never fail.
    Min,
}

/// What the progress bonus measures.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ProgressMeasure {
    /// The share of the way covered by the episode's end (the furthest the robot got).
    #[default]
    Furthest,
    /// The share covered so far, averaged over the episode's time: the sooner the further,
    /// the more (a gradient towards speed, not only towards arriving).
    OverTime,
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
    pub progress_measure: ProgressMeasure,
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
    /// More families of generated mazes beside `spec`'s `count` (`[[evolution.generated.families]]`),
    /// each with its own count and spec: serpentines of several sizes beside the mixed 1-m
    /// layouts, say. Their mazes come after `spec`'s in each sample (empty, the default: `spec`'s
    /// alone).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub families: Vec<MazeFamily>,
}

/// A family of generated mazes (training or validation): how many, and what they are.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MazeFamily {
    /// Mazes of this family per evaluation.
    pub count: usize,
    /// What to generate (as [`GeneratedTraining::spec`], the episode's time limit overriding).
    #[serde(default)]
    pub spec: crate::model::maze::generate::GeneratorSpec,
}

/// "2 × partitions, 2 × 1 m": the count, the layout and the arena.
impl std::fmt::Display for MazeFamily {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} × {}, {} × {} m",
            self.count, self.spec.kind, self.spec.width_m, self.spec.height_m
        )
    }
}

/// Generated mazes drawn in families, as a training sample and the validation mazes both are:
/// the first spec's `count`, then each further family's, in that order — the one home of how
/// many there are and which spec each maze has.
pub trait MazeFamilies {
    /// The first family: `count` mazes of `spec`.
    fn first(&self) -> MazeFamily;

    /// The families after it (`families`).
    fn more(&self) -> &[MazeFamily];

    /// The mazes in all.
    fn total_count(&self) -> usize {
        self.first().count + self.more().iter().map(|f| f.count).sum::<usize>()
    }

    /// The spec of each maze, in order.
    fn specs(&self) -> impl Iterator<Item = crate::model::maze::generate::GeneratorSpec> + '_ {
        std::iter::once(self.first())
            .chain(self.more().iter().copied())
            .flat_map(|f| std::iter::repeat_n(f.spec, f.count))
    }
}

/// Both tables that draw mazes in families keep the first one's `count` and `spec` beside
/// their `families`.
macro_rules! maze_families {
    ($($table:ty),*) => {$(
        impl MazeFamilies for $table {
            fn first(&self) -> MazeFamily {
                MazeFamily {
                    count: self.count,
                    spec: self.spec,
                }
            }

            fn more(&self) -> &[MazeFamily] {
                &self.families
            }
        }
    )*};
}

maze_families!(GeneratedTraining, ValidationSettings);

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
    /// What to generate, as [`GeneratedTraining::spec`].
    #[serde(default)]
    pub spec: crate::model::maze::generate::GeneratorSpec,
    /// More families of validation mazes beside `spec`'s `count`
    /// (`[[evolution.validation.families]]`), each with its own count and spec: long ways in a
    /// larger arena beside the 1-m layouts, say. Their mazes come after `spec`'s (`val-<count>`
    /// on), so that `spec`'s are the same with or without them; success is over all of them
    /// together (empty, the default: `spec`'s alone).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub families: Vec<MazeFamily>,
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
    /// Which controllers are tested (and evaluated by `rf-homing evaluate`): every run's final
    /// front (the paper's protocol, the default) or the global front alone.
    #[serde(default, skip_serializing_if = "TestedControllers::is_default")]
    pub controllers: TestedControllers,
}

/// Which controllers the robustness tests take.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TestedControllers {
    /// Every controller of every run's final front, in run order (the paper's protocol).
    #[default]
    Runs,
    /// The global front alone: chosen across the runs, on validation success when the fronts
    /// were validated (`evolution.validation`), else on (F1, F2). A sharded experiment's shards
    /// test their runs' fronts and `merge` keeps the global front's trials.
    Global,
}

impl TestedControllers {
    /// Its name in files and menus.
    pub fn name(self) -> &'static str {
        match self {
            Self::Runs => "runs",
            Self::Global => "global",
        }
    }

    /// Every choice, in menu order.
    pub const ALL: [Self; 2] = [Self::Runs, Self::Global];

    fn is_default(&self) -> bool {
        *self == Self::default()
    }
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
    /// The task (absent: the paper's homing task).
    #[serde(default, skip_serializing_if = "TaskSettings::is_homing")]
    pub task: TaskSettings,
    /// What describes a behaviour, for novelty and the QD archive (absent: novelty's positions
    /// at `novelty.samples_per_episode` times, the QD algorithms' final position).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub descriptor: Option<Descriptor>,
    /// MAP-Elites' parameters (`algorithm = "map-elites"`).
    #[serde(default, skip_serializing_if = "is_default")]
    pub map_elites: QdParams,
    /// MOME's parameters (`algorithm = "mome"`).
    #[serde(default, skip_serializing_if = "is_default")]
    pub mome: QdParams,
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

    /// The bundled `generalise-pde.toml` (memory, novelty, generated mazes, validation): where
    /// the GUI takes each setting beyond the paper from when it is switched on.
    ///
    /// # Panics
    /// Never: the bundled file is checked by the tests.
    pub fn generalise_pde() -> Self {
        #[allow(clippy::expect_used)] // compiled-in asset, covered by tests
        Self::from_toml_str(
            crate::experiment::bundled::GENERALISE_PDE_TOML,
            &ConfigSource::Bundled,
        )
        .expect("bundled generalise-pde.toml parses")
    }

    /// The bundled `kheperax-me.toml` (Kheperax's MAP-Elites example): where the GUI takes
    /// Kheperax's task, policy, mazes and episode from when the task is switched to it.
    ///
    /// # Panics
    /// Never: the bundled file is checked by the tests.
    pub fn kheperax_me() -> Self {
        #[allow(clippy::expect_used)] // compiled-in asset, covered by tests
        Self::from_toml_str(
            crate::experiment::bundled::KHEPERAX_ME_TOML,
            &ConfigSource::Bundled,
        )
        .expect("bundled kheperax-me.toml parses")
    }

    /// The selected algorithm with its parameters.
    pub fn algorithm_config(&self) -> AlgorithmConfig {
        match self.algorithm {
            AlgorithmName::Pde => AlgorithmConfig::Pde(self.pde.clone()),
            AlgorithmName::Nsga2 => AlgorithmConfig::Nsga2(self.nsga2.clone()),
            AlgorithmName::MapElites => AlgorithmConfig::MapElites(self.qd_setup(&self.map_elites)),
            AlgorithmName::Mome => AlgorithmConfig::Mome(self.qd_setup(&self.mome)),
        }
    }

    /// A QD algorithm's settings with its variation's parameters (PDE's and NSGA-II's from
    /// their own tables).
    fn qd_setup(&self, params: &QdParams) -> QdSetup {
        QdSetup::resolve(params.clone(), &self.pde, &self.nsga2)
    }

    /// The QD parameters of the algorithm chosen, if it is a QD one.
    pub fn qd_params(&self) -> Option<&QdParams> {
        match self.algorithm {
            AlgorithmName::MapElites => Some(&self.map_elites),
            AlgorithmName::Mome => Some(&self.mome),
            AlgorithmName::Pde | AlgorithmName::Nsga2 => None,
        }
    }

    /// The behaviour descriptor the experiment uses: the one set, else novelty's positions,
    /// else the final position.
    pub fn descriptor(&self) -> Descriptor {
        self.descriptor.unwrap_or(match &self.novelty {
            Some(n) => Descriptor::Positions {
                samples: n.samples_per_episode,
            },
            None => Descriptor::FinalPosition,
        })
    }

    /// The objectives its runs optimise: Kheperax's fitness (and hidden neurons with on/off
    /// genes) for the Kheperax task; else the paper's two, with novelty third when it is on.
    pub fn objectives(&self) -> Objectives {
        match (&self.task, &self.novelty) {
            (TaskSettings::Kheperax(k), _) => {
                Objectives::kheperax(k.episode_steps, k.hidden_neuron_genes)
            }
            (TaskSettings::Homing, Some(_)) => Objectives::with_novelty(),
            (TaskSettings::Homing, None) => Objectives::paper(),
        }
    }
}

/// A config file's text, bounded as every input file is; a failure names the file.
///
/// # Errors
/// [`ConfigError::Io`] when it cannot be read.
pub fn read_config_text(path: &Path) -> Result<String, ConfigError> {
    crate::model::input::read_input(path).map_err(|error| ConfigError::Io {
        source_of: ConfigSource::File(path.to_owned()),
        error,
    })
}
