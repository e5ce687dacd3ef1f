//! The `evaluate` subcommand: the robustness protocol on a results folder's fronts or on controller files, in any mazes, with the tables printed and the results written like an experiment's.

use std::path::PathBuf;

use crate::frontend::console::{Exit, fail, stop_on_signal};
use crate::model::evo::RunControl;
use crate::output::report;
use crate::output::rerun_log::Destination;
use crate::session::evaluate::EvaluateRequest;
use crate::session::{Notice, OutMode};

/// `rf-homing evaluate`.
#[derive(clap::Args, Debug, Clone)]
pub struct EvaluateArgs {
    /// Results folders (every run's final front is evaluated), controller files and a
    /// quality-diversity run's archive files (`archive/run<R>.json`: every elite).
    #[arg(
        required = true,
        value_name = "RESULTS_DIR | CONTROLLER.json | ARCHIVE.json"
    )]
    pub sources: Vec<PathBuf>,
    /// Mazes: bundled names (arena, o-maze, t-maze, 8-maze, s-maze), maze files, or folders of
    /// them (every *.json, in natural order) (default: the results folder's own test mazes);
    /// name the sources before this list.
    #[arg(long, num_args = 1.., value_name = "MAZE")]
    pub mazes: Vec<String>,
    /// Trials per controller and maze (default: the results folder's, else 3).
    #[arg(long)]
    pub trials: Option<usize>,
    /// The seed the trials' noise derives from, as an experiment's robustness tests from its
    /// seed (default: the results folder's, else 1).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Overrides every maze's time limit, seconds.
    #[arg(long, value_name = "SECS")]
    pub time_limit: Option<f64>,
    /// Evaluation threads (0: every core).
    #[arg(long, default_value_t = 0)]
    pub threads: usize,
    /// Where summary.json, REPORT.md and the figures go (default: results/evaluation).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Clear the output folder first if it holds earlier results.
    #[arg(long)]
    pub force: bool,
    /// Save the Rerun recording (mazes and trials) to this file.
    #[arg(long, value_name = "FILE.rrd")]
    pub rerun_save: Option<PathBuf>,
    /// No progress lines.
    #[arg(long, short)]
    pub quiet: bool,
}

/// Runs the subcommand; the exit code says how it ended.
pub fn run(args: &EvaluateArgs) -> Exit {
    let request = EvaluateRequest {
        sources: args.sources.clone(),
        mazes: args.mazes.clone(),
        trials: args.trials,
        seed: args.seed,
        time_limit_secs: args.time_limit,
        threads: args.threads,
    };
    let evaluation = match request.load() {
        Ok(e) => e,
        Err(e) => return fail(&e),
    };
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("results/evaluation"));
    let mode = if args.force {
        OutMode::Force
    } else {
        OutMode::Fresh
    };
    let control = std::sync::Arc::new(RunControl::default());
    stop_on_signal(
        &control,
        "stopping after the current batch of trials… (again to stop at once, writing nothing)"
            .to_owned(),
        "stopped at once; nothing written".to_owned(),
    );
    if !args.quiet {
        let (controllers, mazes) = (evaluation.controllers.len(), evaluation.mazes.len());
        eprintln!(
            "evaluating {controllers} {} in {mazes} {}, {} trials each…",
            report::plural(controllers, "controller", "controllers"),
            report::plural(mazes, "maze", "mazes"),
            evaluation.trials
        );
    }
    let rerun = args.rerun_save.clone().map(Destination::Save);
    let started = std::time::Instant::now();
    let result = evaluation.run(Some((&out, mode)), rerun.as_ref(), &control, |n| {
        if let Notice::Warning(w) = n {
            eprintln!("warning: {w}");
        }
    });
    match result {
        Ok(done) => {
            println!(
                "{}:\n\n{}",
                report::robustness_title(&done.results),
                report::robustness_markdown(&done.results)
            );
            let secs = started.elapsed().as_secs_f64();
            println!(
                "{} trials in {secs:.1} s ({:.0} trials/s); results in {}",
                done.results.trials.len(),
                done.results.trials.len() as f64 / secs.max(1e-9),
                out.display()
            );
            if done.summary.interrupted {
                Exit::Interrupted
            } else {
                Exit::Done
            }
        }
        Err(e) => fail(&e),
    }
}
