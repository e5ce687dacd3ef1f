//! The experiment runner on the robot task: bit-identical results for any number of threads, concurrent runs or thread priority, evaluations counted, bundled configs valid.

#![allow(clippy::expect_used, clippy::unwrap_used)] // a panic is how a test reports failure

mod common;
use common::repo;

use std::path::Path;

use rf_homing::experiment::config::{Experiment, ExperimentConfig, Overrides};
use rf_homing::experiment::runner;
use rf_homing::model::evo::RunControl;

type Fingerprint = Vec<(
    usize,
    u64,
    Vec<(u64, Vec<f64>)>,
    Vec<(String, bool, Option<f64>)>,
)>;

fn fingerprint(threads: usize, concurrent_runs: usize) -> Fingerprint {
    fingerprint_with(threads, concurrent_runs, runner::RunOptions::default())
}

fn fingerprint_with(
    threads: usize,
    concurrent_runs: usize,
    options: runner::RunOptions,
) -> Fingerprint {
    let mut e = Experiment::load(
        Some(&repo("tests/data/tiny.toml")),
        &Overrides {
            threads: Some(threads),
            ..Overrides::default()
        },
    )
    .expect("tiny");
    e.config.concurrent_runs = concurrent_runs;
    let out = runner::run_with(&e, &RunControl::default(), options, |_| {}).expect("runs");
    let trials: Vec<(String, bool, Option<f64>)> = out
        .robustness
        .as_ref()
        .expect("robustness")
        .trials
        .iter()
        .map(|t| (t.maze.clone(), t.success, t.time_secs))
        .collect();
    out.runs
        .iter()
        .map(|r| {
            (
                r.run,
                r.evaluations,
                r.front
                    .iter()
                    .map(|c| (c.key.id, vec![c.score.f1, c.score.hidden_neurons as f64]))
                    .collect(),
                trials.clone(),
            )
        })
        .collect()
}

#[test]
fn robot_task_results_do_not_depend_on_threads_or_concurrent_runs() {
    let reference = fingerprint(1, 1);
    assert_eq!(reference, fingerprint(2, 1), "1 and 2 evaluation threads");
    assert_eq!(
        reference,
        fingerprint(2, 2),
        "runs one after the other or side by side"
    );
}

/// Nice values of this process's threads whose name starts with `prefix` (Linux' /proc).
#[cfg(target_os = "linux")]
fn nice_of_threads(prefix: &str) -> Vec<i64> {
    let mut out = Vec::new();
    for task in std::fs::read_dir("/proc/self/task").expect("/proc") {
        // A thread may end between the listing and the reading (other tests' pools): skip it.
        let Ok(task) = task else { continue };
        let dir = task.path();
        let comm = std::fs::read_to_string(dir.join("comm")).unwrap_or_default();
        if !comm.starts_with(prefix) {
            continue;
        }
        let Ok(stat) = std::fs::read_to_string(dir.join("stat")) else {
            continue;
        };
        // Fields after the command's closing parenthesis; nice is field 19 of stat(5).
        let rest = &stat[stat.rfind(')').expect("comm") + 2..];
        out.push(
            rest.split(' ')
                .nth(16)
                .expect("nice")
                .parse()
                .expect("number"),
        );
    }
    out
}

#[cfg(target_os = "linux")]
#[test]
fn niced_threads_change_nothing_but_their_priority() {
    let options = runner::RunOptions {
        thread_nice: Some(7),
        threads: None,
    };
    // The evaluation and run threads take the nice value; the caller's thread keeps its own.
    let mut e = Experiment::load(
        Some(&repo("tests/data/tiny.toml")),
        &Overrides {
            threads: Some(2),
            ..Overrides::default()
        },
    )
    .expect("tiny");
    e.config.concurrent_runs = 2;
    let caller = rf_homing::experiment::priority::current_thread_nice();
    // Looked at after each generation, when the pool's threads have surely started (their
    // start handler sets the value). Other tests of this binary may run their own pools at
    // normal priority meanwhile: count ours.
    let (mut eval_niced, mut runs_niced) = (0, 0);
    runner::run_with(&e, &RunControl::default(), options, |event| {
        if matches!(event, runner::Event::Generation(_)) {
            let count = |prefix| nice_of_threads(prefix).iter().filter(|&&n| n == 7).count();
            eval_niced = eval_niced.max(count("rf-homing-eval"));
            runs_niced = runs_niced.max(count("rf-homing-run"));
        }
    })
    .expect("runs");
    assert!(
        eval_niced >= 2,
        "both evaluation threads niced: {eval_niced}"
    );
    assert!(runs_niced >= 1, "the run threads niced: {runs_niced}");
    assert_eq!(
        rf_homing::experiment::priority::current_thread_nice(),
        caller
    );
    // And the results are those of a run at normal priority.
    assert_eq!(fingerprint(2, 2), fingerprint_with(2, 2, options));
}

#[test]
fn pde_counts_every_evaluation_including_rejected_children() {
    let e =
        Experiment::load(Some(&repo("tests/data/tiny.toml")), &Overrides::default()).expect("tiny");
    let mut per_generation = Vec::new();
    let out = runner::run(&e, &RunControl::default(), |ev| {
        if let runner::Event::Generation(g) = ev
            && g.run == 0
        {
            per_generation.push((
                g.evaluations_this_generation,
                g.population.len(),
                g.children_dominating_parent,
            ));
        }
    })
    .expect("runs");
    let pop = e.config.pde.population as u64;
    assert_eq!(
        per_generation[0].0, pop,
        "generation 0 evaluates the initial population"
    );
    let attempts = u64::from(e.config.pde.max_child_attempts);
    for &(evals, size, dominating) in &per_generation[1..] {
        assert_eq!(size as u64, pop, "the population is refilled");
        assert!(
            evals >= 1 && evals <= (pop - 3) * attempts,
            "{evals} evaluations"
        );
        assert!(dominating <= evals);
    }
    let total: u64 = per_generation.iter().map(|g| g.0).sum();
    assert_eq!(
        out.runs[0].evaluations, total,
        "reported evaluations add up"
    );
}

#[test]
fn bundled_experiments_are_valid() {
    for name in [
        "paper",
        "robust",
        "generalise",
        "generalise-pde",
        "generalise-mome",
    ] {
        let path = repo(&format!("assets/experiments/{name}.toml"));
        let e = Experiment::load(Some(&path), &Overrides::default())
            .unwrap_or_else(|err| panic!("{err}"));
        assert!(!e.test_mazes.is_empty());
    }
    let paper = ExperimentConfig::paper();
    assert_eq!(
        (paper.runs, paper.generations, paper.pde.population),
        (10, 100, 30),
        "the paper's Table 1"
    );
    let generalise = ExperimentConfig::generalise_pde();
    assert!(
        generalise.novelty.is_some()
            && generalise.evolution.generated.is_some()
            && generalise.evolution.validation.is_some()
            && !generalise.controller.is_paper(),
        "the compiled-in generalise-pde.toml holds every setting the GUI switches on from it"
    );
    assert!(
        (paper.pde.crossover_rate - 0.7).abs() < 1e-12
            && (paper.pde.mutation_rate - 0.01).abs() < 1e-12
    );
    let robust = Experiment::load(
        Some(Path::new(&repo("assets/experiments/robust.toml"))),
        &Overrides::default(),
    )
    .expect("robust");
    let tests: Vec<&str> = robust.test_mazes.iter().map(|m| m.stem.as_str()).collect();
    for m in &robust.evolution_mazes {
        assert!(
            m.stem == "arena" || !tests.contains(&m.stem.as_str()),
            "test maze {} is not trained on",
            m.stem
        );
    }
}

#[test]
fn the_progress_bonus_adds_the_share_of_the_way_covered_to_f1() {
    use rf_homing::model::ann::{MAX_HIDDEN, NUM_REAL_GENES};
    use rf_homing::model::evo::{Genome, Problem};
    use rf_homing::model::maze::geodesic::DistanceField;
    let load = |bonus: f64| {
        let mut e = Experiment::load(Some(&repo("tests/data/tiny.toml")), &Overrides::default())
            .expect("tiny");
        e.config.evolution.progress_bonus = bonus;
        rf_homing::experiment::task::homing_task(&e)
    };
    let (plain, shaped) = (load(0.0), load(250.0));
    assert!(plain.progress.is_none(), "0 is the paper's F1");
    // A controller that drives: every hidden neuron on, weights in a fixed pattern.
    let genome = Genome {
        reals: (0..NUM_REAL_GENES)
            .map(|k| ((k * 7) % 11) as f64 / 5.0 - 1.0)
            .collect(),
        bits: vec![true; MAX_HIDDEN],
    };
    let a = plain.evaluate(&genome, 42).expect("the genome fits");
    let b = shaped.evaluate(&genome, 42).expect("the genome fits");
    let episode = a.artifact.episodes[0].clone();
    let field = DistanceField::new(&plain.mazes[0], plain.model.geometry.body_radius_m);
    let progress = field.progress(episode.trajectory.iter().map(|p| [p.x_m, p.y_m]));
    assert!(
        progress > 0.0,
        "the test controller gets somewhere: {progress}"
    );
    let (a, b) = (
        plain.objectives.score(&a.objectives).expect("a score"),
        shaped.objectives.score(&b.objectives).expect("a score"),
    );
    assert_eq!(a.f1, episode.fitness_f1);
    assert!((b.f1 - (a.f1 + 250.0 * progress)).abs() < 1e-9);
    assert_eq!(
        a.hidden_neurons, b.hidden_neurons,
        "neurons are not touched"
    );
    // progress_measure = "over_time": the bonus is the share averaged over the episode.
    let mut e =
        Experiment::load(Some(&repo("tests/data/tiny.toml")), &Overrides::default()).expect("tiny");
    e.config.evolution.progress_bonus = 250.0;
    e.config.evolution.progress_measure = rf_homing::experiment::config::ProgressMeasure::OverTime;
    let timed = rf_homing::experiment::task::homing_task(&e);
    let c = timed.evaluate(&genome, 42).expect("the genome fits");
    let c = timed.objectives.score(&c.objectives).expect("a score");
    let over_time = field.progress_over_time(episode.trajectory.iter().map(|p| [p.x_m, p.y_m]));
    assert!(
        over_time > 0.0 && over_time < progress,
        "{over_time} < {progress}"
    );
    assert!((c.f1 - (a.f1 + 250.0 * over_time)).abs() < 1e-9);
}
