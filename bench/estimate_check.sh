#!/usr/bin/env bash
# The cost estimate's calibration block against a real drag, side by side (docs/accuracy.md,
# engine/study/plate_drag_estimate.cpp): the block's particle-steps/s that
# `dem_plate_drag --estimate` measures for the small and medium scenes, and the measured rate
# of the small scene's timing drag (configs/liggghts_small_timing.yaml; its bed comes from
# bench/liggghts/run_compare.sh, out/liggghts/bed.csv), at 1 and 2 threads, REPS rounds
# interleaved. Run it with nothing else busy: a 2-thread run on a shared core measures the
# contention (docs/performance.md).
#   bench/estimate_check.sh [REPS]     (build/ must hold a Release build)
set -euo pipefail
cd "$(dirname "$0")/.."
reps=${1:-2}
exe=build/tools/dem_plate_drag
[ -x "$exe" ] || { echo "estimate_check: build $exe first (tools/setup_and_test.sh)" >&2; exit 1; }
[ -f out/liggghts/bed.csv ] || { echo "estimate_check: out/liggghts/bed.csv is missing: run bench/liggghts/run_compare.sh once" >&2; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
rate() { grep -o '"particle_steps_per_s": *[0-9.e+]*' "$1" | grep -o '[0-9.e+]*$'; }
for r in $(seq "$reps"); do
  for t in 1 2; do
    for s in plate_drag_small plate_drag_medium; do
      b=$("$exe" "configs/$s.yaml" --estimate --threads "$t" | awk '/^speed/{print $2}')
      echo "round $r threads $t $s block $b"
    done
    "$exe" configs/liggghts_small_timing.yaml --out "$tmp/drag$t" --threads "$t" --overwrite \
      --no-plots --quiet > /dev/null
    echo "round $r threads $t small timing drag $(rate "$tmp/drag$t/summary.json")"
  done
done
