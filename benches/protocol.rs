//! The paper protocol's mix of episodes (`cargo bench --bench protocol`): a random initial population, an evolved front and robustness trials, each timed per control step with the share of steps rapier's solver takes, and a short protocol run end to end.
//!
//! The evolved front is the paper protocol's (seed 2008, `benches/data/paper-front/`, every
//! run's front as the robustness tests take them). `-- --quick` runs each mix once with few
//! episodes and skips the end-to-end run: a fixed workload for `valgrind --tool=callgrind`.
//! `-- --census rapier|parry` runs the whole paper protocol (10 runs × 100 generations and the
//! robustness trials, seed 2008, 2 threads) under one contact model and counts its control
//! steps by kind and phase; under `rapier` it is main's protocol step for step.
//! `-- --compare-models` scores that front under both contact models, the same seeds: F1 in
//! the arena and success in the test mazes.

#![allow(clippy::expect_used, clippy::unwrap_used)] // a panic is how a test or a benchmark reports failure

use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

use rf_homing::experiment::config::{Experiment, Overrides};
use rf_homing::experiment::mazes::NamedMaze;
use rf_homing::experiment::records::{FrontController, Score};
use rf_homing::experiment::runner;
use rf_homing::experiment::task::{HomingTask, ann_controller, homing_task};
use rf_homing::model::brain::Brain;
use rf_homing::model::evo::{
    AlgorithmConfig, Engine, Evaluation, EvaluationError, Genome, Problem, RunControl, Sense,
};
use rf_homing::model::maze::Maze;
use rf_homing::model::rng::derive_seed;
use rf_homing::model::robot::RobotModel;
use rf_homing::model::sim::{ContactModel, Episode, run_episode};

mod common;
use common::{median, paper_front};

/// The paper's episode length in control steps (60 s of 32 ms).
const STEPS_PER_EPISODE: usize = 1875;

/// The genomes of one random initial population of the paper's PDE.
fn random_population(experiment: &Experiment, task: &HomingTask, seed: u64) -> Vec<Genome> {
    let algorithm = AlgorithmConfig::Pde(experiment.config.pde.clone()).build::<HomingTask>();
    algorithm
        .initial_genomes(task, seed)
        .into_iter()
        .map(|(g, _)| g)
        .collect()
}

/// One group of episodes: a network, a maze and a seed each.
struct Mix<'a> {
    name: &'static str,
    model: &'a RobotModel,
    episodes: Vec<(Brain, &'a NamedMaze, u64)>,
}

impl Mix<'_> {
    fn steps(&self) -> usize {
        self.episodes
            .iter()
            .map(|(_, m, _)| Episode::new(&m.maze, &RobotModel::default(), 0).total_steps())
            .sum()
    }

    /// Seconds to run every episode once, one thread.
    fn run_once(&self, model: &RobotModel, stride: usize) -> f64 {
        let t = Instant::now();
        for (network, maze, seed) in &self.episodes {
            let mut c = ann_controller(network, self.model);
            std::hint::black_box(run_episode(&maze.maze, model, &mut c, *seed, stride));
        }
        t.elapsed().as_secs_f64()
    }

    /// Share of control steps that went through rapier's solver, and collisions per episode.
    fn solver_share(&self, model: &RobotModel) -> (f64, f64) {
        let (mut solver, mut all, mut collisions) = (0usize, 0usize, 0u32);
        for (network, maze, seed) in &self.episodes {
            let mut c = ann_controller(network, self.model);
            let mut e = Episode::new(&maze.maze, model, *seed);
            while !e.is_done() {
                e.step(&mut c);
                all += 1;
                solver += usize::from(!e.world().last_step_was_free());
            }
            collisions += e.collisions();
        }
        (
            solver as f64 / all.max(1) as f64,
            f64::from(collisions) / self.episodes.len().max(1) as f64,
        )
    }
}

/// The homing task evaluated under a chosen contact model, counting control steps: every
/// evaluation is [`HomingTask::evaluate`]'s (the same seeds, the same mean F1), stepped by hand.
struct Census {
    task: HomingTask,
    contact: ContactModel,
    steps: AtomicU64,
    /// Steps that were not free motion (rapier's solver ran, or a push took place).
    contact_steps: AtomicU64,
}

impl Census {
    fn count(&self, network: &Brain, maze: &Maze, seed: u64) -> f64 {
        let mut controller = ann_controller(network, &self.task.model);
        let mut e = Episode::with_contact_model(maze, &self.task.model, seed, self.contact);
        let (mut steps, mut contact) = (0, 0);
        while !e.is_done() {
            e.step(&mut controller);
            steps += 1;
            contact += u64::from(!e.world().last_step_was_free());
        }
        self.steps.fetch_add(steps, Ordering::Relaxed);
        self.contact_steps.fetch_add(contact, Ordering::Relaxed);
        e.fitness_f1()
    }

    fn take(&self) -> (u64, u64) {
        (
            self.steps.swap(0, Ordering::Relaxed),
            self.contact_steps.swap(0, Ordering::Relaxed),
        )
    }
}

impl Problem for Census {
    type Artifact = ();
    fn num_reals(&self) -> usize {
        self.task.num_reals()
    }
    fn num_bits(&self) -> usize {
        self.task.num_bits()
    }
    fn real_bounds(&self) -> (f64, f64) {
        self.task.real_bounds()
    }
    fn senses(&self) -> Vec<Sense> {
        self.task.senses()
    }
    fn objective_names(&self) -> Vec<String> {
        self.task.objective_names()
    }
    fn reference_point(&self) -> Vec<f64> {
        self.task.reference_point()
    }
    fn evaluate(&self, genome: &Genome, seed: u64) -> Result<Evaluation<()>, EvaluationError> {
        let network = self
            .task
            .network(genome)
            .map_err(|e| EvaluationError(e.to_string()))?;
        let hidden = network.active_hidden();
        let f1s: Vec<f64> = self
            .task
            .mazes
            .iter()
            .enumerate()
            .map(|(k, maze)| self.count(&network, maze, derive_seed(seed, &[k as u64])))
            .collect();
        let score = Score {
            f1: f1s.iter().sum::<f64>() / f1s.len().max(1) as f64,
            hidden_neurons: hidden,
            novelty: None,
        };
        Ok(Evaluation {
            objectives: self.task.objectives.values(&score),
            artifact: (),
        })
    }
}

/// The whole paper protocol under one contact model, its control steps counted by phase.
fn census(contact: ContactModel) {
    let experiment = Experiment::load(None, &Overrides::default()).expect("paper config");
    let cfg = &experiment.config;
    let census = Arc::new(Census {
        task: homing_task(&experiment),
        contact,
        steps: AtomicU64::new(0),
        contact_steps: AtomicU64::new(0),
    });
    let pool = Arc::new(
        rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .expect("pool"),
    );
    let started = Instant::now();
    let mut phases = [(0u64, 0u64, 0.0f64); 3]; // (steps, contact steps, seconds)
    let mut fronts = Vec::new();
    let mut best_f1 = f64::NEG_INFINITY;
    for run in 0..cfg.runs {
        let seed = runner::run_seed(cfg.seed, run);
        let mut engine =
            Engine::with_pool(census.clone(), cfg.algorithm_config(), seed, pool.clone())
                .expect("engine");
        let mut last = None;
        for g in 0..=cfg.generations {
            let t = Instant::now();
            let report = engine.step().expect("generation");
            let (steps, contact) = census.take();
            let phase = &mut phases[usize::from(g > 0)];
            phase.0 += steps;
            phase.1 += contact;
            phase.2 += t.elapsed().as_secs_f64();
            last = Some(report);
        }
        let report = last.expect("a generation");
        for m in &report.front {
            best_f1 = best_f1.max(m.objectives[0]);
            fronts.push((run, m.id, m.genome.clone()));
        }
    }
    let t = Instant::now();
    let rseed = runner::robustness_seed(cfg.seed);
    let jobs: Vec<(usize, usize, usize)> = (0..fronts.len())
        .flat_map(|c| {
            (0..experiment.test_mazes.len())
                .flat_map(move |m| (0..cfg.robustness.trials).map(move |t| (c, m, t)))
        })
        .collect();
    pool.install(|| {
        use rayon::prelude::*;
        jobs.par_iter().for_each(|&(c, m, t)| {
            let (run, id, genome) = &fronts[c];
            let network = census.task.network(genome).expect("genome");
            let s = derive_seed(rseed, &[*run as u64, *id, m as u64, t as u64]);
            census.count(&network, &experiment.test_mazes[m].maze, s);
        });
    });
    let (steps, contact_steps) = census.take();
    phases[2] = (steps, contact_steps, t.elapsed().as_secs_f64());
    let total = started.elapsed().as_secs_f64();
    println!(
        "census of the paper protocol under {contact:?}: {total:.1} s; best F1 of the runs' fronts {best_f1:.6}, {} front controllers",
        fronts.len()
    );
    for ((steps, contact_steps, secs), name) in phases.iter().zip([
        "initial populations",
        "generations 1-100",
        "robustness trials",
    ]) {
        println!(
            "  {name}: {steps} control steps, {:.1} % not free motion, {secs:.1} s ({:.1} % of the time)",
            100.0 * *contact_steps as f64 / (*steps).max(1) as f64,
            100.0 * secs / total
        );
    }
}

/// The paper front under both contact models: mean F1 over 10 arena episodes per controller,
/// and success over 3 trials per controller and test maze, the same seeds for both.
fn compare_models() {
    let experiment = Experiment::load(None, &Overrides::default()).expect("paper config");
    let model = homing_task(&experiment).model;
    let front = paper_front();
    let arena = &experiment.evolution_mazes[0].maze;
    println!(
        "the paper front (seed 2008, made under the rapier solver model) under both contact models:"
    );
    let mut f1_pairs = Vec::new();
    for contact in [ContactModel::RapierSolver, ContactModel::ParryProjection] {
        let run = |maze: &Maze, c: &FrontController, seed: u64| {
            let mut controller = ann_controller(&c.network, &model);
            let mut e = Episode::with_contact_model(maze, &model, seed, contact);
            while !e.is_done() {
                e.step(&mut controller);
            }
            (
                e.fitness_f1(),
                e.reached_at_secs().is_some(),
                e.collisions(),
            )
        };
        let f1: Vec<f64> = front
            .iter()
            .enumerate()
            .map(|(k, c)| {
                (0..10)
                    .map(|t| run(arena, c, derive_seed(21, &[k as u64, t])).0)
                    .sum::<f64>()
                    / 10.0
            })
            .collect();
        let mean_f1 = f1.iter().sum::<f64>() / f1.len() as f64;
        let mut line = format!("  {contact:?}: mean F1 in the arena {mean_f1:.1}; success");
        for (m, maze) in experiment.test_mazes.iter().enumerate() {
            let (mut ok, mut all, mut collisions) = (0, 0, 0);
            for (k, c) in front.iter().enumerate() {
                for t in 0..3 {
                    let (_, reached, hits) =
                        run(&maze.maze, c, derive_seed(22, &[k as u64, m as u64, t]));
                    ok += usize::from(reached);
                    all += 1;
                    collisions += hits;
                }
            }
            line += &format!(
                " {} {:.1} % ({:.1} collisions),",
                maze.stem,
                100.0 * ok as f64 / all as f64,
                f64::from(collisions) / all as f64
            );
        }
        println!("{}", line.trim_end_matches(','));
        f1_pairs.push(f1);
    }
    let diffs: Vec<f64> = f1_pairs[0]
        .iter()
        .zip(&f1_pairs[1])
        .map(|(a, b)| b - a)
        .collect();
    let mean = diffs.iter().sum::<f64>() / diffs.len() as f64;
    let worst = diffs.iter().fold(0.0_f64, |w, d| w.max(d.abs()));
    println!(
        "  per controller, F1 (projection − solver): mean {mean:+.1}, largest {worst:.1} (of F1 ≈ 100–370)"
    );
}

fn main() {
    if std::env::args().any(|a| a == "--compare-models") {
        compare_models();
        return;
    }
    if let Some(model) = std::env::args().skip_while(|a| a != "--census").nth(1) {
        census(match model.as_str() {
            "rapier" => ContactModel::RapierSolver,
            _ => ContactModel::ParryProjection,
        });
        return;
    }
    let quick = std::env::args().any(|a| a == "--quick");
    let experiment = Experiment::load(None, &Overrides::default()).expect("paper config");
    let task = &homing_task(&experiment);
    let model = &task.model;
    let stride = experiment.config.episode.trajectory_stride_steps;
    let arena = experiment.evolution_mazes[0].clone();
    let front = paper_front();
    let per_group = if quick { 4 } else { usize::MAX };

    let population: Vec<Genome> = (0..if quick { 1 } else { 2 })
        .flat_map(|k| random_population(&experiment, task, derive_seed(2008, &[k])))
        .take(per_group.saturating_mul(2))
        .collect();
    let random = Mix {
        name: "random initial population (arena)",
        model,
        episodes: population
            .iter()
            .enumerate()
            .map(|(k, g)| {
                let network = task.network(g).expect("genome");
                (network, &arena, derive_seed(11, &[k as u64]))
            })
            .collect(),
    };
    let evolved = Mix {
        name: "evolved front (arena)",
        model,
        episodes: front
            .iter()
            .take(per_group)
            .enumerate()
            .map(|(k, c)| (c.network.clone(), &arena, derive_seed(12, &[k as u64])))
            .collect(),
    };
    let robustness = Mix {
        name: "robustness trials (5 test mazes)",
        model,
        episodes: front
            .iter()
            .take(per_group)
            .enumerate()
            .flat_map(|(k, c)| {
                experiment
                    .test_mazes
                    .iter()
                    .enumerate()
                    .map(move |(m, maze)| {
                        (
                            c.network.clone(),
                            maze,
                            derive_seed(13, &[k as u64, m as u64]),
                        )
                    })
            })
            .collect(),
    };

    println!("rf-homing protocol mix (one thread; median of repetitions)");
    let reps = if quick { 1 } else { 5 };
    let mut per_step_us = Vec::new();
    for mix in [&random, &evolved, &robustness] {
        let steps = mix.steps();
        let secs = median((0..reps).map(|_| mix.run_once(model, stride)).collect());
        let us = secs / steps as f64 * 1e6;
        per_step_us.push(us);
        let (share, collisions) = if quick {
            (f64::NAN, f64::NAN)
        } else {
            mix.solver_share(model)
        };
        println!(
            "{}: {} episodes, {:.3} µs per control step, {:.2} ms per 60-s episode; steps not in free motion (solver or contact) {:.1} %, {:.1} collisions per episode",
            mix.name,
            mix.episodes.len(),
            us,
            us * STEPS_PER_EPISODE as f64 / 1e3,
            share * 100.0,
            collisions
        );
    }
    if quick {
        return;
    }
    // The paper protocol: 10 initial populations of 30, 52,265 evaluations in all, 435 trials.
    let (initial, evaluations, trials) = (300.0, 52_265.0, 435.0);
    let core_secs = STEPS_PER_EPISODE as f64
        * 1e-6
        * (initial * per_step_us[0]
            + (evaluations - initial) * per_step_us[1]
            + trials * per_step_us[2]);
    println!(
        "the paper protocol's mix ({initial} random + {} evolved-like evaluations + {trials} trials): {core_secs:.1} core-seconds of episodes, {:.1} s on 2 ideal cores",
        evaluations - initial,
        core_secs / 2.0
    );

    // A short protocol end to end: the runner, PDE's rejected children, robustness, on 2 threads.
    let overrides = Overrides {
        runs: Some(2),
        generations: Some(10),
        threads: Some(2),
        ..Overrides::default()
    };
    let short = Experiment::load(None, &overrides).expect("config");
    let times: Vec<(f64, u64)> = (0..3)
        .map(|_| {
            let out = runner::run(&short, &RunControl::default(), |_| {}).expect("run");
            (out.wall_time_secs, out.episodes)
        })
        .collect();
    let episodes = times[0].1;
    let secs = median(times.iter().map(|t| t.0).collect());
    println!(
        "short protocol (2 runs × 10 generations + robustness, 2 threads): {episodes} episodes in {secs:.2} s = {:.0} episodes/s, {:.3} µs per control step per core",
        episodes as f64 / secs,
        secs * 2.0 / (episodes as f64 * STEPS_PER_EPISODE as f64) * 1e6
    );
}
