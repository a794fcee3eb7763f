#!/usr/bin/env bash
# What 2 threads can gain on this machine, and what they do gain, for one plate drag.
#
#   bench/diagnostics/thread_ceiling.sh BIN/dem_plate_drag CONFIG.yaml [REPS]
#   bench/diagnostics/thread_ceiling.sh BIN/dem_bench N [REPS]     (the bed at rest of N particles;
#                                                                STEPS steps per run, default 600)
#
# Each repeat runs the drag three times, interleaved: 1 thread pinned to cpu0, 1 thread
# pinned to cpu1, 2 threads on both. Prints the particle-steps/s of each (medians over the
# repeats, and each repeat), and, per repeat:
#   speedup  = r2 / max(r0, r1)          (the issue's "from 1 to 2 threads", against the faster core)
#   ceiling  = (r0 + r1) / max(r0, r1)   (the most an ideal split of the work can reach when
#                                         the two cores do not run at the same speed)
#   parallel efficiency = r2 / (r0 + r1)
# On these 2-vCPU machines one core can run 0.7-0.8x the other, for minutes at a time, so
# the ceiling is below 2 and a 1.8x speedup may be out of reach of any code. Stop anything
# else running first.
set -euo pipefail
if [ $# -lt 2 ]; then
  sed -n 2,17p "$0"
  exit 2
fi
bin=$1 config=$2 reps=${3:-3}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
rate() {  # $1 cpus, $2 threads -> particle_steps_per_s of the run
  local d="$work/run"
  if [ "$(basename "$bin")" = dem_bench ]; then
    rm -f "$work/speed.csv"
    taskset -c "$1" "$bin" speed --bed rest --n "$config" --variants full --threads "$2" --reps 1 \
      --steps "${STEPS:-600}" --warmup 20 --cache "${CACHE:-build-bench/bench-cache}" \
      --csv "$work/speed.csv" >"$work/log" 2>&1 ||
      { echo "thread_ceiling: $bin failed (cpus $1, threads $2):" >&2; tail -20 "$work/log" >&2; exit 1; }
    /usr/bin/python3 -c 'import csv,sys; print(list(csv.DictReader(open(sys.argv[1])))[-1]["particle_steps_per_s"])' "$work/speed.csv"
    return
  fi
  taskset -c "$1" "$bin" "$config" --out "$d" --threads "$2" --overwrite --no-plots >"$work/log" 2>&1 ||
    { echo "thread_ceiling: $bin failed (cpus $1, threads $2):" >&2; tail -20 "$work/log" >&2; exit 1; }
  /usr/bin/python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["particle_steps_per_s"])' "$d/summary.json"
}
for r in $(seq "$reps"); do
  r0=$(rate 0 1) r1=$(rate 1 1) r2=$(rate 0,1 2)
  echo "$r0 $r1 $r2" >>"$work/rates"
  echo "repeat $r: cpu0 1 thread $r0, cpu1 1 thread $r1, 2 threads $r2"
done
/usr/bin/python3 - "$work/rates" <<'EOF'
import sys, statistics as st
rows = [[float(x) for x in l.split()] for l in open(sys.argv[1])]
sp = [r2 / max(r0, r1) for r0, r1, r2 in rows]
ce = [(r0 + r1) / max(r0, r1) for r0, r1, r2 in rows]
ef = [r2 / (r0 + r1) for r0, r1, r2 in rows]
med = lambda k: st.median(r[k] for r in rows)
print(f"medians: cpu0 {med(0):.3e}, cpu1 {med(1):.3e}, 2 threads {med(2):.3e} particle-steps/s")
print("speedup over the faster core: " + " ".join(f"{x:.2f}" for x in sp) + f"  (median {st.median(sp):.2f})")
print("ceiling (r0 + r1) / max:      " + " ".join(f"{x:.2f}" for x in ce) + f"  (median {st.median(ce):.2f})")
print("parallel efficiency r2/(r0+r1): " + " ".join(f"{x:.2f}" for x in ef) + f"  (median {st.median(ef):.2f})")
EOF
