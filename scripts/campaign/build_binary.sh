#!/usr/bin/env bash
# Builds a campaign's frozen binary: the rvinav CLI at COMMIT, with an optional patch applied, in a detached
# worktree beside the repository (OUT_DIR/src-<commit>), copied to OUT_DIR/rvinav-<commit>[-<patch name>].
# The v3 campaign's rows ran on 4320b3d; on a machine with AVX-512 it continues with
# scripts/campaign/4320b3d-avx2.patch (Embree held to AVX2, docs/RESULTS.md) and run_v3_avx2.sh's pins.
# Usage: scripts/campaign/build_binary.sh COMMIT [PATCH] [OUT_DIR (default /work/campaign)]
set -euo pipefail
cd "$(dirname "$0")/../.."
commit="$1"
patch="${2:-}"
out="${3:-/work/campaign}"
src="$out/src-$commit"
mkdir -p "$out"
[ -d "$src" ] || git worktree add -f --detach "$src" "$commit"
name="rvinav-$commit"
if [ -n "$patch" ]; then
  patch="$(realpath "$patch")"
  (cd "$src" && { git apply --check "$patch" 2>/dev/null && git apply "$patch"; } || git apply --reverse --check "$patch")
  name="$name-$(basename "$patch" .patch | sed "s/^$commit-//")"
fi
cmake -S "$src" -B "$src/build" -DCMAKE_BUILD_TYPE=Release > /dev/null
nice make -C "$src/build" -j2 rvinav
cp "$src/build/rvinav" "$out/$name"
echo "built $out/$name"
