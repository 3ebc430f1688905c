#!/usr/bin/env bash
# Reproduces models/stairnet_v3_demo.onnx: StairNetV3 width 0.25 at 256x256, trained on CPU on
# generated stairs, exported for OpenCV DNN and evaluated on a held-out generated set.
#
#   scripts/train_demo_model.sh            # fresh run (resumes automatically if runs/demo exists)
#   EPOCHS=30 scripts/train_demo_model.sh  # more epochs
#   TRAIN_SEED=4 EPOCHS=20 scripts/train_demo_model.sh  # go on with fresh frames (less overfitting)
#   STYLE=train DATA=build/dr_data RUN=runs/dr scripts/train_demo_model.sh  # domain-randomized
#   INIT=models/training/stairnet_v3_demo_last.pt ...  # fine-tune from those weights (fresh run)
#
# STYLE=train: train and validation sets with --style train --negatives-fraction 0.15
# --single-step-fraction 0.05 (NEGATIVES, SINGLE_STEPS), the test set likewise, plus a held-out
# style test set (--style heldout, seed 5, HELDOUT_COUNT frames) evaluated beside it. Without
# STYLE the sets are the base generator's, as for the bundled model.
#
# Seeds: train 1 (TRAIN_SEED; its set goes to build/demo_model_data/train_seedS for S != 1),
# validation 2, held-out test 3; torch seed 0.
set -euo pipefail
export PATH=/usr/bin:/bin:$PATH
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"

SYNTH=${SYNTH:-$(ls build/ws/devel/lib/stairnet_ros/stairnet_synth 2>/dev/null || true)}
DATA=${DATA:-build/demo_model_data}
RUN=${RUN:-runs/demo}
TRAIN_COUNT=${TRAIN_COUNT:-2000}
TRAIN_SEED=${TRAIN_SEED:-1}
TRAIN_SET=train
[ "$TRAIN_SEED" = 1 ] || TRAIN_SET=train_seed$TRAIN_SEED
VAL_COUNT=${VAL_COUNT:-200}
TEST_COUNT=${TEST_COUNT:-300}
EPOCHS=${EPOCHS:-12}
# A short CPU run: a higher rate than the paper's 2.5e-4, halved every 4 epochs.
LR=${LR:-1e-3}
LR_STEP=${LR_STEP:-4}
THREADS=${THREADS:-2}
MODEL_OUT=${MODEL_OUT:-models/stairnet_v3_demo.onnx}

if [ -z "$SYNTH" ] || [ ! -x "$SYNTH" ]; then
  echo "train_demo_model: stairnet_synth is not built (run make build, or set SYNTH=path)" >&2
  exit 1
fi

STYLE=${STYLE:-}
NEGATIVES=${NEGATIVES:-0.15}
SINGLE_STEPS=${SINGLE_STEPS:-0.05}
HELDOUT_COUNT=${HELDOUT_COUNT:-300}
style_args=()
if [ -n "$STYLE" ]; then
  style_args=(--style "$STYLE" --negatives-fraction "$NEGATIVES" --single-step-fraction "$SINGLE_STEPS")
fi

make_set() {  # name count seed [extra stairnet_synth options]
  if [ ! -f "$DATA/$1/.complete" ]; then
    rm -rf "${DATA:?}/$1"
    "$SYNTH" dataset --out "$DATA/$1" --count "$2" --seed "$3" "${@:4}"
    touch "$DATA/$1/.complete"
  fi
}
make_set "$TRAIN_SET" "$TRAIN_COUNT" "$TRAIN_SEED" "${style_args[@]}"
make_set val "$VAL_COUNT" 2 "${style_args[@]}"
make_set test "$TEST_COUNT" 3 "${style_args[@]}"
if [ -n "$STYLE" ]; then
  make_set test_heldout "$HELDOUT_COUNT" 5 --style heldout --negatives-fraction "$NEGATIVES" \
    --single-step-fraction "$SINGLE_STEPS"
fi

resume=()
if [ -f "$RUN/last.pt" ]; then
  resume=(--resume "$RUN/last.pt")
elif [ -n "${INIT:-}" ]; then
  resume=(--init "$INIT")
fi
python3 -m training.train --data "$DATA/$TRAIN_SET" --val "$DATA/val" --width 0.25 --input-size 256 \
  --epochs "$EPOCHS" --lr "$LR" --lr-step "$LR_STEP" --device cpu --threads "$THREADS" --seed 0 --out "$RUN" "${resume[@]}"
python3 -m training.export --checkpoint "$RUN/best.pt" --out "$MODEL_OUT" \
  --training-data "${TRAINING_DATA:-stairnet_synth dataset --count $TRAIN_COUNT --seed $TRAIN_SEED (generated stairs)}"
python3 -m training.evaluate --model "$MODEL_OUT" --data "$DATA/test" --json "${MODEL_OUT%.onnx}.metrics.json"
if [ -n "$STYLE" ]; then
  python3 -m training.evaluate --model "$MODEL_OUT" --data "$DATA/test_heldout" \
    --json "${MODEL_OUT%.onnx}.heldout_style.metrics.json"
fi
