#!/usr/bin/env python3
"""Kheperax's own MAP-Elites example (examples/main/me_training.ipynb of Kheperax 0.2.0,
QDax 0.4.0), as a script, with timing and a per-iteration CSV.

    /var/tmp/kheperax-venv/bin/python scripts/kheperax/run_me.py --seed 0 \
        --evaluations 1000000 --out tests/data/kheperax/me_seed0.csv

Settings (the notebook's, cells 4-11): standard maze, KheperaxTask (reward
-|wheel velocities|^2), episode 250, MLP (8,) + tanh output, lecun_uniform kernels and
zero biases for the initial population, lasers return -1 when out of range, batch 2048,
a 50 x 50 grid of centroids over the descriptor limits ((0, 0), (1, 1)), MixingEmitter
with variation_percentage 1.0 and isoline_variation(iso_sigma=0.2, line_sigma=0.0),
default_qd_metrics with qd_offset 0.5, num_iterations = evaluations // batch (the
initial batch of `batch` evaluations comes on top, as in the notebook).

The CSV has one row per iteration (row 0 = the repertoire after init):
iteration, evaluations (cumulative, init batch included), coverage_pct, qd_score,
max_fitness, wall_s (seconds of that iteration, compile excluded), elapsed_s
(cumulative, compile excluded).
"""

from __future__ import annotations

import argparse
import csv
import functools
import os
import sys
import time
from types import SimpleNamespace

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from common import jax, jnp, make_config, make_task, np  # noqa: E402
from jax.flatten_util import ravel_pytree  # noqa: E402

from qdax.core.containers.mapelites_repertoire import (  # noqa: E402
    compute_euclidean_centroids,
)
from qdax.core.emitters.mutation_operators import isoline_variation  # noqa: E402
from qdax.core.emitters.standard_emitters import MixingEmitter  # noqa: E402
from qdax.core.map_elites import MAPElites  # noqa: E402
from qdax.utils.metrics import default_qd_metrics  # noqa: E402


def parser(description=None) -> argparse.ArgumentParser:
    """The example's settings as flags (the notebook's values by default)."""
    ap = argparse.ArgumentParser(description=description or __doc__.split("\n")[0])
    ap.add_argument("--seed", type=int, default=42, help="the notebook uses 42")
    ap.add_argument("--evaluations", type=float, default=1e6)
    ap.add_argument("--batch-size", type=int, default=2048)
    ap.add_argument("--episode-length", type=int, default=250)
    ap.add_argument("--grid", type=int, default=50)
    ap.add_argument("--maze", default="standard")
    ap.add_argument("--iso-sigma", type=float, default=0.2)
    ap.add_argument("--line-sigma", type=float, default=0.0)
    ap.add_argument("--qd-offset", type=float, default=0.5)
    ap.add_argument("--out", default=None, help="CSV file of per-iteration metrics")
    ap.add_argument(
        "--repertoire-out",
        default=None,
        help="optional .npz with the final repertoire (fitnesses, descriptors, centroids, genotypes)",
    )
    return ap


def build(args: argparse.Namespace) -> SimpleNamespace:
    """Task, initial population, emitter, MAP-Elites and centroids, built as the notebook
    builds them (cells 4-10), with the random key split in the notebook's order."""
    batch_size = args.batch_size
    random_key = jax.random.PRNGKey(args.seed)

    # Task (notebook cell 6-7)
    config_kheperax = make_config(
        args.maze, episode_length=args.episode_length, lasers_minus_one=True
    )
    random_key, subkey = jax.random.split(random_key)
    env, policy_network, scoring_fn = make_task(config_kheperax, subkey)

    # Initial population (cell 8)
    random_key, subkey = jax.random.split(random_key)
    keys = jax.random.split(subkey, num=batch_size)
    fake_batch = jnp.zeros(shape=(batch_size, env.observation_size))
    init_variables = jax.vmap(policy_network.init)(keys, fake_batch)

    # Emitter, metrics, MAP-Elites (cell 9)
    variation_fn = functools.partial(
        isoline_variation, iso_sigma=args.iso_sigma, line_sigma=args.line_sigma
    )
    mixing_emitter = MixingEmitter(
        mutation_fn=lambda x, y: (x, y),
        variation_fn=variation_fn,
        variation_percentage=1.0,
        batch_size=batch_size,
    )
    metrics_fn = functools.partial(default_qd_metrics, qd_offset=args.qd_offset)
    map_elites = MAPElites(
        scoring_function=scoring_fn,
        emitter=mixing_emitter,
        metrics_function=metrics_fn,
    )

    # Centroids (cell 10)
    min_bd, max_bd = env.behavior_descriptor_limits
    centroids = compute_euclidean_centroids(
        grid_shape=(args.grid, args.grid), minval=min_bd, maxval=max_bd
    )
    return SimpleNamespace(
        env=env,
        policy_network=policy_network,
        scoring_fn=scoring_fn,
        init_variables=init_variables,
        emitter=mixing_emitter,
        metrics_fn=metrics_fn,
        map_elites=map_elites,
        centroids=centroids,
        random_key=random_key,
    )


CURVE_FIELDS = [
    "iteration",
    "evaluations",
    "coverage_pct",
    "qd_score",
    "max_fitness",
    "wall_s",
    "elapsed_s",
]


def curve_row(iteration: int, batch_size: int, metrics, wall_s: float, elapsed_s: float) -> dict:
    """One row of the per-iteration CSV from QDax's metrics after `iteration` iterations
    (0: the initial batch alone)."""
    return dict(
        iteration=iteration,
        evaluations=batch_size * (iteration + 1),
        coverage_pct=float(metrics["coverage"]),
        qd_score=float(metrics["qd_score"]),
        max_fitness=float(metrics["max_fitness"]),
        wall_s=wall_s,
        elapsed_s=elapsed_s,
    )


def write_curve(path: str, rows: list[dict]) -> None:
    """The per-iteration CSV: a row a dict of CURVE_FIELDS, seconds with 6 decimals, other
    floats as repr (every bit kept)."""
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    with open(path, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=CURVE_FIELDS)
        w.writeheader()
        for r in rows:
            w.writerow(
                {
                    k: (f"{v:.6f}" if k.endswith("_s") else (repr(v) if isinstance(v, float) else v))
                    for k, v in r.items()
                }
            )


def main() -> None:
    args = parser().parse_args()

    t_start = time.perf_counter()
    batch_size = args.batch_size
    num_iterations = int(args.evaluations) // batch_size
    b = build(args)
    map_elites, metrics_fn = b.map_elites, b.metrics_fn
    init_variables, centroids, random_key = b.init_variables, b.centroids, b.random_key
    t_setup = time.perf_counter() - t_start

    # init: first call = compile + run; the second (identical, deterministic) call
    # is the run alone, and its result is the one used.
    t0 = time.perf_counter()
    out = map_elites.init(init_variables, centroids, random_key)
    jax.block_until_ready(out)
    t_init_first = time.perf_counter() - t0
    t0 = time.perf_counter()
    repertoire, emitter_state, random_key = map_elites.init(
        init_variables, centroids, random_key
    )
    jax.block_until_ready(repertoire)
    t_init_run = time.perf_counter() - t0
    assert np.array_equal(np.asarray(out[0].fitnesses), np.asarray(repertoire.fitnesses))
    del out

    # update: compile ahead of time, so the loop times the runs only
    t0 = time.perf_counter()
    update_fn = (
        jax.jit(map_elites.update).lower(repertoire, emitter_state, random_key).compile()
    )
    t_update_compile = time.perf_counter() - t0
    jax_compile_s = (t_init_first - t_init_run) + t_update_compile

    rows = [curve_row(0, batch_size, metrics_fn(repertoire), t_init_run, t_init_run)]
    elapsed = t_init_run
    print(
        f"init: compile+run {t_init_first:.2f} s, run {t_init_run:.3f} s; "
        f"update compile {t_update_compile:.2f} s",
        flush=True,
    )
    report_every = max(1, num_iterations // 20)
    for iteration in range(1, num_iterations + 1):
        t0 = time.perf_counter()
        repertoire, emitter_state, metrics, random_key = update_fn(
            repertoire, emitter_state, random_key
        )
        metrics = {k: float(v) for k, v in metrics.items()}  # blocks
        dt = time.perf_counter() - t0
        elapsed += dt
        rows.append(curve_row(iteration, batch_size, metrics, dt, elapsed))
        if iteration % report_every == 0 or iteration == num_iterations:
            r = rows[-1]
            print(
                f"{iteration}/{num_iterations} evals={r['evaluations']} "
                f"coverage={r['coverage_pct']:.2f}% qd={r['qd_score']:.3f} "
                f"max_fit={r['max_fitness']:.6f} iter={dt:.3f}s elapsed={elapsed:.1f}s",
                flush=True,
            )

    total_evals = batch_size * (num_iterations + 1)
    wall_total = time.perf_counter() - t_start
    if args.out:
        write_curve(args.out, rows)
    if args.repertoire_out:
        np.savez_compressed(
            args.repertoire_out,
            fitnesses=np.asarray(repertoire.fitnesses),
            descriptors=np.asarray(repertoire.descriptors),
            centroids=np.asarray(repertoire.centroids),
            # each cell's genes in ravel_pytree order (= a Kheperax controller's `reals`)
            genotypes=np.asarray(
                jax.vmap(lambda g: ravel_pytree(g)[0])(repertoire.genotypes)
            ),
        )

    print(
        f"device={jax.devices()[0]} seed={args.seed} maze={args.maze} "
        f"iterations={num_iterations} evaluations={total_evals}"
    )
    print(
        f"final: coverage={rows[-1]['coverage_pct']:.2f}% qd_score={rows[-1]['qd_score']:.4f} "
        f"max_fitness={rows[-1]['max_fitness']:.6f}"
    )
    print(
        f"wall time: total {wall_total:.1f} s (incl. setup {t_setup:.1f} s, JAX compile "
        f"{jax_compile_s:.1f} s, the init batch run twice); run excl. compile "
        f"{elapsed:.1f} s"
    )
    print(
        f"episodes/s (excl. compile) = {total_evals / elapsed:.1f}; "
        f"incl. compile = {total_evals / (elapsed + jax_compile_s):.1f}; "
        f"env steps/s = {total_evals * args.episode_length / elapsed:.0f}"
    )


if __name__ == "__main__":
    main()
