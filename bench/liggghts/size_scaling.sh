#!/usr/bin/env bash
# How the cost of a particle-step grows with the bed, in our engine and in LIGGGHTS 3.8, on
# the core benchmark's bed at rest (dem_bench's settled tile of 2500 particles, copied as
# dem_bench lays it out; LIGGGHTS reads the same positions through prepare.py rest). The
# benchmark asks for a cost per particle-step flat from 1e4 to 1e6; this shows what the peer
# code does on the same machine between a bed that fits in the L3 and beds that do not
# (docs/performance.md#against-liggghts).
#
#   bench/liggghts/size_scaling.sh ["15000 100000"] [REPS]
#
# One thread and one process, each run pinned to the same core (CPU, default 1: on these
# machines the two vCPUs can differ by 0.75x), the two codes interleaved. STEPS (default
# 1000) steps per run. Needs build/tools/dem_bench (tools/setup_and_test.sh) and liggghts
# (bench/liggghts/run_compare.sh installs it). Results in out/liggghts/size_scaling/.
set -euo pipefail
cd "$(dirname "$0")/../.."
sizes=${1:-"15000 100000"} reps=${2:-2} cpu=${CPU:-1} steps=${STEPS:-1000}
out=out/liggghts/size_scaling
py=/usr/bin/python3
command -v liggghts >/dev/null || { echo "size_scaling: liggghts is not installed (run bench/liggghts/run_compare.sh)" >&2; exit 2; }
[ -x build/tools/dem_bench ] || { echo "size_scaling: build/tools/dem_bench is missing (tools/setup_and_test.sh builds it)" >&2; exit 2; }
mkdir -p "$out" build/bench-cache
OMP_NUM_THREADS=1 build/tools/dem_bench tile --cache build/bench-cache
tile="$(ls build/bench-cache/tile_v2_2500_*.txt | head -1)"
for n in $sizes; do $py bench/liggghts/prepare.py rest "$tile" "$out/in_$n" "$n"; done
: >"$out/rates.txt"
for r in $(seq "$reps"); do
  for n in $sizes; do
    d="$out/ours_${n}_r$r"; rm -rf "$d"; mkdir -p "$d"
    taskset -c "$cpu" build/tools/dem_bench speed --bed rest --n "$n" --variants full --threads 1 \
      --reps 1 --steps "$steps" --warmup 20 --cache build/bench-cache --csv "$d/speed.csv" 2>"$d/log.txt"
    ours=$($py -c 'import csv,sys; r=list(csv.DictReader(open(sys.argv[1]))); print(r[-1]["ns_per_particle_step"])' "$d/speed.csv")
    d="$out/lig_${n}_r$r"; rm -rf "$d"; mkdir -p "$d"
    cp "$out/in_$n"/{bed.data,params.in,walls.in} "$d"/
    skin="$($py -c "import json; print(repr(json.load(open('$out/in_$n/vars.json'))['skin']))")"
    taskset -c "$cpu" liggghts -in bench/liggghts/in.rest_bed -log "$d/log.liggghts" -screen "$d/screen.txt" \
      -var wd "$d" -var dt 2.5e-6 -var skin "$skin" -var nsteps "$steps"
    lig=$($py -c '
import re, sys
m = re.findall(r"Loop time of (\S+) on \d+ procs for (\d+) steps with (\d+) atoms", open(sys.argv[1]).read())
t, s, a = m[-1]
print("%.2f" % (float(t) / int(s) / int(a) * 1e9))' "$d/log.liggghts")
    echo "$n $ours $lig" >>"$out/rates.txt"
    echo "repeat $r, $n particles: ours $ours ns, LIGGGHTS $lig ns per particle-step"
  done
done
$py - "$out/rates.txt" <<'EOF'
import sys, statistics as st
rows = [l.split() for l in open(sys.argv[1])]
sizes = sorted({int(r[0]) for r in rows})
med = {n: [st.median(float(r[k]) for r in rows if int(r[0]) == n) for k in (1, 2)] for n in sizes}
base = med[sizes[0]]
print("particles   ours ns  (vs %d)   LIGGGHTS ns  (vs %d)   LIGGGHTS / ours" % (sizes[0], sizes[0]))
for n in sizes:
    o, l = med[n]
    print("%9d   %7.1f  (%5.2fx)   %11.1f  (%5.2fx)   %6.2fx" % (n, o, o / base[0], l, l / base[1], l / o))
EOF
