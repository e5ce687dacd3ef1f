//! The quality-diversity figures of a report: coverage and QD-score over evaluations (one line per run), and each run's final archive — its cells coloured by their best fitness or front hypervolume, laid on the maze when the descriptor is a position there.

use crate::experiment::archive::ArchiveSnapshot;
use crate::experiment::config::Descriptor;
use crate::experiment::generation::HistoryRow;
use crate::model::evo::archive::{ArchiveReport, QdMetrics};
use crate::model::maze::Maze;
use crate::output::style::{hex, run_color, value_color};
use crate::output::svg::{Axes, Svg, draw_maze, nice_ticks};

/// One panel of the metrics figure: its title and how it reads a row's metrics.
struct Panel {
    title: &'static str,
    value: fn(&QdMetrics) -> Option<f64>,
}

/// The panels: coverage and QD-score, and for a multi-objective archive the MOQD-score.
fn panels(moqd: bool) -> Vec<Panel> {
    let mut p = vec![
        Panel {
            title: "coverage (% of cells filled)",
            value: |m| Some(m.coverage_pct),
        },
        Panel {
            title: "QD-score (Σ best fitness + offset)",
            value: |m| Some(m.qd_score),
        },
    ];
    if moqd {
        p.push(Panel {
            title: "MOQD-score (Σ cells' hypervolumes)",
            value: |m| m.moqd_score,
        });
    }
    p
}

/// Height of one metrics panel, pixels.
const PANEL_H_PX: f64 = 200.0;
/// Vertical space between panels (axis labels), pixels.
const PANEL_GAP_PX: f64 = 70.0;

/// Coverage and QD-score (and MOQD-score) over evaluations, one line per run; `None` when no
/// row carries archive metrics.
pub fn metrics_svg(history: &[HistoryRow]) -> Option<String> {
    let rows: Vec<(&HistoryRow, &QdMetrics)> = history
        .iter()
        .filter_map(|r| r.qd.as_ref().map(|m| (r, m)))
        .collect();
    if rows.is_empty() {
        return None;
    }
    let moqd = rows.iter().any(|(_, m)| m.moqd_score.is_some());
    let panels = panels(moqd);
    let mut runs: Vec<usize> = rows.iter().map(|(r, _)| r.run).collect();
    runs.sort_unstable();
    runs.dedup();
    let max_evals = rows
        .iter()
        .map(|(r, _)| r.evaluations as f64)
        .fold(1.0, f64::max);
    let (x_top, x_ticks) = nice_ticks(max_evals, 5);
    let height = 50.0 + panels.len() as f64 * (PANEL_H_PX + PANEL_GAP_PX);
    let mut svg = Svg::new(760.0, height);
    svg.text(
        380.0,
        24.0,
        "The archive over evaluations, one line per run",
        14.0,
        "middle",
    );
    for (k, panel) in panels.iter().enumerate() {
        let top = rows
            .iter()
            .filter_map(|(_, m)| (panel.value)(m))
            .fold(0.0, f64::max);
        let (y_top, y_ticks) = nice_ticks(if top > 0.0 { top * 1.05 } else { 1.0 }, 4);
        let axes = Axes {
            x0: 90.0,
            y0: 40.0 + k as f64 * (PANEL_H_PX + PANEL_GAP_PX),
            w: 520.0,
            h: PANEL_H_PX,
            x_range: (0.0, x_top),
            y_range: (0.0, y_top),
        };
        axes.draw(&mut svg, "evaluations", panel.title, &x_ticks, &y_ticks);
        for &run in &runs {
            let mut pts: Vec<(f64, f64)> = rows
                .iter()
                .filter(|(r, _)| r.run == run)
                .filter_map(|(r, m)| (panel.value)(m).map(|v| (r.evaluations as f64, v)))
                .collect();
            pts.sort_by(|a, b| a.0.total_cmp(&b.0));
            let mapped: Vec<(f64, f64)> = pts.iter().map(|&(x, y)| axes.map(x, y)).collect();
            svg.line(&mapped, &hex(run_color(run)), 1.6, false);
        }
    }
    for (k, run) in runs.iter().enumerate() {
        let y = 60.0 + 18.0 * k as f64;
        svg.line(
            &[(630.0, y - 4.0), (650.0, y - 4.0)],
            &hex(run_color(*run)),
            2.0,
            false,
        );
        svg.text(656.0, y, &format!("run {run}"), 12.0, "start");
    }
    Some(svg.finish())
}

/// The side of the archive's drawing, pixels.
const ARCHIVE_PX: f64 = 460.0;

/// A run's final archive: each filled cell coloured by its value (its best fitness, or its
/// front's hypervolume for MOME) on the viridis scale with a key. A grid over a 2-D
/// descriptor is drawn cell by cell — on the maze when the descriptor is the final position
/// there —; a CVT or a longer descriptor as its elites' first two coordinates.
pub fn archive_svg(archive: &ArchiveSnapshot, descriptor: Descriptor, maze: &Maze) -> String {
    let report = &archive.report;
    let size_m = [maze.arena.width_m, maze.arena.height_m];
    let on_maze = descriptor.position_m(&[1.0, 1.0], size_m).is_some();
    // The drawing's square in descriptor space [0, 1]²: the maze's shape when on the maze.
    let (w, h) = if on_maze {
        let s = ARCHIVE_PX / size_m[0].max(size_m[1]);
        (size_m[0] * s, size_m[1] * s)
    } else {
        (ARCHIVE_PX, ARCHIVE_PX)
    };
    let (x0, y0) = (80.0, 50.0);
    let mut svg = Svg::new(x0 + w + 150.0, y0 + h + 70.0);
    let screen = |d: [f64; 2]| (x0 + d[0] * w, y0 + h - d[1] * h);
    if on_maze {
        let px_per_m = w / size_m[0];
        let from_m = |p: [f64; 2]| (x0 + p[0] * px_per_m, y0 + h - p[1] * px_per_m);
        draw_maze(&mut svg, maze, &from_m, px_per_m, "archive-maze");
    } else {
        let axes = Axes {
            x0,
            y0,
            w,
            h,
            x_range: (0.0, 1.0),
            y_range: (0.0, 1.0),
        };
        let ticks = [0.0, 0.25, 0.5, 0.75, 1.0];
        let [xl, yl] = descriptor.axis_labels();
        axes.draw(&mut svg, xl, yl, &ticks, &ticks);
    }
    let values: Vec<f64> = report.cell_values.iter().flatten().copied().collect();
    let (lo, hi) = value_range(report);
    let t = |v: f64| scaled(v, lo, hi);
    match report.grid_bins.as_deref() {
        Some([bx, by]) => {
            let (cw, ch) = (w / *bx as f64, h / *by as f64);
            for (cell, value) in report.cell_values.iter().enumerate() {
                let (Some(v), Some(c)) = (value, report.centres.get(cell)) else {
                    continue;
                };
                let (cx, cy) = screen([c[0], c[1]]);
                svg.raw(&format!(
                    r#"<rect x="{:.2}" y="{:.2}" width="{cw:.2}" height="{ch:.2}" fill="{}" fill-opacity="0.85"/>"#,
                    cx - cw / 2.0,
                    cy - ch / 2.0,
                    hex(value_color(t(*v)))
                ));
            }
        }
        _ => {
            for (k, d) in report.descriptors.iter().enumerate() {
                let cell = report.member_cells.get(k).copied().unwrap_or(usize::MAX);
                let Some(Some(v)) = report.cell_values.get(cell) else {
                    continue;
                };
                let (x, y) = screen([
                    d.first().copied().unwrap_or(0.0),
                    d.get(1).copied().unwrap_or(0.0),
                ]);
                svg.circle(x, y, 3.0, &hex(value_color(t(*v))), "none");
            }
        }
    }
    // The key: the scale from the lowest value to the highest.
    let (kx, ky, kh) = (x0 + w + 30.0, y0 + 20.0, (h - 40.0).max(60.0));
    const KEY_STOPS: usize = 40;
    for s in 0..KEY_STOPS {
        let f = s as f64 / (KEY_STOPS - 1) as f64;
        svg.rect(
            kx,
            ky + kh * (1.0 - f) - kh / KEY_STOPS as f64,
            16.0,
            kh / KEY_STOPS as f64 + 0.5,
            &hex(value_color(f)),
        );
    }
    let mome = report.metrics.moqd_score.is_some();
    let label = if mome {
        "front hypervolume"
    } else {
        "best fitness"
    };
    svg.text(kx, ky - 8.0, label, 12.0, "start");
    if !values.is_empty() {
        svg.text(kx + 22.0, ky + 4.0, &format!("{hi:.4}"), 11.0, "start");
        svg.text(kx + 22.0, ky + kh, &format!("{lo:.4}"), 11.0, "start");
    }
    let m = report.metrics;
    svg.text(
        x0,
        24.0,
        &format!(
            "Run {}, generation {}: {} of {} cells ({:.1} %), QD-score {:.2}",
            archive.run, archive.generation, m.filled_cells, m.cells, m.coverage_pct, m.qd_score
        ),
        14.0,
        "start",
    );
    svg.finish()
}

/// A 2-D grid archive as an image, one pixel per cell, row 0 at the top (the descriptor's
/// second coordinate grows upwards, as on the maze): each filled cell in its value's colour
/// on the scale of [`archive_svg`], an empty cell transparent. `None` for a CVT or a grid of
/// another dimension. Returns `([width, height], RGBA bytes)`; what Rerun logs per generation.
pub fn archive_pixels(report: &ArchiveReport) -> Option<([u32; 2], Vec<u8>)> {
    let [bx, by] = report.grid_bins.as_deref()? else {
        return None;
    };
    let (bx, by) = (*bx, *by);
    let (lo, hi) = value_range(report);
    let mut rgba = vec![0u8; bx * by * 4];
    for (cell, value) in report.cell_values.iter().enumerate() {
        let (Some(v), Some(c)) = (value, report.centres.get(cell)) else {
            continue;
        };
        let col = ((c[0] * bx as f64).floor() as usize).min(bx - 1);
        let row = by - 1 - ((c[1] * by as f64).floor() as usize).min(by - 1);
        let [r, g, b] = value_color(scaled(*v, lo, hi));
        rgba[(row * bx + col) * 4..][..4].copy_from_slice(&[r, g, b, 255]);
    }
    Some(([u32::try_from(bx).ok()?, u32::try_from(by).ok()?], rgba))
}

/// The lowest and highest value of the filled cells (`(∞, −∞)` for none).
fn value_range(report: &ArchiveReport) -> (f64, f64) {
    report
        .cell_values
        .iter()
        .flatten()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        })
}

/// A value's place in `[lo, hi]`, 1 when the range is a point.
fn scaled(v: f64, lo: f64, hi: f64) -> f64 {
    if hi > lo { (v - lo) / (hi - lo) } else { 1.0 }
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use super::*;
    use crate::experiment::records::{Origin, Score};
    use crate::model::brain::NetworkKind;

    fn snapshot(values: Vec<Option<f64>>) -> ArchiveSnapshot {
        let bins = [2, 2];
        let centres = Arc::new(
            (0..4)
                .map(|c| vec![(c % 2) as f64 * 0.5 + 0.25, (c / 2) as f64 * 0.5 + 0.25])
                .collect(),
        );
        ArchiveSnapshot {
            run: 0,
            run_seed: 1,
            generation: 3,
            origin: Origin::default(),
            kind: NetworkKind::FeedForward,
            ids: Vec::new(),
            scores: Vec::<Score>::new(),
            report: Arc::new(ArchiveReport {
                grid_bins: Some(bins.to_vec()),
                centres,
                cell_values: values,
                ..ArchiveReport::default()
            }),
        }
    }

    #[test]
    fn each_filled_cell_is_drawn_in_its_values_colour_and_empty_ones_not_at_all() {
        let bundled = crate::experiment::bundled::maze("arena").expect("arena");
        let maze = Maze::from_json_str(bundled.json, std::path::Path::new("arena")).expect("maze");
        let svg = archive_svg(
            &snapshot(vec![Some(1.0), None, Some(3.0), Some(2.0)]),
            Descriptor::WallsAndSignal,
            &maze,
        );
        let cells = svg.matches("fill-opacity=\"0.85\"").count();
        assert_eq!(cells, 3, "three filled cells");
        for (t, v) in [(0.0, "lowest"), (0.5, "middle"), (1.0, "highest")] {
            assert!(svg.contains(&hex(value_color(t))), "the {v} value's colour");
        }
        assert!(
            svg.contains("share of steps near a wall"),
            "the axes name the descriptor"
        );
        let on_maze = archive_svg(
            &snapshot(vec![Some(1.0); 4]),
            Descriptor::FinalPosition,
            &maze,
        );
        assert!(
            on_maze.contains("clipPath"),
            "a final position is laid on the maze"
        );
    }

    #[test]
    fn the_archive_image_has_a_pixel_per_cell_with_the_second_coordinate_upwards() {
        // Cells 0, 1 are the bottom row (y = 0.25), 2, 3 the top one.
        let snap = snapshot(vec![Some(1.0), None, Some(3.0), Some(2.0)]);
        let ([w, h], rgba) = archive_pixels(&snap.report).expect("a 2-D grid");
        assert_eq!((w, h, rgba.len()), (2, 2, 16));
        let pixel = |x: usize, y: usize| &rgba[(y * 2 + x) * 4..][..4];
        let [r, g, b] = value_color(0.0);
        assert_eq!(
            pixel(0, 1),
            [r, g, b, 255],
            "cell 0, the lowest, bottom left"
        );
        assert_eq!(pixel(1, 1)[3], 0, "cell 1 is empty: transparent");
        let [r, g, b] = value_color(1.0);
        assert_eq!(pixel(0, 0), [r, g, b, 255], "cell 2, the highest, top left");
        let cvt = ArchiveReport {
            grid_bins: None,
            ..(*snap.report).clone()
        };
        assert!(archive_pixels(&cvt).is_none(), "a CVT has no image");
    }

    #[test]
    fn the_metrics_figure_has_a_line_per_run_and_nothing_without_an_archive() {
        let row = |run: usize, evaluations: u64, coverage_pct: f64| HistoryRow {
            run,
            generation: 0,
            evaluations,
            evaluations_this_generation: 0,
            children_dominating_parent: 0,
            best_f1: 0.0,
            front_size: 0,
            hypervolume: 0.0,
            front: Vec::new(),
            qd: Some(QdMetrics {
                coverage_pct,
                qd_score: coverage_pct * 2.0,
                ..QdMetrics::default()
            }),
        };
        let history = vec![
            row(0, 10, 1.0),
            row(0, 20, 5.0),
            row(1, 10, 2.0),
            row(1, 20, 3.0),
        ];
        let svg = metrics_svg(&history).expect("a figure");
        assert!(svg.contains("run 1") && svg.contains("QD-score"));
        assert!(!svg.contains("MOQD"), "no MOQD panel for MAP-Elites");
        // Two panels × two runs, and the key's two samples.
        assert_eq!(svg.matches("<polyline").count() - axis_lines(&svg), 6);
        let plain: Vec<HistoryRow> = history
            .into_iter()
            .map(|mut r| {
                r.qd = None;
                r
            })
            .collect();
        assert!(metrics_svg(&plain).is_none());
    }

    /// Polylines that belong to the axes (their frame, ticks and grid lines: black or grey).
    fn axis_lines(svg: &str) -> usize {
        svg.split("<polyline")
            .skip(1)
            .filter(|p| p.contains("stroke=\"black\"") || p.contains("stroke=\"#e6e6e6\""))
            .count()
    }
}
