#!/usr/bin/env bash
# Do two dem_bench binaries (built from different code) compute the same bits? `dem_bench
# hash` on the rest and settle beds of 15,000 particles, the four variants, 1 and 2 threads:
# prints one line per case, "same" or "DIFFERENT", and exits 1 if any differs.
#
#   bench/diagnostics/ab_hash.sh BIN_A BIN_B
#
# Environment: CACHE (the rest bed's tile, default build-bench/bench-cache), STEPS (300).
set -uo pipefail
if [ $# -ne 2 ]; then sed -n 2,8p "$0"; exit 2; fi
cache=${CACHE:-build-bench/bench-cache} steps=${STEPS:-300}
mkdir -p "$cache"
status=0
for bed in rest settle; do for v in full norolling norotation nofriction; do for t in 1 2; do
  a=$("$1" hash --bed $bed --n 15000 --variant $v --threads $t --steps "$steps" --cache "$cache" 2>/dev/null)
  b=$("$2" hash --bed $bed --n 15000 --variant $v --threads $t --steps "$steps" --cache "$cache" 2>/dev/null)
  if [ -n "$a" ] && [ "$a" = "$b" ]; then s=same; else s=DIFFERENT; status=1; fi
  echo "$bed $v threads=$t: $s  ${a%% *} | ${b%% *}"
done; done; done
exit $status
