//! The binary end to end: a tiny headless experiment writes a complete `.rrd` and `summary.json`, Ctrl-C leaves both complete, bad configs and mazes are refused.

#![allow(clippy::expect_used, clippy::unwrap_used)] // a panic is how a test or a benchmark reports failure

mod common;
use common::{bin, headless, repo, scratch, succeeds, summary};

use std::collections::BTreeMap;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Entity path → rows, read back with Rerun's own decoder.
fn rrd_rows(path: &Path) -> BTreeMap<String, usize> {
    let file = std::fs::File::open(path).expect("rrd exists");
    let mut rows = BTreeMap::new();
    for msg in re_log_encoding::DecoderApp::decode_eager(std::io::BufReader::new(file))
        .expect("rrd header")
    {
        let msg = msg.expect("every message decodes: the file is complete");
        if let re_log_types::LogMsg::ArrowMsg(_, arrow) = msg {
            let chunk = re_chunk::Chunk::from_arrow_msg(&arrow).expect("chunk");
            *rows.entry(chunk.entity_path().to_string()).or_insert(0) += chunk.num_rows();
        }
    }
    rows
}

#[test]
fn tiny_headless_experiment_writes_a_complete_recording_and_summary() {
    let dir = scratch("tiny");
    let rrd = dir.join("run.rrd");
    let out = succeeds(
        headless(&repo("tests/data/tiny.toml"), &dir.join("results"))
            .arg("--rerun-save")
            .arg(&rrd),
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains("Maze O"),
        "prints the robustness table: {stdout}"
    );

    let s = summary(&dir.join("results"));
    assert_eq!(s["format"], "rf-homing-summary/2");
    let runs = s["runs"].as_array().expect("runs");
    assert_eq!(runs.len(), 2);
    for r in runs {
        assert!(
            r["evaluations"].as_u64().expect("evaluations") >= 8 + 3 * 5,
            "PDE evaluations are counted: {r}"
        );
        for e in r["front"].as_array().expect("front") {
            assert!(
                e["score"]["f1"].is_f64()
                    && e["score"]["hidden_neurons"].is_u64()
                    && e["controller"]["id"].is_u64()
            );
            let file = dir.join("results").join(e["file"].as_str().expect("file"));
            let c = rf_homing::output::controllers::load_controller(&file)
                .expect("front controller reloads");
            assert_eq!(
                c.network.active_hidden() as u64,
                e["score"]["hidden_neurons"].as_u64().expect("hidden")
            );
        }
    }
    assert!(!s["global_front"].as_array().expect("global").is_empty());
    let rs = s["robustness_summary"]
        .as_array()
        .expect("robustness_summary");
    assert_eq!(
        rs.iter()
            .map(|m| m["maze"].as_str().unwrap_or(""))
            .collect::<Vec<_>>(),
        ["arena", "o-maze"]
    );
    for m in rs {
        let rate = m["success_rate"].as_f64().expect("rate");
        assert!((0.0..=100.0).contains(&rate));
    }
    let history = std::fs::read_to_string(dir.join("results/history.csv")).expect("history");
    assert_eq!(
        history.lines().count(),
        1 + 2 * 4,
        "a header and one line per run and generation"
    );
    let report = std::fs::read_to_string(dir.join("results/REPORT.md")).expect("REPORT.md");
    assert!(
        report.contains("Maze O") && report.contains("67.78"),
        "Table 3 beside the paper's"
    );
    for figure in [
        "fronts.png",
        "per-controller.png",
        "trajectories-arena.png",
        "trajectories-o-maze.png",
    ] {
        assert!(report.contains(figure), "REPORT.md shows {figure}");
        let bytes = std::fs::read(dir.join("results").join(figure)).expect("figure written");
        assert!(
            bytes.starts_with(b"\x89PNG") && bytes.len() > 5_000,
            "{figure} is a real PNG"
        );
    }

    let rows = rrd_rows(&rrd);
    for run in 0..2 {
        assert_eq!(
            rows.get(&format!("/pareto/run_{run}/population")),
            Some(&4),
            "{rows:?}"
        );
        assert_eq!(rows.get(&format!("/pareto/run_{run}/front")), Some(&4));
        assert_eq!(
            rows.get(&format!("/trajectories/arena/run_{run}")),
            Some(&4)
        );
        assert_eq!(rows.get(&format!("/metrics/best_f1/run_{run}")), Some(&4));
        assert_eq!(
            rows.get(&format!("/metrics/hypervolume/run_{run}")),
            Some(&4)
        );
    }
    for entity in [
        "/maze/arena/walls",
        "/maze/o-maze/obstacles",
        "/maze/arena/emitter_range",
        "/maze/o-maze/start",
        "/pareto/global",
        "/robustness/o-maze/success",
        "/robustness/table",
    ] {
        assert!(rows.contains_key(entity), "{entity} missing from {rows:?}");
    }
}

#[test]
fn sigint_stops_after_a_generation_and_leaves_complete_files() {
    let dir = scratch("sigint");
    let rrd = dir.join("run.rrd");
    let results = dir.join("results");
    let mut child = headless(&repo("tests/data/tiny.toml"), &results)
        .args(["--generations", "100000", "--runs", "1", "--rerun-save"])
        .arg(&rrd)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("starts");
    let history = results.join("history.csv");
    let started = Instant::now();
    while std::fs::read_to_string(&history).map_or(0, |h| h.lines().count()) < 4 {
        assert!(
            started.elapsed() < Duration::from_secs(60),
            "no generations written"
        );
        std::thread::sleep(Duration::from_millis(50));
    }
    let killed = Command::new("kill")
        .arg("-INT")
        .arg(child.id().to_string())
        .status()
        .expect("kill");
    assert!(killed.success());
    let status = child.wait().expect("exits");
    assert_eq!(status.code(), Some(130), "interrupted runs exit 130");
    let s = summary(&results);
    assert_eq!(s["interrupted"], true);
    let gens = s["runs"][0]["generations"].as_u64().expect("generations");
    assert!(gens >= 2, "the generations done are kept");
    assert!(!s["runs"][0]["front"].as_array().expect("front").is_empty());
    let rows = rrd_rows(&rrd);
    assert_eq!(
        rows.get("/pareto/run_0/front").copied(),
        Some(gens as usize + 1),
        "every generation is in the recording"
    );
}

fn refused_config(name: &str, text: &str) -> String {
    let dir = scratch(name);
    let cfg = dir.join("bad.toml");
    std::fs::write(&cfg, text).expect("write");
    let out = headless(&cfg, &dir.join("out")).output().expect("runs");
    assert_eq!(out.status.code(), Some(2), "bad configs exit 2");
    assert!(
        !dir.join("out").exists(),
        "nothing written for a bad config"
    );
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(err.contains("bad.toml"), "names the file: {err}");
    err
}

#[test]
fn malformed_configs_are_refused_naming_the_file_and_the_key() {
    let good = std::fs::read_to_string(repo("tests/data/tiny.toml")).expect("tiny");
    assert!(refused_config("syntax", "name = [").contains("line 1"));
    assert!(refused_config("unknown", &good.replace("runs = 2", "runz = 2")).contains("runz"));
    assert!(refused_config("type", &good.replace("runs = 2", "runs = \"two\"")).contains("runs"));
    assert!(
        refused_config("range", &good.replace("population = 8", "population = 2"))
            .contains("pde.population")
    );
    assert!(
        refused_config(
            "rate",
            &good.replace("[pde]", "[pde]\ncrossover_rate = 1.5")
        )
        .contains("pde.crossover_rate")
    );
    assert!(
        refused_config(
            "maze",
            &good.replace("mazes = [\"arena\"]", "mazes = [\"missing.json\"]")
        )
        .contains("missing.json")
    );
    for bad in ["-1.0", "nan", "inf"] {
        let text = good.replace(
            "mazes = [\"arena\"]",
            &format!("mazes = [\"arena\"]\nprogress_bonus = {bad}"),
        );
        assert!(
            refused_config("bonus", &text).contains("evolution.progress_bonus"),
            "progress_bonus = {bad}"
        );
    }
    // Every size, count and time is bounded before anything starts.
    for (edit, key) in [
        (
            good.replace("runs = 2", "runs = 1000000000000"),
            "runs must be from 1 to 10000",
        ),
        (
            good.replace(
                "population = 8\n\n[nsga2]",
                "population = 1000000000\n\n[nsga2]",
            ),
            "pde.population must be at most 10000",
        ),
        (
            good.replace("threads = 2", "threads = 1000000000"),
            "threads must be from 0 to 1024",
        ),
        (
            good.replace("trials = 1", "trials = 1000000000"),
            "robustness.trials must be from 1 to 1000",
        ),
        (
            good.replace("time_limit_secs = 6.0", "time_limit_secs = 1e12"),
            "episode.time_limit_secs must be from 1 to 3600",
        ),
        (
            good.replace("time_limit_secs = 6.0", "time_limit_secs = 1e-300"),
            "episode.time_limit_secs must be from 1 to 3600",
        ),
        (
            good.replace(
                "[episode]",
                "[noise]\nsensors = true\nwheels = true\nwheel_slip_rel = 1e300\n\n[episode]",
            ),
            "noise.wheel_slip_rel must be from 0 to 1",
        ),
        (
            good.replace(
                "mazes = [\"arena\"]",
                "mazes = [\"arena\"]\nprogress_bonus = 1.7e308",
            ),
            "evolution.progress_bonus must be from 0 to 10000",
        ),
    ] {
        assert_ne!(edit, good, "the test edits the config for {key}");
        let err = refused_config("bounds", &edit);
        assert!(err.contains(key), "{key}: {err}");
    }
    let err = refused_config("cost", &good.replace("runs = 2", "runs = 1000000000000"));
    assert!(
        err.contains("would simulate about"),
        "says what it would cost: {err}"
    );
}

#[test]
fn check_maze_names_each_bad_file_and_exits_non_zero() {
    let dir = scratch("check");
    let bad = dir.join("broken.json");
    std::fs::write(&bad, "{\"name\": 3}").expect("write");
    let inside = dir.join("inside-wall.json");
    let o = std::fs::read_to_string(repo("mazes/o-maze.json")).expect("o");
    std::fs::write(
        &inside,
        o.replace("\"position_m\": [0.9, 0.1]", "\"position_m\": [0.5, 0.5]"),
    )
    .expect("write");
    let out = bin()
        .arg("check-maze")
        .arg(repo("mazes/arena.json"))
        .arg(&bad)
        .arg(&inside)
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("broken.json")
            && err.contains("inside-wall.json")
            && err.contains("overlaps obstacles[0]"),
        "{err}"
    );
    let ok = bin()
        .arg("check-maze")
        .args(
            ["arena", "o-maze", "t-maze", "8-maze", "s-maze"]
                .map(|m| repo(&format!("mazes/{m}.json"))),
        )
        .output()
        .expect("runs");
    assert!(ok.status.success());
}

/// `summary.json` without the one field that differs between identical runs.
fn without_wall_time(mut v: serde_json::Value) -> serde_json::Value {
    if let Some(o) = v.as_object_mut() {
        o.remove("wall_time_secs");
    }
    v
}

/// The tiny experiment's results are pinned: the same seed and configuration give exactly the
/// stored `summary.json` (every front, score and trial, bit for bit, wall time aside). A change
/// that is meant to alter results refreshes the file with `RF_HOMING_BLESS=1` and says why.
#[test]
fn the_tiny_experiment_reproduces_its_golden_summary_bit_for_bit() {
    let dir = scratch("golden");
    succeeds(&mut headless(&repo("tests/data/tiny.toml"), &dir));
    let golden_path = repo("tests/data/golden/tiny-summary.json");
    if std::env::var_os("RF_HOMING_BLESS").is_some() {
        std::fs::copy(dir.join("summary.json"), &golden_path).expect("bless");
    }
    let golden: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&golden_path).expect("golden file"))
            .expect("golden JSON");
    assert_eq!(
        without_wall_time(summary(&dir)),
        without_wall_time(golden),
        "the tiny experiment's results changed"
    );
}

#[test]
fn out_of_bounds_flags_are_blamed_on_the_command_line() {
    for (args, message) in [
        (
            ["--runs", "0"],
            "the command line: --runs must be from 1 to 10000, got 0",
        ),
        (
            ["--runs", "18446744073709551615"],
            "--runs must be from 1 to 10000",
        ),
        (
            ["--population", "2"],
            "--population must be from 4 to 10000",
        ),
    ] {
        let out = bin()
            .args(["--headless", "--quiet", "--out"])
            .arg(scratch("flags").join("out"))
            .args(args)
            .output()
            .expect("runs");
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(message), "{args:?}: {err}");
        assert!(!err.contains("paper.toml'"), "not blamed on a file: {err}");
    }
}
