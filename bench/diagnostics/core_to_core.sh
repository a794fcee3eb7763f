#!/usr/bin/env bash
# Prints the time a cache line takes from cpu0 to cpu1 ("53.0 ns one way"), or "?" when no C
# compiler is there: core_to_core.c, built into a temporary folder. On a VM it tells where the
# host placed the two vCPUs (about 220 ns: two core complexes; 50-80: one; 35-47: the two
# hyperthreads of one core), which bounds what 2 threads can gain (docs/performance.md#noise).
# The benchmarks record it at their start and end.
set -uo pipefail
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
if command -v cc >/dev/null &&
    cc -O2 -pthread -o "$work/core_to_core" "$(dirname "$0")/core_to_core.c" 2>/dev/null; then
  "$work/core_to_core" | grep -o '[0-9.]* ns one way' || echo '?'
else
  echo '?'
fi
