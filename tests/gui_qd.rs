//! The quality-diversity workbench driven through egui_kittest (issue 26, 27): the archive of MAP-Elites and MOME on Kheperax's task drawn live over the maze under a colour key, a cell hovered for its elites and clicked to select and replay its best in the Replay tab, the QD metrics plotted over evaluations, the QD settings bounded as validation bounds them, and the export of a selected controller to C and ONNX (a Kheperax policy refused with the library's reason).

#![allow(clippy::expect_used, clippy::unwrap_used)] // a panic is how a test reports failure

use std::time::Duration;

use egui::{Pos2, Vec2};
use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT, Queryable};
use rf_homing::experiment::archive::ArchiveSnapshot;
use rf_homing::experiment::config::Overrides;
use rf_homing::frontend::gui::WorkbenchApp;
use rf_homing::frontend::gui::command::{Command, EvolutionCommand};
use rf_homing::frontend::gui::panels::archive::{ArchiveDrawn, cell_elites, elite_text};
use rf_homing::frontend::gui::panels::evolution::{EXPORT_C_LABEL, EXPORT_ONNX_LABEL};
use rf_homing::frontend::gui::settings::Tab;
use rf_homing::output::export::{ExportError, ExportFormat};
use rf_homing::session::Launch;

mod common;
use common::gui::click;
use common::repo;

fn launch(config: &str, generations: Option<usize>) -> Launch {
    Launch {
        config: Some(repo(config)),
        overrides: Overrides {
            generations,
            ..Overrides::default()
        },
        ..Launch::default()
    }
}

fn harness(launch: Launch) -> Harness<'static, WorkbenchApp> {
    harness_sized(launch, Vec2::new(1280.0, 800.0))
}

fn harness_sized(launch: Launch, size: Vec2) -> Harness<'static, WorkbenchApp> {
    common::gui::app_harness(launch, size)
}

/// Steps the UI until `done` holds, for at most 300 s.
fn run_until(
    h: &mut Harness<'static, WorkbenchApp>,
    what: &str,
    done: impl Fn(&WorkbenchApp) -> bool,
) {
    common::gui::run_until_within(h, what, Duration::from_secs(300), done);
}

use common::gui::save_screenshot;

/// Whether some widget's label contains `s` (a tooltip shows twice in the tree).
fn shows(h: &Harness<'static, WorkbenchApp>, s: &str) -> bool {
    h.query_all_by_label_contains(s).next().is_some()
}

/// Runs the experiment of the harness to its end.
fn evolve(h: &mut Harness<'static, WorkbenchApp>) {
    h.get_by_label("Start").click();
    run_until(h, "the end of the experiment", |app| {
        app.evolution.status.starts_with("Finished")
    });
    h.step();
}

fn drawn(h: &Harness<'static, WorkbenchApp>) -> ArchiveDrawn {
    h.state()
        .evolution_drawn
        .and_then(|d| d.archive)
        .expect("the archive view was drawn")
}

fn archive(h: &Harness<'static, WorkbenchApp>) -> std::sync::Arc<ArchiveSnapshot> {
    h.state()
        .evolution
        .view
        .archive_of(0)
        .expect("run 0 keeps an archive")
        .clone()
}

/// The screen point of an elite: where its descriptor lies (over the maze, through its
/// arena), and the cell it is in.
fn elite_point(h: &Harness<'static, WorkbenchApp>, k: usize) -> (Pos2, usize) {
    let a = archive(h);
    let d = &a.report.descriptors[k];
    (drawn(h).to_screen([d[0], d[1]]), a.report.member_cells[k])
}

/// An elite away from the picture's edges (so that a pointer on it is inside the view): of
/// those, the one that ended farthest up and right (far from Kheperax's start, low left).
fn inner_elite(a: &ArchiveSnapshot) -> usize {
    (0..a.len())
        .filter(|&k| {
            let d = &a.report.descriptors[k];
            (0.15..0.85).contains(&d[0]) && (0.15..0.85).contains(&d[1])
        })
        .max_by(|&i, &j| {
            let far = |k: usize| a.report.descriptors[k][0] + a.report.descriptors[k][1];
            far(i).total_cmp(&far(j))
        })
        .expect("an elite inside the arena")
}

/// A click at `p`, the pointer staying there.
fn click_at(h: &mut Harness<'static, WorkbenchApp>, p: Pos2) {
    h.hover_at(p);
    h.step();
    h.drag_at(p);
    h.step();
    h.event(egui::Event::PointerButton {
        pos: p,
        button: egui::PointerButton::Primary,
        pressed: false,
        modifiers: egui::Modifiers::NONE,
    });
    h.run_steps(3);
}

/// Hovers a cell, checks its tooltip lists its elites, clicks it and checks the best of them
/// is selected and replayed: a Kheperax policy in Kheperax's robot, ending in that cell.
fn hover_click_replay(h: &mut Harness<'static, WorkbenchApp>, replay_screenshot: Option<&str>) {
    let a = archive(h);
    let k = inner_elite(&a);
    let (p, cell) = elite_point(h, k);
    h.hover_at(p);
    // egui waits a moment before it shows a tooltip.
    h.run_steps(60);
    let elites = cell_elites(&a, cell);
    assert!(!elites.is_empty());
    assert!(
        shows(h, &format!("cell {cell}: ")),
        "hovering cell {cell} names it"
    );
    if replay_screenshot.is_some() {
        save_screenshot(h, "archive-hover-kheperax");
    }
    for &e in &elites {
        let text = elite_text(&a, e);
        assert!(shows(h, &text), "the tooltip lists {text}");
    }
    click_at(h, p);
    let best = a.ids[elites[0]];
    let selected = h.state().evolution.selected.clone().expect("selected");
    assert_eq!((selected.key.run, selected.key.id), (0, best));
    assert!(selected.network.kind().is_kheperax());
    let replay = h.state().replay.shown.as_ref().expect("a replay started");
    let trace = replay
        .kheperax
        .as_ref()
        .expect("replayed as Kheperax's robot");
    assert_eq!(trace.steps.len(), 250, "Kheperax's 250-step episode");
    // Replayed, the elite ends where evolution saw it end: in the cell clicked.
    let end = replay.final_pose;
    let size = [replay.maze.arena.width_m, replay.maze.arena.height_m];
    let d = [end.x_m / size[0], end.y_m / size[1]];
    let t = rf_homing::frontend::gui::archive::tessellation_of(&a);
    assert_eq!(
        rf_homing::frontend::gui::archive::cell_at(&t, a.report.cell_values.len(), d),
        Some(cell),
        "the replay ends at {d:?}, in the cell clicked"
    );
    // The clicked cell stays listed under the picture, each elite a button.
    assert!(shows(h, &format!("cell {cell}:")));
    h.state_mut().settings.tab = Tab::Replay;
    for _ in 0..10 {
        h.step();
    }
    let cursor = h.state().replay.shown.as_ref().map_or(0, |r| r.cursor);
    assert!(cursor > 0, "the replay advances in the Replay tab");
    assert!(
        drawn_shapes(h)
            .iter()
            .any(|s| matches!(s, egui::Shape::Circle(c)
            if c.fill == rf_homing::frontend::gui::canvas::palette::ROBOT)),
        "Kheperax's robot is drawn where it is"
    );
    if let Some(name) = replay_screenshot {
        if let Some(r) = h.state_mut().replay.shown.as_mut() {
            r.playing = false;
            r.cursor = 150;
        }
        h.run_steps(2);
        save_screenshot(h, name);
    }
    h.state_mut().settings.tab = Tab::Evolution;
    h.run_steps(2);
}

#[test]
fn map_elites_on_kheperax_draws_its_archive_over_the_maze_and_a_clicked_cell_replays() {
    let mut h = harness(launch("tests/data/tiny-kheperax-me.toml", None));
    h.get_by_label("Start").click();
    // Live: the archive is drawn while the experiment evolves, generation after generation.
    run_until(&mut h, "the first archive", |app| {
        app.evolution.view.archive_of(0).is_some()
    });
    h.run_steps(2);
    let first = archive(&h).generation;
    let live = drawn(&h);
    assert!(
        live.maze.is_some(),
        "a positional descriptor lies on the maze"
    );
    assert!(!live.projected);
    run_until(&mut h, "the end of the experiment", |app| {
        app.evolution.status.starts_with("Finished")
    });
    h.run_steps(2);
    let a = archive(&h);
    assert!(a.generation > first, "the archive grows while it is shown");
    assert_eq!(a.report.grid_bins.as_deref(), Some(&[20, 20][..]));
    let m = a.metrics();
    assert!(m.coverage_pct > 0.0 && m.moqd_score.is_none());
    // The colour key says what colours the cells, from the lowest value to the highest.
    assert!(drew(&h, "best fitness:"), "the colour key");
    assert!(
        drew(&h, "Kheperax fitness (maximised)"),
        "the Pareto plot names Kheperax's fitness"
    );
    // Coverage and QD-score over evaluations.
    for title in ["coverage %", "QD-score", "best fitness", "evaluations"] {
        assert!(
            drawn_texts(&h).iter().any(|t| t == title),
            "the axis title {title:?}: {:?}",
            drawn_texts(&h)
        );
    }
    let layer = h.state().archive_panel.layer.rasterised;
    h.run_steps(5);
    assert_eq!(
        h.state().archive_panel.layer.rasterised,
        layer,
        "the picture is made again only for another archive"
    );
    save_screenshot(&mut h, "archive-map-elites-kheperax");
    hover_click_replay(&mut h, Some("replay-kheperax"));
    // A Kheperax policy is not exported: the buttons are off, the library's reason stands
    // under them, and nothing is written.
    let dir = std::env::temp_dir().join(format!("rf-homing-gui-qd-export-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    h.state_mut().settings.export_path = dir.display().to_string();
    h.state_mut().settings.lower_view = rf_homing::frontend::gui::settings::LowerView::Controllers;
    h.run_steps(2);
    let reason = ExportError::KheperaxPolicy.to_string();
    for label in [EXPORT_C_LABEL, EXPORT_ONNX_LABEL] {
        assert!(
            h.get_by_label(label).accesskit_node().is_disabled(),
            "{label} is off for a Kheperax policy"
        );
    }
    assert!(shows(&h, &reason), "the reason beside the buttons");
    h.get_by_label(EXPORT_C_LABEL).click();
    h.run_steps(2);
    assert!(!dir.exists(), "nothing written");
    // Sent anyway (a stale click), the export fails beside the buttons, not in the general
    // error area.
    h.state_mut()
        .push(Command::Evolution(EvolutionCommand::Export {
            format: ExportFormat::C,
            overwrite: false,
        }));
    h.run_steps(2);
    assert_eq!(h.state().error, None);
    let note = h.state().evolution.export_note.clone().expect("a note");
    assert!(note.failed && note.text.contains(&reason), "{note:?}");
    assert!(!dir.exists(), "nothing written");
    save_screenshot(&mut h, "archive-export-refused");
}

/// Every shape the last frame drew.
fn drawn_shapes(h: &Harness<'static, WorkbenchApp>) -> Vec<egui::Shape> {
    fn flatten(shape: &egui::Shape, out: &mut Vec<egui::Shape>) {
        match shape {
            egui::Shape::Vec(shapes) => shapes.iter().for_each(|s| flatten(s, out)),
            s => out.push(s.clone()),
        }
    }
    let mut out = Vec::new();
    for c in &h.output().shapes {
        flatten(&c.shape, &mut out);
    }
    out
}

/// Every text the last frame drew (a painter's, a plot's axis titles and a widget's alike).
fn drawn_texts(h: &Harness<'static, WorkbenchApp>) -> Vec<String> {
    drawn_shapes(h)
        .into_iter()
        .filter_map(|s| match s {
            egui::Shape::Text(t) => Some(t.galley.text().to_owned()),
            _ => None,
        })
        .collect()
}

/// Whether the last frame drew a text that contains `s`.
fn drew(h: &Harness<'static, WorkbenchApp>, s: &str) -> bool {
    drawn_texts(h).iter().any(|t| t.contains(s))
}

#[test]
fn mome_on_kheperax_colours_its_cells_by_their_fronts_hypervolume() {
    let mut h = harness(launch("tests/data/tiny-kheperax-mome.toml", None));
    evolve(&mut h);
    let a = archive(&h);
    let m = a.metrics();
    assert!(m.moqd_score.is_some(), "MOME reports its MOQD-score");
    assert!(
        (0..a.report.cell_values.len()).any(|c| a.in_cell(c).len() > 1),
        "some cell keeps a front of more than one elite"
    );
    assert!(drew(&h, "front hypervolume:"), "the colour key");
    assert!(
        drawn_texts(&h).iter().any(|t| t == "MOQD-score"),
        "the MOQD-score plot"
    );
    save_screenshot(&mut h, "archive-mome-kheperax");
    hover_click_replay(&mut h, None);
}

#[test]
fn a_selected_homing_controller_exports_to_c_and_onnx_and_asks_before_overwriting() {
    let mut h = harness(launch("tests/data/tiny.toml", Some(2)));
    evolve(&mut h);
    let dir = std::env::temp_dir().join(format!("rf-homing-gui-export-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    h.state_mut().settings.export_path = dir.display().to_string();
    h.state_mut().settings.lower_view = rf_homing::frontend::gui::settings::LowerView::Controllers;
    h.run_steps(2);
    h.get_all_by_label_contains("run 0 · id")
        .next()
        .expect("a front controller")
        .click();
    h.run_steps(2);
    let key = h.state().evolution.selected.as_ref().expect("selected").key;
    let stem = format!("run{}_id{}", key.run, key.id);
    h.get_by_label(EXPORT_C_LABEL).click();
    h.run_steps(2);
    assert!(h.state().error.is_none(), "{:?}", h.state().error);
    for ext in ["c", "h"] {
        assert!(dir.join(format!("{stem}.{ext}")).is_file(), "{stem}.{ext}");
    }
    h.get_by_label(EXPORT_ONNX_LABEL).click();
    h.run_steps(2);
    assert!(dir.join(format!("{stem}.onnx")).is_file());
    assert!(
        shows(&h, &format!("{stem}.onnx")),
        "the note says what was written"
    );
    // Again: the files are there, so it asks first.
    let before = std::fs::metadata(dir.join(format!("{stem}.c")))
        .unwrap()
        .modified()
        .unwrap();
    h.get_by_label(EXPORT_C_LABEL).click();
    h.run_steps(4);
    assert!(
        shows(&h, "already exist"),
        "asks before overwriting: {:?} {:?} {}",
        h.state().confirmation.as_ref().map(|c| c.question.clone()),
        h.state().error,
        h.state().evolution.status
    );
    let after = std::fs::metadata(dir.join(format!("{stem}.c")))
        .unwrap()
        .modified()
        .unwrap();
    assert_eq!(before, after, "not written over unasked");
    click(&mut h, "Overwrite", 2);
    assert!(h.state().error.is_none(), "{:?}", h.state().error);
    let _ = std::fs::remove_dir_all(&dir);
}

/// The numeric bounds a field labelled `label` takes.
fn field_bounds(h: &Harness<'static, WorkbenchApp>, label: &str) -> (Option<f64>, Option<f64>) {
    let node = h.get_by_label(label);
    let n = node.accesskit_node();
    (n.min_numeric_value(), n.max_numeric_value())
}

/// Types `text` into the numeric field labelled `label` and ends the edit with Enter.
fn type_into(h: &mut Harness<'static, WorkbenchApp>, label: &str, text: &str) {
    click(h, label, 2);
    h.event(egui::Event::Text(text.to_owned()));
    h.step();
    h.key_press(egui::Key::Enter);
    h.run_steps(2);
}

#[test]
fn the_qd_settings_are_bounded_as_validation_bounds_them() {
    use rf_homing::frontend::gui::panels::settings::qd::most_bins;
    use rf_homing::model::evo::qd::bounds;
    let mut h = harness(launch("tests/data/tiny-kheperax-mome.toml", None));
    h.run_steps(2);
    let count =
        |r: &std::ops::RangeInclusive<usize>| (Some(*r.start() as f64), Some(*r.end() as f64));
    for (label, want) in [
        ("batch", count(&bounds::BATCH_SIZE)),
        ("initial population", count(&bounds::INITIAL_POPULATION)),
        ("bins x", count(&(1..=most_bins(2)))),
        ("bins y", count(&(1..=most_bins(2)))),
        ("max front", count(&bounds::MAX_FRONT)),
        (
            "iso σ",
            (Some(*bounds::SIGMA.start()), Some(*bounds::SIGMA.end())),
        ),
        (
            "line σ",
            (Some(*bounds::SIGMA.start()), Some(*bounds::SIGMA.end())),
        ),
        (
            "episode steps",
            count(&rf_homing::experiment::config::task_bounds::KHEPERAX_EPISODE_STEPS),
        ),
    ] {
        assert_eq!(field_bounds(&h, label), want, "{label}");
    }
    // Out of range: set to the bound, and said so; the config then validates.
    type_into(&mut h, "batch", "0");
    assert_eq!(h.state().settings.config.mome.batch_size, 1);
    let note = h.state().field_note.clone().expect("a note");
    assert!(
        note.starts_with("batch: 0 is below the least allowed, 1"),
        "{note}"
    );
    type_into(&mut h, "bins x", "100000");
    let most = most_bins(2);
    let rf_homing::model::evo::qd::TessellationSpec::Grid { bins } =
        &h.state().settings.config.mome.archive
    else {
        panic!("a grid");
    };
    assert_eq!(bins, &vec![most, 20]);
    let problems = h.state().settings.config.problems();
    assert!(problems.is_empty(), "{problems:?}");
}

#[test]
fn kheperax_mazes_open_in_the_editor_and_the_evaluate_tab_offers_them() {
    let mut h = harness(Launch::default());
    h.state_mut().settings.tab = Tab::Editor;
    h.state_mut().editor.path = repo("mazes/kheperax/standard.json").display().to_string();
    h.step();
    click(&mut h, "Open", 3);
    assert!(
        h.state().editor.error.is_none(),
        "{:?}",
        h.state().editor.error
    );
    let maze = &h.state().editor.maze;
    assert!(
        !maze.walls.is_empty() || !maze.obstacles.is_empty(),
        "its walls"
    );
    assert!(
        h.state().editor.status.starts_with("Opened"),
        "{}",
        h.state().editor.status
    );
    h.state_mut().settings.tab = Tab::Evaluate;
    h.run_steps(2);
    for name in [
        "standard",
        "pointmaze",
        "snake",
        "quad-standard",
        "quad-pointmaze",
        "quad-snake",
    ] {
        assert!(shows(&h, name), "the Evaluate tab offers Kheperax's {name}");
    }
    click(&mut h, "snake", 2);
    assert!(
        h.state()
            .settings
            .eval_mazes
            .iter()
            .any(|m| m == "kheperax-snake"),
        "{:?}",
        h.state().settings.eval_mazes
    );
}

#[test]
fn the_archive_view_holds_from_800x600_to_2560x1440() {
    for (name, size) in [
        ("800x600", Vec2::new(800.0, 600.0)),
        ("2560x1440", Vec2::new(2560.0, 1440.0)),
    ] {
        let mut h = harness_sized(launch("tests/data/tiny-kheperax-me.toml", Some(2)), size);
        evolve(&mut h);
        let d = drawn(&h);
        let layout = h.state().evolution_drawn.expect("drawn").layout;
        assert!(
            layout.maze.expand(1.0).contains_rect(d.plane_rect),
            "{name}: the archive {:?} inside its place {:?}",
            d.plane_rect,
            layout.maze
        );
        assert!(d.plane_rect.width() >= 100.0, "{name}: {:?}", d.plane_rect);
        assert!(drew(&h, "best fitness:"), "{name}: the colour key");
        save_screenshot(&mut h, &format!("archive-{name}"));
    }
}

#[test]
fn a_homing_archive_of_shares_lies_on_its_own_plane_and_a_clicked_cell_replays_in_the_homing_robot()
{
    let mut h = harness(launch("tests/data/tiny-homing-me.toml", None));
    evolve(&mut h);
    let d = drawn(&h);
    assert!(d.maze.is_none(), "shares are not a position in the maze");
    assert!(!d.projected);
    assert!(drew(&h, "best F1:"), "the colour key");
    assert!(
        drew(&h, "share of steps near a wall"),
        "the x axis is named"
    );
    let a = archive(&h);
    assert!(a.report.grid_bins.is_none(), "a CVT");
    // A cell of the CVT under an elite's mark: hover lists it, click selects the best.
    // (Shares often lie on the square's edge: the point is nudged a pixel inwards.)
    let k = 0;
    let (p, cell) = elite_point(&h, k);
    let p = p + (d.plane_rect.center() - p).normalized();
    h.hover_at(p);
    h.run_steps(60);
    assert!(
        shows(&h, "click to select and replay the best"),
        "hovering lists the cell"
    );
    click_at(&mut h, p);
    let selected = h.state().evolution.selected.clone().expect("selected");
    let under = rf_homing::frontend::gui::archive::cell_at(
        &rf_homing::frontend::gui::archive::tessellation_of(&a),
        a.report.cell_values.len(),
        d.to_plane(p),
    )
    .expect("a cell under the pointer");
    assert_eq!(under, cell, "the pointer is over the elite's cell");
    assert_eq!(selected.key.id, a.ids[cell_elites(&a, cell)[0]]);
    let replay = h.state().replay.shown.as_ref().expect("a replay");
    assert!(replay.kheperax.is_none() && !replay.records.is_empty());
    save_screenshot(&mut h, "archive-homing-walls-and-signal");
}
