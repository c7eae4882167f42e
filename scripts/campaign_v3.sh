#!/usr/bin/env bash
# Protocol v3's campaign (issue 22) in the order the issue asks for: full, CMA+PM and history seed by seed,
# then every other row of each table (seed-major). Resumable: finished (run, seed) records are kept and
# training resumes from checkpoints, so rerun it after an interruption.
# Usage: scripts/campaign_v3.sh [RVINAV_BINARY]   (default build/rvinav; the campaign freezes one binary)
set -euo pipefail
cd "$(dirname "$0")/.."
bin="${1:-build/rvinav}"
run() { nice -n 10 "$bin" --threads 2 experiment "$@"; }
for _ in 0 1 2; do
  for row in full cma_pm history; do run baselines_vln --only "$row" --max-runs 1; done
done
run baselines_vln
