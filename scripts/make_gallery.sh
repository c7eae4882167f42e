#!/usr/bin/env bash
# Regenerates docs/gallery/: floor plans, panoramas and egocentric maps of generated houses and one episode
# figure, all made by the rvinav binary from seed 0.
# Usage: scripts/make_gallery.sh [build/rvinav]
set -euo pipefail
cd "$(dirname "$0")/.."
bin="${1:-build/rvinav}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
out=docs/gallery
rm -rf "$out" && mkdir -p "$out"

"$bin" scenes generate --out "$work/scene_datasets/synth" --count 4 --seed 0 >/dev/null
for i in 0 1 2 3; do
  id=$(printf "synth_%06d" "$i")
  "$bin" show --plan "$work/scene_datasets/synth/$id/$id.glb" --out "$out/${id}_plan.png" >/dev/null
done
# Panoramas from the middle of a room of houses 0 and 1 (pose: planar x, y in metres, heading in degrees).
poses_in_room() {  # candidate poses on a grid over the first room of the given type, centre first
  python3 - "$1" "$2" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
rooms = [r for r in d["rooms"] if r["type"] == sys.argv[2]] or d["rooms"]
xs = [p[0] for p in rooms[0]["polygon"]]; ys = [p[1] for p in rooms[0]["polygon"]]
cx, cy = (min(xs) + max(xs)) / 2, (min(ys) + max(ys)) / 2
cands = sorted(((cx + dx * 0.5, cy + dy * 0.5) for dx in range(-4, 5) for dy in range(-4, 5)),
               key=lambda p: (p[0] - cx) ** 2 + (p[1] - cy) ** 2)
for x, y in cands: print(f"{x:.2f},{y:.2f},90")
PY
}
for spec in "0:living room" "1:kitchen" "2:bedroom"; do
  i="${spec%%:*}"; room="${spec#*:}"
  id=$(printf "synth_%06d" "$i")
  glb="$work/scene_datasets/synth/$id/$id.glb"
  # The first candidate pose that stands on the floor (a room's centre may be under a table).
  for pose in $(poses_in_room "$work/scene_datasets/synth/$id/$id.scene.json" "$room"); do
    "$bin" render --scene "$glb" --pose "$pose" --out "$work/r_$i" --size 128 --map >/dev/null 2>&1 && break
  done
  tag="${id}_${room// /_}"
  cp "$work/r_$i/pano_rgb.png" "$out/${tag}_pano_rgb.png"
  cp "$work/r_$i/pano_semantic.png" "$out/${tag}_pano_semantic.png"
  cp "$work/r_$i/pano_depth.png" "$out/${tag}_pano_depth.png"
  cp "$work/r_$i/map.png" "$out/${tag}_ego_map.png"
done
# One episode with the expert's path.
"$bin" episodes generate --scenes "$work/scene_datasets/synth" --out "$work/datasets/r2r_synth" --per-scene 4 >/dev/null
"$bin" eval --agent expert --action-space low_level --data "$work" --dataset "$work/datasets/r2r_synth" --split val_unseen >/dev/null
"$bin" show --episodes "$work/datasets/r2r_synth/val_unseen/val_unseen.json.gz" --id 1 --data "$work" \
  --predictions "$work/results/expert/predictions_val_unseen.json" --out "$out/episode_val_unseen_1.png" >/dev/null
ls "$out"
