//! Random mazes drawn from a seed — partitions, pillars, rooms with doors — each valid by the `check-maze` rules and solvable well within its time limit: for `generate-mazes` and for training on fresh mazes during evolution.
//!
//! A maze depends only on its [`GeneratorSpec`] and its seed ([`generate`]); a set of mazes
//! takes one seed per maze from a set seed ([`maze_seed`]). Layouts are built on a grid of
//! whole ticks of 0.1 mm from integer draws of ChaCha8 streams (no floating-point layout, no
//! trigonometry), so the same seed gives the same maze bit for bit on every machine (with the
//! one caveat below), and every number written is exact to 0.1 mm. A draw is accepted when it passes [`Maze::problems`] and
//! its shortest way into the emitter's range — on the 2 cm grid of [`super::geodesic`], for a
//! robot of the Khepera's radius — is at least the spec's `min_way_m`, at most
//! [`MAX_WAY_FRACTION_OF_REACH`] of what the robot covers in the time limit at full wheel
//! speed, and well-conditioned (see [`CONDITIONING_RANGE_STEP_M`]); a rejected draw is retried
//! with a derived seed, at most [`MAX_ATTEMPTS`] times, then [`generate`] returns
//! [`GenerateError::Unsolvable`].
//!
//! The layout uses no floating-point function beyond IEEE's correctly rounded `+ − × ÷ √`. The
//! checks it must pass are the maze rules' own (`Maze::problems`, the grid of `geodesic`),
//! which call the platform's `hypot`, `sin` and `cos`: a last-bit difference between two
//! platforms' libm could change a maze only if a grid cell's centre lay within about 1e-16 m
//! of the robot's radius from an obstacle or of the emitter's range.

mod draw;
mod grid;
mod layouts;
mod spec;

pub use spec::*;

use crate::model::rng::{derive_seed, rng_from_seed};
use rand::RngExt;

/// The seed of maze `index` of a set drawn from `set_seed` (as `generate-mazes` numbers its
/// files): each maze depends on its own index only, whatever the set's size.
pub fn maze_seed(set_seed: u64, index: u64) -> u64 {
    derive_seed(set_seed, &[index])
}

/// Path element of the stream that picks a mixed spec's layout.
const KIND_STREAM: u64 = 0;
/// Path element of the streams of the draws (then the draw's number).
const DRAW_STREAM: u64 = 1;

/// One maze of `spec` from `seed`: valid by [`Maze::problems`] and solvable within
/// [`GeneratorSpec::max_way_m`]. The same spec and seed give the same maze on every machine. A
/// mixed spec draws its layout once per seed, so a mixed maze equals the maze of the drawn
/// layout with the same seed, and rejected draws do not tilt the mix towards easy layouts.
///
/// # Errors
/// [`GenerateError::InvalidSpec`] when the spec breaks a rule; [`GenerateError::Unsolvable`]
/// when [`MAX_ATTEMPTS`] draws are all rejected.
pub fn generate(spec: &GeneratorSpec, seed: u64) -> Result<GeneratedMaze, GenerateError> {
    let problems = spec.problems();
    if !problems.is_empty() {
        return Err(GenerateError::InvalidSpec { problems });
    }
    let layout = match spec.kind {
        MazeKind::Mixed => {
            let mut rng = rng_from_seed(derive_seed(seed, &[KIND_STREAM]));
            MazeKind::LAYOUTS[rng.random_range(0..MazeKind::LAYOUTS.len() as u32) as usize]
        }
        kind => kind,
    };
    let mut last_rejection = String::new();
    for attempt in 0..MAX_ATTEMPTS {
        let mut rng = rng_from_seed(derive_seed(seed, &[DRAW_STREAM, u64::from(attempt)]));
        match draw::draw(spec, layout, seed, attempt, &mut rng) {
            Ok(generated) => return Ok(generated),
            Err(why) => last_rejection = why,
        }
    }
    Err(GenerateError::Unsolvable {
        layout,
        seed,
        attempts: MAX_ATTEMPTS,
        last_rejection,
    })
}

/// `count` mazes of `spec`, maze `k` from [`maze_seed`]`(set_seed, k)`, in index order.
///
/// # Errors
/// The first maze's error, as [`generate`].
pub fn generate_set(
    spec: &GeneratorSpec,
    set_seed: u64,
    count: usize,
) -> Result<Vec<GeneratedMaze>, GenerateError> {
    (0..count as u64)
        .map(|k| generate(spec, maze_seed(set_seed, k)))
        .collect()
}
