"""Steps per second of the Kheperax environments beside the Rust episode loop's, on this machine (BENCHMARKS.md's table): the rows timed in turn, ``--rounds`` times, each row's rate and its ratio to the Rust loop timed in the same round.

    python python/examples/bench_kheperax_env.py [--rounds 5]
"""

from __future__ import annotations

import argparse
import json
import os
import pathlib
import statistics
import time

import numpy as np

import rf_homing as rf
from rf_homing.kheperax_envs import KheperaxEnv, KheperaxVectorEnv

REPO = pathlib.Path(__file__).resolve().parents[2]
STEPS = rf.KheperaxSim.DEFAULT_EPISODE_STEPS  # one episode of Kheperax's example
ACTION = (0.5, 0.4)  # every row but the last three: the robot curving, sliding along walls


def rows(genomes: list[list[float]]):
    """(what, f) for each row; f() runs it and gives the robot steps it made."""
    maze = rf.Maze("kheperax-standard")

    def rust_loop(n: int, episodes: int):
        sim = rf.VecKheperaxSim([maze], n)
        obs = np.zeros((n, 5), dtype=np.float32)

        def f():
            for _ in range(episodes):
                sim.reset(list(range(n)), obs)
                sim.run_constant(STEPS, *ACTION)
            return n * episodes * STEPS

        return f

    yield "the Rust episode loop, one robot, one thread (`VecKheperaxSim(1).run_constant`: `Stepper::step`, no Python per step)", rust_loop(1, 4000)
    yield "the Rust episode loop, 256 robots on every core (`VecKheperaxSim(256).run_constant`)", rust_loop(256, 16)
    env = KheperaxEnv()

    def single():
        for _ in range(400):
            env.reset()
            for _ in range(STEPS):
                env.step(ACTION)
        return 400 * STEPS

    yield "`Kheperax-v0`, one robot, a Python loop of `env.step` (observation array, info dict)", single
    for n in [1, 16, 64, 256, 1024]:
        venv = KheperaxVectorEnv(n)
        actions = np.tile(np.array(ACTION, dtype=np.float32), (n, 1))
        steps = max(STEPS, 400_000 // n)

        def vector(venv=venv, actions=actions, steps=steps):
            venv.reset()
            for _ in range(steps):
                venv.step(actions)
            return steps * len(actions)

        yield f"`KheperaxVectorEnv({n})`: one `step` call moves all {n}", vector
    # The policies driving: other work than the rows above (each step computes the MLP).
    policy_env = KheperaxEnv(contact="kheperax-exact")

    def policy_loop():
        for g in genomes[:100]:
            policy = rf.KheperaxPolicy(g)
            obs, _ = policy_env.reset()
            for _ in range(STEPS):
                obs = policy_env.step(policy.act(obs))[0]
        return 100 * STEPS

    yield "`Kheperax-v0` driven by `KheperaxPolicy.act` in Python, Kheperax's fixture policies (kheperax-exact)", policy_loop
    for threads, label in [(1, "one thread"), (0, "every core")]:
        problem = rf.HomingProblem(str(REPO / "assets/experiments/kheperax-me.toml"), threads=threads)

        def evaluation(problem=problem):
            problem.evaluate_genomes(genomes, [[]])
            return len(genomes) * STEPS

        yield f"the project's evaluation (`run_episode`, the MLP in Rust), {len(genomes)} fixture policies, {label} (`HomingProblem.evaluate_genomes`)", evaluation


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=5)
    args = ap.parse_args()
    genomes = json.loads((REPO / "tests/data/kheperax/fixture.json").read_text())["params"]
    table = list(rows(genomes))
    rates: list[list[float]] = [[] for _ in table]
    load = [os.getloadavg()[0]]
    for _ in range(args.rounds):  # the rows in turn, so that a busy minute hits them all alike
        for k, (_, f) in enumerate(table):
            t = time.perf_counter()
            steps = f()
            rates[k].append(steps / (time.perf_counter() - t))
        load.append(os.getloadavg()[0])
    print(f"{args.rounds} rounds; load average {min(load):.1f}–{max(load):.1f}; {os.cpu_count()} cores")
    print("| what | robot steps per second (median; min–max) | ÷ the Rust loop, one thread (median of the rounds' ratios) |")
    print("| --- | --- | --- |")
    for (what, _), r in zip(table, rates):
        ratio = statistics.median(x / b for x, b in zip(r, rates[0]))
        print(f"| {what} | {statistics.median(r):,.0f} ({min(r):,.0f}–{max(r):,.0f}) | {ratio:.3f} |")


if __name__ == "__main__":
    main()
