#!/usr/bin/env bash
# Usage: tools/setup_and_test.sh
# Installs dependencies (tools/install_deps.sh), builds into build/, and runs the whole test
# suite through ctest.
set -euo pipefail
. "$(dirname "$0")/cli_help.sh" "$@"
[ $# -eq 0 ] || dem_usage_error "unexpected argument '$1'"
cd "$(dirname "$0")/.."
tools/install_deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
cd build && ctest --output-on-failure -j"$(nproc)"
