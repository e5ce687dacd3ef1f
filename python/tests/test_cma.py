"""A Python optimiser evolves the project's controllers: CMA-ES (the ``cma`` package) on the
homing task through the batch ``evaluate_genomes``, the network's size fixed; and the batch
evaluation is evolution's own."""

from __future__ import annotations

import cma
import numpy as np

import rf_homing as rf
from rf_homing import genome

ACTIVE = [0, 1, 2]  # three hidden neurons, as the example and REPRODUCTION.md use


def test_evaluate_genomes_is_evolutions_evaluation():
    p = rf.HomingProblem()
    assert (p.num_reals, p.num_bits, p.bounds, p.kind) == (182, 15, (-5.0, 5.0), "feedforward")
    c = rf.load_controller(str(__import__("pathlib").Path(__file__).resolve().parents[2] / "tests/data/fuzz/seeds/controller-v2.json"))
    # The controller file's evolved F1 is its evaluation with its own seed, which the
    # checkpoint keeps; here: the same genome and seed give the same F1 twice, on any threads.
    a = p.evaluate_genomes([c.reals] * 4, [c.bits], seeds=[1, 2, 3, 1])
    b = rf.HomingProblem(threads=1).evaluate_genomes([c.reals] * 4, [c.bits], seeds=[1, 2, 3, 1])
    assert a == b and a[0] == a[3] and a[0] != a[1]
    assert all(r["hidden_neurons"] == 4 for r in a)
    # The arena episode of evaluation k: derive_seed(seed, [k]) unless seeds are given.
    assert p.evaluate_genomes([c.reals], [c.bits], seed=9) == p.evaluate_genomes([c.reals], [c.bits], seed=9)


def test_the_compact_layout_maps_onto_the_genome():
    idx = genome.feedforward_indices(ACTIVE)
    assert len(idx) == 12 * len(ACTIVE) + 2 and len(set(idx)) == len(idx)
    x = np.arange(len(idx), dtype=float)
    full = genome.expand_feedforward(x, ACTIVE)
    assert [full[i] for i in idx] == list(x)
    bits = genome.feedforward_bits(ACTIVE)
    c = rf.Controller.from_genome(full, bits)
    assert c.hidden_neurons == 3
    # Genes of switched-off neurons change nothing.
    other = list(full)
    other[5 * 9] = 4.0
    m = rf.Maze("arena")
    assert rf.Controller.from_genome(other, bits).run_episode(m, 1)["f1"] == c.run_episode(m, 1)["f1"]


def test_cma_es_improves_homing_controllers_through_the_batch_evaluation():
    p = rf.HomingProblem()
    bits = genome.feedforward_bits(ACTIVE)
    n = len(genome.feedforward_indices(ACTIVE))
    es = cma.CMAEvolutionStrategy(np.full(n, 0.5), 1.0, {"bounds": [-5, 5], "seed": 3, "popsize": 12, "verbose": -9})
    first, generation = None, 0
    while generation < 25:
        xs = es.ask()
        genomes = [genome.expand_feedforward(x, ACTIVE) for x in xs]
        f1 = [r["f1"] for r in p.evaluate_genomes(genomes, [bits], seed=generation)]
        es.tell(xs, [-f for f in f1])  # cma minimises
        first = first if first is not None else float(np.mean(f1))
        generation += 1
    best = rf.Controller.from_genome(genome.expand_feedforward(es.result.xfavorite, ACTIVE), bits)
    scores = [r["f1"] for r in p.evaluate_genomes([best.reals] * 10, [bits], seed=999)]
    assert np.mean(scores) > first + 20, (first, np.mean(scores))
