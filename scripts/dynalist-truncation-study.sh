#!/usr/bin/env bash
# The truncation study of docs/dynalist.md: runs a shipped DYNALIST sample deck with its car
# component truncated to its k lowest modes (by |lambda|) for several k, and prints, against
# the untruncated system, the largest relative error of the system's lowest roots and the
# error of its least-damped root.
#   scripts/dynalist-truncation-study.sh 1|3 [KYTOON] [ROOTS]
# KYTOON: the executable (default build/app/kytoon); ROOTS: how many of the exact system's
# lowest roots (by |lambda|) are compared (default 12).
set -euo pipefail
cd "$(dirname "$0")/.."
sample=${1:?usage: $0 1|3 [KYTOON] [ROOTS]}
kytoon=${2:-build/app/kytoon}
nlow=${3:-12}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
deck=scenarios/dynalist-sample-$sample.deck
case $sample in
  1) modes=12; ks="2 4 6 8 10 12" ;;
  3) modes=28; ks="4 8 12 16 20 24 28" ;;
  *) echo "sample 1 or 3" >&2; exit 2 ;;
esac

# A deck keeping the k lowest car modes: the numbers modes-k+1 .. modes.
make_deck() {
  local k=$1 list="" i
  for ((i = modes - k + 1; i <= modes; i++)); do list+="$i,"; done
  local editt=" \$START NTYPE=2,\n \$END\n \$EDITT\n NMODE2(1)=$k,0,\n MODES(1,1)=$list\n \$END"
  if grep -q '\$EDITT' "$deck"; then
    # Replace the deck's own truncation group (sample 3).
    awk -v e="$editt" 'BEGIN{skip=0}
      /\$START NTYPE=2/ {skip=1; next}
      skip==1 && /\$EDITT/ {skip=2; next}
      skip==1 {next}
      skip==2 && /\$END/ {skip=0; gsub(/\\n/, "\n", e); print e; next}
      skip==2 {next}
      {print}' "$deck"
  else
    # Insert one before the synthesis (sample 1).
    awk -v e="$editt" '/\$START NTYPE=3/ && !done {gsub(/\\n/, "\n", e); print e; done=1} {print}' "$deck"
  fi
}

for k in $ks; do
  make_deck "$k" > "$work/k$k.deck"
  "$kytoon" dynalist "$work/k$k.deck" --out "$work/k$k" > /dev/null
done
exact="$work/k$modes/system/roots.csv"
printf '| car modes kept | system roots | largest relative error, %s lowest roots | least-damped root | its relative error |\n|---|---|---|---|---|\n' "$nlow"
for k in $ks; do
  awk -F, -v nlow="$nlow" -v k="$k" '
    FNR == 1 { next }
    NR == FNR { er[++ne] = $2; ei[ne] = $3; next }
    { tr[++nt] = $2; ti[nt] = $3 }
    END {
      # exact roots by ascending modulus
      for (i = 1; i <= ne; i++) { m[i] = sqrt(er[i]^2 + ei[i]^2); o[i] = i }
      for (i = 1; i <= ne; i++) for (j = i + 1; j <= ne; j++) if (m[o[j]] < m[o[i]]) { t = o[i]; o[i] = o[j]; o[j] = t }
      worst = 0
      for (a = 1; a <= nlow && a <= ne; a++) {
        i = o[a]; best = 1e300
        for (j = 1; j <= nt; j++) { d = sqrt((tr[j]-er[i])^2 + (ti[j]-ei[i])^2); if (d < best) best = d }
        if (best / m[i] > worst) worst = best / m[i]
      }
      # least-damped exact root (smallest -re/|lambda|, Im >= 0)
      ld = 0
      for (i = 1; i <= ne; i++) if (ei[i] >= 0 && (ld == 0 || -er[i]/m[i] < -er[ld]/m[ld])) ld = i
      best = 1e300
      for (j = 1; j <= nt; j++) { d = sqrt((tr[j]-er[ld])^2 + (ti[j]-ei[ld])^2); if (d < best) best = d }
      printf "| %d | %d | %.2e | %.6g %+.6gi | %.2e |\n", k, nt, worst, er[ld], ei[ld], best / m[ld]
    }' "$exact" "$work/k$k/system/roots.csv"
done
