//! Headless mode: runs an experiment session with no window and no GPU — progress on stderr, the Rerun recording, results on disk, Ctrl-C handled between generations — and prints the paper's tables.

use std::path::PathBuf;

use super::cli::Cli;
use super::console::{Exit, bad_input, run_session, warn};
use crate::experiment::config::Experiment;
use crate::session::{Expected, OutMode, Session, Sinks};

/// The results folder for an experiment.
pub fn out_dir(cli: &Cli, experiment: &Experiment) -> PathBuf {
    cli.out
        .clone()
        .unwrap_or_else(|| PathBuf::from("results").join(&experiment.config.name))
}

/// Runs headless mode end to end.
pub fn run(cli: &Cli) -> Exit {
    let launch = match cli.launch() {
        Ok(l) => l,
        Err(msg) => return bad_input(&msg),
    };
    let (session, dir) = if let Some(dir) = &cli.resume {
        // The folder's own experiment; a config named as well must be the same one.
        let mut others = launch.overrides.clone();
        others.threads = None;
        let expected = if launch.config.is_some() || others != Default::default() {
            match launch.experiment() {
                Ok(e) => Some(e),
                Err(e) => return bad_input(&e),
            }
        } else {
            None
        };
        let threads = launch.overrides.threads;
        let expected = Expected {
            experiment: expected.as_ref(),
            shard: None,
        };
        match Session::resume(dir, expected, threads, launch.rerun.as_ref(), warn) {
            Ok(s) => (s, dir.clone()),
            Err(e) => return bad_input(&e),
        }
    } else {
        let experiment = match launch.experiment() {
            Ok(e) => e,
            Err(e) => return bad_input(&e),
        };
        let dir = out_dir(cli, &experiment);
        let sinks = Sinks {
            out_dir: Some(dir.clone()),
            rerun: launch.rerun,
            mode: if cli.force {
                OutMode::Force
            } else {
                OutMode::Fresh
            },
            shard: cli.shard,
            sweep: None,
        };
        let session = match &cli.revalidate {
            Some(source) => Session::revalidate(source, experiment, &sinks, warn),
            None => Session::open(experiment, &sinks, warn),
        };
        match session {
            Ok(s) => (s, dir),
            Err(e) => return bad_input(&e),
        }
    };
    run_session(session, &dir, cli.quiet)
}
