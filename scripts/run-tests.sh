#!/usr/bin/env bash
# Installs the packages, builds with warnings as errors, runs every test (ctest), then a
# short run of the fuzz targets on the readers of user input (KYTOON_FUZZ_SECONDS per
# target, default 10; 0 skips it; docs/testing.md).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh -DKYTOON_WERROR=ON -DBUILD_TESTING=ON
ctest --test-dir build --output-on-failure --parallel "$(nproc)"
fuzz_seconds="${KYTOON_FUZZ_SECONDS:-10}"
if [ "$fuzz_seconds" != 0 ]; then scripts/fuzz.sh "$fuzz_seconds"; fi
