//! The robustness table: success within the maze's limit and within three times it, mean times and trials per maze (beside the paper's Table 3 when asked) — one widget for the evolution tab and the evaluate tab.

use crate::experiment::paper;
use crate::experiment::paper::display_name as paper_name;
use crate::experiment::robustness::MazeSummary;
use crate::frontend::gui::view::ExperimentView;

use super::heading_ui;

pub(super) fn robustness_ui(ui: &mut egui::Ui, view: &ExperimentView) {
    // Beside the paper's Table 3 until results show that none of their mazes is the paper's.
    let beside_paper = view
        .robustness
        .as_deref()
        .is_none_or(crate::output::report::beside_table3);
    heading_ui(ui, paper::robustness_title(beside_paper));
    let Some(r) = &view.robustness else {
        if view
            .all_fronts()
            .iter()
            .any(|c| c.network.kind().is_kheperax())
        {
            ui.add(
                egui::Label::new(
                    "Kheperax's policies take no robustness test: Kheperax's robot hears no \
                     emitter to home in on. Click a cell of the archive to replay one.",
                )
                .wrap(),
            );
            return;
        }
        ui.add(
            egui::Label::new(
                "After the last run, the front controllers are tested in each test maze \
                 (every run's front, or the global front alone: Beyond the paper, tested \
                 controllers).",
            )
            .wrap(),
        );
        return;
    };
    egui::ScrollArea::both()
        .id_salt("robustness-scroll")
        .auto_shrink(false)
        .show(ui, |ui| {
            robustness_table_ui(ui, "robustness", &r.per_maze, beside_paper);
        });
}

/// The trials column's header and what it counts.
const TRIALS_HEADER: (&str, &str) = (
    "trials",
    "every front controller's trials in this maze, together (controllers × trials each)",
);

/// The header of a robustness table's second budget, and its hover text.
const EXTENDED_HEADER: (&str, &str) = (
    "within 3× %",
    "Success within three times the maze's time limit, from the same trials run on: \
     slow-but-right controllers show here. The limit that counts stays the maze's own.",
);

/// A per-maze robustness table: success within the limit and within 3× the limit, the mean
/// time of the successes, and (with `paper`) the paper's Table 3 beside it.
pub fn robustness_table_ui(ui: &mut egui::Ui, id: &str, per_maze: &[MazeSummary], paper: bool) {
    let mut headers = vec![
        "maze",
        "success %",
        EXTENDED_HEADER.0,
        "mean time s",
        TRIALS_HEADER.0,
    ];
    if paper {
        headers.extend(["paper %", "paper s"]);
    }
    egui::Grid::new(id)
        .striped(true)
        .num_columns(headers.len())
        .show(ui, |ui| {
            for h in &headers {
                let r = ui.strong(*h);
                if *h == EXTENDED_HEADER.0 {
                    r.on_hover_text(EXTENDED_HEADER.1);
                } else if *h == TRIALS_HEADER.0 {
                    r.on_hover_text(TRIALS_HEADER.1);
                }
            }
            ui.end_row();
            for m in per_maze {
                ui.label(paper_name(&m.maze));
                // A maze whose trials never ran (an evaluation stopped early) has no rate.
                let rate = |v: f64| {
                    if m.trials == 0 {
                        "–".to_owned()
                    } else {
                        format!("{v:.1}")
                    }
                };
                ui.label(rate(m.success_rate));
                ui.label(rate(m.extended_success_rate))
                    .on_hover_text(format!("within {:.0} s", m.extended_limit_secs));
                ui.label(m.mean_time_secs.map_or("–".into(), |t| format!("{t:.1}")));
                ui.label(m.trials.to_string());
                if paper {
                    let row = paper::environment(&m.maze);
                    ui.label(row.map_or("–".into(), |p| format!("{:.2}", p.success_pct)));
                    ui.label(row.map_or("–".into(), |p| format!("{:.2}", p.mean_time_secs)));
                }
                ui.end_row();
            }
        });
}
