#!/usr/bin/env bash
# The main job on the bundled default: installs the Debian packages, builds trav, and plans with
# Hybrid-A* across the bundled 60 m x 60 m off-road map. Writes out/demo/{plan.png,path.csv,summary.json}.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=Release >build/release.configure.log 2>&1 ||
  { cat build/release.configure.log; exit 1; }
cmake --build build/release -j "$(nproc)" --target trav
build/release/demos/trav plan --map maps/offroad_300.yaml \
  --start "${TRAV_DEMO_START:-3,40,0}" --goal "${TRAV_DEMO_GOAL:-55,33,0}" \
  --planner hybrid_astar --space reeds_shepp --turning-radius 5 --time 5 --out out/demo "$@"
echo "demo: open out/demo/plan.png"
