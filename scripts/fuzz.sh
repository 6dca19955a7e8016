#!/usr/bin/env bash
# The libFuzzer harnesses of tests/fuzz (one per loader): builds them with clang, ASan + UBSan + libFuzzer, into
# build/fuzz and runs each on a copy of its seed corpus, tests/fuzz/corpus/<harness>/ (the seeds stay as they are).
#
#   scripts/fuzz.sh                    every harness, 10 s each
#   scripts/fuzz.sh 60 pcd map_yaml    the named harnesses, 60 s each
#   TRAV_FUZZ_RUNS=1000000 scripts/fuzz.sh    a number of executions each instead of a time (the long run)
#   TRAV_FUZZ_RUNS=2000 TRAV_FUZZ_SEED=1 scripts/fuzz.sh    what CI runs: the same inputs every time
#
# A finding (a crash, a sanitizer report, an exception other than trav::InputError, a 10 s input, 4 GiB of
# memory) stops its harness and leaves the input in build/fuzz/findings/<harness>/: make it a regression test.
# Exit code 1 when any harness had a finding.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)
JOBS=${TRAV_JOBS:-$(nproc)}
if [ "${1:-}" = "-h" ] || [ "${1:-}" = "--help" ]; then
  sed -n '2,13p' "$0" | sed 's/^# \{0,1\}//'
  exit 0
fi
SECONDS_EACH=10
if [ $# -gt 0 ] && [[ "$1" =~ ^[0-9]+$ ]]; then
  SECONDS_EACH=$1
  shift
fi
CORPUS=$ROOT/tests/fuzz/corpus
if [ $# -gt 0 ]; then
  HARNESSES=("$@")
else
  mapfile -t HARNESSES < <(ls "$CORPUS")
fi
for name in "${HARNESSES[@]}"; do
  [ -d "$CORPUS/$name" ] || { echo "fuzz: no harness '$name' (known: $(ls "$CORPUS" | tr '\n' ' '))" >&2; exit 2; }
done

BUILD=$ROOT/build/fuzz
mkdir -p "$BUILD"
CC=clang CXX=clang++ cmake -S "$ROOT" -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTRAV_SANITIZE=ON \
  -DTRAV_BUILD_FUZZERS=ON -DTRAV_BUILD_LEARNING=OFF -DTRAV_BUILD_DEMOS=OFF -DTRAV_BUILD_BENCHMARKS=OFF \
  -DTRAV_INSTALL_TEST=OFF -DTRAV_SLOW_TESTS=OFF -DTRAV_PRECOMPILE_HEADERS=OFF -DTRAV_TEST_DIRS=fuzz \
  >"$BUILD.configure.log" 2>&1 || { cat "$BUILD.configure.log"; exit 1; }
targets=()
for name in "${HARNESSES[@]}"; do targets+=("trav_fuzz_$name"); done
cmake --build "$BUILD" -j "$JOBS" --target "${targets[@]}"

export ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=0 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
limit=(-max_total_time="$SECONDS_EACH")
[ -n "${TRAV_FUZZ_RUNS:-}" ] && limit=(-runs="$TRAV_FUZZ_RUNS")
[ -n "${TRAV_FUZZ_SEED:-}" ] && limit+=(-seed="$TRAV_FUZZ_SEED")
failed=0
printf '%-20s %12s %8s  %s\n' harness executions seconds result
for name in "${HARNESSES[@]}"; do
  work=$BUILD/corpus/$name
  findings=$BUILD/findings/$name
  mkdir -p "$work" "$findings"
  cp -n "$CORPUS/$name"/* "$work"/ 2>/dev/null || true
  log=$BUILD/$name.log
  start=$(date +%s)
  if "$BUILD/tests/fuzz/trav_fuzz_$name" "${limit[@]}" -rss_limit_mb=4096 -timeout=10 -print_final_stats=1 \
      -artifact_prefix="$findings/" "$work" >"$log" 2>&1; then
    result="0 findings"
  else
    result="FINDING: $(ls "$findings" | head -1) (log: $log)"
    failed=1
  fi
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  printf '%-20s %12s %8s  %s\n' "$name" "${runs:-?}" "$(( $(date +%s) - start ))" "$result"
done
exit $failed
