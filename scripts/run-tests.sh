#!/usr/bin/env bash
# Installs the packages, builds with warnings as errors, and runs every test (ctest).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh -DKYTOON_WERROR=ON -DBUILD_TESTING=ON
ctest --test-dir build --output-on-failure --parallel "$(nproc)"
