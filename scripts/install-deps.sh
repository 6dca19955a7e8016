#!/usr/bin/env bash
# Installs every Debian 12 package trav needs to build, test and run. Idempotent: packages already
# present are left alone, so CI can run it first every time.
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev libompl-dev libopencv-dev libyaml-cpp-dev nlohmann-json3-dev libcli11-dev
  libpcl-dev liboctomap-dev libtorch-dev libgloo-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  clang libclang-rt-14-dev
  libopenblas0-openmp
)

missing=()
for package in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$package")
  fi
done

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi

if [ "${#missing[@]}" -gt 0 ]; then
  echo "install-deps: installing ${missing[*]}"
  $SUDO apt-get update -q
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
else
  echo "install-deps: all ${#PACKAGES[@]} packages present"
fi

# LibTorch's matrix products go through the system BLAS: the reference BLAS is ~20x slower than
# OpenBLAS here, so select OpenBLAS (OpenMP build) when it is installed.
for alternative in libblas.so.3-x86_64-linux-gnu liblapack.so.3-x86_64-linux-gnu; do
  target=$(update-alternatives --list "$alternative" 2>/dev/null | grep openblas-openmp | head -n1 || true)
  if [ -n "$target" ]; then
    $SUDO update-alternatives --set "$alternative" "$target" >/dev/null
  fi
done
