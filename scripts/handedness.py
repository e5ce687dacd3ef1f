#!/usr/bin/env python3
"""Which hand each controller follows: the S-maze beside its mirror image (issue 28).

For each experiment, `rf-homing evaluate` has driven every run's front (the files in
`controllers/`) in `s-maze` and in `docs/reproduction/s-maze-mirrored.json`; this reads
those evaluations and prints one table row per experiment, then the counts over all of them.
A controller's hand is the maze it reaches sooner within three times the limit (median over
its trials; neither when it reaches neither).

    scripts/handedness.py --experiment results/long-8471 --evaluation results/hand-8471 [...]
"""

import argparse
import json
import statistics
from pathlib import Path

MIRROR = "s-maze-mirrored"


def per_controller(evaluation):
    """{(run, id): {maze: (successes, trials, [extended time or its 3x limit])}}."""
    summary = json.loads((Path(evaluation) / "summary.json").read_text())
    rows = {}
    for t in summary["robustness"]:
        key = (t["controller"]["run"], t["controller"]["id"])
        maze = rows.setdefault(key, {}).setdefault(t["maze"], [0, 0, []])
        maze[0] += int(t["success"])
        maze[1] += 1
        ext = t.get("extended_time_secs")
        maze[2].append(ext if ext is not None else float("inf"))
    return rows, {m["maze"]: m["success_rate"] for m in summary["robustness_summary"]}


def hand(row):
    s, m = statistics.median(row["s-maze"][2]), statistics.median(row[MIRROR][2])
    if s == m == float("inf"):
        return "neither"
    return "left" if s < m else "right"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--experiment", action="append", required=True)
    ap.add_argument("--evaluation", action="append", required=True)
    a = ap.parse_args()
    if len(a.experiment) != len(a.evaluation):
        ap.error("give one --evaluation for each --experiment")
    print("| seed | tested front: hand | its S-maze % | its mirrored S-maze % "
          "| every run's front: S-maze % | mirrored % |")
    print("| --- | --- | --- | --- | --- | --- |")
    counts = {"controllers": 0, "S": 0, "mirrored": 0, "both": 0}
    by_hand = {"left": [], "right": [], "neither": []}
    tested = {"S": [], "mirrored": []}
    for exp, ev in zip(a.experiment, a.evaluation):
        summary = json.loads((Path(exp) / "summary.json").read_text())
        front = [(c["controller"]["run"], c["controller"]["id"]) for c in summary["global_front"]]
        rows, mazes = per_controller(ev)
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
        seed = summary["config"]["seed"]
        print(f"| {seed} | {hands} | {tested['S'][-1]:.1f} | {tested['mirrored'][-1]:.1f} "
              f"| {mazes['s-maze']:.1f} | {mazes[MIRROR]:.1f} |")
    print(f"| **mean** of {len(tested['S'])} | | {statistics.mean(tested['S']):.1f} "
          f"| {statistics.mean(tested['mirrored']):.1f} | | |")
    print()
    print(f"controllers {counts['controllers']}: reach the S-maze within its limit at least once "
          f"{counts['S']}, its mirror {counts['mirrored']}, both {counts['both']}")
    for h, shares in by_hand.items():
        if h != "neither" and shares:
            print(f"{h}-handed {len(shares)}: their own maze within the limit "
                  f"{100 * statistics.mean(shares):.1f} % of trials")
    print(f"reaching neither within 3x: {len(by_hand['neither'])}")


if __name__ == "__main__":
    main()
