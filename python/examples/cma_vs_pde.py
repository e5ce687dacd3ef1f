"""CMA-ES beside PDE at equal evaluations on the homing task (REPRODUCTION.md's table).

PDE: the paper's protocol (``assets/experiments/paper.toml``), each run's front member of the
highest evolved F1. CMA-ES: ``cma_es_homing.evolve`` with run r's own budget (its PDE run's
evaluations), three hidden neurons, the final mean. Each controller is then scored afresh, the
same way for both: F1 as the mean of 20 arena episodes with fresh noise, and success within the
time limit over 10 trials in each of the paper's five environments (``rf_homing.evaluate``).

    python python/examples/cma_vs_pde.py --runs 10 --out results/cma-vs-pde.json
"""

from __future__ import annotations

import argparse
import json
import statistics
import tempfile
import time

import rf_homing as rf
from cma_es_homing import evolve

TEST_MAZES = ["o-maze", "t-maze", "8-maze", "s-maze"]


def assess(controllers, problem):
    """Per controller: mean F1 of 20 fresh arena episodes, success % in the arena and pooled
    over the four test mazes (10 trials each)."""
    seeds = [7_000_000 + k for k in range(20)]
    out = []
    trials = rf.evaluate(controllers, mazes=rf.bundled_mazes(), trials=10, seed=1)
    for c in controllers:
        f1 = [s["f1"] for s in problem.evaluate_genomes([c.reals] * 20, [c.bits], seeds=seeds)]
        mine = [t for t in trials if (t["controller_run"], t["controller_id"]) == c.key]
        rate = lambda ms: 100 * sum(t["success"] for t in mine if t["maze"] in ms) / len([t for t in mine if t["maze"] in ms])
        out.append({"key": c.key, "hidden": c.hidden_neurons, "f1": statistics.mean(f1), "arena": rate(["arena"]), "test": rate(TEST_MAZES)})
    return out


def spread(values):
    return {"mean": statistics.mean(values), "min": min(values), "max": max(values), "sd": statistics.pstdev(values)}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=10)
    ap.add_argument("--seed", type=int, default=2008)
    ap.add_argument("--out", default="cma-vs-pde.json")
    args = ap.parse_args()
    problem = rf.HomingProblem()
    with tempfile.TemporaryDirectory() as d:
        t = time.time()
        summary = rf.run_experiment(None, f"{d}/pde", runs=args.runs, seed=args.seed)
        pde_secs = time.time() - t
        results = rf.load_results(f"{d}/pde")
    budgets = [r["evaluations"] for r in summary["runs"]]
    pde = []
    for r in summary["runs"]:
        front = [c for c in results.controllers if c.key[0] == r["run"]]
        pde.append(max(front, key=lambda c: c.score["f1"]))
    cma_controllers, cma_secs, cma_made = [], 0.0, []
    for r, budget in enumerate(budgets):
        t = time.time()
        c, made, _ = evolve(r, budget)
        cma_secs += time.time() - t
        cma_made.append(made)
        cma_controllers.append(rf.Controller.from_genome(c.reals, c.bits, run=100 + r, id=0))
    rows = {"pde": assess(pde, problem), "cma-es": assess(cma_controllers, problem)}
    report = {
        "runs": args.runs,
        "seed": args.seed,
        "budgets": budgets,
        "cma_evaluations": cma_made,
        "seconds": {"pde (whole protocol)": pde_secs, "cma-es": cma_secs},
        "controllers": rows,
        "summary": {name: {k: spread([x[k] for x in v]) for k in ["f1", "arena", "test", "hidden"]} for name, v in rows.items()},
    }
    with open(args.out, "w") as f:
        json.dump(report, f, indent=2)
    print(f"budgets per run: {min(budgets)}–{max(budgets)} evaluations")
    for name, s in report["summary"].items():
        print(name, {k: f"{v['mean']:.1f} [{v['min']:.1f}–{v['max']:.1f}] sd {v['sd']:.1f}" for k, v in s.items()})


if __name__ == "__main__":
    main()
