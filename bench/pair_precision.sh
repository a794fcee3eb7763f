#!/usr/bin/env bash
# What the precision of the pair results (precision.pair_results, docs/config.md "precision")
# costs and what it moves, single against double, on one build:
#  - cost: dem_bench's bed at rest, full model, variants full_single and full_double
#    interleaved in one run (medians of REPS repeats of STEPS steps), 1 and 2 threads, and the
#    pair buffer's bytes per particle (dem_bench memory);
#  - energy: the elastic gas of tests/integrate/energy_test.cpp, 1e5 steps, in each precision;
#  - history: the rotating static spring of tests/world/tangential_history_test.cpp, the
#    force's error against -k_t h in each precision;
#  - the plate drag: the study configs/accuracy_precision.yaml (run it first; STUDY= its
#    output folder): <F_D>, sigma_F and F_max/F_D(yield) of the double point, dragged through
#    the reference's bed, against the single reference and the packing noise.
# Writes bench/results/<machine>/pair_precision.csv and the page docs/precision.md, and keeps
# the study's study.csv and study.json in docs/precision_data/. The page records the commit;
# on a tree with uncommitted changes to tracked files it is not written (DOC= elsewhere to try).
#
#   bench/pair_precision.sh [BUILD_DIR]      (default: build; REPS=5 STEPS=100 SIZES="15000 100000")
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "${1:-}" = "-h" ] || [ "${1:-}" = "--help" ]; then
  sed -n '2,17p' "$0" | sed 's/^# \{0,1\}//'
  exit 0
fi
BUILD=${1:-build}
REPS=${REPS:-5}
STEPS=${STEPS:-100}
SIZES=${SIZES:-"15000 100000"}
STUDY=${STUDY:-out/accuracy-precision}
DOC=${DOC:-docs/precision.md}
MACHINE=${MACHINE:-amd-epyc-2cpu}
BENCH="$BUILD/tools/dem_bench"
for f in "$BENCH" "$BUILD/tests/integrate_energy_test" "$BUILD/tests/world_tangential_history_test"; do
  [ -x "$f" ] || { echo "pair_precision: $f is not built (cmake --build $BUILD)" >&2; exit 2; }
done
[ -f "$STUDY/study.csv" ] || {
  echo "pair_precision: no $STUDY/study.csv; run build/tools/dem_accuracy_study configs/accuracy_precision.yaml first" >&2
  exit 2
}
commit=$(git rev-parse --short HEAD)
dirty=$(git status --porcelain --untracked-files=no)
if [ -n "$dirty" ] && [ "$DOC" = docs/precision.md ]; then
  echo "pair_precision: uncommitted changes to tracked files; commit first (or DOC=/tmp/x.md)" >&2
  exit 2
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cache="$BUILD/bench-cache"
mkdir -p "$cache"

echo "pair_precision: cost (bed at rest, sizes $SIZES, $REPS repeats of $STEPS steps)" >&2
for n in $SIZES; do
  "$BENCH" speed --bed rest --n "$n" --variants full_single,full_double --threads 1,2 \
    --reps "$REPS" --steps "$STEPS" --cache "$cache" --csv "$tmp/speed.csv" >&2
  for v in full_single full_double; do
    "$BENCH" memory --bed rest --n "$n" --variant "$v" --cache "$cache" --csv "$tmp/memory.csv" >&2
  done
done
echo "pair_precision: energy and history tests" >&2
"$BUILD/tests/integrate_energy_test" -s | grep 'elastic gas, pair results' > "$tmp/energy.txt"
"$BUILD/tests/world_tangential_history_test" -s | grep 'rotating spring, pair results' > "$tmp/history.txt"

mkdir -p "bench/results/$MACHINE" docs/precision_data
cp "$STUDY/study.csv" "$STUDY/study.json" docs/precision_data/
python3 bench/pair_precision_report.py --tmp "$tmp" --study docs/precision_data \
  --commit "$commit" --reps "$REPS" --steps "$STEPS" \
  --csv "bench/results/$MACHINE/pair_precision.csv" --doc "$DOC"
echo "pair_precision: wrote $DOC and bench/results/$MACHINE/pair_precision.csv" >&2
