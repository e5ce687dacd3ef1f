//! The report's figures, drawn as SVG and rasterised to PNG, from the run's own data: the local and global Pareto fronts (the paper's Figure 5), success and time per controller (Figure 6), and the trials' trajectories in each environment (Figures 7–9).

use std::fmt::Write as _;
use std::path::Path;

use crate::experiment::config::Experiment;
use crate::experiment::config::NamedMaze;
use crate::experiment::records::Score;
use crate::experiment::robustness::PAPER_TABLE2;
use crate::experiment::robustness::{RobustnessResults, TrialOutcome};
use crate::experiment::runner::Outcome;
use crate::model::maze::Maze;
use crate::model::robot::KheperaGeometry;
use crate::output::rerun_log::run_color;

/// PNG pixels per SVG unit: figures are rasterised at twice their drawn size.
const PNG_SCALE: u32 = 2;

/// The F1 axis reaches at least this far, so that the paper's Table 2 (up to 388.95) fits.
const PAPER_BEST_F1_AXIS: f64 = 400.0;

/// A figure being drawn: an SVG document in pixels.
struct Svg {
    body: String,
    width: f64,
    height: f64,
}

impl Svg {
    fn new(width: f64, height: f64) -> Self {
        let mut body = String::new();
        let _ = write!(
            body,
            r#"<rect width="{width}" height="{height}" fill="white"/>"#
        );
        Self {
            body,
            width,
            height,
        }
    }
    fn line(&mut self, pts: &[(f64, f64)], color: &str, width: f64, dash: bool) {
        if pts.len() < 2 {
            return;
        }
        let d: Vec<String> = pts.iter().map(|(x, y)| format!("{x:.1},{y:.1}")).collect();
        let dash = if dash {
            r#" stroke-dasharray="6,4""#
        } else {
            ""
        };
        let _ = write!(
            self.body,
            r#"<polyline points="{}" fill="none" stroke="{color}" stroke-width="{width}"{dash}/>"#,
            d.join(" ")
        );
    }
    fn circle(&mut self, x: f64, y: f64, r: f64, fill: &str, stroke: &str) {
        let _ = write!(
            self.body,
            r#"<circle cx="{x:.1}" cy="{y:.1}" r="{r}" fill="{fill}" stroke="{stroke}"/>"#
        );
    }
    fn rect(&mut self, x: f64, y: f64, w: f64, h: f64, fill: &str) {
        let _ = write!(
            self.body,
            r#"<rect x="{x:.1}" y="{y:.1}" width="{w:.1}" height="{h:.1}" fill="{fill}"/>"#
        );
    }
    fn polygon(&mut self, pts: &[(f64, f64)], fill: &str) {
        let d: Vec<String> = pts.iter().map(|(x, y)| format!("{x:.1},{y:.1}")).collect();
        let _ = write!(
            self.body,
            r#"<polygon points="{}" fill="{fill}"/>"#,
            d.join(" ")
        );
    }
    fn text(&mut self, x: f64, y: f64, s: &str, size: f64, anchor: &str) {
        let s = s.replace('&', "&amp;").replace('<', "&lt;");
        let _ = write!(
            self.body,
            r#"<text x="{x:.1}" y="{y:.1}" font-family="sans-serif" font-size="{size}" text-anchor="{anchor}">{s}</text>"#
        );
    }
    fn finish(self) -> String {
        format!(
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}">{b}</svg>"#,
            w = self.width,
            h = self.height,
            b = self.body
        ) + "\n"
    }
}

/// A score's point in the Pareto plane: (hidden neurons, F1).
fn pareto_xy(score: &Score) -> (f64, f64) {
    (score.hidden_neurons as f64, score.f1)
}

fn hex([r, g, b]: [u8; 3]) -> String {
    format!("#{r:02x}{g:02x}{b:02x}")
}

/// A plot area with linear axes.
struct Axes {
    x0: f64,
    y0: f64,
    w: f64,
    h: f64,
    x_range: (f64, f64),
    y_range: (f64, f64),
}

impl Axes {
    fn map(&self, x: f64, y: f64) -> (f64, f64) {
        (
            self.x0 + (x - self.x_range.0) / (self.x_range.1 - self.x_range.0) * self.w,
            self.y0 + self.h - (y - self.y_range.0) / (self.y_range.1 - self.y_range.0) * self.h,
        )
    }
    fn draw(&self, svg: &mut Svg, x_label: &str, y_label: &str, x_ticks: &[f64], y_ticks: &[f64]) {
        svg.line(
            &[
                (self.x0, self.y0),
                (self.x0, self.y0 + self.h),
                (self.x0 + self.w, self.y0 + self.h),
            ],
            "black",
            1.0,
            false,
        );
        for &t in x_ticks {
            let (x, y) = self.map(t, self.y_range.0);
            svg.line(&[(x, y), (x, y + 5.0)], "black", 1.0, false);
            svg.text(x, y + 18.0, &format!("{t}"), 12.0, "middle");
        }
        for &t in y_ticks {
            let (x, y) = self.map(self.x_range.0, t);
            svg.line(&[(x - 5.0, y), (x, y)], "black", 1.0, false);
            svg.line(&[(x, y), (x + self.w, y)], "#e6e6e6", 1.0, false);
            svg.text(x - 8.0, y + 4.0, &format!("{t}"), 12.0, "end");
        }
        svg.text(
            self.x0 + self.w / 2.0,
            self.y0 + self.h + 40.0,
            x_label,
            14.0,
            "middle",
        );
        let _ = write!(
            svg.body,
            r#"<text x="{x:.1}" y="{y:.1}" font-family="sans-serif" font-size="14" text-anchor="middle" transform="rotate(-90 {x:.1} {y:.1})">{y_label}</text>"#,
            x = self.x0 - 50.0,
            y = self.y0 + self.h / 2.0
        );
    }
}

fn nice_ticks(max: f64, n: usize) -> (f64, Vec<f64>) {
    let raw = (max / n as f64).max(1e-9);
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * mag);
    let top = (max / step).ceil() * step;
    let ticks = (0..=((top / step).round() as usize))
        .map(|k| k as f64 * step)
        .collect();
    (top, ticks)
}

fn fronts_svg(outcome: &Outcome) -> String {
    let mut svg = Svg::new(760.0, 500.0);
    let best = outcome
        .runs
        .iter()
        .flat_map(|r| r.front.iter().map(|c| c.score.f1))
        .fold(PAPER_BEST_F1_AXIS, f64::max);
    let (top, y_ticks) = nice_ticks(best * 1.05, 8);
    let axes = Axes {
        x0: 80.0,
        y0: 40.0,
        w: 520.0,
        h: 390.0,
        x_range: (0.0, 15.0),
        y_range: (0.0, top),
    };
    axes.draw(
        &mut svg,
        "hidden neurons (F2)",
        "F1 (homing fitness)",
        &[0.0, 3.0, 6.0, 9.0, 12.0, 15.0],
        &y_ticks,
    );
    svg.text(
        380.0,
        24.0,
        "Local Pareto fronts of every run and the global front (cf. the paper's Figure 5)",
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
    let paper: Vec<(f64, f64)> = PAPER_TABLE2
        .iter()
        .map(|&(f, h)| axes.map(h as f64, f))
        .collect();
    for &(x, y) in &paper {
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
    svg.text(lx + 10.0, y + 18.0, "× paper's Table 2", 12.0, "start");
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
    let bottom = Axes {
        x0: 70.0,
        y0: 290.0,
        w: bar * n as f64,
        h: 180.0,
        x_range: (0.0, n as f64),
        y_range: (0.0, limit),
    };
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
        let _ = write!(
            svg.body,
            r#"<text x="{x:.1}" y="{y:.1}" font-family="sans-serif" font-size="9" text-anchor="end" transform="rotate(-60 {x:.1} {y:.1})">{}:{}</text>"#,
            c.controller.run,
            c.evolved.hidden_neurons,
            y = bottom.y0 + bottom.h + 12.0
        );
    }
    svg.finish()
}

fn trajectories_svg(maze: &Maze, stem: &str, r: &RobustnessResults) -> String {
    let scale = 420.0 / maze.arena.width_m.max(maze.arena.height_m);
    let (w, h) = (maze.arena.width_m * scale, maze.arena.height_m * scale);
    let mut svg = Svg::new(w + 40.0, h + 70.0);
    let map = |p: [f64; 2]| (20.0 + p[0] * scale, 40.0 + h - p[1] * scale);
    svg.rect(20.0, 40.0, w, h, "#f6f4ee");
    svg.line(
        &[
            map([0.0, 0.0]),
            map([maze.arena.width_m, 0.0]),
            map([maze.arena.width_m, maze.arena.height_m]),
            map([0.0, maze.arena.height_m]),
            map([0.0, 0.0]),
        ],
        "#444",
        3.0,
        false,
    );
    for o in &maze.obstacles {
        let pts: Vec<(f64, f64)> = o.corners_m().iter().map(|c| map(*c)).collect();
        svg.polygon(&pts, "#96694a");
    }
    let (ex, ey) = map(maze.emitter.position_m);
    let _ = write!(
        svg.body,
        r##"<circle cx="{ex:.1}" cy="{ey:.1}" r="{:.1}" fill="#d72d2d" fill-opacity="0.12" stroke="#d72d2d"/>"##,
        maze.emitter.range_m * scale
    );
    let of: Vec<_> = r.trials.iter().filter(|t| t.maze == stem).collect();
    // Failures first, late successes (within 3× the limit) next, successes on top.
    let mut ordered = of.clone();
    ordered.sort_by_key(|t| t.outcome());
    for t in ordered {
        let colour = match t.outcome() {
            TrialOutcome::Success => "#2ca02c",
            TrialOutcome::LateSuccess => "#ff9f1c",
            TrialOutcome::Failure => "#d62728",
        };
        let pts: Vec<(f64, f64)> = t.trajectory.iter().map(|p| map([p.x_m, p.y_m])).collect();
        svg.line(&pts, colour, 1.0, false);
    }
    let (sx, sy) = map(maze.robot_start.position_m);
    svg.circle(
        sx,
        sy,
        KheperaGeometry::default().body_radius_m * scale,
        "#2850c8",
        "black",
    );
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

/// Rasterises an SVG to PNG bytes at twice its size, with egui's bundled sans-serif font, so
/// figures look the same on every machine (no system fonts needed).
///
/// # Errors
/// A malformed SVG.
pub fn svg_to_png_bytes(svg: &str) -> anyhow::Result<Vec<u8>> {
    use resvg::{tiny_skia, usvg};
    let mut db = usvg::fontdb::Database::new();
    db.load_font_data(epaint_default_fonts::UBUNTU_LIGHT.to_vec());
    let family = db
        .faces()
        .next()
        .and_then(|f| f.families.first().map(|(n, _)| n.clone()))
        .unwrap_or_else(|| "Ubuntu".to_owned());
    db.set_sans_serif_family(family.clone());
    let options = usvg::Options {
        font_family: family,
        fontdb: std::sync::Arc::new(db),
        ..usvg::Options::default()
    };
    let tree = usvg::Tree::from_str(svg, &options)?;
    let size = tree.size().to_int_size();
    let mut pixmap = tiny_skia::Pixmap::new(size.width() * PNG_SCALE, size.height() * PNG_SCALE)
        .ok_or_else(|| anyhow::anyhow!("empty figure"))?;
    let scale = PNG_SCALE as f32;
    resvg::render(
        &tree,
        tiny_skia::Transform::from_scale(scale, scale),
        &mut pixmap.as_mut(),
    );
    pixmap
        .encode_png()
        .map_err(|e| anyhow::anyhow!("cannot encode the PNG: {e}"))
}

/// [`svg_to_png_bytes`] written to `path` (atomically).
///
/// # Errors
/// A malformed SVG or an unwritable file.
pub fn svg_to_png(svg: &str, path: &Path) -> anyhow::Result<()> {
    crate::output::files::write_atomically(path, &svg_to_png_bytes(svg)?)?;
    Ok(())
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

/// Writes every figure of an experiment into `dir` as PNG (and its SVG source): the fronts,
/// then the robustness figures if the tests ran; returns `(file, caption)` pairs for the
/// report.
///
/// # Errors
/// I/O errors.
pub fn write_all(
    dir: &Path,
    experiment: &Experiment,
    outcome: &Outcome,
) -> anyhow::Result<Vec<(String, String)>> {
    let mut out = Vec::new();
    put(dir, &mut out, "fronts", &fronts_svg(outcome), "Local Pareto fronts of every run, the global front (dashed) and the paper's Table 2 (×) — the paper's Figure 5".into())?;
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
                crate::output::report::paper_name(&m.stem)
            ),
        )?;
    }
    Ok(out)
}

/// Writes a sweep's figures into `dir`, one per swept key: the hypervolume of the global front
/// (top) and the success rate per test maze (bottom) against the key's values, each point the
/// mean over the settings that share that value. Returns `(file, caption)` pairs.
///
/// # Errors
/// I/O errors.
pub fn write_sweep(
    dir: &Path,
    rows: &[crate::output::report::SweepRow],
) -> anyhow::Result<Vec<(String, String)>> {
    let mut out = Vec::new();
    let Some(first) = rows.first() else {
        return Ok(out);
    };
    let mazes: Vec<&str> = first.success.iter().map(|(m, _, _)| m.as_str()).collect();
    for (k, (key, _)) in first.values.iter().enumerate() {
        // The key's values in their first-seen order (the sweep's own order).
        let mut values: Vec<&str> = Vec::new();
        for r in rows {
            let v = r.values[k].1.as_str();
            if !values.contains(&v) {
                values.push(v);
            }
        }
        let mean_over = |v: &str, f: &dyn Fn(&crate::output::report::SweepRow) -> f64| {
            let of: Vec<f64> = rows.iter().filter(|r| r.values[k].1 == v).map(f).collect();
            of.iter().sum::<f64>() / of.len().max(1) as f64
        };
        let hv: Vec<f64> = values
            .iter()
            .map(|v| mean_over(v, &|r| r.hypervolume))
            .collect();
        let n = values.len().max(2) as f64 - 1.0;
        let mut svg = Svg::new(760.0, 560.0);
        let (hv_top, hv_ticks) = nice_ticks(hv.iter().copied().fold(1.0, f64::max) * 1.1, 5);
        let top = Axes {
            x0: 90.0,
            y0: 50.0,
            w: 520.0,
            h: 180.0,
            x_range: (0.0, n),
            y_range: (0.0, hv_top),
        };
        top.draw(&mut svg, "", "hypervolume", &[], &hv_ticks);
        let bottom = Axes {
            x0: 90.0,
            y0: 300.0,
            w: 520.0,
            h: 180.0,
            x_range: (0.0, n),
            y_range: (0.0, 100.0),
        };
        bottom.draw(&mut svg, key, "success %", &[], &[0.0, 50.0, 100.0]);
        svg.text(
            380.0,
            24.0,
            &format!("The sweep along {key} (each point: the mean over the other keys' values)"),
            14.0,
            "middle",
        );
        for (i, v) in values.iter().enumerate() {
            let (x, y) = bottom.map(i as f64, 0.0);
            svg.text(x, y + 18.0, v, 12.0, "middle");
        }
        let pts: Vec<(f64, f64)> = hv
            .iter()
            .enumerate()
            .map(|(i, &h)| top.map(i as f64, h))
            .collect();
        svg.line(&pts, "black", 2.0, false);
        for &(x, y) in &pts {
            svg.circle(x, y, 4.0, "black", "none");
        }
        for (m, maze) in mazes.iter().enumerate() {
            let colour = hex(run_color(m));
            let pts: Vec<(f64, f64)> = values
                .iter()
                .enumerate()
                .map(|(i, v)| {
                    let rate = mean_over(v, &|r| r.success.get(m).map_or(0.0, |s| s.1));
                    bottom.map(i as f64, rate)
                })
                .collect();
            svg.line(&pts, &colour, 1.5, false);
            for &(x, y) in &pts {
                svg.circle(x, y, 3.5, &colour, "none");
            }
            let y = 310.0 + 16.0 * m as f64;
            svg.circle(630.0, y - 4.0, 4.0, &colour, "none");
            svg.text(
                640.0,
                y,
                crate::output::report::paper_name(maze),
                12.0,
                "start",
            );
        }
        let name = format!("sweep-{}", key.replace(['.', '/', ' '], "_"));
        put(
            dir,
            &mut out,
            &name,
            &svg.finish(),
            format!("Hypervolume and success per test maze against {key}"),
        )?;
    }
    Ok(out)
}
