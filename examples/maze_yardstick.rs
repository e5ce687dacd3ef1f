//! What hand-written reactive controllers reach in each bundled maze: the Braitenberg baseline
//! and right- and left-hand wall followers, 20 noise seeds each, within the maze's time limit
//! and within three times it (how long the way really takes); and left followers with one bit
//! of memory (`sim::WallFollowerWithMemory`). A yardstick for the robustness
//! table: `cargo run --release --example maze_yardstick [MAZE.json...]`.

#![allow(clippy::expect_used, clippy::unwrap_used)] // an example reports failure by panicking

use rf_homing::experiment::bundled;
use rf_homing::model::maze::Maze;
use rf_homing::model::robot::RobotModel;
use rf_homing::model::sim::{
    BaselineKind, Controller, WIDE_SEARCH_TURN, WallFollower, WallFollowerWithMemory, WallSide,
    run_episode,
};

/// Builds a fresh controller for each episode.
type MakeController = Box<dyn Fn() -> Box<dyn Controller>>;

/// How long the follower with a short memory remembers a wall: 60 control steps, 1.9 s.
const SHORT_MEMORY_STEPS: u32 = 60;

/// Noise seeds per controller and maze.
const SEEDS: u64 = 20;
/// The longer limit, as a multiple of the maze's own.
const LONG_LIMIT_FACTOR: f64 = 3.0;

fn main() {
    let model = RobotModel::default();
    let limit = model.geometry.wheel_speed_limit_rad_per_s;
    println!(
        "| maze | controller | success within the limit | mean time s | success within {LONG_LIMIT_FACTOR}× | median time s |"
    );
    println!("|---|---|---|---|---|---|");
    // The bundled mazes, then any maze files named on the command line.
    let extra: Vec<(String, Maze)> = std::env::args()
        .skip(1)
        .map(|p| {
            (
                p.clone(),
                Maze::load(std::path::Path::new(&p)).expect("maze file"),
            )
        })
        .collect();
    let bundled = bundled::mazes().map(|m| {
        let maze = Maze::from_json_str(m.json, std::path::Path::new(m.stem)).expect("bundled maze");
        (m.stem.to_owned(), maze)
    });
    for (stem, maze) in bundled.chain(extra) {
        let mut long = maze.clone();
        long.time_limit_secs *= LONG_LIMIT_FACTOR;
        // The hand-written controllers the GUI replays, a wide-searching left follower, and two
        // left followers with memory (wide search until a wall is seen, then the tight arc).
        let mut make: Vec<(&str, MakeController)> = BaselineKind::ALL
            .into_iter()
            .map(|kind| {
                let new: MakeController = Box::new(move || kind.controller(limit));
                (kind.label(), new)
            })
            .collect();
        make.push((
            "left-hand follower, wide search",
            Box::new(move || {
                Box::new(WallFollower {
                    search_turn: WIDE_SEARCH_TURN,
                    ..WallFollower::new(limit, WallSide::Left)
                })
            }),
        ));
        make.push((
            "left-hand follower, memory (latched)",
            Box::new(move || Box::new(WallFollowerWithMemory::new(limit, WallSide::Left, None))),
        ));
        make.push((
            "left-hand follower, memory (1.9 s)",
            Box::new(move || {
                Box::new(WallFollowerWithMemory::new(
                    limit,
                    WallSide::Left,
                    Some(SHORT_MEMORY_STEPS),
                ))
            }),
        ));
        for (name, new) in &make {
            let mut times: Vec<f64> = (0..SEEDS)
                .filter_map(|seed| {
                    run_episode(&long, &model, new().as_mut(), seed, 64).reached_at_secs
                })
                .collect();
            times.sort_by(f64::total_cmp);
            let within: Vec<f64> = times
                .iter()
                .copied()
                .filter(|&t| t <= maze.time_limit_secs)
                .collect();
            let mean = |v: &[f64]| {
                if v.is_empty() {
                    "–".to_owned()
                } else {
                    format!("{:.1}", v.iter().sum::<f64>() / v.len() as f64)
                }
            };
            let median = times
                .get(times.len() / 2)
                .map_or("–".to_owned(), |t| format!("{t:.1}"));
            println!(
                "| {stem} | {name} | {}/{SEEDS} | {} | {}/{SEEDS} | {median} |",
                within.len(),
                mean(&within),
                times.len()
            );
        }
    }
}
