#!/usr/bin/env python3
"""The coverage of Kheperax's MAP-Elites example after its initial batch alone, over many seeds.

    /var/tmp/kheperax-venv/bin/python scripts/kheperax/initial_coverage.py --seeds 0 160 \
        > results/kheperax-initial-coverage.txt

For each seed s in [first, last): 2048 policies initialised as the example does (flax's
lecun_uniform kernels, zero biases; `jax.vmap(policy_network.init)` over `split(PRNGKey(s))`),
scored by Kheperax's own scoring function in the standard maze (250 steps, lasers -1 out of
range) and added to an empty 50 x 50 repertoire. Prints "seed coverage_pct" lines.

Our side of the comparison is the first row (generation 0) of each run of
`rf-homing --headless --config assets/experiments/kheperax-me.toml --generations 1 --runs N`:
the initial batch alone. REPRODUCTION.md ("Kheperax side by side") compares the two.
"""

from __future__ import annotations

import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from common import jax, jnp, make_config, make_task  # noqa: E402

from qdax.core.containers.mapelites_repertoire import (  # noqa: E402
    MapElitesRepertoire,
    compute_euclidean_centroids,
)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seeds", type=int, nargs=2, default=(0, 40), metavar=("FIRST", "END"))
    ap.add_argument("--batch-size", type=int, default=2048)
    ap.add_argument("--grid", type=int, default=50)
    args = ap.parse_args()
    cfg = make_config("standard", episode_length=250, lasers_minus_one=True)
    env, policy_network, scoring_fn = make_task(cfg, jax.random.PRNGKey(0))
    lo, hi = env.behavior_descriptor_limits
    centroids = compute_euclidean_centroids(
        grid_shape=(args.grid, args.grid), minval=lo, maxval=hi
    )
    batch = args.batch_size

    @jax.jit
    def coverage(key):
        keys = jax.random.split(key, batch)
        params = jax.vmap(policy_network.init)(
            keys, jnp.zeros((batch, env.observation_size))
        )
        fitnesses, descriptors, _, _ = scoring_fn(params, key)
        repertoire = MapElitesRepertoire.init(params, fitnesses, descriptors, centroids)
        return 100.0 * jnp.mean(repertoire.fitnesses > -jnp.inf)

    for seed in range(*args.seeds):
        print(seed, float(coverage(jax.random.PRNGKey(seed))), flush=True)


if __name__ == "__main__":
    main()
