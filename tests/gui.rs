//! The real app driven through egui_kittest: live evolution (start, plot points, pause, step, stop), selection and replay, loading results, the maze editor end to end, every field's bounds, the layout at 800 × 600, 1280 × 800 and 2560 × 1440, and wgpu image snapshots (lavapipe in CI).

#![allow(clippy::expect_used, clippy::unwrap_used)] // a panic is how a test or a benchmark reports failure

use std::path::PathBuf;
use std::time::Duration;

use egui::{Pos2, Rect, Vec2};
use egui_kittest::Harness;
use egui_kittest::kittest::{By, NodeT, Queryable};
use rf_homing::experiment::config::{Overrides, bounds};
use rf_homing::frontend::gui::settings::Tab;
use rf_homing::frontend::gui::{Command, WorkbenchApp};
use rf_homing::model::evo::RunState;
use rf_homing::session::Launch;

mod common;
use common::gui::click;
use common::repo;
use rf_homing::model::maze::generate::MazeKind;

fn tiny_launch(generations: usize) -> Launch {
    Launch {
        config: Some(repo("tests/data/tiny.toml")),
        overrides: Overrides {
            generations: Some(generations),
            ..Overrides::default()
        },
        ..Launch::default()
    }
}

fn harness_sized(launch: Launch, size: Vec2) -> Harness<'static, WorkbenchApp> {
    let mut h = common::gui::app_harness(launch, size);
    // Snapshots must not depend on where the checkout lives.
    h.state_mut().settings.config_path = "tests/data/tiny.toml".to_owned();
    h
}

/// Where the last frame drew the Pareto plot (its axes' transform).
fn pareto_transform(h: &Harness<'static, WorkbenchApp>) -> egui_plot::PlotTransform {
    h.state()
        .evolution_drawn
        .and_then(|d| d.pareto)
        .expect("the Pareto plot was drawn")
}

fn harness(launch: Launch) -> Harness<'static, WorkbenchApp> {
    harness_sized(launch, Vec2::new(1280.0, 800.0))
}

/// A results folder from headless mode (the tiny experiment and `args`), in a fixed folder
/// named after `name` (paths show in snapshots).
fn results_folder(name: &str, args: &[&str]) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("rf-homing-gui-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    let status = common::headless(&repo("tests/data/tiny.toml"), &dir)
        .args(args)
        .stdout(std::process::Stdio::null())
        .status()
        .expect("headless run");
    assert!(status.success());
    dir
}

/// The app with a fresh results folder of headless mode (see [`results_folder`]) loaded: the
/// folder and the app.
fn with_results_folder(name: &str, args: &[&str]) -> (PathBuf, Harness<'static, WorkbenchApp>) {
    let dir = results_folder(name, args);
    let mut h = harness(Launch::default());
    load_folder(&mut h, &dir);
    (dir, h)
}

/// Loads a results folder as a user would, and lets its trajectories be replayed.
fn load_folder(h: &mut Harness<'static, WorkbenchApp>, dir: &std::path::Path) {
    h.state_mut().settings.load_path = dir.display().to_string();
    h.step();
    h.get_by_label("Load results / controller").click();
    h.step(); // the click asks for the folder; the app loads it after the frame
    h.step();
    // Its trajectories are driven on a thread of their own.
    run_until(h, "the trajectories", |app| {
        !app.evolution.is_replaying_trajectories()
    });
    h.step();
}

/// Types `text` into the numeric field labelled `label` and ends the edit with Enter.
fn type_into(h: &mut Harness<'static, WorkbenchApp>, label: &str, text: &str) {
    click(h, label, 2);
    h.event(egui::Event::Text(text.to_owned()));
    h.step();
    h.key_press(egui::Key::Enter);
    h.step();
    h.step();
}

/// Clicks Start, then steps the UI until `done` holds (for at most 120 s).
fn start_until(
    h: &mut Harness<'static, WorkbenchApp>,
    what: &str,
    done: impl Fn(&WorkbenchApp) -> bool,
) {
    h.get_by_label("Start").click();
    run_until(h, what, done);
}

/// Clicks Stop and waits for the worker to stop.
fn stop(h: &mut Harness<'static, WorkbenchApp>) {
    h.get_by_label("Stop").click();
    run_until(h, "the worker to stop", |app| !app.is_running());
}

/// Steps the UI until `done` holds, for at most 120 s.
fn run_until(
    h: &mut Harness<'static, WorkbenchApp>,
    what: &str,
    done: impl Fn(&WorkbenchApp) -> bool,
) {
    common::gui::run_until_within(h, what, Duration::from_secs(120), done);
}

use common::gui::save_screenshot;

#[test]
fn trajectories_drop_only_invisible_segments() {
    use rf_homing::frontend::gui::canvas::{MIN_SEGMENT_PX, decimate_px};
    let step = MIN_SEGMENT_PX / 4.0;
    let dense: Vec<Pos2> = (0..=40).map(|k| Pos2::new(k as f32 * step, 0.0)).collect();
    let kept = decimate_px(dense.iter().copied());
    assert_eq!(kept.first(), dense.first());
    assert_eq!(kept.last(), dense.last(), "the end stays where it was");
    assert!(
        kept.len() <= dense.len() / 4 + 2,
        "{} of {}",
        kept.len(),
        dense.len()
    );
    for w in kept.windows(2).take(kept.len().saturating_sub(2)) {
        assert!(w[0].distance(w[1]) >= MIN_SEGMENT_PX);
    }
    // Points far apart are all kept.
    let sparse: Vec<Pos2> = (0..10).map(|k| Pos2::new(0.0, k as f32 * 10.0)).collect();
    assert_eq!(decimate_px(sparse.iter().copied()), sparse);
    assert!(decimate_px(std::iter::empty()).is_empty());
}

#[test]
fn the_emitters_range_is_drawn_inside_the_arena_only() {
    use egui::{Color32, Shape, Stroke};
    use rf_homing::frontend::gui::canvas::range_shapes;
    let arena = Rect::from_min_max(Pos2::new(0.0, 0.0), Pos2::new(100.0, 100.0));
    let stroke = Stroke::new(1.0, Color32::RED);
    let points = |shapes: &[Shape]| -> Vec<(bool, Vec<Pos2>)> {
        shapes
            .iter()
            .map(|s| match s {
                Shape::Path(p) => (p.closed, p.points.clone()),
                other => panic!("a path, not {other:?}"),
            })
            .collect()
    };
    // The range of 30 around `emitter`, drawn in the arena.
    let range = |emitter: Pos2| points(&range_shapes(emitter, 30.0, arena, Color32::RED, stroke));
    // Wholly inside: the whole circle, stroked round.
    let whole = range(Pos2::new(50.0, 50.0));
    assert_eq!(whole.len(), 2);
    assert!(whole[1].0, "one closed circle");
    // Near a corner (the paper's arena: the emitter 0.3 m from two walls is heard past them
    // in the model, but drawn only where there is floor).
    let corner = range(Pos2::new(20.0, 20.0));
    let inside = |p: &Pos2| arena.expand(1e-3).contains(*p);
    for (_, pts) in &corner {
        assert!(pts.iter().all(inside), "every point drawn is on the floor");
    }
    let (fill, arcs) = corner.split_first().expect("a fill");
    assert!(fill.1.iter().any(|p| p.x == 0.0) && fill.1.iter().any(|p| p.y == 0.0));
    assert_eq!(arcs.len(), 1, "one arc: the corner cuts it once");
    assert!(!arcs[0].0);
    for p in &arcs[0].1 {
        let r = p.distance(Pos2::new(20.0, 20.0));
        assert!((r - 30.0).abs() < 1e-3, "the arc is the circle's: {r}");
    }
}

#[test]
fn live_refresh_rate_is_bounded() {
    use rf_homing::frontend::gui::settings::{
        DEFAULT_LIVE_REFRESH_HZ, LIVE_REFRESH_HZ_RANGE, Settings,
    };
    let mut s = Settings::default();
    assert_eq!(s.live_refresh_hz, DEFAULT_LIVE_REFRESH_HZ);
    s.live_refresh_hz = 1000.0;
    let fastest = Duration::from_secs_f32(1.0 / LIVE_REFRESH_HZ_RANGE.end());
    assert_eq!(s.live_refresh_interval(), fastest);
    s.live_refresh_hz = 0.0;
    let slowest = Duration::from_secs_f32(1.0 / LIVE_REFRESH_HZ_RANGE.start());
    assert_eq!(s.live_refresh_interval(), slowest);
    // A remembered setting that is not a number falls back to the default.
    s.live_refresh_hz = f32::NAN;
    assert_eq!(
        s.live_refresh_interval(),
        Duration::from_secs_f32(1.0 / DEFAULT_LIVE_REFRESH_HZ)
    );
}

#[test]
fn live_evolution_start_pause_step_stop() {
    let mut h = harness(tiny_launch(100_000));
    start_until(&mut h, "generations", |app| {
        app.evolution.view.generations_seen >= 3
    });
    assert!(
        h.state().evolution.view.point_count() > 0,
        "the Pareto plot has points"
    );
    assert!(h.state().is_running());

    click(&mut h, "Pause", 1);
    run_until(&mut h, "the pause", |app| {
        app.evolution
            .worker
            .as_ref()
            .is_some_and(|w| w.control().state() == RunState::Paused { steps: 0 })
    });
    // Let the generation in flight land, then nothing more may come.
    std::thread::sleep(Duration::from_millis(300));
    h.step();
    let paused_at = h.state().evolution.view.generations_seen;
    std::thread::sleep(Duration::from_millis(300));
    h.step();
    assert_eq!(
        h.state().evolution.view.generations_seen,
        paused_at,
        "no generation runs while paused"
    );

    h.get_by_label("Step").click();
    run_until(&mut h, "one step", |app| {
        app.evolution.view.generations_seen > paused_at
    });
    std::thread::sleep(Duration::from_millis(300));
    h.step();
    assert_eq!(
        h.state().evolution.view.generations_seen,
        paused_at + 1,
        "Step runs exactly one generation"
    );

    stop(&mut h);
    assert!(
        h.state().evolution.status.starts_with("Stopped"),
        "{}",
        h.state().evolution.status
    );
}

#[test]
fn finished_run_select_a_controller_and_replay_it() {
    let mut h = harness(tiny_launch(3));
    start_until(&mut h, "the end of the experiment", |app| {
        app.evolution.status.starts_with("Finished")
    });
    assert!(
        h.state().evolution.view.robustness.is_some(),
        "the robustness table arrives"
    );
    // The pointer off the controls, and frames enough for egui's hit test (last frame's
    // rectangles): whether the Start button, enabled again at the end, is drawn hovered
    // depended on which frame saw "Finished".
    h.hover_at(Pos2::new(640.0, 790.0));
    h.run_steps(3);
    // The two runs evolve side by side and their events arrive in either order; the final
    // picture differs by a handful of anti-aliased pixels (28 seen) from that alone.
    h.snapshot_options(
        "evolution_tab",
        &egui_kittest::SnapshotOptions::new().max_failed_pixels(64),
    );
    save_screenshot(&mut h, "evolution");

    let first = h
        .get_all_by_label_contains("run 0 · id")
        .next()
        .expect("a front controller in the list");
    first.click();
    h.step();
    let selected = h.state().evolution.selected.clone().expect("selected");
    assert_eq!(selected.key.run, 0);
    let replay = h.state().replay.shown.as_ref().expect("a replay started");
    assert!(
        replay.playing && replay.records.len() == 188,
        "6 s at 32 ms: {} steps",
        replay.records.len()
    );

    h.state_mut().settings.tab = Tab::Replay;
    if let Some(r) = h.state_mut().replay.shown.as_mut() {
        r.speed = 0.25;
    }
    for _ in 0..20 {
        h.step();
    }
    let cursor = h.state().replay.shown.as_ref().map_or(0, |r| r.cursor);
    assert!(cursor > 0, "the replay advances");
    click(&mut h, "Pause replay", 1);
    if let Some(r) = h.state_mut().replay.shown.as_mut() {
        r.cursor = 120;
    }
    h.step();
    h.step();
    assert!(!h.state().replay.shown.as_ref().expect("replay").playing);
    h.snapshot("replay_tab");
    save_screenshot(&mut h, "replay");

    // The episode's F1 and evolution's are told apart, and why the first can be small.
    let summary = h.get_by_label_contains("this episode's F1");
    let node = summary.accesskit_node();
    let text = node.label().or_else(|| node.value()).unwrap_or_default();
    assert!(
        text.contains("evolved F1") && text.contains("of it while the emitter was heard"),
        "{text}"
    );
    summary.hover();
    // egui waits a moment before it shows a tooltip.
    h.run_steps(60);
    assert!(
        h.query_by_label_contains("S is 1 out of the emitter's range (0.3 m) and 11.1 to 50")
            .is_some(),
        "hovering the episode's F1 explains it"
    );

    // A hand-written driver chosen from the menu replays at once in the same maze.
    click(&mut h, "hand-written", 2);
    click(&mut h, "left-hand wall follower", 2);
    let replay = h.state().replay.shown.as_ref().expect("a baseline replay");
    assert_eq!(replay.driver.label(), "left-hand wall follower");
    assert!(
        replay.network.is_none(),
        "a hand-written driver has no network"
    );
    assert!(
        replay.cursor < 120,
        "a fresh replay, not the paused one: {}",
        replay.cursor
    );
}

/// The editor's tab with `path` in its file field; then `button` (`New`, `Open`, …) clicked
/// and `frames` frames run.
fn in_editor(h: &mut Harness<'static, WorkbenchApp>, path: &str, button: &str, frames: usize) {
    h.state_mut().settings.tab = Tab::Editor;
    h.state_mut().editor.path = path.to_owned();
    h.step();
    click(h, button, frames);
}

fn canvas_pos(h: &Harness<'static, WorkbenchApp>, p_m: [f64; 2]) -> Pos2 {
    h.state()
        .editor_panel
        .last_transform
        .expect("the editor canvas was drawn")
        .apply(p_m)
}

fn drag(h: &mut Harness<'static, WorkbenchApp>, from: Pos2, to: Pos2) {
    h.hover_at(from);
    h.step();
    h.drag_at(from);
    h.step();
    for k in 1..=6 {
        h.hover_at(from + (to - from) * (k as f32 / 6.0));
        h.step();
    }
    h.drop_at(to);
    h.step();
    h.step();
}

#[test]
fn maze_editor_create_drag_undo_redo_save_load_and_refuse_bad_files() {
    // A fixed folder: the path shows in the editor's snapshot.
    let dir = std::env::temp_dir().join("rf-homing-editor-test");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("dir");
    let file = dir.join("made.json");
    let mut h = harness(Launch::default());
    in_editor(&mut h, &file.display().to_string(), "New", 1);
    assert!(h.state().editor.maze.obstacles.is_empty());

    // Add an obstacle by dragging out a rectangle.
    click(&mut h, "Add obstacle", 1);
    let (a, b) = (canvas_pos(&h, [0.3, 0.3]), canvas_pos(&h, [0.6, 0.5]));
    drag(&mut h, a, b);
    let o = h
        .state()
        .editor
        .maze
        .obstacles
        .first()
        .copied()
        .expect("an obstacle was drawn");
    assert!(
        (o.center_m[0] - 0.45).abs() < 0.03 && (o.center_m[1] - 0.4).abs() < 0.03,
        "{o:?}"
    );
    assert!(
        (o.size_m[0] - 0.3).abs() < 0.03 && (o.size_m[1] - 0.2).abs() < 0.03,
        "{o:?}"
    );

    // Move the emitter.
    click(&mut h, "Select / move", 1);
    let e0 = h.state().editor.maze.emitter.position_m;
    let (from, to) = (canvas_pos(&h, e0), canvas_pos(&h, [0.2, 0.7]));
    drag(&mut h, from, to);
    let e1 = h.state().editor.maze.emitter.position_m;
    assert!(
        (e1[0] - 0.2).abs() < 0.03 && (e1[1] - 0.7).abs() < 0.03,
        "emitter at {e1:?}"
    );

    // Undo and redo with the keyboard.
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.step();
    assert_eq!(
        h.state().editor.maze.emitter.position_m,
        e0,
        "undo puts the emitter back"
    );
    h.key_press_modifiers(
        egui::Modifiers::COMMAND | egui::Modifiers::SHIFT,
        egui::Key::Z,
    );
    h.step();
    assert_eq!(
        h.state().editor.maze.emitter.position_m,
        e1,
        "redo moves it again"
    );
    h.snapshot("editor_tab");
    save_screenshot(&mut h, "editor");

    // Save, load back, compare.
    click(&mut h, "Save", 1);
    assert!(
        !h.state().editor.is_dirty(),
        "saved: {:?}",
        h.state().editor.error
    );
    let saved = h.state().editor.maze.clone();
    let reloaded = rf_homing::model::maze::Maze::load(&file).expect("the saved maze validates");
    assert_eq!(reloaded, saved);
    click(&mut h, "New", 1);
    click(&mut h, "Open", 1);
    assert_eq!(h.state().editor.maze, saved, "opened what was saved");

    // A malformed file: an error naming it, and the open maze kept.
    let bad = dir.join("broken.json");
    std::fs::write(&bad, "{ \"name\": \"x\", \"arena\": 5 }").expect("write");
    h.state_mut().editor.path = bad.display().to_string();
    h.get_by_label("Open").click();
    h.step(); // the click asks for the file; the app opens it after laying out the frame
    h.step(); // and the next frame shows what came of it
    let err = h.state().editor.error.clone().expect("an error is shown");
    assert!(err.contains("broken.json"), "{err}");
    assert_eq!(h.state().editor.maze, saved, "the open maze is kept");
    assert!(
        h.query_by_label_contains("broken.json").is_some(),
        "the error is on screen"
    );
}

#[test]
fn a_headless_results_folder_loads_as_a_reference_front_and_for_replay() {
    let dir = results_folder(
        &format!("reference-{}", std::process::id()),
        &["--algorithm", "nsga2"],
    );
    let mut h = harness(Launch::default());
    h.state_mut().settings.load_path = dir.display().to_string();
    h.step();
    click(&mut h, "Load as reference front", 1);
    let reference = h
        .state()
        .evolution
        .reference
        .clone()
        .expect("a reference front");
    let (label, front) = (reference.label, reference.front);
    assert!(
        label.contains("nsga2") && !front.is_empty(),
        "{label}: {front:?}"
    );
    click(&mut h, "Load results / controller", 1);
    assert!(
        !h.state().evolution.view.all_fronts().is_empty(),
        "the folder's fronts are explorable: {:?} {}",
        h.state().error,
        h.state().evolution.status
    );
    assert_eq!(
        h.state().settings.config.algorithm,
        rf_homing::experiment::config::AlgorithmName::Nsga2
    );
}

/// The rectangles of the run controls, in order.
fn run_control_rects(h: &Harness<'static, WorkbenchApp>, pause_label: &str) -> Vec<Rect> {
    ["Start", pause_label, "Step", "Stop", "Reset"]
        .iter()
        .map(|l| h.get_by_label(l).rect())
        .collect()
}

#[test]
fn step_on_a_finished_experiment_asks_before_discarding_it_and_the_buttons_stay_put() {
    let mut h = harness(tiny_launch(3));
    start_until(&mut h, "a generation", |app| {
        app.evolution.view.generations_seen >= 1
    });
    let while_running = run_control_rects(&h, "Pause");
    run_until(&mut h, "the end of the experiment", |app| {
        app.evolution.status.starts_with("Finished")
    });
    assert_eq!(
        run_control_rects(&h, "Pause"),
        while_running,
        "a click aimed at one button lands on it whatever the state"
    );
    let seen = h.state().evolution.view.generations_seen;
    assert!(h.state().evolution.view.robustness.is_some());

    // Step on the finished experiment asks first, and Cancel keeps everything.
    h.get_by_label("Step").click();
    h.run_steps(3); // the dialog is measured in its first frame, shown in the next
    assert!(
        h.state().confirmation.is_some(),
        "Step asks before discarding"
    );
    assert!(!h.state().is_running(), "nothing started");
    assert_eq!(h.state().evolution.view.generations_seen, seen);
    click(&mut h, "Cancel", 2);
    assert!(h.state().confirmation.is_none());
    assert_eq!(
        h.state().evolution.view.generations_seen,
        seen,
        "the result is kept"
    );
    assert!(
        h.state().evolution.view.robustness.is_some(),
        "the table is kept"
    );

    // Reset asks too; going ahead with Step starts a new experiment, paused.
    click(&mut h, "Reset", 2);
    assert!(
        h.state().confirmation.is_some(),
        "Reset asks before discarding"
    );
    click(&mut h, "Cancel", 1);
    click(&mut h, "Step", 2);
    click(&mut h, "Discard it and start", 1);
    run_until(&mut h, "the new experiment's first report", |app| {
        app.is_running() && app.evolution.view.generations_seen >= 1
    });
    assert!(
        h.state().evolution.view.robustness.is_none(),
        "a new experiment"
    );
    stop(&mut h);
}

#[test]
fn a_new_experiment_forgets_the_selection_of_the_folder_loaded_before() {
    let (_, mut h) = with_results_folder("stale-selection", &[]);
    let key = h.state().evolution.view.all_fronts()[0].key;
    h.state_mut().push(Command::select(key));
    h.step();
    assert!(h.state().evolution.selected.is_some());

    start_until(&mut h, "a generation of the new experiment", |app| {
        app.evolution.view.generations_seen >= 1
    });
    assert!(
        h.state().evolution.selected.is_none(),
        "the selection belonged to the loaded front"
    );
    show(&mut h, Tab::Replay);
    click(&mut h, "Replay selected", 2);
    assert_eq!(h.state().error, None, "no stale controller to look for");
    stop(&mut h);
}

#[test]
fn a_loaded_results_folder_shows_replayed_trajectories_and_its_history() {
    use rf_homing::frontend::gui::panels::history::{HistoryMetric, history_series};
    let (dir, mut h) = with_results_folder("replayed", &[]);
    // Save TOML would write the folder's settings beside it, not over the file named before.
    assert_eq!(
        h.state().settings.config_path,
        format!("{}.toml", dir.display())
    );
    let view = &h.state().evolution.view;
    assert!(!view.all_fronts().is_empty());
    for c in view.all_fronts() {
        assert!(
            c.trajectory().len() > 2,
            "{} has a path in the evolution maze",
            c.key
        );
    }
    assert!(view.trajectories_replayed);
    for metric in [
        HistoryMetric::BestF1,
        HistoryMetric::Hypervolume,
        HistoryMetric::Evaluations,
    ] {
        let series = history_series(view, metric);
        assert_eq!(series.len(), 2, "both runs are plotted");
        for (run, points) in series {
            assert_eq!(
                points.len(),
                4,
                "{metric:?} of run {run}: the initial population and 3 generations"
            );
        }
    }
    assert!(
        h.query_by_label("Front trajectories (replayed)").is_some(),
        "the view says its paths are replays"
    );
    // The same folder always draws the same paths.
    let first: Vec<_> = view
        .all_fronts()
        .iter()
        .map(|c| c.trajectory().to_vec())
        .collect();
    load_folder(&mut h, &dir);
    let again: Vec<_> = h
        .state()
        .evolution
        .view
        .all_fronts()
        .iter()
        .map(|c| c.trajectory().to_vec())
        .collect();
    assert_eq!(first, again);
}

#[test]
fn fields_have_the_validation_bounds_and_say_when_they_change_what_was_typed() {
    use rf_homing::frontend::gui::panels::settings::RATE;
    let mut h = harness(tiny_launch(3));
    let counts = [
        ("runs", &bounds::RUNS),
        ("generations", &bounds::GENERATIONS),
        ("population", &bounds::POPULATION),
        ("threads", &bounds::THREADS),
        ("robustness trials", &bounds::TRIALS),
    ];
    let mut expected: Vec<(&str, f64, f64)> = counts
        .iter()
        .map(|(l, r)| (*l, *r.start() as f64, *r.end() as f64))
        .collect();
    expected.extend([
        (
            "child attempts",
            f64::from(*bounds::CHILD_ATTEMPTS.start()),
            f64::from(*bounds::CHILD_ATTEMPTS.end()),
        ),
        (
            "time limit s",
            *bounds::TIME_LIMIT_SECS.start(),
            *bounds::TIME_LIMIT_SECS.end(),
        ),
        ("crossover", *RATE.start(), *RATE.end()),
        ("mutation", *RATE.start(), *RATE.end()),
    ]);
    for (label, lo, hi) in expected {
        let node = h.get_by_label(label);
        let n = node.accesskit_node();
        assert_eq!(
            (n.min_numeric_value(), n.max_numeric_value()),
            (Some(lo), Some(hi)),
            "{label}"
        );
    }
    // Out of range: set to the bound, and said so, over the panel's foot: no field moves.
    let runs_at = h.get_by_label("runs").rect();
    type_into(&mut h, "robustness trials", "-2");
    assert_eq!(h.state().settings.config.robustness.trials, 1);
    let note = h.state().field_note.clone().expect("a note");
    assert_eq!(
        note,
        "robustness trials: -2 is below the least allowed, 1; set to 1"
    );
    assert!(h.query_by_label_contains(&note).is_some(), "on screen");
    assert_eq!(
        h.get_by_label("runs").rect(),
        runs_at,
        "the fields stay put"
    );
    type_into(&mut h, "crossover", "5");
    assert_eq!(h.state().settings.config.pde.crossover_rate, 1.0);
    assert!(
        h.state()
            .field_note
            .as_deref()
            .is_some_and(|n| n.starts_with("crossover: 5 is above the most allowed, 1")),
        "{:?}",
        h.state().field_note
    );
    // Not a number: kept, and said so.
    type_into(&mut h, "runs", "abc");
    assert_eq!(h.state().settings.config.runs, 2);
    assert_eq!(
        h.state().field_note.as_deref(),
        Some("runs: 'abc' is not a number; it stays 2")
    );
    // What the fields hold, Start accepts.
    click(&mut h, "Start", 1);
    assert_eq!(h.state().error, None);
    assert!(h.state().is_running());
    stop(&mut h);
    // A rule no field can hold (NSGA-II's even population) is refused at Start, naming the
    // settings, not a file.
    h.state_mut().settings.config.algorithm = rf_homing::experiment::config::AlgorithmName::Nsga2;
    h.state_mut().settings.config.nsga2.population = 5;
    h.state_mut().evolution.view = Default::default();
    h.step();
    click(&mut h, "Start", 1);
    let err = h.state().error.clone().expect("refused");
    assert!(
        err.starts_with("the experiment settings: nsga2.population must be even"),
        "{err}"
    );
}

#[test]
fn while_paused_the_status_says_so_and_progress_counts_generations() {
    let mut h = harness(tiny_launch(20));
    h.state_mut().settings.config.runs = 1;
    h.step();
    assert!(h.query_by_label("0/20 generations").is_some());
    h.state_mut().settings.config.runs = 10;
    h.state_mut().settings.config.generations = 100;
    h.step();
    assert!(h.query_by_label("0/1000 generations").is_some());
    h.state_mut().settings.config.runs = 1;
    h.state_mut().settings.config.generations = 20;
    h.step();
    h.get_by_label("Step").click();
    run_until(&mut h, "the first report", |app| {
        app.evolution.view.generations_seen >= 1
    });
    std::thread::sleep(Duration::from_millis(300));
    h.step();
    assert!(
        h.state().evolution.status_line().starts_with("Paused"),
        "{}",
        h.state().evolution.status_line()
    );
    assert!(
        h.query_by_label_contains("Paused between generations")
            .is_some()
    );
    assert!(h.query_by_label_contains("/20 generations").is_some());
    stop(&mut h);
}

#[test]
fn a_successful_load_clears_the_error_of_a_failed_one() {
    let dir = results_folder("load-error", &[]);
    let mut h = harness(Launch::default());
    load_folder(
        &mut h,
        std::path::Path::new("/nonexistent/rf-homing-results"),
    );
    let e = h
        .state()
        .error
        .clone()
        .expect("a missing folder is an error");
    // Said as what it is: nothing there, not a controller file that failed to read.
    assert!(
        e.contains("nothing at '/nonexistent/rf-homing-results'") && !e.contains("cannot read"),
        "{e}"
    );
    load_folder(&mut h, &dir);
    assert_eq!(h.state().error, None);
    assert!(h.query_by_label_contains("Error:").is_none());
}

#[test]
fn hovering_a_point_of_the_global_front_names_its_controller() {
    let (_, mut h) = with_results_folder("hover", &[]);
    let c = h.state().evolution.view.global_front()[0].clone();
    let t = pareto_transform(&h);
    let p = t.position_from_point(&egui_plot::PlotPoint::new(
        c.score.hidden_neurons as f64,
        c.score.f1,
    ));
    h.hover_at(p);
    h.step();
    h.step();
    assert!(
        h.query_by_label_contains(&format!("{} (front)", c.key))
            .is_some(),
        "the tooltip names {}",
        c.key
    );
}

#[test]
fn the_plots_draw_no_legend_over_their_data() {
    let (_, h) = with_results_folder("legends", &["--runs", "10"]);
    let frame = *pareto_transform(&h).frame();
    // egui_plot's legend entries are check boxes inside the plot; the keys are labels outside.
    let in_plot_legends: Vec<String> = h
        .query_all(By::new().role(egui::accesskit::Role::CheckBox))
        .filter_map(|n| n.accesskit_node().label())
        .filter(|l| l.starts_with("run ") || l.contains("front") || l == "population")
        .collect();
    assert!(in_plot_legends.is_empty(), "{in_plot_legends:?}");
    let key = h.get_by_label("global front").rect();
    assert!(
        key.intersect(frame).area() <= 0.0,
        "the Pareto key {key:?} is outside the plot {frame:?}"
    );
    assert!(h.query_by_label("run 9").is_some(), "the runs' key");
}

#[test]
fn the_replay_keeps_its_speed_and_driver_when_the_maze_changes() {
    let mut h = harness(Launch::default());
    show(&mut h, Tab::Replay);
    click(&mut h, "hand-written", 2);
    click(&mut h, "left-hand wall follower", 2);
    assert!(
        h.query_by_label("Replay left-hand wall follower").is_some(),
        "the button names the driver"
    );
    h.state_mut().replay.shown.as_mut().expect("a replay").speed = 32.0;
    h.step();
    click(&mut h, "maze", 2);
    click(&mut h, "o-maze", 2);
    let r = h.state().replay.shown.as_ref().expect("a replay");
    assert_eq!(r.maze_name, "o-maze");
    assert_eq!(r.speed, 32.0, "the speed is kept");
    assert_eq!(r.driver.label(), "left-hand wall follower");
    assert!(h.query_all_by_label("speed").next().is_some());
    assert!(h.query_all_by_label("time").next().is_some());
    assert!(
        h.query_by_label("step").is_none(),
        "no slider is called step"
    );
}

#[test]
fn driving_in_an_invalid_editor_maze_stays_in_the_editor_and_says_why() {
    let mut h = harness(Launch::default());
    show(&mut h, Tab::Editor);
    h.state_mut().push(Command::Replay(
        rf_homing::frontend::gui::command::ReplayCommand::Baseline,
    ));
    h.step();
    let before = h.state().replay.shown.as_ref().map(|r| r.maze_name.clone());
    h.state_mut().editor.maze.robot_start.position_m = [5.0, 5.0];
    h.step();
    click(&mut h, "Drive baseline avoider here", 2);
    assert_eq!(h.state().settings.tab, Tab::Editor, "stays in the editor");
    let err = h.state().editor.error.clone().expect("the editor says why");
    assert!(err.contains("not valid"), "{err}");
    assert_eq!(
        h.state().replay.shown.as_ref().map(|r| r.maze_name.clone()),
        before,
        "the replay shown is untouched"
    );
}

/// The longest run of decimals of any number in a JSON text.
fn most_decimals(json: &str) -> usize {
    let mut most = 0;
    let mut run: Option<usize> = None;
    for ch in json.chars() {
        match (ch, run) {
            ('.', _) => run = Some(0),
            (d, Some(n)) if d.is_ascii_digit() => run = Some(n + 1),
            _ => {
                most = most.max(run.unwrap_or(0));
                run = None;
            }
        }
    }
    most.max(run.unwrap_or(0))
}

#[test]
fn a_saved_maze_has_no_float_noise_and_undo_back_to_it_leaves_nothing_unsaved() {
    let dir = std::env::temp_dir().join(format!("rf-homing-editor-tidy-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let file = dir.join("tidy.json");
    let mut h = harness(Launch::default());
    in_editor(&mut h, &file.display().to_string(), "Add obstacle", 1);
    let (a, b) = (canvas_pos(&h, [0.3, 0.3]), canvas_pos(&h, [0.6, 0.5]));
    drag(&mut h, a, b);
    click(&mut h, "Save", 2);
    let text = std::fs::read_to_string(&file).expect("saved");
    assert!(most_decimals(&text) <= 6, "{text}");
    assert!(!h.state().editor.is_dirty());

    // An edit, then undo back to the saved maze: nothing unsaved.
    click(&mut h, "Select / move", 1);
    let e0 = h.state().editor.maze.emitter.position_m;
    let (from, to) = (canvas_pos(&h, e0), canvas_pos(&h, [0.2, 0.7]));
    drag(&mut h, from, to);
    assert!(h.state().editor.is_dirty());
    assert!(h.query_by_label_contains("(unsaved changes)").is_some());
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.step();
    h.step();
    assert!(!h.state().editor.is_dirty(), "back to what was saved");
    assert!(h.query_by_label_contains("(unsaved changes)").is_none());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_maze_saved_under_another_file_takes_its_name_unless_renamed() {
    let dir = std::env::temp_dir().join(format!("rf-homing-editor-rename-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let mut h = harness(Launch::default());
    in_editor(
        &mut h,
        &repo("mazes/s-maze.json").display().to_string(),
        "Open",
        2,
    );
    assert_eq!(h.state().editor.maze.name, "s-maze");
    let wide = dir.join("s-maze-wide.json");
    h.state_mut().editor.path = wide.display().to_string();
    h.state_mut().editor.maze.arena.width_m = 2.5;
    h.step();
    click(&mut h, "Save", 2);
    let saved = rf_homing::model::maze::Maze::load(&wide).expect("saved");
    assert_eq!(saved.name, "s-maze-wide");
    assert!(
        saved.description.contains("from 's-maze'"),
        "{}",
        saved.description
    );
    // A name the user gave is kept; the fields are there to give one.
    let name = h.get_by_label("name");
    assert_eq!(name.value().as_deref(), Some("s-maze-wide"));
    assert!(h.query_by_label("description").is_some());
    let named = dir.join("other-file.json");
    h.state_mut().editor.maze.name = "my own name".to_owned();
    h.state_mut().editor.path = named.display().to_string();
    h.step();
    click(&mut h, "Save", 2);
    let saved = rf_homing::model::maze::Maze::load(&named).expect("saved");
    assert_eq!(saved.name, "my own name");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn double_click_fits_the_maze_view_again() {
    // Frames 50 ms apart: a click takes two, and a double-click must fit in 0.3 s.
    let mut h = Harness::builder()
        .with_size(Vec2::new(1280.0, 800.0))
        .with_step_dt(0.05)
        .wgpu()
        .build_eframe(move |_cc| WorkbenchApp::new(Launch::default(), None));
    h.step();
    h.state_mut().settings.evolution_canvas.zoom = 3.0;
    h.state_mut().settings.evolution_canvas.pan_px = [40.0, -25.0];
    h.step();
    let centre = h
        .state()
        .evolution_drawn
        .expect("drawn")
        .layout
        .maze
        .center();
    h.hover_at(centre);
    h.step();
    for _ in 0..2 {
        for pressed in [true, false] {
            h.event(egui::Event::PointerButton {
                pos: centre,
                button: egui::PointerButton::Primary,
                pressed,
                modifiers: egui::Modifiers::NONE,
            });
        }
        h.step();
    }
    h.step();
    assert_eq!(
        h.state().settings.evolution_canvas,
        rf_homing::frontend::gui::canvas::CanvasView::default()
    );
}

#[test]
fn the_views_keep_their_places_while_generations_arrive() {
    let mut h = harness(tiny_launch(3));
    let places = |h: &Harness<'static, WorkbenchApp>| -> Vec<Rect> {
        let mut r: Vec<Rect> = [
            "Front trajectories",
            "Pareto front",
            "Front controllers",
            "Robustness (the paper's Table 3)",
        ]
        .iter()
        .map(|l| h.get_by_label(l).rect())
        .collect();
        r.extend(
            h.state()
                .evolution_drawn
                .and_then(|d| d.pareto)
                .map(|t| *t.frame()),
        );
        r
    };
    h.step();
    let idle = places(&h);
    start_until(&mut h, "a generation", |app| {
        app.evolution.view.generations_seen >= 2
    });
    assert_eq!(places(&h), idle);
    run_until(&mut h, "the end of the experiment", |app| {
        app.evolution.status.starts_with("Finished")
    });
    h.step();
    assert_eq!(places(&h), idle, "the robustness table took no one's place");
}

#[test]
fn the_settings_panel_resizes_narrower_and_collapses() {
    let mut h = harness(Launch::default());
    h.step();
    let edge_x = h.get_by_label("Start").rect().left() - 8.0
        + rf_homing::frontend::gui::app::SIDE_PANEL_DEFAULT_W;
    let target_w = rf_homing::frontend::gui::app::SIDE_PANEL_MIN_W + 5.0;
    drag(&mut h, Pos2::new(edge_x, 500.0), Pos2::new(target_w, 500.0));
    for _ in 0..4 {
        h.step();
    }
    // The central views start a margin to the right of the panel's edge.
    let wide_maze = h.state().evolution_drawn.expect("drawn").layout.maze;
    let panel_right = wide_maze.left() - 8.0;
    assert!(
        panel_right < 240.0,
        "the panel narrows to about {target_w}: its edge is at {panel_right}"
    );
    for l in [
        "Start",
        "Stop",
        "Reset",
        "Load TOML",
        "seed",
        "smooth lines",
    ] {
        let r = h.get_by_label(l).rect();
        assert!(
            r.right() <= panel_right + 1.0,
            "{l} at {r:?} fits the panel, whose edge is at {panel_right}"
        );
    }
    h.get_by_label("Settings").click();
    for _ in 0..12 {
        h.step();
    }
    assert!(!h.state().settings.side_panel_open);
    assert!(h.query_by_label("Start").is_none(), "the panel is closed");
    let maze = h.state().evolution_drawn.expect("drawn").layout.maze;
    assert!(
        maze.left() < wide_maze.left() - 100.0,
        "the views take the width: {maze:?} was {wide_maze:?}"
    );
}

/// Every tab at the sizes the workbench must hold: snapshots, and the widgets a user needs
/// inside the window.
#[test]
fn every_tab_holds_from_800x600_to_2560x1440() {
    let dir = results_folder("layout", &[]);
    let mut snapshots = egui_kittest::SnapshotResults::new();
    for size in [
        Vec2::new(800.0, 600.0),
        Vec2::new(1280.0, 800.0),
        Vec2::new(2560.0, 1440.0),
    ] {
        let name = format!("{}x{}", size.x, size.y);
        let screen = Rect::from_min_size(Pos2::ZERO, size);
        let mut h = harness_sized(Launch::default(), size);
        load_folder(&mut h, &dir);
        // The tab's snapshot, and a screenshot at the sizes the other tests' screenshots
        // (1280 × 800) are not.
        let shoot = |h: &mut Harness<'static, WorkbenchApp>, tab: &str| {
            h.snapshot(format!("layout_{name}_{tab}"));
            if size.x != 1280.0 {
                save_screenshot(h, &format!("{tab}-{name}"));
            }
        };
        let visible = |h: &Harness<'static, WorkbenchApp>, labels: &[&str]| {
            for l in labels {
                let r = h.get_by_label(l).rect();
                assert!(
                    screen.contains_rect(r) && r.width() > 4.0,
                    "{name}: '{l}' at {r:?} is not wholly on screen"
                );
            }
        };
        visible(
            &h,
            &[
                "Start",
                "Reset",
                "Front trajectories (replayed)",
                "Pareto front",
            ],
        );
        shoot(&mut h, "evolution");

        let key = h.state().evolution.view.global_front()[0].key;
        h.state_mut().push(Command::select(key));
        show(&mut h, Tab::Replay);
        if let Some(r) = h.state_mut().replay.shown.as_mut() {
            r.playing = false;
            r.cursor = 100;
        }
        h.step();
        h.step();
        visible(
            &h,
            &[
                "hand-written",
                "Replay baseline avoider",
                "Replay selected",
                "Play replay",
                "Sensors",
            ],
        );
        shoot(&mut h, "replay");

        in_editor(
            &mut h,
            &repo("mazes/s-maze.json").display().to_string(),
            "Open",
            2,
        );
        // The status names the file opened: say it as the repository-relative
        // path so that the snapshot does not depend on where the checkout is.
        h.state_mut().editor.path = "mazes/s-maze.json".to_owned();
        let opened = h.state().editor.status.clone();
        let root = format!("{}/", env!("CARGO_MANIFEST_DIR"));
        h.state_mut().editor.status = opened.replace(&root, "");
        h.step();
        h.step();
        visible(&h, &["New", "Open", "Save", "Undo", "name"]);
        shoot(&mut h, "editor");

        show(&mut h, Tab::Evaluate);
        h.get_by_label(rf_homing::frontend::gui::panels::evaluate::EVALUATE_LABEL)
            .click();
        h.step();
        run_until(&mut h, "the evaluation", |a| a.evaluate.job.is_none());
        // The heading says how long it took: not the same twice, so not in the snapshot.
        h.state_mut()
            .evaluate
            .shown
            .as_mut()
            .expect("shown")
            .wall_time_secs = 0.0;
        h.step();
        h.step();
        visible(
            &h,
            &[
                "the front (3)",
                "s-maze",
                "editor's maze",
                "more mazes",
                "trials per maze",
                "evaluation seed",
                rf_homing::frontend::gui::panels::evaluate::EVALUATE_LABEL,
                "Per maze",
                "trials in",
            ],
        );
        h.snapshot(format!("layout_{name}_evaluate"));
        snapshots.extend_harness(&mut h);
    }
    snapshots.unwrap();
}

#[test]
fn the_evaluate_tab_tests_a_loaded_front_in_chosen_mazes_as_the_evaluate_command_does() {
    use rf_homing::frontend::gui::evaluate::EvaluateTarget;
    use rf_homing::frontend::gui::panels::evaluate::EVALUATE_LABEL;
    use rf_homing::model::evo::RunControl;
    use rf_homing::session::evaluate::Evaluation;

    let (_, mut h) = with_results_folder("evaluate", &[]);
    assert!(!h.state().evolution.view.all_fronts().is_empty());
    show(&mut h, Tab::Evaluate);
    // Nothing evaluated yet: the tab explains itself; the front is the default target.
    assert!(
        h.query_by_label_contains("robustness protocol on controllers you already have")
            .is_some()
    );
    assert_eq!(h.state().settings.eval_target, EvaluateTarget::Front);
    // As `rf-homing evaluate` on the folder: its own test — the tiny experiment's trials (1),
    // seed (7), time limit (6 s) and test mazes (the arena and the O-maze).
    assert_eq!(
        (
            h.state().settings.eval_trials,
            h.state().settings.eval_seed,
            h.state().settings.eval_time_limit_secs
        ),
        (1, 7, Some(6.0))
    );
    assert_eq!(h.state().settings.eval_mazes, ["arena", "o-maze"]);
    h.get_by_label("arena").click(); // untick
    h.step();
    h.get_by_label("t-maze").click(); // tick
    h.step();
    h.get_by_label("one time limit").click(); // each maze's own limit
    h.step();
    assert_eq!(h.state().settings.eval_time_limit_secs, None);
    h.get_by_label("editor's maze").click(); // the editor's blank arena joins
    h.step();
    assert_eq!(
        h.state().settings.eval_mazes,
        ["o-maze", "t-maze", "(editor)"]
    );
    // A folder of mazes joins them by name, sorted.
    let folder = std::env::temp_dir().join("rf-homing-gui-evaluate-mazes");
    let _ = std::fs::remove_dir_all(&folder);
    std::fs::create_dir_all(&folder).unwrap();
    for m in ["mixed-20261214-0.json", "mixed-20261214-1.json"] {
        std::fs::copy(repo("mazes/held-out").join(m), folder.join(m)).unwrap();
    }
    h.state_mut().settings.eval_extra_mazes = folder.display().to_string();
    h.state_mut().settings.eval_trials = 2;
    h.step();
    h.get_by_label(EVALUATE_LABEL).click();
    h.step();
    assert!(
        h.state().evaluate.job.is_some() || h.state().evaluate.shown.is_some(),
        "the evaluation started: {:?}",
        h.state().evaluate.error
    );
    run_until(&mut h, "the evaluation", |a| a.evaluate.job.is_none());
    let shown = h
        .state()
        .evaluate
        .shown
        .clone()
        .unwrap_or_else(|| panic!("an evaluation was shown: {:?}", h.state().evaluate.error));
    assert!(!shown.interrupted);

    // The same controllers, mazes, trials and seed through the library give the same numbers.
    let controllers: Vec<_> = h
        .state()
        .evolution
        .view
        .all_fronts()
        .into_iter()
        .map(|c| (c.clone(), String::new()))
        .collect();
    let config = &h.state().settings.config;
    let direct = Evaluation {
        controllers: controllers.clone(),
        mazes: shown.mazes.clone(),
        trials: 2,
        seed: 7,
        noise: config.noise,
        stride_steps: config.episode.trajectory_stride_steps,
        threads: 1,
    }
    .run(None, None, &RunControl::default(), |_| {})
    .expect("evaluate");
    assert_eq!(shown.results.per_maze, direct.results.per_maze);
    assert_eq!(shown.results.per_controller, direct.results.per_controller);
    let stems: Vec<&str> = shown.mazes.iter().map(|m| m.stem.as_str()).collect();
    assert_eq!(
        stems,
        [
            "o-maze",
            "t-maze",
            // The editor's maze goes by its own name.
            "my-maze",
            "mixed-20261214-0",
            "mixed-20261214-1"
        ]
    );
    assert_eq!(
        shown.results.trials.len(),
        controllers.len() * stems.len() * 2
    );
    // The tables are on screen: one row per maze, the paper's names; the heading says what
    // produced them.
    h.step();
    assert!(
        h.query_by_label_contains(
            "5 mazes · 2 trials per controller and maze · seed 7 · each maze's own time limit"
        )
        .is_some()
    );
    for row in [
        "Maze O",
        "Maze T",
        "my-maze",
        "mixed-20261214-1",
        "Per maze",
        "Per controller (every maze)",
    ] {
        assert!(
            h.query_all_by_label(row).next().is_some(),
            "'{row}' in the evaluate tab"
        );
    }
    // The heading says how long it took: not the same twice, so not in the snapshot.
    h.state_mut()
        .evaluate
        .shown
        .as_mut()
        .unwrap()
        .wall_time_secs = 0.0;
    h.step();
    h.snapshot("evaluate_tab");
    save_screenshot(&mut h, "evaluate");
    // The trials' paths are drawn once and reused while nothing changes; another maze is
    // drawn anew.
    let drawn = h.state().evaluate.raster.rasterised;
    assert!(drawn > 0, "the trials' view was drawn");
    h.run_steps(5);
    assert_eq!(
        h.state().evaluate.raster.rasterised,
        drawn,
        "idle frames redraw nothing"
    );
    h.state_mut().evaluate.maze_shown = 1;
    h.step();
    assert_eq!(
        h.state().evaluate.raster.rasterised,
        drawn + 1,
        "another maze is drawn"
    );
    h.state_mut().evaluate.maze_shown = 0;
    h.step();

    // Save report writes what `rf-homing evaluate --out` writes; never over earlier results.
    let saved = std::env::temp_dir().join(format!("rf-homing-gui-saved-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&saved);
    h.state_mut().settings.eval_save_path = saved.display().to_string();
    h.step();
    h.get_by_label(rf_homing::frontend::gui::panels::evaluate::SAVE_LABEL)
        .click();
    h.step();
    h.step();
    let summary: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(saved.join("summary.json")).expect("summary.json"),
    )
    .expect("JSON");
    let per_maze: Vec<rf_homing::experiment::robustness::MazeSummary> =
        serde_json::from_value(summary["robustness_summary"].clone()).expect("per maze");
    assert_eq!(per_maze, shown.results.per_maze);
    assert!(saved.join("REPORT.md").is_file());
    assert!(h.state().evaluate.saved.is_some());
    h.get_by_label(rf_homing::frontend::gui::panels::evaluate::SAVE_LABEL)
        .click();
    h.step();
    h.step();
    let e = h.state().evaluate.error.clone().expect("refused");
    assert!(e.contains("already holds files"), "{e}");
    let _ = std::fs::remove_dir_all(&saved);
    h.state_mut().evaluate.error = None;
    h.state_mut().evaluate.saved = None;
    h.step();

    // Scrolling an open maze list that lies over the trials' view scrolls the list, not the
    // view; with the list closed, the same scroll there zooms the view.
    click(&mut h, "trials in", 2);
    let item = h
        .query_all_by_label("mixed-20261214-1")
        .last()
        .expect("the list's last maze")
        .rect()
        .center();
    let wheel = |h: &mut Harness<'static, WorkbenchApp>| {
        h.event(egui::Event::PointerMoved(item));
        h.step();
        h.event(egui::Event::MouseWheel {
            unit: egui::MouseWheelUnit::Point,
            delta: Vec2::new(0.0, -60.0),
            phase: egui::TouchPhase::Move,
            source: egui::MouseWheelSource::Wheel,
            modifiers: egui::Modifiers::NONE,
        });
        for _ in 0..10 {
            h.step();
        }
    };
    let zoom = h.state().evaluate.canvas.zoom;
    wheel(&mut h);
    assert_eq!(
        h.state().evaluate.canvas.zoom,
        zoom,
        "the list took the scroll"
    );
    h.key_press(egui::Key::Escape);
    h.step();
    h.step();
    wheel(&mut h);
    assert_ne!(
        h.state().evaluate.canvas.zoom,
        zoom,
        "the view zooms without the list"
    );
    h.state_mut().evaluate.canvas = Default::default();
    h.step();

    // Two mazes of one name would share a table row: refused, named.
    h.state_mut().settings.eval_extra_mazes = repo("mazes/o-maze.json").display().to_string();
    h.get_by_label(EVALUATE_LABEL).click();
    h.step();
    h.step();
    let e = h.state().evaluate.error.clone().expect("an error");
    assert!(e.contains("two mazes are named 'o-maze'"), "{e}");

    // A maze that does not exist is refused, named, and the results shown stay.
    h.state_mut().settings.eval_extra_mazes = "mazes/no-such-maze.json".to_owned();
    h.get_by_label(EVALUATE_LABEL).click();
    h.step();
    h.step();
    let e = h.state().evaluate.error.clone().expect("an error");
    assert!(e.contains("no-such-maze"), "{e}");
    assert!(h.state().evaluate.shown.is_some());

    // The selected controller alone.
    h.state_mut().settings.eval_extra_mazes.clear();
    let key = h.state().evolution.view.global_front()[0].key;
    h.state_mut().push(Command::select(key));
    show(&mut h, Tab::Evaluate);
    click(&mut h, "the selected one", 1);
    // One time limit for every maze, as --time-limit.
    click(&mut h, "one time limit", 1);
    h.state_mut().settings.eval_time_limit_secs = Some(20.0);
    h.get_by_label(EVALUATE_LABEL).click();
    h.step();
    run_until(&mut h, "the evaluation", |a| a.evaluate.job.is_none());
    let shown = h.state().evaluate.shown.clone().expect("shown");
    assert_eq!(shown.results.per_controller.len(), 1);
    assert_eq!(shown.results.per_controller[0].controller, key);
    assert!(
        shown.mazes.iter().all(|m| m.maze.time_limit_secs == 20.0),
        "every maze under the one limit"
    );

    // A long evaluation counts its trials, and Stop ends it between two batches: the mazes
    // it never reached show no rate.
    h.get_by_label("the front (3)").click();
    h.state_mut().settings.eval_trials = 1_000;
    h.step();
    h.get_by_label(EVALUATE_LABEL).click();
    h.step();
    let total = h
        .state()
        .evaluate
        .job
        .as_ref()
        .expect("running")
        .total_trials;
    assert_eq!(total, 3 * h.state().settings.eval_mazes.len() * 1_000);
    run_until(&mut h, "the first batch", |a| {
        a.evaluate.job.as_ref().is_none_or(|j| j.done_trials() > 0)
    });
    h.step();
    assert!(
        h.query_by_label_contains(&format!("of {total} trials"))
            .is_some(),
        "the count is shown"
    );
    click(&mut h, "Stop evaluation", 1);
    run_until(&mut h, "the stop", |a| a.evaluate.job.is_none());
    let shown = h.state().evaluate.shown.clone().expect("shown");
    assert!(shown.interrupted, "stopped before the end");
    assert!(shown.results.trials.len() < total);
    let untried = shown
        .results
        .per_maze
        .iter()
        .filter(|m| m.trials == 0)
        .count();
    assert!(untried > 0, "the last mazes were never reached");
}

#[test]
fn a_recurrent_run_in_generated_mazes_shows_its_sample_and_draws_its_memory_and_direct_links() {
    use rf_homing::experiment::config::GeneratedTraining;
    use rf_homing::model::brain::NetworkKind;

    // Tall enough for the network's caption under the sensors, unscrolled.
    let mut h = harness_sized(tiny_launch(2), Vec2::new(1280.0, 1400.0));
    {
        let config = &mut h.state_mut().settings.config;
        config.controller.kind = NetworkKind::Recurrent;
        config.controller.direct_links = true;
        config.runs = 1;
        config.robustness.enabled = false;
        // Generated mazes need the time their ways take (the spec's own limit).
        config.episode.time_limit_secs = None;
        config.evolution.generated = Some(GeneratedTraining {
            count: 3,
            resample_every: 1,
            spec: Default::default(),
            families: Vec::new(),
        });
    }
    h.step();
    click(&mut h, "Start", 1);
    run_until(&mut h, "the run", |a| {
        a.evolution.status.starts_with("Finished") || a.error.is_some()
    });
    assert_eq!(h.state().error, None);
    let sample = h
        .state()
        .evolution
        .view
        .current_sample()
        .expect("a sample of generated mazes");
    assert_eq!(sample.mazes.len(), 3);
    let caption = "run 0 generation 2: also trained in 3 generated mazes";
    assert!(
        h.query_by_label(caption).is_some(),
        "the strip of generated mazes is drawn above the trajectories"
    );
    // Under the trajectories, within the maze view's place.
    let strip = h.get_by_label(caption).rect();
    let place = h
        .state()
        .evolution_drawn
        .as_ref()
        .expect("drawn")
        .layout
        .maze;
    assert!(
        place.contains_rect(strip) && strip.top() > place.center().y,
        "{strip:?} in the lower part of {place:?}"
    );

    let key = h.state().evolution.view.global_front()[0].key;
    h.state_mut().push(Command::select(key));
    show(&mut h, Tab::Replay);
    h.step();
    if let Some(r) = h.state_mut().replay.shown.as_mut() {
        r.playing = false;
    }
    h.step();
    h.step();
    // The caption names the kind and counts the memory's links: the non-zero weights between
    // switched-on neurons, counted here from the network itself.
    let selected = h.state().evolution.selected.clone().expect("selected");
    let on = selected.score.hidden_neurons;
    let caption = format!("recurrent network: {on} of 15 hidden neurons switched on");
    assert!(
        h.query_by_label_contains(&caption).is_some(),
        "'{caption}' under the network"
    );
    let net = &selected.network;
    let active: Vec<usize> = (0..15).filter(|&k| net.is_active(k)).collect();
    let nonzero = active
        .iter()
        .flat_map(|&to| active.iter().map(move |&from| (to, from)))
        .filter(|&(to, from)| net.weight_recurrent(to, from).is_some_and(|w| w != 0.0))
        .count();
    // And its direct input → output links, counted the same way.
    let direct = (0..rf_homing::model::ann::NUM_OUTPUTS)
        .flat_map(|o| (0..rf_homing::model::ann::NUM_INPUTS).map(move |i| (o, i)))
        .filter(|&(o, i)| net.weight_direct(o, i).is_some_and(|w| w != 0.0))
        .count();
    for (count, links, evolved, drawn) in [
        (
            nonzero,
            "recurrent links",
            "an evolved recurrent network has memory",
            "every link between switched-on neurons is drawn",
        ),
        (
            direct,
            "direct input-to-output links",
            "evolved direct links",
            "every direct link is drawn",
        ),
    ] {
        assert!(count > 0, "{evolved}");
        let links = format!("{count} {links}");
        assert!(
            h.query_by_label_contains(&links).is_some(),
            "{drawn}: '{links}'"
        );
    }
    save_screenshot(&mut h, "replay-recurrent-direct-links");
}

/// Scrolls the panel until the widget labelled `label` is in view (below the fold at 800 px)
/// and stops moving (egui animates the scroll).
fn scroll_to(h: &mut Harness<'static, WorkbenchApp>, label: &str) {
    h.get_by_label(label).scroll_to_me();
    // The animation may start a frame late: wait for a few still frames in a row.
    let (mut rect, mut still) = (Rect::NOTHING, 0);
    for _ in 0..120 {
        h.step();
        let now = h.get_by_label(label).rect();
        still = if now == rect { still + 1 } else { 0 };
        if still >= 5 {
            return;
        }
        rect = now;
    }
    panic!("{label} keeps moving");
}

/// Types `text` into the numeric field labelled `label`, scrolled into view and focused first,
/// and ends the edit with Enter.
fn type_in_view(h: &mut Harness<'static, WorkbenchApp>, label: &str, text: &str) {
    scroll_to(h, label);
    h.get_by_label(label).focus();
    h.step();
    h.step();
    h.event(egui::Event::Text(text.to_owned()));
    h.step();
    h.key_press(egui::Key::Enter);
    h.step();
    h.step();
}

/// Clicks the widget labelled `label`, scrolled into view first (as assistive technology
/// does: a pointer click lands where the scroll animation left the widget a frame before).
fn click_in_view(h: &mut Harness<'static, WorkbenchApp>, label: &str) {
    scroll_to(h, label);
    h.get_by_label(label).click_accesskit();
    h.step();
    h.step();
}

/// The settings beyond the paper: switched on in the panel they take `generalise-pde.toml`'s
/// values, Start accepts them, Save TOML writes them and Load TOML reads them back; a loaded
/// configuration's extras show on the closed section's header.
#[test]
fn the_settings_beyond_the_paper_switch_on_save_and_load() {
    let mut h = harness(tiny_launch(3));
    // Saved to a file of its own, never over the tiny experiment's; a fixed name (like the
    // results folders' here), since its path shows in the screenshot.
    let path = std::env::temp_dir().join("rf-homing-gui-beyond.toml");
    let _ = std::fs::remove_file(&path);
    h.state_mut().settings.config_path = path.display().to_string();
    h.step();
    assert!(h.query_by_label("network").is_none(), "closed by default");
    click(&mut h, "Beyond the paper (0 on)", 1);
    click_in_view(&mut h, "network");
    click(&mut h, "recurrent", 1);
    for l in ["novelty", "generated mazes", "validation"] {
        click_in_view(&mut h, l);
        h.step();
    }
    h.step();
    let mut generalise = rf_homing::experiment::config::ExperimentConfig::generalise_pde();
    // Its periods, clamped to the tiny experiment's 3 generations.
    let generations = 3;
    assert_eq!(h.state().settings.config.generations, generations);
    generalise
        .evolution
        .generated
        .as_mut()
        .unwrap()
        .resample_every = generations;
    generalise
        .evolution
        .validation
        .as_mut()
        .unwrap()
        .hall_of_fame_every = generations;
    {
        let cfg = &h.state().settings.config;
        assert_eq!(cfg.controller.kind, generalise.controller.kind);
        assert_eq!(cfg.novelty, generalise.novelty);
        assert_eq!(cfg.evolution.generated, generalise.evolution.generated);
        assert_eq!(cfg.evolution.validation, generalise.evolution.validation);
    }
    assert!(h.query_by_label("Beyond the paper (4 on)").is_some());
    click_in_view(&mut h, "direct links");
    assert!(h.state().settings.config.controller.direct_links);
    assert!(h.query_by_label("Beyond the paper (5 on)").is_some());
    // The bonus's measure shows with a bonus.
    assert!(h.query_by_label("progress measure").is_none());
    type_in_view(&mut h, "progress bonus", "300");
    assert_eq!(h.state().settings.config.evolution.progress_bonus, 300.0);
    click_in_view(&mut h, "progress measure");
    click(&mut h, "over time", 2);
    assert_eq!(
        h.state().settings.config.evolution.progress_measure,
        rf_homing::experiment::config::ProgressMeasure::OverTime
    );
    assert!(h.query_by_label("Beyond the paper (7 on)").is_some());
    save_screenshot(&mut h, "settings-beyond-the-paper");
    // A terse label explains itself on hover, as its widget does; so does the paper's grid.
    for (label, says) in [
        (
            "training mazes as a guard",
            "the arena's guard: a controller's validation success",
        ),
        (
            "seed",
            "every run's seed, noise and generated maze derive from it",
        ),
    ] {
        scroll_to(&mut h, label);
        h.get(By::new().role(egui::accesskit::Role::Label).value(label))
            .hover();
        // egui waits a moment before it shows a tooltip.
        for _ in 0..60 {
            h.step();
        }
        assert!(
            h.query_by_label_contains(says).is_some(),
            "the {label} label's hover text"
        );
    }
    // The rows of what is on show, bounded as the validation bounds them.
    type_in_view(&mut h, "per evaluation", "99");
    assert_eq!(
        h.state()
            .settings
            .config
            .evolution
            .generated
            .as_ref()
            .map(|g| g.count),
        Some(*bounds::GENERATED_MAZES.end())
    );
    type_in_view(&mut h, "validation mazes", "3");
    type_in_view(&mut h, "per evaluation", "2");
    type_in_view(&mut h, "hall of fame every (generations)", "1");
    // The tiny experiment's 6-s episodes are too short for any generated maze: Start says
    // so, naming the settings and the remedy; with 30 s it accepts them (its 3 generations,
    // a hall of fame of every one).
    click_in_view(&mut h, "Start");
    let err = h.state().error.clone().expect("refused");
    assert!(
        err.starts_with("the experiment settings: evolution.generated.spec: ")
            && err.contains("raise time_limit_secs"),
        "{err}"
    );
    click_in_view(&mut h, "dismiss");
    type_in_view(&mut h, "time limit s", "30");
    click_in_view(&mut h, "Start");
    assert_eq!(h.state().error, None);
    click_in_view(&mut h, "Stop");
    run_until(&mut h, "the worker to stop", |app| !app.is_running());
    // More families of generated mazes are edited in the file; the panel says they are there
    // (and they are saved and loaded back with the rest).
    if let Some(g) = h.state_mut().settings.config.evolution.generated.as_mut() {
        g.families = vec![common::maze_family(1, MazeKind::Partitions, 2.0, 1.0)];
    }
    // And so are the validation mazes' families.
    if let Some(v) = h.state_mut().settings.config.evolution.validation.as_mut() {
        v.families = vec![common::maze_family(2, MazeKind::default(), 1.5, 1.5)];
    }
    h.step();
    let families = "1 × partitions, 2 × 1 m";
    scroll_to(&mut h, families);
    assert!(
        h.query_by_label(families).is_some(),
        "the families beside the first spec"
    );
    let validation_families = "2 × mixed, 1.5 × 1.5 m";
    scroll_to(&mut h, validation_families);
    assert!(
        h.query_by_label(validation_families).is_some(),
        "the validation families beside the validation count"
    );
    // Which controllers the tests take: the global front alone, saved and loaded with the rest.
    click_in_view(&mut h, "tested controllers");
    click(&mut h, "the global front", 2);
    let tested = h.state().settings.config.robustness.controllers;
    assert_eq!(tested.name(), "global");
    assert!(h.query_by_label("Beyond the paper (8 on)").is_some());
    // Saved and loaded back as they are.
    click_in_view(&mut h, "Save TOML");
    // Said where the buttons are, with the whole path.
    let said = format!("Saved {}", path.display());
    scroll_to(&mut h, &said);
    assert!(
        h.get_by_label(&said).rect().top() >= h.get_by_label("Save TOML").rect().bottom(),
        "under the buttons"
    );
    let saved = h.state().settings.config.clone();
    let text = std::fs::read_to_string(&path).expect("saved");
    assert!(
        text.contains("kind = \"recurrent\"")
            && text.contains("direct_links = true")
            && text.contains("[novelty]")
            && text.contains("[[evolution.generated.families]]")
            && text.contains("[[evolution.validation.families]]")
            && text.contains("controllers = \"global\""),
        "{text}"
    );
    h.state_mut().settings.config = rf_homing::experiment::config::ExperimentConfig::paper();
    h.step();
    assert!(h.query_by_label("Beyond the paper (0 on)").is_some());
    click_in_view(&mut h, "Load TOML");
    h.step();
    // Those settings were saved to no file: asked first.
    click(&mut h, "Load anyway", 3);
    assert_eq!(h.state().error, None);
    assert_eq!(h.state().settings.config, saved);
    // Switched off again: the paper's settings.
    click_in_view(&mut h, "network");
    click(&mut h, "feed-forward", 1);
    for l in ["novelty", "generated mazes", "validation"] {
        click_in_view(&mut h, l);
        h.step();
    }
    type_in_view(&mut h, "progress bonus", "0");
    click_in_view(&mut h, "tested controllers");
    click(&mut h, "every run's front", 2);
    h.step();
    let cfg = &h.state().settings.config;
    assert_eq!(cfg.robustness.controllers.name(), "runs");
    assert!(cfg.controller.is_paper() && cfg.novelty.is_none());
    assert!(cfg.evolution.generated.is_none() && cfg.evolution.validation.is_none());
    assert!(h.query_by_label("per evaluation").is_none());
    assert!(h.query_by_label("Beyond the paper (0 on)").is_some());
}

/// A live run whose front is chosen on validation: a member from an earlier generation's front
/// (the hall of fame) carries no episodes of its own, so its path is driven once more in the
/// evolution maze and the view says so; the members from the last population keep theirs.
#[test]
fn a_validated_front_draws_every_chosen_controllers_path() {
    // Seed 14: run 0's front takes id 6 from the initial population's front.
    let launch = Launch {
        config: Some(repo("tests/data/tiny-validation.toml")),
        overrides: Overrides {
            seed: Some(14),
            ..Overrides::default()
        },
        ..Launch::default()
    };
    let mut h = harness(launch);
    h.step();
    click(&mut h, "Start", 1);
    run_until(&mut h, "the run", |a| {
        a.evolution.status.starts_with("Finished") || a.error.is_some()
    });
    // The hall-of-fame members' paths are driven on a thread of their own.
    run_until(&mut h, "the trajectories", |a| {
        !a.evolution.is_replaying_trajectories()
    });
    h.step();
    assert_eq!(h.state().error, None);
    let view = &h.state().evolution.view;
    let hall_member = view
        .front_of(0)
        .iter()
        .find(|c| c.key.id == 6)
        .expect("the hall-of-fame member is chosen");
    assert!(hall_member.generation < 3, "{}", hall_member.generation);
    for c in view.all_fronts() {
        assert!(!c.trajectory().is_empty(), "{} has a path", c.key);
    }
    assert!(view.trajectories_replayed);
    assert!(h.query_by_label("Front trajectories (replayed)").is_some());
}

/// Every shape of the last frame, with the clip rectangle it was drawn under.
fn drawn_shapes(h: &Harness<'static, WorkbenchApp>) -> Vec<(Rect, egui::Shape)> {
    fn flatten(clip: Rect, shape: &egui::Shape, out: &mut Vec<(Rect, egui::Shape)>) {
        match shape {
            egui::Shape::Vec(shapes) => shapes.iter().for_each(|s| flatten(clip, s, out)),
            s => out.push((clip, s.clone())),
        }
    }
    let mut out = Vec::new();
    for c in &h.output().shapes {
        flatten(c.clip_rect, &c.shape, &mut out);
    }
    out
}

#[test]
fn the_plots_axis_titles_are_drawn_whole_f2_is_numbered_and_the_key_shows_each_runs_colour() {
    let dir = results_folder("axis-titles", &["--runs", "3"]);
    // At the smallest size, where F2's neurons lie too close together to number each.
    let mut h = harness_sized(Launch::default(), Vec2::new(800.0, 600.0));
    load_folder(&mut h, &dir);
    h.run_steps(2);
    let shapes = drawn_shapes(&h);
    let texts: Vec<(Rect, egui::epaint::TextShape)> = shapes
        .iter()
        .filter_map(|(clip, s)| match s {
            egui::Shape::Text(t) => Some((*clip, t.clone())),
            _ => None,
        })
        .collect();
    // egui_plot draws the y-axis titles rotated, left of their plots.
    for title in [
        "F1 (homing fitness, maximised)",
        "hidden neurons (F2, minimised)",
        "best F1",
        "hypervolume",
        "generation",
    ] {
        let (clip, t) = texts
            .iter()
            .find(|(_, t)| t.galley.text() == title)
            .unwrap_or_else(|| panic!("the axis title {title:?} was drawn"));
        let drawn = t.visual_bounding_rect();
        assert!(
            clip.expand(0.5).contains_rect(drawn),
            "the axis title {title:?} at {drawn:?} is cut by its clip {clip:?}"
        );
    }
    // F2 counts neurons: its axis numbers each fifth at least (egui_plot's own only 0 and 10).
    let frame = *pareto_transform(&h).frame();
    for n in ["0", "5", "10", "15"] {
        assert!(
            texts.iter().any(|(_, t)| t.galley.text() == n
                && t.pos.y >= frame.bottom()
                && frame.x_range().contains(t.pos.x)),
            "the F2 axis is numbered {n}"
        );
    }
    // The key's dots for the runs' fronts and the population are in the runs' colours.
    for (entry, alpha) in [("runs' fronts", 255), ("population members", 90)] {
        let key = h.get_by_label(entry).rect();
        let fills: Vec<egui::Color32> = shapes
            .iter()
            .filter_map(|(_, s)| match s {
                egui::Shape::Circle(c) if key.contains(c.center) => Some(c.fill),
                _ => None,
            })
            .collect();
        let want: Vec<egui::Color32> = (0..3)
            .map(|run| {
                let [r, g, b] = rf_homing::output::style::run_color(run);
                egui::Color32::from_rgba_unmultiplied(r, g, b, alpha)
            })
            .collect();
        assert_eq!(fills, want, "the key of {entry:?} shows each run's colour");
    }
}

// ---- Issue 29: the workbench never loses work -------------------------------------------

/// An eframe storage in memory: what the window writes when it closes and reads when it
/// opens again.
#[derive(Default)]
struct MemoryStorage(std::collections::HashMap<String, String>);

impl eframe::Storage for MemoryStorage {
    fn get_string(&self, key: &str) -> Option<String> {
        self.0.get(key).cloned()
    }
    fn set_string(&mut self, key: &str, value: String) {
        self.0.insert(key.to_owned(), value);
    }
    fn remove_string(&mut self, key: &str) {
        self.0.remove(key);
    }
    fn flush(&mut self) {}
}

/// A fresh folder for one test's files.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("rf-homing-gui-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A scratch folder `name` with a copy of the bundled maze `stem` as `file_name`: the folder,
/// the copy and its text.
fn copied_maze(name: &str, stem: &str, file_name: &str) -> (PathBuf, PathBuf, String) {
    let dir = scratch(name);
    let file = dir.join(file_name);
    std::fs::copy(repo(&format!("mazes/{stem}.json")), &file).unwrap();
    let text = std::fs::read_to_string(&file).unwrap();
    (dir, file, text)
}

/// Closes the window and opens it again on what it remembered, as a relaunch does.
fn relaunch(h: &mut Harness<'static, WorkbenchApp>) -> Harness<'static, WorkbenchApp> {
    let mut storage = MemoryStorage::default();
    eframe::App::save(h.state_mut(), &mut storage);
    let mut h = Harness::builder()
        .with_size(Vec2::new(1280.0, 800.0))
        .build_eframe(move |_cc| WorkbenchApp::new(Launch::default(), Some(&storage)));
    h.step();
    h
}

#[test]
fn issue_29_the_editor_brings_its_maze_back_with_its_file_and_save_never_wipes_the_file() {
    let (dir, file, on_disk) = copied_maze("editor-relaunch", "s-maze", "walls.json");
    let mut h = harness(Launch::default());
    in_editor(&mut h, &file.display().to_string(), "Open", 2);
    let opened = h.state().editor.maze.clone();
    assert!(!opened.obstacles.is_empty());
    let mut h = relaunch(&mut h);
    // The maze comes back with its file (a file without its maze would be saved blank).
    assert_eq!(h.state().editor.path, file.display().to_string());
    assert_eq!(
        h.state().editor.maze,
        opened,
        "the editor shows the file's maze"
    );
    assert!(!h.state().editor.is_dirty());
    // Save now writes what the file holds: nothing is lost.
    show(&mut h, Tab::Editor);
    click(&mut h, "Save", 3);
    let saved = rf_homing::model::maze::Maze::load(&file).expect("still a maze");
    assert_eq!(saved.obstacles, opened.obstacles, "the obstacles are kept");
    // An edit is remembered too, still unsaved, and the file is untouched by the relaunch.
    h.state_mut().editor.maze.arena.width_m = 1.7;
    h.step();
    let h = relaunch(&mut h);
    assert_eq!(h.state().editor.maze.arena.width_m, 1.7);
    assert!(h.state().editor.is_dirty(), "the edit is still unsaved");
    assert_eq!(
        rf_homing::model::maze::Maze::load(&file).unwrap().arena,
        rf_homing::model::maze::Maze::from_json_str(&on_disk, &file)
            .unwrap()
            .arena
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn issue_29_saving_over_a_maze_the_editor_did_not_open_asks_first() {
    let (dir, other, before) = copied_maze("editor-overwrite", "o-maze", "other.json");
    let mut h = harness(Launch::default());
    // The blank maze, never loaded from that file: Save asks before replacing the O-maze.
    in_editor(&mut h, &other.display().to_string(), "Save", 3);
    assert_eq!(
        std::fs::read_to_string(&other).unwrap(),
        before,
        "the file is not overwritten unasked"
    );
    assert!(
        h.query_by_label_contains("already holds the maze 'o-maze'")
            .is_some(),
        "the editor says what is there"
    );
    click(&mut h, "Cancel", 2);
    assert_eq!(std::fs::read_to_string(&other).unwrap(), before);
    // Asked again and told to go ahead, it writes.
    click(&mut h, "Save", 3);
    click(&mut h, "Overwrite", 3);
    let saved = rf_homing::model::maze::Maze::load(&other).unwrap();
    assert!(
        saved.obstacles.is_empty(),
        "the blank maze was written when asked"
    );
    // Now the editor's own file: Save again writes without asking.
    h.state_mut().editor.maze.arena.width_m = 1.2;
    h.step();
    click(&mut h, "Save", 3);
    assert_eq!(
        rf_homing::model::maze::Maze::load(&other)
            .unwrap()
            .arena
            .width_m,
        1.2
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Puts a file back as it was when dropped (a test that could write over it must not leave
/// it changed, whatever happens).
struct Restore(PathBuf, Vec<u8>);

impl Drop for Restore {
    fn drop(&mut self) {
        if std::fs::read(&self.0).ok().as_deref() != Some(self.1.as_slice()) {
            std::fs::write(&self.0, &self.1).unwrap();
        }
    }
}

#[test]
fn issue_29_save_toml_keeps_the_loaded_files_comments_asks_before_overwriting_and_spares_the_bundled_files()
 {
    let dir = scratch("toml");
    let mine = dir.join("mine.toml");
    std::fs::copy(repo("tests/data/tiny.toml"), &mine).unwrap();
    let mut h = harness(Launch::default());
    h.state_mut().settings.config_path = mine.display().to_string();
    h.step();
    click(&mut h, "Load TOML", 2);
    assert_eq!(h.state().settings.config.seed, 7);
    h.state_mut().settings.config.seed = 8;
    h.step();
    scroll_to(&mut h, "Save TOML");
    h.get_by_label("Save TOML").click_accesskit();
    h.run_steps(3);
    let text = std::fs::read_to_string(&mine).unwrap();
    assert!(
        text.starts_with("# A tiny experiment for the tests and CI"),
        "the loaded file's comments are kept: {text}"
    );
    assert!(text.contains("seed = 8"), "{text}");
    let back = rf_homing::experiment::config::ExperimentConfig::load_file(&mine).unwrap();
    assert_eq!(back, h.state().settings.config);
    // Another file that exists, never loaded here: asked first, kept on Cancel.
    let theirs = dir.join("theirs.toml");
    std::fs::copy(repo("tests/data/tiny.toml"), &theirs).unwrap();
    let before = std::fs::read_to_string(&theirs).unwrap();
    save_toml_as(&mut h, theirs.display().to_string());
    assert_eq!(
        std::fs::read_to_string(&theirs).unwrap(),
        before,
        "not overwritten unasked"
    );
    click(&mut h, "Cancel", 2);
    assert_eq!(std::fs::read_to_string(&theirs).unwrap(), before);
    // The bundled experiment is never written by default.
    let bundled = repo("assets/experiments/paper.toml");
    let _restore = Restore(bundled.clone(), std::fs::read(&bundled).unwrap());
    let before = std::fs::read_to_string(&bundled).unwrap();
    let default_path = rf_homing::frontend::gui::settings::Settings::default().config_path;
    save_toml_as(&mut h, default_path.clone());
    assert_eq!(
        std::fs::read_to_string(&bundled).unwrap(),
        before,
        "Save TOML with the default path ({default_path}) left the bundled paper.toml alone"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Types `text` into the text field labelled `label` (after what it holds).
fn type_text(h: &mut Harness<'static, WorkbenchApp>, label: &str, text: &str) {
    h.get_by_label(label).focus();
    h.run_steps(2);
    h.event(egui::Event::Text(text.to_owned()));
    h.run_steps(2);
    h.key_press(egui::Key::Escape);
    h.run_steps(2);
}

/// Asserts that the results folder `dir` holds what `reference` holds, as `tests/faults.rs`
/// compares them: the history, the summary but for its wall time, and every controller file
/// the reference has (a folder stopped and resumed keeps the files of the front it was
/// stopped with beside them).
fn assert_same_results(dir: &std::path::Path, reference: &std::path::Path) {
    let read = |d: &std::path::Path, f: &str| {
        std::fs::read_to_string(d.join(f)).unwrap_or_else(|e| panic!("{}/{f}: {e}", d.display()))
    };
    assert_eq!(read(dir, "history.csv"), read(reference, "history.csv"));
    let summary = |d: &std::path::Path| {
        let mut s: serde_json::Value = serde_json::from_str(&read(d, "summary.json")).unwrap();
        s["wall_time_secs"] = serde_json::Value::Null;
        s
    };
    assert_eq!(summary(dir), summary(reference));
    let mut names: Vec<String> = std::fs::read_dir(reference.join("controllers"))
        .expect("controllers/")
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert!(!names.is_empty());
    for n in names {
        let c = format!("controllers/{n}");
        assert_eq!(read(dir, &c), read(reference, &c), "{c}");
    }
}

/// Shows the tab `tab` (one frame drawn).
fn show(h: &mut Harness<'static, WorkbenchApp>, tab: Tab) {
    h.state_mut().settings.tab = tab;
    h.step();
}

/// Saves the settings with Save TOML as `path` (typed into the settings' file field).
fn save_toml_as(h: &mut Harness<'static, WorkbenchApp>, path: String) {
    h.state_mut().settings.config_path = path;
    h.step();
    h.get_by_label("Save TOML").click_accesskit();
    h.run_steps(3);
}

/// The tiny experiment of `generations` generations in the window, its results folder typed
/// in as `folder`, not started yet.
fn window_evolving_into(
    generations: usize,
    folder: &std::path::Path,
) -> Harness<'static, WorkbenchApp> {
    let mut h = harness(tiny_launch(generations));
    h.step();
    type_text(&mut h, "results folder", &folder.display().to_string());
    h
}

#[test]
fn issue_29_an_experiment_evolved_in_the_window_is_a_results_folder_that_headless_mode_reads_and_resumes()
 {
    let dir = scratch("window-results");
    let in_window = dir.join("in-window");
    let mut h = window_evolving_into(3, &in_window);
    start_until(&mut h, "the end of the experiment", |app| {
        app.evolution.status.starts_with("Finished") || app.error.is_some()
    });
    assert_eq!(h.state().error, None);
    // What headless mode writes for the same experiment, file for file.
    let by_headless = dir.join("headless");
    let tiny = repo("tests/data/tiny.toml");
    common::succeeds(&mut common::headless(&tiny, &by_headless));
    assert_same_results(&in_window, &by_headless);
    // Nothing is lost by starting another: it is on disk.
    assert!(h.state().confirmation.is_none());
    // Loaded again, it is the same experiment.
    load_folder(&mut h, &in_window);
    assert_eq!(h.state().error, None);
    let files = std::fs::read_dir(in_window.join("controllers"))
        .unwrap()
        .count();
    assert_eq!(h.state().evolution.view.all_fronts().len(), files);

    // Stopped in the window, it resumes headless and ends as an uninterrupted run.
    let stopped = dir.join("stopped");
    let mut h = window_evolving_into(6, &stopped);
    start_until(&mut h, "two generations", |app| {
        app.evolution.view.generations_seen >= 4
    });
    h.get_by_label("Stop").click();
    run_until(&mut h, "the stop", |app| !app.is_running());
    assert!(stopped.join("checkpoint").join("experiment.json").is_file());
    common::succeeds(&mut common::resume(&stopped));
    let full = dir.join("full");
    common::succeeds(common::headless(&tiny, &full).args(["--generations", "6"]));
    assert_same_results(&stopped, &full);
    let _ = std::fs::remove_dir_all(&dir);
}

/// Asks the window to close, as its close button does.
fn request_close(h: &mut Harness<'static, WorkbenchApp>) {
    h.input_mut()
        .viewports
        .entry(egui::ViewportId::ROOT)
        .or_default()
        .events
        .push(egui::ViewportEvent::Close);
    h.step();
}

/// Whether the last frame told the window to stay open (or to close).
fn last_frame_sent(h: &Harness<'static, WorkbenchApp>, want: &egui::ViewportCommand) -> bool {
    h.output()
        .viewport_output
        .get(&egui::ViewportId::ROOT)
        .is_some_and(|v| v.commands.contains(want))
}

#[test]
fn issue_29_closing_the_window_asks_and_keeps_the_experiment_resumable_or_saved() {
    let dir = scratch("close");
    let folder = dir.join("evolving");
    let mut h = window_evolving_into(100_000, &folder);
    start_until(&mut h, "a generation", |app| {
        app.evolution.view.generations_seen >= 2
    });
    request_close(&mut h);
    assert!(
        last_frame_sent(&h, &egui::ViewportCommand::CancelClose),
        "the window stays open while evolution runs"
    );
    h.run_steps(2);
    let resume = format!("rf-homing --headless --resume {}", folder.display());
    assert!(
        h.query_by_label_contains(&resume).is_some(),
        "the question says how to go on"
    );
    h.get_by_label("Stop and close").click();
    run_until(&mut h, "the stop", |app| !app.is_running());
    h.run_steps(2);
    assert!(folder.join("checkpoint").join("experiment.json").is_file());
    assert!(folder.join("summary.json").is_file());

    // An experiment kept only in the window: closing asks, and Save results keeps it.
    let mut h = harness(tiny_launch(3));
    start_until(&mut h, "the end of the experiment", |app| {
        app.evolution.status.starts_with("Finished")
    });
    request_close(&mut h);
    assert!(last_frame_sent(&h, &egui::ViewportCommand::CancelClose));
    h.run_steps(2);
    assert!(
        h.query_by_label_contains("goes when the window closes")
            .is_some()
    );
    click(&mut h, "Cancel", 2);
    assert!(
        h.state().closing.is_none(),
        "the window stays, the question goes"
    );
    // The dialog fades out over a few frames, holding the input until it has gone.
    h.run_steps(5);
    let saved = dir.join("saved");
    type_text(&mut h, "results folder", &saved.display().to_string());
    assert_eq!(h.state().settings.results_path, saved.display().to_string());
    click(&mut h, "Save results", 3);
    assert_eq!(h.state().error, None);
    assert!(saved.join("summary.json").is_file() && saved.join("history.csv").is_file());
    request_close(&mut h);
    assert!(
        !last_frame_sent(&h, &egui::ViewportCommand::CancelClose),
        "saved: the window closes at once"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn issue_29_every_history_plot_numbers_its_y_axis_and_an_empty_one_starts_at_generation_0() {
    use rf_homing::experiment::generation::HistoryRow;
    use rf_homing::frontend::gui::layout::Lower;
    let mut h = harness(Launch::default());
    h.run_steps(2);
    let history_rect = |h: &Harness<'static, WorkbenchApp>| match h
        .state()
        .evolution_drawn
        .expect("drawn")
        .layout
        .lower
    {
        Lower::AllAtOnce { history, .. } => history,
        Lower::Tabbed { body, .. } => body,
    };
    let numbers = |h: &Harness<'static, WorkbenchApp>| -> Vec<f64> {
        let rect = history_rect(h);
        drawn_shapes(h)
            .into_iter()
            .filter_map(|(_, s)| match s {
                egui::Shape::Text(t) if rect.contains(t.pos) => {
                    t.galley.text().replace('\u{2212}', "-").parse::<f64>().ok()
                }
                _ => None,
            })
            .collect()
    };
    let empty = numbers(&h);
    assert!(
        empty.iter().all(|&v| v >= 0.0 && v.fract() == 0.0),
        "an empty plot starts at generation 0, in whole generations: {empty:?}"
    );
    // Two runs of 30 generations: hypervolume from 0 to 9,000, best F1 up to 400,
    // evaluations from 100,000 to 400,000.
    let mut view = rf_homing::frontend::gui::view::ExperimentView::default();
    for run in 0..2 {
        view.runs.entry(run).or_default().history = (0..=30)
            .map(|g| HistoryRow {
                run,
                generation: g,
                evaluations: 100_000 + 10_000 * g as u64,
                evaluations_this_generation: 10_000,
                children_dominating_parent: 0,
                best_f1: 50.0 + 11.0 * g as f64,
                front_size: 3,
                hypervolume: 300.0 * g as f64,
                front: Vec::new(),
                qd: None,
            })
            .collect();
    }
    view.touch();
    h.state_mut().evolution.view = view;
    h.run_steps(3);
    let drawn = numbers(&h);
    let count = |range: std::ops::Range<f64>| drawn.iter().filter(|v| range.contains(*v)).count();
    assert!(
        count(1_000.0..10_000.0) >= 2,
        "the hypervolume axis: {drawn:?}"
    );
    assert!(count(31.0..1_000.0) >= 2, "the best F1 axis: {drawn:?}");
    assert!(
        count(100_000.0..1e6) >= 2,
        "the evaluations axis: {drawn:?}"
    );
}

#[test]
fn issue_29_a_maze_that_failed_to_open_is_never_used_and_start_refuses_a_bad_maze_before_asking() {
    let mut h = harness(tiny_launch(3));
    in_editor(
        &mut h,
        "/nonexistent/rf-homing/no-such-maze.json",
        "Open",
        2,
    );
    assert!(h.state().editor.error.is_some(), "the failed open says so");
    h.get_by_label("Use for evolution").click();
    click(&mut h, "Add to robustness tests", 2);
    assert_eq!(h.state().settings.config.evolution.mazes, ["arena"]);
    assert_eq!(
        h.state().settings.config.robustness.mazes,
        ["arena", "o-maze"]
    );
    // A finished experiment, then Start with a maze that does not load: refused at once,
    // without first asking to discard the experiment.
    h.state_mut().settings.tab = Tab::Evolution;
    start_until(&mut h, "the end of the experiment", |app| {
        app.evolution.status.starts_with("Finished")
    });
    h.state_mut().settings.config.evolution.mazes =
        vec!["/nonexistent/rf-homing/no-such-maze.json".to_owned()];
    h.step();
    click(&mut h, "Start", 3);
    assert!(h.state().confirmation.is_none(), "nothing to ask about");
    let e = h.state().error.clone().expect("refused");
    assert!(e.contains("no-such-maze"), "{e}");
    assert!(
        h.state().evolution.view.generations_seen > 0,
        "the experiment is kept"
    );
}

#[test]
fn issue_29_the_editors_maze_goes_by_its_own_name_in_replay_and_in_the_evaluate_tables() {
    let (_, mut h) = with_results_folder("editor-name", &[]);
    h.state_mut().editor.maze.name = "my-corridor".to_owned();
    show(&mut h, Tab::Editor);
    click(&mut h, "Drive baseline avoider here", 2);
    let replay = h.state().replay.shown.as_ref().expect("a replay");
    assert_eq!(replay.maze_name, "my-corridor");
    h.state_mut().settings.tab = Tab::Evaluate;
    h.state_mut().settings.eval_mazes = vec!["o-maze".to_owned(), "(editor)".to_owned()];
    h.step();
    h.get_by_label(rf_homing::frontend::gui::panels::evaluate::EVALUATE_LABEL)
        .click();
    h.step();
    run_until(&mut h, "the evaluation", |a| a.evaluate.job.is_none());
    let shown = h.state().evaluate.shown.clone().expect("shown");
    let stems: Vec<&str> = shown.mazes.iter().map(|m| m.stem.as_str()).collect();
    assert_eq!(stems, ["o-maze", "my-corridor"]);
    assert!(
        h.query_all_by_label("my-corridor").next().is_some(),
        "its table row"
    );
}

#[test]
fn issue_29_the_evaluate_tab_starts_from_the_experiments_own_test_and_forgets_an_old_folders_tables()
 {
    let dir = results_folder("evaluate-fresh", &[]);
    let other = results_folder("evaluate-fresh-other", &["--seed", "9"]);
    let mut h = harness(Launch::default());
    load_folder(&mut h, &dir);
    h.state_mut().settings.tab = Tab::Evaluate;
    h.state_mut().settings.eval_extra_mazes = repo("mazes/t-maze.json").display().to_string();
    h.step();
    h.get_by_label(rf_homing::frontend::gui::panels::evaluate::EVALUATE_LABEL)
        .click();
    h.step();
    run_until(&mut h, "the evaluation", |a| a.evaluate.job.is_none());
    assert!(h.state().evaluate.shown.is_some());
    // Save report into a folder that holds files: refused in the window's words, and the
    // old "saved to" no longer stands beside it.
    let full = scratch("evaluate-fresh-full");
    std::fs::write(full.join("something"), "x").unwrap();
    h.state_mut().settings.eval_save_path = full.display().to_string();
    h.state_mut().evaluate.saved = Some("saved to somewhere".to_owned());
    h.step();
    h.get_by_label(rf_homing::frontend::gui::panels::evaluate::SAVE_LABEL)
        .click();
    h.run_steps(2);
    let e = h.state().evaluate.error.clone().expect("refused");
    assert!(
        !e.contains("--"),
        "no command-line flags in the window: {e}"
    );
    assert!(
        h.state().evaluate.saved.is_none(),
        "{:?}",
        h.state().evaluate.saved
    );
    // Another folder: its own test, none of the old tables or mazes.
    load_folder(&mut h, &other);
    assert!(
        h.state().evaluate.shown.is_none(),
        "the old folder's tables are gone"
    );
    assert_eq!(h.state().settings.eval_extra_mazes, "");
    assert_eq!(h.state().settings.eval_seed, 9);
    // A live experiment's own test too (the tiny experiment: seed 7, one trial, 6 s).
    h.state_mut().settings.eval_seed = 1;
    h.state_mut().settings.config.seed = 7;
    show(&mut h, Tab::Evolution);
    click(&mut h, "Start", 2);
    if h.state().confirmation.is_some() {
        click(&mut h, "Discard it and start", 2);
    }
    run_until(&mut h, "a generation", |a| {
        a.evolution.view.generations_seen >= 1
    });
    assert_eq!(
        (
            h.state().settings.eval_seed,
            h.state().settings.eval_trials,
            h.state().settings.eval_time_limit_secs
        ),
        (7, 1, Some(6.0))
    );
    h.get_by_label("Stop").click();
    run_until(&mut h, "the stop", |a| !a.is_running());
    let _ = std::fs::remove_dir_all(&full);
}

#[test]
fn issue_29_the_run_controls_stay_in_view_at_every_size() {
    for size in [
        Vec2::new(800.0, 600.0),
        Vec2::new(1280.0, 800.0),
        Vec2::new(3840.0, 2160.0),
    ] {
        let mut h = harness_sized(Launch::default(), size);
        h.step();
        click(&mut h, "Beyond the paper (0 on)", 2);
        scroll_to(&mut h, "Save TOML");
        let panel_right = h.state().evolution_drawn.expect("drawn").layout.maze.left() - 8.0;
        for l in ["Start", "Step", "Stop", "Reset"] {
            let r = h.get_by_label(l).rect();
            assert!(
                r.top() >= 0.0 && r.bottom() <= size.y && r.right() <= panel_right - 2.0,
                "{size:?}: {l} at {r:?}, the panel's edge at {panel_right}"
            );
        }
        // Reset keeps clear of the settings' scroll bar, which runs beside the scrolled part.
        let reset = h.get_by_label("Reset").rect();
        let seed = h.get_by_label("Save TOML").rect();
        assert!(
            reset.bottom() <= seed.top() || reset.right() <= panel_right - 8.0,
            "{reset:?}"
        );
    }
}

#[test]
fn issue_29_the_replay_says_what_a_hand_written_driver_is_and_what_the_signal_means() {
    let mut h = harness(Launch::default());
    h.state_mut().settings.tab = Tab::Replay;
    h.state_mut().settings.baseline = rf_homing::model::sim::BaselineKind::LeftWallFollower;
    h.step();
    click(&mut h, "Replay left-hand wall follower", 3);
    assert!(
        h.query_by_label_contains("The baseline has no network")
            .is_none()
    );
    assert!(
        h.query_by_label_contains("left-hand wall follower is hand-written: it has no network")
            .is_some()
    );
    assert!(h.query_by_label_contains("(not heard)").is_none());
    assert!(
        h.query_by_label_contains("out of range: the network hears 0")
            .is_some()
    );
}

#[test]
fn issue_29_a_replay_on_a_hidden_tab_stands_still() {
    let mut h = harness(Launch::default());
    show(&mut h, Tab::Replay);
    click(&mut h, "Replay baseline avoider", 5);
    let r = h.state().replay.shown.as_ref().expect("a replay");
    assert!(r.playing);
    show(&mut h, Tab::Evolution);
    let cursor = h.state().replay.shown.as_ref().unwrap().cursor;
    h.run_steps(10);
    assert_eq!(
        h.state().replay.shown.as_ref().unwrap().cursor,
        cursor,
        "paused while hidden"
    );
    assert!(
        !h.ctx.has_requested_repaint(),
        "no frames asked for while hidden"
    );
    h.state_mut().settings.tab = Tab::Replay;
    h.run_steps(5);
    assert!(
        h.state().replay.shown.as_ref().unwrap().cursor > cursor,
        "it plays on"
    );
}

#[test]
fn issue_29_the_reference_front_and_the_config_file_are_named_after_what_was_loaded() {
    let dir = results_folder("named-reference", &[]);
    let mut h = harness(Launch::default());
    h.state_mut().settings.load_path = dir.display().to_string();
    h.step();
    click(&mut h, "Load as reference front", 2);
    let name = dir.file_name().unwrap().to_string_lossy().into_owned();
    assert!(
        h.query_by_label_contains(&format!("reference: {name}"))
            .is_some(),
        "the key names the folder"
    );
    h.state_mut().settings.config_path = repo("tests/data/tiny.toml").display().to_string();
    h.step();
    click(&mut h, "Load TOML", 2);
    load_folder(&mut h, &dir);
    let note = h.state().evolution.config_note.clone().unwrap_or_default();
    assert!(!note.contains("tiny.toml"), "{note}");
    assert!(note.contains(&name), "{note}");
}

#[test]
fn issue_29_the_maze_lists_offer_the_editors_maze_and_recent_files() {
    let dir = scratch("maze-lists");
    let file = dir.join("corridor.json");
    std::fs::copy(repo("mazes/t-maze.json"), &file).unwrap();
    let mut h = harness(Launch::default());
    in_editor(&mut h, &file.display().to_string(), "Open", 2);
    show(&mut h, Tab::Replay);
    click(&mut h, "maze", 2);
    assert!(
        h.query_all_by_label_contains("corridor.json")
            .next()
            .is_some(),
        "a file opened lately is in the replay's list"
    );
    h.key_press(egui::Key::Escape);
    h.state_mut().settings.tab = Tab::Evolution;
    h.run_steps(2);
    click(&mut h, "evolution maze", 2);
    assert!(
        h.query_all_by_label_contains("corridor.json")
            .next()
            .is_some()
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn issue_29_an_emitter_inside_an_obstacle_is_not_a_valid_maze() {
    let mut h = harness(Launch::default());
    h.state_mut().settings.tab = Tab::Editor;
    let e = h.state().editor.maze.emitter.position_m;
    h.state_mut()
        .editor
        .maze
        .obstacles
        .push(rf_homing::model::maze::Obstacle {
            center_m: e,
            size_m: [0.1, 0.1],
            rotation_deg: 0.0,
        });
    h.run_steps(2);
    assert!(h.query_by_label("Valid maze").is_none());
    assert!(h.query_by_label_contains("the emitter").is_some());
}

#[test]
fn issue_29_the_validation_settings_say_what_they_are_on_their_labels() {
    let mut h = harness(tiny_launch(3));
    click(&mut h, "Beyond the paper (0 on)", 1);
    click_in_view(&mut h, "validation");
    for l in [
        "hall of fame every (generations)",
        "training mazes as a guard",
    ] {
        assert!(h.query_by_label(l).is_some(), "a row labelled '{l}'");
    }
    assert!(h.query_by_label("guard").is_none() && h.query_by_label("hall every").is_none());
}

#[test]
fn issue_29_loading_settings_over_edits_not_saved_to_a_file_asks_first() {
    let mut h = harness(tiny_launch(3));
    h.state_mut().settings.config_path = repo("tests/data/tiny.toml").display().to_string();
    // An edit saved to no file.
    h.state_mut().settings.config.runs = 5;
    h.step();
    click(&mut h, "Load TOML", 3);
    assert_eq!(
        h.state().settings.config.runs,
        5,
        "the edit stays until the user says"
    );
    assert!(h.state().confirmation.is_some(), "Load TOML asks first");
    click(&mut h, "Load anyway", 3);
    assert_eq!(
        h.state().settings.config.runs,
        2,
        "then the file's settings"
    );
    // A results folder's settings replace them only when asked, too.
    let dir = results_folder("settings-edits", &[]);
    h.state_mut().settings.config.generations = 9;
    h.state_mut().settings.load_path = dir.display().to_string();
    h.step();
    click(&mut h, "Load results / controller", 3);
    assert_eq!(h.state().settings.config.generations, 9);
    assert!(
        h.state().confirmation.is_some(),
        "loading a folder asks first"
    );
    click(&mut h, "Load anyway", 3);
    assert_eq!(h.state().settings.config.generations, 3);
    // Settings as loaded: nothing to ask.
    click(&mut h, "Load results / controller", 3);
    assert!(h.state().confirmation.is_none());
}
