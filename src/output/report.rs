//! The reproduction report: the paper's tables beside ours as Markdown (another task's own tables, a quality-diversity run's archive metrics), and `REPORT.md` with its figures in the results folder.

use std::fmt::Write as _;
use std::path::Path;

use crate::experiment::config::{MazeFamilies, TaskSettings};
use crate::experiment::paper::{self, display_name as paper_name};
use crate::experiment::robustness::RobustnessResults;
use crate::model::evo::archive::QdMetrics;
use crate::output::summary::{FrontEntry, Summary};

/// `one` for a count of 1, `many` for any other: "1 maze", "2 mazes".
pub fn plural<'a>(n: usize, one: &'a str, many: &'a str) -> &'a str {
    if n == 1 { one } else { many }
}

fn fmt_opt(v: Option<f64>, digits: usize) -> String {
    v.map_or_else(|| "–".to_owned(), |x| format!("{x:.digits$}"))
}

/// The robustness table: success rate and mean time per environment, within the maze's time
/// limit (the paper's budget) and within 3× it, beside the paper's Table 3 when one of the
/// mazes is the paper's.
pub fn robustness_markdown(results: &RobustnessResults) -> String {
    let beside = beside_table3(results);
    let mut s = String::from(
        "| environment | success % | time s (successes) | time s (failures = limit) | success % within 3× limit | time s within 3× | trials |",
    );
    s.push_str(if beside {
        " paper success % | paper time s |\n|---|---|---|---|---|---|---|---|---|\n"
    } else {
        "\n|---|---|---|---|---|---|---|\n"
    });
    for m in &results.per_maze {
        let _ = write!(
            s,
            "| {} | {:.2} | {} | {:.2} | {:.2} | {} | {} |",
            paper_name(&m.maze),
            m.success_rate,
            fmt_opt(m.mean_time_secs, 2),
            m.mean_time_failures_as_limit_secs,
            m.extended_success_rate,
            fmt_opt(m.extended_mean_time_secs, 2),
            m.trials,
        );
        if beside {
            let paper = paper::environment(&m.maze);
            let _ = write!(
                s,
                " {} | {} |",
                fmt_opt(paper.map(|p| p.success_pct), 2),
                fmt_opt(paper.map(|p| p.mean_time_secs), 3),
            );
        }
        s.push('\n');
    }
    s
}

/// The robustness section's title over these results' mazes ([`paper::robustness_title`]).
pub fn robustness_title(results: &RobustnessResults) -> &'static str {
    paper::robustness_title(beside_table3(results))
}

/// Whether one of these results' mazes is the paper's, so that they sit beside its Table 3.
pub fn beside_table3(results: &RobustnessResults) -> bool {
    paper::beside_table3(results.per_maze.iter().map(|m| m.maze.as_str()))
}

/// Whether a summary's experiment is on the paper's homing task (so its tables sit beside the
/// paper's).
fn is_paper_task(summary: &Summary) -> bool {
    matches!(summary.config.task, TaskSettings::Homing)
}

/// The global front by increasing size (hidden neurons), equal sizes by F1 (the higher
/// first if `higher_f1_first`).
fn front_by_size(summary: &Summary, higher_f1_first: bool) -> Vec<FrontEntry> {
    let mut front = summary.global_front.clone();
    front.sort_by(|a, b| {
        let by_f1 = a.score.f1.total_cmp(&b.score.f1);
        let by_f1 = if higher_f1_first {
            by_f1.reverse()
        } else {
            by_f1
        };
        a.score
            .hidden_neurons
            .cmp(&b.score.hidden_neurons)
            .then(by_f1)
    });
    front
}

/// The global front of a task other than the paper's: fitness (to the digits its scale needs)
/// and hidden neurons, with no paper to compare.
fn other_front_markdown(summary: &Summary) -> String {
    let mut s =
        String::from("| no | fitness | hidden neurons | run | id |\n|---|---|---|---|---|\n");
    for (k, e) in front_by_size(summary, true).iter().enumerate() {
        let _ = writeln!(
            s,
            "| {} | {:.5} | {} | {} | {} |",
            k + 1,
            e.score.f1,
            e.score.hidden_neurons,
            e.controller.run,
            e.controller.id
        );
    }
    s
}

/// The global front: Table 2 beside the paper's for the paper's task, else the task's own.
pub fn global_front_markdown(summary: &Summary) -> String {
    if !is_paper_task(summary) {
        return other_front_markdown(summary);
    }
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
    for (k, e) in front_by_size(summary, false).iter().enumerate() {
        let paper = paper::front_f1(e.score.hidden_neurons);
        let validation = match e.validation {
            Some(v) if validated => format!(" {:.1} | {:.2} |", v.success_pct, v.f1),
            _ => String::new(),
        };
        let _ = writeln!(
            s,
            "| {} | {} | {:.2} |{validation} {} | {} | {} |",
            k + 1,
            e.score.hidden_neurons,
            e.score.f1,
            e.controller.run,
            e.controller.id,
            fmt_opt(paper, 2)
        );
    }
    s.push_str("\nThe paper's global front (its Table 2): ");
    s.push_str(
        &paper::GLOBAL_FRONT
            .iter()
            .map(|p| format!("{} hidden → F1 {}", p.hidden_neurons, p.f1))
            .collect::<Vec<_>>()
            .join(", "),
    );
    s.push('\n');
    s
}

/// Per-run summary: evaluations and final fronts.
pub fn runs_markdown(summary: &Summary) -> String {
    let (digits, fitness) = if is_paper_task(summary) {
        (1, "F1")
    } else {
        (5, "fitness")
    };
    let mut s = format!(
        "| run | seed | generations | evaluations | final front (hidden: {fitness}) |\n|---|---|---|---|---|\n",
    );
    for r in &summary.runs {
        let mut f = r.front.clone();
        f.sort_by_key(|e| e.score.hidden_neurons);
        let front = f
            .iter()
            .map(|e| match e.validation {
                Some(v) => format!(
                    "{}: {:.1} (validation {:.0} %)",
                    e.score.hidden_neurons, e.score.f1, v.success_pct
                ),
                None => format!("{}: {:.digits$}", e.score.hidden_neurons, e.score.f1),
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

/// A quality-diversity experiment's archives: each run's final metrics, and their mean.
pub fn qd_markdown(summary: &Summary) -> String {
    let moqd = summary
        .runs
        .iter()
        .any(|r| r.qd.is_some_and(|m| m.moqd_score.is_some()));
    let mut s =
        String::from("| run | evaluations | filled cells | coverage % | QD-score | max fitness |");
    s.push_str(if moqd {
        " MOQD-score | global hypervolume |\n|---|---|---|---|---|---|---|---|\n"
    } else {
        "\n|---|---|---|---|---|---|\n"
    });
    let row = |s: &mut String, name: &str, m: &QdMetrics| {
        let _ = write!(
            s,
            "| {name} | {} | {} of {} | {:.2} | {:.2} | {:.5} |",
            m.evaluations, m.filled_cells, m.cells, m.coverage_pct, m.qd_score, m.max_fitness
        );
        if moqd {
            let _ = write!(
                s,
                " {} | {} |",
                fmt_opt(m.moqd_score, 4),
                fmt_opt(m.global_hypervolume, 4)
            );
        }
        s.push('\n');
    };
    for r in &summary.runs {
        if let Some(m) = &r.qd {
            row(&mut s, &r.run.to_string(), m);
        }
    }
    if let Some(m) = &summary.qd
        && summary.runs.len() > 1
    {
        row(&mut s, "mean", m);
    }
    if let Some(m) = summary.runs.iter().find_map(|r| r.qd) {
        let _ = writeln!(
            s,
            "\nThe QD-score adds {} to each filled cell's best fitness (so that it grows with coverage whatever the fitness' sign){}.",
            m.qd_offset,
            if moqd {
                "; the MOQD-score sums the cells' front hypervolumes"
            } else {
                ""
            }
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
        // With families, each named after the first spec's (`evolution.validation.families`).
        let kinds = std::iter::once(if v.families.is_empty() {
            v.spec.kind.to_string()
        } else {
            format!("{} × {}", v.count, v.spec.kind)
        })
        .chain(v.families.iter().map(ToString::to_string))
        .collect::<Vec<_>>()
        .join("; ");
        let _ = writeln!(
            s,
            "Each run's final front was chosen on {} generated validation mazes ({kinds}, never trained on){named}: {candidates} drove there, {} episode(s) per maze, and the front is the non-dominated set on (validation success, hidden neurons); the global front is merged on the same.\n",
            v.total_count(),
            v.episodes_per_maze
        );
    }
    let _ = writeln!(
        s,
        "## {}\n\n{}",
        if is_paper_task(summary) {
            "Global Pareto front (the paper's Table 2)"
        } else {
            "Global front"
        },
        global_front_markdown(summary)
    );
    let _ = writeln!(s, "## Runs\n\n{}", runs_markdown(summary));
    if summary.runs.iter().any(|r| r.qd.is_some()) {
        let _ = writeln!(
            s,
            "## Quality-diversity archive\n\nEach run's archive after its last generation ({} descriptor).\n\n{}",
            summary.config.descriptor().name(),
            qd_markdown(summary)
        );
    }
    if !summary.robustness_summary.is_empty() {
        let r = RobustnessResults {
            trials: Vec::new(),
            per_maze: summary.robustness_summary.clone(),
            per_controller: Vec::new(),
        };
        let _ = writeln!(
            s,
            "## {}\n\n{} controllers × {} trials per environment.\n\n{}",
            robustness_title(&r),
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::robustness::MazeSummary;

    fn results(stems: &[&str]) -> RobustnessResults {
        let per_maze = stems
            .iter()
            .map(|s| MazeSummary {
                maze: (*s).to_owned(),
                success_rate: 50.0,
                mean_time_secs: Some(20.0),
                mean_time_failures_as_limit_secs: 40.0,
                trials: 6,
                extended_limit_secs: 180.0,
                extended_success_rate: 100.0,
                extended_mean_time_secs: Some(70.0),
            })
            .collect();
        RobustnessResults {
            per_maze,
            ..RobustnessResults::default()
        }
    }

    #[test]
    fn a_robustness_table_sits_beside_table_3_only_when_one_of_its_mazes_is_the_papers() {
        let columns = |md: &str| md.lines().next().map_or(0, |l| l.matches('|').count() - 1);
        let held_out = results(&["mixed-0", "mixed-1"]);
        let md = robustness_markdown(&held_out);
        assert_eq!(robustness_title(&held_out), "Robustness");
        assert!(!md.contains("paper"), "{md}");
        assert!(md.lines().all(|l| l.matches('|').count() == 8), "{md}");
        assert_eq!(columns(&md), 7);
        let with_paper = results(&["mixed-0", "o-maze"]);
        let md = robustness_markdown(&with_paper);
        assert_eq!(
            robustness_title(&with_paper),
            "Robustness (the paper's Table 3)"
        );
        assert!(md.lines().all(|l| l.matches('|').count() == 10), "{md}");
        let o = paper::environment("o-maze").expect("the paper's O-maze");
        let row = format!(
            "| Maze O | 50.00 | 20.00 | 40.00 | 100.00 | 70.00 | 6 | {:.2} |",
            o.success_pct
        );
        assert!(md.contains(&row), "{md}");
    }
}
