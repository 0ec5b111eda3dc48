#!/usr/bin/env bash
# Builds everything with the tests (KYTOON_SANITIZE=ON: ASan + UBSan, any UB is fatal) into
# build-asan/ and runs ctest there. Extra arguments go to CMake. Needs the packages of
# scripts/install-deps.sh; docs/testing.md gives the timings.
set -euo pipefail
cd "$(dirname "$0")/.."
# -O1 -g1: the optimization ASan recommends, line tables for the reports; much quicker to
# compile than -O2 -g on the Eigen-heavy sources, and fast enough to run the simulations.
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" -DKYTOON_SANITIZE=ON \
  -DBUILD_TESTING=ON -DKYTOON_BUILD_BENCHMARKS=OFF "$@"
cmake --build build-asan --parallel "$(nproc)"
supp="$PWD/tests/sanitizer"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
if [ -f "$supp/lsan.supp" ]; then export LSAN_OPTIONS="suppressions=$supp/lsan.supp${LSAN_OPTIONS:+:$LSAN_OPTIONS}"; fi
ctest --test-dir build-asan --output-on-failure --parallel "$(nproc)"
