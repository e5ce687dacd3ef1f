//! The real app driven through egui_kittest: live evolution (start, plot points, pause, step, stop), selection and replay, the maze editor end to end, and wgpu image snapshots (lavapipe in CI).

#![allow(clippy::expect_used, clippy::unwrap_used)] // a panic is how a test or a benchmark reports failure

use std::path::PathBuf;
use std::time::{Duration, Instant};

use egui::{Pos2, Vec2};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use rf_homing::experiment::config::Overrides;
use rf_homing::frontend::gui::WorkbenchApp;
use rf_homing::frontend::gui::settings::Tab;
use rf_homing::model::evo::RunState;
use rf_homing::session::Launch;

fn repo(p: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(p)
}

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

fn harness(launch: Launch) -> Harness<'static, WorkbenchApp> {
    let mut h = Harness::builder()
        .with_size(Vec2::new(1280.0, 800.0))
        .wgpu()
        .build_eframe(move |_cc| WorkbenchApp::new(launch, None));
    // Snapshots must not depend on where the checkout lives.
    h.state_mut().settings.config_path = "tests/data/tiny.toml".to_owned();
    h
}

/// Steps the UI until `done` holds (the worker runs on its own thread meanwhile).
fn run_until(
    h: &mut Harness<'static, WorkbenchApp>,
    what: &str,
    done: impl Fn(&WorkbenchApp) -> bool,
) {
    let start = Instant::now();
    while !done(h.state()) {
        assert!(
            start.elapsed() < Duration::from_secs(120),
            "timed out waiting for {what}"
        );
        h.step();
        std::thread::sleep(Duration::from_millis(10));
    }
    h.step();
}

fn save_screenshot(h: &mut Harness<'static, WorkbenchApp>, name: &str) {
    if std::env::var_os("RF_HOMING_SCREENSHOTS").is_some() {
        let mut image = h.render().expect("render");
        // The panels are transparent and the window's clear colour fills in behind them
        // (`WorkbenchApp::clear_color`); kittest clears to transparent, so lay the picture on
        // that colour the way the window does. The frame holds premultiplied alpha.
        let bg = rf_homing::frontend::gui::app::panel_fill(true);
        for p in image.pixels_mut() {
            let a = f32::from(p.0[3]) / 255.0;
            for (c, b) in p.0.iter_mut().zip([bg.r(), bg.g(), bg.b()]) {
                *c = (f32::from(*c) + f32::from(b) * (1.0 - a))
                    .round()
                    .min(255.0) as u8;
            }
            p.0[3] = 255;
        }
        image
            .save(repo(&format!("screenshots/{name}.png")))
            .expect("save screenshot");
    }
}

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
    h.get_by_label("Start").click();
    run_until(&mut h, "generations", |app| app.view.generations_seen >= 3);
    assert!(
        h.state().view.point_count() > 0,
        "the Pareto plot has points"
    );
    assert!(h.state().is_running());

    h.get_by_label("Pause").click();
    h.step();
    run_until(&mut h, "the pause", |app| {
        app.worker
            .as_ref()
            .is_some_and(|w| w.control().state() == RunState::Paused { steps: 0 })
    });
    // Let the generation in flight land, then nothing more may come.
    std::thread::sleep(Duration::from_millis(300));
    h.step();
    let paused_at = h.state().view.generations_seen;
    std::thread::sleep(Duration::from_millis(300));
    h.step();
    assert_eq!(
        h.state().view.generations_seen,
        paused_at,
        "no generation runs while paused"
    );

    h.get_by_label("Step").click();
    run_until(&mut h, "one step", |app| {
        app.view.generations_seen > paused_at
    });
    std::thread::sleep(Duration::from_millis(300));
    h.step();
    assert_eq!(
        h.state().view.generations_seen,
        paused_at + 1,
        "Step runs exactly one generation"
    );

    h.get_by_label("Stop").click();
    run_until(&mut h, "the worker to stop", |app| !app.is_running());
    assert!(
        h.state().status.starts_with("Stopped"),
        "{}",
        h.state().status
    );
}

#[test]
fn finished_run_select_a_controller_and_replay_it() {
    let mut h = harness(tiny_launch(3));
    h.get_by_label("Start").click();
    run_until(&mut h, "the end of the experiment", |app| {
        app.status.starts_with("Finished")
    });
    assert!(
        h.state().view.robustness.is_some(),
        "the robustness table arrives"
    );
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
    let selected = h.state().selected.clone().expect("selected");
    assert_eq!(selected.key.run, 0);
    let replay = h.state().replay.as_ref().expect("a replay started");
    assert!(
        replay.playing && replay.records.len() == 188,
        "6 s at 32 ms: {} steps",
        replay.records.len()
    );

    h.state_mut().settings.tab = Tab::Replay;
    if let Some(r) = h.state_mut().replay.as_mut() {
        r.speed = 0.25;
    }
    for _ in 0..20 {
        h.step();
    }
    let cursor = h.state().replay.as_ref().map_or(0, |r| r.cursor);
    assert!(cursor > 0, "the replay advances");
    h.get_by_label("Pause replay").click();
    h.step();
    if let Some(r) = h.state_mut().replay.as_mut() {
        r.cursor = 120;
    }
    h.step();
    h.step();
    assert!(!h.state().replay.as_ref().expect("replay").playing);
    h.snapshot("replay_tab");
    save_screenshot(&mut h, "replay");

    // A hand-written driver chosen from the menu replays at once in the same maze.
    h.get_by_label("hand-written").click();
    h.step();
    h.step();
    h.get_by_label("left-hand wall follower").click();
    h.step();
    h.step();
    let replay = h.state().replay.as_ref().expect("a baseline replay");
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

fn canvas_pos(h: &Harness<'static, WorkbenchApp>, p_m: [f64; 2]) -> Pos2 {
    h.state()
        .editor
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
    h.state_mut().settings.tab = Tab::Editor;
    h.state_mut().editor.path = file.display().to_string();
    h.step();
    h.get_by_label("New").click();
    h.step();
    assert!(h.state().editor.maze.obstacles.is_empty());

    // Add an obstacle by dragging out a rectangle.
    h.get_by_label("Add obstacle").click();
    h.step();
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
    h.get_by_label("Select / move").click();
    h.step();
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
    h.get_by_label("Save").click();
    h.step();
    assert!(
        !h.state().editor.dirty,
        "saved: {:?}",
        h.state().editor.error
    );
    let saved = h.state().editor.maze.clone();
    let reloaded = rf_homing::model::maze::Maze::load(&file).expect("the saved maze validates");
    assert_eq!(reloaded, saved);
    h.get_by_label("New").click();
    h.step();
    h.get_by_label("Open").click();
    h.step();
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
    let dir = std::env::temp_dir().join(format!("rf-homing-gui-reference-{}", std::process::id()));
    let status = std::process::Command::new(env!("CARGO_BIN_EXE_rf-homing"))
        .args(["--headless", "--quiet", "--algorithm", "nsga2", "--config"])
        .arg(repo("tests/data/tiny.toml"))
        .arg("--out")
        .arg(&dir)
        .stdout(std::process::Stdio::null())
        .status()
        .expect("headless run");
    assert!(status.success());
    let mut h = harness(Launch::default());
    h.state_mut().settings.load_path = dir.display().to_string();
    h.step();
    h.get_by_label("Load as reference front").click();
    h.step();
    let reference = h.state().reference.clone().expect("a reference front");
    let (label, front) = (reference.label, reference.front);
    assert!(
        label.contains("nsga2") && !front.is_empty(),
        "{label}: {front:?}"
    );
    h.get_by_label("Load results / controller").click();
    h.step();
    assert!(
        !h.state().view.all_fronts().is_empty(),
        "the folder's fronts are explorable"
    );
    assert_eq!(
        h.state().settings.config.algorithm,
        rf_homing::experiment::config::AlgorithmName::Nsga2
    );
}
