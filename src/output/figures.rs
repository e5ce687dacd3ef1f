//! The report's figures, drawn as SVG and rasterised to PNG, from the run's own data: the local and global Pareto fronts (the paper's Figure 5), a quality-diversity run's archive (`qd_figures`), success and time per controller (Figure 6), and the trials' trajectories in each environment (Figures 7–9).

use std::path::Path;

use crate::experiment::config::{Experiment, TaskSettings};
use crate::experiment::generation::HistoryRow;
use crate::experiment::mazes::NamedMaze;
use crate::experiment::paper;
use crate::experiment::records::{Objective, Score};
use crate::experiment::robustness::{RobustnessResults, TrialOutcome};
use crate::experiment::runner::Outcome;
use crate::model::ann::MAX_HIDDEN;
use crate::model::maze::Maze;
use crate::output::qd_figures;
use crate::output::style::{hex, outcome_color, run_color};
use crate::output::svg::{Axes, Svg, draw_maze, nice_ticks, svg_to_png};

/// The F1 axis reaches at least this far, so that the paper's Table 2 (up to 388.95) fits.
const PAPER_BEST_F1_AXIS: f64 = 400.0;

/// A score's point in the Pareto plane: (hidden neurons, F1).
fn pareto_xy(score: &Score) -> (f64, f64) {
    (score.hidden_neurons as f64, score.f1)
}

/// The fronts' plane: the task's fitness over the hidden neurons, with the paper's Table 2
/// marked when it is the paper's task (`paper`); `most_hidden` the axis' end.
fn fronts_svg(outcome: &Outcome, fitness_label: &str, most_hidden: usize, paper: bool) -> String {
    let mut svg = Svg::new(760.0, 500.0);
    let fitness = || {
        outcome
            .runs
            .iter()
            .flat_map(|r| r.front.iter().map(|c| c.score.f1))
    };
    let floor = if paper {
        PAPER_BEST_F1_AXIS
    } else {
        f64::NEG_INFINITY
    };
    let best = fitness().fold(floor, f64::max);
    let worst = fitness().fold(0.0, f64::min);
    // An axis from 0 up for the homing fitness, from the worst value up to 0 for a fitness
    // that is at most 0 (Kheperax's).
    let (y_range, y_ticks) = if worst < 0.0 && best <= 0.0 {
        let (bottom, ticks) = nice_ticks(-worst * 1.05, 8);
        (
            (-bottom, 0.0),
            ticks.into_iter().rev().map(|t| -t).collect::<Vec<_>>(),
        )
    } else {
        let (top, ticks) = nice_ticks(best.max(f64::MIN_POSITIVE) * 1.05, 8);
        ((0.0, top), ticks)
    };
    let axes = Axes {
        x0: 80.0,
        y0: 40.0,
        w: 520.0,
        h: 390.0,
        x_range: (0.0, most_hidden as f64),
        y_range,
    };
    let x_ticks: Vec<f64> = (0..=most_hidden)
        .step_by(most_hidden.div_ceil(5).max(1))
        .map(|k| k as f64)
        .collect();
    axes.draw(
        &mut svg,
        "hidden neurons (F2)",
        fitness_label,
        &x_ticks,
        &y_ticks,
    );
    svg.text(
        380.0,
        24.0,
        if paper {
            "Local Pareto fronts of every run and the global front (cf. the paper's Figure 5)"
        } else {
            "Local Pareto fronts of every run and the global front"
        },
        14.0,
        "middle",
    );
    for r in &outcome.runs {
        let mut pts: Vec<(f64, f64)> = r.front.iter().map(|c| pareto_xy(&c.score)).collect();
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        let color = hex(run_color(r.run));
        let mapped: Vec<(f64, f64)> = pts.iter().map(|&(x, y)| axes.map(x, y)).collect();
        svg.line(&mapped, &color, 1.2, false);
        for (x, y) in mapped {
            svg.circle(x, y, 4.0, &color, "none");
        }
    }
    let mut global: Vec<(f64, f64)> = outcome
        .global_front
        .iter()
        .map(|c| pareto_xy(&c.score))
        .collect();
    global.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mapped: Vec<(f64, f64)> = global.iter().map(|&(x, y)| axes.map(x, y)).collect();
    svg.line(&mapped, "black", 2.0, true);
    for (x, y) in mapped {
        svg.circle(x, y, 7.0, "none", "black");
    }
    let marks: Vec<(f64, f64)> = if paper {
        paper::GLOBAL_FRONT
            .iter()
            .map(|p| axes.map(p.hidden_neurons as f64, p.f1))
            .collect()
    } else {
        Vec::new()
    };
    for &(x, y) in &marks {
        svg.line(
            &[(x - 5.0, y - 5.0), (x + 5.0, y + 5.0)],
            "#d62728",
            2.0,
            false,
        );
        svg.line(
            &[(x - 5.0, y + 5.0), (x + 5.0, y - 5.0)],
            "#d62728",
            2.0,
            false,
        );
    }
    let lx = 620.0;
    for (k, r) in outcome.runs.iter().enumerate() {
        let y = 60.0 + 18.0 * k as f64;
        svg.circle(lx, y - 4.0, 4.0, &hex(run_color(r.run)), "none");
        svg.text(lx + 10.0, y, &format!("run {}", r.run), 12.0, "start");
    }
    let y = 60.0 + 18.0 * outcome.runs.len() as f64;
    svg.line(
        &[(lx - 6.0, y - 4.0), (lx + 6.0, y - 4.0)],
        "black",
        2.0,
        true,
    );
    svg.text(lx + 10.0, y, "global front", 12.0, "start");
    if paper {
        svg.text(lx + 10.0, y + 18.0, "× paper's Table 2", 12.0, "start");
    }
    svg.finish()
}

fn per_controller_svg(r: &RobustnessResults, time_limit_secs: f64) -> String {
    let n = r.per_controller.len().max(1);
    let bar = (640.0 / n as f64).min(30.0);
    let mut svg = Svg::new((80.0 + bar * n as f64 + 60.0).max(760.0), 520.0);
    let top = Axes {
        x0: 70.0,
        y0: 40.0,
        w: bar * n as f64,
        h: 180.0,
        x_range: (0.0, n as f64),
        y_range: (0.0, 100.0),
    };
    top.draw(&mut svg, "", "success %", &[], &[0.0, 50.0, 100.0]);
    let (limit, time_ticks) = nice_ticks(time_limit_secs.max(1.0), 3);
    let bottom = top.below(250.0, (0.0, limit));
    bottom.draw(
        &mut svg,
        "controller (run:hidden neurons)",
        "mean time s",
        &[],
        &time_ticks,
    );
    svg.text(70.0, 24.0, "Success rate (grey: within 3× the limit) and time to reach the emitter per controller, all environments (cf. the paper's Figure 6)", 13.0, "start");
    for (k, c) in r.per_controller.iter().enumerate() {
        let color = hex(run_color(c.controller.run));
        // Within 3× the limit as a pale bar behind, within the limit in the run's colour.
        let (x, y) = top.map(k as f64 + 0.1, c.extended_success_rate);
        svg.rect(x, y, bar * 0.8, top.y0 + top.h - y, "#d8d8d8");
        let (x, y) = top.map(k as f64 + 0.1, c.success_rate);
        svg.rect(x, y, bar * 0.8, top.y0 + top.h - y, &color);
        if let Some(t) = c.mean_time_secs {
            let (x, y) = bottom.map(k as f64 + 0.1, t);
            svg.rect(x, y, bar * 0.8, bottom.y0 + bottom.h - y, &color);
        }
        let (x, _) = bottom.map(k as f64 + 0.5, 0.0);
        let y = bottom.y0 + bottom.h + 12.0;
        svg.raw(&format!(
            r#"<text x="{x:.1}" y="{y:.1}" font-family="sans-serif" font-size="9" text-anchor="end" transform="rotate(-60 {x:.1} {y:.1})">{}:{}</text>"#,
            c.controller.run, c.evolved.hidden_neurons,
        ));
    }
    svg.finish()
}

fn trajectories_svg(maze: &Maze, stem: &str, r: &RobustnessResults) -> String {
    let scale = 420.0 / maze.arena.width_m.max(maze.arena.height_m);
    let (w, h) = (maze.arena.width_m * scale, maze.arena.height_m * scale);
    let mut svg = Svg::new(w + 40.0, h + 70.0);
    let map = |p: [f64; 2]| (20.0 + p[0] * scale, 40.0 + h - p[1] * scale);
    draw_maze(&mut svg, maze, &map, scale, "maze");
    let of: Vec<_> = r.trials.iter().filter(|t| t.maze == stem).collect();
    // Failures first, late successes (within 3× the limit) next, successes on top.
    let mut ordered = of.clone();
    ordered.sort_by_key(|t| t.outcome());
    for t in ordered {
        let colour = hex(outcome_color(t.outcome()));
        let pts: Vec<(f64, f64)> = t.trajectory.iter().map(|p| map([p.x_m, p.y_m])).collect();
        svg.line(&pts, &colour, 1.0, false);
    }
    let count = |o| of.iter().filter(|t| t.outcome() == o).count();
    let (ok, late) = (
        count(TrialOutcome::Success),
        count(TrialOutcome::LateSuccess),
    );
    // Two short lines: the figure is as narrow as the maze.
    svg.text(
        20.0,
        16.0,
        &format!(
            "{stem}: {ok}/{} trials reach the emitter (green),",
            of.len()
        ),
        13.0,
        "start",
    );
    svg.text(
        20.0,
        32.0,
        &format!(
            "{late} only within 3× the limit (orange), {} fail (red)",
            of.len() - ok - late
        ),
        13.0,
        "start",
    );
    svg.finish()
}

/// Writes an SVG figure and its PNG into `dir`, adding `(png file, caption)` to `out`.
fn put(
    dir: &Path,
    out: &mut Vec<(String, String)>,
    name: &str,
    svg: &str,
    caption: String,
) -> anyhow::Result<()> {
    crate::output::files::write_atomically(&dir.join(format!("{name}.svg")), svg.as_bytes())?;
    let png = format!("{name}.png");
    svg_to_png(svg, &dir.join(&png))?;
    out.push((png, caption));
    Ok(())
}

/// Writes every figure of an experiment into `dir` as PNG (and its SVG source): the fronts
/// (when the hidden neurons are an objective), a quality-diversity run's archive metrics over
/// evaluations (from `history`) and each run's final archive, then the robustness figures if
/// the tests ran; returns `(file, caption)` pairs for the report.
///
/// # Errors
/// I/O errors.
pub fn write_all(
    dir: &Path,
    experiment: &Experiment,
    outcome: &Outcome,
    history: &[HistoryRow],
) -> anyhow::Result<Vec<(String, String)>> {
    let mut out = Vec::new();
    let objectives = experiment.config.objectives();
    let paper_task = matches!(experiment.config.task, TaskSettings::Homing);
    if objectives.index_of(Objective::HiddenNeurons).is_some() {
        let most_hidden = if paper_task {
            MAX_HIDDEN
        } else {
            crate::model::kheperax::NUM_HIDDEN
        };
        let fitness_label = objectives.labels().first().cloned().unwrap_or_default();
        let caption = if paper_task {
            "Local Pareto fronts of every run, the global front (dashed) and the paper's Table 2 (×) — the paper's Figure 5"
        } else {
            "Local Pareto fronts of every run and the global front (dashed)"
        };
        put(
            dir,
            &mut out,
            "fronts",
            &fronts_svg(outcome, &fitness_label, most_hidden, paper_task),
            caption.into(),
        )?;
    }
    if let Some(svg) = qd_figures::metrics_svg(history) {
        put(
            dir,
            &mut out,
            "qd-metrics",
            &svg,
            "Coverage and QD-score over evaluations, one line per run".into(),
        )?;
    }
    if let Some(maze) = experiment.evolution_mazes.first() {
        for r in &outcome.runs {
            if let Some(a) = &r.archive {
                put(
                    dir,
                    &mut out,
                    &format!("archive-run{}", r.run),
                    &qd_figures::archive_svg(a, experiment.config.descriptor(), &maze.maze),
                    format!(
                        "Run {}'s final archive over the {} descriptor{}, each cell coloured by its {}",
                        r.run,
                        experiment.config.descriptor().name(),
                        if experiment
                            .config
                            .descriptor()
                            .position_m(&[0.0, 0.0], [1.0, 1.0])
                            .is_some()
                        {
                            format!(" in {}", maze.stem)
                        } else {
                            String::new()
                        },
                        if a.report.metrics.moqd_score.is_some() {
                            "front's hypervolume"
                        } else {
                            "best fitness"
                        }
                    ),
                )?;
            }
        }
    }
    if let Some(r) = &outcome.robustness {
        out.extend(write_robustness(dir, r, &experiment.test_mazes)?);
    }
    Ok(out)
}

/// Writes the robustness figures into `dir`: success and time per controller, and each test
/// maze's trials; returns `(file, caption)` pairs for the report.
///
/// # Errors
/// I/O errors.
pub fn write_robustness(
    dir: &Path,
    results: &RobustnessResults,
    mazes: &[NamedMaze],
) -> anyhow::Result<Vec<(String, String)>> {
    let mut out = Vec::new();
    let time_limit_secs = mazes
        .iter()
        .map(|m| m.maze.time_limit_secs)
        .fold(0.0, f64::max);
    put(
        dir,
        &mut out,
        "per-controller",
        &per_controller_svg(results, time_limit_secs),
        "Success rate and mean time per front controller — the paper's Figure 6".into(),
    )?;
    for m in mazes {
        put(
            dir,
            &mut out,
            &format!("trajectories-{}", m.stem),
            &trajectories_svg(&m.maze, &m.stem, results),
            format!(
                "Robustness trials in {}: successes green, successes within 3× the limit orange, failures red — the paper's Figures 7–9",
                paper::display_name(&m.stem)
            ),
        )?;
    }
    Ok(out)
}
