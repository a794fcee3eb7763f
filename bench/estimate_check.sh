#!/usr/bin/env bash
# The cost estimate against measured wall time (docs/accuracy.md,
# engine/study/plate_drag_estimate.cpp), in two ways. Run either with nothing else busy: a
# 2-thread run on a shared core measures the contention (docs/performance.md), and wall time
# measured beside other work says nothing about the estimate.
#
#   bench/estimate_check.sh [REPS]
#     The calibration block's particle-steps/s that `dem_plate_drag --estimate` measures for
#     the small and medium scenes, and the measured rate of the small scene's timing drag
#     (configs/liggghts_small_timing.yaml; its bed comes from bench/liggghts/run_compare.sh,
#     out/liggghts/bed.csv), at 1 and 2 threads, REPS rounds interleaved (default 2).
#
#   bench/estimate_check.sh --study [STUDY.yaml] [JOBS]
#     Runs the accuracy study STUDY.yaml (default tests/study/tiny_study.yaml, the unit test's
#     tiny study) into a scratch folder, JOBS points at a time (default 2) on 1 thread each,
#     and prints each point's estimated and measured wall time and their ratio
#     (wall_over_estimate of study.csv), then the study's total wall over total estimate. The
#     estimate claims a factor of two over a study; a point lasting a second or two can stray
#     further when the load changes between its calibration and its run.
#
# build/ must hold a Release build (tools/setup_and_test.sh).
set -euo pipefail
cd "$(dirname "$0")/.."

if [ "${1:-}" = "--study" ]; then
  study=${2:-tests/study/tiny_study.yaml}
  jobs=${3:-2}
  exe=build/tools/dem_accuracy_study
  [ -x "$exe" ] || { echo "estimate_check: build $exe first (tools/setup_and_test.sh)" >&2; exit 1; }
  tmp=$(mktemp -d)
  trap 'rm -rf "$tmp"' EXIT
  "$exe" "$study" --out "$tmp/study" --jobs "$jobs" --threads 1 --no-plots --quiet > "$tmp/log" 2>&1 ||
    { cat "$tmp/log" >&2; echo "estimate_check: the study failed" >&2; exit 1; }
  echo "study $study, $jobs points at a time, 1 thread each"
  awk -F, '
    NR == 1 { for (i = 1; i <= NF; ++i) col[$i] = i
              printf "%-28s %12s %12s %10s\n", "point", "estimated_s", "wall_s", "wall/est"
              next }
    { est = $col["estimated_s"]; wall = $col["wall_s"]
      printf "%-28s %12.3f %12.3f %10.3f\n", $col["point"], est, wall, $col["wall_over_estimate"]
      te += est; tw += wall }
    END { if (te > 0) printf "%-28s %12.3f %12.3f %10.3f\n", "study", te, tw, tw / te }
  ' "$tmp/study/study.csv"
  exit 0
fi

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
