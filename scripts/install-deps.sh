#!/usr/bin/env bash
# Installs every Debian 12 package kytoon needs to build, test, benchmark and render.
# Idempotent: packages already present are skipped; apt-get runs only when one is missing.
# Usage: scripts/install-deps.sh            (as root, or with sudo available)
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev            # linear algebra, eigenvalues
  libsundials-dev          # CVODE / IDA time integration
  libode-dev               # Open Dynamics Engine collision (ground contact)
  libosmesa6-dev           # off-screen OpenGL rendering
  libcairo2-dev            # 2-D plots
  libpng-dev               # PNG frames
  libosmesa6 libcairo2 libpng16-16   # the same, loaded at run time (render/lazy_library.h)
  libtomlplusplus-dev      # scenario files
  libcli11-dev             # command line
  libfmt-dev               # formatting
  nlohmann-json3-dev       # summary.json
  libboost-dev             # Boost.Math (quadrature, root finding; header-only)
  libmuparser-dev          # expression-valued coefficients
  libgtest-dev libgmock-dev googletest   # unit tests
  libbenchmark-dev         # Google Benchmark
  ffmpeg                   # MP4 from frame sequences
  clang-14 libclang-rt-14-dev   # libFuzzer targets (scripts/fuzz.sh): clang++-14, libclang_rt.fuzzer
  pybind11-dev python3-dev python3-numpy   # the Python module (python/, docs/python.md)
  python3-pytest python3-matplotlib        # its tests and its example
  libopenmpi-dev openmpi-bin               # parameter studies on MPI ranks (app/mpi_module.cc)
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages already installed"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install-deps: done"
