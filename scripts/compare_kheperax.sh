#!/usr/bin/env bash
# Kheperax's MAP-Elites example beside ours (assets/experiments/kheperax-me.toml), on the same
# settings and the same machine: the standard maze, a 50 x 50 grid over the final position,
# batch 2048, 250-step episodes, iso sigma 0.2, line sigma 0, QD offset 0.5.
#
#   scripts/compare_kheperax.sh [--venv DIR] [--out DIR] [--evaluations N] [--pairs K]
#                               [--kheperax-seeds "0 1"] [--ours-seeds N] [--bin PATH]
#
# 1. Kheperax in a venv with the pins of ../shared/kheperax/requirements.txt: DIR is reused
#    when its python imports kheperax, else created (default /var/tmp/kheperax-venv).
# 2. Timed pairs, alternating: Kheperax (scripts/kheperax/run_me.py) then ours, both for N
#    evaluations (default 1e5), K times (default 3), each Kheperax seed in turn; /usr/bin/time
#    gives each its wall time and CPU time. Kheperax's own CSV splits off its JAX compile.
# 3. Our curves for several seeds (runs 0..N-1 of one experiment, N default 5) under both
#    contacts, kheperax-exact (Kheperax's own) and sliding (the workbench's default).
# 4. OUT (default results/compare-kheperax) gets the curves as CSV (evaluations, coverage_pct,
#    qd_score, max_fitness), timings.csv and table.md (scripts/kheperax/compare_table.py).
#
# Kheperax takes some 15 minutes per 1e6 evaluations on this 2-core machine: the defaults
# are frugal (1e5 evaluations a pair); `--evaluations 1000000 --pairs 1` gives one full run.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
VENV=/var/tmp/kheperax-venv
OUT="$ROOT/results/compare-kheperax"
EVALUATIONS=100000
PAIRS=3
KHEPERAX_SEEDS="0"
OURS_SEEDS=5
BIN=""
REQUIREMENTS="${KHEPERAX_REQUIREMENTS:-$ROOT/../shared/kheperax/requirements.txt}"
BATCH=2048

while [[ $# -gt 0 ]]; do
    case "$1" in
        --venv) VENV="$2"; shift 2 ;;
        --out) OUT="$2"; shift 2 ;;
        --evaluations) EVALUATIONS="$2"; shift 2 ;;
        --pairs) PAIRS="$2"; shift 2 ;;
        --kheperax-seeds) KHEPERAX_SEEDS="$2"; shift 2 ;;
        --ours-seeds) OURS_SEEDS="$2"; shift 2 ;;
        --bin) BIN="$2"; shift 2 ;;
        -h|--help) sed -n '2,21p' "$0"; exit 0 ;;
        *) echo "unknown argument '$1' (see --help)" >&2; exit 2 ;;
    esac
done

# 1. Kheperax's venv.
if ! "$VENV/bin/python" -c "import kheperax, qdax" 2>/dev/null; then
    if [[ ! -f "$REQUIREMENTS" ]]; then
        echo "no '$REQUIREMENTS' (set KHEPERAX_REQUIREMENTS)" >&2
        exit 1
    fi
    echo "installing Kheperax into $VENV from $REQUIREMENTS"
    python3 -m venv "$VENV"
    # The pins are a complete freeze whose declared dependencies conflict (chex 0.1.86 beside
    # optax's and jax-tqdm's chex >= 0.1.87): pip's resolver refuses them, --no-deps installs
    # them as pinned, and Kheperax imports and runs (docs/kheperax.md, section 0).
    "$VENV/bin/pip" install --quiet --no-deps -r "$REQUIREMENTS"
    "$VENV/bin/python" -c "import kheperax, qdax"
fi

# Ours: the release binary without the GUI.
if [[ -z "$BIN" ]]; then
    (cd "$ROOT" && cargo build --release --no-default-features --bin rf-homing)
    BIN="${CARGO_TARGET_DIR:-$ROOT/target}/release/rf-homing"
fi

mkdir -p "$OUT/curves" "$OUT/runs"
# Kheperax's iterations: evaluations // batch after the initial batch; ours the same count of
# generations after generation 0.
GENERATIONS=$((EVALUATIONS / BATCH))
CONFIG="$ROOT/assets/experiments/kheperax-me.toml"
SLIDING="$OUT/kheperax-me-sliding.toml"
sed 's/^contact = "kheperax-exact"/contact = "sliding"/' "$CONFIG" > "$SLIDING"
grep -q '^contact = "sliding"' "$SLIDING"

TIMINGS="$OUT/timings.csv"
[[ -f "$TIMINGS" ]] || echo "implementation,contact,seed,evaluations,wall_s,user_s,sys_s,run_s,load_1min" > "$TIMINGS"

load() { cut -d' ' -f1 /proc/loadavg; }

# ours CONFIG CONTACT RUNS TAG: one experiment of RUNS runs; its curves and timing recorded.
ours() {
    local config="$1" contact="$2" runs="$3" tag="$4" dir="$OUT/runs/ours-$4"
    rm -rf "$dir"
    local l; l=$(load)
    /usr/bin/time -f "%e %U %S" -o "$dir.time" "$BIN" --headless --quiet --config "$config" \
        --generations "$GENERATIONS" --runs "$runs" --out "$dir" > "$dir.log"
    read -r wall user sys < "$dir.time"
    python3 - "$dir" "$OUT/curves" "$contact" "$tag" <<'EOF'
import csv, sys
d, out, contact, tag = sys.argv[1:]
rows = list(csv.DictReader(open(f"{d}/history.csv")))
for run in sorted({r["run"] for r in rows}, key=int):
    with open(f"{out}/ours_{contact}_{tag}_run{run}.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["evaluations", "coverage_pct", "qd_score", "max_fitness"])
        for r in rows:
            if r["run"] == run:
                w.writerow([r["evaluations"], r["coverage_pct"], r["qd_score"], r["max_fitness"]])
EOF
    local run_s
    run_s=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['wall_time_secs'])" "$dir/summary.json")
    echo "ours,$contact,$tag,$((BATCH * (GENERATIONS + 1) * runs)),$wall,$user,$sys,$run_s,$l" >> "$TIMINGS"
    echo "ours ($contact, $tag): $wall s wall, $user s user"
}

# kheperax SEED TAG
kheperax() {
    local seed="$1" tag="$2" csv="$OUT/curves/kheperax_seed$1_$2.csv"
    local l; l=$(load)
    /usr/bin/time -f "%e %U %S" -o "$csv.time" "$VENV/bin/python" "$ROOT/scripts/kheperax/run_me.py" \
        --seed "$seed" --evaluations "$EVALUATIONS" --out "$csv" > "$OUT/runs/kheperax-$seed-$tag.log"
    read -r wall user sys < "$csv.time"
    rm -f "$csv.time"
    local run_s
    run_s=$(tail -1 "$csv" | cut -d, -f7 | tr -d '\r')
    echo "kheperax,kheperax-exact,$seed,$((BATCH * (GENERATIONS + 1))),$wall,$user,$sys,$run_s,$l" >> "$TIMINGS"
    echo "kheperax (seed $seed, $tag): $wall s wall ($run_s s after compiling), $user s user"
}

# 2. Timed pairs, alternating.
for ((p = 1; p <= PAIRS; p++)); do
    for seed in $KHEPERAX_SEEDS; do
        kheperax "$seed" "e${EVALUATIONS}p$p"
        ours "$CONFIG" kheperax-exact 1 "e${EVALUATIONS}p$p"
    done
done

# 3. Our curves, several seeds, both contacts.
if [[ "$OURS_SEEDS" -gt 0 ]]; then
    ours "$CONFIG" kheperax-exact "$OURS_SEEDS" "e${EVALUATIONS}seeds"
    ours "$SLIDING" sliding "$OURS_SEEDS" "e${EVALUATIONS}seeds"
fi

# 4. The table.
python3 "$ROOT/scripts/kheperax/compare_table.py" "$OUT" | tee "$OUT/table.md"
