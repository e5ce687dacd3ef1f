//! The command line (clap): GUI by default, `--headless` for CI and servers, `check-maze` for maze files.

use std::path::PathBuf;

use clap::{Parser, Subcommand};

use crate::config::{AlgorithmName, Overrides};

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
    /// Results folder (default: results/<experiment name>).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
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

/// Subcommands.
#[derive(Subcommand, Debug, Clone)]
pub enum Command {
    /// Validate maze files; exits non-zero naming each bad one.
    CheckMaze {
        /// Maze JSON files.
        #[arg(required = true)]
        files: Vec<PathBuf>,
    },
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
        }
    }

    /// Where Rerun data should go, if anywhere.
    pub fn rerun_destinations(&self) -> Vec<crate::rerun_log::Destination> {
        use crate::rerun_log::Destination;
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
        d
    }
}
