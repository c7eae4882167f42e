#!/usr/bin/env bash
# The v3 campaign on a machine with AVX-512, pinned to the AVX2 kernels of the machines its first rows ran
# on (docs/RESULTS.md "From session 19"): Embree by the binary (4320b3d + 4320b3d-avx2.patch, built by
# build_binary.sh), LibTorch's ATen, oneDNN and OpenBLAS by their environment variables.
# Usage: scripts/campaign/run_v3_avx2.sh [OUT_DIR (default /work/campaign)]
set -euo pipefail
out="${1:-/work/campaign}"
export ATEN_CPU_CAPABILITY=avx2 ONEDNN_MAX_CPU_ISA=AVX2 DNNL_MAX_CPU_ISA=AVX2 OPENBLAS_CORETYPE=Haswell
cd "$(dirname "$0")/../.."
exec scripts/campaign_v3.sh "$out/rvinav-4320b3d-avx2" "$out/rvinav-b24c45f"
