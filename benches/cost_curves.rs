//! How the protocol's cost grows (`cargo bench --bench cost_curves`): wall time against population, runs, obstacles in the evolution maze, evaluation mazes per individual and threads, each on a short version of the paper's protocol, with the fitted growth; `-- --write DIR` also writes the table (CSV) and the figure (SVG, PNG).
//!
//! Every point is the paper's configuration (PDE, noise, 60-s episodes, robustness on) cut to
//! 5 generations and 2 runs on 2 threads unless the curve varies that quantity; each is the
//! median of 3 runs. The obstacle curve's mazes are a 2 m × 2 m arena with 0–200 small boxes
//! scattered at least a robot's width apart; it times the evolved front of the paper protocol
//! (`benches/data/paper-front`) in each under both contact models, per control step, so that
//! the cost of the geometry shows apart from how evolution fares there. `-- --clearing ours|bare
//! N` runs only one loop among N boxes (for counting its instructions).

#![allow(clippy::expect_used, clippy::unwrap_used)] // a panic is how a test or a benchmark reports failure

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

use rand::{RngExt, SeedableRng};
use rf_homing::experiment::config::{Experiment, Overrides};
use rf_homing::experiment::mazes::NamedMaze;
use rf_homing::experiment::runner;
use rf_homing::experiment::task::ann_controller;
use rf_homing::model::evo::RunControl;
use rf_homing::model::maze::{Maze, Obstacle};
use rf_homing::model::rng::derive_seed;
use rf_homing::model::sim::{ContactModel, Episode};

mod common;

use common::Scenario;

/// Timed repetitions per point; the fastest is reported (on this shared machine the others
/// measure other programs' load as much as ours).
const PROTOCOL_REPS: usize = 5;

fn fastest(v: Vec<f64>) -> f64 {
    v.into_iter().fold(f64::INFINITY, f64::min)
}

/// The short protocol with overrides; `mazes` replaces the evolution mazes when given.
fn experiment(o: Overrides, mazes: Option<Vec<NamedMaze>>) -> Experiment {
    let overrides = Overrides {
        runs: o.runs.or(Some(2)),
        generations: o.generations.or(Some(5)),
        threads: o.threads.or(Some(2)),
        ..o
    };
    let mut e = Experiment::load(None, &overrides).expect("paper config");
    if let Some(m) = mazes {
        e.evolution_mazes = m;
    }
    e
}

/// Fastest wall time of the whole experiment, seconds, and its episodes.
fn wall_secs(e: &Experiment) -> (f64, u64) {
    let mut episodes = 0;
    let t = (0..PROTOCOL_REPS)
        .map(|_| {
            let out = runner::run(e, &RunControl::default(), |_| {}).expect("run");
            episodes = out.episodes;
            out.wall_time_secs
        })
        .collect();
    (fastest(t), episodes)
}

fn bundled(stem: &str) -> Maze {
    Maze::load(&PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(format!("mazes/{stem}.json")))
        .expect("maze")
}

/// The arena made 2 m × 2 m, the robot starting at `start_m` heading `heading_deg`, the
/// emitter at `emitter_m`.
fn two_metre_arena(start_m: [f64; 2], heading_deg: f64, emitter_m: [f64; 2]) -> Maze {
    let mut maze = bundled("arena");
    maze.arena.width_m = 2.0;
    maze.arena.height_m = 2.0;
    maze.robot_start.position_m = start_m;
    maze.robot_start.heading_deg = heading_deg;
    maze.emitter.position_m = emitter_m;
    maze
}

/// A box drawn from `rng`: its centre's coordinates in `centre_m`, its sides in `size_m`,
/// turned by 0–90°.
fn random_box(
    rng: &mut rand_chacha::ChaCha8Rng,
    centre_m: std::ops::Range<f64>,
    size_m: std::ops::Range<f64>,
) -> Obstacle {
    Obstacle {
        center_m: [
            rng.random_range(centre_m.clone()),
            rng.random_range(centre_m),
        ],
        size_m: [rng.random_range(size_m.clone()), rng.random_range(size_m)],
        rotation_deg: rng.random_range(0.0..90.0),
    }
}

/// A 2 m × 2 m arena with `n` random boxes of 1–2 cm (fixed seed), at least
/// [`FREE_GAP_M`] apart and from the walls, so that the robot passes between any two and the
/// emitter stays reachable whatever `n`.
fn cluttered_arena(n: usize) -> Maze {
    let mut maze = two_metre_arena([0.3, 0.3], 45.0, [1.7, 1.7]);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(2026);
    let (start, emitter) = (maze.robot_start.position_m, maze.emitter.position_m);
    while maze.obstacles.len() < n {
        let o = random_box(&mut rng, 0.1..1.9, 0.01..0.02);
        // Half diagonals bound each box, so centre distance − both bounds ≤ the true gap.
        let bound = |o: &Obstacle| o.size_m[0].hypot(o.size_m[1]) / 2.0;
        let apart = maze.obstacles.iter().all(|q| {
            let d = (o.center_m[0] - q.center_m[0]).hypot(o.center_m[1] - q.center_m[1]);
            d - bound(&o) - bound(q) > FREE_GAP_M
        });
        let [x, y] = o.center_m;
        let off_walls = x.min(y).min(2.0 - x).min(2.0 - y) - bound(&o) > FREE_GAP_M;
        if apart && off_walls && o.distance_to_m(start) > 0.1 && o.distance_to_m(emitter) > 0.05 {
            maze.obstacles.push(o);
        }
    }
    maze.name = format!("2-m arena + {n} boxes");
    assert!(maze.problems().is_empty(), "{:?}", maze.problems());
    maze
}

/// The 2-m arena with `n` random boxes of 1–3 cm everywhere but within 0.35 m of its centre,
/// and the robot circling there (0.1 m radius): it never meets a box, so its cost per step is
/// what the number of boxes alone costs.
fn boxes_around_a_clearing(n: usize) -> Maze {
    let mut maze = two_metre_arena([1.0, 0.9], 0.0, [1.9, 1.9]);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(18);
    while maze.obstacles.len() < n {
        let o = random_box(&mut rng, 0.05..1.95, 0.01..0.03);
        if o.distance_to_m([1.0, 1.0]) > 0.35 {
            maze.obstacles.push(o);
        }
    }
    maze
}

/// The least gap between boxes (and walls) in [`cluttered_arena`], metres: the robot's
/// diameter (57 mm) and a margin.
const FREE_GAP_M: f64 = 0.065;

/// µs per control step of the paper protocol's evolved front in a maze, one thread.
fn front_us_per_step(maze: &Maze, contact: ContactModel) -> f64 {
    let front = common::paper_front();
    let model = rf_homing::experiment::task::robot_model(Default::default());
    let t = (0..PROTOCOL_REPS)
        .map(|_| {
            let (t, mut steps) = (Instant::now(), 0usize);
            for (k, c) in front.iter().enumerate() {
                let mut controller = ann_controller(&c.network, &model);
                let mut e =
                    Episode::with_contact_model(maze, &model, derive_seed(5, &[k as u64]), contact);
                while !e.is_done() {
                    e.step(&mut controller);
                    steps += 1;
                }
                std::hint::black_box(e.fitness_f1());
            }
            t.elapsed().as_secs_f64() / steps as f64 * 1e6
        })
        .collect();
    fastest(t)
}

/// Least-squares fit y = a + b·f(x), with R².
fn fit(points: &[(f64, f64)], f: impl Fn(f64) -> f64) -> (f64, f64, f64) {
    let n = points.len() as f64;
    let xs: Vec<f64> = points.iter().map(|p| f(p.0)).collect();
    let (mx, my) = (
        xs.iter().sum::<f64>() / n,
        points.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let sxy: f64 = xs
        .iter()
        .zip(points)
        .map(|(x, p)| (x - mx) * (p.1 - my))
        .sum();
    let sxx: f64 = xs.iter().map(|x| (x - mx).powi(2)).sum();
    let b = sxy / sxx;
    let a = my - b * mx;
    let ss_res: f64 = xs
        .iter()
        .zip(points)
        .map(|(x, p)| (p.1 - a - b * x).powi(2))
        .sum();
    let ss_tot: f64 = points.iter().map(|p| (p.1 - my).powi(2)).sum();
    (a, b, 1.0 - ss_res / ss_tot)
}

/// One plot: its series and how it is read.
struct Curve {
    name: &'static str,
    x_label: &'static str,
    y_label: &'static str,
    /// (label, points); one series, or two drawn side by side.
    series: Vec<(&'static str, Vec<(f64, f64)>)>,
    fit: String,
}

/// The short protocol with one override set to each `x` by `set`.
fn varying(set: fn(&mut Overrides, usize)) -> impl Fn(usize) -> Experiment {
    move |x| {
        let mut o = Overrides::default();
        set(&mut o, x);
        experiment(o, None)
    }
}

/// The wall time of the experiment `experiment_at(x)` at each `x`, printed as measured
/// (`label x: … s`): the (x, seconds) points.
fn wall_time_points(
    label: &str,
    xs: &[usize],
    experiment_at: impl Fn(usize) -> Experiment,
) -> Vec<(f64, f64)> {
    xs.iter()
        .map(|&x| {
            let (secs, episodes) = wall_secs(&experiment_at(x));
            println!("{label} {x}: {secs:.2} s ({episodes} episodes)");
            (x as f64, secs)
        })
        .collect()
}

/// A curve of wall time against `x_label`, its fit (printed) in words.
fn wall_time_curve(
    name: &'static str,
    x_label: &'static str,
    points: Vec<(f64, f64)>,
    fit: String,
) -> Curve {
    println!("  {fit}");
    Curve {
        name,
        x_label,
        y_label: "wall time, s",
        series: vec![("wall time", points)],
        fit,
    }
}

fn linear_fit_text(points: &[(f64, f64)], unit: &str) -> String {
    let (a, b, r2) = fit(points, |x| x);
    format!("linear: {a:.3} s + {b:.4} s per {unit} (R² {r2:.3})")
}

fn main() {
    // `--clearing ours|bare N`: only that loop among N boxes, for counting its instructions.
    let args: Vec<String> = std::env::args().collect();
    if let Some(k) = args.iter().position(|a| a == "--clearing") {
        let n: usize = args.get(k + 2).and_then(|v| v.parse().ok()).unwrap_or(0);
        let clearing = Scenario {
            name: "circling in a clearing",
            maze: boxes_around_a_clearing(n),
            command: common::circling,
        };
        let ns = if args.get(k + 1).is_some_and(|w| w == "bare") {
            common::bare_rapier(&clearing)
        } else {
            common::ours(&clearing, ContactModel::ParryProjection)
        };
        println!("{n} boxes: {ns:.0} ns per step");
        return;
    }
    let write_dir = std::env::args()
        .skip_while(|a| a != "--write")
        .nth(1)
        .map(PathBuf::from);
    println!(
        "rf-homing cost curves: the paper's protocol cut to 5 generations × 2 runs on 2 threads unless varied; fastest of {PROTOCOL_REPS}"
    );
    let mut curves = Vec::new();

    let points = wall_time_points(
        "population",
        &[10, 30, 100, 300],
        varying(|o, x| o.population = Some(x)),
    );
    let fit_text = linear_fit_text(&points, "individual");
    curves.push(wall_time_curve(
        "population",
        "population",
        points,
        fit_text,
    ));

    let points = wall_time_points(
        "runs",
        &[1, 2, 5, 10, 20, 40],
        varying(|o, x| o.runs = Some(x)),
    );
    let fit_text = linear_fit_text(&points, "run");
    curves.push(wall_time_curve("runs", "runs", points, fit_text));

    let (mut points, mut parry, mut rapier) = (Vec::new(), Vec::new(), Vec::new());
    let (mut ours_geometry, mut bare_geometry) = (Vec::new(), Vec::new());
    for n in [0, 10, 25, 50, 100, 200] {
        let clearing = Scenario {
            name: "circling in a clearing",
            maze: boxes_around_a_clearing(n),
            command: common::circling,
        };
        let (o, b) = (
            common::ours(&clearing, ContactModel::ParryProjection),
            common::bare_rapier(&clearing),
        );
        println!(
            "boxes {n} around a clearing the robot circles in: ours {o:.0} ns per step (motion + 8 rays), bare rapier2d loop {b:.0} ns"
        );
        ours_geometry.push((n as f64, o));
        bare_geometry.push((n as f64, b));
        let maze = Arc::new(cluttered_arena(n));
        let named = NamedMaze {
            stem: format!("arena-{n}"),
            maze: maze.clone(),
        };
        let (secs, episodes) = wall_secs(&experiment(Overrides::default(), Some(vec![named])));
        let (p, r) = (
            front_us_per_step(&maze, ContactModel::ParryProjection),
            front_us_per_step(&maze, ContactModel::RapierSolver),
        );
        println!(
            "obstacles {n}: {secs:.2} s ({episodes} episodes); the paper front: {p:.3} µs per step (parry projection), {r:.3} µs (rapier solver model)"
        );
        points.push((n as f64, secs));
        parry.push((n as f64, p));
        rapier.push((n as f64, r));
    }
    let (oa, ob, o_lin) = fit(&ours_geometry, |x| x);
    let (ba, bb, b_log) = fit(&bare_geometry, |x| (x + 1.0).ln());
    let (_, _, b_lin) = fit(&bare_geometry, |x| x);
    let fit_text = format!(
        "boxes the robot never meets: ours {oa:.0} ns + {ob:.2} ns per box (R² {o_lin:.2}); bare rapier2d {ba:.0} ns + {bb:.0} ns·ln(n+1) (R² log {b_log:.2}, linear {b_lin:.2})"
    );
    println!("  {fit_text}");
    let (pa, pb, p_lin) = fit(&parry, |x| x);
    let (ra, rb, r_lin) = fit(&rapier, |x| x);
    println!(
        "  the evolved front among the boxes, per step: parry projection {pa:.3} µs + {:.2} ns per box (R² {p_lin:.2}); rapier solver model {ra:.3} µs + {:.2} ns per box (R² {r_lin:.2}): cost follows the contacts the boxes bring",
        pb * 1e3,
        rb * 1e3
    );
    println!("  protocol wall time: {}", linear_fit_text(&points, "box"));
    curves.push(Curve {
        name: "obstacles",
        x_label: "boxes in the maze (never met)",
        y_label: "ns per step",
        series: vec![("ours", ours_geometry), ("bare rapier2d", bare_geometry)],
        fit: fit_text,
    });
    curves.push(Curve {
        name: "obstacles-met",
        x_label: "boxes in the maze (met)",
        y_label: "µs per step, evolved front",
        series: vec![("parry projection", parry), ("rapier solver", rapier)],
        fit: format!(
            "follows the contacts: rapier {ra:.2} µs + {:.1} ns per box",
            rb * 1e3
        ),
    });

    let training = [
        "arena",
        "training/corner",
        "training/pillars",
        "training/partition",
    ]
    .map(bundled);
    let points = wall_time_points("evaluation mazes", &[1, 2, 4, 8, 16], |k| {
        let mazes = (0..k)
            .map(|i| NamedMaze {
                stem: format!("m{i}"),
                maze: Arc::new(training[i % training.len()].clone()),
            })
            .collect();
        experiment(Overrides::default(), Some(mazes))
    });
    let fit_text = linear_fit_text(&points, "maze");
    curves.push(wall_time_curve(
        "mazes",
        "evaluation mazes per individual",
        points,
        fit_text,
    ));

    let points = wall_time_points("threads", &[1, 2], varying(|o, x| o.threads = Some(x)));
    let fit_text = format!("speed-up 1 → 2 threads: {:.2}×", points[0].1 / points[1].1);
    curves.push(wall_time_curve("threads", "threads", points, fit_text));

    if let Some(dir) = write_dir {
        write_outputs(&dir, &curves);
    }
}

fn write_outputs(dir: &Path, curves: &[Curve]) {
    std::fs::create_dir_all(dir).expect("output folder");
    let mut csv = String::from("curve,x,y,series\n");
    for c in curves {
        for (label, points) in &c.series {
            for (x, y) in points {
                let _ = writeln!(csv, "{},{x},{y},{label}", c.name);
            }
        }
    }
    std::fs::write(dir.join("cost-curves.csv"), csv).expect("csv");
    let svg = figure(curves);
    std::fs::write(dir.join("cost-curves.svg"), &svg).expect("svg");
    rf_homing::output::svg::svg_to_png(&svg, &dir.join("cost-curves.png")).expect("png");
    println!("wrote {}/cost-curves.{{csv,svg,png}}", dir.display());
}

/// Six small plots in a 3 × 2 grid: the points joined, two series where there are two, and the fit in words.
fn figure(curves: &[Curve]) -> String {
    let (pw, ph, margin) = (330.0, 230.0, 55.0);
    let (w, h) = (3.0 * pw, 2.0 * ph + 30.0);
    let mut s = format!(
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" font-family="sans-serif" font-size="11"><rect width="{w}" height="{h}" fill="white"/><text x="10" y="18" font-size="14">Cost of the protocol (short version: 5 generations × 2 runs, 2 threads, unless varied)</text>"#
    );
    for (i, c) in curves.iter().enumerate() {
        let (ox, oy) = ((i % 3) as f64 * pw, 30.0 + (i / 3) as f64 * ph);
        let _ = write!(
            s,
            r#"<text x="{:.1}" y="{:.1}" font-size="12">{}</text>"#,
            ox + margin,
            oy + 10.0,
            c.name
        );
        let all: Vec<(f64, f64)> = c
            .series
            .iter()
            .flat_map(|(_, p)| p.iter())
            .copied()
            .collect();
        let xmax = all.iter().map(|p| p.0).fold(0.0, f64::max).max(1.0);
        let ymax = all.iter().map(|p| p.1).fold(0.0, f64::max).max(1e-9) * 1.1;
        let (x0, y0, x1, y1) = (ox + margin, oy + ph - 55.0, ox + pw - 15.0, oy + 15.0);
        let px = |x: f64| x0 + x / xmax * (x1 - x0);
        let py = |y: f64| y0 - y / ymax * (y0 - y1);
        let _ = write!(
            s,
            r##"<line x1="{x0}" y1="{y0}" x2="{x1}" y2="{y0}" stroke="#444"/><line x1="{x0}" y1="{y0}" x2="{x0}" y2="{y1}" stroke="#444"/><text x="{:.1}" y="{:.1}" text-anchor="middle">{}</text><text x="{:.1}" y="{:.1}" text-anchor="middle" transform="rotate(-90 {:.1} {:.1})">{}</text>"##,
            (x0 + x1) / 2.0,
            y0 + 28.0,
            c.x_label,
            ox + 12.0,
            (y0 + y1) / 2.0,
            ox + 12.0,
            (y0 + y1) / 2.0,
            c.y_label
        );
        for k in 0..=4 {
            let (xv, yv) = (xmax * k as f64 / 4.0, ymax * k as f64 / 4.0);
            let _ = write!(
                s,
                r##"<text x="{:.1}" y="{:.1}" text-anchor="middle" fill="#444">{}</text><text x="{:.1}" y="{:.1}" text-anchor="end" fill="#444">{}</text>"##,
                px(xv),
                y0 + 13.0,
                short(xv),
                x0 - 3.0,
                py(yv) + 4.0,
                short(yv)
            );
        }
        for ((label, series), (k, color)) in
            c.series.iter().zip([(0.0, "#1f77b4"), (1.0, "#d62728")])
        {
            if c.series.len() > 1 {
                let _ = write!(
                    s,
                    r#"<text x="{:.1}" y="{:.1}" fill="{color}">{label}</text>"#,
                    x0 + 8.0,
                    y1 + 10.0 + 14.0 * k
                );
            }
            let line: Vec<String> = series
                .iter()
                .map(|&(x, y)| format!("{:.1},{:.1}", px(x), py(y)))
                .collect();
            let _ = write!(
                s,
                r#"<polyline points="{}" fill="none" stroke="{color}" stroke-width="1.5"/>"#,
                line.join(" ")
            );
            for &(x, y) in series {
                let _ = write!(
                    s,
                    r#"<circle cx="{:.1}" cy="{:.1}" r="3" fill="{color}"/>"#,
                    px(x),
                    py(y)
                );
            }
        }
        // The fit, wrapped under the plot.
        let words: Vec<&str> = c.fit.split(' ').collect();
        let mut lines = vec![String::new()];
        for word in words {
            if lines.last().is_some_and(|l| l.len() + word.len() > 52) {
                lines.push(String::new());
            }
            let l = lines.last_mut().expect("a line");
            if !l.is_empty() {
                l.push(' ');
            }
            l.push_str(word);
        }
        for (k, l) in lines.iter().take(2).enumerate() {
            let _ = write!(
                s,
                r##"<text x="{:.1}" y="{:.1}" fill="#333" font-size="10">{}</text>"##,
                ox + 10.0,
                y0 + 40.0 + 11.0 * k as f64,
                l.replace('&', "&amp;").replace('<', "&lt;")
            );
        }
    }
    s.push_str("</svg>\n");
    s
}

/// A tick label: few digits.
fn short(v: f64) -> String {
    if v >= 100.0 {
        format!("{v:.0}")
    } else if v >= 10.0 {
        format!("{v:.1}")
    } else {
        format!("{v:.2}")
    }
}
