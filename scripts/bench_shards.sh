#!/usr/bin/env bash
# Issue 15's figures: the paper's protocol as 1, 2, 5 and 10 shards on this machine (each
# shard's wall time and the whole's, shards run one after another with every core), and merge
# time against shards and runs. Usage: scripts/bench_shards.sh [BINARY] [OUT_ROOT]
# Prints tab-separated rows; BENCHMARKS.md holds the figures and the cluster extrapolation.
set -euo pipefail
bin=${1:-target/release/rf-homing}
root=${2:-/var/tmp/rf-homing-bench-shards}
rm -rf "$root" && mkdir -p "$root"
secs() { local t0 t1; t0=$(date +%s.%N); "$@" > /dev/null; t1=$(date +%s.%N); echo "$t1 - $t0" | bc; }

echo -e "experiment\tshards\tshard wall s (each)\tshards total s\tmerge s"
protocol() { # NAME CONFIG_ARGS... : 1, 2, 5, 10 shards of it
  local name=$1; shift
  for n in 1 2 5 10; do
    local each=() total=0
    for ((i = 0; i < n; i++)); do
      t=$(secs "$bin" --headless --quiet "$@" --shard "$i/$n" --out "$root/$name-$n/shard-$i")
      each+=("$t"); total=$(echo "$total + $t" | bc)
    done
    m=$(secs "$bin" merge --out "$root/$name-$n/merged" "$root/$name-$n"/shard-*)
    echo -e "$name\t$n\t${each[*]}\t$total\t$m"
  done
}
protocol paper
# Merge alone against runs: the tiny experiment with 10 and 100 runs in 10 shards.
for runs in 10 100; do
  for ((i = 0; i < 10; i++)); do
    "$bin" --headless --quiet --config tests/data/tiny.toml --runs "$runs" --shard "$i/10" \
      --out "$root/tiny-$runs/shard-$i" > /dev/null
  done
  m=$(secs "$bin" merge --out "$root/tiny-$runs/merged" "$root/tiny-$runs"/shard-*)
  echo -e "tiny, $runs runs\t10\t-\t-\t$m"
done
# The merged paper protocol is the whole one (wall times aside).
strip() { python3 -c "import json,sys; s=json.load(open(sys.argv[1])); s.pop('wall_time_secs',None); [r.pop('wall_time_secs',None) for r in s.get('runs',[])]; print(json.dumps(s,sort_keys=True))" "$1"; }
if [ "$(strip "$root/paper-1/merged/summary.json")" == "$(strip "$root/paper-10/merged/summary.json")" ]; then
  echo "paper: 10 shards merged == 1 shard merged (summary.json without wall times)"
else
  echo "paper: 10 shards merged DIFFER from 1 shard" && exit 1
fi
