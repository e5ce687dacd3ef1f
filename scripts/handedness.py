#!/usr/bin/env python3
"""Which hand each controller follows: the S-maze beside its mirror image (issue 28).

For each experiment, `rf-homing evaluate` has driven every run's front (the files in
`controllers/`) in `s-maze` and in `docs/reproduction/s-maze-mirrored.json`; this reads
those evaluations and prints one table row per experiment, then the counts over all of them.
A controller's hand is the maze it reaches sooner within three times the limit, by the median
of its trials' arrival times (a trial that never arrives counts as never); neither when both
medians are never (it misses both mazes in at least half of its trials) or they are equal.

    scripts/handedness.py --experiment results/long-8471 --evaluation results/hand-8471 [...]
"""

import argparse
import json
import statistics
import sys
from pathlib import Path

MIRROR = "s-maze-mirrored"


def read_summary(folder, what):
    """A folder's summary.json, refused when the run that wrote it was interrupted."""
    path = Path(folder) / "summary.json"
    try:
        summary = json.loads(path.read_text())
    except (OSError, ValueError) as e:
        sys.exit(f"{path}: cannot read the {what}'s summary: {e}")
    if summary.get("interrupted"):
        sys.exit(f"{path}: the {what} was interrupted; run it again")
    return summary


def per_controller(evaluation):
    """{(run, id): {maze: [successes, trials, [arrival within 3x, or inf]]}}, and each maze's
    success rate."""
    summary = read_summary(evaluation, "evaluation")
    rows = {}
    for t in summary["robustness"]:
        key = (t["controller"]["run"], t["controller"]["id"])
        maze = rows.setdefault(key, {}).setdefault(t["maze"], [0, 0, []])
        maze[0] += int(t["success"])
        maze[1] += 1
        ext = t.get("extended_time_secs")
        maze[2].append(ext if ext is not None else float("inf"))
    mazes = {m["maze"]: m["success_rate"] for m in summary["robustness_summary"]}
    for maze in ("s-maze", MIRROR):
        if maze not in mazes:
            sys.exit(f"{Path(evaluation) / 'summary.json'}: no trials in {maze}")
    return rows, mazes


def hand(row):
    s, m = statistics.median(row["s-maze"][2]), statistics.median(row[MIRROR][2])
    if s == m:
        return "neither"
    return "left" if s < m else "right"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--experiment", action="append", required=True)
    ap.add_argument("--evaluation", action="append", required=True)
    a = ap.parse_args()
    if len(a.experiment) != len(a.evaluation):
        ap.error("give one --evaluation for each --experiment")
    table = [
        "| seed | tested front: hand | its S-maze % | its mirrored S-maze % "
        "| every run's front: S-maze % | mirrored % |",
        "| --- | --- | --- | --- | --- | --- |",
    ]
    counts = {"controllers": 0, "S": 0, "mirrored": 0, "both": 0}
    by_hand = {"left": [], "right": [], "neither": []}
    tested = {"S": [], "mirrored": []}
    fronts = {"S": [], "mirrored": []}
    for exp, ev in zip(a.experiment, a.evaluation):
        summary = read_summary(exp, "experiment")
        front = [(c["controller"]["run"], c["controller"]["id"]) for c in summary["global_front"]]
        rows, mazes = per_controller(ev)
        missing = [k for k in front if k not in rows]
        if missing:
            sys.exit(f"{ev}: the tested front's {missing} (run, id) were not evaluated")
        for key, row in rows.items():
            s, m = row["s-maze"][0] > 0, row[MIRROR][0] > 0
            counts["controllers"] += 1
            counts["S"] += s
            counts["mirrored"] += m
            counts["both"] += s and m
            h = hand(row)
            share = {"left": row["s-maze"], "right": row[MIRROR]}.get(h, row["s-maze"])
            by_hand[h].append(share[0] / share[1])
        hands = ", ".join(hand(rows[k]) for k in front)
        pct = lambda maze: statistics.mean(100 * rows[k][maze][0] / rows[k][maze][1] for k in front)
        tested["S"].append(pct("s-maze"))
        tested["mirrored"].append(pct(MIRROR))
        fronts["S"].append(mazes["s-maze"])
        fronts["mirrored"].append(mazes[MIRROR])
        seed = summary["config"]["seed"]
        table.append(f"| {seed} | {hands} | {tested['S'][-1]:.1f} | {tested['mirrored'][-1]:.1f} "
                     f"| {mazes['s-maze']:.1f} | {mazes[MIRROR]:.1f} |")
    mean = {k: statistics.mean(v) for k, v in tested.items()}
    mean_fronts = {k: statistics.mean(v) for k, v in fronts.items()}
    table.append(f"| **mean** of {len(tested['S'])} | | {mean['S']:.1f} | {mean['mirrored']:.1f} "
                 f"| {mean_fronts['S']:.1f} | {mean_fronts['mirrored']:.1f} |")
    print("\n".join(table))
    print()
    print(f"controllers {counts['controllers']}: reach the S-maze within its limit at least once "
          f"{counts['S']}, its mirror {counts['mirrored']}, both {counts['both']}")
    for h, shares in by_hand.items():
        if h != "neither" and shares:
            print(f"{h}-handed {len(shares)}: their own maze within the limit "
                  f"{100 * statistics.mean(shares):.1f} % of trials")
    print(f"neither hand (both missed within 3x in at least half of the trials): "
          f"{len(by_hand['neither'])}")


if __name__ == "__main__":
    main()
