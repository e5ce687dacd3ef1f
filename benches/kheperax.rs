//! Kheperax benchmarks (`cargo bench --bench kheperax`): one 250-step episode in the standard maze under both contacts, its parts (the lasers, the collision test, the policy), and one MAP-Elites generation of `assets/experiments/kheperax-me.toml` (batch 2048) on 1 and 2 threads.
//!
//! A plain harness: each figure is the median of several timed repetitions. BENCHMARKS.md
//! records them beside the main binary's (`scripts/compare_kheperax.sh` times the whole
//! experiment against the old binary and Kheperax itself).

#![allow(clippy::expect_used, clippy::unwrap_used)] // a panic is how a benchmark reports failure

use std::hint::black_box;
use std::path::Path;
use std::sync::Arc;
use std::time::Instant;

use rand::RngExt;
use rf_homing::experiment::config::{Experiment, Overrides};
use rf_homing::model::evo::Engine;
use rf_homing::model::kheperax::{
    Contact, DEFAULT_EPISODE_STEPS, KheperaxWorld, Mlp, Pose32, initial_params, run_episode,
};
use rf_homing::model::rng::rng_from_seed;

mod common;
use common::{maze, paired_medians, time};

/// Policies timed per repetition.
const POLICIES: usize = 256;

/// Kheperax's initial policies, their parameters spread a little further (as evolved ones
/// are), so that some drive into walls.
fn policies() -> Vec<Mlp> {
    let mut rng = rng_from_seed(26);
    (0..POLICIES)
        .map(|_| {
            let p: Vec<f64> = initial_params(&mut rng)
                .into_iter()
                .map(|v| v + 0.3 * rng.random_range(-1.0..1.0))
                .collect();
            Mlp::from_params(&p, &[]).expect("66 parameters")
        })
        .collect()
}

fn main() {
    let maze = maze("kheperax/standard");
    let world = KheperaxWorld::from_maze(&maze);
    let policies = policies();
    println!("Kheperax benchmarks (median of repetitions, one core unless said)");
    for (name, contact) in [
        ("kheperax-exact", Contact::KheperaxExact),
        ("sliding", Contact::Sliding),
    ] {
        let secs = time(15, || {
            for p in &policies {
                black_box(run_episode(&world, p, DEFAULT_EPISODE_STEPS, contact, 10));
            }
        });
        let per = secs / POLICIES as f64;
        println!(
            "episode (standard maze, 250 steps, {name}): {:.1} µs = {:.0} episodes/s, {:.0} ns a step",
            per * 1e6,
            1.0 / per,
            per / DEFAULT_EPISODE_STEPS as f64 * 1e9
        );
    }
    // The parts, on poses spread over the maze.
    let mut rng = rng_from_seed(7);
    let poses: Vec<Pose32> = (0..4096)
        .map(|_| Pose32 {
            x: rng.random_range(0.0..1.0),
            y: rng.random_range(0.0..1.0),
            angle: rng.random_range(-std::f32::consts::PI..std::f32::consts::PI),
        })
        .collect();
    let per_pose = |secs: f64| secs / poses.len() as f64 * 1e9;
    let lasers = time(31, || {
        for &p in &poses {
            black_box(world.lasers(black_box(p)));
        }
    });
    let collision = time(31, || {
        for &p in &poses {
            black_box(world.collides_and_bumpers(black_box(p)));
        }
    });
    let obs = [0.1, -1.0, 0.05, -1.0, 1.0];
    let act = time(31, || {
        for p in &policies {
            black_box(p.act(black_box(&obs)));
        }
    }) / POLICIES as f64
        * 1e9;
    println!(
        "parts ({} walls): three lasers {:.0} ns, collision and bumpers {:.0} ns, policy {act:.0} ns",
        world.walls().len(),
        per_pose(lasers),
        per_pose(collision)
    );

    // One generation of the experiment, after the initial batch.
    let experiment = Experiment::load(
        Some(Path::new(&format!(
            "{}/assets/experiments/kheperax-me.toml",
            env!("CARGO_MANIFEST_DIR")
        ))),
        &Overrides::default(),
    )
    .expect("kheperax-me");
    let task = Arc::new(rf_homing::experiment::task::homing_task(&experiment));
    let mut engines: Vec<Engine<_>> = [1, 2]
        .iter()
        .map(|&threads| {
            let mut e = Engine::new(
                task.clone(),
                experiment.config.algorithm_config(),
                0,
                threads,
            )
            .expect("engine");
            e.step().expect("initial batch");
            e
        })
        .collect();
    // Alternate 1 and 2 threads so that the machine's drifting load hits both alike.
    let pairs: Vec<(f64, f64)> = (0..5)
        .map(|_| {
            let mut one = |k: usize| {
                let t = Instant::now();
                engines[k].step().expect("generation");
                t.elapsed().as_secs_f64()
            };
            (one(0), one(1))
        })
        .collect();
    let (one, two, ratio) = paired_medians(&pairs);
    println!(
        "one MAP-Elites generation (kheperax-me: 2048 episodes of 250 steps): {:.0} ms on 1 thread ({:.0} episodes/s), {:.0} ms on 2 ({:.0} episodes/s): speed-up {ratio:.2}x (median of 5 paired ratios)",
        one * 1e3,
        2048.0 / one,
        two * 1e3,
        2048.0 / two
    );
}
