#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine: install the packages, build, and run both
# stability sweeps of the shipped default scenario (the LRC reference balloon).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
./build/app/kytoon sweep scenarios/lrc-reference.toml --out kytoon-results/lrc-reference "$@"
