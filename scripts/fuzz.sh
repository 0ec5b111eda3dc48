#!/usr/bin/env bash
# Builds the libFuzzer targets of kytoon's readers (clang++-14, ASan + UBSan) in build-fuzz/
# and runs each for SECONDS (default 60). Seeds: fuzz/corpus/<target>/ (read only); inputs
# that add coverage go to build-fuzz/corpus/<target>/; findings (crash, uncaught exception,
# hang over 10 s, over 2 GB) to fuzz/crashes/<target>/. fuzz/<target>.dict, if present, is
# the target's libFuzzer dictionary. Exits non-zero on any finding.
# Usage: scripts/fuzz.sh [SECONDS] [TARGET ...]   (docs/testing.md)
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
shift || true
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  read -r -a targets < <(sed -n 's/^set(KYTOON_FUZZ_TARGETS \(.*\))$/\1/p' fuzz/targets.cmake)
fi

cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_COMPILER=clang++-14 -DKYTOON_FUZZ=ON -DBUILD_TESTING=OFF \
  -DKYTOON_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build build-fuzz --parallel "$(nproc)" --target "${targets[@]/#/fuzz_}"

export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
failed=()
for t in "${targets[@]}"; do
  mkdir -p "build-fuzz/corpus/$t" "fuzz/crashes/$t"
  log="build-fuzz/fuzz-$t.log"
  dict=()
  if [ -f "fuzz/$t.dict" ]; then dict=(-dict="fuzz/$t.dict"); fi
  echo "fuzz: $t for ${seconds} s (log $log)"
  if "build-fuzz/fuzz/fuzz_$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 "${dict[@]}" \
       -print_final_stats=1 -artifact_prefix="fuzz/crashes/$t/" \
       "build-fuzz/corpus/$t" "fuzz/corpus/$t" >"$log" 2>&1; then
    grep -E "^stat::(number_of_executed_units|average_exec_per_sec|peak_rss_mb)|^#[0-9]+.*DONE" "$log" |
      sed "s/^/  /" || true
  else
    echo "fuzz: $t FOUND A PROBLEM; input in fuzz/crashes/$t/, report:"
    grep -E "ERROR|SUMMARY|kytoon fuzz|Test unit written|timeout|out-of-memory" "$log" | head -20 | sed "s/^/  /"
    failed+=("$t")
  fi
done
if [ ${#failed[@]} -ne 0 ]; then
  echo "fuzz: findings in ${failed[*]}"
  exit 1
fi
echo "fuzz: no finding in ${targets[*]}"
