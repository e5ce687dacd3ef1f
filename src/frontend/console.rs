//! The console front-end's shared pieces: exit codes and the one mapping of a session's errors to them, warnings on stderr, the signal handler, and running an open session to its end with progress and the paper's tables.

use std::path::Path;
use std::sync::atomic::{AtomicU32, Ordering};
use std::sync::{Arc, Mutex, OnceLock, PoisonError};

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
            SessionError::Interrupted(_) => Self::Interrupted,
        }
    }

    /// As a process exit code.
    pub fn code(self) -> std::process::ExitCode {
        std::process::ExitCode::from(self as u8)
    }
}

/// Prints a session's error and gives its exit code: the one place errors become exits.
pub fn fail(error: &SessionError) -> Exit {
    match error {
        SessionError::Interrupted(_) => eprintln!("interrupted: {error}"),
        _ => eprintln!("error: {error}"),
    }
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

/// What the first signal stops, and what the signals say.
struct Watch {
    control: Arc<RunControl>,
    first: String,
    at_once: String,
}

/// The process's signal handling: how many signals came, and what they stop.
struct Signals {
    count: AtomicU32,
    watch: Mutex<Option<Watch>>,
}

fn signals() -> &'static Signals {
    static SIGNALS: OnceLock<Signals> = OnceLock::new();
    SIGNALS.get_or_init(|| Signals {
        count: AtomicU32::new(0),
        watch: Mutex::new(None),
    })
}

/// Installs the one handler of Ctrl-C, SIGTERM and SIGHUP (a Slurm preemption) for every
/// command but the GUI's window (later calls do nothing). It catches them even where they
/// were ignored (a shell's background job ignores SIGINT). Until a command says what to stop
/// ([`stop_on_signal`]), a signal ends the process at once with exit code 130 (the command
/// writes nothing); after, the first one stops that control and a second one ends the
/// process at once.
pub fn install_signal_handler() {
    static INSTALLED: OnceLock<()> = OnceLock::new();
    INSTALLED.get_or_init(|| {
        let s = signals();
        if let Err(e) = ctrlc::set_handler(move || {
            let first = s.count.fetch_add(1, Ordering::SeqCst) == 0;
            let watch = s.watch.lock().unwrap_or_else(PoisonError::into_inner);
            match watch.as_ref() {
                Some(w) if first => {
                    eprintln!("\n{}", w.first);
                    w.control.stop();
                }
                w => {
                    if let Some(w) = w {
                        eprintln!("\n{}", w.at_once);
                    }
                    std::process::exit(Exit::Interrupted as i32);
                }
            }
        }) {
            eprintln!("warning: Ctrl-C will not stop cleanly: {e}");
        }
    });
}

/// Makes the first signal stop `control` (saying `first`), a second one end the process at
/// once (saying `at_once`); installs the handler if it is not.
pub fn stop_on_signal(control: &Arc<RunControl>, first: String, at_once: String) {
    install_signal_handler();
    let s = signals();
    *s.watch.lock().unwrap_or_else(PoisonError::into_inner) = Some(Watch {
        control: control.clone(),
        first,
        at_once,
    });
}

/// Runs an open session to its end with a progress bar (lines with `quiet` or when stderr is
/// not a terminal), signals handled,
/// and prints the tables; the exit code says how it ended.
pub fn run_session(session: Session, dir: &Path, quiet: bool) -> Exit {
    let control = Arc::new(RunControl::default());
    let shown = dir.display();
    stop_on_signal(
        &control,
        format!(
            "stopping after the current generation or robustness batch… (again to stop at once; --resume '{shown}' continues)"
        ),
        format!("stopped at once; --resume '{shown}' continues from the last checkpoint"),
    );
    let experiment = session.experiment();
    let testing = experiment.config.robustness.enabled;
    let mut progress = Progress::new(experiment);
    // Lines in place of the bar with `quiet`, and wherever stderr is no terminal (a log, a
    // batch job), where the bar would draw nothing.
    let lines = quiet || !std::io::IsTerminal::is_terminal(&std::io::stderr());
    let bar = if lines {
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
    let fitness_label = experiment
        .config
        .objectives()
        .labels()
        .first()
        .cloned()
        .unwrap_or_default();
    // The paper's F1 reads well to a tenth; Kheperax's fitness (minus a sum of squared
    // actions, near zero) needs its decimals.
    let digits = if experiment.config.task.is_homing() {
        1
    } else {
        4
    };
    let result = session.run(&control, RunOptions::default(), |notice| {
        let Notice::Event(event) = notice else {
            bar.suspend(|| warn(notice));
            return;
        };
        progress.apply(event, testing);
        match event {
            Event::Generation(g) => {
                bar.inc(1);
                let archive = g.archive.as_ref().map_or_else(String::new, |a| {
                    let m = a.metrics();
                    format!(
                        " · coverage {:.1} % · QD-score {:.1}",
                        m.coverage_pct, m.qd_score
                    )
                });
                bar.set_message(format!(
                    "run {} gen {} · {} evaluations · best {fitness_label} {:.digits$}{archive}",
                    g.run,
                    g.generation,
                    progress.total_evaluations(),
                    progress.best_f1
                ));
                if lines && g.generation % 10 == 0 {
                    eprintln!(
                        "run {} generation {} evaluations {} best {fitness_label} {:.prec$}{archive}",
                        g.run,
                        g.generation,
                        g.evaluations,
                        progress.best_f1,
                        prec = digits + 1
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
                if lines {
                    eprintln!("{line}");
                } else {
                    bar.set_message(line);
                }
            }
            Event::RunFinished { .. } | Event::RunStarted { .. } => {
                if progress.testing && !lines {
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
            "{}:\n\n{}",
            report::robustness_title(r),
            report::robustness_markdown(r)
        );
    }
    // The experiment's wall time, as summary.json and REPORT.md give it (writing them after
    // is not counted).
    let secs = outcome.wall_time_secs;
    println!(
        "{} episodes in {secs:.1} s ({:.0} episodes/s); results in {}",
        outcome.episodes,
        outcome.episodes as f64 / secs.max(1e-9),
        dir.display()
    );
    if outcome.interrupted {
        Exit::Interrupted
    } else {
        Exit::Done
    }
}
