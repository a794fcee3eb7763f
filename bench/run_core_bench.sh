#!/usr/bin/env bash
# The core benchmark: builds dem_bench (Release, -march=native), runs
# every case, profiles the step with perf, writes bench/results/<machine>/*.csv and regenerates
# the performance table (README.md block, docs/perf_table.md).
#
#   bench/run_core_bench.sh            # full run, about 4 minutes on 2 cores
#   DEM_BENCH_QUICK=1 bench/run_core_bench.sh   # 1e4 and 15000 only, about 1 minute
#   DEM_BENCH_MACHINE=name ...         # results folder name (default: CPU model + CPU count)
#   DEM_BENCH_BIN=build/tools/dem_bench ...   # use this binary, build nothing
#
# Numbers on a shared machine are noisy: every case interleaves its variants and thread
# counts and reports medians and the best repeat (noise only adds time), with ratios
# measured within one run; the table uses the best repeats.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${DEM_BENCH_BUILD:-$root/build-bench}"
cpu="$(lscpu | sed -n 's/^Model name: *//p' | head -1)"
machine="${DEM_BENCH_MACHINE:-$(echo "${cpu:-unknown}" | tr 'A-Z' 'a-z' | tr -cs 'a-z0-9' '-' | sed 's/-$//')-$(nproc)cpu}"
out="$root/bench/results/$machine"
jobs="${DEM_BENCH_JOBS:-2}"

# build (Release, tuned for this CPU), or DEM_BENCH_BIN: an already built dem_bench of a
# Release build with DEM_NATIVE=ON (e.g. build/tools/dem_bench of tools/setup_and_test.sh)
if [ -n "${DEM_BENCH_BIN:-}" ]; then
  bench="$DEM_BENCH_BIN"
  mkdir -p "$build"
else
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DDEM_NATIVE=ON -DDEM_BUILD_TESTS=OFF >/dev/null
  cmake --build "$build" -j"$jobs" --target dem_bench >/dev/null
  bench="$build/tools/dem_bench"
fi
cache="$build/bench-cache"
mkdir -p "$cache" "$out"
rm -f "$out"/speed.csv "$out"/memory.csv "$out"/phases.csv

# the machine and the state of the tree, for the record; the core-to-core trip tells where
# the host placed the two vCPUs, which bounds the 2-thread column (core_to_core.sh)
{
  echo "core to core at start: $("$root/bench/diagnostics/core_to_core.sh")"
  echo "machine: $machine"
  echo "cpu: $cpu, $(nproc) CPUs"
  echo "compiler: $(c++ --version | head -1)"
  echo "flags: Release, -O3 -march=native (DEM_NATIVE=ON), -ffp-contract=off"
  echo "commit: $(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo none)$(git -C "$root" diff --quiet -- . ':!bench/results' 2>/dev/null || echo ' + uncommitted changes')"
  echo "date: $(date -u +%Y-%m-%dT%H:%MZ)"
  echo "load average at start: $(cut -d' ' -f1-3 /proc/loadavg)"
} > "$out/machine.txt"

# before each case, wait (up to DEM_BENCH_WAIT s) until other work uses less than
# DEM_BENCH_MAX_BUSY cores (sampled from /proc/stat over 2 s): on 2 shared cores, one other
# busy process makes 2-thread runs meaningless (OpenMP barriers spin against it)
max_busy="${DEM_BENCH_MAX_BUSY:-0.3}"
wait_s="${DEM_BENCH_WAIT:-90}"
busy_cores() {
  local a b
  a=$(awk '/^cpu /{print $2+$3+$4+$7+$8, $2+$3+$4+$5+$6+$7+$8}' /proc/stat); sleep 2
  b=$(awk '/^cpu /{print $2+$3+$4+$7+$8, $2+$3+$4+$5+$6+$7+$8}' /proc/stat)
  echo "$a $b" | awk -v n="$(nproc)" '{d=$4-$2; printf "%.2f", (d > 0 ? n*($3-$1)/d : 0)}'
}
wait_quiet() {
  local t=0 busy
  busy=$(busy_cores)
  while awk -v b="$busy" -v m="$max_busy" 'BEGIN{exit !(b > m)}' && [ "$t" -lt "$wait_s" ]; do
    sleep 3; t=$((t + 5)); busy=$(busy_cores)
  done
  echo "$busy"
}
run() {
  local busy; busy=$(wait_quiet)
  echo "+ dem_bench $* (other work: $busy cores busy)" >&2
  echo "$*: $busy cores busy with other work at start" >> "$out/machine.txt"
  "$bench" "$@" --cache "$cache"
}
"$bench" tile --cache "$cache"

quick="${DEM_BENCH_QUICK:-0}"
# beds at rest: every variant, 1 and 2 threads, interleaved repeats
run speed --bed rest --n 10000 --reps 7 --steps 400 --csv "$out/speed.csv"
run speed --bed rest --n 15000 --reps 7 --steps 400 --csv "$out/speed.csv"   # the LIGGGHTS bed
if [ "$quick" = 0 ]; then
  run speed --bed rest --n 100000 --reps 5 --steps 60 --csv "$out/speed.csv"
  # (5 repeats: with 3, one slow moment of the machine set the 2-thread column's best.
  # 30 steps a block: with 10 (0.5 s on 2 threads) the 8 Worlds of 500 MB taking turns cost
  # each block's first steps more than a long run pays, and 2 threads went 1.78x against
  # 1.81x with 30 in one sitting, where one World alone (thread_ceiling.sh) went 1.92x)
  run speed --bed rest --n 1000000 --reps 5 --steps 30 --warmup 2 --csv "$out/speed.csv"
fi
# beds settling: the full model; each block spans neighbour rebuilds. The 1e4 bed's blocks
# are 1500 steps (about 0.15 s): at 300 (0.03 s) one of this VM's 15 us gaps in one repeat
# moved its 2-thread ratio by 0.1 (docs/performance.md#core-benchmark)
run speed --bed settle --n 10000 --variants full --reps 5 --steps 1500 --csv "$out/speed.csv"
if [ "$quick" = 0 ]; then
  run speed --bed settle --n 100000 --variants full --reps 3 --steps 200 --csv "$out/speed.csv"
  run speed --bed settle --n 1000000 --variants full --reps 2 --steps 150 --warmup 2 --csv "$out/speed.csv"
fi
# memory, one World per process so that the peak RSS is that World's
for n in 10000 15000 $([ "$quick" = 0 ] && echo 100000 1000000); do
  run memory --bed rest --n "$n" --steps 10 --csv "$out/memory.csv"
done
# where the time goes: each phase timed on its own, and a perf profile of the whole step
run phases --bed rest --n 15000 --reps 5 --steps 200 --csv "$out/phases.csv"
if [ "$quick" = 0 ]; then
  run phases --bed rest --n 1000000 --reps 3 --steps 2 --csv "$out/phases.csv"
fi
if perf stat -e task-clock true >/dev/null 2>&1; then
  perf record -q -e cpu-clock -F 2000 -o "$build/perf.data" -- \
    "$bench" run --bed rest --n 15000 --threads 1 --steps 2000 --cache "$cache"
  perf report -i "$build/perf.data" --stdio --no-children --sort symbol --percent-limit 0.3 \
    2>/dev/null | grep -v '^$' | sed 's/[[:space:]]*$//' > "$out/perf_rest15000_1thread.txt"
else
  echo "perf is not usable here: no profile (try valgrind --tool=callgrind $bench run ...)" >&2
fi
echo "load average at end: $(cut -d' ' -f1-3 /proc/loadavg)" >> "$out/machine.txt"
echo "core to core at end: $("$root/bench/diagnostics/core_to_core.sh")" >> "$out/machine.txt"

python3 "$root/bench/update_readme.py"
echo "results in $out" >&2
