#!/usr/bin/env bash
# The columns of docs/results_notes.md ("A looser bed from a denser falling cloud"): the medium
# plate-drag scene's grains (1.75-2.20 mm, k_n 2e4, mu_s0 2, mu_r0 1) settled in 40 x 40 and
# 80 x 40 mm columns, in one cloud or in layers, from sparse (13%) or dense (20%) clouds.
# Prints each scene's phi_0 and Z. Needs build/tools/dem_run; about 25 minutes at 2 cores.
#   A  40 x 40, one 197 mm cloud        B  40 x 40, one 122 mm cloud
#   C  B with mu_s0 = mu_r0 = 10        E  B with e = 0.3
#   A6 40 x 40, 6 layers from 197 mm    L4, L8  40 x 40, 4 and 8 layers from 122 mm
#   W6 80 x 40, 6 layers from 197 mm    W4  80 x 40, 4 layers from 122 mm
set -euo pipefail
cd "$(dirname "$0")/../.."
for n in A B C E A6 L4 L8 W6 W4; do
  OMP_NUM_THREADS="${OMP_NUM_THREADS:-1}" build/tools/dem_run "bench/loose_bed/$n.yaml" 2>&1 \
    | grep "particles, phi0" | sed "s/^/$n: /"
done
