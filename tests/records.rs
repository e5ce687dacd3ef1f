//! Results on disk are the domain records: a results folder written with every optional field in use (novelty, validation, recurrent networks with direct links) reads back field for field, and a folder written in format 1, before the records were the domain types, still loads as the same results.

#![allow(clippy::expect_used, clippy::unwrap_used)] // a panic is how a test reports failure

mod common;
use common::{bin, repo, scratch, succeeds, tiny_config};

use std::path::Path;

use rf_homing::experiment::config::{ConfigSource, Experiment, ExperimentConfig};
use rf_homing::experiment::records::FrontController;
use rf_homing::model::evo::RunControl;
use rf_homing::output::results::{LoadedResults, load_results};
use rf_homing::output::summary::Summary;
use rf_homing::session::{Finished, Session, Sinks};

/// Runs `config` in-process into `out`; what the session returned.
fn run_into(config: &Path, out: &Path) -> Finished {
    let config = ExperimentConfig::load_file(config).expect("config");
    let experiment =
        Experiment::from_config(config, ConfigSource::Settings).expect("a valid experiment");
    let sinks = Sinks {
        out_dir: Some(out.to_owned()),
        ..Sinks::default()
    };
    let session = Session::open(experiment, &sinks, |_| {}).expect("opens");
    session
        .run(&RunControl::default(), Default::default(), |_| {})
        .expect("runs")
}

/// Every field of a controller that a file keeps (its episodes are not kept).
fn assert_same_controller(read: &FrontController, written: &FrontController) {
    let what = written.key;
    assert_eq!(read.key, written.key);
    assert_eq!(read.generation, written.generation, "{what}: generation");
    assert_eq!(read.run_seed, written.run_seed, "{what}: run seed");
    assert_eq!(read.score, written.score, "{what}: score (novelty too)");
    assert_eq!(read.genome, written.genome, "{what}: genome");
    assert_eq!(read.origin, written.origin, "{what}: origin");
    assert_eq!(read.validation, written.validation, "{what}: validation");
    assert_eq!(read.network.kind(), written.network.kind(), "{what}: kind");
    assert_eq!(
        read.network.has_direct_links(),
        written.network.has_direct_links(),
        "{what}: direct links"
    );
}

fn loaded(dir: &Path) -> LoadedResults {
    let loaded = load_results(dir).expect("the folder loads");
    assert!(
        loaded.problems.is_empty(),
        "nothing is missing: {:?}",
        loaded.problems
    );
    loaded
}

#[test]
fn a_results_folder_with_every_optional_record_reads_back_field_for_field() {
    let dir = scratch("round-trip");
    let config = tiny_config(
        &dir,
        "everything.toml",
        &[
            ("time_limit_secs = 6.0", "time_limit_secs = 30.0"),
            (
                "[evolution]\nmazes = [\"arena\"]",
                "[controller]\nkind = \"recurrent\"\ndirect_links = true\nmin_hidden_neurons = 1\n\n[novelty]\nk_nearest = 3\n\n[evolution]\nmazes = [\"arena\"]\nprogress_bonus = 100.0\n\n[evolution.generated]\ncount = 1\nresample_every = 2\n\n[evolution.validation]\ncount = 2\nhall_of_fame_every = 1",
            ),
        ],
    );
    let out = dir.join("results");
    let finished = run_into(&config, &out);
    let written = finished.summary.expect("a summary was written");
    let read = loaded(&out);
    assert_eq!(read.summary, written, "summary.json reads back as written");
    let outcome = &finished.outcome;
    for (run, front) in &read.fronts {
        let record = outcome.runs.iter().find(|r| r.run == *run).expect("run");
        assert_eq!(front.len(), record.front.len(), "run {run}'s front");
        for (r, w) in front.iter().zip(&record.front) {
            assert_same_controller(r, w);
        }
    }
    let all: Vec<&FrontController> = read.fronts.iter().flat_map(|(_, f)| f).collect();
    assert!(
        all.iter().all(|c| c.score.novelty.is_some()),
        "novelty is kept in the files and the summary"
    );
    assert!(all.iter().all(|c| c.validation.is_some()));
    assert!(
        all.iter()
            .all(|c| c.origin.generated.is_some() && c.origin.mazes == ["arena"]),
        "the origin names the named mazes and the generated ones apart"
    );
    assert!(
        written
            .global_front
            .iter()
            .all(|e| e.score.novelty.is_some()),
        "the summary's entries keep novelty"
    );
    let rows = read.history.len();
    assert_eq!(
        rows,
        2 * 4,
        "two runs, the initial population and 3 generations"
    );
}

/// `tests/data/legacy-v1/` is the tiny experiment's results folder as the workbench wrote it
/// before the records were the domain types (format 1: `fitness`, `hidden`, `fitness_f1`,
/// origins joined by `+`). It must load, and hold exactly what the tiny experiment gives
/// today (wall time aside): the format changed, not the results.
#[test]
fn a_results_folder_of_format_1_loads_as_todays_results() {
    let legacy = repo("tests/data/legacy-v1");
    let text = std::fs::read_to_string(legacy.join("summary.json")).expect("legacy summary");
    assert!(text.contains("\"format\": \"rf-homing-summary/1\""));
    let old = loaded(&legacy);
    let dir = scratch("legacy");
    succeeds(
        bin()
            .args(["--headless", "--quiet", "--config"])
            .arg(repo("tests/data/tiny.toml"))
            .arg("--out")
            .arg(dir.join("now")),
    );
    let now = loaded(&dir.join("now"));
    let timeless = |s: &Summary| Summary {
        wall_time_secs: 0.0,
        ..s.clone()
    };
    assert_eq!(timeless(&old.summary), timeless(&now.summary));
    assert_eq!(old.fronts.len(), now.fronts.len());
    for ((_, a), (_, b)) in old.fronts.iter().zip(&now.fronts) {
        assert_eq!(a.len(), b.len());
        for (a, b) in a.iter().zip(b) {
            assert_same_controller(a, b);
        }
    }
    assert_eq!(old.history, now.history, "history.csv is unchanged");
}
