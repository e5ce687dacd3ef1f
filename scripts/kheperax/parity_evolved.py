#!/usr/bin/env python3
"""Our evolved elites through Kheperax's own scoring function: do their final positions and
fitnesses agree with ours, bit for bit?

    rf-homing --headless --quiet --config assets/experiments/kheperax-me.toml --runs 3 \
        --out results/kheperax-me-3
    /var/tmp/kheperax-venv/bin/python scripts/kheperax/parity_evolved.py results/kheperax-me-3 0 1 2

The parity fixture (tests/data/kheperax) holds policies as the example initialises them and
one mutation away; this checks the policies evolution makes (after 10^6 evaluations their
genes have drifted several times as far). Reads `archive/run<k>.json` of a results folder of
kheperax-me.toml (contact "kheperax-exact"), scores every elite's genes (in Kheperax's
flattening order, which is ours) in the standard maze, and prints how many descriptors and
fitnesses are identical, within 1e-4, and in the same cell of the 50 x 50 grid.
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
    ap.add_argument("results", help="a results folder of kheperax-me.toml")
    ap.add_argument("runs", nargs="+", type=int, help="the runs whose archives to score")
    ap.add_argument("--grid", type=int, default=50)
    args = ap.parse_args()
    genes, ours_d, ours_f = [], [], []
    for run in args.runs:
        with open(os.path.join(args.results, "archive", f"run{run}.json")) as f:
            archive = json.load(f)
        for e in archive["elites"]:
            genes.append(e["genome"]["reals"])
            ours_d.append(e["descriptor"])
            ours_f.append(e["score"]["f1"])
    genes = np.asarray(genes, np.float32)
    ours_d, ours_f = np.asarray(ours_d, np.float32), np.asarray(ours_f, np.float32)
    print(f"elites {len(genes)}; largest |gene| {np.abs(genes).max():.3f}; genes' sd {genes.std():.3f}")
    their_d, their_f = score_flat_policies(genes)
    apart = np.abs(their_d - ours_d).max(axis=1)
    cell = lambda d: np.clip(np.floor(d * args.grid), 0, args.grid - 1).astype(int)  # noqa: E731
    pct = lambda mask: 100.0 * float(np.mean(mask))  # noqa: E731
    print(
        f"descriptors identical {pct(apart == 0):.2f} %, within 1e-4 {pct(apart < 1e-4):.2f} %, "
        f"same cell {pct((cell(their_d) == cell(ours_d)).all(axis=1)):.2f} %"
    )
    print(
        f"fitnesses identical {pct(their_f == ours_f):.2f} %; "
        f"largest difference {float(np.abs(their_f - ours_f).max()):.3g}"
    )


if __name__ == "__main__":
    main()
