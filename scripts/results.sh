#!/usr/bin/env bash
# The trained-policy numbers of docs/RESULTS.md (cpu preset) for one task, TASK=vln (default) or objectnav:
# default data (40 houses, seed 0; 90 episodes per scene and split → 2,520 train and 540 val_unseen
# episodes), encoders, expert trajectories of the first TRAIN_EPISODES train episodes, behaviour cloning
# stage 1 then stage 2, DAgger from stage 2, evaluation on every val_unseen episode after each, next to the
# reference agents, and paired bootstraps. Every step resumes: rerun the script after an interruption
# (collection skips stored episodes, training continues from its newest checkpoint, DAgger from its last
# finished iteration). DAGGER=0 stops after stage 2. THREADS drives LibTorch, OpenBLAS, Embree and the
# simulator together. EXPERT=search (ObjectNav only) collects and labels with the searching demonstrator
# (src/task/search_expert.h) instead of the shortest-path follower, under separate run and store names.
set -euo pipefail
cd "$(dirname "$0")/.."
D=${D:-data}
B=${B:-build/rvinav}
TASK=${TASK:-vln}
THREADS=${THREADS:-2}
TRAIN_EPISODES=${TRAIN_EPISODES:-1200}
S1_EPOCHS=${S1_EPOCHS:-1}
S2_EPOCHS=${S2_EPOCHS:-1}
BATCH=${BATCH:-4}     # trajectories per update
LR=${LR:-5e-4}       # above the paper's 1e-4: this budget allows only ~1,000 updates
# The recorded numbers were measured on instructions of phrase bank 1 (docs/DECISIONS.md, task); bank 2 is
# the generator's default.
PHRASE_BANK=${PHRASE_BANK:-1}
DAGGER_ITERATIONS=${DAGGER_ITERATIONS:-2}
DAGGER_EPISODES=${DAGGER_EPISODES:-300}
EXPERT=${EXPERT:-shortest}
# These are the low-level numbers of RESULTS.md ("cpu preset, behaviour cloning and DAgger"); VLN's default
# space is the waypoint space since issue 21.
SPACE=(--action-space low_level)
log() { echo "[$(date +%H:%M:%S)] $*"; }
R="$B --threads $THREADS"

# Run, store and result names; the VLN names predate the ObjectNav runs and are kept so runs resume.
if [ "$TASK" = vln ]; then
  P=cpu; STORE=vln_train; REF=""; DATASET=r2r_synth
else
  P=objnav; STORE=objectnav_train; REF=objnav_; DATASET=objectnav_synth
fi
if [ "$EXPERT" != shortest ]; then P=${P}_$EXPERT; STORE=${STORE}_$EXPERT; fi

[ -f "$D/scene_datasets/synth/synth_000039/synth_000039.glb" ] ||
  $R scenes generate --out "$D/scene_datasets/synth" --count 40 --seed 0
[ -f "$D/datasets/$DATASET/train/train.json.gz" ] ||
  $R episodes generate --task "$TASK" --scenes "$D/scene_datasets/synth" --out "$D/datasets/$DATASET" --per-scene 90 --seed 0 \
    --phrase-bank "$PHRASE_BANK"
[ -f "$D/encoders/encoders.pt" ] || $R train encoders --data "$D"
log collect; $R collect --data "$D" --task "$TASK" --split train --episodes "$TRAIN_EPISODES" --store "$STORE" \
  --expert "$EXPERT" "${SPACE[@]}"
refs="random forward"; [ "$EXPERT" = search ] && refs="$refs search"
for agent in $refs; do
  [ -f "$D/results/$REF$agent/stats_ckpt_0_val_unseen.json" ] ||
    $R eval --data "$D" --task "$TASK" --agent $agent --split val_unseen --run "$REF$agent" "${SPACE[@]}"
done
latest() { ls "$D/checkpoints/$1"/ckpt.[0-9]*.pt | sort -V | tail -1; }
evaluate() {  # run checkpoint
  [ -f "$D/results/$1/stats_ckpt_0_val_unseen.json" ] ||
    $R eval --data "$D" --task "$TASK" --agent "ckpt:$2" --split val_unseen --run "$1" --batch 32
}
compare() {  # run: against both reference agents
  for ref in forward random; do
    $B compare "$D/results/$1/stats_ep_ckpt_0_val_unseen.json" "$D/results/$REF$ref/stats_ep_ckpt_0_val_unseen.json" --header
  done
}
log stage1; $R train bc --data "$D" --task "$TASK" --run ${P}_stage1 --store "$STORE" --stage 1 --epochs "$S1_EPOCHS" \
  --val-episodes 0 --batch "$BATCH" --lr "$LR" --checkpoint-every 50 --resume
evaluate ${P}_stage1 "$(latest ${P}_stage1)"
log stage2; $R train bc --data "$D" --task "$TASK" --run ${P}_stage2 --store "$STORE" --stage 2 --epochs "$S2_EPOCHS" \
  --val-episodes 0 --batch "$BATCH" --lr "$LR" --checkpoint-every 50 --init "$(latest ${P}_stage1)" --resume
evaluate ${P}_stage2 "$(latest ${P}_stage2)"
runs="${P}_stage1 ${P}_stage2"
if [ "${DAGGER:-1}" = 1 ]; then
  log dagger
  $R train dagger --data "$D" --task "$TASK" --run ${P}_dagger --store "$STORE" --init "$(latest ${P}_stage2)" \
    --iterations "$DAGGER_ITERATIONS" --episodes-per-iteration "$DAGGER_EPISODES" --epochs 1 \
    --batch "$BATCH" --checkpoint-every 50 --val-episodes 0 --expert "$EXPERT"
  evaluate ${P}_dagger "$(ls "$D/checkpoints/${P}_dagger"/iter*/ckpt.[0-9]*.pt | sort -V | tail -1)"
  runs="$runs ${P}_dagger"
fi
for run in $runs; do compare "$run"; done
[ "${DAGGER:-1}" = 1 ] && $B compare "$D/results/${P}_dagger/stats_ep_ckpt_0_val_unseen.json" \
  "$D/results/${P}_stage2/stats_ep_ckpt_0_val_unseen.json" --header
log done
