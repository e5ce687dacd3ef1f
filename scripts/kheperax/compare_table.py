#!/usr/bin/env python3
"""The tables of scripts/compare_kheperax.sh, in Markdown, from its folder (standard library only).

    python3 scripts/kheperax/compare_table.py results/compare-kheperax [--curves DIR]...

Reads DIR/curves/*.csv (and any further --curves folders): kheperax_seed<S>_<tag>.csv or me_seed<S>.csv
(run_me.py's per-iteration CSV) and ours_<contact>_<tag>_run<R>.csv (evaluations, coverage_pct, qd_score,
max_fitness), and DIR/timings.csv. Prints coverage and QD-score at several evaluation counts
(each Kheperax seed; ours as the mean and range over runs, each contact), then the timed pairs
(Kheperax then ours, in the order run) with their ratio.
"""

from __future__ import annotations

import csv
import glob
import os
import re
import statistics
import sys

CHECKPOINTS = [10_240, 51_200, 100_352, 251_904, 501_760, 1_001_472]


def read_curve(path: str) -> list[tuple[int, float, float]]:
    with open(path) as fh:
        return [
            (int(r["evaluations"]), float(r["coverage_pct"]), float(r["qd_score"]))
            for r in csv.DictReader(fh)
        ]


def at(curve: list[tuple[int, float, float]], evaluations: int):
    """The last row at or before `evaluations`, if the curve reaches it."""
    if not curve or curve[-1][0] < evaluations:
        return None
    rows = [r for r in curve if r[0] <= evaluations]
    return rows[-1] if rows else None


def main() -> None:
    args = sys.argv[1:]
    if not args:
        sys.exit(__doc__)
    folder = args[0]
    curve_dirs = [os.path.join(folder, "curves")]
    i = 1
    while i < len(args):
        if args[i] == "--curves" and i + 1 < len(args):
            curve_dirs.append(args[i + 1])
            i += 2
        else:
            sys.exit(f"unknown argument {args[i]!r}")

    # Longest curve per Kheperax seed; all our runs per contact, longest budget per tag.
    kheperax: dict[int, list] = {}
    ours: dict[str, dict[str, list]] = {}
    for d in curve_dirs:
        for path in sorted(glob.glob(os.path.join(d, "*.csv"))):
            name = os.path.basename(path)
            m = re.match(r"(?:kheperax_)?(?:me_)?seed(\d+)", name)
            if m:
                c = read_curve(path)
                s = int(m.group(1))
                if s not in kheperax or kheperax[s][-1][0] < c[-1][0]:
                    kheperax[s] = c
                continue
            m = re.match(r"ours_([a-z-]+)_(.+)_run(\d+)\.csv", name)
            if m:
                ours.setdefault(m.group(1), {})[f"{m.group(2)}#{m.group(3)}"] = read_curve(path)

    lines = ["| evaluations | implementation | runs | coverage % | QD-score |", "| --- | --- | --- | --- | --- |"]
    for e in CHECKPOINTS:
        for s, c in sorted(kheperax.items()):
            r = at(c, e)
            if r:
                lines.append(f"| {e:,} | Kheperax 0.2.0, seed {s} | 1 | {r[1]:.2f} | {r[2]:.1f} |")
        for contact, runs in sorted(ours.items()):
            rows = [r for r in (at(c, e) for c in runs.values()) if r]
            if not rows:
                continue
            cov = [r[1] for r in rows]
            qd = [r[2] for r in rows]
            spread = lambda v, f: (  # noqa: E731
                f"{statistics.mean(v):{f}} ({min(v):{f}}–{max(v):{f}})" if len(v) > 1 else f"{v[0]:{f}}"
            )
            lines.append(
                f"| {e:,} | ours, {contact} | {len(rows)} | {spread(cov, '.2f')} | {spread(qd, '.1f')} |"
            )
    print("\n".join(lines))

    timings = os.path.join(folder, "timings.csv")
    if not os.path.exists(timings):
        return
    with open(timings) as fh:
        rows = list(csv.DictReader(fh))
    print()
    print(
        "| pair | evaluations | Kheperax wall s (after compiling) | ours wall s | Kheperax / ours | episodes/s Kheperax, ours | load (1 min) |"
    )
    print("| --- | --- | --- | --- | --- | --- | --- |")
    ratios = []
    pending = None
    n = 0
    for r in rows:
        if r["implementation"] == "kheperax":
            pending = r
            continue
        if pending is None or r["evaluations"] != pending["evaluations"]:
            continue
        n += 1
        kw, kr, ow = float(pending["wall_s"]), float(pending["run_s"]), float(r["wall_s"])
        ev = int(r["evaluations"])
        ratios.append(kw / ow)
        print(
            f"| {n} | {ev:,} | {kw:.1f} ({kr:.1f}) | {ow:.2f} | {kw / ow:.1f}× ({kr / ow:.1f}× after compiling) | {ev / kw:,.0f}, {ev / ow:,.0f} | {pending['load_1min']}, {r['load_1min']} |"
        )
        pending = None
    if ratios:
        print()
        print(f"median ratio of wall times over {len(ratios)} pairs: {statistics.median(ratios):.1f}×")


if __name__ == "__main__":
    main()
