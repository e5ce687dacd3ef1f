"""Steps per second of the Gymnasium environments beside the Rust episode runner's, on this
machine (BENCHMARKS.md's table): medians of ``--repeat`` timings.

    python python/examples/bench_env.py
"""

from __future__ import annotations

import argparse
import os
import pathlib
import statistics
import time

import numpy as np

import rf_homing as rf
from rf_homing.envs import HomingEnv, HomingVectorEnv

CONTROLLER = pathlib.Path(__file__).resolve().parents[2] / "tests/data/fuzz/seeds/controller-v2.json"
STEPS = 1875  # one 60-s episode


def timed(f, repeat):
    """Median of ``repeat`` runs of f(), which gives the steps it made: steps per second."""
    rates = []
    for _ in range(repeat):
        t = time.perf_counter()
        steps = f()
        rates.append(steps / (time.perf_counter() - t))
    return statistics.median(rates)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    arena = rf.Maze("arena")
    c = rf.load_controller(str(CONTROLLER))
    problem = rf.HomingProblem()
    rows = []
    action = np.array([0.5, 0.4])

    def rust_loop(n):
        sim = rf.VecHomingSim([arena], n)
        obs = np.zeros((n, 9))

        def f():
            made = 0
            for k in range(max(1, 512 // n)):  # about a million steps a timing
                sim.reset(list(range(n)), [k * n + i for i in range(n)], obs)
                made += sim.run_constant(STEPS, float(action[0]), float(action[1]))
            return made

        return f

    # The same work for every row below: the wheel commands (0.5, 0.4), the robot circling in
    # the open arena, 60-s episodes.
    rows.append(("Rust episode loop, one robot, one thread (`VecHomingSim(1).run_constant`)", timed(rust_loop(1), args.repeat)))
    rows.append(("Rust episode loop, 256 robots on every core (`VecHomingSim(256).run_constant`)", timed(rust_loop(256), args.repeat)))
    env = HomingEnv()

    def single():
        for k in range(20):
            env.reset(seed=k)
            for _ in range(STEPS):
                env.step(action)
        return 20 * STEPS

    rows.append(("`RfHoming-v0`, one robot, a Python loop of `env.step`", timed(single, args.repeat)))
    for n in [1, 16, 64, 256, 1024]:
        venv = HomingVectorEnv(n)
        actions = np.tile(action, (n, 1))
        steps = max(STEPS, 1_000_000 // n)

        def vector(venv=venv, actions=actions, steps=steps):
            venv.reset(seed=0)
            for _ in range(steps):
                venv.step(actions)
            return steps * len(actions)

        rows.append((f"`HomingVectorEnv({n})`: one `step` call moves all {n}", timed(vector, args.repeat)))

    # Beside them, evolution's own runner with the network driving (walls met, a network
    # computed each step: other work than the rows above).
    def rust_runner():
        for k in range(400):
            c.run_episode(arena, seed=k)
        return 400 * STEPS

    rows.append(("evolution's episode runner, the controller-v2 network driving, one thread (`Controller.run_episode`)", timed(rust_runner, args.repeat)))

    def rust_parallel():
        problem.evaluate_genomes([c.reals] * 512, [c.bits], seed=1)
        return 512 * STEPS

    rows.append(("the same on every core (`HomingProblem.evaluate_genomes`, 512 episodes)", timed(rust_parallel, args.repeat)))
    base = rows[0][1]
    print(f"load average before: {os.getloadavg()[0]:.1f}; {os.cpu_count()} cores")
    print("| what | robot steps per second | ÷ the Rust loop, one thread |")
    print("| --- | --- | --- |")
    for what, rate in rows:
        print(f"| {what} | {rate:,.0f} | {rate / base:.2f} |")


if __name__ == "__main__":
    main()
