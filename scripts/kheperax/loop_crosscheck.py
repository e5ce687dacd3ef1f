#!/usr/bin/env python3
"""Kheperax's MAP-Elites loop (run_me.py's, QDax 0.4.0) with the scoring swapped: where does
the reference's head start past the first walls come from?

    /var/tmp/kheperax-venv/bin/python scripts/kheperax/loop_crosscheck.py --mode fused \
        --seed 0 --evaluations 251904 --out /tmp/fused_0.csv
    ... --mode standalone ...
    ... --mode ours --rf-homing /tmp/rf      # an unpacked rf_homing wheel

Every mode builds the task, the initial batch, the emitter and the centroids as run_me.py does
and splits the random key in the same order; the iteration differs only in how the children
are scored:

- `fused`: `jax.jit(map_elites.update)`, emission, Kheperax's scoring and the insertion traced
  into one XLA program: run_me.py itself (its CSV for the same seed must come out identical).
- `standalone`: the emission and the insertion jitted apart, the children scored by Kheperax's
  scoring function jitted on its own (as parity_children.py and make_fixture.py call it).
- `ours`: the same loop, the children scored by the rf_homing package (HomingProblem on
  assets/experiments/kheperax-me.toml, contact `kheperax-exact`). With `--compare`, Kheperax's
  standalone-jitted scoring scores each batch too and every child whose descriptor or fitness
  differs is counted (the loop goes on with ours).

Same seed, same scoring to the bit: the same repertoire, iteration after iteration. The CSV
has run_me.py's columns (iteration, evaluations, coverage_pct, qd_score, max_fitness, wall_s,
elapsed_s); the last line printed is the final coverage and QD-score.
"""

from __future__ import annotations

import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from common import jax, jnp, np  # noqa: E402
from jax.flatten_util import ravel_pytree  # noqa: E402
from run_me import build, curve_row, parser, write_curve  # noqa: E402

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))


def ours_scoring(batch_size: int, rf_homing: str | None, config: str):
    """A scoring function with Kheperax's signature and key use, whose episodes are the
    rf_homing package's."""
    if rf_homing:
        sys.path.insert(0, rf_homing)
    import rf_homing._core as rf

    problem = rf.HomingProblem(config)
    assert problem.task == "kheperax", f"{config} is not a Kheperax task"
    bits = [[True] * problem.num_bits] * batch_size

    def score(genotypes, key):
        reals = np.asarray(jax.vmap(lambda g: ravel_pytree(g)[0])(genotypes), np.float64)
        scored = problem.evaluate_genomes(reals.tolist(), bits)
        fitnesses = jnp.asarray([s["f1"] for s in scored], jnp.float32)
        descriptors = jnp.asarray([s["descriptor"] for s in scored], jnp.float32)
        # scoring_function_kheperax_envs splits the key twice and returns the first half
        key, _ = jax.random.split(key)
        key, _ = jax.random.split(key)
        return fitnesses, descriptors, {}, key

    return score


def main() -> None:
    ap = parser(__doc__.split("\n")[0])
    ap.add_argument("--mode", choices=["fused", "standalone", "ours"], required=True)
    ap.add_argument("--rf-homing", default=None, help="a folder holding the rf_homing package")
    ap.add_argument("--compare", action="store_true", help="ours: count the children scored otherwise by Kheperax")
    ap.add_argument(
        "--config",
        default=os.path.join(ROOT, "assets", "experiments", "kheperax-me.toml"),
        help="ours: the experiment whose task scores the children",
    )
    args = ap.parse_args()
    if args.repertoire_out:
        ap.error("--repertoire-out is run_me.py's; this script writes the curve (--out) only")
    b = build(args)
    me = b.map_elites
    repertoire, emitter_state, key = me.init(b.init_variables, b.centroids, b.random_key)

    if args.mode == "fused":
        update = jax.jit(me.update)
    else:
        if args.mode == "standalone":
            score = jax.jit(b.scoring_fn)
        else:
            score = ours_scoring(args.batch_size, args.rf_homing, args.config)
            if args.compare:
                theirs, ours = jax.jit(b.scoring_fn), score
                apart = []

                def score(genotypes, key):
                    f, d, extra, next_key = ours(genotypes, key)
                    tf, td, _, their_key = theirs(genotypes, key)
                    assert np.array_equal(np.asarray(next_key), np.asarray(their_key))
                    f_apart = np.asarray(f) != np.asarray(tf)
                    d_apart = (np.asarray(d) != np.asarray(td)).any(axis=1)
                    differ = f_apart | d_apart
                    apart.append((int(d_apart.sum()), int(f_apart.sum())))
                    if differ.any():
                        i = int(np.argmax(differ))
                        print(
                            f"  {int(differ.sum())} of {len(differ)} children apart; first: ours "
                            f"{np.asarray(d)[i]} {float(f[i])!r}, Kheperax {np.asarray(td)[i]} {float(tf[i])!r}",
                            flush=True,
                        )
                    return f, d, extra, next_key
        emit = jax.jit(b.emitter.emit)

        @jax.jit
        def insert(repertoire, emitter_state, genotypes, fitnesses, descriptors, extra_info):
            # MAPElites.update after the scoring, as QDax writes it
            repertoire = repertoire.add(genotypes, descriptors, fitnesses, {})
            emitter_state = b.emitter.state_update(
                emitter_state=emitter_state,
                repertoire=repertoire,
                genotypes=genotypes,
                fitnesses=fitnesses,
                descriptors=descriptors,
                extra_scores=extra_info,
            )
            return repertoire, emitter_state, b.metrics_fn(repertoire)

        def update(repertoire, emitter_state, key):
            genotypes, extra_info, key = emit(repertoire, emitter_state, key)
            fitnesses, descriptors, _, key = score(genotypes, key)
            repertoire, emitter_state, metrics = insert(
                repertoire, emitter_state, genotypes, fitnesses, descriptors, extra_info
            )
            return repertoire, emitter_state, metrics, key

    rows = [curve_row(0, args.batch_size, b.metrics_fn(repertoire), 0.0, 0.0)]
    elapsed = 0.0
    for iteration in range(1, int(args.evaluations) // args.batch_size + 1):
        t0 = time.perf_counter()
        repertoire, emitter_state, metrics, key = update(repertoire, emitter_state, key)
        metrics = {k: float(v) for k, v in metrics.items()}  # blocks
        dt = time.perf_counter() - t0
        elapsed += dt
        rows.append(curve_row(iteration, args.batch_size, metrics, dt, elapsed))
        if iteration % 20 == 0:
            print(f"{args.mode} seed {args.seed}: {rows[-1]['evaluations']} evals, coverage {metrics['coverage']:.2f} %", flush=True)
    if args.out:
        write_curve(args.out, rows)
    last = rows[-1]
    if args.mode == "ours" and args.compare:
        n = args.batch_size * len(apart)
        print(
            f"children of {n}: descriptor apart from Kheperax's {sum(a for a, _ in apart)}, "
            f"fitness apart {sum(b for _, b in apart)}"
        )
    print(
        f"final {args.mode} seed {args.seed}: evaluations {last['evaluations']} "
        f"coverage {last['coverage_pct']!r} qd_score {last['qd_score']!r}"
    )


if __name__ == "__main__":
    main()
