#!/usr/bin/env bash
# Builds trav's OMPL-facing layers (core, curves, plugin, planners and their tests) against an OMPL release
# that Debian 12 does not package, and runs those tests.
#
#   scripts/check-ompl.sh 1.7.0      or      scripts/check-ompl.sh 2.0.0
#
# The OMPL source comes from ../shared/third-party/ompl-VERSION.tar.gz (BSD; never copied into the repo). Its
# core library alone (no Python bindings, demos, tests or apps) is built once into a cache folder,
# ${TRAV_OMPL_CACHE:-~/.cache/trav/ompl}/VERSION, which later runs reuse (10-17 minutes the first time on 2 cores).
# trav is then configured against that prefix with perception, learning and the command line off, so the check
# exercises exactly the code that includes OMPL. Not part of CI: run it before you stop whenever curves, plugin
# or planners change.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)
JOBS=${TRAV_JOBS:-$(nproc)}

usage() { sed -n '2,12p' "$0" | sed 's/^# \{0,1\}//'; }
if [ $# -ne 1 ] || [ "$1" = "-h" ] || [ "$1" = "--help" ]; then
  usage
  [ $# -eq 1 ] && exit 0 || exit 2
fi
VERSION=$1
SHARED=${TRAV_SHARED_DIR:-$ROOT/../shared}
TARBALL="$SHARED/third-party/ompl-$VERSION.tar.gz"
if [ ! -f "$TARBALL" ]; then
  echo "check-ompl: no OMPL source for version '$VERSION': $TARBALL does not exist" >&2
  echo "check-ompl: available: $(ls "$SHARED/third-party" 2>/dev/null | sed -n 's/^ompl-\(.*\)\.tar\.gz$/\1/p' | tr '\n' ' ')" >&2
  exit 2
fi

CACHE=${TRAV_OMPL_CACHE:-$HOME/.cache/trav/ompl}/$VERSION
PREFIX="$CACHE/install"
if [ ! -f "$PREFIX/.complete" ]; then
  echo "=== check-ompl: building OMPL $VERSION's core library into $PREFIX (once; 10-17 minutes) ==="
  rm -rf "$CACHE"
  mkdir -p "$CACHE"
  tar -xzf "$TARBALL" -C "$CACHE"
  SRC=$(find "$CACHE" -mindepth 1 -maxdepth 1 -type d -name 'ompl*' | head -n 1)
  [ -n "$SRC" ] || { echo "check-ompl: $TARBALL holds no ompl* folder" >&2; exit 2; }
  # Everything optional off: only libompl and its CMake package are needed.
  cmake -S "$SRC" -B "$CACHE/build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_INSTALL_PREFIX="$PREFIX" \
    -DOMPL_BUILD_DEMOS=OFF -DOMPL_BUILD_TESTS=OFF -DOMPL_BUILD_PYTHON_BINDINGS=OFF -DOMPL_BUILD_VAMP=OFF \
    -DOMPL_REGISTRATION=OFF -DOMPL_VERSIONED_INSTALL=OFF \
    -DCMAKE_DISABLE_FIND_PACKAGE_spot=ON -DCMAKE_DISABLE_FIND_PACKAGE_Triangle=ON \
    -DCMAKE_DISABLE_FIND_PACKAGE_flann=ON -DCMAKE_DISABLE_FIND_PACKAGE_Doxygen=ON \
    >"$CACHE/configure.log" 2>&1 || { tail -n 40 "$CACHE/configure.log"; exit 1; }
  cmake --build "$CACHE/build" -j "$JOBS" --target ompl
  cmake --install "$CACHE/build" >"$CACHE/install.log" 2>&1 || { tail -n 40 "$CACHE/install.log"; exit 1; }
  touch "$PREFIX/.complete"
fi

BUILD="$ROOT/build/ompl-$VERSION"
echo "=== check-ompl: trav's core, curves, plugin and planners against OMPL $VERSION ($PREFIX) ==="
cmake -S "$ROOT" -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$PREFIX" \
  -DTRAV_BUILD_PERCEPTION=OFF -DTRAV_BUILD_LEARNING=OFF -DTRAV_BUILD_DEMOS=OFF -DTRAV_BUILD_BENCHMARKS=OFF \
  -DTRAV_INSTALL_TEST=OFF -DTRAV_SLOW_TESTS=OFF >"$BUILD.configure.log" 2>&1 \
  || { cat "$BUILD.configure.log"; exit 1; }
grep -m1 "trav: OMPL" "$BUILD.configure.log" || true
cmake --build "$BUILD" -j "$JOBS"
ctest --test-dir "$BUILD" --output-on-failure -j "$JOBS"
echo "=== check-ompl: OMPL $VERSION passed ==="
