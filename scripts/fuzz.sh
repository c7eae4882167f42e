#!/usr/bin/env bash
# libFuzzer runs of rvinav's file readers (issue 23; docs/RELIABILITY.md "Fuzzing and sanitizers").
# Usage: scripts/fuzz.sh [target|all] [seconds per target]   (default: all, 60)
#        scripts/fuzz.sh --list
# Builds build-fuzz/ with clang (libraries: -fsanitize=fuzzer-no-link,address,undefined; harnesses:
# -fsanitize=fuzzer,address,undefined; no LibTorch, no tests), seeds build-fuzz/corpus/<target>/ from real
# files (the shared VLN-CE split under $RVINAV_SHARED, default ../shared; two generated houses with their
# navmesh and navigation graph), and runs each harness for the given seconds, one after another on one
# core. A finding leaves its input in build-fuzz/artifacts/<target>/ and makes the script exit 1.
# Environment: JOBS (build jobs, default 1), NICE (default 19), FUZZ_ARGS (extra libFuzzer flags).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)

TARGETS=(vln_episodes vln_episodes_gz ground_truth objectnav_episodes scene_json glb navmesh navgraph
         external_labels config parse trajectory_record scan_glb hm3d_semantic_txt habitat_navmesh mp3d_house
         semantic_ply)

if [ "${1:-}" = "--list" ]; then
  printf '%s\n' "${TARGETS[@]}"
  exit 0
fi
target=${1:-all}
seconds=${2:-60}
if [ "$target" = all ]; then
  run=("${TARGETS[@]}")
else
  found=0
  for t in "${TARGETS[@]}"; do [ "$t" = "$target" ] && found=1; done
  [ "$found" = 1 ] || { echo "fuzz.sh: unknown target '$target' (scripts/fuzz.sh --list)" >&2; exit 2; }
  run=("$target")
fi

jobs=${JOBS:-1}
nice_level=${NICE:-19}
shared=${RVINAV_SHARED:-$root/../shared}
vlnce=$shared/data/vlnce
build=$root/build-fuzz

# UBSan aborts at the first report (-fno-sanitize-recover) so that libFuzzer records it as a crash.
san="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
nice -n "$nice_level" cmake -S . -B "$build" -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_BUILD_TYPE=Debug -DRVINAV_WITH_TORCH=OFF -DRVINAV_BUILD_TESTS=OFF -DRVINAV_BUILD_FUZZ=ON \
  "-DCMAKE_CXX_FLAGS=-O1 -g $san -fsanitize=fuzzer-no-link" "-DCMAKE_C_FLAGS=-O1 -g $san -fsanitize=fuzzer-no-link" \
  "-DCMAKE_EXE_LINKER_FLAGS=$san" >/dev/null
# The CLI (same flags) generates the seed houses.
nice -n "$nice_level" cmake --build "$build" -j"$jobs" --target rvinav $(printf '%s_fuzz ' "${run[@]}")

# ---- seed corpora (made once; libFuzzer adds what it finds to them) ----
houses=$build/houses
if [ ! -f "$houses/.done" ]; then
  rm -rf "$houses"
  "$build/rvinav" scenes generate --out "$houses" --count 2 --seed 0 >/dev/null
  "$build/rvinav" scenes graph "$houses" >/dev/null  # builds each navmesh on first load, then the graph
  touch "$houses/.done"
fi
house=$(find "$houses" -name '*.glb' | sort | head -1)
export RVINAV_FUZZ_HOUSE=$house

corpus=$build/corpus
seed_dir() { [ -d "$corpus/$1" ] && [ -n "$(ls -A "$corpus/$1")" ] && return 1; mkdir -p "$corpus/$1"; }
seed_python() {
  # $1 = target, then python code run with `out` (the corpus folder) and `vlnce` defined.
  python3 - "$corpus/$1" "$vlnce" <<EOF
import gzip, json, os, sys
out, vlnce = sys.argv[1], sys.argv[2]
def put(name, data):
    open(os.path.join(out, name), "wb").write(data if isinstance(data, bytes) else data.encode())
$2
EOF
}
for t in "${run[@]}"; do
  seed_dir "$t" || continue
  case $t in
    vln_episodes|vln_episodes_gz|external_labels|parse)
      [ -f "$vlnce/val_unseen.json.gz" ] || { echo "fuzz.sh: $vlnce/val_unseen.json.gz missing (set RVINAV_SHARED)" >&2; exit 2; }
      seed_python "$t" "
t = '$t'
d = json.load(gzip.open(os.path.join(vlnce, 'val_unseen.json.gz')))
eps = d['episodes']
vocab = d['instruction_vocab']
small_vocab = {k: v for k, v in vocab.items() if not isinstance(v, (list, dict))}
for i in range(8):
    chunk = eps[i * 3:i * 3 + 1 + i % 3]
    if t == 'vln_episodes':
        put('real_%d.json' % i, json.dumps({'episodes': chunk, 'instruction_vocab': small_vocab}))
    elif t == 'vln_episodes_gz':
        put('real_%d.json.gz' % i, gzip.compress(json.dumps({'episodes': chunk}).encode(), mtime=0))
    elif t == 'external_labels':
        names = ['landmark', 'scene', 'action', 'orientation', 'other', 'l', 's', 'a', 'o', 'x']
        lab = {}
        for e in chunk:
            n = sum(1 for x in e['instruction']['instruction_tokens'] if x != 0)
            lab[str(e['episode_id'])] = [names[k % 5] for k in range(n)] if i % 2 else ' '.join(names[5 + k % 5] for k in range(n))
        put('real_%d.json' % i, json.dumps(lab))
    else:
        for e in chunk:
            put('real_%s.txt' % e['episode_id'], e['instruction']['instruction_text'][:200])
if t == 'vln_episodes':
    put('real_vocab.json', json.dumps({'episodes': eps[:2], 'instruction_vocab': vocab}))
" ;;
    ground_truth)
      seed_python "$t" "
g = json.load(gzip.open(os.path.join(vlnce, 'val_unseen_gt.json.gz')))
keys = sorted(g, key=int)[:12]
for i in range(6):
    put('real_%d.json' % i, json.dumps({k: g[k] for k in keys[i * 2:i * 2 + 1 + i % 2]}))
" ;;
    objectnav_episodes)
      # The generator needs three houses (train / val_unseen / test): a third one, for this seed only.
      tmp=$build/objectnav_seed
      rm -rf "$tmp"
      "$build/rvinav" scenes generate --out "$tmp/houses" --count 3 --seed 0 >/dev/null
      "$build/rvinav" episodes generate --task objectnav --scenes "$tmp/houses" --out "$tmp/episodes" --per-scene 2 >/dev/null
      find "$tmp/episodes" -name '*.json.gz' ! -name '*_gt*' | while read -r f; do
        gunzip -c "$f" >"$corpus/$t/$(basename "$f" .gz)"
      done ;;
    scene_json) find "$houses" -name '*.scene.json' -exec cp {} "$corpus/$t/" \; ;;
    glb) find "$houses" -name '*.glb' -exec cp {} "$corpus/$t/" \; ;;
    navmesh) find "$houses" -name '*.navmesh' -exec cp {} "$corpus/$t/" \; ;;
    scan_glb)
      "$build/rvinav" scenes export --scenes "$houses" --out "$build/scans" >/dev/null
      find "$build/scans" -name '*.glb' -exec cp {} "$corpus/$t/" \; ;;
    mp3d_house|semantic_ply)
      # The exporter's MP3D files for the seed houses (one .house and one _semantic.ply each).
      [ -d "$build/scans_mp3d" ] || "$build/rvinav" scenes export --semantics mp3d --scenes "$houses" --out "$build/scans_mp3d" >/dev/null
      pattern='*_semantic.ply'
      [ "$t" = mp3d_house ] && pattern='*.house'
      find "$build/scans_mp3d" -name "$pattern" -exec cp {} "$corpus/$t/" \;
      # A small PLY too (the exporter's are ~0.3 MiB): MP3D's header, a quad as a 4-vertex face, one void face.
      [ "$t" = semantic_ply ] && seed_python "$t" "
import struct
h = 'ply\\nformat binary_little_endian 1.0\\nelement vertex 4\\nproperty float x\\nproperty float y\\nproperty float z\\n'
h += 'property uchar red\\nproperty uchar green\\nproperty uchar blue\\nelement face 2\\n'
h += 'property list uchar int vertex_indices\\nproperty int object_id\\nproperty int category_id\\nend_header\\n'
b = b''.join(struct.pack('<3f3B', x, y, 0.0, 1, 2, 3) for x, y in [(0, 0), (1, 0), (1, 1), (0, 1)])
b += struct.pack('<B4iii', 4, 0, 1, 2, 3, 0, 5) + struct.pack('<B3iii', 3, 0, 1, 2, -1, 0)
put('quad.ply', h.encode() + b)
" ;;
    hm3d_semantic_txt)
      seed_python "$t" "
put('objects.txt', 'HM3D Semantic Annotations\\n1,FFFFFF,\"wall\",0\\n2,FF8040,\"couch\",0\\n7,0A0B0C,\"kitchen cabinet, upper\",3\\n')
" ;;
    habitat_navmesh)
      # rvinav's navmesh files hold one Detour tile: wrapped in habitat's 'MSET' header (nav_mesh.h).
      find "$houses" -name '*.navmesh' | while read -r f; do
        python3 - "$f" "$corpus/$t/$(basename "$f")" <<'EOF2'
import struct, sys
b = open(sys.argv[1], 'rb').read()
hlen = struct.unpack_from('<Q', b, 8)[0]
tlen = struct.unpack_from('<Q', b, 16 + hlen)[0]
tile = b[24 + hlen:24 + hlen + tlen]
head = struct.pack('<III5fII', 0x4D534554, 1, 1, 0, 0, 0, 100, 100, 1, 1024) + struct.pack('<Ii', 1, len(tile))
open(sys.argv[2], 'wb').write(head + tile)
EOF2
      done ;;
    navgraph) find "$houses" -name '*.navgraph.json' -exec cp {} "$corpus/$t/" \; ;;
    config) cp fuzz/seeds/config/* "$corpus/$t/" ;;
    trajectory_record) cp fuzz/seeds/trajectory_record/* "$corpus/$t/" ;;
  esac
done

# ---- runs ----
mkdir -p "$build/logs"
status=0
printf '%-20s %8s %10s %8s %7s %s\n' target seconds execs exec/s corpus result
for t in "${run[@]}"; do
  art=$build/artifacts/$t
  mkdir -p "$art"
  log=$build/logs/$t.log
  # Inputs up to 1 MiB (the seed houses' .glb files are ~0.3 MiB); 10 s per input is a hang.
  rc=0
  nice -n "$nice_level" "$build/fuzz/${t}_fuzz" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=4096 \
    -max_len=1048576 -print_final_stats=1 -artifact_prefix="$art/" ${FUZZ_ARGS:-} "$corpus/$t" >"$log" 2>&1 || rc=$?
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
  rate=$(grep -o 'stat::average_exec_per_sec: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
  size=$(ls "$corpus/$t" | wc -l)
  if [ "$rc" = 0 ]; then result=ok; else result="FINDING (rc $rc): $(ls "$art" | head -3 | tr '\n' ' ')see $log"; status=1; fi
  printf '%-20s %8s %10s %8s %7s %s\n' "$t" "$seconds" "$execs" "$rate" "$size" "$result"
done
exit $status
