//! Runs that survive faults: kill -9 at any point and `--resume` gives the uninterrupted results bit for bit; Ctrl-C works during the robustness tests; a panicking run ends the experiment with an error; a full disk fails the run and leaves no half-written file; two experiments cannot share a folder.

#![allow(clippy::expect_used, clippy::unwrap_used)] // a panic is how a test reports failure

mod common;
use common::{
    assert_same_results, headless, repo, resume, scratch, succeeds,
    summary_without_wall_time as summary,
};

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// A small experiment whose robustness phase takes long enough to be interrupted: the tiny
/// one with more generations and trials, and 20-s episodes.
fn config(dir: &Path) -> PathBuf {
    let text = std::fs::read_to_string(repo("tests/data/tiny.toml"))
        .expect("tiny")
        .replace("generations = 3", "generations = 8")
        .replace("trials = 1", "trials = 40")
        .replace("time_limit_secs = 6.0", "time_limit_secs = 20.0");
    let path = dir.join("faults.toml");
    std::fs::write(&path, text).expect("config");
    path
}

/// A scratch folder `name` holding the experiment of [`config`] and its results run
/// uninterrupted, in `reference`: the folder, the experiment file and the results.
fn with_reference(name: &str) -> (PathBuf, PathBuf, PathBuf) {
    let base = scratch(name);
    let cfg = config(&base);
    let reference = base.join("reference");
    succeeds(&mut headless(&cfg, &reference));
    (base, cfg, reference)
}

/// Starts `command` (of the binary), its stdout to nowhere.
fn start(command: &mut Command) -> Child {
    command
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("starts")
}

/// Resumes the results folder `dir`, which must succeed (`what`: after what).
fn resumes(dir: &Path, what: &str) {
    let out = resume(dir).output().expect("runs");
    assert!(
        out.status.success(),
        "resume {what}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Runs `command` (of the binary), which must be refused as bad input (exit 2) with an error
/// that says each of `parts`.
fn refused_with(command: &mut Command, parts: &[&str]) {
    let out = command.output().expect("runs");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{command:?}: {err}");
    for part in parts {
        assert!(err.contains(part), "{part:?} in {err}");
    }
}

/// Lines in the robustness checkpoint so far.
fn trials_done(dir: &Path) -> usize {
    std::fs::read_to_string(dir.join("checkpoint/trials.jsonl")).map_or(0, |t| t.lines().count())
}

/// Waits (polling) until `ready` holds or the child ends; returns whether it is still running.
fn wait_for(child: &mut Child, ready: impl Fn() -> bool) -> bool {
    let start = Instant::now();
    while start.elapsed() < Duration::from_secs(60) {
        if child.try_wait().expect("try_wait").is_some() {
            return false;
        }
        if ready() {
            return true;
        }
        std::thread::sleep(Duration::from_millis(2));
    }
    panic!("timed out");
}

fn kill9(child: &mut Child) {
    // SIGKILL: no handler runs, nothing is flushed.
    let _ = child.kill();
    let _ = child.wait();
}

#[test]
fn kill_9_at_any_point_then_resume_gives_the_uninterrupted_results_bit_for_bit() {
    let (base, cfg, reference) = with_reference("kill");
    // Kill points by phase: early and late in evolution, in the robustness tests, while the
    // results are written; each killed run is resumed (and killed again once) until done.
    type Trigger = Box<dyn Fn(&Path) -> bool>;
    let triggers: Vec<(&str, Trigger)> = vec![
        (
            "the first generation",
            Box::new(|d: &Path| d.join("checkpoint/run0.json").exists()),
        ),
        (
            "evolution",
            Box::new(|d: &Path| {
                std::fs::read_to_string(d.join("history.csv")).is_ok_and(|h| h.lines().count() > 8)
            }),
        ),
        (
            "the robustness tests",
            Box::new(|d: &Path| trials_done(d) >= 1),
        ),
        (
            "late in the robustness tests",
            Box::new(|d: &Path| trials_done(d) >= 250),
        ),
        (
            "writing the results",
            Box::new(|d: &Path| d.join("fronts.svg").exists()),
        ),
    ];
    let mut interrupted_phases = Vec::new();
    for (k, (phase, trigger)) in triggers.iter().enumerate() {
        let dir = base.join(format!("killed-{k}"));
        let mut child = start(&mut headless(&cfg, &dir));
        if wait_for(&mut child, || trigger(&dir)) {
            kill9(&mut child);
            interrupted_phases.push(*phase);
            // Resume, kill the resume itself as soon as it has done something, resume again.
            let mut again = start(&mut resume(&dir));
            std::thread::sleep(Duration::from_millis(30));
            kill9(&mut again);
        }
        resumes(&dir, &format!("after a kill in {phase}"));
        assert_same_results(&reference, &dir, phase);
    }
    assert!(
        interrupted_phases.contains(&"evolution")
            && interrupted_phases.contains(&"the robustness tests"),
        "kills landed in evolution and in the robustness tests: {interrupted_phases:?}"
    );
}

#[test]
fn ctrl_c_during_the_robustness_tests_stops_them_and_resume_finishes_them() {
    let (base, cfg, reference) = with_reference("sigint");
    let dir = base.join("stopped");
    let mut child = start(&mut headless(&cfg, &dir));
    assert!(
        wait_for(&mut child, || trials_done(&dir) >= 1),
        "reached the tests"
    );
    let pid = child.id().to_string();
    assert!(
        Command::new("kill")
            .args(["-INT", &pid])
            .status()
            .expect("kill")
            .success()
    );
    let status = child.wait().expect("exits");
    assert_eq!(
        status.code(),
        Some(130),
        "Ctrl-C during the tests exits 130"
    );
    let s = summary(&dir);
    assert_eq!(
        s["interrupted"], true,
        "the summary says it was interrupted"
    );
    let total = summary(&reference)["robustness"]
        .as_array()
        .expect("trials")
        .len();
    let partial = s["robustness"].as_array().map_or(0, Vec::len);
    assert!(
        partial < total,
        "stopped before the end: {partial} of {total} trials"
    );
    resumes(&dir, "after Ctrl-C");
    assert_same_results(&reference, &dir, "resumed after Ctrl-C");
}

#[test]
fn a_panicking_run_ends_the_experiment_with_an_error_and_resume_recovers() {
    let (base, cfg, reference) = with_reference("panic");
    let dir = base.join("out");
    let started = Instant::now();
    let out = headless(&cfg, &dir)
        .env(rf_homing::experiment::faults::FAULT_ENV, "panic:1:2")
        .output()
        .expect("runs");
    assert!(started.elapsed() < Duration::from_secs(60), "no hang");
    assert_eq!(out.status.code(), Some(1), "a failed run exits 1");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("error: run 1: its thread panicked"), "{err}");
    let s = summary(&dir);
    assert_eq!(s["interrupted"], true);
    assert!(
        s["failures"][0]
            .as_str()
            .expect("failure")
            .contains("run 1"),
        "{s}"
    );
    // Without the fault, the experiment goes on from its checkpoints to the usual results.
    resumes(&dir, "after a panic");
    assert_same_results(&reference, &dir, "resumed after a panic");
}

/// Every file under a results folder is whole: JSON parses, PNG has its end chunk, no
/// temporary file is left.
fn assert_no_half_files(dir: &Path) {
    let mut stack = vec![dir.to_owned()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).expect("dir") {
            let p = e.expect("entry").path();
            let name = p.file_name().unwrap().to_string_lossy().into_owned();
            if p.is_dir() {
                stack.push(p);
                continue;
            }
            assert!(
                !name.ends_with(".tmp"),
                "a temporary file is left: {}",
                p.display()
            );
            let bytes = std::fs::read(&p).expect("read");
            if name.ends_with(".json") {
                serde_json::from_slice::<serde_json::Value>(&bytes)
                    .unwrap_or_else(|e| panic!("{} is not whole: {e}", p.display()));
            }
            if name.ends_with(".png") {
                assert!(
                    bytes.ends_with(b"IEND\xaeB\x60\x82"),
                    "{} is not whole",
                    p.display()
                );
            }
        }
    }
}

#[test]
fn a_full_disk_fails_the_run_with_a_message_and_leaves_no_half_file() {
    let base = scratch("full");
    // RLIMIT_FSIZE stands in for a full disk: a write past it fails with EFBIG, as one past
    // the end of the disk fails with ENOSPC (the shell ignores SIGXFSZ so that the write fails
    // instead of killing the process).
    let mut failures = 0;
    for limit_kib in [8, 40, 60, 90] {
        let dir = base.join(format!("limit-{limit_kib}"));
        let out = Command::new("bash")
            .arg("-c")
            .arg(format!(
                "trap '' XFSZ; ulimit -f {limit_kib}; exec \"$0\" --headless --quiet --config \"$1\" --out \"$2\""
            ))
            .arg(env!("CARGO_BIN_EXE_rf-homing"))
            .arg(repo("tests/data/tiny.toml"))
            .arg(&dir)
            .output()
            .expect("runs");
        let err = String::from_utf8_lossy(&out.stderr);
        if !out.status.success() {
            failures += 1;
            assert_eq!(out.status.code(), Some(1), "{limit_kib} KiB: {err}");
            assert!(
                err.contains("error: ") && err.contains("cannot write '"),
                "the message names the file: {err}"
            );
        }
        assert_no_half_files(&dir);
    }
    assert!(failures >= 2, "the small limits make the run fail");
}

#[test]
fn a_results_folder_holds_one_experiment_at_a_time() {
    let base = scratch("folder");
    let cfg = config(&base);
    let dir = base.join("out");
    let mut first = start(&mut headless(&cfg, &dir));
    assert!(wait_for(&mut first, || dir
        .join("checkpoint/run0.json")
        .exists()));
    // A second experiment into the same folder at the same time is refused.
    refused_with(
        headless(&cfg, &dir).arg("--force"),
        &["is in use by another rf-homing process"],
    );
    assert!(first.wait().expect("first ends").success());
    // Afterwards, the folder is not silently reused…
    refused_with(&mut headless(&cfg, &dir), &["is not empty", "--force"]);
    // …but --force clears it: nothing stale stays beside the new results.
    std::fs::write(dir.join("controllers/run9-id999.json"), "stale").expect("stale file");
    succeeds(headless(&repo("tests/data/tiny.toml"), &dir).arg("--force"));
    assert!(
        !dir.join("controllers/run9-id999.json").exists(),
        "the stale file is gone"
    );
    // And a resume with another configuration is refused, naming the difference.
    refused_with(
        resume(&dir).arg("--config").arg(&cfg),
        &["is not the one this folder's experiment was started with"],
    );
    // A folder without checkpoints cannot be resumed.
    let empty = base.join("empty");
    std::fs::create_dir_all(&empty).expect("dir");
    refused_with(&mut resume(&empty), &["no checkpoint to resume"]);
}
