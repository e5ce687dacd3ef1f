//! Entry points for the fuzzers: each takes arbitrary bytes as one kind of input file (a maze, an experiment TOML, a controller, a `summary.json` with its history, a checkpoint) and goes as far as the workbench would with it; none may panic, hang or allocate without bound, whatever the bytes.
//!
//! `tests/fuzz.rs` drives them with mutated seeds (in CI briefly, for hours when asked), and
//! replays every input that ever broke one (`tests/data/fuzz/regressions/`).

use std::path::Path;

use crate::experiment::config::{ConfigSource, Experiment, ExperimentConfig};
use crate::experiment::task::{ann_controller, homing_task, robot_model};
use crate::model::evo::{AlgorithmConfig, Engine};
use crate::model::maze::Maze;
use crate::model::maze::geodesic::DistanceField;
use crate::model::sim::{BraitenbergAvoider, run_episode};
use crate::output::results::parse_history_line;

/// Control steps a fuzzed maze or controller is simulated for: enough to meet walls, cheap
/// enough for thousands of inputs a second.
pub const FUZZ_EPISODE_STEPS: usize = 64;

/// The largest restore a fuzzed checkpoint may ask for (individuals × simulated seconds):
/// a restore evaluates every individual again, and a fuzzer must not wait hours for one.
pub const FUZZ_RESTORE_BUDGET: f64 = 2_000.0;

fn text(bytes: &[u8]) -> Option<&str> {
    std::str::from_utf8(bytes).ok()
}

/// A short episode in a maze already validated: cut to [`FUZZ_EPISODE_STEPS`] steps.
fn short_episode(maze: &Maze, controller: &mut dyn crate::model::sim::Controller) {
    let mut short = maze.clone();
    let model = robot_model(crate::model::robot::NoiseConfig::default());
    short.time_limit_secs = model.control_step_secs * FUZZ_EPISODE_STEPS as f64;
    let _ = run_episode(&short, &model, controller, 7, 4);
}

/// A maze file: parsed and validated; a valid one is also walked by the distance field and
/// driven through by the baseline controller.
pub fn maze_json(bytes: &[u8]) {
    let Some(text) = text(bytes) else { return };
    let Ok(maze) = Maze::from_json_str(text, Path::new("fuzz.json")) else {
        return;
    };
    let field = DistanceField::new(&maze, 0.0285);
    let _ = field.progress([maze.robot_start.position_m, maze.emitter.position_m]);
    let _ = maze.shortest_way_to_range_m(0.0285);
    short_episode(&maze, &mut BraitenbergAvoider::new(10.0));
}

/// An experiment file: parsed, validated (its mazes resolved: bundled names or paths), and,
/// when valid, made into the homing task and an engine ready to run.
pub fn experiment_toml(bytes: &[u8]) {
    let Some(text) = text(bytes) else { return };
    let Ok(config) = ExperimentConfig::from_toml_str(text, &ConfigSource::Settings) else {
        return;
    };
    let Ok(experiment) = Experiment::from_config(config, ConfigSource::Settings) else {
        return;
    };
    let _ = experiment.identity();
    let task = std::sync::Arc::new(homing_task(&experiment));
    let _ = Engine::new(task, experiment.config.algorithm_config(), 1, 1);
}

/// A controller file: parsed and checked; a valid one drives the robot in the arena.
pub fn controller_json(bytes: &[u8]) {
    let Some(text) = text(bytes) else { return };
    let Ok(c) = crate::output::controllers::parse_controller(text, Path::new("fuzz.json")) else {
        return;
    };
    let model = robot_model(crate::model::robot::NoiseConfig::default());
    let Some(arena) = crate::experiment::bundled::maze_json("arena")
        .and_then(|j| Maze::from_json_str(j, Path::new("arena.json")).ok())
    else {
        return;
    };
    short_episode(&arena, &mut ann_controller(&c.network, &model));
}

/// A `summary.json` followed by `history.csv` lines (split at the first line that starts
/// `run,`): the summary is parsed and its tables and report written to a string; each history
/// line is parsed.
pub fn summary_and_history(bytes: &[u8]) {
    let Some(text) = text(bytes) else { return };
    let (summary, history) = text.split_once("\nrun,").unwrap_or((text, ""));
    if let Ok(s) = crate::output::results::parse_summary(summary, Path::new("summary.json")) {
        let _ = crate::output::report::global_front_markdown(&s);
        let _ = crate::output::report::runs_markdown(&s);
        if let Some(r) = s.robustness_results() {
            let _ = crate::output::report::robustness_markdown(&r);
        }
    }
    for line in history.lines() {
        let _ = parse_history_line(line);
    }
}

/// A checkpoint: `experiment.json`, a run's checkpoint and trial lines, separated by lines
/// holding only `---`, written into a folder and read back as `--resume` would; a valid one is
/// restored (the population evaluated again) when that is cheap enough.
pub fn checkpoint(bytes: &[u8]) {
    let Some(text) = text(bytes) else { return };
    let mut parts = text.splitn(3, "\n---\n");
    let (experiment, run, trials) = (
        parts.next().unwrap_or(""),
        parts.next().unwrap_or(""),
        parts.next().unwrap_or(""),
    );
    static COUNTER: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
    let dir = std::env::temp_dir().join(format!(
        "rf-homing-fuzz-{}-{}",
        std::process::id(),
        COUNTER.fetch_add(1, std::sync::atomic::Ordering::Relaxed)
    ));
    let cp = dir.join(crate::output::checkpoint::CHECKPOINT_DIR);
    if std::fs::create_dir_all(&cp).is_err() {
        return;
    }
    let written = std::fs::write(cp.join("experiment.json"), experiment).is_ok()
        && std::fs::write(cp.join("run0.json"), run).is_ok()
        && std::fs::write(cp.join("trials.jsonl"), trials).is_ok();
    if written && let Ok(loaded) = crate::output::checkpoint::load(&dir) {
        restore_if_cheap(&loaded);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

fn restore_if_cheap(loaded: &crate::output::checkpoint::Loaded) {
    let e = &loaded.experiment;
    let Some(c) = loaded.resume.runs.get(&0) else {
        return;
    };
    let seconds: f64 = e
        .evolution_mazes
        .iter()
        .map(|m| m.maze.time_limit_secs)
        .sum();
    if c.engine.population.len() as f64 * seconds > FUZZ_RESTORE_BUDGET {
        return;
    }
    let task = std::sync::Arc::new(homing_task(e));
    let Ok(pool) = rayon::ThreadPoolBuilder::new().num_threads(1).build() else {
        return;
    };
    let algorithm: AlgorithmConfig = e.config.algorithm_config();
    if let Ok(engine) = Engine::restore(task, algorithm, c.seed, pool.into(), c.engine.clone())
        && let Some(report) = engine.last_report()
    {
        let context = crate::experiment::generation::RunContext {
            run: 0,
            seed: c.seed,
            origin: crate::experiment::runner::origin(e),
            objectives: homing_task(e).objectives,
            kind: e.config.controller.kind,
        };
        let _ = crate::experiment::generation::GenerationRecord::from_report(&context, &report);
    }
}
