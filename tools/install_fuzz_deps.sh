#!/usr/bin/env bash
# Optional extras for .ci/fuzz.sh and the ThreadSanitizer part of .ci/sanitize.sh (Debian 12):
# clang 14 with its runtime libraries (libFuzzer, the sanitizers) and LLVM's OpenMP runtime,
# whose Archer tool makes OpenMP visible to ThreadSanitizer. The main build needs none of it.
set -euo pipefail
exec "$(dirname "$0")/install_deps.sh" clang libclang-rt-14-dev libomp-dev
