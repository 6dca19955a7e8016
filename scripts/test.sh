#!/usr/bin/env bash
# The test command: installs the Debian packages, builds trav and runs every test.
#   scripts/test.sh           what CI runs: the Release build with the suites that need it, then the ASan+UBSan
#                             build with every other suite, then TSan on the threaded suites
#   scripts/test.sh --quick   the Release build and every suite in it (no sanitizers)
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)
JOBS=${TRAV_JOBS:-$(nproc)}
QUICK=0
[ "${1:-}" = "--quick" ] && QUICK=1

bash scripts/install-deps.sh

build_and_test() {  # name, ctest filter ('' = all), cmake args...
  local name=$1 filter=$2
  shift 2
  local dir="$ROOT/build/$name"
  echo "=== trav tests: $name ==="
  cmake -S "$ROOT" -B "$dir" -G Ninja "$@" >"$dir.configure.log" 2>&1 || { cat "$dir.configure.log"; return 1; }
  cmake --build "$dir" -j "$JOBS"
  if [ -n "$filter" ]; then
    ctest --test-dir "$dir" --output-on-failure -j "$JOBS" -R "$filter"
  else
    ctest --test-dir "$dir" --output-on-failure -j "$JOBS"
  fi
}

mkdir -p build
if [ "$QUICK" -eq 1 ]; then
  build_and_test release "" -DCMAKE_BUILD_TYPE=Release -DTRAV_TEST_DIRS=
else
  # CI runs each test once where it checks most: the Release job builds the whole library and command line
  # but only the suites that the ASan+UBSan job below does not run (TRAV_SLOW_TESTS' end-to-end tests in online/
  # and demos/, the installed-package consumer, the benchmarks' build) and those whose optimised build is what
  # they check (the OMPL-facing core, curves, plugin and planners suites, the command line and its bad-input
  # catalogue and trav_process_tests: signals, a full disk, trav train --nproc 2), and eval's (its
  # trav_eval_cli_tests needs the command line, which the ASan+UBSan job does not build); every other suite runs
  # under ASan+UBSan only. Building the perception and learning suites twice was ~8 of CI's 45 minutes.
  build_and_test release "" -DCMAKE_BUILD_TYPE=Release \
    "-DTRAV_TEST_DIRS=core;curves;eval;plugin;planners;online;demos;cli;consumer;benchmarks"
  # kill -9 at seeded random moments of simulate, bev, train, train --resume and run, and a full disk (the long
  # form, with reproduce and 5 rounds: docs/RELIABILITY.md).
  echo "=== trav tests: faults ==="
  TRAV="$ROOT/build/release/demos/trav" bash scripts/faults.sh 1 --short
fi
if [ "$QUICK" -eq 0 ]; then
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
  # The end-to-end tests (TRAV_SLOW_TESTS: training on a generated drive, trav reproduce --quick) run in Release
  # only: under ASan the first took 19 minutes (it passed), and each of their parts (simulator, dataset, trainer,
  # baselines, cost layer, CLI) has its own suite here.
  # One process per test executable here (TRAV_TEST_PROCESS_PER_EXECUTABLE): a process costs ~0.5 s under ASan.
  # The command line is not built here (TRAV_BUILD_DEMOS=OFF): its suites (trav_cli_tests, trav_eval_cli_tests) run
  # in Release above, where they ran anyway; under ASan they were ~100 trav processes, 267 s on the critical path of
  # this stage on 2026-12-25 (passed clean), and the trav binary's compile. The libraries those processes run have
  # their own suites here.
  build_and_test asan-ubsan "" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTRAV_SANITIZE=ON -DTRAV_TEST_DIRS= \
    -DTRAV_BUILD_BENCHMARKS=OFF -DTRAV_BUILD_DEMOS=OFF -DTRAV_INSTALL_TEST=OFF -DTRAV_SLOW_TESTS=OFF \
    -DTRAV_TEST_PROCESS_PER_EXECUTABLE=ON
  export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$ROOT/tests/tsan.supp"
  # The threaded code: the cost layer's snapshots under concurrent publish and solve, planners on threads, and
  # the live layer updating on its own thread (obstacle detector beside it) while Hybrid-A* plans. Only the
  # test folders named here: the other learning suites run LibTorch's OpenMP threads, which TSan cannot see.
  build_and_test tsan "Concurrent|Thread|CostLayer|LiveLayer" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTRAV_TSAN=ON \
    -DTRAV_BUILD_BENCHMARKS=OFF -DTRAV_BUILD_DEMOS=OFF -DTRAV_INSTALL_TEST=OFF \
    "-DTRAV_TEST_DIRS=core;curves;plugin;planners;live"
  # Every loader's libFuzzer harness (clang, ASan + UBSan) on its seed corpus plus 2000 mutations of a fixed seed:
  # the same inputs every run (scripts/fuzz.sh; the long runs are recorded in docs/RELIABILITY.md).
  echo "=== trav tests: fuzz ==="
  TRAV_FUZZ_RUNS=2000 TRAV_FUZZ_SEED=1 bash scripts/fuzz.sh
fi
echo "=== trav tests: all passed ==="
