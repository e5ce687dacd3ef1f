//! The `generate-mazes` subcommand: random valid, solvable mazes written as JSON files, with a PNG contact sheet of the first dozen.

use std::path::PathBuf;

use std::sync::Arc;

use crate::frontend::console::{Exit, stop_on_signal};
use crate::model::evo::RunControl;
use crate::model::maze::generate::{
    GenerateError, GeneratedMaze, GeneratorSpec, MazeKind, generate, maze_seed,
};
use crate::model::maze::geodesic::{DistanceField, GEODESIC_CELL_M};
use crate::model::maze::{Maze, PAPER_TIME_LIMIT_SECS};
use crate::model::robot::KheperaGeometry;
use crate::output::files::{FolderLock, LOCK_FILE, save_maze};
use crate::output::svg::{Svg, draw_maze, svg_to_png};

/// The most mazes one call generates (about two minutes' work on one core).
pub const MAX_COUNT: usize = 100_000;

/// The contact sheet's file name in the output folder.
pub const SHEET_FILE: &str = "contact-sheet.png";

/// Mazes on the contact sheet (the first ones of the set).
pub const SHEET_MAZES: usize = 12;

/// Thumbnails per row of the contact sheet.
const SHEET_COLUMNS: usize = 4;

/// A thumbnail's longer side, SVG pixels.
const THUMB_PX: f64 = 220.0;

/// Space round a thumbnail, SVG pixels.
const THUMB_MARGIN_PX: f64 = 14.0;
/// Height of a thumbnail's two caption lines, SVG pixels.
const CAPTION_PX: f64 = 34.0;
/// Height of the sheet's two title lines, SVG pixels.
const TITLE_PX: f64 = 52.0;

/// What `generate-mazes` was asked.
#[derive(clap::Args, Debug, Clone)]
pub struct GenerateArgs {
    /// How many mazes (1–100,000); maze k of seed S is the same whatever the count.
    #[arg(long, default_value_t = 12)]
    pub count: usize,
    /// The set's seed (maze k is drawn from the seed derived from S and k).
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Folder for the mazes and the contact sheet (made if missing; files of the same names
    /// are replaced).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Layout: partitions, pillars, rooms (with doors), or mixed (one of them per maze).
    #[arg(long, value_enum, default_value_t = MazeKind::Mixed)]
    pub kind: MazeKind,
    /// Arena width and height, metres (0.8–10).
    #[arg(long, num_args = 2, value_names = ["W", "H"], default_values_t = [1.0, 1.0])]
    pub size: Vec<f64>,
    /// The mazes' episode length, seconds: each way is at most half what the robot covers in
    /// it at full speed.
    #[arg(long, value_name = "SECS", default_value_t = PAPER_TIME_LIMIT_SECS)]
    pub time_limit: f64,
    /// The least way into the emitter's range, metres (lower it for arenas under 1 m).
    #[arg(long, value_name = "M", default_value_t = GeneratorSpec::default().min_way_m)]
    pub min_way: f64,
}

impl GenerateArgs {
    /// The generator spec these arguments ask for.
    pub fn spec(&self) -> GeneratorSpec {
        let side = |k: usize| self.size.get(k).copied().unwrap_or(f64::NAN);
        GeneratorSpec {
            kind: self.kind,
            width_m: side(0),
            height_m: side(1),
            time_limit_secs: self.time_limit,
            min_way_m: self.min_way,
            ..GeneratorSpec::default()
        }
    }
}

/// The file stem of maze `index` of a set: `<kind>-<seed>-<index>`.
pub fn file_stem(kind: MazeKind, set_seed: u64, index: usize) -> String {
    format!("{kind}-{set_seed}-{index}")
}

/// Runs the subcommand: generates the mazes, then writes them and the contact sheet.
pub fn run(args: &GenerateArgs) -> Exit {
    let spec = args.spec();
    let mut problems = spec.problems();
    if !(1..=MAX_COUNT).contains(&args.count) {
        problems.insert(
            0,
            format!("--count must be from 1 to {MAX_COUNT}, got {}", args.count),
        );
    }
    if !problems.is_empty() {
        eprintln!(
            "error: generate-mazes (--count, --size, --time-limit, --min-way): {}",
            problems.join("; ")
        );
        return Exit::BadInput;
    }
    // A results folder an experiment is writing is refused (its lock is held while the
    // mazes are written); a folder with no lock file holds no experiment, and gets none.
    let _lock = if args.out.join(LOCK_FILE).is_file() {
        match FolderLock::acquire(&args.out) {
            Ok(lock) => Some(lock),
            Err(e) => {
                eprintln!("error: generate-mazes --out: {e}");
                return Exit::BadInput;
            }
        }
    } else {
        None
    };
    if let Err(e) = std::fs::create_dir_all(&args.out) {
        eprintln!("error: cannot create '{}': {e}", args.out.display());
        return Exit::BadInput;
    }
    let control = Arc::new(RunControl::default());
    stop_on_signal(
        &control,
        "stopping: the mazes generated so far are written… (again to stop at once)".to_owned(),
        "stopped at once; the maze files written are whole".to_owned(),
    );
    let clock = std::time::Instant::now();
    let mut mazes = Vec::new();
    for k in 0..args.count as u64 {
        if control.is_stopped() {
            break;
        }
        match generate(&spec, maze_seed(args.seed, k)) {
            Ok(m) => mazes.push(m),
            Err(e) => {
                eprintln!("error: {e}");
                return match e {
                    GenerateError::InvalidSpec { .. } => Exit::BadInput,
                    GenerateError::Unsolvable { .. } => Exit::Failed,
                };
            }
        }
    }
    let secs = clock.elapsed().as_secs_f64();
    let named: Vec<(String, GeneratedMaze)> = mazes
        .into_iter()
        .enumerate()
        .map(|(k, mut g)| {
            let stem = file_stem(args.kind, args.seed, k);
            g.maze.name.clone_from(&stem);
            (stem, g)
        })
        .collect();
    for (stem, g) in &named {
        let path = args.out.join(format!("{stem}.json"));
        let written = save_maze(&path, &g.maze);
        if let Err(e) = written {
            eprintln!("error: {e}");
            return Exit::Failed;
        }
        println!(
            "wrote {} ({}, way {:.3} m)",
            path.display(),
            g.layout,
            g.way_m()
        );
    }
    let sheet = args.out.join(SHEET_FILE);
    let shown = &named[..named.len().min(SHEET_MAZES)];
    if !shown.is_empty()
        && let Err(e) = svg_to_png(&contact_sheet_svg(args, shown), &sheet)
    {
        eprintln!("error: contact sheet: {e}");
        return Exit::Failed;
    }
    if control.is_stopped() {
        eprintln!(
            "interrupted: the first {} of {} mazes written",
            named.len(),
            args.count
        );
        return Exit::Interrupted;
    }
    let draws: u32 = named.iter().map(|(_, g)| g.attempts).sum();
    println!(
        "wrote {}; {} mazes generated in {secs:.3} s ({:.0} mazes/s, solvability checks included; {draws} draws, {} rejected)",
        sheet.display(),
        named.len(),
        named.len() as f64 / secs.max(1e-9),
        (draws as usize).saturating_sub(named.len()),
    );
    Exit::Done
}

/// The way drawn on the contact sheet: steepest descent on the grid's distance field from
/// the start until the emitter's range (a picture of the recorded way, not its measure).
fn way_polyline_m(maze: &Maze) -> Vec<[f64; 2]> {
    /// Directions tried at each step.
    const DIRECTIONS: usize = 16;
    let radius_m = KheperaGeometry::default().body_radius_m;
    let field = DistanceField::to_range(maze, radius_m);
    let mut at = maze.robot_start.position_m;
    let mut left_m = field.distance_m(at);
    let mut way = vec![at];
    let most_steps = 10.0 * (maze.arena.width_m + maze.arena.height_m) / GEODESIC_CELL_M;
    while maze.distance_to_emitter_m(at) > maze.emitter.range_m && (way.len() as f64) < most_steps {
        let next = (0..DIRECTIONS)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / DIRECTIONS as f64;
                let p = [
                    at[0] + GEODESIC_CELL_M * a.cos(),
                    at[1] + GEODESIC_CELL_M * a.sin(),
                ];
                (field.distance_m(p), p)
            })
            .min_by(|a, b| a.0.total_cmp(&b.0));
        match next {
            Some((d, p)) if d < left_m => {
                left_m = d;
                at = p;
                way.push(p);
            }
            _ => break,
        }
    }
    way
}

/// The contact sheet: a grid of thumbnails, each the maze as every figure draws it
/// ([`draw_maze`]) with the way and the way's length.
pub fn contact_sheet_svg(args: &GenerateArgs, mazes: &[(String, GeneratedMaze)]) -> String {
    let cols = SHEET_COLUMNS.min(mazes.len().max(1));
    let rows = mazes.len().div_ceil(SHEET_COLUMNS).max(1);
    let cell_w = THUMB_PX + 2.0 * THUMB_MARGIN_PX;
    let cell_h = THUMB_PX + 2.0 * THUMB_MARGIN_PX + CAPTION_PX;
    let width = (cols as f64 * cell_w).max(4.0 * cell_w);
    let height = TITLE_PX + rows as f64 * cell_h;
    let mut svg = Svg::new(width, height);
    let spec = args.spec();
    svg.text(
        THUMB_MARGIN_PX,
        22.0,
        &format!(
            "rf-homing generate-mazes --kind {} --seed {} --size {} {}: the first {} of {} mazes",
            args.kind,
            args.seed,
            spec.width_m,
            spec.height_m,
            mazes.len(),
            args.count
        ),
        15.0,
        "start",
    );
    svg.text(
        THUMB_MARGIN_PX,
        41.0,
        &format!(
            "start (blue disc, heading), emitter (red dot) and its {} m range, the way round the walls (dashed) and its length; every way ≤ {:.2} m",
            spec.emitter_range_m,
            spec.max_way_m()
        ),
        11.5,
        "start",
    );
    for (i, (stem, g)) in mazes.iter().enumerate() {
        let ox = (i % SHEET_COLUMNS) as f64 * cell_w + THUMB_MARGIN_PX;
        let oy = TITLE_PX + (i / SHEET_COLUMNS) as f64 * cell_h + THUMB_MARGIN_PX;
        thumbnail(&mut svg, [ox, oy], stem, g);
    }
    svg.finish()
}

/// One maze drawn in the square `THUMB_PX` box at `origin_px`, with its caption below.
fn thumbnail(svg: &mut Svg, origin_px: [f64; 2], stem: &str, g: &GeneratedMaze) {
    let maze = &g.maze;
    let (w_m, h_m) = (maze.arena.width_m, maze.arena.height_m);
    let px_per_m = THUMB_PX / w_m.max(h_m);
    // Centred in the box; y up in the maze, down on the screen.
    let ox = origin_px[0] + (THUMB_PX - w_m * px_per_m) / 2.0;
    let oy = origin_px[1] + (THUMB_PX - h_m * px_per_m) / 2.0;
    let screen_from_maze = |p: [f64; 2]| (ox + p[0] * px_per_m, oy + (h_m - p[1]) * px_per_m);
    draw_maze(
        svg,
        maze,
        &screen_from_maze,
        px_per_m,
        &format!("clip-{stem}"),
    );
    let way: Vec<(f64, f64)> = way_polyline_m(maze)
        .into_iter()
        .map(screen_from_maze)
        .collect();
    svg.raw(&format!(
        r##"<polyline points="{}" fill="none" stroke="#e8590c" stroke-width="1.6" stroke-dasharray="4,2.5" stroke-linejoin="round"/>"##,
        way.iter()
            .map(|(x, y)| format!("{x:.2},{y:.2}"))
            .collect::<Vec<_>>()
            .join(" ")
    ));
    let caption_y = origin_px[1] + THUMB_PX + 16.0;
    svg.text(origin_px[0], caption_y, stem, 12.0, "start");
    svg.text(
        origin_px[0],
        caption_y + 15.0,
        &format!(
            "{}, {} obstacle{}, way {:.2} m",
            g.layout,
            maze.obstacles.len(),
            if maze.obstacles.len() == 1 { "" } else { "s" },
            g.way_m()
        ),
        11.5,
        "start",
    );
}
