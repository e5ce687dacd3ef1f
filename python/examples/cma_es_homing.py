"""CMA-ES (the ``cma`` package) evolves a homing controller through the project's batch
evaluation: the network's size is fixed (three hidden neurons, 38 genes: their input weights
and biases, their output weights, the output biases), every genome scored as evolution scores
it (one noisy 60-s episode in the arena, fresh noise each generation).

    python python/examples/cma_es_homing.py --evaluations 5200 --seed 0 --out cma-controller.json
"""

from __future__ import annotations

import argparse

import cma
import numpy as np

import rf_homing as rf
from rf_homing import genome


def evolve(seed: int, evaluations: int, active=(0, 1, 2), sigma0: float = 1.0, threads: int = 0):
    """Runs CMA-ES for at most ``evaluations`` evaluations; gives (the final mean as a
    Controller, evaluations made, the best F1 seen)."""
    problem = rf.HomingProblem(threads=threads)
    bits = genome.feedforward_bits(active)
    n = len(genome.feedforward_indices(active))
    lo, hi = problem.bounds
    es = cma.CMAEvolutionStrategy(np.full(n, 0.5), sigma0, {"bounds": [lo, hi], "seed": seed + 1, "verbose": -9})
    made, best, generation = 0, -np.inf, 0
    while made + es.popsize <= evaluations:
        xs = es.ask()
        scores = problem.evaluate_genomes(
            [genome.expand_feedforward(x, active) for x in xs], [bits], seed=1_000_003 * seed + generation
        )
        f1 = [s["f1"] for s in scores]
        es.tell(xs, [-f for f in f1])  # CMA-ES minimises
        made += len(xs)
        best = max(best, max(f1))
        generation += 1
    mean = genome.expand_feedforward(es.result.xfavorite, active)
    return problem.controller(mean, bits, run=seed, id=0), made, best


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--evaluations", type=int, default=5200)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--out", help="save the controller file here")
    args = ap.parse_args()
    c, made, best = evolve(args.seed, args.evaluations)
    print(f"CMA-ES seed {args.seed}: {made} evaluations, best F1 seen {best:.1f}")
    trials = rf.evaluate([c], mazes=rf.bundled_mazes(), trials=10, seed=1)
    for maze in rf.bundled_mazes():
        of = [t for t in trials if t["maze"] == maze]
        print(f"  {maze}: {100 * sum(t['success'] for t in of) / len(of):.0f} % success")
    if args.out:
        c.save(args.out)
        print(f"saved {args.out}")


if __name__ == "__main__":
    main()
