#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine: install the packages, build, run both stability
# sweeps of the shipped default scenario (the LRC reference balloon), then cross-check its
# least-stable longitudinal mode at 30 m/s against the nonlinear model (report, linearized and
# fitted roots side by side), and render a short movie of the least-stable mode there.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
./build/app/kytoon sweep scenarios/lrc-reference.toml --out kytoon-results/lrc-reference "$@"
./build/app/kytoon crosscheck scenarios/lrc-reference.toml --axis longitudinal --speed 30 \
  --mode least-stable --out kytoon-results/lrc-reference-crosscheck
./build/app/kytoon render --case kytoon-results/lrc-reference --mode least-stable --speed 30 \
  --mp4 --out kytoon-results/lrc-reference-movie
