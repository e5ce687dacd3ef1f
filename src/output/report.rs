//! The reproduction report: the paper's tables beside ours as Markdown, and `REPORT.md` with its figures in the results folder.

use std::fmt::Write as _;
use std::path::Path;

use crate::experiment::robustness::{PAPER_TABLE2, PAPER_TABLE3, RobustnessResults};
use crate::output::results::Summary;

/// The paper's name for a maze stem.
pub fn paper_name(stem: &str) -> &str {
    match stem {
        "arena" => "Original",
        "o-maze" => "Maze O",
        "t-maze" => "Maze T",
        "8-maze" => "Maze 8",
        "s-maze" => "Maze -S-",
        other => other,
    }
}

fn fmt_opt(v: Option<f64>, digits: usize) -> String {
    v.map_or_else(|| "–".to_owned(), |x| format!("{x:.digits$}"))
}

/// Table 3 beside the paper's: success rate and mean time per environment, within the maze's
/// time limit (the paper's budget) and within 3× it.
pub fn robustness_markdown(results: &RobustnessResults) -> String {
    let mut s = String::from(
        "| environment | success % | time s (successes) | time s (failures = limit) | success % within 3× limit | time s within 3× | trials | paper success % | paper time s |\n|---|---|---|---|---|---|---|---|---|\n",
    );
    for m in &results.per_maze {
        let paper = PAPER_TABLE3.iter().find(|(stem, _, _)| *stem == m.maze);
        let _ = writeln!(
            s,
            "| {} | {:.2} | {} | {:.2} | {:.2} | {} | {} | {} | {} |",
            paper_name(&m.maze),
            m.success_rate,
            fmt_opt(m.mean_time_secs, 2),
            m.mean_time_failures_as_limit_secs,
            m.extended_success_rate,
            fmt_opt(m.extended_mean_time_secs, 2),
            m.trials,
            fmt_opt(paper.map(|p| p.1), 2),
            fmt_opt(paper.map(|p| p.2), 3),
        );
    }
    s
}

/// Table 2 beside the paper's: the global front.
pub fn global_front_markdown(summary: &Summary) -> String {
    // Validation columns only when the front was merged on validation (every entry has one).
    let validated = !summary.global_front.is_empty()
        && summary.global_front.iter().all(|e| e.validation.is_some());
    let mut s = if validated {
        String::from(
            "| no | hidden neurons | F1 (ours, evolved) | validation success % | validation F1 | run | id | paper F1 at that size |\n|---|---|---|---|---|---|---|---|\n",
        )
    } else {
        String::from(
            "| no | hidden neurons | F1 (ours) | run | id | paper F1 at that size |\n|---|---|---|---|---|---|\n",
        )
    };
    let mut front = summary.global_front.clone();
    front.sort_by(|a, b| {
        a.hidden
            .cmp(&b.hidden)
            .then(a.fitness.total_cmp(&b.fitness))
    });
    for (k, e) in front.iter().enumerate() {
        let paper = PAPER_TABLE2.iter().find(|p| p.1 == e.hidden).map(|p| p.0);
        let validation = match e.validation {
            Some(v) if validated => format!(" {:.1} | {:.2} |", v.success_pct, v.f1),
            _ => String::new(),
        };
        let _ = writeln!(
            s,
            "| {} | {} | {:.2} |{validation} {} | {} | {} |",
            k + 1,
            e.hidden,
            e.fitness,
            e.run,
            e.id,
            fmt_opt(paper, 2)
        );
    }
    s.push_str("\nThe paper's global front (its Table 2): ");
    s.push_str(
        &PAPER_TABLE2
            .iter()
            .map(|(f, h)| format!("{h} hidden → F1 {f}"))
            .collect::<Vec<_>>()
            .join(", "),
    );
    s.push('\n');
    s
}

/// Per-run summary: evaluations and final fronts.
pub fn runs_markdown(summary: &Summary) -> String {
    let mut s = String::from(
        "| run | seed | generations | evaluations | final front (hidden: F1) |\n|---|---|---|---|---|\n",
    );
    for r in &summary.runs {
        let mut f = r.front.clone();
        f.sort_by_key(|e| e.hidden);
        let front = f
            .iter()
            .map(|e| match e.validation {
                Some(v) => format!(
                    "{}: {:.1} (validation {:.0} %)",
                    e.hidden, e.fitness, v.success_pct
                ),
                None => format!("{}: {:.1}", e.hidden, e.fitness),
            })
            .collect::<Vec<_>>()
            .join(", ");
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {front} |",
            r.run, r.seed, r.generations, r.evaluations
        );
    }
    s
}

/// Writes `REPORT.md` into the results folder, linking the figures that exist there.
///
/// # Errors
/// I/O errors.
pub fn write_report(dir: &Path, summary: &Summary, figures: &[(&str, &str)]) -> anyhow::Result<()> {
    let mut s = String::new();
    let c = &summary.config;
    let _ = writeln!(s, "# rf-homing report: {}\n", c.name);
    let _ = writeln!(s, "{}\n", c.description);
    let _ = writeln!(
        s,
        "Algorithm **{}**, {} runs × {} generations, seed {}, evolution in {:?}; {} episodes in {:.1} s wall time{}.\n",
        summary.algorithm,
        c.runs,
        c.generations,
        c.seed,
        c.evolution.mazes,
        summary.episodes,
        summary.wall_time_secs,
        if summary.interrupted {
            " (interrupted: partial results)"
        } else {
            ""
        }
    );
    if let Some(v) = &c.evolution.validation {
        let candidates = if v.hall_of_fame_every > 0 {
            format!(
                "its whole last population and its fronts of every {} generation(s)",
                v.hall_of_fame_every
            )
        } else {
            "its whole last population".to_owned()
        };
        let named = if v.with_training_mazes {
            " and in the named training mazes (a controller's success: the lower of the two)"
        } else {
            ""
        };
        let _ = writeln!(
            s,
            "Each run's final front was chosen on {} generated validation mazes ({}, never trained on){named}: {candidates} drove there, {} episode(s) per maze, and the front is the non-dominated set on (validation success, hidden neurons); the global front is merged on the same.\n",
            v.count, v.spec.kind, v.episodes_per_maze
        );
    }
    let _ = writeln!(
        s,
        "## Global Pareto front (the paper's Table 2)\n\n{}",
        global_front_markdown(summary)
    );
    let _ = writeln!(s, "## Runs\n\n{}", runs_markdown(summary));
    if !summary.robustness_summary.is_empty() {
        let r = RobustnessResults {
            trials: Vec::new(),
            per_maze: summary.robustness_summary.clone(),
            per_controller: Vec::new(),
        };
        let _ = writeln!(
            s,
            "## Robustness (the paper's Table 3)\n\n{} controllers × {} trials per environment.\n\n{}",
            summary.robustness_per_controller.len(),
            c.robustness.trials,
            robustness_markdown(&r)
        );
    }
    if !figures.is_empty() {
        let _ = writeln!(s, "## Figures\n");
        for (file, caption) in figures {
            let _ = writeln!(s, "![{caption}]({file})\n\n*{caption}*\n");
        }
    }
    crate::output::files::write_atomically(&dir.join("REPORT.md"), s.as_bytes())?;
    Ok(())
}

/// One sweep setting's line of the sweep report.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepRow {
    /// The setting, 0-based.
    pub setting: usize,
    /// Its values of the swept keys.
    pub values: Vec<(String, String)>,
    /// The hypervolume of its global front on (F1, F2).
    pub hypervolume: f64,
    /// Success per test maze, percent, in the config's order (stem, success, within 3×).
    pub success: Vec<(String, f64, f64)>,
}

/// Writes a sweep's report into `dir`: `SWEEP.md` (one row per setting: its values, the
/// hypervolume of its global front, success per test maze within the limit and within 3×
/// it), `sweep.json` with the same numbers, and a figure per swept key. Returns the report's
/// path.
///
/// # Errors
/// I/O errors, naming the file.
pub fn write_sweep_report(dir: &Path, rows: &[SweepRow]) -> anyhow::Result<std::path::PathBuf> {
    let keys: Vec<String> = rows
        .first()
        .map(|r| r.values.iter().map(|(k, _)| k.clone()).collect())
        .unwrap_or_default();
    let mazes: Vec<String> = rows
        .first()
        .map(|r| r.success.iter().map(|(m, _, _)| m.clone()).collect())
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
        let _ = write!(s, " {} success % (3×) |", paper_name(m));
    }
    s.push('\n');
    s.push_str(&"|---".repeat(2 + keys.len() + mazes.len()));
    s.push_str("|\n");
    for r in rows {
        let _ = write!(s, "| {} |", r.setting);
        for (_, v) in &r.values {
            let _ = write!(s, " {v} |");
        }
        let _ = write!(s, " {:.1} |", r.hypervolume);
        for (_, ok, late) in &r.success {
            let _ = write!(s, " {ok:.1} ({late:.1}) |");
        }
        s.push('\n');
    }
    let figures = crate::output::figures::write_sweep(dir, rows)?;
    s.push('\n');
    for (file, caption) in &figures {
        let _ = writeln!(s, "![{caption}]({file})\n\n*{caption}*\n");
    }
    let json: Vec<serde_json::Value> = rows
        .iter()
        .map(|r| {
            serde_json::json!({
                "setting": r.setting,
                "values": r.values.iter().map(|(k, v)| (k.clone(), serde_json::Value::String(v.clone()))).collect::<serde_json::Map<_, _>>(),
                "hypervolume": r.hypervolume,
                "success_rate": r.success.iter().map(|(m, ok, _)| (m.clone(), serde_json::json!(ok))).collect::<serde_json::Map<_, _>>(),
                "extended_success_rate": r.success.iter().map(|(m, _, late)| (m.clone(), serde_json::json!(late))).collect::<serde_json::Map<_, _>>(),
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
