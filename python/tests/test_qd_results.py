"""A quality-diversity run from Python: a tiny Kheperax MAP-Elites experiment run by
``run_experiment`` is the command line's, and its results folder reads back — the summary's
``qd`` object, the history's archive columns, each run's archive file — with every elite
re-scored to the same bits by the project's evaluation and by ``Kheperax-v0``."""

from __future__ import annotations

import json
import math

import pandas as pd
import pytest

import rf_homing as rf
from conftest import run
from rf_homing.kheperax_envs import KheperaxEnv

CONFIG = "tests/data/tiny-kheperax.toml"
QD_COLUMNS = ["coverage_pct", "qd_score", "max_fitness", "moqd_score", "global_hypervolume"]


@pytest.fixture(scope="module")
def experiment(repo, cli, tmp_path_factory):
    """The tiny experiment run by the CLI and from Python: (CLI folder, Python folder, the
    summary run_experiment gave)."""
    tmp = tmp_path_factory.mktemp("qd")
    config = repo / CONFIG
    run(cli, "--headless", "--quiet", "--config", config, "--out", tmp / "cli")
    summary = rf.run_experiment(str(config), str(tmp / "py"))
    return tmp / "cli", tmp / "py", summary


def test_run_experiment_is_the_clis_run_file_for_file(experiment):
    cli, py, summary = experiment
    cli_summary = json.loads((cli / "summary.json").read_text())
    for s in (summary, cli_summary):
        s.pop("wall_time_secs")
    assert summary == cli_summary
    for r in (0, 1):
        assert (py / "archive" / f"run{r}.json").read_text() == (cli / "archive" / f"run{r}.json").read_text()
    assert (py / "history.csv").read_text() == (cli / "history.csv").read_text()


def test_the_summary_history_and_archives_read_back(experiment):
    _, py, summary = experiment
    loaded = rf.load_results(str(py))
    assert loaded.problems == []
    qd = loaded.summary["qd"]
    assert qd == summary["qd"] and qd["cells"] == 100 and 0 < qd["filled_cells"] <= 100
    assert qd["qd_offset"] == 0.5 and qd["coverage_pct"] == qd["filled_cells"]
    # The history: one row per run and generation, the archive's columns as history.csv's.
    history = pd.DataFrame(loaded.history)
    assert len(history) == 2 * (4 + 1) and "qd" not in history.columns
    assert set(QD_COLUMNS) <= set(history.columns)
    assert history["moqd_score"].isna().all(), "MAP-Elites has one objective"
    header = (py / "history.csv").read_text().splitlines()[0].split(",")
    assert set(QD_COLUMNS) <= set(header)
    for r, rows in history.groupby("run"):
        assert rows["coverage_pct"].is_monotonic_increasing, "a filled cell stays filled"
        assert rows["qd_score"].is_monotonic_increasing
        assert list(rows["evaluations"]) == [64 * (g + 1) for g in range(5)]
        final = summary["runs"][r]["qd"]
        # history.csv keeps 4 decimals of the coverage, 6 of the QD score.
        assert rows["coverage_pct"].iloc[-1] == pytest.approx(final["coverage_pct"], abs=5e-5)
        assert rows["qd_score"].iloc[-1] == pytest.approx(final["qd_score"], abs=5e-7)
    # Each run's archive file, by run.
    assert sorted(loaded.archives) == [0, 1]
    for r, a in loaded.archives.items():
        assert a.run == r and a.generation == 4 and a.network == "kheperax-mlp"
        assert a.grid_bins == [10, 10] and a.metrics == summary["runs"][r]["qd"]
        assert a.path.endswith(f"archive/run{r}.json")
        elites = pd.DataFrame(a.elites)
        assert len(a) == len(elites) == a.metrics["filled_cells"]
        assert elites["cell"].is_unique
        assert {"cell", "descriptor", "controller_run", "controller_id", "score_f1", "genome_reals"} <= set(elites.columns)
        assert (elites["controller_run"] == r).all()
        # The grid's cell of each descriptor (the first dimension fastest, outside [0, 1]
        # in the border bin).
        for cell, (x, y) in zip(elites["cell"], elites["descriptor"]):
            bin_ = lambda v: min(max(math.floor(10 * v), 0), 9)
            assert cell == 10 * bin_(y) + bin_(x)
        assert math.isclose(sum(f + 0.5 for f in elites["score_f1"]), a.metrics["qd_score"], rel_tol=1e-12)
        assert max(elites["score_f1"]) == a.metrics["max_fitness"]
        assert [c.reals for c in a.controllers] == list(elites["genome_reals"])
        assert all(c.kind == "kheperax-mlp" for c in a.controllers)
    again = rf.load_archive(str(py / "archive" / "run1.json"))
    assert again.elites == loaded.archives[1].elites


def test_every_elite_scores_the_same_bits_through_the_evaluation_and_the_env(repo, experiment):
    _, py, _ = experiment
    archive = rf.load_archive(str(py / "archive" / "run0.json"))
    genomes = [e["genome_reals"] for e in archive.elites]
    rescored = rf.HomingProblem(str(repo / CONFIG)).evaluate_genomes(genomes, [[]])
    env = KheperaxEnv("kheperax-standard", contact="kheperax-exact")
    for e, r in zip(archive.elites, rescored):
        assert r["f1"] == e["score_f1"] and r["descriptor"] == e["descriptor"], e["cell"]
        policy = rf.KheperaxPolicy(e["genome_reals"])
        obs, _ = env.reset()
        while True:
            obs, _, _, truncated, info = env.step(policy.act(obs))
            if truncated:
                break
        assert info["fitness"] == e["score_f1"] and info["descriptor"] == e["descriptor"], e["cell"]


def test_a_missing_or_wrong_archive_file_is_refused(tmp_path, experiment):
    with pytest.raises(OSError, match="missing.json"):
        rf.load_archive(str(tmp_path / "missing.json"))
    _, py, _ = experiment
    doc = json.loads((py / "archive" / "run0.json").read_text())
    doc["format"] = "something-else/1"
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(doc))
    with pytest.raises(ValueError, match="format"):
        rf.load_archive(str(bad))
