#!/usr/bin/env bash
# Protocol v3's campaign (issue 22), in the issue's order: full, CMA+PM and history seed by seed, then the
# ablation (Table 3), then the rest — every other row of Table 1, Table 4, Table 5, the sensitivity figure
# and ObjectNav's Table 2 (each experiment seed-major), all by one frozen binary; last span_vln (all + L_Span), which needs a binary at or after the
# commit that added L_Span and therefore has its own. Resumable: finished (run, seed) records are kept and
# training resumes from checkpoints, so rerun it after an interruption. Rows that equal another
# experiment's row (same protocol, options and seed: ablation `all`, priority `scene`, decoupling `gold`,
# sensitivity `grid6` / `k20`, span_vln `all` = baselines_vln `full`) reuse its record instead of training
# again.
# Usage: scripts/campaign_v3.sh [RVINAV_BINARY [SPAN_BINARY]]   (default build/rvinav for both)
set -euo pipefail
cd "$(dirname "$0")/.."
bin="${1:-build/rvinav}"
span_bin="${2:-$bin}"
run() { nice -n 10 "$bin" --threads 2 experiment "$@"; }
for _ in 0 1 2; do
  for row in full cma_pm history; do run baselines_vln --only "$row" --max-runs 1; done
done
run ablation_vln
run baselines_vln
run priority_vln
run decoupling_vln
run sensitivity_vln
# ObjectNav's episodes, as every earlier ObjectNav record was measured on (docs/RESULTS.md "Experiments").
[ -f data/datasets/objectnav_synth/val_unseen/val_unseen.json.gz ] ||
  nice -n 10 "$bin" --threads 2 episodes generate --task objectnav --scenes data/scene_datasets/synth \
    --out data/datasets/objectnav_synth --per-scene 90 --seed 0 --phrase-bank 1
run baselines_objectnav
nice -n 10 "$span_bin" --threads 2 experiment span_vln
