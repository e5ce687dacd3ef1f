"""The package's API gives the command line's numbers: mazes, controllers, evaluation,
results folders and experiments."""

from __future__ import annotations

import json

import pandas as pd
import pytest

import rf_homing as rf
from conftest import run

CONTROLLER = "tests/data/fuzz/seeds/controller-v2.json"


def flat(trial: dict) -> dict:
    """A summary.json trial flattened as ``evaluate`` gives it."""
    out = {}
    for k, v in trial.items():
        if isinstance(v, dict):
            out.update({f"{k}_{ik}": iv for ik, iv in v.items()})
        else:
            out[k] = v
    return out


def test_evaluate_gives_the_clis_trials_bit_for_bit(repo, cli, tmp_path):
    controller = repo / CONTROLLER
    mazes = ["arena", "o-maze", "t-maze"]
    run(cli, "evaluate", controller, "--mazes", *mazes, "--trials", "3", "--seed", "11", "--out", tmp_path / "cli", "--quiet")
    cli_trials = json.loads((tmp_path / "cli" / "summary.json").read_text())["robustness"]
    ours = rf.evaluate([controller], mazes=mazes, trials=3, seed=11)
    assert ours == [flat(t) for t in cli_trials]
    # Bit for bit: floats compared by their bits, not only by ==.
    for a, b in zip(ours, map(flat, cli_trials)):
        assert a["episode_fitness"].hex() == b["episode_fitness"].hex()
    # The same through a Controller object and Maze objects, and pandas takes the records.
    again = rf.evaluate([rf.Controller(str(controller))], mazes=[rf.Maze(m) for m in mazes], trials=3, seed=11)
    assert again == ours
    df = pd.DataFrame(ours)
    assert len(df) == 9 and {"controller_run", "controller_id", "evolved_f1", "maze", "success"} <= set(df.columns)


def test_evaluate_refuses_what_the_cli_refuses():
    c = rf.load_controller(CONTROLLER_PATH)
    with pytest.raises(ValueError, match="trials"):
        rf.evaluate([c], mazes=["arena"], trials=0)
    with pytest.raises(ValueError, match="both"):
        rf.evaluate([c, c], mazes=["arena"])
    with pytest.raises(ValueError):
        rf.evaluate([c], mazes=["no-such-maze"])


CONTROLLER_PATH = str(__import__("pathlib").Path(__file__).resolve().parents[2] / CONTROLLER)


def test_mazes_load_check_and_generate_as_the_cli(repo, cli, tmp_path):
    bundled = rf.bundled_mazes()
    assert bundled[:5] == ["arena", "o-maze", "t-maze", "8-maze", "s-maze"]
    kheperax = sorted(p.stem for p in (repo / "mazes" / "kheperax").glob("*.json"))
    assert sorted(bundled[5:]) == [f"kheperax-{k}" for k in kheperax]
    for k in kheperax:
        from_file = rf.Maze(str(repo / "mazes" / "kheperax" / f"{k}.json")).to_dict()
        assert rf.Maze(f"kheperax-{k}").to_dict() == from_file
    arena = rf.Maze("arena")
    assert arena.time_limit_secs == 60.0 and arena.size_m == (1.0, 1.0)
    assert rf.Maze(str(repo / "mazes" / "arena.json")).to_dict() == arena.to_dict()
    bad = tmp_path / "bad.json"
    d = arena.to_dict()
    d["emitter"]["position_m"] = [5.0, 5.0]
    bad.write_text(json.dumps(d))
    checked = dict(rf.check_mazes([repo / "mazes" / "o-maze.json", bad]))
    assert checked[str(repo / "mazes" / "o-maze.json")] is None and "emitter" in checked[str(bad)]
    with pytest.raises(ValueError):
        rf.Maze(str(bad))
    run(cli, "generate-mazes", "--count", "3", "--seed", "5", "--kind", "rooms", "--out", tmp_path / "gen")
    ours = rf.generate_mazes(3, seed=5, kind="rooms")
    for m in ours:
        assert (tmp_path / "gen" / f"{m.stem}.json").read_text() == m.to_json()
    assert [m.stem for m in rf.load_mazes([str(tmp_path / "gen")])] == [m.stem for m in ours]


def test_a_controller_loads_steps_and_drives_an_episode():
    c = rf.load_controller(CONTROLLER_PATH)
    assert (c.kind, c.hidden_neurons, c.key) == ("feedforward", 4, (0, 13))
    assert c.to_dict()["weights"] == c.reals
    ep = c.run_episode(rf.Maze("arena"), seed=3, record=True)
    assert len(ep["inputs"]) == 1875 and ep["duration_secs"] == pytest.approx(60.0)
    c.reset()
    assert list(c.step(ep["inputs"][0])) == ep["outputs"][0]
    same = rf.Controller.from_genome(c.reals, c.bits, kind="feedforward", run=0, id=13)
    assert same.run_episode(rf.Maze("arena"), seed=3)["f1"] == ep["f1"]
    with pytest.raises(ValueError):
        rf.Controller.from_genome(c.reals[:-1], c.bits)


def test_a_kheperax_policy_is_kept_but_never_drives_the_khepera(tmp_path):
    """Kheperax's MLP (5 inputs of its own robot) loads for its genome, but stepping it on the
    Khepera's 9 inputs, an episode in a maze, or an export for the Khepera is refused."""
    k = rf.Controller.from_genome([0.1] * 66, [], kind="kheperax-mlp")
    assert k.kind == "kheperax-mlp" and len(k.reals) == 66
    with pytest.raises(ValueError, match="Kheperax"):
        k.step([0.5] * 9)
    with pytest.raises(ValueError, match="Kheperax"):
        k.run_episode(rf.Maze("arena"))
    with pytest.raises(ValueError, match="Kheperax"):
        k.export("onnx", tmp_path)
    assert not any(tmp_path.iterdir()), "nothing is written"


def test_run_experiment_writes_the_headless_results_and_reports_progress(repo, cli, tmp_path):
    config = repo / "tests" / "data" / "tiny.toml"
    run(cli, "--headless", "--quiet", "--config", config, "--out", tmp_path / "cli")
    events = []
    summary = rf.run_experiment(str(config), str(tmp_path / "py"), progress=events.append)
    cli_summary = json.loads((tmp_path / "cli" / "summary.json").read_text())
    for s in (summary, cli_summary):
        s.pop("wall_time_secs")
    assert summary == cli_summary
    generations = [e for e in events if e["event"] == "generation"]
    assert len(generations) == 2 * (3 + 1)
    assert {e["event"] for e in events} >= {"run_started", "run_finished", "robustness"}
    loaded = rf.load_results(str(tmp_path / "py"))
    assert loaded.problems == []
    assert loaded.summary["global_front"] == summary["global_front"]
    assert len(loaded.history) == 8 and {"run", "generation", "best_f1"} <= set(loaded.history[0])
    assert pd.DataFrame(loaded.history)["generation"].max() == 3
    assert len(loaded.controllers) == sum(len(r["front"]) for r in summary["runs"])
    # A results folder evaluates as the CLI's does (its own test mazes, trials and seed).
    assert rf.evaluate([str(tmp_path / "py")]) == [flat(t) for t in summary["robustness"]]


def test_a_progress_callback_stops_an_experiment():
    seen = []

    def stop_after_two(event):
        seen.append(event)
        return len([e for e in seen if e["event"] == "generation"]) < 2

    summary = rf.run_experiment(None, None, runs=1, generations=50, population=8, progress=stop_after_two)
    assert summary["interrupted"] is True
    assert summary["runs"][0]["generations"] < 50


def test_run_experiment_refuses_bad_input(tmp_path):
    with pytest.raises(ValueError):
        rf.run_experiment(None, None, runs=0)
    with pytest.raises(ValueError):
        rf.run_experiment(str(tmp_path / "missing.toml"))
