#!/usr/bin/env bash
# A parameter study on MPI ranks and after a kill:
#  1. `mpirun -n 2` writes the same study.csv as a serial run, byte for byte;
#  2. killing a rank (a worker, then rank 0) mid-study loses no finished case: every row of
#     the journal is complete and equal to the serial run's row of that case;
#  3. `--resume` (on 2 ranks, then serially) finishes it with the serial run's study.csv,
#     without running the finished cases again.
# Usage: study_mpi_test.sh KYTOON MPIEXEC SOURCE_DIR
set -euo pipefail
kytoon=$1 mpiexec=$2 src=$(cd "$3" && pwd)
work=$(mktemp -d "${TMPDIR:-/tmp}/kytoon-study-mpi.XXXXXX")
trap 'rm -rf "$work"' EXIT
# As root in CI containers; two ranks on however many cores the machine has.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
mpi=("$mpiexec" -n 2 --oversubscribe)
fail() { echo "FAIL: $*" >&2; exit 1; }

# 1. The shipped example on 1 process and on 2 ranks.
"$kytoon" study "$src/scenarios/lrc-clc-shr-study.toml" --threads 1 --no-plot --out "$work/serial" > /dev/null
"${mpi[@]}" "$kytoon" study "$src/scenarios/lrc-clc-shr-study.toml" --no-plot --out "$work/ranks" > "$work/ranks.txt"
grep -q "on 2 ranks" "$work/ranks.txt" || fail "the 2-rank run did not run on 2 ranks: $(cat "$work/ranks.txt")"
cmp "$work/serial/study.csv" "$work/ranks/study.csv" || fail "2 ranks and 1 process differ"
echo "2 ranks: study.csv identical to the serial run ($(($(wc -l < "$work/serial/study.csv") - 1)) cases)"

# Ranks that cannot read the study, or read another one, are reported by rank 0 and end the
# run with exit 2 (never a hang), as is a bad study file on 3 ranks.
sed -e 's/step = 10.0/step = 20.0/' -e "s|^base = .*|base = \"$src/scenarios/lrc-reference.toml\"|" \
  "$src/scenarios/lrc-clc-shr-study.toml" > "$work/other-study.toml"
set +e
timeout 60 "$mpiexec" -n 1 "$kytoon" study "$src/scenarios/lrc-clc-shr-study.toml" --out "$work/mixed" \
  : -n 1 "$kytoon" study "$work/other-study.toml" --out "$work/mixed" > "$work/mixed.txt" 2>&1
status=$?
timeout 60 "$mpiexec" -n 1 "$kytoon" study "$src/scenarios/lrc-clc-shr-study.toml" --out "$work/missing" \
  : -n 1 "$kytoon" study "$work/no-such-study.toml" --out "$work/missing" > "$work/missing.txt" 2>&1
status2=$?
printf 'base = "%s"\ncombine = "zip"\n[[parameter]]\nname = "CLC"\nvalues = [60, 70]\n[[parameter]]\nname = "SHR"\nvalues = [0.3]\n' \
  "$src/scenarios/lrc-reference.toml" > "$work/bad.toml"
timeout 60 "$mpiexec" -n 3 --oversubscribe "$kytoon" study "$work/bad.toml" --out "$work/bad" > "$work/bad.txt" 2>&1
status3=$?
set -e
[ $status = 2 ] && grep -q "rank 1 read another study file or base than rank 0" "$work/mixed.txt" \
  || fail "two studies on two ranks: exit $status, $(cat "$work/mixed.txt")"
[ $status2 = 2 ] && grep -q "rank 1 could not read the study or its base" "$work/missing.txt" \
  || fail "a rank without the study: exit $status2, $(cat "$work/missing.txt")"
[ $status3 = 2 ] && grep -q "bad.toml:.*parameter\[2\].values: combine = \"zip\"" "$work/bad.txt" \
  || fail "a bad study on 3 ranks: exit $status3, $(cat "$work/bad.txt")"
[ ! -e "$work/mixed" ] && [ ! -e "$work/missing" ] && [ ! -e "$work/bad" ] || fail "a refused study wrote its folder"
echo "ranks with another study, without the study, a bad study on 3 ranks: exit 2 with rank 0's message"

# 2. A study long enough to be killed: 2000-speed sweeps of both axes, 60 cases.
cat > "$work/long.toml" <<TOML
base = "$src/scenarios/lrc-reference.toml"
[[parameter]]
name = "CLC"
range = { from = 30.0, to = 148.0, step = 2.0 }
[[parameter]]
name = "NVEL"
values = [2000]
[[parameter]]
name = "DELV"
values = [0.025]
TOML
"$kytoon" study "$work/long.toml" --threads 1 --no-plot --out "$work/long-serial" > /dev/null
cases=$(($(wc -l < "$work/long-serial/study.csv") - 1))

# Every complete journal row equals the serial row of its case (without its seconds).
check_journal() {
  local journal=$1/journal.csv rows=0
  [ -f "$journal" ] || fail "no journal after the kill in $1"
  while IFS= read -r line; do
    case "$line" in case,*) continue ;; esac
    rows=$((rows + 1))
    row=${line%,*}
    n=${row%%,*}
    expected=$(sed -n "$((n + 1))p" "$work/long-serial/study.csv")
    [ "$row" = "$expected" ] || fail "journal row of case $n differs: '$row' vs '$expected'"
  done < "$journal"  # a last line cut short by the kill has no line break: read skips it
  echo "$rows"
}

kill_rank() {  # kill_rank RANK OUT: start on 2 ranks, kill -9 RANK once 5 cases are in
  local rank=$1 out=$2
  "${mpi[@]}" "$kytoon" study "$work/long.toml" --no-plot --out "$out" > "$out.txt" 2>&1 &
  local launcher=$! pid="" i
  for i in $(seq 1 600); do
    if [ -f "$out/journal.csv" ] && [ "$(wc -l < "$out/journal.csv")" -ge 6 ]; then break; fi
    sleep 0.05
  done
  for p in $(pgrep -f "kytoon study $work/long.toml" || true); do
    if tr '\0' '\n' < "/proc/$p/environ" 2>/dev/null | grep -qx "OMPI_COMM_WORLD_RANK=$rank"; then pid=$p; fi
  done
  [ -n "$pid" ] || fail "no rank $rank to kill"
  kill -9 "$pid"
  wait "$launcher" && fail "mpirun ended well after a rank was killed" || true
  local done_rows
  done_rows=$(check_journal "$out")
  [ "$done_rows" -lt "$cases" ] || fail "the study finished before the kill (rank $rank)"
  echo "killed rank $rank after $done_rows of $cases cases: every journal row complete and correct"
}

kill_rank 1 "$work/killed-1"
"${mpi[@]}" "$kytoon" study "$work/long.toml" --no-plot --resume --out "$work/killed-1" > "$work/resume-1.txt"
grep -q "finished earlier" "$work/resume-1.txt" || fail "the resume ran every case again: $(cat "$work/resume-1.txt")"
cmp "$work/long-serial/study.csv" "$work/killed-1/study.csv" || fail "resumed on 2 ranks: differs from serial"
echo "resumed on 2 ranks: $(grep -o '[0-9]* to run' "$work/resume-1.txt"); study.csv identical to the serial run"

kill_rank 0 "$work/killed-0"
"$kytoon" study "$work/long.toml" --no-plot --resume --out "$work/killed-0" > "$work/resume-0.txt"
grep -q "finished earlier" "$work/resume-0.txt" || fail "the resume ran every case again"
cmp "$work/long-serial/study.csv" "$work/killed-0/study.csv" || fail "resumed serially: differs from serial"
echo "resumed serially: $(grep -o '[0-9]* to run' "$work/resume-0.txt"); study.csv identical to the serial run"

# A serial study stopped by SIGTERM keeps its journal too.
"$kytoon" study "$work/long.toml" --threads 1 --no-plot --out "$work/term" > /dev/null 2>&1 &
pid=$!
for i in $(seq 1 600); do
  if [ -f "$work/term/journal.csv" ] && [ "$(wc -l < "$work/term/journal.csv")" -ge 4 ]; then break; fi
  sleep 0.05
done
kill -TERM "$pid"
wait "$pid" && fail "the study ended well after SIGTERM" || true
check_journal "$work/term" > /dev/null
"$kytoon" study "$work/long.toml" --no-plot --resume --out "$work/term" > /dev/null
cmp "$work/long-serial/study.csv" "$work/term/study.csv" || fail "resumed after SIGTERM: differs"
echo "SIGTERM: journal kept; resumed to the serial run's study.csv"
