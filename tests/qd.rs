//! Quality-diversity runs hold the project's guarantees: MAP-Elites and MOME give the same bits for any thread count, run as shards and merged they equal one machine's run, and killed with SIGKILL then resumed they equal the uninterrupted run — on Kheperax's task and on the paper's.

#![allow(clippy::expect_used, clippy::unwrap_used)] // a panic is how a test reports failure

mod common;
use common::{
    assert_same_results, evaluate, headless, merge, repo, resume, scratch, succeeds,
    summary_without_wall_time as summary,
};

use std::path::{Path, PathBuf};
use std::process::Stdio;
use std::time::{Duration, Instant};

/// The tiny MOME experiment on Kheperax's task, with `edit` applied to its text.
fn mome(dir: &Path, name: &str, edit: impl Fn(String) -> String) -> PathBuf {
    let text = std::fs::read_to_string(repo("tests/data/tiny-mome.toml")).expect("tiny-mome");
    write_config(dir, name, &edit(text))
}

/// `text` written into `dir` as `<name>.toml`; its path.
fn write_config(dir: &Path, name: &str, text: &str) -> PathBuf {
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, text).expect("config");
    path
}

/// MAP-Elites on the paper's homing task: the tiny PDE experiment's robot and arena, a 5 × 5
/// grid over the share of steps near a wall and the share the emitter is heard.
fn map_elites_homing(dir: &Path, name: &str, edit: impl Fn(String) -> String) -> PathBuf {
    let text = std::fs::read_to_string(repo("tests/data/tiny.toml"))
        .expect("tiny")
        .replace("algorithm = \"pde\"", "algorithm = \"map-elites\"")
        .replace(
            "[nsga2]\npopulation = 8\n",
            "[map_elites]\nbatch_size = 8\ninitial_population = 8\n\n[map_elites.archive]\n\
             kind = \"grid\"\nbins = [5, 5]\n\n[descriptor]\nkind = \"walls_and_signal\"\n",
        );
    assert!(
        text.contains("[map_elites]"),
        "the tiny config changed shape"
    );
    write_config(dir, name, &edit(text))
}

/// Runs the experiment file `cfg` headless into `out` (with `extra` arguments), which must
/// succeed.
fn run_ok(cfg: &Path, out: &Path, extra: &[&str]) {
    succeeds(headless(cfg, out).args(extra));
}

/// The number `key` of the `qd` object of the results folder `dir`'s summary.
fn qd_score(dir: &Path, key: &str) -> f64 {
    summary(dir)["qd"][key]
        .as_f64()
        .unwrap_or_else(|| panic!("qd.{key} in {}", dir.display()))
}

/// The two folders hold the same results, and a QD run's: its summary's `qd` object.
fn assert_same(reference: &Path, other: &Path, what: &str) {
    assert!(
        summary(reference)["qd"].is_object(),
        "{what}: the summary has its qd object"
    );
    assert_same_results(reference, other, what);
}

#[test]
fn map_elites_and_mome_give_the_same_bits_for_any_thread_count() {
    let dir = scratch("qd-threads");
    let configs = [
        ("mome", mome(&dir, "mome", |t| t)),
        (
            "map-elites",
            mome(&dir, "me", |t| {
                t.replace("algorithm = \"mome\"", "algorithm = \"map-elites\"")
                    .replace("[mome]", "[map_elites]")
                    .replace("[mome.archive]", "[map_elites.archive]")
                    .replace("max_front = 4\n", "")
                    .replace("hidden_neuron_genes = true", "hidden_neuron_genes = false")
            }),
        ),
        (
            "map-elites on homing",
            map_elites_homing(&dir, "homing", |t| t),
        ),
    ];
    for (what, cfg) in configs {
        let one = dir.join(format!("{what}-1"));
        let three = dir.join(format!("{what}-3"));
        run_ok(&cfg, &one, &["--threads", "1"]);
        run_ok(&cfg, &three, &["--threads", "3"]);
        assert_same(&one, &three, what);
        assert!(
            qd_score(&one, "coverage_pct") > 0.0,
            "{what}: the archive holds elites"
        );
    }
}

#[test]
fn mome_shards_merged_equal_one_machine() {
    let dir = scratch("qd-shards");
    let cfg = mome(&dir, "three", |t| t.replace("runs = 2", "runs = 3"));
    let whole = dir.join("whole");
    run_ok(&cfg, &whole, &[]);
    let mut shards = Vec::new();
    for i in 0..3 {
        let out = dir.join(format!("shard-{i}"));
        run_ok(&cfg, &out, &["--shard", &format!("{i}/3")]);
        shards.push(out);
    }
    let merged = dir.join("merged");
    succeeds(&mut merge(&merged, &[&shards[1], &shards[2], &shards[0]]));
    assert_same(&whole, &merged, "merged");
    assert!(
        qd_score(&merged, "moqd_score") > 0.0,
        "the merged summary keeps MOME's score"
    );
}

#[test]
fn killed_qd_runs_resume_to_the_uninterrupted_bits() {
    let dir = scratch("qd-kill");
    let configs = [
        (
            "mome",
            mome(&dir, "mome", |t| {
                t.replace("generations = 4", "generations = 40")
                    .replace("batch_size = 64", "batch_size = 256")
            }),
        ),
        (
            "map-elites on homing",
            map_elites_homing(&dir, "homing", |t| {
                t.replace("generations = 3", "generations = 60")
                    .replace("batch_size = 8", "batch_size = 16")
            }),
        ),
    ];
    for (what, cfg) in configs {
        let reference = dir.join(format!("{what}-reference"));
        run_ok(&cfg, &reference, &[]);
        let killed = dir.join(format!("{what}-killed"));
        let mut child = headless(&cfg, &killed)
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("starts");
        // Kill it in evolution, once a checkpoint and a few generations are on disk.
        let start = Instant::now();
        let mut landed = false;
        while start.elapsed() < Duration::from_secs(120) {
            if child.try_wait().expect("try_wait").is_some() {
                break;
            }
            let generations = std::fs::read_to_string(killed.join("history.csv"))
                .map_or(0, |h| h.lines().count());
            if killed.join("checkpoint/run0.json").exists() && generations > 3 {
                landed = true;
                break;
            }
            std::thread::sleep(Duration::from_millis(2));
        }
        // SIGKILL: no handler runs, nothing is flushed (a no-op once it has ended).
        let _ = child.kill();
        let _ = child.wait();
        let o = resume(&killed).output().expect("runs");
        assert!(
            o.status.success(),
            "{what}: resume: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        assert_same(&reference, &killed, what);
        assert!(landed, "{what}: the kill landed in evolution");
    }
}

#[test]
fn evaluate_tests_every_elite_of_an_archive_file_and_refuses_a_bad_one_naming_it() {
    let dir = scratch("qd-evaluate");
    let cfg = map_elites_homing(&dir, "homing", |t| t);
    let results = dir.join("results");
    run_ok(&cfg, &results, &[]);
    let archive = results.join("archive/run0.json");
    let file: serde_json::Value =
        serde_json::from_slice(&std::fs::read(&archive).expect("archive")).expect("json");
    let elites = file["elites"].as_array().expect("elites").len();
    assert!(elites > 1, "an archive of several elites");
    let out = dir.join("evaluation");
    succeeds(evaluate(&archive, &out).args(["--mazes", "o-maze", "--trials", "2"]));
    let s = common::summary(&out);
    assert_eq!(
        s["robustness"].as_array().expect("trials").len(),
        elites * 2,
        "two trials of every elite"
    );
    // An archive of a format this version does not read is refused, naming the file.
    let bad = dir.join("future.json");
    let text = std::fs::read_to_string(&archive)
        .expect("archive")
        .replace("rf-homing-archive/1", "rf-homing-archive/9");
    std::fs::write(&bad, text).expect("write");
    let o = evaluate(&bad, &dir.join("refused"))
        .args(["--mazes", "o-maze"])
        .output()
        .expect("evaluate");
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "refused: {err}");
    assert!(
        err.contains("future.json") && err.contains("rf-homing-archive/9"),
        "{err}"
    );
}
