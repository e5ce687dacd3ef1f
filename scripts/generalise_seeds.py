#!/usr/bin/env python3
"""Runs one experiment configuration on several seeds and writes REPRODUCTION.md's seed tables.

For each seed: the experiment (`--headless --quiet --config CFG --seed S`), then `evaluate` of its
results folder on the 20 held-out mazes (`mazes/held-out`) and on the 60 generated mazes of seed
31337 (`generate-mazes --count 60 --seed 31337 --kind mixed`, made once). What is complete is
kept: a rerun picks up where an earlier one stopped (an interrupted experiment is resumed from
its checkpoints). Then two markdown tables, each with mean, min and spread rows: the tested
controllers (every run's front, or the global front alone under `controllers = "global"`), and
the global front alone read off the same trials.

    python3 scripts/generalise_seeds.py --config assets/experiments/generalise.toml \\
        --tag today --seeds 6590 5665 4025 7647 7397

Standard library only; the binary is `target/release/rf-homing` unless `--bin` names another.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
# The paper's test mazes, as the robustness tables name them, in the tables' order.
TEST_MAZES = [("arena", "arena"), ("O", "o-maze"), ("T", "t-maze"), ("8", "8-maze"), ("S", "s-maze")]
# The never-seen generated mazes of REPRODUCTION.md ("Generalising to mazes never seen").
GENERATED_COUNT = 60
GENERATED_SEED = 31337
GENERATED_KIND = "mixed"
# The two evaluations of each results folder: their table column and their folder's suffix.
EVALUATIONS = [("held-out", "held"), ("60 mazes", "60")]


def default_binary() -> Path:
    target = os.environ.get("CARGO_TARGET_DIR")
    if target:
        return Path(target) / "release" / "rf-homing"
    return ROOT / "target" / "release" / "rf-homing"


def complete(folder: Path) -> bool:
    """A results or evaluation folder whose summary says it ran to the end."""
    summary = folder / "summary.json"
    if not summary.is_file():
        return False
    return not json.loads(summary.read_text())["interrupted"]


def run(command: list[str]) -> None:
    print("+", " ".join(command), file=sys.stderr, flush=True)
    subprocess.run(command, check=True)


def experiment(binary: Path, config: Path, seed: int, out: Path) -> None:
    if complete(out):
        return
    if out.exists():
        run([str(binary), "--headless", "--quiet", "--resume", str(out)])
    else:
        run([str(binary), "--headless", "--quiet", "--config", str(config),
             "--seed", str(seed), "--out", str(out)])


def evaluation(binary: Path, results: Path, mazes: Path, out: Path) -> None:
    if complete(out):
        return
    command = [str(binary), "evaluate", "--quiet", str(results), "--mazes", str(mazes), "--out", str(out)]
    run(command + ["--force"] if out.exists() else command)


def evaluation_folder(results: Path, suffix: str) -> Path:
    """Where the evaluation of a results folder with that suffix is written."""
    return results.parent / f"{results.name}-{suffix}"


def key(controller: dict) -> tuple[int, int]:
    return (controller["run"], controller["id"])


def success(trials: list[dict], maze: str | None = None, extended: bool = False) -> float:
    """Percent of the trials (of one maze, or of all) that reached the emitter in time."""
    chosen = [t for t in trials if maze is None or t["maze"] == maze]
    if not chosen:
        return float("nan")
    reached = (lambda t: t["extended_time_secs"] is not None) if extended else (lambda t: t["success"])
    return 100.0 * sum(1 for t in chosen if reached(t)) / len(chosen)


def row(folder: Path, keep) -> dict:
    """One seed's figures over the trials of the controllers `keep(summary)` accepts."""
    summary = json.loads((folder / "summary.json").read_text())
    keep = keep(summary)
    figures = {}
    own = [t for t in summary["robustness"] if keep(t)]
    for label, stem in TEST_MAZES:
        figures[label] = success(own, stem)
    for label, suffix in EVALUATIONS:
        evaluated = json.loads((evaluation_folder(folder, suffix) / "summary.json").read_text())
        trials = [t for t in evaluated["robustness"] if keep(t)]
        figures[label] = success(trials)
        figures[label + " 3x"] = success(trials, extended=True)
    controllers = {key(t["controller"]): t["evolved"]["hidden_neurons"] for t in own}
    figures["controllers"] = len(controllers)
    figures["largest"] = max(controllers.values(), default=0)
    figures["episodes"] = summary["episodes"]
    figures["wall s"] = summary["wall_time_secs"]
    return figures


def tested(_summary: dict):
    """Every tested controller's trials."""
    return lambda _trial: True


def global_front(summary: dict):
    """The trials of the global front's controllers."""
    front = {key(c["controller"]) for c in summary["global_front"]}
    return lambda trial: key(trial["controller"]) in front


FIGURES = ["arena", "O", "T", "8", "S", "held-out", "60 mazes"]


def percent(value: float) -> str:
    """A success rate for the table; a maze the experiment did not test is a dash."""
    return "–" if math.isnan(value) else f"{value:.1f}"


def table(title: str, rows: list[tuple[int, dict]]) -> str:
    head = ["seed", *FIGURES, "front: controllers, largest", "episodes", "wall s"]
    lines = [f"{title}", "", "| " + " | ".join(head) + " |", "|" + " --- |" * len(head)]
    for seed, f in rows:
        cells = [str(seed)]
        for name in FIGURES:
            cell = percent(f[name])
            if name + " 3x" in f:
                cell += f" ({percent(f[name + ' 3x'])})"
            cells.append(cell)
        cells += [f"{f['controllers']}, {f['largest']}", f"{f['episodes']:,}", f"{f['wall s']:.0f}"]
        lines.append("| " + " | ".join(cells) + " |")
    for name, reduce in (("mean", lambda v: sum(v) / len(v)), ("min", min),
                         ("spread (max − min)", lambda v: max(v) - min(v))):
        cells = [f"**{name}** of {len(rows)}"]
        cells += [percent(reduce([f[n] for _, f in rows])) for n in FIGURES]
        largest = [f["largest"] for _, f in rows]
        cells += [f"largest of all: {max(largest)}" if name == "mean" else "", "", ""]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--config", type=Path, required=True, help="experiment file (TOML)")
    parser.add_argument("--tag", required=True, help="results folders are RESULTS/TAG-SEED")
    parser.add_argument("--seeds", type=int, nargs="+", required=True)
    parser.add_argument("--results", type=Path, default=ROOT / "results", help="default: results/")
    parser.add_argument("--bin", type=Path, default=default_binary(), help="the rf-homing binary")
    parser.add_argument("--table-only", action="store_true", help="run nothing, write the tables")
    args = parser.parse_args()

    held_out = ROOT / "mazes" / "held-out"
    generated = args.results / f"mazes-{GENERATED_COUNT}"
    if not args.table_only:
        args.results.mkdir(parents=True, exist_ok=True)
        if not generated.is_dir():
            run([str(args.bin), "generate-mazes", "--count", str(GENERATED_COUNT), "--seed",
                 str(GENERATED_SEED), "--kind", GENERATED_KIND, "--out", str(generated)])
        for seed in args.seeds:
            out = args.results / f"{args.tag}-{seed}"
            experiment(args.bin, args.config, seed, out)
            for (_, suffix), mazes in zip(EVALUATIONS, (held_out, generated)):
                evaluation(args.bin, out, mazes, evaluation_folder(out, suffix))
    folders = []
    for seed in args.seeds:
        folder = args.results / f"{args.tag}-{seed}"
        parts = [folder, *(evaluation_folder(folder, suffix) for _, suffix in EVALUATIONS)]
        missing = [p.name for p in parts if not complete(p)]
        if missing:
            print(f"seed {seed} left out: {', '.join(missing)} not complete", file=sys.stderr)
        else:
            folders.append((seed, folder))
    if not folders:
        print("no seed is complete", file=sys.stderr)
        return 1
    print(table(f"`{args.config.name}`, the tested controllers (held-out and 60 mazes within the "
                "limit, in brackets within 3×):", [(s, row(f, tested)) for s, f in folders]))
    print()
    print(table("The same experiments, the global front alone:",
                [(s, row(f, global_front)) for s, f in folders]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
