//! The command line (clap): GUI by default, `--headless` for CI and servers, `check-maze` for maze files.

use std::path::PathBuf;

use clap::{Parser, Subcommand};

use crate::experiment::config::{AlgorithmName, Overrides};
use crate::output::rerun_log::Destination;
use crate::session::Launch;

/// Evolve neural RF-homing controllers for a Khepera-like robot with Pareto optimisation.
#[derive(Parser, Debug, Clone, Default)]
#[command(name = "rf-homing", version, about)]
pub struct Cli {
    /// What to do besides running an experiment.
    #[command(subcommand)]
    pub command: Option<Command>,
    /// Run the experiment with no window and no GPU.
    #[arg(long)]
    pub headless: bool,
    /// Open the window and start evolving at once.
    #[arg(long, conflicts_with = "headless")]
    pub run: bool,
    /// Experiment file (TOML); default: the bundled paper protocol (assets/experiments/paper.toml).
    #[arg(long, value_name = "FILE.toml")]
    pub config: Option<PathBuf>,
    /// Override the number of runs.
    #[arg(long)]
    pub runs: Option<usize>,
    /// Override the number of generations.
    #[arg(long)]
    pub generations: Option<usize>,
    /// Override the population size.
    #[arg(long)]
    pub population: Option<usize>,
    /// Override the seed.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Override the evolution maze (a maze JSON file or a bundled name).
    #[arg(long, value_name = "FILE")]
    pub maze: Option<PathBuf>,
    /// Override the algorithm.
    #[arg(long, value_enum)]
    pub algorithm: Option<AlgorithmName>,
    /// Evaluation threads (0: every core).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Seed every run's initial population with an earlier results folder's global front (the
    /// rest random): incremental evolution and curricula.
    #[arg(long, value_name = "RESULTS_DIR")]
    pub init_from: Option<PathBuf>,
    /// Results folder (default: results/<experiment name>); it must be empty or new.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Continue the interrupted experiment in DIR from its checkpoints (the results end
    /// bit-identical to an uninterrupted run). A --config given must be the same experiment.
    #[arg(long, value_name = "DIR", conflicts_with_all = ["out", "force"])]
    pub resume: Option<PathBuf>,
    /// Choose and test the finished experiment in DIR again under this configuration's
    /// [evolution.validation] and [robustness], from DIR's checkpoints, without evolving again:
    /// the results, in --out, are those a fresh run of this configuration gives (but the wall
    /// time). Everything else must be DIR's experiment (its seed too: --seed).
    #[arg(long, value_name = "DIR", requires = "headless", conflicts_with_all = ["resume", "shard", "init_from"])]
    pub revalidate: Option<PathBuf>,
    /// Clear the results folder first if it holds an earlier experiment.
    #[arg(long)]
    pub force: bool,
    /// Run only shard I of N (0-based): runs I, I+N, I+2N… with the seeds they have in the
    /// whole experiment, and their controllers' robustness tests; `merge` joins the shards.
    #[arg(long, value_name = "I/N", value_parser = crate::experiment::runner::ShardSpec::parse, conflicts_with = "resume")]
    pub shard: Option<crate::experiment::runner::ShardSpec>,
    /// Save the Rerun recording to this file.
    #[arg(long, value_name = "FILE.rrd")]
    pub rerun_save: Option<PathBuf>,
    /// Stream to a local Rerun viewer, starting one if none runs.
    #[arg(long)]
    pub rerun_spawn: bool,
    /// Stream to a Rerun viewer at URL (default: the local one).
    #[arg(long, value_name = "URL", num_args = 0..=1, default_missing_value = "")]
    pub rerun_connect: Option<String>,
    /// No progress bar (for logs).
    #[arg(long, short)]
    pub quiet: bool,
}

/// Arguments that do not go together.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum CliError {
    /// More than one place for the Rerun recording.
    #[error("choose one of --rerun-save, --rerun-spawn and --rerun-connect")]
    RerunDestinations,
}

impl clap::ValueEnum for AlgorithmName {
    fn value_variants<'a>() -> &'a [Self] {
        &Self::ALL
    }

    fn to_possible_value(&self) -> Option<clap::builder::PossibleValue> {
        Some(clap::builder::PossibleValue::new(self.as_str()).help(self.label()))
    }
}

/// Subcommands.
#[derive(Subcommand, Debug, Clone)]
pub enum Command {
    /// Validate maze files; exits non-zero naming each bad one.
    CheckMaze {
        /// Maze JSON files.
        #[arg(required = true)]
        files: Vec<PathBuf>,
    },
    /// Generate valid, solvable random mazes (JSON files and a PNG contact sheet).
    GenerateMazes(crate::frontend::generate::GenerateArgs),
    /// The robustness protocol on a results folder's fronts or on controller files, in any
    /// mazes, without evolving again.
    Evaluate(crate::frontend::evaluate::EvaluateArgs),
    /// Merge shard folders into one experiment's results (bit-identical to one machine), or a
    /// sweep's job folders into one folder per setting and a sweep report.
    Merge(crate::frontend::cluster::MergeArgs),
    /// Plan or run the jobs of a parameter sweep ([sweep] table × shards).
    #[command(subcommand)]
    Sweep(crate::frontend::cluster::SweepCommand),
    /// Export a controller's network for a robot: C (a .c and a .h, C99, no heap) or ONNX.
    Export(crate::frontend::export::ExportArgs),
}

impl Cli {
    /// The overrides it carries.
    pub fn overrides(&self) -> Overrides {
        Overrides {
            runs: self.runs,
            generations: self.generations,
            population: self.population,
            seed: self.seed,
            maze: self.maze.clone(),
            algorithm: self.algorithm,
            threads: self.threads,
            init_from: self.init_from.clone(),
        }
    }

    /// Where Rerun data should go, if anywhere.
    ///
    /// # Errors
    /// When more than one destination is given.
    pub fn rerun_destination(&self) -> Result<Option<Destination>, CliError> {
        let mut d = Vec::new();
        if let Some(p) = &self.rerun_save {
            d.push(Destination::Save(p.clone()));
        }
        if self.rerun_spawn {
            d.push(Destination::Spawn);
        }
        if let Some(url) = &self.rerun_connect {
            d.push(Destination::Connect((!url.is_empty()).then(|| url.clone())));
        }
        if d.len() > 1 {
            return Err(CliError::RerunDestinations);
        }
        Ok(d.pop())
    }

    /// What the front-ends are asked to do.
    ///
    /// # Errors
    /// Conflicting arguments.
    pub fn launch(&self) -> Result<Launch, CliError> {
        Ok(Launch {
            config: self.config.clone(),
            overrides: self.overrides(),
            rerun: self.rerun_destination()?,
            start: self.run,
        })
    }
}
