"""Ask/tell: a Python objective optimised by the project's PDE and NSGA-II, the same run as
the Rust engine's, bit for bit."""

from __future__ import annotations

import json
import math

import pytest

import rf_homing as rf
from conftest import run


def zdt1(x):
    """ZDT1 as src/model/evo/zdt.rs computes it, operation for operation."""
    f1 = x[0]
    s = 0.0
    for v in x[1:]:
        s += v
    g = 1.0 + 9.0 * s / (len(x) - 1)
    return [f1, g * (1.0 - math.sqrt(f1 / g))]


def ask_tell_front(algorithm, params, seed, evaluations):
    """The front of the last generation within ``evaluations`` (the first always counts), as
    the zdt example writes it."""
    opt = rf.AskTell(30, ["min", "min"], bounds=(0.0, 1.0), algorithm=algorithm, params=params, seed=seed, reference_point=[1.0, 1.0])
    fronts = []
    seen = None
    while True:
        batch = opt.ask()
        if opt.generation != seen:
            seen = opt.generation
            if fronts and opt.evaluations > evaluations:
                return fronts[-1]
            fronts.append([m["objectives"] for m in opt.front()])
        opt.tell([zdt1(c.reals) for c in batch])


def test_pde_and_nsga2_by_ask_tell_are_the_engines_runs_bit_for_bit(zdt_example, tmp_path):
    for algorithm, args, params in [
        ("pde", ["--population", "40"], {"population": 40, "max_child_attempts": 1}),
        ("nsga2", ["--population", "40"], {"population": 40}),
    ]:
        out = tmp_path / f"{algorithm}.json"
        run(zdt_example, "--problem", "zdt1", "--algorithm", algorithm, "--evaluations", "2000", "--seed", "3", *args, "--out", out)
        rust = json.loads(out.read_text())
        ours = ask_tell_front(algorithm, params, 3, 2000)
        assert sorted(map(tuple, ours)) == sorted(map(tuple, rust)), algorithm


def test_a_python_objective_is_optimised():
    opt = rf.AskTell(4, ["min"], bounds=(-2.0, 2.0), params={"population": 20}, seed=5)
    best = []
    for _ in range(120):
        batch = opt.ask()
        opt.tell([[sum((x - 0.5) ** 2 for x in c.reals)] for c in batch])
        best.append(min(m["objectives"][0] for m in opt.population()) if opt.generation is not None else float("inf"))
    assert best[-1] < 1e-3 and best[-1] < best[3] / 10
    assert opt.generation > 40


def test_bits_descriptors_and_refusals():
    opt = rf.AskTell(2, ["max", "min"], num_bits=3, algorithm="nsga2", params={"population": 8}, seed=1)
    batch = opt.ask()
    assert len(batch) == 8 and all(len(c.bits) == 3 for c in batch)
    assert opt.ask()[0].reals == batch[0].reals, "asking again gives the same genomes"
    with pytest.raises(ValueError):
        opt.tell([[1.0]] * 8)
    with pytest.raises(ValueError):
        opt.tell([[float("nan"), 0.0]] * 8)
    opt.tell([[sum(c.bits), c.reals[0]] for c in batch], descriptors=[[0.1, 0.2]] * 8)
    assert opt.generation == 0 and opt.evaluations == 8
    with pytest.raises(ValueError):
        rf.AskTell(2, ["sideways"])
    with pytest.raises(ValueError):
        rf.AskTell(2, ["min"], params={"population": 2})
    with pytest.raises(ValueError):
        rf.AskTell(2, ["min"], params={"no_such_key": 1})


def test_map_elites_by_ask_tell_fills_an_archive_of_a_python_descriptor():
    """MAP-Elites places each genome by the descriptor told with it: with the descriptor the
    first two genes, a 10 × 10 grid fills and never empties, one elite per cell, and its best
    elite climbs towards the peak."""
    opt = rf.AskTell(
        3,
        ["max"],
        algorithm="map-elites",
        params={"batch_size": 32, "archive": {"kind": "grid", "bins": [10, 10]}},
        seed=2,
        descriptor_dims=2,
    )
    assert opt.archive() is None, "no archive before the first generation"
    coverage = []
    for _ in range(30):
        batch = opt.ask()
        opt.tell(
            [[-sum((x - 0.3) ** 2 for x in c.reals)] for c in batch],
            descriptors=[c.reals[:2] for c in batch],
        )
        coverage.append(opt.archive()["metrics"]["coverage_pct"])
    archive = opt.archive()
    assert coverage[0] <= 32.0 < 90.0 < coverage[-1], coverage
    assert coverage == sorted(coverage), "a cell once filled stays filled"
    cells = archive["cells"]
    assert len(cells) == len(set(cells)) == len(opt.population()), "one elite per cell"
    assert len(cells) == round(coverage[-1])
    assert archive["grid_bins"] == [10, 10]
    assert archive["metrics"]["max_fitness"] > -0.05
    for member, d in zip(opt.population(), archive["descriptors"]):
        assert d == member["reals"][:2], "an elite's descriptor is the one told"


def test_quality_diversity_refuses_a_missing_or_bad_descriptor():
    with pytest.raises(ValueError, match="descriptor_dims"):
        rf.AskTell(3, ["max"], algorithm="map-elites")
    with pytest.raises(ValueError, match="no_such_key"):
        rf.AskTell(3, ["max"], algorithm="mome", params={"no_such_key": 1}, descriptor_dims=2)
    opt = rf.AskTell(3, ["max", "min"], algorithm="mome", params={"batch_size": 8}, descriptor_dims=2)
    batch = opt.ask()
    with pytest.raises(ValueError, match="outside"):
        opt.tell([[0.0, 0.0]] * len(batch), descriptors=[[2.0, 0.5]] * len(batch))
    with pytest.raises(ValueError, match="descriptor of 1"):
        opt.tell([[0.0, 0.0]] * len(batch), descriptors=[[0.5]] * len(batch))
    with pytest.raises(ValueError, match="algorithm must be one of"):
        rf.run_experiment(algorithm="cmaes")
