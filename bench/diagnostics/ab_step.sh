#!/usr/bin/env bash
# A/B of the step between dem_bench binaries built from different code: each repeat runs
# every binary once per bed size, interleaved (so the machine's drift hits all alike), each
# run pinned to the same core (on these 2-vCPU machines one core can run 0.7-0.8x the
# other; unpinned 1-thread timings swing with the core the scheduler picks). Prints the
# median and the spread of `dem_bench phases` step_total and pair_forces, ns per particle-step.
#
#   bench/diagnostics/ab_step.sh "100000 1000000" REPS THREADS BIN_A BIN_B [BIN_C ...]
#
# Environment: STEPS (steps per timed phase, default 100), CPUS (taskset list, default 0;
# "0,1" for 2 threads), CACHE (the settled tile's folder, default build-bench/bench-cache).
# Build each binary with `cmake --build build-bench --target dem_bench` and copy
# build-bench/tools/dem_bench aside before changing the code. Stop anything else running.
set -euo pipefail
if [ $# -lt 4 ]; then
  sed -n 2,13p "$0"
  exit 2
fi
sizes=$1 reps=$2 threads=$3
shift 3
steps=${STEPS:-100} cpus=${CPUS:-0} cache=${CACHE:-build-bench/bench-cache}
mkdir -p "$cache"
log=$(mktemp)
trap 'rm -f "$log"' EXIT
for r in $(seq "$reps"); do
  for n in $sizes; do
    for b in "$@"; do
      [ -x "$b" ] || { echo "ab_step: $b is not an executable" >&2; exit 2; }
      out=$(taskset -c "$cpus" "$b" phases --bed rest --n "$n" --threads "$threads" \
              --steps "$steps" --reps 1 --cache "$cache" --csv /dev/null 2>&1) ||
        { echo "ab_step: $b failed at n=$n:" >&2; echo "$out" >&2; exit 1; }
      for ph in step_total pair_forces; do
        # "phases n=N threads=T NAME S s/call NS ns/particle P% of a step"
        ns=$(echo "$out" | awk -v ph="$ph" '$1 == "phases" && $4 == ph { print $7; exit }')
        [ -n "$ns" ] || { echo "ab_step: no $ph line from $b at n=$n" >&2; exit 1; }
        echo "$b $n $ph $ns" >> "$log"
        echo "rep $r n=$n $ph $(basename "$b"): $ns ns"
      done
    done
  done
done
/usr/bin/python3 - "$log" <<'EOF'
import sys, statistics as st
rows = [l.split() for l in open(sys.argv[1]) if len(l.split()) == 4]
keys = []
for b, n, ph, v in rows:
    if (n, ph, b) not in keys: keys.append((n, ph, b))
print("n         phase        median    min    max  binary")
for n, ph, b in sorted(keys, key=lambda k: (int(k[0]), k[1])):
    v = [float(r[3]) for r in rows if (r[1], r[2], r[0]) == (n, ph, b)]
    print(f"{n:<9} {ph:<11} {st.median(v):7.1f} {min(v):6.1f} {max(v):6.1f}  {b}")
EOF
