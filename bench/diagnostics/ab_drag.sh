#!/usr/bin/env bash
# A/B of two dem_plate_drag binaries on a 30 mm drag of the small scene through one prepared
# bed (a run's bed/ folder): interleaved rounds, 1 and 2 threads; prints each binary's median
# drag wall time per thread count and whether their drag.csv files are the same bytes.
#
#   bench/diagnostics/ab_drag.sh BED_DIR ROUNDS BIN_A BIN_B
#
# BED_DIR: the bed/ folder of a run of configs/plate_drag_small.yaml (dem_plate_drag
# configs/plate_drag_small.yaml --out DIR makes DIR/bed). Stop anything else running.
set -euo pipefail
if [ $# -ne 4 ]; then sed -n 2,9p "$0"; exit 2; fi
bed=$1 rounds=$2 a=$3 b=$4
root="$(cd "$(dirname "$0")/../.." && pwd)"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# the small scene with a 30 mm drag and its windows scaled to it, its mesh by absolute path
sed -e "s|mesh: ../meshes/|mesh: $root/meshes/|" -e 's|distance_mm: 90|distance_mm: 30|' \
    -e 's|steady_window_mm: \[65, 90\]|steady_window_mm: [20, 30]|' \
    -e 's|yield_distance_mm: 37.5|yield_distance_mm: 15|' \
    -e 's|phi_f_ranges_mm: .*|phi_f_ranges_mm: [[5, 10], [10, 15], [15, 20]]|' \
    -e 's|  fields: .*||' "$root/configs/plate_drag_small.yaml" > "$work/drag_short.yaml"
for r in $(seq "$rounds"); do
  for t in 1 2; do
    for side in a b; do
      bin=$a; [ $side = b ] && bin=$b
      "$bin" "$work/drag_short.yaml" --bed "$bed" --out "$work/$side" --threads $t --no-plots \
        --quiet --overwrite > /dev/null
      w=$(grep -o '"drag_wall_time_s": [0-9.e+-]*' "$work/$side/summary.json" | awk '{print $2}')
      echo "$t $side $w" >> "$work/times"
      cp "$work/$side/drag.csv" "$work/drag_${side}_$t.csv"
    done
  done
done
for t in 1 2; do
  med() { grep "^$t $1 " "$work/times" | awk '{print $3}' | sort -g | awk '{v[NR]=$1} END {print v[int((NR+1)/2)]}'; }
  ma=$(med a) mb=$(med b)
  same=$(cmp -s "$work/drag_a_$t.csv" "$work/drag_b_$t.csv" && echo same || echo DIFFERENT)
  echo "threads=$t: median drag wall time A $ma s, B $mb s, B/A $(awk -v x="$mb" -v y="$ma" 'BEGIN {printf "%.3f", x / y}'); drag.csv $same"
done
