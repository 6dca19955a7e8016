#!/usr/bin/env bash
# The main job on the bundled defaults, in a few minutes on a 2-core CPU: installs the Debian packages,
# builds trav, then
#   1. plans with Hybrid-A* across the bundled 60 m x 60 m off-road map      -> out/demo/plan/plan.png
#   2. simulates an off-road drive (LiDAR, camera, poses, ground truth)     -> out/demo/drive/
#   3. builds its BEVs and self-supervised labels                           -> out/demo/data/preview.png
#   4. trains a small network on them (configs/demo.yaml)                   -> out/demo/model/loss_curve.png
#   5. drives the live cost layer over the drive (adaptive prototypes), replanning with Hybrid-A* to where
#      the drive ends on every frame's map                                  -> out/demo/run/preview.png
#   6. scores the live traversability against the ground truth              -> out/demo/run/eval/*.png
# Earlier output in out/demo is replaced. TRAV_DEMO_FRAMES sets the drive's length (default 100 sweeps).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
mkdir -p build
cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=Release >build/release.configure.log 2>&1 ||
  { cat build/release.configure.log; exit 1; }
cmake --build build/release -j "$(nproc)" --target trav
TRAV=build/release/demos/trav
OUT=out/demo
rm -rf "$OUT"
mkdir -p "$OUT"

echo "=== 1/6 plan on the bundled map ==="
"$TRAV" plan --map maps/offroad_300.yaml --start 3,40,0 --goal 55,33,0 \
  --planner hybrid_astar --space reeds_shepp --turning-radius 5 --time 5 --out "$OUT/plan"

if ! "$TRAV" --help | grep -q "  run "; then
  echo "demo: this build has no perception / learning (trav run): stopping after planning; open $OUT/plan/plan.png"
  exit 0
fi

echo "=== 2/6 simulate an off-road drive ==="
"$TRAV" simulate --scenario offroad-summer --seed 1 --frames "${TRAV_DEMO_FRAMES:-100}" --out "$OUT/drive"
echo "=== 3/6 BEVs and self-supervised labels ==="
"$TRAV" bev --drive "$OUT/drive" --out "$OUT/data"
echo "=== 4/6 train (configs/demo.yaml) ==="
"$TRAV" train --data "$OUT/data" --config configs/demo.yaml --out "$OUT/model"
# The goal: where the drive ends (odom x, y of the last pose).
GOAL=$(tail -n 1 "$OUT/drive/poses.csv" | awk -F, '{printf "%.2f,%.2f", $5, $9}')
echo "=== 5/6 live cost layer over the drive, replanning to $GOAL ==="
"$TRAV" run --drive "$OUT/drive" --model "$OUT/model" --out "$OUT/run" --plan "$GOAL" --plan-time 0.5
echo "=== 6/6 score against the ground truth ==="
"$TRAV" eval --drive "$OUT/drive" --pred "$OUT/run"
echo "demo: open $OUT/plan/plan.png, $OUT/data/preview.png, $OUT/model/loss_curve.png, $OUT/run/preview.png,"
echo "      $OUT/run/eval/curves.png and $OUT/run/eval/reliability.png"
