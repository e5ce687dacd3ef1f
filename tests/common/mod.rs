//! Helpers every integration test file shares: the repository's files, the binary, scratch folders, and reading a results folder's summary.
//!
//! Each test file includes this module (`mod common;`) and uses what it needs of it.

#![allow(dead_code)] // each test binary uses its own part of the helpers

use std::path::{Path, PathBuf};
use std::process::Command;

#[cfg(feature = "gui")]
pub mod gui;

/// A family of `count` generated mazes of `kind` in a `width_m` × `height_m` arena, the rest
/// of the spec the default.
pub fn maze_family(
    count: usize,
    kind: rf_homing::model::maze::generate::MazeKind,
    width_m: f64,
    height_m: f64,
) -> rf_homing::experiment::config::MazeFamily {
    rf_homing::experiment::config::MazeFamily {
        count,
        spec: rf_homing::model::maze::generate::GeneratorSpec {
            kind,
            width_m,
            height_m,
            ..Default::default()
        },
    }
}

/// A path in the repository.
pub fn repo(p: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(p)
}

/// The `rf-homing` binary, to run as a user would.
pub fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_rf-homing"))
}

/// The binary, headless and quiet, running the experiment file `config` into `out` (more
/// arguments may follow).
pub fn headless(config: &Path, out: &Path) -> Command {
    let mut command = bin();
    command
        .args(["--headless", "--quiet", "--config"])
        .arg(config)
        .arg("--out")
        .arg(out);
    command
}

/// The binary, headless and quiet, resuming the results folder `folder`.
pub fn resume(folder: &Path) -> Command {
    let mut command = bin();
    command
        .args(["--headless", "--quiet", "--resume"])
        .arg(folder);
    command
}

/// `rf-homing evaluate --quiet` of `source` (a results folder or a controller file) into `out`
/// (more arguments may follow).
pub fn evaluate(source: &Path, out: &Path) -> Command {
    let mut command = bin();
    command
        .args(["evaluate", "--quiet"])
        .arg(source)
        .arg("--out")
        .arg(out);
    command
}

/// `rf-homing merge` of the results folders `shards` into `out` (more arguments may follow).
pub fn merge<P: AsRef<Path>>(out: &Path, shards: &[P]) -> Command {
    let mut command = bin();
    command
        .args(["merge", "--out"])
        .arg(out)
        .args(shards.iter().map(AsRef::as_ref));
    command
}

/// `rf-homing sweep <verb>` (`plan`, `run`) of the sweep file `cfg` in `shards` shards a
/// setting, under `root` (more arguments may follow).
pub fn sweep(verb: &str, cfg: &Path, shards: &str, root: &Path) -> Command {
    let mut command = bin();
    command
        .args(["sweep", verb])
        .arg(cfg)
        .args(["--shards", shards, "--out-root"])
        .arg(root);
    command
}

/// A fresh, empty scratch folder of this test process: `<tmp>/rf-homing-<name>-<pid>`.
pub fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!(
        "rf-homing-{}-{name}-{}",
        env!("CARGO_CRATE_NAME"),
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch dir");
    dir
}

/// Runs `command`, which must succeed (its stderr says why not); its output.
pub fn succeeds(command: &mut Command) -> std::process::Output {
    let run = command.output().expect("runs");
    assert!(
        run.status.success(),
        "{:?}: {}",
        command,
        String::from_utf8_lossy(&run.stderr)
    );
    run
}

/// A JSON file.
pub fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).expect("file")).expect("JSON")
}

/// A results folder's `summary.json`.
pub fn summary(dir: &Path) -> serde_json::Value {
    json(&dir.join("summary.json"))
}

/// A results folder's `summary.json` without its wall time (the one field two runs of the
/// same experiment may differ in).
pub fn summary_without_wall_time(dir: &Path) -> serde_json::Value {
    let mut v = summary(dir);
    v.as_object_mut().expect("object").remove("wall_time_secs");
    v
}

/// `tests/data/tiny.toml` with each `(from, to)` replacement made, written into `dir` as
/// `name`; its path.
pub fn tiny_config(dir: &Path, name: &str, edits: &[(&str, &str)]) -> PathBuf {
    let mut text = std::fs::read_to_string(repo("tests/data/tiny.toml")).expect("tiny");
    for (from, to) in edits {
        assert!(text.contains(from), "tiny.toml has '{from}'");
        text = text.replace(from, to);
    }
    let path = dir.join(name);
    std::fs::write(&path, text).expect("config");
    path
}

/// Asserts that two complete results folders hold the same results: `summary.json` (the
/// wall time and the thread count aside: the one may differ, the other must change nothing),
/// `history.csv` and every controller file, byte for byte. `what` names the comparison.
pub fn assert_same_results(reference: &Path, other: &Path, what: &str) {
    let comparable = |dir: &Path| {
        let mut v = summary_without_wall_time(dir);
        if let Some(c) = v["config"].as_object_mut() {
            c.remove("threads");
        }
        v
    };
    assert_eq!(
        comparable(reference),
        comparable(other),
        "{what}: summary.json"
    );
    assert_eq!(
        std::fs::read(reference.join("history.csv")).expect("reference history.csv"),
        std::fs::read(other.join("history.csv")).expect("history.csv"),
        "{what}: history.csv"
    );
    let mut names: Vec<_> = std::fs::read_dir(reference.join("controllers"))
        .expect("controllers")
        .map(|e| e.expect("entry").file_name())
        .collect();
    names.sort();
    assert!(!names.is_empty(), "{what}: controllers written");
    for n in names {
        assert_eq!(
            std::fs::read(reference.join("controllers").join(&n)).expect("reference"),
            std::fs::read(other.join("controllers").join(&n)).expect("controller"),
            "{what}: controllers/{}",
            n.to_string_lossy()
        );
    }
}
