#!/usr/bin/env bash
# A tool's cost against its tessellation (issue 39): runs bench/tool_tessellation_bench (one
# sphere at 80 to 1.3e6 triangles through one bed; 1 thread, so that a shared machine's other
# work moves every mesh's numbers alike), writes bench/results/<machine>/tool_tessellation.csv
# and regenerates the table in docs/tools.md (bench/tool_tessellation_report.py).
#
#   bench/tool_tessellation.sh                  # about 3 minutes on an idle core
#   DEM_BENCH_BIN=build/bench/tool_tessellation_bench bench/tool_tessellation.sh   # build nothing
#   DEM_BENCH_REPEATS=5 DEM_BENCH_STEPS=200 ...  # interleaved blocks per mesh, steps per block
#   DEM_BENCH_MACHINE=name ...                   # results folder (default: CPU model + CPU count)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cpu="$(lscpu | sed -n 's/^Model name: *//p' | head -1)"
machine="${DEM_BENCH_MACHINE:-$(echo "${cpu:-unknown}" | tr 'A-Z' 'a-z' | tr -cs 'a-z0-9' '-' | sed 's/-$//')-$(nproc)cpu}"
out="$root/bench/results/$machine"
if [ -n "${DEM_BENCH_BIN:-}" ]; then
  bench="$DEM_BENCH_BIN"
else
  build="${DEM_BENCH_BUILD:-$root/build}"
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$build" -j"${DEM_BENCH_JOBS:-2}" --target tool_tessellation_bench >/dev/null
  bench="$build/bench/tool_tessellation_bench"
fi
mkdir -p "$out"
csv="$out/tool_tessellation.csv"
OMP_NUM_THREADS=1 OMP_WAIT_POLICY=passive "$bench" "${DEM_BENCH_REPEATS:-5}" "${DEM_BENCH_STEPS:-200}" > "$csv.tmp"
mv "$csv.tmp" "$csv"
{
  echo "cpu: $cpu, $(nproc) CPUs; 1 thread"
  echo "commit: $(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo none)$(git -C "$root" diff --quiet -- engine 2>/dev/null || echo ' + uncommitted changes')"
  echo "date: $(date -u +%Y-%m-%dT%H:%MZ)"
  echo "load average at start: $(cut -d' ' -f1-3 /proc/loadavg)"
} > "$out/tool_tessellation.txt"
python3 "$root/bench/tool_tessellation_report.py" "$csv" "$root/docs/tools.md"
