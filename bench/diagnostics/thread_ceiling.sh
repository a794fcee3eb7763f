#!/usr/bin/env bash
# What 2 threads can gain on this machine, and what they do gain, for one plate drag.
#
#   bench/diagnostics/thread_ceiling.sh BIN/dem_plate_drag CONFIG.yaml [REPS]
#   bench/diagnostics/thread_ceiling.sh BIN/dem_bench N [REPS]     (the bed at rest of N particles;
#                                                                STEPS steps per run, default 600)
#
# Each repeat runs the drag four times, interleaved: 1 thread pinned to cpu0, 1 thread
# pinned to cpu1, 2 threads on both, and two 1-thread drags at once, one pinned to each cpu
# (c0, c1). Prints the particle-steps/s of each (medians over the repeats, and each repeat),
# the time a cache line takes from one cpu to the other (core_to_core.sh),
# and, per repeat:
#   speedup  = r2 / max(r0, r1)          (the issue's "from 1 to 2 threads", against the faster core)
#   ceiling  = (r0 + r1) / max(r0, r1)   (the most an ideal split of the work can reach when
#                                         the two cores do not run at the same speed)
#   ceiling at once = (c0 + c1) / max(r0, r1)  (the same, with both cpus busy: what two
#                                         independent drags get; below the ceiling when the
#                                         two vCPUs share a core or its caches)
#   parallel efficiency = r2 / (r0 + r1), and against the ceiling at once, r2 / (c0 + c1)
# On these 2-vCPU machines one core can run 0.7-0.8x the other, for minutes at a time, and
# the host can place the two vCPUs on two core complexes (a line takes about 220 ns), on one
# (50-80 ns), or on the two hyperthreads of one core (35-47 ns, and two drags at once run at
# about 0.6x each: docs/performance.md#noise). So the ceiling can be well below 2 and a
# 1.8x speedup out of reach of any code. Stop anything else running first.
set -euo pipefail
if [ $# -lt 2 ]; then
  sed -n 2,24p "$0"
  exit 2
fi
bin=$1 config=$2 reps=${3:-3}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
rate() {  # $1 cpus, $2 threads[, $3 run name] -> particle_steps_per_s of the run
  local d="$work/run${3:-}"
  if [ "$(basename "$bin")" = dem_bench ]; then
    rm -f "$d.csv"
    taskset -c "$1" "$bin" speed --bed rest --n "$config" --variants full --threads "$2" --reps 1 \
      --steps "${STEPS:-600}" --warmup 20 --cache "${CACHE:-build-bench/bench-cache}" \
      --csv "$d.csv" >"$d.log" 2>&1 ||
      { echo "thread_ceiling: $bin failed (cpus $1, threads $2):" >&2; tail -20 "$d.log" >&2; exit 1; }
    /usr/bin/python3 -c 'import csv,sys; print(list(csv.DictReader(open(sys.argv[1])))[-1]["particle_steps_per_s"])' "$d.csv"
    return
  fi
  taskset -c "$1" "$bin" "$config" --out "$d" --threads "$2" --overwrite --no-plots >"$d.log" 2>&1 ||
    { echo "thread_ceiling: $bin failed (cpus $1, threads $2):" >&2; tail -20 "$d.log" >&2; exit 1; }
  /usr/bin/python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["particle_steps_per_s"])' "$d/summary.json"
}
for r in $(seq "$reps"); do
  line=" (a line from cpu to cpu: $("$(dirname "$0")/core_to_core.sh"))"
  r0=$(rate 0 1) r1=$(rate 1 1) r2=$(rate 0,1 2)
  rate 0 1 a >"$work/c0" & rate 1 1 b >"$work/c1"; wait
  c0=$(cat "$work/c0") c1=$(cat "$work/c1")
  echo "$r0 $r1 $r2 $c0 $c1" >>"$work/rates"
  echo "repeat $r$line: cpu0 1 thread $r0, cpu1 1 thread $r1, 2 threads $r2, at once $c0 + $c1"
done
/usr/bin/python3 - "$work/rates" <<'EOF'
import sys, statistics as st
rows = [[float(x) for x in l.split()] for l in open(sys.argv[1])]
sp = [r2 / max(r0, r1) for r0, r1, r2, c0, c1 in rows]
ce = [(r0 + r1) / max(r0, r1) for r0, r1, r2, c0, c1 in rows]
co = [(c0 + c1) / max(r0, r1) for r0, r1, r2, c0, c1 in rows]
ef = [r2 / (r0 + r1) for r0, r1, r2, c0, c1 in rows]
eo = [r2 / (c0 + c1) for r0, r1, r2, c0, c1 in rows]
med = lambda k: st.median(r[k] for r in rows)
print(f"medians: cpu0 {med(0):.3e}, cpu1 {med(1):.3e}, 2 threads {med(2):.3e}, at once "
      f"{med(3):.3e} + {med(4):.3e} particle-steps/s")
show = lambda name, v: print(f"{name:34s}" + " ".join(f"{x:.2f}" for x in v) + f"  (median {st.median(v):.2f})")
show("speedup over the faster core:", sp)
show("ceiling (r0 + r1) / max:", ce)
show("ceiling at once (c0 + c1) / max:", co)
show("parallel efficiency r2/(r0+r1):", ef)
show("efficiency at once r2/(c0+c1):", eo)
EOF
