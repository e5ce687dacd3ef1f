//! Headless mode: runs an experiment with no window and no GPU, with progress on stderr, the Rerun recording, results on disk, and Ctrl-C handled between generations.

use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;

use indicatif::{ProgressBar, ProgressStyle};

use crate::cli::Cli;
use crate::config::Experiment;
use crate::evo::RunControl;
use crate::experiment::{self, Event};
use crate::report;
use crate::rerun_log::{Destination, RerunLogger, check_save_path};
use crate::results::ResultsWriter;

/// How a headless run ended, as an exit code.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Exit {
    /// Finished.
    Done = 0,
    /// Something failed while running.
    Failed = 1,
    /// Bad input: config, maze, arguments.
    BadInput = 2,
    /// Stopped by Ctrl-C, results written.
    Interrupted = 130,
}

/// The results folder for an experiment.
pub fn out_dir(cli: &Cli, experiment: &Experiment) -> PathBuf {
    cli.out
        .clone()
        .unwrap_or_else(|| PathBuf::from("results").join(&experiment.config.name))
}

/// Loads the experiment named by the command line, or says why not.
///
/// # Errors
/// The config's error message.
pub fn load_experiment(cli: &Cli) -> Result<Experiment, String> {
    Experiment::load(cli.config.as_deref(), &cli.overrides()).map_err(|e| e.to_string())
}

/// Opens the Rerun recording the command line asks for. A viewer that cannot be reached is a
/// warning; a file that cannot be created is an error.
///
/// # Errors
/// Bad `--rerun-*` arguments or an uncreatable file.
pub fn open_logger(cli: &Cli) -> Result<Option<RerunLogger>, String> {
    let destinations = cli.rerun_destinations();
    if destinations.len() > 1 {
        return Err("choose one of --rerun-save, --rerun-spawn and --rerun-connect".to_owned());
    }
    let Some(d) = destinations.into_iter().next() else {
        return Ok(None);
    };
    if let Destination::Save(p) = &d {
        check_save_path(p).map_err(|e| e.to_string())?;
    }
    match RerunLogger::new(&d) {
        Ok(l) => Ok(Some(l)),
        Err(e) => match d {
            Destination::Save(p) => Err(format!("--rerun-save '{}': {e}", p.display())),
            _ => {
                eprintln!(
                    "warning: no Rerun viewer reached ({e}); going on without live streaming"
                );
                Ok(None)
            }
        },
    }
}

/// Runs headless mode end to end.
pub fn run(cli: &Cli) -> Exit {
    let experiment = match load_experiment(cli) {
        Ok(e) => e,
        Err(msg) => {
            eprintln!("error: {msg}");
            return Exit::BadInput;
        }
    };
    let logger = match open_logger(cli) {
        Ok(l) => l,
        Err(msg) => {
            eprintln!("error: {msg}");
            return Exit::BadInput;
        }
    };
    let dir = out_dir(cli, &experiment);
    let mut writer = match ResultsWriter::create(&dir) {
        Ok(w) => w,
        Err(e) => {
            eprintln!("error: {e}");
            return Exit::BadInput;
        }
    };
    let control = Arc::new(RunControl::default());
    {
        let control = control.clone();
        if let Err(e) = ctrlc::set_handler(move || {
            eprintln!("\nCtrl-C: stopping after the current generation…");
            control.stop();
        }) {
            eprintln!("warning: Ctrl-C will not stop cleanly: {e}");
        }
    }
    if let Some(l) = &logger
        && let Err(e) = l.log_mazes(&experiment.all_mazes())
    {
        eprintln!("warning: Rerun: {e}");
    }
    let cfg = &experiment.config;
    let total = (cfg.runs * (cfg.generations + 1)) as u64;
    let bar = if cli.quiet {
        ProgressBar::hidden()
    } else {
        ProgressBar::new(total)
    };
    bar.set_style(
        ProgressStyle::with_template(
            "{elapsed_precise} [{bar:30}] {pos}/{len} generations, ETA {eta} {msg}",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar())
        .progress_chars("=> "),
    );
    let started = Instant::now();
    let evolution_stem = experiment
        .evolution_mazes
        .first()
        .map_or_else(String::new, |m| m.stem.clone());
    let mut best_f1 = f64::NEG_INFINITY;
    let mut evaluations = vec![0u64; cfg.runs];
    let mut log_failed = false;
    let result = experiment::run(&experiment, &control, |event| {
        if let Some(l) = &logger
            && let Err(e) = l.log_event(event, &evolution_stem)
            && !log_failed
        {
            log_failed = true;
            eprintln!("warning: Rerun: {e}");
        }
        if let Err(e) = writer.on_event(event) {
            eprintln!("warning: history.csv: {e}");
        }
        match event {
            Event::Generation { run, report } => {
                evaluations[*run] = report.evaluations;
                best_f1 = report
                    .front
                    .iter()
                    .map(|m| m.objectives[0])
                    .fold(best_f1, f64::max);
                bar.inc(1);
                bar.set_message(format!(
                    "run {} gen {} · {} evaluations · best F1 {best_f1:.1}",
                    run,
                    report.generation,
                    evaluations.iter().sum::<u64>()
                ));
                if cli.quiet && report.generation % 10 == 0 {
                    eprintln!(
                        "run {run} generation {} evaluations {} best F1 {best_f1:.2}",
                        report.generation, report.evaluations
                    );
                }
            }
            Event::RunFinished { .. } | Event::RunStarted { .. } => {}
            Event::Robustness(_) => bar.set_message("robustness tests done"),
        }
        if !cli.quiet
            && matches!(event, Event::RunFinished { run } if *run + 1 == cfg.runs)
            && cfg.robustness.enabled
        {
            bar.set_message("robustness tests…");
        }
    });
    bar.finish_and_clear();
    // A failure still closes the recording, so what was logged stays readable.
    let fail = |e: &dyn std::fmt::Display, logger: Option<RerunLogger>| {
        eprintln!("error: {e}");
        if let Some(l) = logger {
            l.finish();
        }
        Exit::Failed
    };
    let outcome = match result {
        Ok(o) => o,
        Err(e) => return fail(&e, logger),
    };
    let summary = match writer.finish(&experiment, &outcome) {
        Ok(s) => s,
        Err(e) => return fail(&e, logger),
    };
    if let Some(l) = logger {
        if let Err(e) = l.log_outcome(&outcome) {
            eprintln!("warning: Rerun: {e}");
        }
        l.finish();
    }
    let figures = crate::figures::write_all(&dir, &experiment, &outcome).unwrap_or_else(|e| {
        eprintln!("warning: figures: {e}");
        Vec::new()
    });
    let figure_refs: Vec<(&str, &str)> = figures
        .iter()
        .map(|(a, b)| (a.as_str(), b.as_str()))
        .collect();
    if let Err(e) = report::write_report(&dir, &summary, &figure_refs) {
        eprintln!("warning: REPORT.md: {e}");
    }
    println!("\n{}", report::global_front_markdown(&summary));
    if let Some(r) = &outcome.robustness {
        println!(
            "Robustness (the paper's Table 3):\n\n{}",
            report::robustness_markdown(r)
        );
    }
    println!(
        "{} episodes in {:.1} s ({:.0} episodes/s); results in {}",
        outcome.episodes,
        started.elapsed().as_secs_f64(),
        outcome.episodes as f64 / started.elapsed().as_secs_f64().max(1e-9),
        dir.display()
    );
    if outcome.interrupted {
        Exit::Interrupted
    } else {
        Exit::Done
    }
}
