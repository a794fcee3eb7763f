#!/usr/bin/env bash
# Usage: tools/keep_sweep_data.sh SWEEP_DIR KEEP_DIR
# Copies the small outputs of a plate-drag sweep (summaries, drag series, surface profiles,
# the field probe's summaries, last vertical section and figures; not the beds, checkpoints
# or per-frame images) of SWEEP_DIR into KEEP_DIR, a folder kept in the repository, for
# tools/make_results_doc.py; for example
#   tools/keep_sweep_data.sh out/medium docs/results_data/medium
set -euo pipefail
. "$(dirname "$0")/cli_help.sh" "$@"
for a in "$@"; do
  case "$a" in -*) dem_usage_error "unknown option '$a'" ;; esac
done
[ $# -eq 2 ] || dem_usage_error "expected two folders, SWEEP_DIR and KEEP_DIR"
src="$1"; dst="$2"
mkdir -p "$dst"
for f in sweep.csv sweep_fit.json fig3_phi_f.png fig5_drag_Z.png fig6_yield.png; do
  [ -f "$src/$f" ] && cp "$src/$f" "$dst/"
done
for run in "$src"/packing_*; do
  [ -f "$run/summary.json" ] || continue   # unfinished: nothing to keep yet
  k=$(basename "$run"); mkdir -p "$dst/$k/fields"
  for f in summary.json drag.csv surface_before.csv surface_after.csv drag.png surface.png; do
    [ -f "$run/$f" ] && cp "$run/$f" "$dst/$k/"
  done
  if [ -d "$run/fields" ]; then
    for f in fields.json frames.csv shear_band.json window_profile.csv bands.csv \
             spacetime.png window_profile.png; do
      [ -f "$run/fields/$f" ] && cp "$run/fields/$f" "$dst/$k/fields/"
    done
    last=$(ls "$run"/fields/xz_*.csv 2>/dev/null | sort | tail -1 || true)
    [ -n "$last" ] && cp "$last" "$dst/$k/fields/"
    sec=$(ls "$run"/fields/section_xz_*.png 2>/dev/null | sort | tail -1 || true)
    [ -n "$sec" ] && cp "$sec" "$dst/$k/fields/"
  fi
done
echo "kept $(ls -d "$dst"/packing_* 2>/dev/null | wc -l) finished runs in $dst"
