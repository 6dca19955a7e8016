#!/usr/bin/env bash
# Soak: `trav run` over a long drive, checking that its resident memory stops growing once warmed up (the first
# tenth of the frames, at most 500: run.json's memory.warm_up_frames): the peak after warm-up must stay within 5 %
# of the resident set at the end of warm-up.
#
# The long drive is a short simulated one replayed in laps, so 10,000 frames need no 10 GB of sensor data: each lap
# links the base drive's files (symbolic links, no copies) under new stems, and continues its odometry and stamps
# (lap k starts where lap k-1 ended, one pose step on), so the vehicle keeps driving away and the fusion, the
# prototype queue and the obstacle map see an ever new odom position. world_gt is left out (the laps overlap in it).
#
#   scripts/soak.sh                        10,000 frames (about 15 min on 2 cores), a base-32 results network
#   scripts/soak.sh 2000 --model DIR       fewer frames, a model of yours
#   TRAV=build/x/demos/trav scripts/soak.sh
#
# Prints the resident set after warm-up, at the end and its peak, and the growth; exit 1 when the growth >= 5 %.
# Leaves the run (run.json, frame_timings.csv with the resident set per frame) in $SOAK_OUT (default /tmp/trav-soak);
# a later soak there reuses its base drive and model.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "${1:-}" = "-h" ] || [ "${1:-}" = "--help" ]; then
  sed -n '2,17p' "$0" | sed 's/^# \{0,1\}//'
  exit 0
fi
FRAMES=10000
if [ $# -gt 0 ] && [[ "$1" =~ ^[0-9]+$ ]]; then
  FRAMES=$1
  shift
fi
MODEL=""
if [ "${1:-}" = "--model" ]; then
  MODEL=$(realpath "$2")
  shift 2
fi
[ "$FRAMES" -ge 20 ] || { echo "soak: at least 20 frames" >&2; exit 2; }
TRAV=$(realpath "${TRAV:-build/release/demos/trav}")
[ -x "$TRAV" ] || { echo "soak: no trav binary at $TRAV (build it, or set TRAV)" >&2; exit 2; }
OUT=${SOAK_OUT:-/tmp/trav-soak}
BASE=$OUT/base
BASE_FRAMES=200
mkdir -p "$OUT"
rm -rf "$OUT/long" "$OUT/run"
# The base drive and the model of an earlier soak in $OUT are kept when complete.
[ -f "$BASE/trav.complete" ] || { rm -rf "$BASE"; "$TRAV" simulate --scenario offroad-summer --seed 11 --frames "$BASE_FRAMES" --out "$BASE"; }
if [ -z "$MODEL" ] && [ -f "$OUT/model/trav.complete" ]; then
  MODEL=$OUT/model
elif [ -z "$MODEL" ]; then
  rm -rf "$OUT/data" "$OUT/model"
  # The results network's size (configs/cpu.yaml: ResNet-18 base 32, RGB + geometry), barely trained: the soak
  # measures memory and time, not traversability.
  "$TRAV" bev --drive "$BASE" --out "$OUT/data"
  sed -e 's/^  epochs: .*/  epochs: 1/' -e 's/^  max_steps_per_epoch: .*/  max_steps_per_epoch: 2/' configs/cpu.yaml \
    >"$OUT/soak.yaml"
  "$TRAV" train --data "$OUT/data" --config "$OUT/soak.yaml" --out "$OUT/model"
  MODEL=$OUT/model
fi

# The long drive: laps of the base drive.
LONG=$OUT/long
mkdir -p "$LONG"
grep -v '^world_gt:' "$BASE/drive.yaml" >"$LONG/drive.yaml"
LAPS=$(( (FRAMES + BASE_FRAMES - 1) / BASE_FRAMES ))
awk -F, -v laps="$LAPS" -v frames="$FRAMES" -v base="$BASE" -v long="$LONG" '
  # poses.csv rows: stamp, then T00..T23 (the upper 3 x 4 of T_odom_vehicle).
  function product(a, b, c,   i, j, k) {  # c = a * b, 4 x 4 as [i, j], the last row implicit (0 0 0 1)
    for (i = 0; i < 3; i++)
      for (j = 0; j < 4; j++) {
        c[i, j] = (j == 3 ? a[i, 3] : 0)
        for (k = 0; k < 3; k++) c[i, j] += a[i, k] * b[k, j]
      }
  }
  function inverse(a, c,   i, j) {  # rigid: R^T, -R^T t
    for (i = 0; i < 3; i++) {
      for (j = 0; j < 3; j++) c[i, j] = a[j, i]
      c[i, 3] = -(a[0, i] * a[0, 3] + a[1, i] * a[1, 3] + a[2, i] * a[2, 3])
    }
  }
  function row(n, m,   i, j) { for (i = 0; i < 3; i++) for (j = 0; j < 4; j++) m[i, j] = pose[n, i * 4 + j] }
  function copy(a, c,   i, j) { for (i = 0; i < 3; i++) for (j = 0; j < 4; j++) c[i, j] = a[i, j] }
  FNR == 1 { next }
  FILENAME ~ /poses.csv$/ { n++; stamp[n] = $1; for (i = 0; i < 12; i++) pose[n, i] = $(i + 2); next }
  FILENAME ~ /frames.csv$/ { f++; line[f] = $0; next }
  END {
    # A lap lasts its poses plus one pose step, or its frames plus one frame step if longer.
    lap_seconds = stamp[n] - stamp[1] + (stamp[n] - stamp[n - 1])
    split(line[1], first_cells, ","); split(line[f], last_cells, ","); split(line[f - 1], before_cells, ",")
    frame_seconds = last_cells[1] - first_cells[1] + (last_cells[1] - before_cells[1])
    if (frame_seconds > lap_seconds) lap_seconds = frame_seconds
    # G = T_last * (T_{last-1}^-1 * T_last) * T_first^-1: from one lap start to the next; lap k is G^k * T_i.
    row(n, last); row(n - 1, before); row(1, first)
    inverse(before, ib); product(ib, last, step); product(last, step, tmp); inverse(first, ifirst); product(tmp, ifirst, g)
    for (i = 0; i < 3; i++) for (j = 0; j < 4; j++) m[i, j] = (i == j ? 1 : 0)
    print "stamp,T00,T01,T02,T03,T10,T11,T12,T13,T20,T21,T22,T23" > (long "/poses.csv")
    for (k = 0; k < laps; k++) {
      for (p = 1; p <= n; p++) {
        row(p, t); product(m, t, out)
        text = sprintf("%.6f", stamp[p] + k * lap_seconds)
        for (i = 0; i < 3; i++) for (j = 0; j < 4; j++) text = text "," sprintf("%.12g", out[i, j])
        print text > (long "/poses.csv")
      }
      product(m, g, next_m); copy(next_m, m)
    }
    written = 0
    for (k = 0; k < laps && written < frames; k++)
      for (r = 1; r <= f && written < frames; r++) {
        cells = split(line[r], cell, ",")
        text = sprintf("%.6f", cell[1] + k * lap_seconds)
        for (c = 2; c <= cells; c++) {
          if (cell[c] == "") { text = text ","; continue }
          slash = index(cell[c], "/")
          linked = substr(cell[c], 1, slash) sprintf("lap%03d_", k) substr(cell[c], slash + 1)
          print base "/" cell[c] "\t" long "/" linked > (long "/links.tsv")
          if (c == 2) {  # the lidar column: its stem names the frame, and and the ground truth of the frame
            stem = substr(cell[c], slash + 1); sub(/\.[^.]*$/, "", stem)
            print base "/gt/" stem ".png\t" long "/gt/" sprintf("lap%03d_", k) stem ".png" > (long "/links.tsv")
          }
          text = text "," linked
        }
        print text > (long "/frames.csv.body")
        written++
      }
  }' "$BASE/poses.csv" "$BASE/frames.csv"
head -n 1 "$BASE/frames.csv" | cat - "$LONG/frames.csv.body" >"$LONG/frames.csv"
rm "$LONG/frames.csv.body"
# The sensor files and each frame's ground truth, as links (perl: one process for 20,000 links).
cut -f 2 "$LONG/links.tsv" | sed 's|/[^/]*$||' | sort -u | xargs mkdir -p
perl -F'\t' -lane 'symlink($F[0], $F[1]) or die "soak: cannot link $F[1]: $!\n"' "$LONG/links.tsv"
rm "$LONG/links.tsv"
echo "soak: $FRAMES frames ($LAPS laps of $BASE_FRAMES) in $LONG"

"$TRAV" run --drive "$LONG" --model "$MODEL" --out "$OUT/run"
memory=$(grep -A 7 '"memory"' "$OUT/run/run.json")
value() { echo "$memory" | sed -n "s/.*\"$1\": *\([0-9.e+-]*\).*/\1/p"; }
echo "soak: $FRAMES frames; resident set after the first frame $(value rss_mib_after_first_frame) MiB, after" \
  "$(value warm_up_frames) warm-up frames $(value rss_mib_after_warm_up) MiB, at the end $(value rss_mib_at_end) MiB," \
  "peak $(value rss_mib_peak) MiB: growth after warm-up $(value growth_after_warm_up)" \
  "(frames/s $(sed -n 's/.*"frames_per_second": *\([0-9.]*\).*/\1/p' "$OUT/run/run.json"))"
awk -v g="$(value growth_after_warm_up)" 'BEGIN { exit !(g != "" && g < 0.05) }' ||
  { echo "soak: FAILED: resident memory grew by $(value growth_after_warm_up) (>= 5 %) after warm-up"; exit 1; }
echo "soak: passed (growth < 5 %)"
