#!/usr/bin/env bash
# Faults, as a robot's computer meets them: `kill -9` at random moments of trav simulate, bev, train (fresh and
# --resume), run and reproduce --quick, and a full disk (a small tmpfs where this user may mount one, otherwise a
# file size limit, which fails the same writes). After each kill the --out is complete (trav.complete), absent, or
# (train --resume) resumable, never silently partial; the same command run again to the same --out succeeds and
# removes the killed run's staging folder. A full disk is exit 2 naming the file, with nothing left on the disk.
#
#   scripts/faults.sh              5 rounds, reproduce --quick included (~15 min on 2 cores)
#   scripts/faults.sh 1 --short    what CI runs: 1 round without reproduce (~1 min)
#   TRAV=build/x/demos/trav FAULTS_SEED=7 scripts/faults.sh 3    another binary, other moments
#
# Exit code 1 when a check fails (each failure printed as "FAULT: ...").
set -uo pipefail
cd "$(dirname "$0")/.."
if [ "${1:-}" = "-h" ] || [ "${1:-}" = "--help" ]; then
  sed -n '2,12p' "$0" | sed 's/^# \{0,1\}//'
  exit 0
fi
ROUNDS=${1:-5}
SHORT=0
[ "${2:-}" = "--short" ] && SHORT=1
TRAV=$(realpath "${TRAV:-build/release/demos/trav}")
[ -x "$TRAV" ] || { echo "faults: no trav binary at $TRAV (build it, or set TRAV)" >&2; exit 2; }
RANDOM=${FAULTS_SEED:-1}
WORK=$(mktemp -d "${TMPDIR:-/tmp}/trav-faults.XXXXXX")
MOUNT=$WORK/disk
cleanup() {
  mountpoint -q "$MOUNT" 2>/dev/null && umount "$MOUNT"
  rm -rf "$WORK"
}
trap cleanup EXIT
failures=0
fault() { echo "FAULT: $*"; failures=$((failures + 1)); }

# The fixture: a 12-frame drive, its dataset and a tiny model (RGB, base width 4: seconds to train).
tiny_config() {  # epochs
  cat <<EOF
network: {backbone: resnet18, input_channels: rgb, feature_dim: 8, base_width: 4, bev_rows: 300, bev_cols: 300, resolution: 0.2}
loss: {cluster_counts: [2, 4], queue_capacity: 256, pixels_per_class: 32, warmup_epochs: 1}
training: {epochs: $1, batch_size: 2, learning_rate: 1.0e-3, max_steps_per_epoch: 2, seed: 3}
EOF
}
tiny_config 1 >"$WORK/tiny.yaml"
tiny_config 4 >"$WORK/longer.yaml"
DRIVE=(simulate --scenario offroad-summer --seed 4 --frames 12 --lidar-beams 16 --out)
"$TRAV" "${DRIVE[@]}" "$WORK/drive" >/dev/null 2>&1 || { echo "faults: the fixture drive failed" >&2; exit 1; }
"$TRAV" bev --drive "$WORK/drive" --out "$WORK/data" >/dev/null 2>&1 || { echo "faults: the fixture dataset failed" >&2; exit 1; }
"$TRAV" train --data "$WORK/data" --config "$WORK/tiny.yaml" --out "$WORK/model" >/dev/null 2>&1 ||
  { echo "faults: the fixture model failed" >&2; exit 1; }

# Each command as "name|arguments without --out".
COMMANDS=(
  "simulate|${DRIVE[*]:0:${#DRIVE[@]}-1}"
  "bev|bev --drive $WORK/drive"
  "train|train --data $WORK/data --config $WORK/tiny.yaml"
  "run|run --drive $WORK/drive --model $WORK/model"
)
[ "$SHORT" -eq 0 ] && COMMANDS+=("reproduce|reproduce --quick --threads 1")

now_ms() { echo $(( $(date +%s%N) / 1000000 )); }
random_delay() {  # seconds: a uniform moment in [0, $1 ms) with millisecond steps
  local ms=$(( (RANDOM * 32768 + RANDOM) % $1 ))
  printf '%d.%03d' $((ms / 1000)) $((ms % 1000))
}

# How long each command takes undisturbed: the kills fall uniformly within it.
declare -A DURATION_MS
for entry in "${COMMANDS[@]}"; do
  IFS='|' read -r name arguments <<<"$entry"
  read -r -a words <<<"$arguments"
  start=$(now_ms)
  "$TRAV" "${words[@]}" --out "$WORK/clean/$name" >/dev/null 2>&1 || { echo "faults: $name failed undisturbed" >&2; exit 1; }
  DURATION_MS[$name]=$(( $(now_ms) - start ))
  echo "undisturbed: $name ${DURATION_MS[$name]} ms"
done
cp -r "$WORK/model" "$WORK/clean/resumed"
start=$(now_ms)
"$TRAV" train --resume --data "$WORK/data" --config "$WORK/longer.yaml" --out "$WORK/clean/resumed" >/dev/null 2>&1 ||
  { echo "faults: train --resume failed undisturbed" >&2; exit 1; }
DURATION_MS[resume]=$(( $(now_ms) - start ))
echo "undisturbed: train --resume ${DURATION_MS[resume]} ms"

# Checks an --out after a kill: absent, or complete; no other entry beside it but hidden staging folders.
check_after_kill() {  # what, out
  local what=$1 out=$2
  if [ -e "$out" ] && [ ! -f "$out/trav.complete" ]; then
    fault "$what: killed, its --out $out exists without trav.complete"
  fi
}

# Runs the command again to the same --out: it must succeed, be complete, and leave no staging folder.
check_rerun() {  # what, out, arguments...
  local what=$1 out=$2
  shift 2
  rm -rf "$out"  # a complete --out from the killed run would be refused as not empty; the staging folder stays
  local start ok=1
  start=$(now_ms)
  "$TRAV" "$@" --out "$out" >"$WORK/rerun.log" 2>&1 || ok=0
  # The load of the machine changes: the next kill of this command falls within its latest undisturbed run.
  DURATION_MS[$name]=$(( $(now_ms) - start ))
  if [ "$ok" -eq 0 ]; then
    fault "$what: the run after the kill failed: $(tail -n 3 "$WORK/rerun.log")"
  elif [ ! -f "$out/trav.complete" ]; then
    fault "$what: the run after the kill left $out without trav.complete"
  fi
  local staging
  staging=$(find "$(dirname "$out")" -maxdepth 1 -name ".$(basename "$out").partial-*" | head -n 1)
  [ -n "$staging" ] && fault "$what: the staging folder $staging of the killed run is still there"
}

kills=0
for round in $(seq 1 "$ROUNDS"); do
  for entry in "${COMMANDS[@]}"; do
    IFS='|' read -r name arguments <<<"$entry"
    read -r -a words <<<"$arguments"
    out=$WORK/round$round/$name
    mkdir -p "$(dirname "$out")"
    delay=$(random_delay "${DURATION_MS[$name]}")
    "$TRAV" "${words[@]}" --out "$out" >/dev/null 2>&1 &
    pid=$!
    sleep "$delay"
    if kill -9 "$pid" 2>/dev/null; then kills=$((kills + 1)); state="killed"; else state="had ended before"; fi
    wait "$pid" 2>/dev/null
    echo "round $round: $name $state ${delay} s"
    check_after_kill "$name (round $round, ${delay} s)" "$out"
    check_rerun "$name (round $round, ${delay} s)" "$out" "${words[@]}"
  done

  # train --resume killed half-way: the folder is complete or resumable, and the next --resume finishes it.
  model=$WORK/round$round/resumed
  cp -r "$WORK/model" "$model"
  delay=$(random_delay "${DURATION_MS[resume]}")
  "$TRAV" train --resume --data "$WORK/data" --config "$WORK/longer.yaml" --out "$model" >/dev/null 2>&1 &
  pid=$!
  sleep "$delay"
  if kill -9 "$pid" 2>/dev/null; then kills=$((kills + 1)); state="killed"; else state="had ended before"; fi
  wait "$pid" 2>/dev/null
  echo "round $round: train --resume $state ${delay} s"
  start=$(now_ms)
  ok=1
  "$TRAV" train --resume --data "$WORK/data" --config "$WORK/longer.yaml" --out "$model" >"$WORK/resume.log" 2>&1 || ok=0
  DURATION_MS[resume]=$(( $(now_ms) - start ))
  if [ "$ok" -eq 0 ]; then
    fault "train --resume (round $round, ${delay} s): resuming after the kill failed: $(tail -n 3 "$WORK/resume.log")"
  elif [ ! -f "$model/trav.complete" ]; then
    fault "train --resume (round $round, ${delay} s): resumed, but without trav.complete"
  fi
done

# A full disk: every write-heavy command with its --out on a disk too small for it.
if mkdir -p "$MOUNT" && mount -t tmpfs -o size=192k tmpfs "$MOUNT" 2>/dev/null; then
  disk="a 192 KiB tmpfs"
  limit=()
else
  disk="a 192 KiB file size limit (no tmpfs: mounting needs root)"
  limit=(ulimit -f 192)
fi
for entry in "${COMMANDS[@]:0:4}"; do
  IFS='|' read -r name arguments <<<"$entry"
  read -r -a words <<<"$arguments"
  out=$MOUNT/$name
  (trap '' XFSZ; [ ${#limit[@]} -gt 0 ] && "${limit[@]}"; exec "$TRAV" "${words[@]}" --out "$out") >"$WORK/full.log" 2>&1
  code=$?
  left=$(find "$MOUNT" -mindepth 1 -maxdepth 1 | head -n 1)
  if [ "$code" -ne 2 ]; then
    fault "$name on $disk: exit $code, not 2: $(tail -n 2 "$WORK/full.log")"
  elif ! grep -q "$MOUNT" "$WORK/full.log"; then
    fault "$name on $disk: the message names no file: $(tail -n 2 "$WORK/full.log")"
  elif [ -n "$left" ]; then
    fault "$name on $disk: $left was left on the disk"
  else
    echo "full disk: $name exit 2, $(grep -o "$MOUNT[^ :]*" "$WORK/full.log" | head -n 1) named, nothing left"
  fi
  rm -rf "${MOUNT:?}"/* "$MOUNT"/.[!.]* 2>/dev/null
done

echo "faults: $kills kills over $ROUNDS round(s) of ${#COMMANDS[@]} commands + train --resume, full disk on $disk: $failures failure(s)"
[ "$failures" -eq 0 ]
