#!/usr/bin/env python3
"""Two groups of QD curves compared at fixed evaluation counts: mean (range), median, the
difference of the means, P(A > B) and the two-sided Mann-Whitney test's p (scipy's).

    /var/tmp/kheperax-venv/bin/python scripts/kheperax/seeds_table.py \
        --a "QDax's loop on our episodes" /tmp/kh/ours_*.csv \
        --b "our loop" docs/reproduction/kheperax/ours_kheperax-exact_run*.csv \
        --at 100352 251904

Each CSV is run_me.py's or loop_crosscheck.py's (one curve) or the workbench's history as
compare_kheperax.sh writes it (a `run` column: one curve a run). A Markdown table is printed,
a row per count and metric (coverage %, QD-score); a curve that stops short of a count is
left out of that row.
"""

from __future__ import annotations

import argparse
import csv
import statistics

from scipy.stats import mannwhitneyu


def curves(paths: list[str]) -> list[dict[int, tuple[float, float]]]:
    out = []
    for path in paths:
        by_run: dict[str, dict[int, tuple[float, float]]] = {}
        with open(path) as fh:
            for r in csv.DictReader(fh):
                by_run.setdefault(r.get("run", ""), {})[int(r["evaluations"])] = (
                    float(r["coverage_pct"]),
                    float(r["qd_score"]),
                )
        out += by_run.values()
    return out


def summary(v: list[float]) -> str:
    return f"{statistics.mean(v):.2f} ({min(v):.2f}–{max(v):.2f}), median {statistics.median(v):.2f}"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--a", nargs="+", required=True, metavar=("NAME", "CSV"))
    ap.add_argument("--b", nargs="+", required=True, metavar=("NAME", "CSV"))
    ap.add_argument("--at", nargs="+", type=int, default=[100_352, 251_904, 501_760, 1_001_472])
    args = ap.parse_args()
    (name_a, *paths_a), (name_b, *paths_b) = args.a, args.b
    a, b = curves(paths_a), curves(paths_b)
    print(
        f"| evaluations | metric | {name_a}: mean (range), median | {name_b}: mean (range), "
        f"median | difference | P(A > B) | p |"
    )
    print("| --- | --- | --- | --- | --- | --- | --- |")
    for evaluations in args.at:
        for k, metric in enumerate(["coverage %", "QD-score"]):
            va = [c[evaluations][k] for c in a if evaluations in c]
            vb = [c[evaluations][k] for c in b if evaluations in c]
            if len(va) < 2 or len(vb) < 2:
                continue
            test = mannwhitneyu(va, vb, alternative="two-sided")
            p_greater = test.statistic / (len(va) * len(vb))
            print(
                f"| {evaluations:,} | {metric} | {summary(va)} ({len(va)}) | {summary(vb)} "
                f"({len(vb)}) | {statistics.mean(va) - statistics.mean(vb):+.2f} | "
                f"{p_greater:.2f} | {test.pvalue:.2f} |"
            )


if __name__ == "__main__":
    main()
