//! The subcommands for running beyond one machine: `merge` (shards into one experiment, a sweep's jobs into one folder per setting and a report) and `sweep plan|run` (the jobs of a `[sweep]` × shards; one job by its number, as a Slurm array task runs it).

use std::path::PathBuf;
use std::sync::Arc;

use crate::experiment::config::{ConfigSource, Experiment, bounds};
use crate::experiment::runner::{ShardSpec, max_shards};
use crate::experiment::sweep::Sweep;
use crate::frontend::console::{Exit, bad_input, fail, run_session, stop_on_signal};
use crate::model::evo::RunControl;
use crate::output::checkpoint;
use crate::session::merge::merge;
use crate::session::{Expected, OutMode, Session, SessionError, Sinks, load_initial_population};

/// `rf-homing merge`.
#[derive(clap::Args, Debug, Clone)]
pub struct MergeArgs {
    /// The merged results folder.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Clear it first if it holds earlier results.
    #[arg(long)]
    pub force: bool,
    /// The shard folders (of one experiment, or of one sweep's jobs).
    #[arg(required = true, value_name = "SHARD_DIR")]
    pub shards: Vec<PathBuf>,
}

/// `rf-homing sweep`.
#[derive(clap::Subcommand, Debug, Clone)]
pub enum SweepCommand {
    /// Prints the jobs (settings × shards), their folders and their count.
    Plan(SweepArgs),
    /// Runs one job (resuming it if its folder holds its checkpoint).
    Run {
        /// The job, 0-based (a Slurm array's task id).
        #[arg(long)]
        job: usize,
        /// The sweep.
        #[command(flatten)]
        sweep: SweepArgs,
        /// Evaluation threads (0: every core).
        #[arg(long)]
        threads: Option<usize>,
        /// Progress as lines, for logs.
        #[arg(long, short)]
        quiet: bool,
    },
}

/// What names a sweep's jobs.
#[derive(clap::Args, Debug, Clone)]
pub struct SweepArgs {
    /// The experiment TOML, with or without a `[sweep]` table.
    pub config: PathBuf,
    /// Shards per setting.
    #[arg(long, default_value_t = 1)]
    pub shards: usize,
    /// Where the jobs' folders go: <ROOT>/setting-<k>/shard-<i>.
    #[arg(long, value_name = "ROOT", default_value = "results/sweep")]
    pub out_root: PathBuf,
}

/// One job of a sweep.
struct Job {
    setting: usize,
    shard: ShardSpec,
    dir: PathBuf,
}

/// The sweep's jobs in all: settings × shards.
fn job_count(sweep: &Sweep, args: &SweepArgs) -> usize {
    sweep.settings() * args.shards
}

/// Job `j` of the sweep (setting j / shards, shard j % shards) and its folder.
fn job(sweep: &Sweep, args: &SweepArgs, j: usize) -> Job {
    let shards = args.shards.max(1);
    let (setting, index) = (j / shards, j % shards);
    let mut dir = args.out_root.clone();
    if sweep.is_sweep() {
        dir.push(format!("setting-{setting}"));
    }
    if shards > 1 {
        dir.push(format!("shard-{index}"));
    }
    Job {
        setting,
        shard: ShardSpec {
            index,
            count: shards,
        },
        dir,
    }
}

/// Loads the sweep and checks `--shards` against it: from 1 to the runs of every setting
/// (each shard holds at least one run).
fn load(args: &SweepArgs) -> Result<Sweep, Exit> {
    let most = *bounds::RUNS.end();
    if !(1..=most).contains(&args.shards) {
        return Err(bad_input(&format!(
            "--shards must be from 1 to {most} (the most runs an experiment has), got {}",
            args.shards
        )));
    }
    let sweep = Sweep::load(&args.config).map_err(|e| bad_input(&e))?;
    for k in 0..sweep.settings() {
        let runs = sweep.config(k).map_err(|e| bad_input(&e))?.runs;
        if args.shards > max_shards(runs) {
            let which = if sweep.is_sweep() {
                format!("sweep setting {k} of '{}'", args.config.display())
            } else {
                format!("the experiment '{}'", args.config.display())
            };
            return Err(bad_input(&format!(
                "--shards {}: {which} has {runs} runs, so at most {} shards (each holds at least one run)",
                args.shards,
                max_shards(runs)
            )));
        }
    }
    Ok(sweep)
}

/// Runs `rf-homing sweep …`.
pub fn sweep(command: &SweepCommand) -> Exit {
    match command {
        SweepCommand::Plan(args) => {
            let sweep = match load(args) {
                Ok(s) => s,
                Err(e) => return e,
            };
            let count = job_count(&sweep, args);
            println!("| job | setting | shard | values | folder |\n|---|---|---|---|---|");
            for j in 0..count {
                let job = job(&sweep, args, j);
                let values = sweep
                    .job(job.setting)
                    .values
                    .iter()
                    .map(|v| format!("{} = {}", v.key, v.value))
                    .collect::<Vec<_>>()
                    .join(", ");
                println!(
                    "| {j} | {} | {}/{} | {} | {} |",
                    job.setting,
                    job.shard.index,
                    job.shard.count,
                    if values.is_empty() { "–" } else { &values },
                    job.dir.display()
                );
            }
            println!(
                "\n{count} jobs ({} settings × {} shards)",
                sweep.settings(),
                args.shards
            );
            Exit::Done
        }
        SweepCommand::Run {
            job,
            sweep: args,
            threads,
            quiet,
        } => {
            let sweep = match load(args) {
                Ok(s) => s,
                Err(e) => return e,
            };
            let count = job_count(&sweep, args);
            if *job >= count {
                eprintln!(
                    "error: --job {job}: the sweep has {count} jobs (0 to {})",
                    count.saturating_sub(1)
                );
                return Exit::BadInput;
            }
            let this = self::job(&sweep, args, *job);
            match open_job(&sweep, &this, *threads) {
                Ok(session) => run_session(session, &this.dir, *quiet),
                Err(e) => fail(&e),
            }
        }
    }
}

/// Opens a job's session: its folder's checkpoint resumed if it holds this job's experiment
/// (a Slurm requeue after a preemption), otherwise a fresh start there.
fn open_job(sweep: &Sweep, job: &Job, threads: Option<usize>) -> Result<Session, SessionError> {
    let config = sweep
        .config(job.setting)
        .map_err(|e| SessionError::BadInput(e.to_string()))?;
    let mut experiment =
        Experiment::from_config(config, ConfigSource::File(sweep.path().to_owned()))
            .map_err(|e| SessionError::BadInput(e.to_string()))?;
    load_initial_population(&mut experiment)?;
    let warn = |n: crate::session::Notice<'_>| {
        if let crate::session::Notice::Warning(w) = n {
            eprintln!("warning: {w}");
        }
    };
    let shard = (job.shard.count > 1).then_some(job.shard);
    if checkpoint::exists(&job.dir) {
        let expected = Expected {
            experiment: Some(&experiment),
            shard: Some(shard),
        };
        return Session::resume(&job.dir, expected, threads, None, warn);
    }
    let sinks = Sinks {
        out_dir: Some(job.dir.clone()),
        shard,
        sweep: sweep.is_sweep().then(|| sweep.job(job.setting)),
        ..Sinks::default()
    };
    let mut session = Session::open(experiment, &sinks, warn)?;
    session.set_threads(threads);
    Ok(session)
}

/// Runs `rf-homing merge`.
pub fn merge_command(args: &MergeArgs) -> Exit {
    let mode = if args.force {
        OutMode::Force
    } else {
        OutMode::Fresh
    };
    let control = Arc::new(RunControl::default());
    stop_on_signal(
        &control,
        format!(
            "stopping the merge after the file it writes… (the same merge again finishes '{}')",
            args.out.display()
        ),
        format!(
            "merge stopped at once; the same merge again finishes '{}'",
            args.out.display()
        ),
    );
    let started = std::time::Instant::now();
    match merge(&args.out, mode, &args.shards, &control) {
        Ok(merged) => {
            for (dir, summary) in &merged.experiments {
                println!(
                    "merged {} runs into {} ({} global front controllers)",
                    summary.runs.len(),
                    dir.display(),
                    summary.global_front.len()
                );
            }
            if let Some(r) = &merged.sweep_report {
                println!("sweep report: {}", r.display());
            }
            println!(
                "{} folders merged in {:.2} s",
                args.shards.len(),
                started.elapsed().as_secs_f64()
            );
            Exit::Done
        }
        Err(e) => fail(&e),
    }
}
