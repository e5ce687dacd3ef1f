//! The console front-end's shared pieces: exit codes and the one mapping of a session's errors to them, warnings on stderr, the signal handler, and running an open session to its end with progress and the paper's tables.

use std::path::Path;
use std::sync::Arc;
use std::time::Instant;

use indicatif::{ProgressBar, ProgressStyle};

use crate::experiment::runner::{Event, RunOptions};
use crate::model::evo::RunControl;
use crate::output::report;
use crate::session::{Notice, Progress, Session, SessionError};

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

impl Exit {
    /// The exit code of a session's error: bad input, or a failure while running.
    pub fn of(error: &SessionError) -> Self {
        match error {
            SessionError::BadInput(_) => Self::BadInput,
            SessionError::Failed(_) => Self::Failed,
        }
    }

    /// As a process exit code.
    pub fn code(self) -> std::process::ExitCode {
        std::process::ExitCode::from(self as u8)
    }
}

/// Prints a session's error and gives its exit code: the one place errors become exits.
pub fn fail(error: &SessionError) -> Exit {
    eprintln!("error: {error}");
    Exit::of(error)
}

/// Prints a problem with the input and gives [`Exit::BadInput`].
pub fn bad_input(message: &dyn std::fmt::Display) -> Exit {
    eprintln!("error: {message}");
    Exit::BadInput
}

/// Prints a session's warning (other notices are the caller's).
pub fn warn(notice: Notice<'_>) {
    if let Notice::Warning(w) = notice {
        eprintln!("warning: {w}");
    }
}

/// Ctrl-C (or SIGTERM, SIGHUP: a Slurm preemption) stops after the current generation or
/// robustness batch, with everything written; a second one stops at once (the checkpoints
/// let `--resume` continue either way).
pub fn install_signal_handler(control: &Arc<RunControl>, dir: &Path) {
    let control = control.clone();
    let dir = dir.display().to_string();
    let signals = std::sync::atomic::AtomicU32::new(0);
    if let Err(e) = ctrlc::set_handler(move || {
        if signals.fetch_add(1, std::sync::atomic::Ordering::SeqCst) == 0 {
            eprintln!(
                "\nstopping after the current generation or robustness batch… (again to stop at once; --resume '{dir}' continues)"
            );
            control.stop();
        } else {
            eprintln!("\nstopped at once; --resume '{dir}' continues from the last checkpoint");
            std::process::exit(Exit::Interrupted as i32);
        }
    }) {
        eprintln!("warning: Ctrl-C will not stop cleanly: {e}");
    }
}

/// Runs an open session to its end with a progress bar (lines with `quiet`), signals handled,
/// and prints the tables; the exit code says how it ended.
pub fn run_session(session: Session, dir: &Path, quiet: bool) -> Exit {
    let control = Arc::new(RunControl::default());
    install_signal_handler(&control, dir);
    let experiment = session.experiment();
    let testing = experiment.config.robustness.enabled;
    let mut progress = Progress::new(experiment);
    let bar = if quiet {
        ProgressBar::hidden()
    } else {
        ProgressBar::new(progress.total_reports as u64)
    };
    bar.set_style(
        ProgressStyle::with_template(
            "{elapsed_precise} [{bar:30}] {pos}/{len} generations, ETA {eta} {msg}",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar())
        .progress_chars("=> "),
    );
    let started = Instant::now();
    let result = session.run(&control, RunOptions::default(), |notice| {
        let Notice::Event(event) = notice else {
            bar.suspend(|| warn(notice));
            return;
        };
        progress.apply(event, testing);
        match event {
            Event::Generation(g) => {
                bar.inc(1);
                bar.set_message(format!(
                    "run {} gen {} · {} evaluations · best F1 {:.1}",
                    g.run,
                    g.generation,
                    progress.total_evaluations(),
                    progress.best_f1
                ));
                if quiet && g.generation % 10 == 0 {
                    eprintln!(
                        "run {} generation {} evaluations {} best F1 {:.2}",
                        g.run, g.generation, g.evaluations, progress.best_f1
                    );
                }
            }
            Event::Robustness(_) => bar.set_message("robustness tests done"),
            Event::Validated(v) => {
                let line = format!(
                    "run {}: front of {} chosen from {} on {} validation mazes",
                    v.run,
                    v.front.len(),
                    v.candidates,
                    v.mazes
                );
                if quiet {
                    eprintln!("{line}");
                } else {
                    bar.set_message(line);
                }
            }
            Event::RunFinished { .. } | Event::RunStarted { .. } => {
                if progress.testing && !quiet {
                    bar.set_message("robustness tests…");
                }
            }
        }
    });
    bar.finish_and_clear();
    let finished = match result {
        Ok(f) => f,
        Err(e) => return fail(&e),
    };
    let outcome = &finished.outcome;
    if let Some(summary) = &finished.summary {
        println!("\n{}", report::global_front_markdown(summary));
    }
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
