#!/usr/bin/env python3
"""Reads an rf-homing .rrd back with rerun-sdk's RrdReader and checks the entity layout.

Usage: verify_rrd.py FILE.rrd [--robustness] [--validation] [--archive]

`RrdReader.store()` needs the file's footer (manifest), so this also proves the recording was
closed properly.
"""
import re
import sys

from rerun.experimental import RrdReader

REQUIRED = [r"^/maze/[^/]+/walls$", r"^/maze/[^/]+/emitter_range$", r"^/pareto/run_\d+/front$",
            r"^/pareto/run_\d+/population$", r"^/trajectories/[^/]+/run_\d+$", r"^/metrics/best_f1/run_\d+$",
            r"^/metrics/hypervolume/run_\d+$", r"^/pareto/global$"]
ROBUSTNESS = [r"^/robustness/table$", r"^/robustness/[^/]+/(success|late_success|failure)$"]
ARCHIVE = [r"^/archive/run_\d+$", r"^/metrics/coverage_pct/run_\d+$", r"^/metrics/qd_score/run_\d+$"]
VALIDATION = [r"^/pareto/run_\d+/validated_front$", r"^/metrics/validated_success_pct/run_\d+$"]


def main() -> int:
    path = sys.argv[1]
    required = REQUIRED + (ROBUSTNESS if "--robustness" in sys.argv else [])
    required += VALIDATION if "--validation" in sys.argv else []
    required += ARCHIVE if "--archive" in sys.argv else []
    store = RrdReader(path).store()  # raises without a footer
    summary = str(store.summary())
    entities = sorted({line.split()[0] for line in summary.splitlines() if line.startswith("/")})
    missing = [p for p in required if not any(re.match(p, e) for e in entities)]
    if missing:
        print(f"{path}: missing entities matching {missing}; found {entities}")
        return 1
    print(f"{path}: {len(entities)} entities, footer present, layout ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
