//! A sweep's report: `SWEEP.md` with one row per setting, `sweep.json` with the same numbers, and a figure per swept key.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use crate::experiment::paper::display_name;
use crate::experiment::sweep::SweptValue;
use crate::output::style::{hex, run_color};
use crate::output::svg::{Axes, Svg, nice_ticks, svg_to_png};

/// A test maze's success in one sweep setting.
#[derive(Clone, Debug, PartialEq)]
pub struct MazeSuccess {
    /// The maze's stem.
    pub maze: String,
    /// Trials that reached the emitter within the maze's limit, %.
    pub success_pct: f64,
    /// Trials that reached it within 3× the limit, %.
    pub extended_success_pct: f64,
}

/// One sweep setting's line of the sweep report.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepRow {
    /// The setting, 0-based.
    pub setting: usize,
    /// Its values of the swept keys, in the sweep's key order.
    pub values: Vec<SweptValue>,
    /// The hypervolume of its global front on (F1, F2).
    pub hypervolume: f64,
    /// Success per test maze, in the config's order.
    pub success: Vec<MazeSuccess>,
}

/// Writes a sweep's report into `dir`: `SWEEP.md` (one row per setting: its values, the
/// hypervolume of its global front, success per test maze within the limit and within 3×
/// it), `sweep.json` with the same numbers, and a figure per swept key. Returns the report's
/// path.
///
/// # Errors
/// I/O errors, naming the file.
pub fn write_sweep_report(dir: &Path, rows: &[SweepRow]) -> anyhow::Result<PathBuf> {
    let keys: Vec<&str> = rows
        .first()
        .map(|r| r.values.iter().map(|v| v.key.as_str()).collect())
        .unwrap_or_default();
    let mazes: Vec<&str> = rows
        .first()
        .map(|r| r.success.iter().map(|m| m.maze.as_str()).collect())
        .unwrap_or_default();
    let mut s = format!(
        "# rf-homing sweep report\n\n{} settings of {}; each merged into `setting-<k>/`.\n\n",
        rows.len(),
        keys.join(", ")
    );
    s.push_str("| setting |");
    for k in &keys {
        let _ = write!(s, " {k} |");
    }
    s.push_str(" hypervolume |");
    for m in &mazes {
        let _ = write!(s, " {} success % (3×) |", display_name(m));
    }
    s.push('\n');
    s.push_str(&"|---".repeat(2 + keys.len() + mazes.len()));
    s.push_str("|\n");
    for r in rows {
        let _ = write!(s, "| {} |", r.setting);
        for v in &r.values {
            let _ = write!(s, " {} |", v.value);
        }
        let _ = write!(s, " {:.1} |", r.hypervolume);
        for m in &r.success {
            let _ = write!(s, " {:.1} ({:.1}) |", m.success_pct, m.extended_success_pct);
        }
        s.push('\n');
    }
    let figures = write_sweep_figures(dir, rows)?;
    s.push('\n');
    for (file, caption) in &figures {
        let _ = writeln!(s, "![{caption}]({file})\n\n*{caption}*\n");
    }
    let json: Vec<serde_json::Value> = rows
        .iter()
        .map(|r| {
            let by_maze = |f: &dyn Fn(&MazeSuccess) -> f64| {
                r.success
                    .iter()
                    .map(|m| (m.maze.clone(), serde_json::json!(f(m))))
                    .collect::<serde_json::Map<_, _>>()
            };
            serde_json::json!({
                "setting": r.setting,
                "values": r.values.iter().map(|v| (v.key.clone(), serde_json::Value::String(v.value.clone()))).collect::<serde_json::Map<_, _>>(),
                "hypervolume": r.hypervolume,
                "success_rate": by_maze(&|m| m.success_pct),
                "extended_success_rate": by_maze(&|m| m.extended_success_pct),
            })
        })
        .collect();
    crate::output::files::write_atomically(
        &dir.join("sweep.json"),
        (serde_json::to_string_pretty(&json)? + "\n").as_bytes(),
    )?;
    let path = dir.join("SWEEP.md");
    crate::output::files::write_atomically(&path, s.as_bytes())?;
    Ok(path)
}

/// Writes a sweep's figures into `dir`, one per swept key: the hypervolume of the global front
/// (top) and the success rate per test maze (bottom) against the key's values, each point the
/// mean over the settings that share that value. Returns `(file, caption)` pairs.
///
/// # Errors
/// I/O errors.
fn write_sweep_figures(dir: &Path, rows: &[SweepRow]) -> anyhow::Result<Vec<(String, String)>> {
    let mut out = Vec::new();
    let Some(first) = rows.first() else {
        return Ok(out);
    };
    let mazes: Vec<&str> = first.success.iter().map(|m| m.maze.as_str()).collect();
    for (k, swept) in first.values.iter().enumerate() {
        let key = swept.key.as_str();
        // The key's values in their first-seen order (the sweep's own order).
        let mut values: Vec<&str> = Vec::new();
        for r in rows {
            let v = r.values[k].value.as_str();
            if !values.contains(&v) {
                values.push(v);
            }
        }
        let mean_over = |v: &str, f: &dyn Fn(&SweepRow) -> f64| {
            let of: Vec<f64> = rows
                .iter()
                .filter(|r| r.values[k].value == v)
                .map(f)
                .collect();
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
        let bottom = top.below(250.0, (0.0, 100.0));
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
                    let rate = mean_over(v, &|r| r.success.get(m).map_or(0.0, |s| s.success_pct));
                    bottom.map(i as f64, rate)
                })
                .collect();
            svg.line(&pts, &colour, 1.5, false);
            for &(x, y) in &pts {
                svg.circle(x, y, 3.5, &colour, "none");
            }
            let y = 310.0 + 16.0 * m as f64;
            svg.circle(630.0, y - 4.0, 4.0, &colour, "none");
            svg.text(640.0, y, display_name(maze), 12.0, "start");
        }
        let name = format!("sweep-{}", key.replace(['.', '/', ' '], "_"));
        let svg = svg.finish();
        crate::output::files::write_atomically(&dir.join(format!("{name}.svg")), svg.as_bytes())?;
        let png = format!("{name}.png");
        svg_to_png(&svg, &dir.join(&png))?;
        out.push((
            png,
            format!("Hypervolume and success per test maze against {key}"),
        ));
    }
    Ok(out)
}
