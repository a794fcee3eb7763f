#!/usr/bin/env bash
# Usage: tools/install_fuzz_deps.sh
# Optional extras for .ci/fuzz.sh and the ThreadSanitizer part of .ci/sanitize.sh (Debian 12):
# clang 14 with its runtime libraries (libFuzzer, the sanitizers) and LLVM's OpenMP runtime,
# whose Archer tool makes OpenMP visible to ThreadSanitizer. The main build needs none of it.
set -euo pipefail
. "$(dirname "$0")/cli_help.sh" "$@"
[ $# -eq 0 ] || dem_usage_error "unexpected argument '$1'"
exec "$(dirname "$0")/install_deps.sh" clang libclang-rt-14-dev libomp-dev
