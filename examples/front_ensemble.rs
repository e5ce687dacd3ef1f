//! An ensemble of a results folder's fronts (issue 28's "ensembles of the front"): every
//! controller of every run's final front driven side by side on the same sensor readings, each
//! with its own state, and the robot given the mean of their wheel speeds. Prints, per maze set,
//! the ensemble's success beside its members' on the same noise (each trial's seed is shared by
//! the ensemble and every member, so the comparison is paired):
//! `cargo run --release --example front_ensemble -- RESULTS [MAZE-OR-FOLDER...]` (default: the
//! paper's five test mazes, one set each).

#![allow(clippy::expect_used, clippy::unwrap_used)] // an example reports failure by panicking

use rayon::prelude::*;
use rf_homing::experiment::mazes::{NamedMaze, expand_maze_refs};
use rf_homing::experiment::runner::robustness_seed;
use rf_homing::experiment::task::{ann_controller, robot_model};
use rf_homing::model::rng::derive_seed;
use rf_homing::model::sim::{Controller, Observation, WheelSpeeds, run_episode};
use rf_homing::output::results::load_results;

/// The path of the trials' seeds beside the protocol's own ("ensemble").
const ENSEMBLE_PATH: u64 = 0x656e_7365_6d62_6c65;

/// Controllers driven side by side; the robot gets the mean of their wheel speeds.
struct Ensemble(Vec<Box<dyn Controller>>);

impl Controller for Ensemble {
    fn wheel_speeds(&mut self, observation: &Observation) -> WheelSpeeds {
        let n = self.0.len() as f64;
        let (mut left, mut right) = (0.0, 0.0);
        for c in &mut self.0 {
            let w = c.wheel_speeds(observation);
            left += w.left_rad_per_s;
            right += w.right_rad_per_s;
        }
        WheelSpeeds {
            left_rad_per_s: left / n,
            right_rad_per_s: right / n,
        }
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let results = args
        .first()
        .expect("usage: front_ensemble RESULTS [MAZE-OR-FOLDER...]");
    let loaded = load_results(std::path::Path::new(results)).expect("results folder");
    let config = &loaded.summary.config;
    let members: Vec<_> = loaded.fronts.iter().flat_map(|(_, f)| f.iter()).collect();
    let model = robot_model(config.noise);
    let seed = robustness_seed(config.seed);
    let trials = config.robustness.trials;
    let sets: Vec<(String, Vec<NamedMaze>)> = if args.len() > 1 {
        args[1..]
            .iter()
            .map(|r| {
                let mazes = expand_maze_refs(std::slice::from_ref(r), None).expect("mazes");
                (r.clone(), mazes)
            })
            .collect()
    } else {
        ["arena", "o-maze", "t-maze", "8-maze", "s-maze"]
            .iter()
            .map(|s| {
                let mazes = expand_maze_refs(&[(*s).to_owned()], None).expect("bundled maze");
                ((*s).to_owned(), mazes)
            })
            .collect()
    };
    println!(
        "{results}: {} controllers (hidden neurons {:?}), {trials} trials a maze",
        members.len(),
        members
            .iter()
            .map(|m| m.score.hidden_neurons)
            .collect::<Vec<_>>()
    );
    println!("| mazes | ensemble % | members' mean % | best member % | worst member % |");
    println!("| --- | --- | --- | --- | --- |");
    for (name, mazes) in &sets {
        let jobs: Vec<(usize, usize)> = (0..mazes.len())
            .flat_map(|m| (0..trials).map(move |t| (m, t)))
            .collect();
        // Per job: the ensemble's success, then each member's.
        let outcomes: Vec<(bool, Vec<bool>)> = jobs
            .par_iter()
            .map(|&(m, t)| {
                let maze = &mazes[m].maze;
                let s = derive_seed(seed, &[ENSEMBLE_PATH, m as u64, t as u64]);
                let mut ensemble = Ensemble(
                    members
                        .iter()
                        .map(|c| {
                            Box::new(ann_controller(&c.network, &model)) as Box<dyn Controller>
                        })
                        .collect(),
                );
                let alone = members
                    .iter()
                    .map(|c| {
                        let mut one = ann_controller(&c.network, &model);
                        run_episode(maze, &model, &mut one, s, usize::MAX)
                            .reached_at_secs
                            .is_some()
                    })
                    .collect();
                let together = run_episode(maze, &model, &mut ensemble, s, usize::MAX)
                    .reached_at_secs
                    .is_some();
                (together, alone)
            })
            .collect();
        let pct = |hits: usize| 100.0 * hits as f64 / jobs.len().max(1) as f64;
        let ensemble = pct(outcomes.iter().filter(|(e, _)| *e).count());
        let per_member: Vec<f64> = (0..members.len())
            .map(|k| pct(outcomes.iter().filter(|(_, a)| a[k]).count()))
            .collect();
        let mean = per_member.iter().sum::<f64>() / per_member.len().max(1) as f64;
        let best = per_member.iter().copied().fold(f64::NAN, f64::max);
        let worst = per_member.iter().copied().fold(f64::NAN, f64::min);
        println!("| {name} | {ensemble:.1} | {mean:.1} | {best:.1} | {worst:.1} |");
    }
}
