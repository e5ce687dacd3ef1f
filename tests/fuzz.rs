//! Fuzzing the parsers and loaders (`rf_homing::fuzzing`): mutated seed files — bytes flipped, spans cut or doubled, numbers swapped for the values that break parsers — must never make one panic or hang. Briefly in CI; `RF_HOMING_FUZZ_SECS=N` fuzzes each target for N seconds, `RF_HOMING_FUZZ_CASES` sets the count, `RF_HOMING_FUZZ_FIRST_ROUND` continues an earlier campaign. Every input that ever broke a target is replayed from `tests/data/fuzz/regressions/<target>/`.

#![allow(clippy::expect_used, clippy::unwrap_used)] // a panic is how a test reports failure

mod common;
use common::repo;

use std::panic::AssertUnwindSafe;

use std::time::{Duration, Instant};

use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestCaseError, TestRng, TestRunner};

/// Values that break parsers and validators: extremes, non-numbers, wrong types.
const INTERESTING: &[&str] = &[
    "0",
    "-0",
    "-1",
    "0.5",
    "2",
    "1e308",
    "-1e308",
    "1.7976931348623157e308",
    "1e-300",
    "5e-324",
    "1e999",
    "NaN",
    "nan",
    "inf",
    "-inf",
    "4294967296",
    "9223372036854775807",
    "18446744073709551615",
    "1000000000",
    "\"x\"",
    "[]",
    "{}",
    "null",
    "true",
    "[1e308, -1e308]",
];

/// One edit of a seed.
#[derive(Clone, Debug)]
enum Mutation {
    /// XOR a byte.
    Flip(usize, u8),
    /// Insert bytes.
    Insert(usize, Vec<u8>),
    /// Delete a span.
    Delete(usize, usize),
    /// Repeat a span in place.
    Duplicate(usize, usize),
    /// Replace the k-th number with an interesting value.
    Number(usize, usize),
    /// Cut the input short.
    Truncate(usize),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        (any::<usize>(), 1u8..=255).prop_map(|(p, b)| Mutation::Flip(p, b)),
        (any::<usize>(), prop::collection::vec(any::<u8>(), 1..8))
            .prop_map(|(p, v)| Mutation::Insert(p, v)),
        (any::<usize>(), 1usize..64).prop_map(|(p, n)| Mutation::Delete(p, n)),
        (any::<usize>(), 1usize..256).prop_map(|(p, n)| Mutation::Duplicate(p, n)),
        (any::<usize>(), 0..INTERESTING.len()).prop_map(|(k, v)| Mutation::Number(k, v)),
        (any::<usize>(),).prop_map(|(p,)| Mutation::Truncate(p)),
    ]
}

/// Byte ranges of the numbers in a text.
fn numbers(text: &[u8]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut k = 0;
    while k < text.len() {
        if text[k].is_ascii_digit()
            || (text[k] == b'-' && text.get(k + 1).is_some_and(u8::is_ascii_digit))
        {
            let start = k;
            k += 1;
            while k < text.len() && (text[k].is_ascii_digit() || b".eE+-".contains(&text[k])) {
                k += 1;
            }
            out.push((start, k));
        } else {
            k += 1;
        }
    }
    out
}

fn apply(seed: &[u8], mutations: &[Mutation]) -> Vec<u8> {
    let mut v = seed.to_vec();
    for m in mutations {
        let n = v.len().max(1);
        match m {
            Mutation::Flip(p, b) => {
                if !v.is_empty() {
                    let p = p % v.len();
                    v[p] ^= b;
                }
            }
            Mutation::Insert(p, bytes) => {
                let p = p % (v.len() + 1);
                v.splice(p..p, bytes.iter().copied());
            }
            Mutation::Delete(p, len) => {
                let p = p % n;
                let end = (p + len).min(v.len());
                if p < end {
                    v.drain(p..end);
                }
            }
            Mutation::Duplicate(p, len) => {
                let p = p % n;
                let end = (p + len).min(v.len());
                if p < end {
                    let span: Vec<u8> = v[p..end].to_vec();
                    v.splice(end..end, span);
                }
            }
            Mutation::Number(k, value) => {
                let spans = numbers(&v);
                if !spans.is_empty() {
                    let (a, b) = spans[k % spans.len()];
                    v.splice(a..b, INTERESTING[*value].bytes());
                }
            }
            Mutation::Truncate(p) => v.truncate(p % n),
        }
    }
    v
}

/// One edit of a parsed JSON document: how a structure-aware fuzzer gets past the parser to
/// the validation and the simulation behind it.
#[derive(Clone, Debug)]
enum Edit {
    /// Set the k-th number to an interesting value.
    Number(usize, usize),
    /// Remove the k-th object key.
    DropKey(usize),
    /// Repeat the k-th array's elements `n` times.
    Grow(usize, usize),
    /// Empty the k-th array.
    Empty(usize),
    /// Add an unknown key to the k-th object.
    Unknown(usize),
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        4 => (any::<usize>(), 0..INTERESTING.len()).prop_map(|(k, v)| Edit::Number(k, v)),
        1 => any::<usize>().prop_map(Edit::DropKey),
        1 => (any::<usize>(), 1usize..40).prop_map(|(k, n)| Edit::Grow(k, n)),
        1 => any::<usize>().prop_map(Edit::Empty),
        1 => any::<usize>().prop_map(Edit::Unknown),
    ]
}

/// Every node of a JSON value, depth first, as mutable references (collected by path).
fn paths(v: &serde_json::Value, here: &mut Vec<String>, out: &mut Vec<Vec<String>>) {
    out.push(here.clone());
    match v {
        serde_json::Value::Object(m) => {
            for (k, c) in m {
                here.push(k.clone());
                paths(c, here, out);
                here.pop();
            }
        }
        serde_json::Value::Array(a) => {
            for (i, c) in a.iter().enumerate() {
                here.push(i.to_string());
                paths(c, here, out);
                here.pop();
            }
        }
        _ => {}
    }
}

fn at<'a>(v: &'a mut serde_json::Value, path: &[String]) -> Option<&'a mut serde_json::Value> {
    path.iter().try_fold(v, |node, key| match node {
        serde_json::Value::Object(m) => m.get_mut(key),
        serde_json::Value::Array(a) => key.parse::<usize>().ok().and_then(|i| a.get_mut(i)),
        _ => None,
    })
}

fn edit_json(seed: &[u8], edits: &[Edit]) -> Option<Vec<u8>> {
    let mut v: serde_json::Value = serde_json::from_slice(seed).ok()?;
    for e in edits {
        let mut all = Vec::new();
        paths(&v, &mut Vec::new(), &mut all);
        let pick = |kind: fn(&serde_json::Value) -> bool, k: usize, v: &serde_json::Value| {
            let mut c = v.clone();
            let matching: Vec<&Vec<String>> = all
                .iter()
                .filter(|p| at(&mut c, p).is_some_and(|n| kind(n)))
                .collect();
            (!matching.is_empty()).then(|| matching[k % matching.len()].clone())
        };
        match e {
            Edit::Number(k, value) => {
                if let Some(p) = pick(serde_json::Value::is_number, *k, &v)
                    && let Some(n) = at(&mut v, &p)
                {
                    // Values JSON cannot hold stay text: the parser must refuse them.
                    *n = serde_json::from_str(INTERESTING[*value])
                        .unwrap_or(serde_json::Value::String(INTERESTING[*value].into()));
                }
            }
            Edit::DropKey(k) => {
                if let Some(p) = pick(serde_json::Value::is_object, *k, &v)
                    && let Some(serde_json::Value::Object(m)) = at(&mut v, &p)
                    && let Some(key) = m.keys().nth(k % m.len().max(1)).cloned()
                {
                    m.remove(&key);
                }
            }
            Edit::Grow(k, n) => {
                if let Some(p) = pick(serde_json::Value::is_array, *k, &v)
                    && let Some(serde_json::Value::Array(a)) = at(&mut v, &p)
                {
                    let items = a.clone();
                    for _ in 0..*n {
                        a.extend(items.iter().cloned());
                        if a.len() > 5_000 {
                            break;
                        }
                    }
                }
            }
            Edit::Empty(k) => {
                if let Some(p) = pick(serde_json::Value::is_array, *k, &v)
                    && let Some(serde_json::Value::Array(a)) = at(&mut v, &p)
                {
                    a.clear();
                }
            }
            Edit::Unknown(k) => {
                if let Some(p) = pick(serde_json::Value::is_object, *k, &v)
                    && let Some(serde_json::Value::Object(m)) = at(&mut v, &p)
                {
                    m.insert("unknown_field".into(), serde_json::Value::from(1));
                }
            }
        }
    }
    serde_json::to_vec_pretty(&v).ok()
}

/// A fuzz target: its name, its seeds, its entry point.
struct Target {
    name: &'static str,
    seeds: Vec<Vec<u8>>,
    run: fn(&[u8]),
    /// Its seeds are single JSON documents (structure-aware edits apply).
    json: bool,
}

fn read(p: &str) -> Vec<u8> {
    std::fs::read(repo(p)).unwrap_or_else(|e| panic!("seed {p}: {e}"))
}

fn targets() -> Vec<Target> {
    let seeds = "tests/data/fuzz/seeds";
    let checkpoint = [
        read(&format!("{seeds}/checkpoint-experiment.json")),
        b"\n---\n".to_vec(),
        read(&format!("{seeds}/checkpoint-run.json")),
        b"\n---\n".to_vec(),
        read(&format!("{seeds}/checkpoint-trials.jsonl")),
    ]
    .concat();
    // Each summary's format (1 and today's) followed by the history.
    let summaries: Vec<Vec<u8>> = ["summary.json", "summary-v2.json"]
        .iter()
        .map(|s| {
            [
                read(&format!("{seeds}/{s}")),
                b"\n".to_vec(),
                read(&format!("{seeds}/history.csv")),
            ]
            .concat()
        })
        .collect();
    vec![
        Target {
            name: "maze_json",
            seeds: ["arena", "o-maze", "t-maze", "8-maze", "s-maze"]
                .iter()
                .map(|m| read(&format!("mazes/{m}.json")))
                .chain(std::iter::once(read("mazes/training/pillars.json")))
                .chain(std::iter::once(read("mazes/kheperax/standard.json")))
                .collect(),
            run: rf_homing::fuzzing::maze_json,
            json: true,
        },
        Target {
            name: "experiment_toml",
            seeds: vec![
                read("tests/data/tiny.toml"),
                read("assets/experiments/paper.toml"),
                read("assets/experiments/robust.toml"),
            ],
            run: rf_homing::fuzzing::experiment_toml,
            json: false,
        },
        Target {
            name: "controller_json",
            seeds: vec![
                read(&format!("{seeds}/controller.json")),
                read(&format!("{seeds}/controller-v2.json")),
            ],
            run: rf_homing::fuzzing::controller_json,
            json: true,
        },
        Target {
            name: "summary_json",
            seeds: summaries,
            run: rf_homing::fuzzing::summary_and_history,
            json: false,
        },
        Target {
            name: "checkpoint",
            seeds: vec![checkpoint],
            run: rf_homing::fuzzing::checkpoint,
            json: false,
        },
    ]
}

/// The longest one input may take before it counts as a hang.
const HANG: Duration = Duration::from_secs(5);

/// Runs a target on one input; a panic or a hang saves the input and fails.
fn check(target: &Target, input: &[u8]) -> Result<(), TestCaseError> {
    let started = Instant::now();
    let outcome = std::panic::catch_unwind(AssertUnwindSafe(|| (target.run)(input)));
    let took = started.elapsed();
    if outcome.is_ok() && took < HANG {
        return Ok(());
    }
    let dir = std::env::temp_dir().join("rf-homing-fuzz-found");
    let _ = std::fs::create_dir_all(&dir);
    let file = dir.join(format!("{}-{:016x}.bin", target.name, fnv(input)));
    let _ = std::fs::write(&file, input);
    Err(TestCaseError::fail(format!(
        "{} {} on an input saved to {} (move it to tests/data/fuzz/regressions/{}/ once fixed)",
        target.name,
        if outcome.is_err() { "panicked" } else { "hung" },
        file.display(),
        target.name
    )))
}

fn fnv(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325_u64, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

fn env_number(name: &str) -> Option<u64> {
    std::env::var(name).ok()?.parse().ok()
}

/// Fuzzes one target: `RF_HOMING_FUZZ_CASES` inputs (default 300), or as many as fit in
/// `RF_HOMING_FUZZ_SECS`; prints how many it ran.
fn fuzz(name: &str) {
    let targets = targets();
    let target = targets.iter().find(|t| t.name == name).expect("target");
    let cases = env_number("RF_HOMING_FUZZ_CASES").unwrap_or(300) as u32;
    let budget = env_number("RF_HOMING_FUZZ_SECS").map(Duration::from_secs);
    let seed_count = target.seeds.len();
    // Half the inputs are byte-level mutations, half structure-aware edits of the parsed
    // JSON (for the JSON targets) followed by a few byte mutations.
    let strategy = (
        0..seed_count,
        prop::collection::vec(mutation(), 0..8),
        prop::collection::vec(edit(), 0..6),
        any::<bool>(),
    );
    let started = Instant::now();
    let mut total = 0u64;
    // A later campaign goes on where an earlier one stopped (`RF_HOMING_FUZZ_FIRST_ROUND`, the
    // round count it printed), so that no input is tried twice.
    let first_round = env_number("RF_HOMING_FUZZ_FIRST_ROUND").unwrap_or(0);
    let mut round = first_round;
    loop {
        // A fresh, reproducible stream per round: round r of every campaign is the same.
        let mut seed = [0u8; 32];
        seed[..8].copy_from_slice(&round.to_le_bytes());
        seed[8..16].copy_from_slice(&fnv(name.as_bytes()).to_le_bytes());
        let mut runner = TestRunner::new_with_rng(
            Config {
                cases,
                failure_persistence: None,
                ..Config::default()
            },
            TestRng::from_seed(RngAlgorithm::ChaCha, &seed),
        );
        let result = runner.run(&strategy, |(k, mutations, edits, structured)| {
            let seed = &target.seeds[k];
            let edited = if structured && target.json {
                edit_json(seed, &edits)
            } else {
                None
            };
            let input = match edited {
                Some(e) => apply(&e, &mutations[..mutations.len().min(2)]),
                None => apply(seed, &mutations),
            };
            check(target, &input)
        });
        if let Err(e) = result {
            panic!("{e}");
        }
        total += u64::from(cases);
        round += 1;
        if budget.is_none_or(|b| started.elapsed() >= b) {
            break;
        }
    }
    eprintln!(
        "fuzz {name}: {total} inputs (rounds {first_round}..{round}) in {:.1} s, no panic, no hang",
        started.elapsed().as_secs_f64()
    );
}

#[test]
fn fuzz_maze_json() {
    fuzz("maze_json");
}

#[test]
fn fuzz_experiment_toml() {
    fuzz("experiment_toml");
}

#[test]
fn fuzz_controller_json() {
    fuzz("controller_json");
}

#[test]
fn fuzz_summary_json() {
    fuzz("summary_json");
}

#[test]
fn fuzz_checkpoint() {
    fuzz("checkpoint");
}

#[test]
fn every_input_that_broke_a_target_is_handled_now() {
    let mut replayed = 0;
    for target in targets() {
        // The seeds themselves must pass too.
        for seed in &target.seeds {
            check(&target, seed).unwrap();
        }
        let dir = repo(&format!("tests/data/fuzz/regressions/{}", target.name));
        let Ok(entries) = std::fs::read_dir(&dir) else {
            continue;
        };
        for e in entries {
            let path = e.expect("entry").path();
            let input = std::fs::read(&path).expect("regression input");
            check(&target, &input).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            replayed += 1;
        }
    }
    eprintln!("replayed {replayed} regression inputs");
}

#[test]
fn structured_edits_keep_json_parseable_and_change_it() {
    let seed = br#"{"a": [1, 2], "b": {"c": 3.5}}"#;
    let edited = edit_json(seed, &[Edit::Number(0, 5), Edit::Grow(0, 2)]).expect("JSON");
    let v: serde_json::Value = serde_json::from_slice(&edited).expect("still JSON");
    assert_eq!(v["a"].as_array().map(Vec::len), Some(6));
    assert_eq!(v["a"][0], serde_json::json!(1e308));
    let dropped = edit_json(seed, &[Edit::DropKey(0)]).expect("JSON");
    assert_ne!(dropped, edit_json(seed, &[]).expect("JSON"));
}

#[test]
fn mutations_edit_numbers_and_bytes_as_intended() {
    let seed = b"{\"a\": 12, \"b\": -3.5e2}";
    assert_eq!(numbers(seed), vec![(6, 8), (15, 21)]);
    assert_eq!(
        apply(seed, &[Mutation::Number(1, 11)]),
        b"{\"a\": 12, \"b\": NaN}".to_vec()
    );
    assert_eq!(apply(seed, &[Mutation::Truncate(3)]), b"{\"a".to_vec());
    assert_eq!(
        apply(b"abc", &[Mutation::Duplicate(1, 1)]),
        b"abbc".to_vec()
    );
    assert_eq!(apply(b"abc", &[Mutation::Delete(0, 2)]), b"c".to_vec());
}
