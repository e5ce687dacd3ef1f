#!/usr/bin/env python3
"""Children of our evolved elites, scored by Kheperax and by our simulation: identical?

    maturin build --release -m python/Cargo.toml -o /tmp/wheels   # or use a wheel CI built
    python3 -c "import zipfile,glob; zipfile.ZipFile(glob.glob('/tmp/wheels/*.whl')[0]).extractall('/tmp/rf')"
    /var/tmp/kheperax-venv/bin/python scripts/kheperax/parity_children.py results/kheperax-me-10 \
        --runs 0 1 2 3 4 5 6 7 8 9 --per-elite 2 --rf-homing /tmp/rf

Each elite of the runs' archives (a results folder of kheperax-me.toml), or of a Kheperax
repertoire saved by `run_me.py --repertoire-out`, gives `per-elite` children (0: itself) as MAP-Elites makes them (every gene plus N(0, 0.2^2), numpy's generator, seed 7).
Kheperax's own scoring function scores them in the standard maze, and the rf_homing package's
KheperaxSim (contact "kheperax-exact", 250 steps, KheperaxPolicy) drives each; prints how many
descriptors and fitnesses are identical and in the same cell of the 50 x 50 grid. The
rf_homing package must be importable in Kheperax's venv (both are CPython 3.11):
`--rf-homing` puts a folder holding it (an unpacked wheel) first on the path.
"""

from __future__ import annotations

import argparse
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from common import np, score_flat_policies  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument(
        "source",
        help="a results folder of kheperax-me.toml, or a repertoire .npz of run_me.py "
        "--repertoire-out (Kheperax's own elites)",
    )
    ap.add_argument("--runs", nargs="+", type=int, default=[0])
    ap.add_argument(
        "--per-elite", type=int, default=2, help="children of each elite (0: the elites themselves)"
    )
    ap.add_argument("--iso-sigma", type=float, default=0.2)
    ap.add_argument("--rf-homing", default=None, help="a folder holding the rf_homing package")
    args = ap.parse_args()
    if args.rf_homing:
        sys.path.insert(0, args.rf_homing)
    import rf_homing._core as rf

    if args.source.endswith(".npz"):
        rep = np.load(args.source)
        genes = rep["genotypes"][rep["fitnesses"] > -np.inf].astype(np.float64)
    else:
        genes = []
        for run in args.runs:
            with open(os.path.join(args.source, "archive", f"run{run}.json")) as f:
                genes += [e["genome"]["reals"] for e in json.load(f)["elites"]]
        genes = np.asarray(genes, np.float64)
    if args.per_elite == 0:
        children = genes.astype(np.float32)
    else:
        rng = np.random.default_rng(7)
        children = np.repeat(genes, args.per_elite, axis=0)
        children = children + args.iso_sigma * rng.standard_normal(children.shape)
        children = children.astype(np.float32)
    print(f"policies {len(children)} from {len(genes)} elites")

    their_d, their_f = score_flat_policies(children)

    maze = rf.load_mazes(["kheperax-standard"])[0]
    sim = rf.KheperaxSim(maze, "kheperax-exact", 250)
    ours_d, ours_f = [], []
    for c in children:
        policy = rf.KheperaxPolicy([float(v) for v in c])
        obs, done = sim.reset(), False
        while not done:
            left, right = policy.act(list(obs))
            obs, _, done = sim.step(left, right)
        info = sim.info()
        ours_d.append(info["descriptor"])
        ours_f.append(info["fitness"])
    ours_d, ours_f = np.asarray(ours_d, np.float32), np.asarray(ours_f, np.float32)
    apart = np.abs(ours_d - their_d).max(axis=1)
    cell = lambda d: np.clip(np.floor(d * 50), 0, 49).astype(int)  # noqa: E731
    pct = lambda mask: 100.0 * float(np.mean(mask))  # noqa: E731
    print(
        f"descriptors identical {pct(apart == 0):.3f} %, same cell "
        f"{pct((cell(ours_d) == cell(their_d)).all(axis=1)):.3f} %; fitnesses identical "
        f"{pct(ours_f == their_f):.3f} %"
    )


if __name__ == "__main__":
    main()
