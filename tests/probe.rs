//! The adversarial probe of the command line (issue 30), replayed: nothing a user owns is destroyed, nothing hangs, a refused command writes nothing, a resumed experiment ends file for file as an uninterrupted one, and every check agrees with what it checks. One test per finding, most serious first; `scripts/probe_cli.sh` runs this file.

#![allow(clippy::expect_used, clippy::unwrap_used)] // a panic is how a test reports failure

mod common;
use common::{
    bin, evaluate, headless, repo, resume, scratch, succeeds, summary_without_wall_time, sweep,
    tiny_config,
};

use std::collections::BTreeMap;
use std::ffi::OsStr;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

use rf_homing::output::files::LOCK_FILE;

/// Every file and folder under `dir`, by relative path: a file's bytes, `None` for a folder.
fn tree(dir: &Path) -> BTreeMap<PathBuf, Option<Vec<u8>>> {
    let mut out = BTreeMap::new();
    let mut stack = vec![dir.to_owned()];
    while let Some(d) = stack.pop() {
        let Ok(entries) = std::fs::read_dir(&d) else {
            continue;
        };
        for e in entries {
            let e = e.expect("entry");
            let p = e.path();
            let rel = p.strip_prefix(dir).expect("inside").to_owned();
            let kind = e.file_type().expect("type");
            if kind.is_dir() {
                out.insert(rel, None);
                stack.push(p);
            } else if kind.is_file() {
                out.insert(rel, Some(std::fs::read(&p).expect("read")));
            } else {
                // A FIFO or a device: never read (it could block), only seen.
                out.insert(rel, Some(b"(not a regular file)".to_vec()));
            }
        }
    }
    out
}

/// [`tree`] without the pids in the lock files (a command that locks a folder writes its pid
/// into the lock file there, which stays; the pid is no result).
fn unlocked_tree(dir: &Path) -> BTreeMap<PathBuf, Option<Vec<u8>>> {
    let mut t = tree(dir);
    for (path, bytes) in &mut t {
        if path.file_name().is_some_and(|n| n == LOCK_FILE) {
            *bytes = Some(Vec::new());
        }
    }
    t
}

/// `REPORT.md`'s text without its wall time (`… episodes in 1.2 s wall time`).
fn without_wall_time(report: &str) -> String {
    report
        .lines()
        .map(
            |line| match (line.find(" episodes in "), line.find(" s wall time")) {
                (Some(a), Some(b)) if a < b => {
                    format!("{} episodes in … {}", &line[..a], &line[b..])
                }
                _ => line.to_owned(),
            },
        )
        .collect::<Vec<_>>()
        .join("\n")
}

/// A results folder as two runs of one experiment must share it: every file's bytes, but
/// `summary.json` and `REPORT.md` without their wall times and the lock file without the pid
/// in it.
fn results_tree(dir: &Path) -> BTreeMap<PathBuf, Option<Vec<u8>>> {
    let mut t = unlocked_tree(dir);
    if let Some(Some(report)) = t.get_mut(Path::new("REPORT.md")) {
        *report = without_wall_time(&String::from_utf8_lossy(report)).into_bytes();
    }
    if dir.join("summary.json").is_file() {
        let s = summary_without_wall_time(dir);
        t.insert("summary.json".into(), Some(s.to_string().into_bytes()));
    }
    t
}

/// Asserts two trees are the same, naming the first path that differs.
fn assert_same_tree(
    expected: &BTreeMap<PathBuf, Option<Vec<u8>>>,
    found: &BTreeMap<PathBuf, Option<Vec<u8>>>,
    what: &str,
) {
    let only_expected: Vec<_> = expected
        .keys()
        .filter(|k| !found.contains_key(*k))
        .collect();
    let only_found: Vec<_> = found
        .keys()
        .filter(|k| !expected.contains_key(*k))
        .collect();
    assert!(
        only_expected.is_empty() && only_found.is_empty(),
        "{what}: missing {only_expected:?}, extra {only_found:?}"
    );
    for (k, v) in expected {
        assert!(found[k] == *v, "{what}: {} differs", k.display());
    }
}

/// Makes a FIFO at `path`.
fn mkfifo(path: &Path) {
    assert!(
        Command::new("mkfifo")
            .arg(path)
            .status()
            .expect("mkfifo")
            .success(),
        "mkfifo {}",
        path.display()
    );
}

/// Runs `command` to its end, failing the test if it is still running after `secs`.
fn within(secs: u64, command: &mut Command) -> Output {
    let mut child = command
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("starts");
    let reader = |mut pipe: Box<dyn Read + Send>| {
        std::thread::Builder::new()
            .name("probe-pipe".to_owned())
            .spawn(move || {
                let mut bytes = Vec::new();
                let _ = pipe.read_to_end(&mut bytes);
                bytes
            })
            .expect("a thread")
    };
    let stdout = reader(Box::new(child.stdout.take().expect("stdout")));
    let stderr = reader(Box::new(child.stderr.take().expect("stderr")));
    let started = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().expect("wait") {
            break status;
        }
        if started.elapsed() > Duration::from_secs(secs) {
            let _ = child.kill();
            let _ = child.wait();
            panic!("{command:?} hangs: still running after {secs} s");
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    Output {
        status,
        stdout: stdout.join().expect("stdout"),
        stderr: stderr.join().expect("stderr"),
    }
}

/// Runs `command` (of the binary) to its end within 60 s.
fn rf(command: &mut Command) -> Output {
    within(60, command)
}

/// Asserts the command was refused as bad input (exit 2); its stderr.
fn refused(out: &Output, what: &str) -> String {
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(2), "{what} is refused: {err}");
    err
}

/// Asserts the command succeeded; its stdout.
fn ok(out: &Output, what: &str) -> String {
    assert!(
        out.status.success(),
        "{what}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// Runs the tiny experiment (with `edits`) headless into `dir/<name>`; that folder.
fn experiment(dir: &Path, name: &str, edits: &[(&str, &str)]) -> PathBuf {
    let out = dir.join(name);
    let cfg = tiny_config(dir, &format!("{name}.toml"), edits);
    ok(&rf(&mut headless(&cfg, &out)), "the tiny experiment");
    out
}

/// The tiny experiment with three runs, as three shards `a`, `b`, `c` under `dir`.
fn three_shards(dir: &Path) -> Vec<PathBuf> {
    let cfg = tiny_config(dir, "three.toml", &[("runs = 2", "runs = 3")]);
    (0..3)
        .map(|i| {
            let out = dir.join(["a", "b", "c"][i]);
            let shard = format!("{i}/3");
            ok(
                &rf(headless(&cfg, &out).args(["--shard", &shard])),
                "a shard",
            );
            out
        })
        .collect()
}

fn merge_args<'a>(out: &'a Path, force: bool, shards: &'a [&'a Path]) -> Vec<&'a OsStr> {
    let mut args: Vec<&OsStr> = vec!["merge".as_ref(), "--out".as_ref(), out.as_os_str()];
    if force {
        args.push("--force".as_ref());
    }
    args.extend(shards.iter().map(|s| s.as_os_str()));
    args
}

/// `rf-homing merge` of `shards` into `out` (with `force`, over what is there).
fn merge(out: &Path, force: bool, shards: &[&Path]) -> Command {
    let mut command = bin();
    command.args(merge_args(out, force, shards));
    command
}

/// A process of this test, killed (SIGKILL) when dropped, so that a failing assertion leaves
/// nothing running.
struct Running(Child);

impl Drop for Running {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// Starts a long headless experiment (the tiny one with 100,000 generations) into `out` and
/// waits until its first checkpoint is written (its folder is then locked).
fn long_experiment(dir: &Path, out: &Path) -> Running {
    let cfg = tiny_config(
        dir,
        "long.toml",
        &[("generations = 3", "generations = 100000")],
    );
    let mut child = Running(
        headless(&cfg, out)
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("starts"),
    );
    let started = Instant::now();
    while !out.join("checkpoint/run0.json").exists() {
        assert!(
            child.0.try_wait().expect("wait").is_none(),
            "the long experiment runs"
        );
        assert!(started.elapsed() < Duration::from_secs(60), "it starts");
        std::thread::sleep(Duration::from_millis(5));
    }
    child
}

/// Sends `signal` (`INT`, `TERM`, `HUP`, `KILL`) to a process.
fn signal(pid: u32, signal: &str) {
    assert!(
        Command::new("kill")
            .args([format!("-{signal}"), pid.to_string()])
            .status()
            .expect("kill")
            .success()
    );
}

/// Waits until the process has a handler for SIGINT (its `/proc` status says it catches it),
/// at most `secs`; whether it has one.
fn catches_sigint(pid: u32, secs: u64) -> bool {
    let started = Instant::now();
    while started.elapsed() < Duration::from_secs(secs) {
        let status = std::fs::read_to_string(format!("/proc/{pid}/status")).unwrap_or_default();
        let caught = status
            .lines()
            .find_map(|l| l.strip_prefix("SigCgt:"))
            .and_then(|m| u64::from_str_radix(m.trim(), 16).ok());
        if caught.is_some_and(|m| m & 0b10 != 0) {
            return true;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    false
}

/// Waits for a child to end within `secs`; its exit code (`None`: killed by a signal).
fn ends_within(child: &mut Running, secs: u64, what: &str) -> Option<i32> {
    let started = Instant::now();
    loop {
        if let Some(status) = child.0.try_wait().expect("wait") {
            return status.code();
        }
        assert!(
            started.elapsed() < Duration::from_secs(secs),
            "{what}: still running {secs} s after the signal"
        );
        std::thread::sleep(Duration::from_millis(5));
    }
}

/// Issue 30, 1: `merge --out R --force` with a shard missing or given twice wiped R before it
/// found out. Everything that can be checked is checked before R is touched.
#[test]
fn merge_checks_every_shard_before_it_touches_the_merged_folder() {
    let dir = scratch("merge-first");
    let shards = three_shards(&dir);
    let (a, b, c) = (&shards[0], &shards[1], &shards[2]);
    let merged = dir.join("merged");
    ok(
        &rf(&mut merge(&merged, false, &[a, b, c])),
        "the whole merge",
    );
    let before = tree(&merged);
    let err = refused(&rf(&mut merge(&merged, true, &[a, b])), "a missing shard");
    assert!(
        err.contains("run 2 of 3 is in none of the folders"),
        "{err}"
    );
    assert_same_tree(
        &before,
        &tree(&merged),
        "after a refused merge (shard missing)",
    );
    let err = refused(
        &rf(&mut merge(&merged, true, &[a, b, c, a])),
        "a shard given twice",
    );
    assert!(err.contains("run 0 is in both"), "{err}");
    assert_same_tree(
        &before,
        &tree(&merged),
        "after a refused merge (shard twice)",
    );
}

/// Issue 30, 2: an experiment's `name` is a results folder's name under `results/`: `""` with
/// `--force` cleared the whole `results/` folder, an absolute path cleared that folder. A name
/// is a plain file name, refused otherwise by the config's validation (the GUI's too).
#[test]
fn an_experiment_name_must_be_a_plain_file_name() {
    let dir = scratch("name");
    let results = dir.join("results");
    std::fs::create_dir_all(results.join("paper")).expect("results");
    std::fs::write(results.join("paper/keep.txt"), "earlier results").expect("file");
    let elsewhere = dir.join("elsewhere");
    std::fs::create_dir_all(&elsewhere).expect("folder");
    std::fs::write(elsewhere.join("keep.txt"), "a user's file").expect("file");
    let before = tree(&dir);
    let absolute = format!("{}", elsewhere.display());
    for name in [
        "",
        " ",
        ".",
        "..",
        "a/b",
        "../results",
        absolute.as_str(),
        "a\\b",
    ] {
        let cfg = tiny_config(
            &dir,
            "named.toml",
            &[("name = \"tiny\"", &format!("name = {name:?}"))],
        );
        let mut before_cfg = before.clone();
        before_cfg.insert(
            "named.toml".into(),
            Some(std::fs::read(&cfg).expect("config")),
        );
        let out = within(
            60,
            bin()
                .current_dir(&dir)
                .args(["--headless", "--quiet", "--force", "--config"])
                .arg(&cfg),
        );
        let err = refused(&out, &format!("name = {name:?}"));
        assert!(
            err.contains("named.toml") && err.contains("name"),
            "names the file and the key: {err}"
        );
        assert_same_tree(&before_cfg, &tree(&dir), &format!("name = {name:?}"));
        // The same validation refuses it everywhere (the GUI validates with it).
        let mut config = rf_homing::experiment::config::ExperimentConfig::paper();
        config.name = name.to_owned();
        assert!(
            config.problems().iter().any(|p| p.starts_with("name ")),
            "name = {name:?}: {:?}",
            config.problems()
        );
    }
    let mut config = rf_homing::experiment::config::ExperimentConfig::paper();
    config.name = "tiny sweep 2".to_owned();
    assert!(config.problems().is_empty(), "{:?}", config.problems());
}

/// Issue 30, 3: a FIFO (or any file that is not a regular one) given as input hung the
/// command; it is refused, naming the file, before it is opened.
#[test]
fn a_fifo_or_a_folder_as_an_input_file_is_refused_without_hanging() {
    let dir = scratch("fifo");
    let fifo = dir.join("input.fifo");
    mkfifo(&fifo);
    let out = dir.join("out");
    let tiny = repo("tests/data/tiny.toml");
    let with = |mut command: Command, args: &[&OsStr]| {
        command.args(args);
        command
    };
    let cases = [
        (
            "check-maze",
            with(bin(), &["check-maze".as_ref(), fifo.as_os_str()]),
            1,
        ),
        (
            "--maze",
            with(
                headless(&tiny, &out),
                &["--maze".as_ref(), fifo.as_os_str()],
            ),
            2,
        ),
        ("--config", headless(&fifo, &out), 2),
        (
            "evaluate",
            with(
                bin(),
                &[
                    "evaluate".as_ref(),
                    fifo.as_os_str(),
                    "--mazes".as_ref(),
                    "arena".as_ref(),
                    "--out".as_ref(),
                    out.as_os_str(),
                ],
            ),
            2,
        ),
        (
            "sweep plan",
            with(
                bin(),
                &["sweep".as_ref(), "plan".as_ref(), fifo.as_os_str()],
            ),
            2,
        ),
    ];
    for (what, mut command, code) in cases {
        let run = within(20, &mut command);
        let err = String::from_utf8_lossy(&run.stderr);
        assert_eq!(run.status.code(), Some(code), "{what}: {err}");
        assert!(
            err.contains("input.fifo") && err.contains("not a regular file"),
            "{what}: names the file and the problem: {err}"
        );
        assert!(!out.exists(), "{what}: nothing written");
        if what == "--maze" {
            assert!(
                err.contains("--maze: maze file"),
                "the flag is named: {err}"
            );
        }
    }
    let folder = dir.join("a-folder.json");
    std::fs::create_dir_all(&folder).expect("folder");
    let run = within(20, bin().arg("check-maze").arg(&folder));
    assert!(
        String::from_utf8_lossy(&run.stderr).contains("not a regular file"),
        "a folder is no maze file"
    );
    // On --resume, a FIFO in place of a run's checkpoint or of the trials' file.
    for file in ["checkpoint/run0.json", "checkpoint/trials.jsonl"] {
        let results = experiment(&dir, &format!("results-{}", file.replace('/', "-")), &[]);
        std::fs::remove_file(results.join(file)).expect("remove");
        mkfifo(&results.join(file));
        let before = unlocked_tree(&results);
        let err = refused(&within(20, &mut resume(&results)), file);
        assert!(
            err.contains(file) && err.contains("not a regular file"),
            "{file}: {err}"
        );
        assert_same_tree(&before, &unlocked_tree(&results), file);
    }
}

/// Issue 30, 4: a bad `--rerun-save` was found after `--out --force` had cleared the folder
/// (headless and `evaluate`). Every output path is checked before anything is cleared.
#[test]
fn a_bad_rerun_save_is_refused_before_the_results_folder_is_touched() {
    let dir = scratch("rerun-save");
    let results = experiment(&dir, "results", &[]);
    let evaluation = dir.join("evaluation");
    ok(&rf(&mut evaluate(&results, &evaluation)), "an evaluation");
    let missing_folder = dir.join("no-such-folder/run.rrd");
    let a_folder = dir.join("a-folder.rrd");
    std::fs::create_dir_all(&a_folder).expect("folder");
    let fifo = dir.join("a-fifo.rrd");
    mkfifo(&fifo);
    let tiny = repo("tests/data/tiny.toml");
    for rrd in [&missing_folder, &a_folder, &fifo] {
        let before = tree(&dir);
        for (command, mut run) in [
            ("headless", headless(&tiny, &results)),
            ("evaluate", evaluate(&results, &evaluation)),
        ] {
            let what = format!("{command} with a bad --rerun-save");
            let err = refused(
                &within(20, run.args(["--force", "--rerun-save"]).arg(rrd)),
                &what,
            );
            assert!(err.contains("--rerun-save"), "{what}: {err}");
            assert_same_tree(&before, &tree(&dir), &what);
        }
    }
}

/// Issue 30, 5: `--shards` had no upper bound (a panic on capacity overflow, an abort on
/// allocation); it is bounded as a shard count is: at least 1, at most the runs (each shard
/// holds a run).
#[test]
fn shard_counts_are_bounded_by_the_runs() {
    let tiny = repo("tests/data/tiny.toml");
    let dir = scratch("shards");
    let root = dir.join("jobs");
    for shards in ["18446744073709551615", "100000000", "3", "0"] {
        for command in [&["plan"][..], &["run", "--job", "0"][..]] {
            let (verb, rest) = command.split_first().expect("a verb");
            let err = refused(
                &within(
                    20,
                    sweep(verb, &tiny, shards, &root)
                        .current_dir(&dir)
                        .args(rest),
                ),
                &format!("--shards {shards}"),
            );
            assert!(err.contains("--shards"), "{err}");
            assert!(!root.exists(), "nothing written");
        }
    }
    for shard in ["2/3", "0/18446744073709551615"] {
        let out = dir.join("out");
        let err = refused(
            &rf(headless(&tiny, &out).args(["--shard", shard])),
            &format!("--shard {shard} of a 2-run experiment"),
        );
        assert!(err.contains("--shard") && err.contains("2 runs"), "{err}");
        assert!(!out.exists(), "nothing written");
    }
    let plan = ok(
        &rf(bin()
            .args(["sweep", "plan"])
            .arg(&tiny)
            .args(["--shards", "2"])),
        "two shards of two runs",
    );
    assert!(plan.contains("2 jobs (1 settings × 2 shards)"), "{plan}");
}

/// Issue 30, 6: `--force` cleared a folder while another run wrote into a folder inside it
/// (killing that run's results). A lock held anywhere below the folder refuses it.
#[test]
fn force_refuses_a_folder_with_an_experiment_running_inside_it() {
    let dir = scratch("nested-lock");
    let parent = dir.join("parent");
    let mut running = long_experiment(&dir, &parent.join("exp"));
    let tiny = repo("tests/data/tiny.toml");
    let err = refused(
        &rf(headless(&tiny, &parent).arg("--force")),
        "--force over a running experiment",
    );
    assert!(err.contains("in use by another rf-homing process"), "{err}");
    assert!(err.contains("exp"), "names the folder in use: {err}");
    assert!(
        parent.join("exp/checkpoint/experiment.json").is_file(),
        "the running experiment's files are there"
    );
    assert!(
        running.0.try_wait().expect("wait").is_none(),
        "the running experiment goes on"
    );
}

/// Issue 30, 7: Ctrl-C did not stop `generate-mazes` or `merge` (started where SIGINT is
/// ignored, as a shell's background job is), and SIGTERM/SIGHUP killed `merge` mid-write,
/// leaving a folder a plain re-merge refused. Every subcommand stops on the first signal, and a
/// second `merge` finishes what the first began (after a signal or `kill -9`).
#[test]
fn every_subcommand_stops_on_the_first_signal_and_merge_finishes_on_a_second_try() {
    let dir = scratch("signals");
    // generate-mazes, SIGINT ignored by inheritance.
    let mazes = dir.join("mazes");
    let mut child = Running(
        Command::new("bash")
            .arg("-c")
            .arg("trap '' INT; exec \"$0\" generate-mazes --count 100000 --out \"$1\"")
            .arg(env!("CARGO_BIN_EXE_rf-homing"))
            .arg(&mazes)
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("starts"),
    );
    catches_sigint(child.0.id(), 5);
    std::thread::sleep(Duration::from_millis(200));
    signal(child.0.id(), "INT");
    assert_eq!(
        ends_within(&mut child, 30, "generate-mazes after SIGINT"),
        Some(130),
        "generate-mazes stops on SIGINT"
    );
    for (path, bytes) in tree(&mazes) {
        let name = path.to_string_lossy().into_owned();
        assert!(!name.ends_with(".tmp"), "no temporary file left: {name}");
        if name.ends_with(".json") {
            serde_json::from_slice::<serde_json::Value>(&bytes.expect("a file"))
                .unwrap_or_else(|e| panic!("{name} is whole: {e}"));
        }
    }
    // merge, stopped by each signal while it writes (slowed down to be caught there), or
    // killed; the same merge again finishes it.
    let shards = three_shards(&dir);
    let refs: Vec<&Path> = shards.iter().map(PathBuf::as_path).collect();
    let reference = dir.join("reference");
    ok(&rf(&mut merge(&reference, false, &refs)), "a whole merge");
    let expected = results_tree(&reference);
    for sig in ["INT", "TERM", "HUP", "KILL"] {
        let out = dir.join(format!("merged-{sig}"));
        let mut command = Command::new("bash");
        command
            .arg("-c")
            .arg("trap '' INT; exec \"$@\"")
            .arg("merge")
            .arg(env!("CARGO_BIN_EXE_rf-homing"))
            .args(merge_args(&out, false, &refs))
            .env(rf_homing::experiment::faults::FAULT_ENV, "slow-merge:150")
            .stdout(Stdio::null())
            .stderr(Stdio::null());
        let mut child = Running(command.spawn().expect("starts"));
        let started = Instant::now();
        while !out.join("checkpoint/experiment.json").exists() {
            assert!(
                started.elapsed() < Duration::from_secs(30),
                "{sig}: merge starts writing"
            );
            std::thread::sleep(Duration::from_millis(2));
        }
        signal(child.0.id(), sig);
        let code = ends_within(&mut child, 30, &format!("merge after SIG{sig}"));
        if sig != "KILL" {
            assert_eq!(code, Some(130), "merge stops on SIG{sig}");
        }
        assert!(
            !out.join("summary.json").exists(),
            "SIG{sig}: the merge stopped before its end"
        );
        ok(&rf(&mut merge(&out, false, &refs)), "the same merge again");
        assert_same_tree(
            &expected,
            &results_tree(&out),
            &format!("merged after SIG{sig}"),
        );
    }
}

/// Issue 30, 8: after Ctrl-C and `--resume`, `controllers/` kept files that are in no front;
/// `kill -9` left temporary files that stayed after a successful resume. A resumed folder equals
/// an uninterrupted run's, file for file (wall times and the lock's pid aside).
#[test]
fn a_resumed_folder_equals_an_uninterrupted_one_file_for_file() {
    let dir = scratch("resume-tree");
    let cfg = tiny_config(
        &dir,
        "longer.toml",
        &[
            ("generations = 3", "generations = 300"),
            ("trials = 1", "trials = 4"),
        ],
    );
    let reference = dir.join("reference");
    let run = |out: &Path| headless(&cfg, out);
    succeeds(&mut run(&reference));
    let expected = results_tree(&reference);
    for sig in ["INT", "KILL"] {
        let out = dir.join(format!("stopped-{sig}"));
        let mut child = Running(
            run(&out)
                .stdout(Stdio::null())
                .stderr(Stdio::null())
                .spawn()
                .expect("starts"),
        );
        let started = Instant::now();
        while !std::fs::read_to_string(out.join("history.csv"))
            .is_ok_and(|h| h.lines().count() > 40)
        {
            assert!(started.elapsed() < Duration::from_secs(60), "it runs");
            std::thread::sleep(Duration::from_millis(2));
        }
        signal(child.0.id(), sig);
        let code = ends_within(&mut child, 30, &format!("SIG{sig}"));
        if sig == "INT" {
            assert_eq!(code, Some(130), "Ctrl-C stops it with its results so far");
            assert!(out.join("summary.json").is_file());
        } else {
            // What a kill -9 in the middle of a write leaves: temporary files.
            for tmp in [
                ".summary.json.4194303-0.tmp",
                "checkpoint/.run0.json.4194303-1.tmp",
                "controllers/.run0-id1.json.4194303-2.tmp",
            ] {
                std::fs::create_dir_all(out.join(tmp).parent().expect("parent")).expect("dir");
                std::fs::write(out.join(tmp), "half a file").expect("tmp");
            }
        }
        succeeds(&mut resume(&out));
        assert_same_tree(
            &expected,
            &results_tree(&out),
            &format!("resumed after SIG{sig}"),
        );
    }
}

/// Issue 30, 9: refused commands wrote: a lock file into a user's non-empty folder, `--out` of
/// a refused merge, one setting of a refused sweep merge, the folder of a refused `--resume`. A
/// refused command writes nothing.
#[test]
fn a_refused_command_writes_nothing() {
    let dir = scratch("refused");
    let tiny = repo("tests/data/tiny.toml");
    // A user's folder that holds files.
    let user = dir.join("user");
    std::fs::create_dir_all(&user).expect("folder");
    std::fs::write(user.join("notes.txt"), "mine").expect("file");
    let before = tree(&user);
    refused(
        &rf(&mut headless(&tiny, &user)),
        "a run into a user's folder",
    );
    assert_same_tree(&before, &tree(&user), "a refused run");
    let results = experiment(&dir, "results", &[]);
    let err = refused(
        &rf(&mut evaluate(&results, &user)),
        "an evaluation into a user's folder",
    );
    assert!(err.contains("is not empty"), "{err}");
    assert_same_tree(&before, &tree(&user), "a refused evaluation");
    // A refused --resume of a folder that does not exist.
    let missing = dir.join("missing");
    refused(
        &rf(bin().arg("--headless").arg("--resume").arg(&missing)),
        "--resume of nothing",
    );
    assert!(!missing.exists(), "a refused --resume creates nothing");
    // A refused merge.
    let shards = three_shards(&dir);
    let merged = dir.join("merged");
    refused(
        &rf(&mut merge(&merged, false, &[&shards[0], &shards[1]])),
        "a merge with a shard missing",
    );
    assert!(!merged.exists(), "a refused merge creates nothing");
    // A refused sweep merge: setting 1 lacks a shard.
    let text = std::fs::read_to_string(&tiny).expect("tiny") + "\n[sweep]\nseed = [1, 2]\n";
    let cfg = dir.join("sweep.toml");
    std::fs::write(&cfg, text).expect("config");
    let root = dir.join("jobs");
    for job in 0..3 {
        ok(
            &rf(sweep("run", &cfg, "2", &root)
                .args(["--job", &job.to_string()])
                .arg("--quiet")),
            "a sweep job",
        );
    }
    let jobs: Vec<PathBuf> = [
        "setting-0/shard-0",
        "setting-0/shard-1",
        "setting-1/shard-0",
    ]
    .iter()
    .map(|j| root.join(j))
    .collect();
    let refs: Vec<&Path> = jobs.iter().map(PathBuf::as_path).collect();
    let err = refused(
        &rf(&mut merge(&merged, false, &refs)),
        "a sweep merge with a job missing",
    );
    assert!(
        err.contains("run 1 of 2 is in none of the folders"),
        "{err}"
    );
    assert!(!merged.exists(), "a refused sweep merge creates nothing");
}

/// Issue 30, 10: an empty arena with an emitter range of 0.01 or 0.011 m (the documented
/// minimum is 0.01) was refused as closed by walls: no grid cell's centre lay in the range.
/// The reachability check agrees with the geometry at every allowed range.
#[test]
fn the_reachability_check_agrees_with_the_geometry_at_every_allowed_range() {
    use rf_homing::model::maze::{Maze, Obstacle};
    let dir = scratch("range");
    let arena = std::fs::read_to_string(repo("mazes/arena.json")).expect("arena");
    for range in ["0.01", "0.011", "0.012", "0.0141", "0.015", "0.02"] {
        let path = dir.join(format!("range-{range}.json"));
        std::fs::write(
            &path,
            arena.replace("\"range_m\": 0.3", &format!("\"range_m\": {range}")),
        )
        .expect("maze");
        ok(
            &rf(bin().arg("check-maze").arg(&path)),
            &format!("an empty arena with range {range} m"),
        );
    }
    let base = Maze::load(&repo("mazes/arena.json")).expect("arena");
    let radius_m = 0.0285;
    for k in 0..=20 {
        let range_m = 0.01 + 0.001 * f64::from(k);
        for (i, j) in (0..7).flat_map(|i| (0..7).map(move |j| (i, j))) {
            // Anywhere the robot's body fits, on and off the grid's centres.
            let e = [0.04 + 0.1537 * f64::from(i), 0.04 + 0.1491 * f64::from(j)];
            let mut maze = base.clone();
            maze.emitter.position_m = e;
            maze.emitter.range_m = range_m;
            assert_eq!(
                maze.problems(),
                Vec::<String>::new(),
                "emitter at {e:?}, range {range_m} m"
            );
        }
        // Where geometry says no: an emitter against a wall, farther than the range from any
        // place the robot's centre can be, and one boxed in by obstacles.
        let mut walled = base.clone();
        walled.emitter.position_m = [0.001, 0.5];
        walled.emitter.range_m = range_m;
        assert!(
            range_m >= radius_m - 0.001 || walled.reachability_problem().is_some(),
            "against the wall, range {range_m} m"
        );
        let mut boxed = base.clone();
        boxed.emitter.position_m = [0.7, 0.7];
        boxed.emitter.range_m = range_m;
        boxed.obstacles = [
            ([0.7, 0.66], [0.1, 0.02]),
            ([0.7, 0.74], [0.1, 0.02]),
            ([0.66, 0.7], [0.02, 0.1]),
            ([0.74, 0.7], [0.02, 0.1]),
        ]
        .map(|(center_m, size_m)| Obstacle {
            center_m,
            size_m,
            rotation_deg: 0.0,
        })
        .to_vec();
        assert!(
            boxed.reachability_problem().is_some(),
            "boxed in, range {range_m} m"
        );
    }
}

/// Issue 30, 11: `sweep plan` accepted a setting whose maze file does not exist (it failed
/// later, in `sweep run`), and `sweep run --shards 4 --job 1` on a folder made with `--shards 2`
/// resumed it as another shard. Both are refused, naming the problem.
#[test]
fn sweep_plan_checks_every_setting_and_a_job_resumes_only_its_own_shard() {
    let dir = scratch("sweep-checks");
    let tiny = std::fs::read_to_string(repo("tests/data/tiny.toml")).expect("tiny");
    let cfg = dir.join("mazes.toml");
    std::fs::write(
        &cfg,
        tiny.clone() + "\n[sweep]\n\"evolution.mazes\" = [[\"arena\"], [\"missing.json\"]]\n",
    )
    .expect("config");
    let err = refused(
        &rf(bin().args(["sweep", "plan"]).arg(&cfg)),
        "a setting with a missing maze",
    );
    assert!(
        err.contains("missing.json") && err.contains("sweep setting 1"),
        "{err}"
    );
    let cfg = dir.join("four.toml");
    std::fs::write(&cfg, tiny.replace("runs = 2", "runs = 4")).expect("config");
    let root = dir.join("jobs");
    let job = |shards: &str| rf(sweep("run", &cfg, shards, &root).args(["--job", "1", "--quiet"]));
    ok(&job("2"), "job 1 of 2 shards");
    let before = unlocked_tree(&root);
    let err = refused(&job("4"), "job 1 of 4 shards in the folder of job 1 of 2");
    assert!(
        err.contains("shard 1 of 2") && err.contains("shard 1 of 4"),
        "{err}"
    );
    assert_same_tree(&before, &unlocked_tree(&root), "a refused job");
}

/// Issue 30, 12: a run's checkpoint swapped in from another experiment of the same seed was
/// resumed (exit 1 and a summary with failures). It is refused at load, naming the file, and
/// nothing is written.
#[test]
fn a_run_checkpoint_of_another_experiment_is_refused_at_load() {
    let dir = scratch("swapped");
    let mine = experiment(&dir, "mine", &[]);
    let other = experiment(
        &dir,
        "other",
        &[("population = 8\n", "population = 8\ncrossover_rate = 0.9\n")],
    );
    std::fs::copy(
        other.join("checkpoint/run0.json"),
        mine.join("checkpoint/run0.json"),
    )
    .expect("swap");
    let before = unlocked_tree(&mine);
    let err = refused(&rf(&mut resume(&mine)), "a swapped checkpoint");
    assert!(
        err.contains("run0.json") && err.contains("another experiment"),
        "{err}"
    );
    assert_same_tree(&before, &unlocked_tree(&mine), "a refused resume");
    // One without an identity (as format 1 wrote them) is another folder's too…
    let mut unstamped = common::json(&other.join("checkpoint/run0.json"));
    unstamped
        .as_object_mut()
        .expect("object")
        .remove("identity");
    std::fs::write(mine.join("checkpoint/run0.json"), unstamped.to_string()).expect("write");
    let err = refused(&rf(&mut resume(&mine)), "a run file without an identity");
    assert!(
        err.contains("run0.json") && err.contains("no experiment identity"),
        "{err}"
    );
    // …but a folder of format 1, whose run files carry none, still resumes.
    let legacy = experiment(&dir, "legacy", &[]);
    let cp = legacy.join("checkpoint");
    let text = std::fs::read_to_string(cp.join("experiment.json")).expect("experiment.json");
    std::fs::write(
        cp.join("experiment.json"),
        text.replace("rf-homing-checkpoint/2", "rf-homing-checkpoint/1"),
    )
    .expect("format 1");
    for run in ["run0.json", "run1.json"] {
        let mut v = common::json(&cp.join(run));
        v.as_object_mut().expect("object").remove("identity");
        std::fs::write(cp.join(run), v.to_string()).expect("write");
    }
    succeeds(&mut resume(&legacy));
}

/// Issue 30, 13: `generate-mazes` wrote into a folder locked by a running experiment, and
/// `evaluate R --out R --force` replaced an experiment with its own evaluation (as `merge`
/// could replace a shard with the merge). Both are refused.
#[test]
fn no_command_writes_over_a_running_experiment_or_its_own_inputs() {
    let dir = scratch("over-inputs");
    let busy = dir.join("busy");
    let running = long_experiment(&dir, &busy);
    let err = refused(
        &rf(bin()
            .args(["generate-mazes", "--count", "2", "--out"])
            .arg(&busy)),
        "generate-mazes into a running experiment's folder",
    );
    assert!(err.contains("in use by another rf-homing process"), "{err}");
    assert!(
        !busy.join("mixed-0-0.json").exists() && !busy.join("contact-sheet.png").exists(),
        "no maze written there"
    );
    drop(running);
    let results = experiment(&dir, "results", &[]);
    let before = tree(&results);
    let controller = std::fs::read_dir(results.join("controllers"))
        .expect("controllers")
        .next()
        .expect("a controller")
        .expect("entry")
        .path();
    let err = refused(
        &rf(evaluate(&results, &results).arg("--force")),
        "evaluate R --out R --force",
    );
    assert!(err.contains("--out"), "{err}");
    assert_same_tree(&before, &tree(&results), "evaluate over its own source");
    let err = refused(
        &rf(evaluate(&controller, &results).args(["--mazes", "arena", "--force"])),
        "evaluate R/controllers/C --out R --force",
    );
    assert!(err.contains("--out"), "{err}");
    assert_same_tree(
        &before,
        &tree(&results),
        "evaluate over its own source's folder",
    );
    let shards = three_shards(&dir);
    let refs: Vec<&Path> = shards.iter().map(PathBuf::as_path).collect();
    let before = tree(&dir);
    let err = refused(
        &rf(&mut merge(&shards[0], true, &refs)),
        "merge over a shard",
    );
    assert!(err.contains("--out"), "{err}");
    assert_same_tree(&before, &tree(&dir), "merge over a shard");
}

/// Issue 30, 14: each key within its bound, a configuration could ask for about 10¹⁵
/// episodes. The episodes an experiment can take, counted as its runs count them, are bounded,
/// and a refusal says what it would cost.
#[test]
fn the_episodes_of_an_experiment_are_bounded_and_a_refusal_says_the_cost() {
    let dir = scratch("episodes");
    let cfg = tiny_config(
        &dir,
        "huge.toml",
        &[
            ("runs = 2", "runs = 10000"),
            ("generations = 3", "generations = 100000"),
            ("population = 8\n\n[nsga2]", "population = 10000\n\n[nsga2]"),
        ],
    );
    let out = dir.join("out");
    let err = refused(
        &rf(&mut headless(&cfg, &out)),
        "an experiment of 10^13 evaluations",
    );
    assert!(
        err.contains("huge.toml") && err.contains("episodes") && err.contains("core-years"),
        "{err}"
    );
    assert!(!out.exists(), "nothing written");
    // The bundled experiments are well within it.
    for name in ["paper", "robust", "generalise"] {
        let path = repo(&format!("assets/experiments/{name}.toml"));
        let config =
            rf_homing::experiment::config::ExperimentConfig::load_file(&path).expect("bundled");
        assert!(
            config.problems().is_empty(),
            "{name}: {:?}",
            config.problems()
        );
    }
}
