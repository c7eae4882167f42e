#!/usr/bin/env bash
# Protocol v3's campaign (issue 22) in the order the issue asks for: full, CMA+PM and history seed by seed,
# then the ablation (Table 3), then every other row of Table 1, Table 4, Table 5, the sensitivity figure and
# ObjectNav's Table 2 (each experiment seed-major). Resumable: finished (run, seed) records are kept and
# training resumes from checkpoints, so rerun it after an interruption. Rows that equal another
# experiment's row (same protocol, options and seed: ablation `all`, priority `scene`, decoupling `gold`,
# sensitivity `grid6` / `k20` = baselines_vln `full`) reuse its record instead of training again.
# Usage: scripts/campaign_v3.sh [RVINAV_BINARY]   (default build/rvinav; the campaign freezes one binary)
set -euo pipefail
cd "$(dirname "$0")/.."
bin="${1:-build/rvinav}"
run() { nice -n 10 "$bin" --threads 2 experiment "$@"; }
for _ in 0 1 2; do
  for row in full cma_pm history; do run baselines_vln --only "$row" --max-runs 1; done
done
run ablation_vln
run baselines_vln
run priority_vln
run decoupling_vln
run sensitivity_vln
run baselines_objectnav
