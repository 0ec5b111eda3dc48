#!/usr/bin/env bash
# Configures and builds kytoon (Release, Ninja) into build/. Extra arguments go to CMake,
# e.g. scripts/build.sh -DKYTOON_WERROR=ON.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release "$@"
cmake --build build --parallel "$(nproc)"
