#!/usr/bin/env bash
# The VLN numbers of docs/RESULTS.md ("trained policy, cpu preset"): default data (40 houses, seed 0; 90
# episodes per scene and split → 2,520 train and 540 val_unseen episodes), encoders, expert trajectories of
# the first TRAIN_EPISODES train episodes, behaviour cloning stage 1 then stage 2, evaluation on every
# val_unseen episode after each stage, next to the reference agents. Every step resumes: rerun the script
# after an interruption (collection skips stored episodes, training continues from its newest checkpoint,
# DAgger from its last finished iteration). DAGGER=0 stops after stage 2.
set -euo pipefail
cd "$(dirname "$0")/.."
D=${D:-data}
B=${B:-build/rvinav}
TRAIN_EPISODES=${TRAIN_EPISODES:-1200}
S1_EPOCHS=${S1_EPOCHS:-1}
S2_EPOCHS=${S2_EPOCHS:-1}
BATCH=${BATCH:-4}     # trajectories per update
LR=${LR:-5e-4}       # above the paper's 1e-4: this budget allows only ~1,000 updates
log() { echo "[$(date +%H:%M:%S)] $*"; }

[ -f "$D/scene_datasets/synth/synth_000039/synth_000039.glb" ] ||
  $B scenes generate --out "$D/scene_datasets/synth" --count 40 --seed 0
[ -f "$D/datasets/r2r_synth/train/train.json.gz" ] ||
  $B episodes generate --scenes "$D/scene_datasets/synth" --out "$D/datasets/r2r_synth" --per-scene 90 --seed 0
[ -f "$D/encoders/encoders.pt" ] || $B train encoders --data "$D"
log collect; $B collect --data "$D" --split train --episodes "$TRAIN_EPISODES" --store vln_train
for agent in random forward; do
  [ -f "$D/results/$agent/stats_ckpt_0_val_unseen.json" ] || $B eval --data "$D" --agent $agent --split val_unseen
done
latest() { ls "$D/checkpoints/$1"/ckpt.[0-9]*.pt | sort -V | tail -1; }
log stage1; $B train bc --data "$D" --run cpu_stage1 --store vln_train --stage 1 --epochs "$S1_EPOCHS" --val-episodes 0 \
  --batch "$BATCH" --lr "$LR" --checkpoint-every 50 --resume
[ -f "$D/results/cpu_stage1/stats_ckpt_0_val_unseen.json" ] ||
  $B eval --data "$D" --agent "ckpt:$(latest cpu_stage1)" --split val_unseen --run cpu_stage1 --batch 32
log stage2; $B train bc --data "$D" --run cpu_stage2 --store vln_train --stage 2 --epochs "$S2_EPOCHS" --val-episodes 0 \
  --batch "$BATCH" --lr "$LR" --checkpoint-every 50 \
  --init "$(latest cpu_stage1)" --resume
[ -f "$D/results/cpu_stage2/stats_ckpt_0_val_unseen.json" ] ||
  $B eval --data "$D" --agent "ckpt:$(latest cpu_stage2)" --split val_unseen --run cpu_stage2 --batch 32
for run in cpu_stage1 cpu_stage2; do
  for ref in forward random; do
    $B compare "$D/results/$run/stats_ep_ckpt_0_val_unseen.json" "$D/results/$ref/stats_ep_ckpt_0_val_unseen.json" --header
  done
done
if [ "${DAGGER:-1}" = 1 ]; then
  log dagger
  $B train dagger --data "$D" --run cpu_dagger --store vln_train --init "$(latest cpu_stage2)" \
    --iterations "${DAGGER_ITERATIONS:-4}" --episodes-per-iteration "${DAGGER_EPISODES:-500}" --epochs 1 \
    --batch "$BATCH" --checkpoint-every 50 --val-episodes 0
  final=$(ls "$D"/checkpoints/cpu_dagger/iter*/ckpt.[0-9]*.pt | sort -V | tail -1)
  [ -f "$D/results/cpu_dagger/stats_ckpt_0_val_unseen.json" ] ||
    $B eval --data "$D" --agent "ckpt:$final" --split val_unseen --run cpu_dagger --batch 32
fi
log done
