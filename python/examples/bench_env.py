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
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    arena = rf.Maze("arena")
    c = rf.load_controller(str(CONTROLLER))
    problem = rf.HomingProblem()
    rows = []

    def rust_runner():
        for k in range(8):
            c.run_episode(arena, seed=k)
        return 8 * STEPS

    rows.append(("Rust episode runner, one thread (`Controller.run_episode`, the network driving)", timed(rust_runner, args.repeat)))

    def rust_parallel():
        problem.evaluate_genomes([c.reals] * 64, [c.bits], seed=1)
        return 64 * STEPS

    rows.append(("Rust episode runner, every core (`HomingProblem.evaluate_genomes`, 64 episodes)", timed(rust_parallel, args.repeat)))

    env = HomingEnv()
    action = np.array([0.5, 0.4])

    def single():
        env.reset(seed=0)
        for _ in range(STEPS):
            env.step(action)
        return STEPS

    rows.append(("`RfHoming-v0`, one robot, a Python loop of `env.step`", timed(single, args.repeat)))
    for n in [1, 16, 256, 1024]:
        venv = HomingVectorEnv(n)
        actions = np.tile(action, (n, 1))
        steps = max(50, 20_000 // n)

        def vector(venv=venv, actions=actions, steps=steps, n=n):
            venv.reset(seed=0)
            for _ in range(steps):
                venv.step(actions)
            return steps * n

        rows.append((f"`HomingVectorEnv({n})`, one `step` call per control step of all {n}", timed(vector, args.repeat)))
    venv = HomingVectorEnv(256)

    def inner():
        venv.reset(seed=0)
        return venv._sim.run_constant(STEPS, 0.5, 0.4)

    rows.append(("the same 256 robots stepped in Rust alone (`VecHomingSim.run_constant`: no call per step)", timed(inner, args.repeat)))
    base = rows[0][1]
    print(f"load average before: {os.getloadavg()[0]:.1f}; {os.cpu_count()} cores")
    print("| what | robot steps per second | ÷ the Rust runner (one thread) |")
    print("| --- | --- | --- |")
    for what, rate in rows:
        print(f"| {what} | {rate:,.0f} | {rate / base:.2f} |")


if __name__ == "__main__":
    main()
