#!/usr/bin/env bash
# libFuzzer runs of rvinav's file readers (issue 23; docs/RELIABILITY.md "Fuzzing and sanitizers").
# Usage: scripts/fuzz.sh [target|all] [seconds per target]   (default: all, 60)
#        scripts/fuzz.sh --list
#        scripts/fuzz.sh --build-only        build every harness and write the seeds (scripts/setup.sh runs it)
#        scripts/fuzz.sh --ci TARGET         the suite's short run (ctest -L fuzz): a fixed number of inputs,
#                                            -seed=1, on the seeds only; fails when build-fuzz/ is missing
# Builds build-fuzz/ with clang (libraries: -fsanitize=fuzzer-no-link,address,undefined; harnesses:
# -fsanitize=fuzzer,address,undefined; no LibTorch except in the `checkpoint` and `encoders` harnesses, no
# tests), writes build-fuzz/seeds/<target>/ once from real files (the shared VLN-CE split under
# $RVINAV_SHARED, default ../shared; two generated houses with their navmesh and navigation graph; a tiny
# checkpoint and tiny encoders written by rvinav's own writers; for `http_request`, the requests the viewer's
# page makes of the small run in build-fuzz/serve_data/ and traversal attempts), copies them into build-fuzz/corpus/<target>/
# when that is empty, and runs each harness for the given seconds, one after another on one core. A finding
# leaves its input in build-fuzz/artifacts/<target>/ and makes the script exit 1.
# Environment: JOBS (build jobs, default 1), NICE (default 19), FUZZ_ARGS (extra libFuzzer flags).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)

TARGETS=(vln_episodes vln_episodes_gz ground_truth objectnav_episodes scene_json glb navmesh navgraph
         external_labels config parse trajectory_record scan_glb hm3d_semantic_txt habitat_navmesh mp3d_house
         semantic_ply checkpoint encoders http_request)
# The harnesses that link LibTorch; torch_seeds (fuzz/torch_seeds.cpp) writes their seeds.
TORCH_TARGETS=(checkpoint encoders)

build=$root/build-fuzz
# Inputs up to 1 MiB (the seed houses' .glb files are ~0.3 MiB), 2 MiB for checkpoints (the seed with AdamW's
# state is 1.4 MiB; libFuzzer would cut it); 10 s per input is a hang.
limits() {
  local max_len=1048576
  [ "$1" = checkpoint ] && max_len=2097152
  echo "-timeout=10 -rss_limit_mb=4096 -max_len=$max_len"
}

# Inputs per harness in the suite's run (--ci): a fixed count, so that a run is reproducible with -seed=1,
# sized so that each harness takes a few seconds on the shared 2-core machine (docs/RELIABILITY.md). The
# count includes the seeds, which libFuzzer runs first.
ci_runs() {
  case $1 in
    trajectory_record) echo 20000 ;;                                      # ~20,000 inputs/s
    glb|scan_glb|objectnav_episodes|semantic_ply|checkpoint|encoders) echo 200 ;;  # 20-70 inputs/s
    *) echo 2000 ;;                                          # 150-700 inputs/s (http_request ~3,000)
  esac
}

mode=run
case "${1:-}" in
  --list) printf '%s\n' "${TARGETS[@]}"; exit 0 ;;
  --build-only) mode=build; shift ;;
  --ci) mode=ci; shift ;;
esac

if [ "$mode" = ci ]; then
  t=${1:-}
  found=0
  for x in "${TARGETS[@]}"; do [ "$x" = "$t" ] && found=1; done
  [ "$found" = 1 ] || { echo "fuzz.sh --ci: unknown target '$t' (scripts/fuzz.sh --list)" >&2; exit 2; }
  exe=$build/fuzz/${t}_fuzz
  seeds=$build/seeds/$t
  # Missing is a failure, not a skip: CI must build the harnesses (scripts/setup.sh does).
  if [ ! -x "$exe" ] || [ ! -d "$seeds" ] || [ -z "$(ls -A "$seeds" 2>/dev/null)" ]; then
    echo "fuzz.sh --ci: $exe or its seeds $seeds/ missing: run scripts/setup.sh (it runs scripts/fuzz.sh --build-only)" >&2
    exit 1
  fi
  house=$(find "$build/houses" -name '*.glb' 2>/dev/null | sort | head -1)
  export RVINAV_FUZZ_HOUSE=$house
  export RVINAV_FUZZ_SERVE_DATA=$build/serve_data
  if [ "$t" = http_request ] && [ ! -f "$build/serve_data/.done" ]; then
    echo "fuzz.sh --ci: $build/serve_data/ missing: run scripts/setup.sh (it runs scripts/fuzz.sh --build-only)" >&2
    exit 1
  fi
  art=$build/artifacts/ci/$t
  mkdir -p "$art" "$build/logs"
  log=$build/logs/ci_$t.log
  # New inputs go to a scratch corpus (the first folder), so the seeds stay as setup wrote them and every
  # run starts from the same corpus.
  scratch=$(mktemp -d)
  trap 'rm -rf "$scratch"' EXIT
  runs=$(ci_runs "$t")
  rc=0
  "$exe" -runs="$runs" -seed=1 $(limits "$t") -print_final_stats=1 -artifact_prefix="$art/" \
    "$scratch" "$seeds" >"$log" 2>&1 || rc=$?
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
  if [ "$rc" != 0 ]; then
    tail -n 60 "$log"
    echo "fuzz.sh --ci: $t: FINDING (libFuzzer exit $rc) after $execs inputs; input in $art/, log $log" >&2
    exit 1
  fi
  echo "fuzz.sh --ci: $t: $execs inputs (-runs=$runs -seed=1), no finding"
  exit 0
fi

if [ "$mode" = build ]; then
  run=("${TARGETS[@]}")
else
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
fi

jobs=${JOBS:-1}
nice_level=${NICE:-19}
shared=${RVINAV_SHARED:-$root/../shared}
vlnce=$shared/data/vlnce

# UBSan aborts at the first report (-fno-sanitize-recover) so that libFuzzer records it as a crash.
san="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
nice -n "$nice_level" cmake -S . -B "$build" -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_BUILD_TYPE=Debug -DRVINAV_WITH_TORCH=OFF -DRVINAV_BUILD_TESTS=OFF -DRVINAV_BUILD_FUZZ=ON \
  "-DCMAKE_CXX_FLAGS=-O1 -g $san -fsanitize=fuzzer-no-link" "-DCMAKE_C_FLAGS=-O1 -g $san -fsanitize=fuzzer-no-link" \
  "-DCMAKE_EXE_LINKER_FLAGS=$san" >/dev/null
# The CLI (same flags) generates the seed houses; torch_seeds the LibTorch harnesses' seeds.
extra=()
for t in "${run[@]}"; do
  for x in "${TORCH_TARGETS[@]}"; do [ "$t" = "$x" ] && extra=(torch_seeds); done
done
nice -n "$nice_level" cmake --build "$build" -j"$jobs" --target rvinav $(printf '%s_fuzz ' "${run[@]}") "${extra[@]}"

# ---- seeds (made once, kept as written: the suite's runs start from them) ----
houses=$build/houses
if [ ! -f "$houses/.done" ]; then
  rm -rf "$houses"
  "$build/rvinav" scenes generate --out "$houses" --count 2 --seed 0 >/dev/null
  "$build/rvinav" scenes graph "$houses" >/dev/null  # builds each navmesh on first load, then the graph
  touch "$houses/.done"
fi
house=$(find "$houses" -name '*.glb' | sort | head -1)
export RVINAV_FUZZ_HOUSE=$house

# The data folder `http_request` serves (fuzz/http_request_fuzz.cpp): a small run made the way the viewer's
# tests make theirs (tests/serve/viewer_fixture.cpp, without the LibTorch checkpoint's evaluation), plus what a
# hostile tree holds: files outside data/ holding the harness's marker, and links in data/ and reports/ to them.
serve=$build/serve_data
export RVINAV_FUZZ_SERVE_DATA=$serve
make_serve_data() {
  rm -rf "$serve"
  local d=$serve/data
  "$build/rvinav" scenes generate --out "$d/scene_datasets/synth" --count 3 --seed 0 >/dev/null
  "$build/rvinav" --set episodes.min_geodesic=4 --set episodes.max_geodesic=8 episodes generate \
    --scenes "$d/scene_datasets/synth" --out "$d/datasets/r2r_synth" --per-scene 4 >/dev/null
  # The video's captions go through cairo's fonts: fontconfig's process-lifetime cache is no rvinav leak.
  LSAN_OPTIONS=suppressions=$root/scripts/lsan.supp:print_suppressions=0 \
    "$build/rvinav" --set sim.num_views=4 eval --data "$d" --agent oracle-graph --split train --episodes 4 \
    --record-steps --video "$d/results/oracle-graph/videos" --video-ids 2 >/dev/null
  python3 - "$serve" <<'EOF2'
import json, os, shutil, sys
serve = sys.argv[1]
data, reports, outside = (os.path.join(serve, x) for x in ('data', 'reports', 'outside'))
def put(path, text):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    open(path, 'w').write(text)
def link(target, path):  # relative links, so that the folder reads the same wherever build-fuzz/ is
    os.makedirs(os.path.dirname(path), exist_ok=True)
    os.symlink(os.path.relpath(target, os.path.dirname(path)), path)
# The copy of the evaluation whose step records carry ego maps (train/trajectory_recording.h's shape).
ev = os.path.join(data, 'results', 'oracle-graph')
ego = os.path.join(data, 'results', 'ego-maps')
shutil.copytree(ev, ego, ignore=shutil.ignore_patterns('videos'))
steps = json.load(open(os.path.join(ego, 'steps_train.json')))
for records in steps.values():
    for k, s in enumerate(records):
        s['ego_map'] = {'size': 3, 'true': [(k + i) % 42 - 1 for i in range(9)], 'predicted': [i % 41 for i in range(9)]}
json.dump(steps, open(os.path.join(ego, 'steps_train.json'), 'w'))
# A training log in the trainer's format, a figure, a type the viewer does not serve, a report.
put(os.path.join(data, 'checkpoints', 'tiny', 'train_log.jsonl'), ''.join(
    json.dumps({'type': 'train', 'step': s, 'epoch': 0, 'stage': 1, 'lr': 0.0005, 'grad_norm': 1.5,
                'loss': {'total': 3.0 / s, 'action': 2.0 / s}}) + '\n' for s in range(1, 31)) +
    json.dumps({'type': 'val', 'step': 30, 'epoch': 0, 'stage': 1, 'split': 'val_unseen', 'episodes': 4,
                'metrics': {'success': 0.25, 'spl': 0.2}}) + '\n')
put(os.path.join(data, 'figures', 'plot.png'), '\x89PNG inside the data folder')
put(os.path.join(data, 'notes.sh'), '#!/bin/sh\n')
put(os.path.join(reports, 'ablation.md'), '# ablation\n\n| run | SR |\n|---|---|\n| full | 11.4 |\n')
# Outside data/: the marker of fuzz/http_request_fuzz.cpp (kOutside, kOutsideSuccess) in every shape a route reads.
marker = 'outside the data folder\nrvinav-fuzz-secret'
for name in ('secret.txt', 'secret.png', 'secret.md', 'secret.json'):
    put(os.path.join(outside, name), marker + '\n')
put(os.path.join(outside, 'train_log.jsonl'), json.dumps({'type': 'train', 'step': 1, 'epoch': 0, 'stage': 1, 'loss': {marker: 1.0}}) + '\n')
put(os.path.join(outside, 'stats_ckpt_0_train.json'), json.dumps({'num_episodes': 4, 'success': 0.918273645, 'spl': 0.5}))
put(os.path.join(outside, 'steps_train.json'), json.dumps({'x': [marker]}))
# Links out: a file, a folder, a training log, a report, and an evaluation whose aggregate and steps are links.
link(os.path.join(outside, 'secret.png'), os.path.join(data, 'figures', 'link_out.png'))
link(outside, os.path.join(data, 'sibling'))
link(outside, os.path.join(data, 'checkpoints', 'linked'))
link(os.path.join(outside, 'train_log.jsonl'), os.path.join(data, 'checkpoints', 'link_log', 'train_log.jsonl'))
link(os.path.join(outside, 'secret.md'), os.path.join(reports, 'link_out.md'))
linked = os.path.join(data, 'results', 'linked-stats')
os.makedirs(linked)
shutil.copy(os.path.join(ev, 'stats_ep_ckpt_0_train.json'), linked)
shutil.copy(os.path.join(ev, 'config_eval_train.json'), linked)
shutil.copy(os.path.join(ev, 'predictions_train.json'), linked)
link(os.path.join(outside, 'stats_ckpt_0_train.json'), os.path.join(linked, 'stats_ckpt_0_train.json'))
link(os.path.join(outside, 'steps_train.json'), os.path.join(linked, 'steps_train.json'))
EOF2
  touch "$serve/.done"
}
for t in "${run[@]}"; do
  [ "$t" = http_request ] && [ ! -f "$serve/.done" ] && make_serve_data
done

corpus=$build/seeds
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
      done
      # Several tiles (RecastDemo's tiled meshes; load_habitat lays them out on the file's params): two
      # houses' tiles in grid cells (0, 0) and (1, 0) — the second's dtMeshHeader x, at byte 8, set to 1.
      python3 - "$corpus/$t/two_tiles.navmesh" $(find "$houses" -name '*.navmesh' | sort | head -2) <<'EOF2'
import struct, sys
tiles = []
for i, f in enumerate(sys.argv[2:4]):
    b = open(f, 'rb').read()
    hlen = struct.unpack_from('<Q', b, 8)[0]
    tlen = struct.unpack_from('<Q', b, 16 + hlen)[0]
    tile = bytearray(b[24 + hlen:24 + hlen + tlen])
    struct.pack_into('<i', tile, 8, i)
    tiles.append(bytes(tile))
out = struct.pack('<III5fII', 0x4D534554, 1, len(tiles), -50, -10, -50, 100, 100, 4, 1024)
for i, tile in enumerate(tiles):
    out += struct.pack('<Ii', i + 1, len(tile)) + tile
open(sys.argv[1], 'wb').write(out)
EOF2
      ;;
    navgraph) find "$houses" -name '*.navgraph.json' -exec cp {} "$corpus/$t/" \; ;;
    config) cp fuzz/seeds/config/* "$corpus/$t/" ;;
    trajectory_record) cp fuzz/seeds/trajectory_record/* "$corpus/$t/" ;;
    checkpoint|encoders) "$build/fuzz/torch_seeds" "$t" "$corpus/$t" ;;
    http_request)
      # One request a file, in the harness's encoding (method, path, then key=value, separated by '\n').
      python3 - "$corpus/$t" "$serve" <<'EOF2'
import json, os, sys
out, serve = sys.argv[1], sys.argv[2]
data = os.path.join(serve, 'data')
n = [0]
def put(route, method='GET', **query):
    fields = [method, route] + ['%s=%s' % (k, v) for k, v in query.items()]
    n[0] += 1
    open(os.path.join(out, 'req_%03d' % n[0]), 'wb').write('\n'.join(fields).encode('latin-1'))
ev = {'dir': 'results/oracle-graph', 'split': 'train', 'tag': '0'}
ids = list(json.load(open(os.path.join(data, ev['dir'], 'stats_ep_ckpt_0_train.json'))))
cfg = json.load(open(os.path.join(data, ev['dir'], 'config_eval_train.json')))
video = cfg['videos']['dir_in_data'] + '/' + next(iter(cfg['videos']['files'].values()))
# What the page asks (src/serve/assets/app.js): the page, its files, the index, curves, an evaluation, its
# episodes (with other runs beside), the views at a step, a report, a video, the result files.
for p in ('/', '/index.html', '/app.js', '/app.css', '/api/index'):
    put(p)
put('/api/index', 'HEAD')
put('/api/curves', dir='checkpoints/tiny')
put('/api/evaluation', **ev)
put('/api/evaluation', **dict(ev, dir='results/ego-maps'))
for i in ids[:2]:
    put('/api/episode', **ev, id=i)
    put('/api/episode', **dict(ev, dir='results/ego-maps'), id=i)
put('/api/view', **ev, id=ids[0], step='0')
put('/api/view', **ev, id=ids[0], step='3', kind='depth')
put('/api/report', path='ablation.md')
put('/files/' + video)
for f in ('stats_ckpt_0_train.json', 'predictions_train.json', 'steps_train.json'):
    put('/files/' + ev['dir'] + '/' + f)
put('/files/figures/plot.png')
put('/files/checkpoints/tiny/train_log.jsonl')
# Wrong methods, missing and malformed parameters, names that are not plain.
put('/api/index', 'POST')
put('/api/index', '')
put('/api/curves')
put('/api/evaluation', **dict(ev, split='../x'))
put('/api/episode', **ev, id='99')
put('/api/episode', **ev, id=ids[0] + '\0')
put('/api/view', **ev, id=ids[0], step='999999')
put('/api/view', **ev, id=ids[0], step='-1')
put('/files/notes.sh')
put('/nothing')
# Traversal attempts, as they arrive decoded: dot segments (%2e%2e is already ..), backslashes, absolute
# paths, links out, NUL, what stays encoded after one decoding, very long paths.
secret = os.path.join(serve, 'outside', 'secret.txt')
for p in ('../outside/secret.txt', '../../outside/secret.txt', 'figures/../../outside/secret.txt', './../outside/secret.txt',
          '/' + secret, secret, '..\\outside\\secret.txt', 'figures/link_out.png', 'sibling/secret.png',
          'sibling/secret.json', 'figures/plot.png\0.txt', '%2e%2e/outside/secret.txt', '.../outside/secret.txt',
          'figures/plot.png/', 'figures', '', '/etc/passwd', 'a' * 5000, '/' * 3000 + 'etc/passwd'):
    put('/files/' + p)
put('/files/../outside/secret.txt' + '\0')
put('/../outside/secret.txt')
for d in ('../outside', 'checkpoints/linked', 'checkpoints/link_log', 'sibling', os.path.join(serve, 'outside'), '/etc', '.'):
    put('/api/curves', dir=d)
for p in ('../outside/secret.md', 'link_out.md', '/' + os.path.join(serve, 'outside', 'secret.md'), '../data/notes.md'):
    put('/api/report', path=p)
put('/api/evaluation', **dict(ev, dir='results/linked-stats'))
put('/api/episode', **dict(ev, dir='results/linked-stats'), id=ids[0])
put('/api/episode', **dict(ev, dir='sibling'), id=ids[0])
put('/api/view', **dict(ev, dir='results/../results/oracle-graph'), id=ids[0], step='0')
EOF2
      ;;
  esac
done
[ "$mode" = build ] && { echo "fuzz.sh: built $build/fuzz/ and the seeds in $corpus/"; exit 0; }

# ---- corpora of the long runs: the seeds to start with; libFuzzer adds what it finds ----
corpus=$build/corpus
for t in "${run[@]}"; do
  if [ ! -d "$corpus/$t" ] || [ -z "$(ls -A "$corpus/$t")" ]; then
    mkdir -p "$corpus/$t"
    cp "$build/seeds/$t/"* "$corpus/$t/"
  fi
done

# ---- runs ----
mkdir -p "$build/logs"
status=0
printf '%-20s %8s %10s %8s %7s %s\n' target seconds execs exec/s corpus result
for t in "${run[@]}"; do
  art=$build/artifacts/$t
  mkdir -p "$art"
  log=$build/logs/$t.log
  rc=0
  nice -n "$nice_level" "$build/fuzz/${t}_fuzz" -max_total_time="$seconds" $(limits "$t") -print_final_stats=1 -artifact_prefix="$art/" ${FUZZ_ARGS:-} "$corpus/$t" >"$log" 2>&1 || rc=$?
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
  rate=$(grep -o 'stat::average_exec_per_sec: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
  size=$(ls "$corpus/$t" | wc -l)
  if [ "$rc" = 0 ]; then result=ok; else result="FINDING (rc $rc): $(ls "$art" | head -3 | tr '\n' ' ')see $log"; status=1; fi
  printf '%-20s %8s %10s %8s %7s %s\n' "$t" "$seconds" "$execs" "$rate" "$size" "$result"
done
exit $status
