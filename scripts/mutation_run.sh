#!/usr/bin/env bash
# Mutation run over rvinav's data files (issue 23): a tiny data root made with the built binary, then
# mutated episodes (.json.gz and .json), _gt files, scene sidecars, .glb, .navmesh, .navgraph.json and
# ObjectNav episodes, each read by the command that uses it (scripts/mutation_cases.py). Every non-zero
# exit must be status 2 with one `error:` line naming the mutated file, and nothing half written.
# Usage: scripts/mutation_run.sh [--bin build/rvinav] [--out build/mutation_run] [--seed 0] [--cases 260] [--keep]
# Exit 1 when there are findings; the table is in <out>/summary.md and <out>/summary.json.
set -euo pipefail
cd "$(dirname "$0")/.."

bin=build/rvinav
out=build/mutation_run
seed=0
cases=260
keep=()
while [ $# -gt 0 ]; do
  case "$1" in
    --bin) bin="$2"; shift ;;
    --out) out="$2"; shift ;;
    --seed) seed="$2"; shift ;;
    --cases) cases="$2"; shift ;;
    --keep) keep=(--keep) ;;
    *) echo "mutation_run.sh: unknown option $1" >&2; exit 2 ;;
  esac
  shift
done
[ -x "$bin" ] || { echo "mutation_run.sh: $bin not found (build the rvinav target first)" >&2; exit 2; }

# The clean data root: three houses, VLN and ObjectNav episodes on them, and a plain-.json copy of val_unseen.
base="$out/base"
rm -rf "$base"
mkdir -p "$base"
r() { "$bin" --threads 1 --log-level warn "$@" > "$out/base.log" 2>&1 || { cat "$out/base.log" >&2; exit 2; }; }
r scenes generate --out "$base/d/scene_datasets/synth" --count 3 --seed 0
r --set episodes.min_geodesic=3 --set episodes.max_geodesic=6 episodes generate --scenes "$base/d/scene_datasets/synth" \
  --out "$base/d/datasets/r2r_synth" --per-scene 2 --seed 0
r episodes generate --task objectnav --scenes "$base/d/scene_datasets/synth" --out "$base/d/datasets/objectnav_synth" \
  --per-scene 2 --seed 0
mkdir -p "$base/d/datasets/r2r_plain"
gunzip -c "$base/d/datasets/r2r_synth/val_unseen/val_unseen.json.gz" > "$base/d/datasets/r2r_plain/val_unseen.json"
gunzip -c "$base/d/datasets/r2r_synth/val_unseen/val_unseen_gt.json.gz" > "$base/d/datasets/r2r_plain/val_unseen_gt.json"
# Every command must pass on the clean root before its mutations mean anything.
r eval --agent forward --action-space low_level --data "$base/d" --split val_unseen --run clean
r eval --task objectnav --agent forward --action-space low_level --data "$base/d" --split val_unseen --run clean_on
rm -rf "$base/d/results"

python3 scripts/mutation_cases.py --bin "$bin" --base "$base" --out "$out" --seed "$seed" --cases "$cases" "${keep[@]}"
