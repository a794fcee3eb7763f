#!/usr/bin/env bash
# Usage: tools/setup_and_run.sh [SCENE.yaml] [dem_plate_drag options...]
# Installs dependencies (tools/install_deps.sh), builds, and runs the main job: the plate-drag
# benchmark on the scene, by default the small one (configs/plate_drag_small.yaml, under 5
# minutes on 2 cores), whose outputs go to out/plate-drag-small/ (drag.csv, summary.json,
# drag.png, surface.png). The options go to build/tools/dem_plate_drag (its --help lists them).
set -euo pipefail
. "$(dirname "$0")/cli_help.sh" "$@"
cd "$(dirname "$0")/.."
tools/install_deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)" --target dem_plate_drag dem_run
scene="${1:-configs/plate_drag_small.yaml}"
shift || true
build/tools/dem_plate_drag "$scene" "$@"
