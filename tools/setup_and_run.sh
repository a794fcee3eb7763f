#!/usr/bin/env bash
# Installs dependencies, builds, and runs the main job: the plate-drag benchmark on the small
# default scene (configs/plate_drag_small.yaml, under 5 minutes on 2 cores). Outputs go to
# out/plate-drag-small/ (drag.csv, summary.json, drag.png, surface.png).
# Usage: tools/setup_and_run.sh [scene.yaml] [dem_plate_drag options...]
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install_deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)" --target dem_plate_drag dem_run
scene="${1:-configs/plate_drag_small.yaml}"
shift || true
build/tools/dem_plate_drag "$scene" "$@"
