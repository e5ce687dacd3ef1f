#!/usr/bin/env bash
# Evolution throughput while watching: alternates the GUI (under Xvfb with Mesa's lavapipe) and headless mode on the same experiment and prints each one's episodes/s, the machine's load before each run, and the GUI's frames/s.
#
# Usage: scripts/gui_throughput.sh [pairs] [extra rf-homing arguments…]
# Environment: BIN (default $CARGO_TARGET_DIR/release/rf-homing, else target/release/rf-homing),
# GENERATIONS (default 100), HEADLESS_NICE (run headless mode at this nice value, e.g. 10, the
# GUI's evolution's own: on a machine others load, a nice-10 GUI evolution against a nice-0
# headless one measures the priority, not the window), BASELINE (another build's binary: its
# GUI runs in each round too, after headless mode, for a before/after under the same load).
set -euo pipefail
pairs=${1:-3}
shift || true
bin=${BIN:-${CARGO_TARGET_DIR:-target}/release/rf-homing}
args=(--runs 2 --generations "${GENERATIONS:-100}" --seed 11 "$@")
export VK_ICD_FILENAMES=${VK_ICD_FILENAMES:-/usr/share/vulkan/icd.d/lvp_icd.x86_64.json}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

load() { cut -d' ' -f1 /proc/loadavg; }

gui_run() {
    local gui_bin=${2:-$bin}
    local home="$work/home-$1-${3:-}" log="$work/gui-$1-${3:-}.log" display=:$((90 + $1))
    mkdir -p "$home"
    Xvfb "$display" -screen 0 1280x800x24 -nolisten tcp >/dev/null 2>&1 &
    local xvfb=$!
    sleep 1
    HOME="$home" XDG_RUNTIME_DIR="$home" DISPLAY="$display" "$gui_bin" --run "${args[@]}" 2>"$log" >/dev/null &
    local app=$!
    until grep -q '^evolution finished' "$log" 2>/dev/null; do
        if ! kill -0 "$app" 2>/dev/null; then
            echo "the GUI ended early:" >&2
            cat "$log" >&2
            break
        fi
        sleep 0.2
    done
    kill "$app" 2>/dev/null || true
    wait "$app" 2>/dev/null || true
    kill "$xvfb" 2>/dev/null || true
    wait "$xvfb" 2>/dev/null || true
    grep '^evolution finished' "$log" | sed -E 's/.*\(([0-9]+) episodes\/s\), ([0-9]+) frames drawn meanwhile \(([0-9.]+) frames\/s\).*/\1 \3/'
}

# Episodes per second of the runs themselves, from summary.json (the same span as the GUI's
# line; the time headless mode prints also covers writing the results and figures).
headless_run() {
    nice -n "${HEADLESS_NICE:-0}" "$bin" --headless --quiet "${args[@]}" --out "$work/out-$1" \
        >/dev/null 2>&1
    python3 -c 'import json, sys; s = json.load(open(sys.argv[1])); print(round(s["episodes"] / s["wall_time_secs"]))' \
        "$work/out-$1/summary.json"
}

echo "pair gui_episodes_per_s gui_frames_per_s load_before_gui headless_episodes_per_s load_before_headless ratio${BASELINE:+ baseline_episodes_per_s baseline_frames_per_s load_before_baseline baseline_ratio}"
for k in $(seq "$pairs"); do
    lg=$(load)
    read -r gui fps < <(gui_run "$k")
    lh=$(load)
    headless=$(headless_run "$k")
    ratio=$(awk -v g="$gui" -v h="$headless" 'BEGIN { printf "%.3f", g / h }')
    line="$k $gui $fps $lg $headless $lh $ratio"
    if [ -n "${BASELINE:-}" ]; then
        lb=$(load)
        read -r base bfps < <(gui_run "$k" "$BASELINE" baseline)
        bratio=$(awk -v g="$base" -v h="$headless" 'BEGIN { printf "%.3f", g / h }')
        line="$line $base $bfps $lb $bratio"
    fi
    echo "$line"
done
