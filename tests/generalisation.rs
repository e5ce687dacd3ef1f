//! The tools for generalisation research (and the runner's checkpoints they read: a run saves its last generation's state whether or not a checkpoint was due): `evaluate` reproduces an experiment's own robustness numbers bit for bit and tests any controller in any maze; generated training mazes are drawn afresh every k generations, the same for any thread count; `--init-from` starts the populations from an earlier front.

#![allow(clippy::expect_used, clippy::unwrap_used)] // a panic is how a test reports failure

mod common;
use common::{bin, json, repo, scratch, succeeds};

use std::path::{Path, PathBuf};
use std::sync::Mutex;

use rf_homing::experiment::config::{AlgorithmName, Experiment, Overrides};
use rf_homing::experiment::generation::GenerationRecord;
use rf_homing::experiment::robustness::Trial;
use rf_homing::experiment::runner::{
    self, CheckpointWriteError, Checkpoints, Event, RunCheckpoint, Setup,
};
use rf_homing::model::evo::{RunControl, RunState};

/// Runs `rf-homing --headless` on `config` into `out`, which must succeed.
fn headless(config: &Path, out: &Path) {
    succeeds(&mut common::headless(config, out));
}

/// Loading the experiment file `cfg` must fail with an error that says each of `parts`.
fn assert_refused(cfg: &Path, parts: &[&str]) {
    let e = Experiment::load(Some(cfg), &Overrides::default())
        .expect_err(&format!("refused with {parts:?}"))
        .to_string();
    for part in parts {
        assert!(e.contains(part), "{part:?} in {e}");
    }
}

/// The experiment file `cfg` with `overrides`.
fn load(cfg: &Path, overrides: Overrides) -> Experiment {
    Experiment::load(Some(cfg), &overrides).expect("experiment")
}

/// The experiment of [`config`] with `extra` (written into `dir`).
fn experiment_with(dir: &Path, extra: &str) -> Experiment {
    load(&config(dir, extra), Overrides::default())
}

/// The experiment file `cfg` with `overrides`, its robustness tests off.
fn load_without_robustness(cfg: &Path, overrides: Overrides) -> Experiment {
    let mut e = load(cfg, overrides);
    e.config.robustness.enabled = false;
    e
}

/// The tiny experiment with 30-s episodes (long enough for some trials to reach the emitter).
fn config(dir: &Path, extra: &str) -> PathBuf {
    let text = std::fs::read_to_string(repo("tests/data/tiny.toml"))
        .expect("tiny")
        .replace("time_limit_secs = 6.0", "time_limit_secs = 30.0")
        .replace("trials = 1", "trials = 2")
        + extra;
    let path = dir.join("experiment.toml");
    std::fs::write(&path, text).expect("config");
    path
}

/// Runs the experiment file `cfg` headless into `dir/results`; returns the folder and its
/// summary.
fn run_into_results(dir: &Path, cfg: &Path) -> (PathBuf, serde_json::Value) {
    let results = dir.join("results");
    headless(cfg, &results);
    let summary = json(&results.join("summary.json"));
    (results, summary)
}

/// `rf-homing evaluate` of a results folder into `dir/evaluation`; returns its summary, whose
/// trials must be the experiment's own, bit for bit (it evaluates the controllers as saved).
fn evaluate_reproduces(
    dir: &Path,
    results: &Path,
    summary: &serde_json::Value,
) -> serde_json::Value {
    let evaluation = dir.join("evaluation");
    succeeds(
        bin()
            .args(["evaluate", "--quiet"])
            .arg(results)
            .arg("--out")
            .arg(&evaluation),
    );
    let evaluated = json(&evaluation.join("summary.json"));
    assert_eq!(summary["robustness"], evaluated["robustness"]);
    evaluated
}

#[test]
fn evaluate_reproduces_an_experiments_robustness_numbers_bit_for_bit() {
    let dir = scratch("evaluate");
    let cfg = config(&dir, "");
    let (results, experiment) = run_into_results(&dir, &cfg);
    let evaluation = dir.join("evaluation");
    let out = succeeds(
        bin()
            .args(["evaluate", "--quiet"])
            .arg(&results)
            .arg("--out")
            .arg(&evaluation),
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains("Maze O") && stdout.contains("within 3×"),
        "{stdout}"
    );
    let evaluated = json(&evaluation.join("summary.json"));
    assert_eq!(evaluated["format"], "rf-homing-evaluation/2");
    for key in [
        "robustness",
        "robustness_summary",
        "robustness_per_controller",
    ] {
        assert!(!experiment[key].as_array().expect(key).is_empty());
        assert_eq!(experiment[key], evaluated[key], "{key}");
    }
    for file in ["REPORT.md", "per-controller.png", "trajectories-o-maze.png"] {
        assert!(evaluation.join(file).is_file(), "{file}");
    }
}

#[test]
fn evaluate_tests_controller_files_in_any_maze_and_refuses_ambiguous_sources() {
    let dir = scratch("files");
    let results = dir.join("results");
    headless(&repo("tests/data/tiny.toml"), &results);
    let mazes = dir.join("mazes");
    assert!(
        bin()
            .args(["generate-mazes", "--count", "2", "--seed", "3", "--out"])
            .arg(&mazes)
            .status()
            .expect("generates")
            .success()
    );
    let generated: Vec<PathBuf> = std::fs::read_dir(&mazes)
        .expect("mazes")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .collect();
    let controllers: Vec<PathBuf> = std::fs::read_dir(results.join("controllers"))
        .expect("controllers")
        .map(|e| e.expect("entry").path())
        .collect();
    let out_dir = dir.join("eval");
    succeeds(
        bin()
            .args(["evaluate", "--quiet", "--trials", "2", "--seed", "9"])
            .args(&controllers[..2])
            .arg("--mazes")
            .arg("s-maze")
            .args(&generated)
            .arg("--out")
            .arg(&out_dir),
    );
    let s = json(&out_dir.join("summary.json"));
    assert_eq!(
        s["robustness"].as_array().expect("trials").len(),
        2 * (1 + generated.len()) * 2,
        "controllers × mazes × trials"
    );
    assert_eq!(s["mazes"][0], "s-maze");
    // A folder of mazes names every maze file in it, in natural order.
    let out_dir = dir.join("eval-folder");
    succeeds(
        bin()
            .args(["evaluate", "--quiet", "--trials", "1"])
            .arg(&controllers[0])
            .arg("--mazes")
            .arg(&mazes)
            .arg("--out")
            .arg(&out_dir),
    );
    let mut stems: Vec<String> = generated
        .iter()
        .map(|p| p.file_stem().expect("stem").to_string_lossy().into_owned())
        .collect();
    stems.sort();
    let listed: Vec<String> = json(&out_dir.join("summary.json"))["mazes"]
        .as_array()
        .expect("mazes")
        .iter()
        .map(|m| m.as_str().expect("name").to_owned())
        .collect();
    assert_eq!(listed, stems);
    // The same controller from two sources would share seeds and rows: refused.
    let out = bin()
        .args(["evaluate", "--quiet"])
        .arg(&controllers[0])
        .arg(&results)
        .args(["--mazes", "arena"])
        .arg("--out")
        .arg(dir.join("dup"))
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("comes from both"));
    // So would two mazes of one name (the bundled S-maze and its file).
    let out = bin()
        .args(["evaluate", "--quiet"])
        .arg(&controllers[0])
        .args(["--mazes", "s-maze"])
        .arg(repo("mazes/s-maze.json"))
        .arg("--out")
        .arg(dir.join("dup-maze"))
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("two mazes are named 's-maze'"), "{err}");
}

/// Every run checkpoint the runner saves (one per generation: each is due).
#[derive(Default)]
struct AllStates(Mutex<Vec<RunCheckpoint>>);

impl AllStates {
    /// Every state saved, in the order saved.
    fn all(self) -> Vec<RunCheckpoint> {
        self.0.into_inner().unwrap()
    }

    /// The first state each run saved, in the order saved.
    fn first_of_each_run(self) -> Vec<RunCheckpoint> {
        let mut first: Vec<RunCheckpoint> = Vec::new();
        for c in self.all() {
            if !first.iter().any(|k| k.run == c.run) {
                first.push(c);
            }
        }
        first
    }
}

/// The run checkpoints saved when none is ever due ([`Checkpoints::due`] always false).
#[derive(Default)]
struct NeverDue(AllStates);

impl Checkpoints for NeverDue {
    fn save_run(&self, c: RunCheckpoint) -> Result<(), CheckpointWriteError> {
        self.0.save_run(c)
    }
    fn due(&self, _run: usize) -> bool {
        false
    }
    fn save_trials(&self, _: &[Trial]) -> Result<(), CheckpointWriteError> {
        Ok(())
    }
}

#[test]
fn a_run_whose_checkpoints_are_not_due_saves_its_last_generation_when_it_ends_or_stops() {
    let dir = scratch("never-due");
    let e = load_without_robustness(&config(&dir, ""), on_threads(2, Some(4)));
    let control = RunControl::default();
    let (_, every) = run_saving_states(&e, &control, Default::default(), |_| {});
    let every = every.all();
    assert_eq!(
        every.len(),
        e.config.runs * 5,
        "one a generation when every one is due"
    );
    let never = NeverDue::default();
    let mut setup = Setup::new(&control);
    setup.checkpoints = Some(&never);
    runner::run_experiment(&e, setup, |_| {}).expect("runs");
    let saved = never.0.all();
    assert_eq!(saved.len(), e.config.runs, "one a run, at its end");
    for c in &saved {
        let last = every
            .iter()
            .rev()
            .find(|k| k.run == c.run)
            .expect("its run");
        assert_eq!(c, last, "run {}: its last generation's state", c.run);
        assert_eq!(c.engine.generation, Some(4));
    }
    // Paused after three generations in all, then stopped: the state each run stopped in is
    // saved, whichever that was.
    let control = RunControl::new(RunState::Paused { steps: 3 });
    let never = NeverDue::default();
    let mut setup = Setup::new(&control);
    setup.checkpoints = Some(&never);
    let mut generations = 0;
    let outcome = runner::run_experiment(&e, setup, |ev| {
        if let Event::Generation(_) = ev {
            generations += 1;
            if generations == 3 {
                control.stop();
            }
        }
    })
    .expect("runs");
    let saved = never.0.all();
    assert!(!saved.is_empty(), "the stopped runs saved their state");
    for c in &saved {
        let run = outcome
            .runs
            .iter()
            .find(|r| r.run == c.run)
            .expect("its run");
        assert_eq!(c.engine.generation, Some(run.generations), "run {}", c.run);
        assert!(run.generations < 4, "run {} stopped early", c.run);
        let same = every
            .iter()
            .find(|k| k.run == c.run && k.engine.generation == c.engine.generation);
        assert_eq!(Some(c), same, "run {}: the state of its generation", c.run);
    }
}

/// Runs `e` from `resume` under `control`, each event to `on_event`; its outcome and every
/// run checkpoint saved meanwhile.
fn run_saving_states(
    e: &Experiment,
    control: &RunControl,
    resume: runner::Resume,
    on_event: impl FnMut(&Event),
) -> (runner::Outcome, AllStates) {
    let states = AllStates::default();
    let mut setup = Setup::new(control);
    setup.checkpoints = Some(&states);
    setup.resume = resume;
    let outcome = runner::run_experiment(e, setup, on_event).expect("runs");
    (outcome, states)
}

/// Overrides for `threads` threads (and `generations` generations where given).
fn on_threads(threads: usize, generations: Option<usize>) -> Overrides {
    Overrides {
        threads: Some(threads),
        generations,
        ..Overrides::default()
    }
}

/// Runs `e` to its end, each generation report of its run 0 to `on_generation`; its outcome.
fn run_watching_run_0(
    e: &Experiment,
    mut on_generation: impl FnMut(&GenerationRecord),
) -> runner::Outcome {
    let control = RunControl::default();
    runner::run_experiment(e, Setup::new(&control), |ev| {
        if let Event::Generation(g) = ev
            && g.run == 0
        {
            on_generation(g);
        }
    })
    .expect("runs")
}

/// Runs `e` to its end: every run must end with a front.
fn assert_every_run_ends_with_a_front(e: &Experiment) {
    let control = RunControl::default();
    let outcome = runner::run_experiment(e, Setup::new(&control), |_| {}).expect("runs");
    assert!(outcome.runs.iter().all(|r| !r.front.is_empty()));
}

impl Checkpoints for AllStates {
    fn save_run(&self, c: RunCheckpoint) -> Result<(), CheckpointWriteError> {
        self.0.lock().unwrap().push(c);
        Ok(())
    }
    fn save_trials(&self, _: &[Trial]) -> Result<(), CheckpointWriteError> {
        Ok(())
    }
}

#[test]
fn init_from_starts_every_run_with_the_earlier_global_front() {
    let dir = scratch("init");
    let earlier = dir.join("earlier");
    headless(&repo("tests/data/tiny.toml"), &earlier);
    let launch = rf_homing::session::Launch {
        config: Some(repo("tests/data/tiny.toml")),
        overrides: Overrides {
            init_from: Some(earlier.clone()),
            generations: Some(1),
            ..Overrides::default()
        },
        ..Default::default()
    };
    let experiment: Experiment = launch.experiment().expect("experiment");
    let summary = json(&earlier.join("summary.json"));
    let front: Vec<Vec<f64>> = summary["global_front"]
        .as_array()
        .expect("front")
        .iter()
        .map(|e| {
            let c = json(&earlier.join(e["file"].as_str().expect("file")));
            serde_json::from_value(c["weights"].clone()).expect("weights")
        })
        .collect();
    assert!(!front.is_empty());
    let seeds: Vec<Vec<f64>> = experiment
        .initial_genomes
        .iter()
        .map(|g| g.reals.clone())
        .collect();
    assert_eq!(seeds, front, "the earlier global front, in order");
    let control = RunControl::default();
    let (outcome, states) = run_saving_states(&experiment, &control, Default::default(), |_| {});
    let states = states.first_of_each_run();
    assert_eq!(states.len(), experiment.config.runs);
    for s in &states {
        assert_eq!(s.engine.generation, Some(0));
        let initial: Vec<Vec<f64>> = s.engine.population[..front.len()]
            .iter()
            .map(|i| i.genome.reals.clone())
            .collect();
        assert_eq!(initial, front, "run {}: the first slots", s.run);
    }
    for c in outcome.runs.iter().flat_map(|r| &r.front) {
        assert_eq!(
            c.origin.init_from.as_deref(),
            experiment.config.evolution.init_from.as_deref(),
            "the provenance names the earlier folder"
        );
    }
}

#[test]
fn generated_training_mazes_are_redrawn_every_k_generations_the_same_for_any_threads() {
    let dir = scratch("domain");
    let cfg = config(
        &dir,
        "\n[evolution.generated]\ncount = 2\nresample_every = 2\n\n[evolution.generated.spec]\nkind = \"mixed\"\n",
    );
    let sample_run = |threads: usize| {
        let e = load_without_robustness(&cfg, on_threads(threads, Some(5)));
        let mut samples = Vec::new();
        let outcome = run_watching_run_0(&e, |g| {
            let sample = g.sample.as_ref().expect("a generated sample");
            samples.push((
                g.generation,
                sample.iter().map(|m| (*m.maze).clone()).collect::<Vec<_>>(),
            ));
        });
        let fronts: Vec<Vec<(u64, f64, usize)>> = outcome
            .runs
            .iter()
            .map(|r| {
                r.front
                    .iter()
                    .map(|c| (c.key.id, c.score.f1, c.score.hidden_neurons))
                    .collect()
            })
            .collect();
        (samples, fronts)
    };
    let (samples, fronts) = sample_run(1);
    assert_eq!(samples.len(), 6);
    for (g, mazes) in &samples {
        assert_eq!(mazes.len(), 2, "K = 2 mazes");
        for m in mazes {
            assert!(m.problems().is_empty(), "generation {g}: a valid maze");
        }
    }
    assert_eq!(
        samples[0].1, samples[1].1,
        "one sample for generations 0 and 1"
    );
    assert_ne!(samples[1].1, samples[2].1, "a fresh one at generation 2");
    assert_eq!(samples[2].1, samples[3].1);
    assert_ne!(samples[3].1, samples[4].1);
    let (samples2, fronts2) = sample_run(2);
    assert_eq!(samples, samples2, "the same mazes for any thread count");
    assert_eq!(fronts, fronts2, "and the same results");
}

#[test]
fn families_of_generated_mazes_join_the_sample_after_the_first_spec_which_they_leave_as_it_was() {
    let dir = scratch("families");
    let first = "\n[evolution.generated]\ncount = 2\nresample_every = 1\n\n[evolution.generated.spec]\nkind = \"mixed\"\n";
    let family = "\n[[evolution.generated.families]]\ncount = 1\n\n[evolution.generated.families.spec]\nkind = \"partitions\"\nwidth_m = 2.0\nheight_m = 1.0\n";
    let first_sample = |extra: &str| {
        let e = load_without_robustness(&config(&dir, extra), on_threads(1, Some(1)));
        let mut sample = None;
        run_watching_run_0(&e, |g| {
            if g.generation == 0 {
                sample = g.sample.as_ref().map(|s| {
                    s.iter()
                        .map(|m| (m.stem.clone(), (*m.maze).clone()))
                        .collect::<Vec<_>>()
                });
            }
        });
        (
            e.config.episodes_per_evaluation(),
            sample.expect("a generated sample"),
        )
    };
    let (episodes_alone, alone) = first_sample(first);
    let (episodes, with_family) = first_sample(&format!("{first}{family}"));
    assert_eq!(alone.len(), 2);
    assert_eq!(with_family.len(), 3, "2 of the spec, 1 of the family");
    assert_eq!(
        episodes,
        episodes_alone + 1,
        "the family's maze is driven too"
    );
    assert_eq!(
        with_family[..2],
        alone[..],
        "the first spec's mazes as without families"
    );
    let (stem, serpentine) = &with_family[2];
    assert_eq!(stem, "gen-e0-2");
    assert!(serpentine.problems().is_empty(), "a valid maze");
    assert_eq!(
        (serpentine.arena.width_m, serpentine.arena.height_m),
        (2.0, 1.0),
        "the family's size"
    );
    assert!(
        alone.iter().all(|(_, m)| m.arena.width_m == 1.0),
        "the first spec's 1-m arenas"
    );
    // A family's bad values are refused and named.
    let bad = config(
        &dir,
        &format!(
            "{first}\n[[evolution.generated.families]]\ncount = 0\n\n[evolution.generated.families.spec]\nwidth_m = 0.1\n"
        ),
    );
    assert_refused(
        &bad,
        &[
            "evolution.generated.families[0].count must be from 1",
            "evolution.generated.families[0].spec: width_m",
        ],
    );
    let too_many = config(
        &dir,
        &format!("{first}\n[[evolution.generated.families]]\ncount = 15\n"),
    );
    assert_refused(
        &too_many,
        &[
            "evolution.generated (count and the families' counts together) must be from 1 to 16, got 17",
        ],
    );
}

/// A small experiment with memory and novelty switched on.
fn memory_and_novelty(dir: &Path) -> PathBuf {
    config(
        dir,
        "\n[controller]\nkind = \"recurrent\"\n\n[novelty]\nk_nearest = 5\narchive_per_generation = 3\n",
    )
}

#[test]
fn recurrent_controllers_are_saved_as_such_and_replay_as_evolved() {
    let dir = scratch("memory");
    let cfg = memory_and_novelty(&dir);
    let (results, summary) = run_into_results(&dir, &cfg);
    for e in summary["global_front"].as_array().expect("front") {
        let path = results.join(e["file"].as_str().expect("file"));
        let file = json(&path);
        assert_eq!(
            file["network"], "recurrent",
            "the file says which kind it is"
        );
        let c = rf_homing::output::controllers::load_controller(&path).expect("loads");
        assert_eq!(
            c.network.kind(),
            rf_homing::model::brain::NetworkKind::Recurrent
        );
        assert_eq!(
            c.genome.reals.len(),
            rf_homing::model::recurrent::NUM_RECURRENT_REAL_GENES
        );
        assert_eq!(
            c.network.active_hidden() as u64,
            e["score"]["hidden_neurons"].as_u64().expect("hidden"),
            "F2 is still the switched-on neurons"
        );
    }
    // The trials evaluate the controllers as loaded: evaluate reproduces them from the files.
    evaluate_reproduces(&dir, &results, &summary);
}

#[test]
fn novelty_is_a_third_objective_the_same_for_any_threads_and_the_front_stays_on_f1_f2() {
    let dir = scratch("novelty");
    let cfg = memory_and_novelty(&dir);
    let run = |threads: usize| {
        let e = load(&cfg, on_threads(threads, Some(4)));
        let mut last = Vec::new();
        let outcome = run_watching_run_0(&e, |g| {
            last = g.population.iter().map(|m| m.score).collect();
        });
        (last, outcome)
    };
    let (scores, outcome) = run(1);
    assert!(
        scores
            .iter()
            .all(|s| s.novelty.is_some_and(|n| n.is_finite() && n >= 0.0)),
        "every individual has a novelty"
    );
    assert!(
        scores.iter().any(|s| s.novelty.is_some_and(|n| n > 0.0)),
        "behaviours differ"
    );
    // The reported fronts are non-dominated on (F1, F2) alone.
    for r in &outcome.runs {
        for a in &r.front {
            for b in &r.front {
                let dominates = b.score.f1 >= a.score.f1
                    && b.score.hidden_neurons <= a.score.hidden_neurons
                    && (b.score.f1 > a.score.f1 || b.score.hidden_neurons < a.score.hidden_neurons);
                assert!(
                    !dominates,
                    "{} is dominated on (F1, F2) by {}",
                    a.key, b.key
                );
            }
        }
    }
    let (scores2, outcome2) = run(2);
    assert_eq!(scores, scores2, "the same novelties for any thread count");
    let keys = |o: &rf_homing::experiment::runner::Outcome| {
        o.global_front
            .iter()
            .map(|c| (c.key, c.score))
            .collect::<Vec<_>>()
    };
    assert_eq!(keys(&outcome), keys(&outcome2));
}

#[test]
fn a_feed_forward_front_seeds_a_recurrent_curriculum_and_memory_is_never_dropped() {
    use rf_homing::model::brain::NetworkKind;
    let dir = scratch("lift");
    let earlier = dir.join("earlier");
    headless(&repo("tests/data/tiny.toml"), &earlier);
    // A recurrent experiment starting from the feed-forward front.
    let cfg = config(&dir, "\n[controller]\nkind = \"recurrent\"\n");
    let mut experiment = load(
        &cfg,
        Overrides {
            init_from: Some(earlier.clone()),
            generations: Some(1),
            ..Overrides::default()
        },
    );
    rf_homing::session::load_initial_population(&mut experiment).expect("lifted");
    let summary = json(&earlier.join("summary.json"));
    let front = summary["global_front"].as_array().expect("front");
    assert_eq!(experiment.initial_genomes.len(), front.len());
    for (g, e) in experiment.initial_genomes.iter().zip(front) {
        let c = json(&earlier.join(e["file"].as_str().expect("file")));
        let ff: Vec<f64> = serde_json::from_value(c["weights"].clone()).expect("weights");
        assert_eq!(g.reals.len(), NetworkKind::Recurrent.num_reals());
        assert_eq!(g.reals[..ff.len()], ff[..], "the feed-forward genes kept");
        assert!(
            g.reals[ff.len()..].iter().all(|&w| w == 0.0),
            "no memory yet"
        );
    }
    assert_every_run_ends_with_a_front(&experiment);

    // Back the other way: a recurrent front has memory, so it cannot seed a feed-forward run.
    let recurrent = dir.join("recurrent");
    headless(&cfg, &recurrent);
    let mut experiment = load(
        &repo("tests/data/tiny.toml"),
        Overrides {
            init_from: Some(recurrent.clone()),
            ..Overrides::default()
        },
    );
    let e = rf_homing::session::load_initial_population(&mut experiment)
        .expect_err("memory would be dropped")
        .to_string();
    assert!(
        e.contains("evolution.init_from") && e.contains("recurrent") && e.contains("memory"),
        "{e}"
    );
}

#[test]
fn a_feed_forward_front_seeds_direct_links_as_zeros_and_links_are_never_dropped() {
    use rf_homing::model::brain::NetworkKind;
    use rf_homing::model::recurrent::NUM_DIRECT_REAL_GENES;
    let dir = scratch("lift-direct");
    let earlier = dir.join("earlier");
    headless(&repo("tests/data/tiny.toml"), &earlier);
    let linked = config(
        &dir,
        "\n[controller]\nkind = \"recurrent\"\ndirect_links = true\n",
    );
    let seeded = |cfg: &Path, from: &Path| {
        load(
            cfg,
            Overrides {
                init_from: Some(from.to_owned()),
                generations: Some(1),
                ..Overrides::default()
            },
        )
    };
    let mut experiment = seeded(&linked, &earlier);
    rf_homing::session::load_initial_population(&mut experiment).expect("lifted");
    assert!(!experiment.initial_genomes.is_empty());
    for g in &experiment.initial_genomes {
        assert_eq!(g.reals.len(), NetworkKind::Recurrent.num_reals_with(true));
        assert!(
            g.reals[g.reals.len() - NUM_DIRECT_REAL_GENES..]
                .iter()
                .all(|&w| w == 0.0),
            "no direct links yet"
        );
    }
    assert_every_run_ends_with_a_front(&experiment);
    // An evolved front with direct links cannot seed a recurrent run without them.
    let with_links = dir.join("with-links");
    headless(&linked, &with_links);
    let without = config(&dir, "\n[controller]\nkind = \"recurrent\"\n");
    let mut experiment = seeded(&without, &with_links);
    let e = rf_homing::session::load_initial_population(&mut experiment)
        .expect_err("links would be dropped")
        .to_string();
    assert!(
        e.contains("evolution.init_from") && e.contains("controller.direct_links"),
        "{e}"
    );
}

#[test]
fn a_minimum_of_hidden_neurons_holds_for_every_individual_of_both_algorithms() {
    let dir = scratch("min-hidden");
    for algorithm in [AlgorithmName::Pde, AlgorithmName::Nsga2] {
        let cfg = config(&dir, "\n[controller]\nmin_hidden_neurons = 2\n");
        let experiment = load_without_robustness(
            &cfg,
            Overrides {
                algorithm: Some(algorithm),
                generations: Some(2),
                ..Overrides::default()
            },
        );
        let control = RunControl::default();
        let (outcome, states) =
            run_saving_states(&experiment, &control, Default::default(), |_| {});
        let states = states.all();
        assert!(states.len() >= experiment.config.runs * 2, "{algorithm:?}");
        for s in &states {
            for i in &s.engine.population {
                let on = i.genome.bits.iter().filter(|&&b| b).count();
                assert!(
                    on >= 2,
                    "{algorithm:?} run {}: {on} hidden neurons on",
                    s.run
                );
            }
        }
        for c in outcome.runs.iter().flat_map(|r| &r.front) {
            assert!(c.score.hidden_neurons >= 2, "{algorithm:?}: {:?}", c.score);
        }
    }
    // More than the network has is refused, naming the key.
    let cfg = config(&dir, "\n[controller]\nmin_hidden_neurons = 16\n");
    assert_refused(
        &cfg,
        &["controller.min_hidden_neurons must be from 0 to 15"],
    );
}

#[test]
fn direct_links_are_saved_as_such_replay_as_evolved_and_need_a_recurrent_network() {
    use rf_homing::model::ann::{NUM_INPUTS, NUM_OUTPUTS};
    use rf_homing::model::recurrent::{NUM_DIRECT_REAL_GENES, NUM_RECURRENT_REAL_GENES};
    let dir = scratch("direct-links");
    let cfg = config(
        &dir,
        "\n[controller]\nkind = \"recurrent\"\ndirect_links = true\nmin_hidden_neurons = 1\n",
    );
    let (results, summary) = run_into_results(&dir, &cfg);
    let mut first = None;
    for e in summary["global_front"].as_array().expect("front") {
        let path = results.join(e["file"].as_str().expect("file"));
        let file = json(&path);
        assert_eq!(file["network"], "recurrent");
        assert_eq!(file["direct_links"], true, "the file says it has them");
        let c = rf_homing::output::controllers::load_controller(&path).expect("loads");
        assert!(c.network.has_direct_links());
        assert_eq!(
            c.genome.reals.len(),
            NUM_RECURRENT_REAL_GENES + NUM_DIRECT_REAL_GENES
        );
        assert!(
            (0..NUM_OUTPUTS)
                .any(|o| (0..NUM_INPUTS).any(|i| c.network.weight_direct(o, i) != Some(0.0))),
            "evolved links"
        );
        first.get_or_insert(path);
    }
    // evaluate reproduces the experiment's trials from the files.
    evaluate_reproduces(&dir, &results, &summary);
    // A file whose flag and weights disagree is refused, naming both.
    let path = first.expect("a front");
    let text = std::fs::read_to_string(&path)
        .expect("file")
        .replace("\"direct_links\": true,", "\"direct_links\": false,");
    let tampered = dir.join("tampered.json");
    std::fs::write(&tampered, text).expect("write");
    let e = rf_homing::output::controllers::load_controller(&tampered)
        .expect_err("disagree")
        .to_string();
    assert!(
        e.contains("tampered.json")
            && e.contains(&format!(
                "a recurrent network needs {NUM_RECURRENT_REAL_GENES} weights, got {}",
                NUM_RECURRENT_REAL_GENES + NUM_DIRECT_REAL_GENES
            )),
        "{e}"
    );
    // The paper's network has no direct links: refused, naming the key.
    let cfg = config(&dir, "\n[controller]\ndirect_links = true\n");
    assert_refused(
        &cfg,
        &[
            "controller.direct_links needs a recurrent network",
            "kind = \"feedforward\"",
        ],
    );
}

#[test]
fn several_episodes_per_maze_average_f1_and_one_is_the_papers_evaluation() {
    use rf_homing::experiment::task::homing_task;
    use rf_homing::model::evo::Problem;
    let dir = scratch("repeats");
    let one = homing_task(&experiment_with(&dir, ""));
    let mut e = experiment_with(&dir, "");
    e.config.evolution.episodes_per_maze = 3;
    let three = homing_task(&e);
    // A front controller of the tiny experiment: it hears the emitter, so its F1 varies with
    // the noise.
    let earlier = dir.join("earlier");
    headless(&repo("tests/data/tiny.toml"), &earlier);
    let summary = json(&earlier.join("summary.json"));
    let file = summary["global_front"][0]["file"].as_str().expect("file");
    let genome = rf_homing::output::controllers::load_controller(&earlier.join(file))
        .expect("controller")
        .genome;
    let a = one.evaluate(&genome, 42).expect("one");
    let b = three.evaluate(&genome, 42).expect("three");
    // The first episode is the paper's one: same trajectory kept. (That the default of one
    // episode gives the results of before, bit for bit, is the golden summary's test in
    // tests/headless.rs.)
    assert_eq!(
        a.artifact.episodes[0].fitness_f1,
        b.artifact.episodes[0].fitness_f1
    );
    assert_eq!(b.artifact.episodes.len(), 1, "one kept per maze");
    // F1 is the mean of three episodes with their own noise: not the first alone.
    assert_ne!(a.objectives[0], b.objectives[0]);
    // The same three again: deterministic.
    assert_eq!(
        three.evaluate(&genome, 42).expect("again").objectives,
        b.objectives
    );
    let text = std::fs::read_to_string(repo("tests/data/tiny.toml"))
        .expect("tiny")
        .replace("[evolution]\n", "[evolution]\nepisodes_per_maze = 0\n");
    let cfg = dir.join("zero.toml");
    std::fs::write(&cfg, text).expect("write");
    assert_refused(&cfg, &["evolution.episodes_per_maze must be from 1 to 100"]);
}

#[test]
fn validation_redraws_each_runs_final_front_on_held_apart_mazes_the_same_for_any_threads() {
    check_validation(0);
}

#[test]
fn validation_with_a_hall_of_fame_also_chooses_among_earlier_fronts() {
    check_validation(1);
}

/// Runs the tiny experiment with three validation mazes (and a hall of fame of every
/// `hall_every`-th generation's front, 0: none) and checks each run's front against its last
/// checkpoint: the candidates, the choice, the same for two threads and after a resume.
fn check_validation(hall_every: usize) {
    use rf_homing::experiment::validation::Validation;
    use rf_homing::model::evo::Sense;
    use rf_homing::model::evo::pareto::non_dominated;
    let dir = scratch(&format!("validation-{hall_every}"));
    let cfg = config(
        &dir,
        &format!(
            "\n[evolution.validation]\ncount = 3\nhall_of_fame_every = {hall_every}\n\n[evolution.validation.spec]\nkind = \"mixed\"\n"
        ),
    );
    let experiment = |threads: usize| load_without_robustness(&cfg, on_threads(threads, None));
    // Every run's front as validated, the fronts the Validated events carried and each run's
    // last training front (ids and F1).
    type Front = Vec<(u64, f64, usize)>;
    let ids = |front: &[rf_homing::experiment::records::FrontController]| -> Front {
        front
            .iter()
            .map(|c| (c.key.id, c.score.f1, c.score.hidden_neurons))
            .collect()
    };
    let run = |threads: usize, resume: runner::Resume| {
        let e = experiment(threads);
        let control = RunControl::default();
        let (mut events, mut training) = (Vec::new(), std::collections::BTreeMap::new());
        // The GUI's view of the same stream (in a build with the GUI).
        #[cfg(feature = "gui")]
        let mut view = rf_homing::frontend::gui::view::ExperimentView::default();
        let (outcome, states) = run_saving_states(&e, &control, resume, |ev| {
            #[cfg(feature = "gui")]
            view.apply(ev);
            match ev {
                Event::Validated(v) => events.push((v.run, v.mazes, v.candidates, ids(&v.front))),
                Event::Generation(g) => {
                    training.insert(g.run, ids(&g.front));
                }
                _ => {}
            }
        });
        let fronts: Vec<Front> = outcome.runs.iter().map(|r| ids(&r.front)).collect();
        // Each chosen controller's generation: the last, or the one it was kept at.
        let generations: Vec<Vec<(u64, usize)>> = outcome
            .runs
            .iter()
            .map(|r| r.front.iter().map(|c| (c.key.id, c.generation)).collect())
            .collect();
        let validated: Vec<Front> = outcome
            .runs
            .iter()
            .map(|r| {
                r.front
                    .iter()
                    .map(|c| {
                        let v = c.validation.expect("a validated front");
                        (c.key.id, v.success_pct, c.score.hidden_neurons)
                    })
                    .collect()
            })
            .collect();
        #[cfg(feature = "gui")]
        for (r, front) in fronts.iter().enumerate() {
            assert_eq!(
                &ids(view.runs[&r].front()),
                front,
                "the GUI shows the validated front"
            );
        }
        // Each run's checkpoint after generation 2 and its last one.
        let all = states.all();
        let at = |generation: usize| -> Vec<RunCheckpoint> {
            let mut out: Vec<RunCheckpoint> = all
                .iter()
                .filter(|c| c.engine.generation == Some(generation))
                .cloned()
                .collect();
            out.sort_by_key(|c| c.run);
            out
        };
        let (middle, last) = (at(2), at(3));
        (
            fronts,
            events,
            training,
            last,
            validated,
            middle,
            generations,
        )
    };
    let (fronts, mut events, training, last, validated, middle, generations) =
        run(1, runner::Resume::default());
    assert_eq!((middle.len(), last.len()), (2, 2));
    events.sort_by_key(|e| e.0);
    assert_eq!(events.len(), 2, "one validated front per run");
    // Each run's candidates: its last population, then its hall of fame's others.
    let candidates_of = |c: &RunCheckpoint| -> Vec<(u64, rf_homing::model::evo::Genome)> {
        let pop = &c.engine.population;
        pop.iter()
            .map(|i| (i.id, i.genome.clone()))
            .chain(
                c.hall_of_fame
                    .iter()
                    .map(|h| &h.individual)
                    .filter(|h| pop.iter().all(|i| i.id != h.id))
                    .map(|h| (h.id, h.genome.clone())),
            )
            .collect()
    };
    if hall_every == 0 {
        assert!(last.iter().all(|c| c.hall_of_fame.is_empty()));
    } else {
        assert!(
            last.iter().any(|c| candidates_of(c).len() > 8),
            "earlier fronts add candidates"
        );
    }
    for (r, (run_index, mazes, candidates, front)) in events.iter().enumerate() {
        assert_eq!(
            (*run_index, *mazes, *candidates),
            (r, 3, candidates_of(&last[r]).len())
        );
        assert_eq!(
            front, &fronts[r],
            "the run's record keeps the validated front"
        );
    }

    // Each run's front is the non-dominated set of its last population on (validation
    // success, F2), each member driving in the three validation mazes with the same noise;
    // of members equal in both, the one of highest validation F1.
    let e = experiment(1);
    let validation = Validation::new(&e).expect("mazes").expect("asked for");
    assert_eq!(validation.mazes(), 3);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let mut any_changed = false;
    for (r, c) in last.iter().enumerate() {
        assert_eq!(c.engine.generation, Some(3));
        let all = candidates_of(c);
        let members: Vec<(u64, &rf_homing::model::evo::Genome)> =
            all.iter().map(|(id, g)| (*id, g)).collect();
        let scores = validation
            .scores(&members, c.seed, &pool, &|| false)
            .expect("scores");
        for s in &scores {
            let thirds = s.success_pct * 3.0 / 100.0;
            assert!(
                (thirds - thirds.round()).abs() < 1e-9,
                "a share of 3 episodes: {s:?}"
            );
        }
        let hidden = |k: usize| all[k].1.bits.iter().filter(|&&b| b).count();
        let points: Vec<Vec<f64>> = (0..members.len())
            .map(|k| vec![scores[k].success_pct, hidden(k) as f64])
            .collect();
        let mut keep = non_dominated(&points, &[Sense::Maximize, Sense::Minimize]);
        keep.sort_unstable();
        let mut expected: Vec<usize> = Vec::new();
        for k in keep {
            match expected.iter().position(|&b| points[b] == points[k]) {
                Some(i) if scores[k].f1 > scores[expected[i]].f1 => expected[i] = k,
                Some(_) => {}
                None => expected.push(k),
            }
        }
        expected.sort_unstable();
        let expected: Vec<(u64, f64, usize)> = expected
            .iter()
            .map(|&k| (all[k].0, scores[k].success_pct, hidden(k)))
            .collect();
        assert_eq!(validated[r], expected, "run {r}");
        for &(id, generation) in &generations[r] {
            let kept = c.hall_of_fame.iter().find(|h| h.individual.id == id);
            let in_population = c.engine.population.iter().any(|i| i.id == id);
            match kept {
                Some(h) if !in_population => {
                    assert_eq!(generation, h.generation, "kept at its front's generation");
                    assert!(generation < 3);
                }
                _ => assert_eq!(generation, 3, "from the last population"),
            }
        }
        any_changed |= training[&r].iter().map(|t| t.0).collect::<Vec<_>>()
            != fronts[r].iter().map(|t| t.0).collect::<Vec<_>>();
    }
    assert!(
        any_changed,
        "validation chose other controllers than training F1 did"
    );

    // The same for two threads, and from the runs' last checkpoints (a resume after the end).
    assert_eq!(run(2, runner::Resume::default()).0, fronts);
    let resume = runner::Resume {
        runs: last.into_iter().map(|c| (c.run, c)).collect(),
        trials: Vec::new(),
    };
    assert_eq!(
        run(1, resume).0,
        fronts,
        "resumed: the same validated fronts"
    );
    let resume = runner::Resume {
        runs: middle.into_iter().map(|c| (c.run, c)).collect(),
        trials: Vec::new(),
    };
    let mut resumed = run(1, resume);
    resumed.1.sort_by_key(|e| e.0);
    assert_eq!(
        (resumed.0, resumed.4, resumed.1),
        (fronts, validated, events),
        "resumed after generation 2 (the hall of fame from its checkpoint): the same"
    );
}

#[test]
fn validation_families_follow_the_first_spec_which_they_leave_as_it_was() {
    use rf_homing::experiment::validation::Validation;
    let dir = scratch("validation-families");
    let first = "\n[evolution.validation]\ncount = 3\n";
    let family = "\n[[evolution.validation.families]]\ncount = 2\n\n[evolution.validation.families.spec]\nkind = \"mixed\"\nwidth_m = 1.5\nheight_m = 1.5\nmin_way_m = 1.0\n";
    let alone = experiment_with(&dir, first);
    let both = experiment_with(&dir, &format!("{first}{family}"));
    let v = |e: &Experiment| Validation::new(e).expect("mazes").expect("asked for");
    let (alone_v, both_v) = (v(&alone), v(&both));
    assert_eq!(alone_v.mazes(), 3);
    assert_eq!(both_v.mazes(), 5, "3 of the spec, 2 of the family");
    assert_eq!(
        both.config.validation_episodes_per_candidate(),
        alone.config.validation_episodes_per_candidate() + 2,
        "the family's mazes are driven too"
    );
    let mazes = |v: &Validation| {
        v.generated_mazes()
            .iter()
            .map(|m| (**m).clone())
            .collect::<Vec<_>>()
    };
    let (alone_m, both_m) = (mazes(&alone_v), mazes(&both_v));
    assert_eq!(
        both_m[..3],
        alone_m[..],
        "the first spec's mazes as without families"
    );
    for m in &both_m[3..] {
        assert!(m.problems().is_empty(), "a valid maze");
        assert_eq!(
            (m.arena.width_m, m.arena.height_m),
            (1.5, 1.5),
            "the family's size"
        );
    }
    assert_ne!(both_m[3], both_m[4], "each family maze its own draw");
    assert!(
        alone_m.iter().all(|m| m.arena.width_m == 1.0),
        "the spec's 1-m arenas"
    );
    // A family's bad values are refused and named, and so is the total.
    assert_refused(
        &config(
            &dir,
            &format!(
                "{first}\n[[evolution.validation.families]]\ncount = 0\n\n[evolution.validation.families.spec]\nwidth_m = 0.1\n"
            ),
        ),
        &[
            "evolution.validation.families[0].count must be from 1",
            "evolution.validation.families[0].spec: width_m",
            "experiment.toml",
        ],
    );
    assert_refused(
        &config(
            &dir,
            "\n[evolution.validation]\ncount = 300\n\n[[evolution.validation.families]]\ncount = 101\n",
        ),
        &[
            "evolution.validation (count and the families' counts together) must be from 1 to 400, got 401",
        ],
    );
}

#[test]
fn validation_settings_are_checked_and_named() {
    let dir = scratch("validation-bad");
    for (extra, expected) in [
        (
            "\n[evolution.validation]\ncount = 0\n",
            "evolution.validation.count",
        ),
        (
            "\n[evolution.validation]\ncount = 2\nepisodes_per_maze = 0\n",
            "evolution.validation.episodes_per_maze",
        ),
        ("\n[evolution.validation]\ncount = 2\nseeds = 3\n", "seeds"),
        (
            "\n[evolution.validation]\ncount = 2\nhall_of_fame_every = 4\n",
            "evolution.validation.hall_of_fame_every",
        ),
        (
            "\n[evolution.validation]\ncount = 2\n\n[evolution.validation.spec]\nwidth_m = -1.0\n",
            "evolution.validation.spec",
        ),
    ] {
        // The error says what is wrong and names the file.
        assert_refused(&config(&dir, extra), &[expected, "experiment.toml"]);
    }
    // The arena's guard needs named training mazes.
    let cfg = config(
        &dir,
        "\n[evolution.generated]\ncount = 1\nresample_every = 1\n\n[evolution.validation]\ncount = 2\nwith_training_mazes = true\n",
    );
    let text = std::fs::read_to_string(&cfg)
        .expect("config")
        .replace("mazes = [\"arena\"]\n", "mazes = []\n");
    std::fs::write(&cfg, text).expect("config");
    assert_refused(&cfg, &["evolution.validation.with_training_mazes"]);
}

#[test]
fn validated_fronts_are_saved_reported_and_reloaded_with_their_validation() {
    let dir = scratch("validation-files");
    let cfg = config(
        &dir,
        "\n[evolution.validation]\ncount = 2\nepisodes_per_maze = 2\n",
    );
    let (results, summary) = run_into_results(&dir, &cfg);
    let runs = summary["runs"].as_array().expect("runs");
    assert_eq!(runs.len(), 2);
    for entry in runs
        .iter()
        .flat_map(|r| r["front"].as_array().expect("front"))
        .chain(summary["global_front"].as_array().expect("global"))
    {
        let v = &entry["validation"];
        let pct = v["success_pct"].as_f64().expect("a validation success");
        assert!(
            (0.0..=100.0).contains(&pct) && v["f1"].as_f64().is_some(),
            "{entry}"
        );
        // Two mazes, two episodes each: a multiple of 25 %.
        assert!((pct / 25.0 - (pct / 25.0).round()).abs() < 1e-9, "{pct}");
        let file = results.join(entry["file"].as_str().expect("file"));
        let c = rf_homing::output::controllers::load_controller(&file).expect("loads");
        assert_eq!(c.validation.map(|v| v.success_pct), Some(pct));
    }
    let report = std::fs::read_to_string(results.join("REPORT.md")).expect("report");
    assert!(report.contains("validation success %"), "{report}");
    assert!(
        report.contains("chosen on 2 generated validation mazes (mixed, never trained on)"),
        "{report}"
    );
    // With families, the report counts and names every validation maze.
    let mut with_families = rf_homing::output::results::load_summary(&results).expect("summary");
    let v = with_families
        .config
        .evolution
        .validation
        .as_mut()
        .expect("validated");
    v.families = vec![common::maze_family(
        3,
        rf_homing::model::maze::generate::MazeKind::default(),
        1.5,
        1.5,
    )];
    let rewritten = dir.join("report-with-families");
    std::fs::create_dir_all(&rewritten).expect("dir");
    rf_homing::output::report::write_report(&rewritten, &with_families, &[]).expect("report");
    let report = std::fs::read_to_string(rewritten.join("REPORT.md")).expect("report");
    assert!(
        report.contains(
            "chosen on 5 generated validation mazes (2 × mixed; 3 × mixed, 1.5 × 1.5 m, never trained on)"
        ),
        "{report}"
    );
    // The episodes counted include validation's: 2 runs × 8 members × 2 mazes × 2 episodes.
    let plain = dir.join("plain");
    let plain_dir = dir.join("plain-config");
    std::fs::create_dir_all(&plain_dir).expect("dir");
    let plain_cfg = config(&plain_dir, "");
    headless(&plain_cfg, &plain);
    // Evolution's episodes (the same runs either way) and validation's, the tests' apart.
    let evolution = |p: &Path| {
        let s = json(&p.join("summary.json"));
        s["episodes"].as_u64().expect("n")
            - s["robustness"].as_array().expect("trials").len() as u64
    };
    assert_eq!(evolution(&results), evolution(&plain) + 2 * 8 * 2 * 2);
}

#[test]
fn validation_can_include_the_named_training_mazes() {
    use rf_homing::experiment::validation::Validation;
    let dir = scratch("validation-named");
    let generated = experiment_with(&dir, "\n[evolution.validation]\ncount = 2\n");
    let both = experiment_with(
        &dir,
        "\n[evolution.validation]\ncount = 2\nwith_training_mazes = true\n",
    );
    assert_eq!(both.evolution_mazes.len(), 1, "the tiny experiment's arena");
    let v = |e: &Experiment| Validation::new(e).expect("mazes").expect("asked for");
    assert_eq!(v(&generated).mazes(), 2);
    assert_eq!(v(&both).mazes(), 3);
    assert_eq!(v(&both).episodes_per_run(8), 24);
    // A member's success is the lower of the generated mazes' and the arena's (there, one
    // episode: 0 or 100 %); its generated episodes are the same ones either way.
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let n = rf_homing::model::brain::NetworkKind::FeedForward.num_reals();
    let genomes: Vec<rf_homing::model::evo::Genome> = (0..6u64)
        .map(|g| rf_homing::model::evo::Genome {
            reals: (0..n)
                .map(|k| (((k as u64) * (7 + g)) % 11) as f64 / 5.0 - 1.0)
                .collect(),
            bits: (0..15).map(|h| (h + g) % 3 != 0).collect(),
        })
        .collect();
    let members: Vec<(u64, &rf_homing::model::evo::Genome)> = genomes
        .iter()
        .enumerate()
        .map(|(i, g)| (i as u64, g))
        .collect();
    let alone = v(&generated)
        .scores(&members, 99, &pool, &|| false)
        .expect("scores");
    let guarded = v(&both)
        .scores(&members, 99, &pool, &|| false)
        .expect("scores");
    for (a, g) in alone.iter().zip(&guarded) {
        assert!(
            g.success_pct == a.success_pct || (g.success_pct == 0.0 && a.success_pct > 0.0),
            "{a:?} {g:?}"
        );
    }
}

#[test]
fn a_stop_during_validation_ends_the_run_interrupted_and_a_resume_validates_it() {
    let dir = scratch("validation-stop");
    let cfg = config(&dir, "\n[evolution.validation]\ncount = 3\n");
    let e = load_without_robustness(&cfg, Overrides::default());
    let last = e.config.generations;
    // Stopped as the runs' last generation is reported: validation starts stopped.
    let control = RunControl::default();
    let mut validated = 0;
    let (outcome, states) = run_saving_states(&e, &control, Default::default(), |ev| match ev {
        Event::Generation(g) if g.generation == last => control.stop(),
        Event::Validated(_) => validated += 1,
        _ => {}
    });
    assert!(
        outcome.interrupted,
        "a stopped validation is an interrupted run"
    );
    assert_eq!(validated, 0);
    assert!(
        outcome
            .runs
            .iter()
            .flat_map(|r| &r.front)
            .all(|c| c.validation.is_none()),
        "the training fronts are kept"
    );
    // Resumed from the last checkpoints, validation runs and the experiment completes.
    let mut all = states.all();
    all.retain(|c| c.engine.generation == Some(last));
    let control = RunControl::default();
    let mut setup = Setup::new(&control);
    setup.resume = runner::Resume {
        runs: all.into_iter().map(|c| (c.run, c)).collect(),
        trials: Vec::new(),
    };
    let resumed = runner::run_experiment(&e, setup, |_| {}).expect("resumes");
    assert!(!resumed.interrupted);
    assert!(
        resumed
            .runs
            .iter()
            .flat_map(|r| &r.front)
            .all(|c| c.validation.is_some())
    );
}

/// `--revalidate SOURCE` with the experiment file `cfg` into `out`.
fn revalidate(cfg: &Path, source: &Path, out: &Path) -> std::process::Output {
    common::headless(cfg, out)
        .arg("--revalidate")
        .arg(source)
        .output()
        .expect("runs")
}

/// [`revalidate`], which must succeed.
fn revalidates(cfg: &Path, source: &Path, out: &Path) {
    let run = revalidate(cfg, source, out);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
}

#[test]
fn revalidate_chooses_a_finished_experiment_again_as_a_fresh_run_of_the_new_choice_would() {
    let dir = scratch("revalidate");
    let written = |name: &str, extra: &str, trials: &str| {
        let sub = dir.join(name);
        std::fs::create_dir_all(&sub).expect("dir");
        let cfg = config(&sub, extra);
        let text = std::fs::read_to_string(&cfg).expect("cfg");
        std::fs::write(&cfg, text.replace("trials = 2", trials)).expect("cfg");
        cfg
    };
    let a = written(
        "a",
        "\n[evolution.validation]\ncount = 2\nhall_of_fame_every = 1\n",
        "trials = 2",
    );
    // Another choice (more mazes, more episodes each, the training mazes beside them) and
    // other tests (three trials a maze): the same evolution.
    let b = written(
        "b",
        "\n[evolution.validation]\ncount = 3\nepisodes_per_maze = 2\nhall_of_fame_every = 1\nwith_training_mazes = true\n",
        "trials = 3",
    );
    let (a_results, b_fresh) = (dir.join("a-results"), dir.join("b-fresh"));
    headless(&a, &a_results);
    headless(&b, &b_fresh);
    let b_again = dir.join("b-again");
    revalidates(&b, &a_results, &b_again);
    assert_eq!(
        common::summary_without_wall_time(&b_again),
        common::summary_without_wall_time(&b_fresh),
        "chosen again from a's checkpoints: what a fresh run of b gives"
    );
    let history = |d: &Path| std::fs::read_to_string(d.join("history.csv")).expect("history");
    assert_eq!(history(&b_again), history(&b_fresh));
    assert_eq!(history(&b_again), history(&a_results));
    // Its own checkpoints are whole: back to a's choice from it, a's results.
    let a_again = dir.join("a-again");
    revalidates(&a, &b_again, &a_again);
    assert_eq!(
        common::summary_without_wall_time(&a_again),
        common::summary_without_wall_time(&a_results)
    );
    // What would evolve otherwise is refused, naming the folder and the keys, and writes
    // nothing.
    let other = written(
        "other",
        "\n[evolution.validation]\ncount = 3\nhall_of_fame_every = 2\n",
        "trials = 2",
    );
    let text = std::fs::read_to_string(&other).expect("cfg");
    std::fs::write(&other, text.replace("generations = 3", "generations = 4")).expect("cfg");
    let refused = dir.join("refused");
    let run = revalidate(&other, &a_results, &refused);
    let err = String::from_utf8_lossy(&run.stderr);
    assert!(!run.status.success());
    for part in [
        "--revalidate",
        "a-results",
        "generations",
        "evolution.validation.hall_of_fame_every",
        "the folder's seed is 7",
    ] {
        assert!(err.contains(part), "{part:?} in {err}");
    }
    assert!(!refused.join("summary.json").exists());
    // Its own source as --out, a folder with no checkpoint: refused too.
    let run = revalidate(&b, &a_results, &a_results);
    assert!(!run.status.success());
    assert!(String::from_utf8_lossy(&run.stderr).contains("an input of this command"));
    let run = revalidate(&b, &dir.join("b"), &dir.join("nothing"));
    assert!(!run.status.success());
    assert!(String::from_utf8_lossy(&run.stderr).contains("no checkpoint there"));
}
