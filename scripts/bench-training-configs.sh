#!/usr/bin/env bash
# Compares training configs on test drives nobody trained or tuned on (docs/BENCHMARKS.md, "Which cpu.yaml").
#   scripts/bench-training-configs.sh OUT_DIR CONFIG.yaml...
# Simulates and builds the BEVs of two training drives (offroad-summer seed 1, mountain-road seed 2; 100 sweeps)
# and six test drives (other seeds, scenarios, rigs, dusk and night; 60 sweeps), trains each config on the training
# drives, then per test drive runs the live layer with the adaptive queue (empty at the start) and with the
# training bank, and scores both against ground truth. Reuses whatever OUT_DIR already holds. Prints one line per
# run; ~5 minutes per config on 2 cores after ~3 minutes of data. TRAIN_ARGS adds arguments to trav train (e.g.
# TRAIN_ARGS="--nproc 2": a data-parallel job of 2 local ranks, docs/BENCHMARKS.md "Data-parallel training").
set -uo pipefail
cd "$(dirname "$0")/.."
if [ $# -lt 2 ]; then sed -n '2,8p' "$0" | sed 's/^# \{0,1\}//'; exit 2; fi
T=${TRAV:-$(pwd)/build/release/demos/trav}
E=$1
shift
mkdir -p "$E"
sim() {
  [ -f "$E/$1/drive.yaml" ] || "$T" simulate "${@:2}" --out "$E/$1" > "$E/$1.log" 2>&1
  [ -f "$E/$1-bev/dataset.json" ] || "$T" bev --drive "$E/$1" --out "$E/$1-bev" >> "$E/$1.log" 2>&1
}
sim s1 --scenario offroad-summer --seed 1 --frames 100
sim m2 --scenario mountain-road --seed 2 --frames 100
sim t1 --scenario offroad-summer --seed 301 --frames 60
sim t2 --scenario offroad-winter --seed 501 --frames 60 --lidar-beams 64 --lidar-elevation -30,10 --lidar-height 2.2 \
  --camera-fov 90 --exposure 0.4 --white-balance 1.2,1,0.8
sim t3 --scenario material-switch --seed 701 --frames 60
sim t4 --scenario paved --seed 901 --frames 60 --exposure 0.2 --lidar-beams 64
sim t5 --scenario offroad-summer --seed 1101 --frames 60 --time-of-day night
sim t6 --scenario mountain-road --seed 1201 --frames 60 --time-of-day dusk --lidar-beams 32
for config in "$@"; do
  name=$(basename "$config" .yaml)
  start=$(date +%s)
  # shellcheck disable=SC2086 # TRAIN_ARGS: several words
  [ -f "$E/model-$name/model.yaml" ] || "$T" train --data "$E/s1-bev" --data "$E/m2-bev" --config "$config" \
    --out "$E/model-$name" ${TRAIN_ARGS:-} 2>&1 | grep -v "^\[" | tail -4
  echo "$name trained in $(( $(date +%s) - start )) s"
  for t in t1 t2 t3 t4 t5 t6; do
    for mode in adaptive fixed; do
      o="$E/$t-$name-$mode"
      [ -f "$o/eval/metrics.json" ] || { "$T" run --drive "$E/$t" --model "$E/model-$name" --prototypes $mode --out "$o" \
        > "$o.log" 2>&1; "$T" eval --drive "$E/$t" --pred "$o" >> "$o.log" 2>&1; }
      /usr/bin/python3 - "$o" <<'PY'
import json, sys
d = sys.argv[1]
try:
    m = json.load(open(d + '/eval/metrics.json')); r = json.load(open(d + '/run.json'))
    print(d.split('/')[-1], 'AUROC %.4f AP %.4f F1 %.4f tau* %.4f FPR %.4f FNR %.4f ECE %.4f coverage %.3f prototypes_end %d'
          % (m['auroc'], m['ap'], m['f1'], m['tau_star'], m['fpr'], m['fnr'], m['calibration']['ece'], m['coverage'],
             r['prototypes'][-1]))
except Exception as e:
    print(d.split('/')[-1], 'FAILED', e)
PY
    done
  done
done
