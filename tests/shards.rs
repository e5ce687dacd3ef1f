//! Beyond one machine: an experiment run as shards and merged is bit-identical to the same experiment on one machine (with the global front alone tested too); merge refuses mixed, incomplete, missing or duplicated shards, naming the folder; a sweep's jobs run one by one and merge into one folder per setting with a report; the shards' recordings share one recording id.

#![allow(clippy::expect_used, clippy::unwrap_used)] // a panic is how a test reports failure

mod common;
use common::{
    assert_same_results, evaluate, headless, merge, repo, scratch, succeeds,
    summary_without_wall_time as summary, sweep, tiny_config,
};

use std::path::{Path, PathBuf};
use std::process::Command;

/// Runs `command`, which must succeed; its stdout.
fn run_ok(command: &mut Command) -> String {
    String::from_utf8_lossy(&succeeds(command).stdout).into_owned()
}

/// Runs `command`, which must be refused as bad input (exit 2); its stderr.
fn refused(command: &mut Command) -> String {
    let out = command.output().expect("runs");
    assert_eq!(out.status.code(), Some(2), "{command:?} is refused");
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// The recording id of an `.rrd`, read back with Rerun's own decoder.
fn recording_id(path: &Path) -> String {
    let file = std::fs::File::open(path).expect("rrd");
    for msg in re_log_encoding::DecoderApp::decode_eager(std::io::BufReader::new(file))
        .expect("rrd header")
    {
        if let Ok(re_log_types::LogMsg::SetStoreInfo(info)) = msg {
            return info.info.store_id.recording_id().to_string();
        }
    }
    panic!("no store info in {}", path.display());
}

/// The tiny experiment with three runs, so that three shards each hold one.
fn three_runs(dir: &Path) -> PathBuf {
    three_runs_with(dir, &[])
}

/// The tiny experiment with three runs and these edits besides.
fn three_runs_with(dir: &Path, edits: &[(&str, &str)]) -> PathBuf {
    let mut all = vec![("runs = 2", "runs = 3")];
    all.extend_from_slice(edits);
    tiny_config(dir, "three.toml", &all)
}

#[test]
fn shards_merged_are_bit_identical_to_one_machine() {
    let dir = scratch("merge");
    let cfg = three_runs(&dir);
    let whole = dir.join("whole");
    run_ok(&mut headless(&cfg, &whole));
    let mut shards = Vec::new();
    for i in 0..3 {
        let out = dir.join(format!("shard-{i}"));
        let rrd = dir.join(format!("shard-{i}.rrd"));
        run_ok(
            headless(&cfg, &out)
                .args(["--shard", &format!("{i}/3"), "--rerun-save"])
                .arg(&rrd),
        );
        let s = summary(&out);
        assert_eq!(s["shard"]["index"], i, "the shard says which it is");
        assert_eq!(s["runs"].as_array().expect("runs").len(), 1, "one run each");
        shards.push(out);
    }
    // The shards' recordings open as one: the same recording id, the experiment's identity.
    let ids: Vec<String> = (0..3)
        .map(|i| recording_id(&dir.join(format!("shard-{i}.rrd"))))
        .collect();
    assert!(ids.windows(2).all(|w| w[0] == w[1]), "{ids:?}");
    // In any order.
    let merged = dir.join("merged");
    run_ok(&mut merge(&merged, &[&shards[2], &shards[0], &shards[1]]));
    assert_same_results(&whole, &merged, "merged");
    // The merged folder is a whole experiment's: evaluate reads its test mazes from it.
    let evaluation = dir.join("evaluation");
    run_ok(&mut evaluate(&merged, &evaluation));
    assert_eq!(
        summary(&evaluation)["robustness"],
        summary(&whole)["robustness"]
    );
}

#[test]
fn merge_refuses_mixed_missing_duplicated_and_incomplete_shards_naming_the_folder() {
    let dir = scratch("refuse");
    let cfg = three_runs(&dir);
    let shard = |name: &str, i: usize, extra: &[&str]| {
        let out = dir.join(name);
        run_ok(
            headless(&cfg, &out)
                .args(["--shard", &format!("{i}/3")])
                .args(extra),
        );
        out
    };
    let (a, b, c) = (shard("a", 0, &[]), shard("b", 1, &[]), shard("c", 2, &[]));
    let other = shard("other", 2, &["--seed", "99"]);
    let out = dir.join("out");
    let merge = |parts: &[&Path]| refused(merge(&out, parts).arg("--force"));
    let err = merge(&[&a, &b, &other]);
    assert!(
        err.contains("holds another experiment") && err.contains("/other"),
        "{err}"
    );
    let err = merge(&[&a, &b]);
    assert!(
        err.contains("run 2 of 3 is in none of the folders"),
        "{err}"
    );
    let err = merge(&[&a, &b, &c, &a]);
    assert!(err.contains("run 0 is in both"), "{err}");
    std::fs::remove_file(c.join("summary.json")).expect("remove");
    let err = merge(&[&a, &b, &c]);
    assert!(
        err.contains("is incomplete") && err.contains("/c'"),
        "{err}"
    );
    let err = merge(&[&dir]);
    assert!(err.contains("is not an rf-homing results folder"), "{err}");
}

#[test]
fn a_sweep_runs_job_by_job_and_merges_into_settings_and_a_report() {
    let dir = scratch("sweep");
    let text = std::fs::read_to_string(repo("tests/data/tiny.toml")).expect("tiny")
        + "\n[sweep]\n\"pde.crossover_rate\" = [0.5, 0.9]\nseed = [1, 2]\n";
    let cfg = dir.join("sweep.toml");
    std::fs::write(&cfg, text).expect("config");
    let root = dir.join("jobs");
    let plan = run_ok(&mut sweep("plan", &cfg, "2", &root));
    assert!(plan.contains("8 jobs (4 settings × 2 shards)"), "{plan}");
    assert!(
        plan.contains("pde.crossover_rate = 0.9, seed = 2"),
        "{plan}"
    );
    for job in 0..8 {
        run_ok(
            sweep("run", &cfg, "2", &root)
                .args(["--job", &job.to_string()])
                .arg("--quiet"),
        );
    }
    let err = refused(sweep("run", &cfg, "2", &root).args(["--job", "8"]));
    assert!(err.contains("the sweep has 8 jobs"), "{err}");
    let merged = dir.join("merged");
    let shards = (0..4).flat_map(|s| (0..2).map(move |i| format!("setting-{s}/shard-{i}")));
    let shards = shards.map(|job| root.join(job));
    run_ok(&mut merge(&merged, &shards.collect::<Vec<_>>()));
    let report = std::fs::read_to_string(merged.join("SWEEP.md")).expect("report");
    assert_eq!(
        report.matches("\n| ").count(),
        1 + 4,
        "a header and four settings: {report}"
    );
    for file in [
        "sweep.json",
        "sweep-pde_crossover_rate.png",
        "sweep-seed.png",
    ] {
        assert!(merged.join(file).is_file(), "{file}");
    }
    // Setting 3 (crossover 0.9, seed 2) merged is that experiment run on one machine.
    let single = dir.join("single");
    let one_cfg = tiny_config(
        &dir,
        "one.toml",
        &[
            ("seed = 7", "seed = 2"),
            ("[pde]\n", "[pde]\ncrossover_rate = 0.9\n"),
        ],
    );
    run_ok(&mut headless(&one_cfg, &single));
    let (a, b) = (summary(&single), summary(&merged.join("setting-3")));
    assert_eq!(a["runs"], b["runs"], "the same runs");
    assert_eq!(a["robustness"], b["robustness"], "the same trials");
}

/// `robustness.controllers = "global"`: the tests take the global front alone — in a run on one
/// machine, after merging shards (which test every front they hold, the global front being the
/// merge's to know), and in `evaluate` of either folder.
#[test]
fn with_global_tests_the_global_front_alone_is_tested_whole_merged_and_evaluated() {
    let dir = scratch("global-tests");
    let cfg = three_runs_with(
        &dir,
        &[("trials = 1", "trials = 1\ncontrollers = \"global\"")],
    );
    let keys = |v: &serde_json::Value| -> std::collections::BTreeSet<(u64, u64)> {
        v.as_array()
            .expect("array")
            .iter()
            .map(|e| {
                let c = &e["controller"];
                (
                    c["run"].as_u64().expect("run"),
                    c["id"].as_u64().expect("id"),
                )
            })
            .collect()
    };
    let whole = dir.join("whole");
    run_ok(&mut headless(&cfg, &whole));
    let w = summary(&whole);
    let global = keys(&w["global_front"]);
    let every_front: usize = w["runs"]
        .as_array()
        .expect("runs")
        .iter()
        .map(|r| r["front"].as_array().expect("front").len())
        .sum();
    assert!(
        !global.is_empty() && global.len() < every_front,
        "the test needs a global front smaller than the runs' fronts: {} of {every_front}",
        global.len()
    );
    assert_eq!(
        keys(&w["robustness"]),
        global,
        "the trials are the global front's"
    );
    assert_eq!(keys(&w["robustness_per_controller"]), global);
    assert_eq!(
        w["robustness"].as_array().expect("trials").len(),
        global.len() * 2,
        "one trial in each of the two test mazes"
    );
    let mut shards = Vec::new();
    for i in 0..3 {
        let out = dir.join(format!("shard-{i}"));
        run_ok(headless(&cfg, &out).args(["--shard", &format!("{i}/3")]));
        shards.push(out);
    }
    let merged = dir.join("merged");
    run_ok(&mut merge(&merged, &[&shards[0], &shards[1], &shards[2]]));
    let m = summary(&merged);
    for key in [
        "global_front",
        "robustness",
        "robustness_summary",
        "robustness_per_controller",
    ] {
        assert_eq!(m[key], w[key], "merged: {key}");
    }
    for (name, folder) in [("whole", &whole), ("merged", &merged)] {
        let evaluation = dir.join(format!("evaluation-{name}"));
        run_ok(&mut evaluate(folder, &evaluation));
        assert_eq!(
            summary(&evaluation)["robustness"],
            w["robustness"],
            "{name}"
        );
    }
}
