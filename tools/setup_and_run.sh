#!/usr/bin/env bash
# Installs dependencies, builds, and runs the main job: the default scene through dem_run.
# Usage: tools/setup_and_run.sh [scene.yaml] [dem_run options...]
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install_deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)" --target dem_run
scene="${1:-configs/settle_small.yaml}"
shift || true
build/tools/dem_run "$scene" "$@"
