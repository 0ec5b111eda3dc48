#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine: install the packages, build, run both stability
# sweeps of the shipped default scenario (the LRC reference balloon) with the 1973 model and
# with the full nonlinear model linearized at each speed (dynamic tether, body added mass),
# print the critical speed under both side by side, then cross-check its least-stable
# longitudinal mode at 30 m/s against the nonlinear model (report, linearized and fitted
# roots side by side), and render a short movie of the least-stable mode there.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
./build/app/kytoon sweep scenarios/lrc-reference.toml --out kytoon-results/lrc-reference "$@"
./build/app/kytoon sweep scenarios/lrc-reference.toml --model linearized --tether dynamic \
  --added-mass body --out kytoon-results/lrc-reference-full-model

# The critical speeds of one axis folder of a sweep, from its critical.csv (columns
# mode,V,re,im,kind,name,direction,valid,reason): "<name> (<mode>) unstable above V m/s", or
# "none" and whether every root is damped at every speed (roots.csv).
critical() {
  awk -F, '
    FNR == 1 { next }
    FILENAME ~ /roots.csv$/ { if (!seen++ || $2 + 0 > most) most = $2 + 0; next }
    {
      printf "%s%s (%s) %s %.3f m/s%s", sep, $6, $1, $7, $2, $8 == "no" ? " (model not valid there)" : ""
      sep = "; "
    }
    END {
      if (sep == "") printf "none, %s", most < 0 ? "damped at every speed" : "but some root has Re >= 0 (see events.csv)"
      print ""
    }' "$1/roots.csv" "$1/critical.csv"
}
echo
echo "Critical wind speed of the reference balloon, where a mode's damping changes sign:"
for model in "1973 model (Neumark's massless cable, the report's added masses):lrc-reference" \
             "full model (dynamic 40-segment tether, body-axis added mass):lrc-reference-full-model"; do
  dir="kytoon-results/${model##*:}"
  echo "  ${model%%:*}"
  echo "    longitudinal: $(critical "$dir/longitudinal");  lateral: $(critical "$dir/lateral")"
done
echo "  (tables in kytoon-results/lrc-reference/ and kytoon-results/lrc-reference-full-model/;"
echo "  docs/validation.md, \"The full model's sweep\", compares the models)"
echo

./build/app/kytoon crosscheck scenarios/lrc-reference.toml --axis longitudinal --speed 30 \
  --mode least-stable --out kytoon-results/lrc-reference-crosscheck
./build/app/kytoon render --case kytoon-results/lrc-reference --mode least-stable --speed 30 \
  --mp4 --out kytoon-results/lrc-reference-movie
