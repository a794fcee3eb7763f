#!/usr/bin/env bash
# The small scene's drag with a 25 mm sphere for its tool, at 80 and 1,310,720 triangles
# (issue 39: the fine sphere must drag within 2x of the coarse one's step rate). Prepares the
# small scene's bed once (or takes DEM_BED=<run>/bed), writes the icosphere STLs and the
# variant scenes into DIR (the STLs are made here, not committed: the fine one is 65 MB), and
# drags each through the same bed; prints each drag's wall time and steps per second.
#   bench/tool_sphere_drag.sh [DIR=build/sphere-drag]   # about 5 minutes on 2 idle cores
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
dir="${1:-$root/build/sphere-drag}"
bin="${DEM_PLATE_DRAG:-$root/build/tools/dem_plate_drag}"
threads="${DEM_THREADS:-2}"
mkdir -p "$dir"
python3 - "$dir" "$root/configs/plate_drag_small.yaml" <<'PY'
import math, re, struct, sys
out, scene = sys.argv[1], sys.argv[2]
def icosphere(levels):
    t = (1 + 5 ** 0.5) / 2
    v = [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t), (0, -1, -t),
         (0, 1, -t), (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]
    unit = lambda p: tuple(c / math.sqrt(sum(x * x for x in p)) for c in p)
    v = [unit(p) for p in v]
    f = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4),
         (11, 10, 2), (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8),
         (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]
    for _ in range(levels):
        mid, nf = {}, []
        def m(a, b):
            k = (min(a, b), max(a, b))
            if k not in mid:
                mid[k] = len(v)
                v.append(unit(tuple((x + y) / 2 for x, y in zip(v[a], v[b]))))
            return mid[k]
        for a, b, c in f:
            ab, bc, ca = m(a, b), m(b, c), m(c, a)
            nf += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
        f = nf
    return v, f
text = open(scene).read()
for level in (1, 8):
    v, f = icosphere(level)
    # radius 12.5 mm, lowest point at the origin (the plate's: its tip goes to the drag depth)
    with open("%s/sphere_L%d.stl" % (out, level), "wb") as s:
        s.write(b"\0" * 80 + struct.pack("<I", len(f)))
        rec = struct.Struct("<12fH")
        for a, b, c in f:
            p = [12.5 * x + (12.5 if k % 3 == 2 else 0.0) for k, x in enumerate(v[a] + v[b] + v[c])]
            s.write(rec.pack(0, 0, 0, *p, 0))
    y = text.replace("mesh: ../meshes/plate_small.stl", "mesh: sphere_L%d.stl" % level)
    y = y.replace("distance_mm: 90", "distance_mm: 15").replace("steady_window_mm: [65, 90]", "steady_window_mm: [10, 15]")
    y = y.replace("yield_distance_mm: 37.5", "yield_distance_mm: 10")
    y = y.replace("phi_f_ranges_mm: [[20, 40], [40, 60], [60, 80]]", "phi_f_ranges_mm: [[5, 10]]")
    y = re.sub(r"\n  fields: \{[^\n]*", "", y)
    open("%s/sphere_L%d.yaml" % (out, level), "w").write(y)
PY
bed="${DEM_BED:-}"
if [ -z "$bed" ]; then
  "$bin" "$root/configs/plate_drag_small.yaml" --out "$dir/plate" --threads "$threads" >"$dir/plate.log" 2>&1
  bed="$dir/plate/bed"
fi
for level in 1 8; do
  "$bin" "$dir/sphere_L$level.yaml" --bed "$bed" --out "$dir/sphere_L$level" --threads "$threads" >"$dir/sphere_L$level.log" 2>&1
  python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print('sphere_L%s' % sys.argv[2], 'drag %.1f s,' % d['drag_wall_time_s'], '%.0f steps/s,' % (d['drag_steps_this_call'] / d['drag_wall_time_s']), 'mean drag %.3f N' % d['mean_drag_N'])" "$dir/sphere_L$level/summary.json" "$level"
done
