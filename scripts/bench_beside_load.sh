#!/usr/bin/env bash
# Issue 23 item 14: evaluation throughput idle and beside one competing single-threaded process
# (`yes > /dev/null`), with rvinav's default OpenMP wait policy (PASSIVE, set by a re-exec) and with
# libgomp's own (RVINAV_WAIT_POLICY_SET=1 turns the re-exec off), alternating. Run it on an otherwise idle
# machine and write the load it prints down with the figures (docs/BENCHMARKS.md).
# Usage: scripts/bench_beside_load.sh CHECKPOINT [EPISODES=60] [SITTINGS=2]
set -euo pipefail
cd "$(dirname "$0")/.."
ck=${1:?usage: scripts/bench_beside_load.sh CHECKPOINT [EPISODES] [SITTINGS]}
episodes=${2:-60}
sittings=${3:-2}
bin=build/rvinav
echo "=== start $(date -u) commit $(git rev-parse --short HEAD) load $(cut -d' ' -f1-3 /proc/loadavg)"
ev() {
  local label=$1; shift
  printf '%-28s load %s: ' "$label" "$(cut -d' ' -f1 /proc/loadavg)"
  env "$@" "$bin" --threads 2 eval --data data --agent "ckpt:$ck" --split val_unseen --episodes "$episodes" \
    --run bench_beside_load 2>&1 | grep -E "episodes in" || { echo "eval failed"; return 1; }
}
yes_pid=""
trap '[ -n "$yes_pid" ] && kill "$yes_pid" 2>/dev/null; rm -rf data/results/bench_beside_load' EXIT
for s in $(seq "$sittings"); do
  ev "passive idle $s"
  ev "libgomp-default idle $s" RVINAV_WAIT_POLICY_SET=1
  yes > /dev/null & yes_pid=$!
  sleep 2
  ev "passive beside-yes $s"
  ev "libgomp-default beside-yes $s" RVINAV_WAIT_POLICY_SET=1
  kill "$yes_pid"; wait "$yes_pid" 2>/dev/null || true; yes_pid=""
  sleep 3
done
echo "=== end $(date -u) load $(cut -d' ' -f1-3 /proc/loadavg)"
