//! Speed benchmarks (`cargo bench`): one control step in the arena and the S-maze, a whole 60-s episode, and one generation of the robot task on 1 and 2 threads.
//!
//! A plain harness: each figure is the median of several timed repetitions, printed as per-step
//! or per-episode costs and ratios, the form BENCHMARKS.md records them in.

#![allow(clippy::expect_used, clippy::unwrap_used)] // a panic is how a test or a benchmark reports failure

use std::sync::Arc;
use std::time::Instant;

use rf_homing::experiment::config::Experiment;
use rf_homing::model::evo::{AlgorithmConfig, Engine};
use rf_homing::model::robot::RobotModel;
use rf_homing::model::sim::{BraitenbergAvoider, Episode, run_episode};

mod common;
use common::{maze, paired_medians, time};

fn main() {
    let model = RobotModel::default();
    let limit = model.geometry.wheel_speed_limit_rad_per_s;
    println!("rf-homing benchmarks (median of repetitions, one core unless said)");
    for stem in ["arena", "s-maze"] {
        let m = maze(stem);
        let steps = 1875;
        let secs = time(15, || {
            let mut c = BraitenbergAvoider::new(limit);
            let mut e = Episode::new(&m, &model, 3);
            for _ in 0..steps {
                e.step(&mut c);
            }
        });
        println!(
            "control step ({stem}, physics + 8 IR rays + receiver + noise + controller): {:.2} µs",
            secs / steps as f64 * 1e6
        );
    }
    let arena = maze("arena");
    let ep = time(15, || {
        let _ = run_episode(&arena, &model, &mut BraitenbergAvoider::new(limit), 5, 8);
    });
    println!(
        "whole 60-s episode (arena): {:.2} ms = {:.0}× faster than real time",
        ep * 1e3,
        60.0 / ep
    );

    let experiment = Experiment::load(None, &rf_homing::experiment::config::Overrides::default())
        .expect("paper config");
    let task = Arc::new(rf_homing::experiment::task::homing_task(&experiment));
    let generation = |threads: usize| {
        let t = Instant::now();
        let algorithm = AlgorithmConfig::Pde(experiment.config.pde.clone());
        let mut engine = Engine::new(task.clone(), algorithm, 11, threads).expect("engine");
        let _ = engine.step(); // the initial population: 30 evaluations of 60 s
        t.elapsed().as_secs_f64()
    };
    // Alternate 1 and 2 threads so that the machine's drifting load hits both alike.
    let pairs: Vec<(f64, f64)> = (0..9).map(|_| (generation(1), generation(2))).collect();
    let (one, two, ratio) = paired_medians(&pairs);
    println!(
        "one generation of the robot task (30 evaluations of 60 s): {:.1} ms on 1 thread, {:.1} ms on 2 threads: speed-up {ratio:.2}x (median of 9 paired ratios)",
        one * 1e3,
        two * 1e3
    );
    println!(
        "throughput: {:.0} episodes/s on 1 thread, {:.0} on 2",
        30.0 / one,
        30.0 / two
    );
}
