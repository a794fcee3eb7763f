#!/usr/bin/env bash
# Our engine against LIGGGHTS 3.8 on the same plate drag, and on the core benchmark's bed at
# rest. One script, from the repository root of a fresh Debian 12 machine:
#
#   bench/liggghts/run_compare.sh
#
# 1. installs the build dependencies plus liggghts and openmpi-bin (tools/install_deps.sh:
#    apt-get, as root or through sudo) and builds dem_run, dem_plate_drag, dem_bench (Release,
#    build/);
# 2. prepares the small plate-drag bed with our engine (configs/liggghts_small_bed.yaml: the
#    falling bed of configs/plate_drag_small.yaml) and exports it to a particle file
#    (out/liggghts/bed.csv) that both codes read: ours through configs/liggghts_small.yaml
#    (bed: file:), LIGGGHTS through a data file that bench/liggghts/prepare.py writes with the
#    plate placed and its particles removed exactly as dem_plate_drag does it;
# 3. one full-length drag per code (1 worker) for the force series, the two side by side;
# 4. timing: REPS interleaved repeats of (ours, LIGGGHTS) at 1 and then 2 workers on a shorter
#    drag (configs/liggghts_small_timing.yaml), and the same for the 15,000-particle bed at
#    rest (dem_bench's bed; LIGGGHTS reads the same positions);
# 5. the packing-noise floor: our engine on NOISE_SEEDS more beds (only the random seed differs);
# 6. writes docs/liggghts.md and docs/figures/liggghts_drag.png (bench/liggghts/report.py).
#
# Environment: LIG_REPS (2), LIG_NOISE_SEEDS ("2 3 4 5": 5 beds with the main one; with 3 the
# std of the noise floor is itself uncertain by 50%; "" skips), LIG_REST_STEPS (2000),
# LIG_NICE (5: every build and run is niced), LIG_JOBS (2), LIG_DOC (docs/liggghts.md),
# LIG_NOISE_JSON (an external packing-noise measurement: JSON with mean_drag_N_std,
# sigma_drag_N_std, fmax_over_f10_std, source), LIG_SKIP_INSTALL=1, LIG_REDO=1 (redo the
# force runs even when finished ones are there).
# Results stay in out/liggghts/; a second run reuses the prepared beds and redoes the timing
# and noise runs (the force runs too with LIG_REDO=1). 52 minutes on the 2 shared cores of
# the project machine at load 6-10; 9 minutes (525-551 s) on them otherwise idle (LIG_REDO=1
# with 3 beds, or 2 new beds of 5).
set -euo pipefail
cd "$(dirname "$0")/../.."
root="$(pwd)"
out="out/liggghts"
reps="${LIG_REPS:-2}"
seeds="${LIG_NOISE_SEEDS-2 3 4 5}"
rest_steps="${LIG_REST_STEPS:-2000}"
doc="${LIG_DOC:-docs/liggghts.md}"
nice_="nice -n ${LIG_NICE:-5}"
py=/usr/bin/python3   # Debian's python3 with matplotlib and numpy, not a pyenv one on PATH
mkdir -p "$out"
load_start="$(cut -d' ' -f1-3 /proc/loadavg)"
t_start=$(date +%s)
log() { echo "run_compare: $*" >&2; }

# ---------------------------------------------------------------- 1. packages and build
if [ "${LIG_SKIP_INSTALL:-0}" != 1 ]; then
  tools/install_deps.sh liggghts openmpi-bin
fi
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
$nice_ cmake --build build -j"${LIG_JOBS:-2}" --target dem_plate_drag dem_run dem_bench >/dev/null
mpirun_=(mpirun --bind-to none)
[ "$(id -u)" -eq 0 ] && mpirun_+=(--allow-run-as-root)
mpirun_+=(--oversubscribe)

# the core-to-core trip tells where the host placed the two vCPUs, which bounds what 2
# workers can gain and can change within an hour (bench/diagnostics/core_to_core.sh)
{
  echo "core to core at start: $(bench/diagnostics/core_to_core.sh)"
  echo "cpu: $(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc) CPUs"
  echo "date: $(date -u +%Y-%m-%dT%H:%MZ)"
  echo "load average at start: $load_start"
  echo "liggghts: $(dpkg-query -W -f='${Version}' liggghts 2>/dev/null || echo '?')"
  echo "mpi: $(mpirun --version 2>/dev/null | head -1)"
  echo "build: Release, $(c++ --version | head -1), DEM_NATIVE=$(sed -n 's/^DEM_NATIVE:BOOL=//p' build/CMakeCache.txt)"
  echo "commit: $(git rev-parse --short HEAD 2>/dev/null || echo none)$(git diff --quiet 2>/dev/null || echo ' + uncommitted changes')"
  echo "rest_steps: $rest_steps"
  echo "reps: $reps"
} > "$out/machine.txt"

# ---------------------------------------------------------------- 2. the bed, both codes' inputs
# $1 bed folder, $2 bed scene, $3 particle file
prepare_bed() {
  if [ ! -f "$1/summary.json" ]; then
    log "preparing the bed ($2)"
    $nice_ build/tools/dem_run "$2" --out "$1" --threads 1
  fi
  $py bench/liggghts/prepare.py bed "$1/particles_000000.vtu" "$1/bed.json" "$3"
}
prepare_bed "$out/bed" configs/liggghts_small_bed.yaml "$out/bed.csv"
[ -f "$out/lig_full/drag_raw.txt" ] && [ "${LIG_REDO:-0}" != 1 ] ||
  $py bench/liggghts/prepare.py drag "$out/bed.csv" "$out/bed" configs/liggghts_small.yaml "$out/lig_full"
$py bench/liggghts/prepare.py drag "$out/bed.csv" "$out/bed" configs/liggghts_small_timing.yaml "$out/lig_timing_in"

# ---------------------------------------------------------------- runners
# The 1-worker timing runs of both codes are pinned to one core, the same for both codes in
# a repeat and the other core in the next repeat: the two vCPUs of these machines can run at
# 0.75x of each other for a whole session, and unpinned runs that land on different cores
# compare the cores, not the codes. pin_ is set per run below; empty means unpinned.
pin_=()
pin_for() {  # $1 repeat, $2 workers
  pin_=()
  if [ "$2" = 1 ] && command -v taskset >/dev/null; then
    pin_=(taskset -c "$(( ($1 - 1) % $(nproc) ))")
  fi
}
# ours: $1 scene, $2 out dir, $3 threads
ours() {
  rm -rf "$2"
  $nice_ "${pin_[@]}" build/tools/dem_plate_drag "$1" --out "$2" --threads "$3" --overwrite --no-plots --quiet
  $py -c "import json,sys; s=json.load(open('$2/summary.json')); print('run_compare: ours %s threads=$3: %.3e particle-steps/s, <F_D> %.4f N' % ('$2', s['particle_steps_per_s'], s['mean_drag_N']))" >&2
}
# LIGGGHTS plate drag: $1 input folder (prepare.py drag), $2 run folder, $3 processes
lig_drag() {
  rm -rf "$2"; mkdir -p "$2"
  cp "$1"/{bed.data,params.in,walls.in,plate.stl,vars.json} "$2"/
  local v=(); local k
  for k in dt skin relax_steps relax_time ramp speed drag_steps navg; do
    v+=("$($py -c "import json; print(repr(json.load(open('$2/vars.json'))['$k']))")")
  done
  $nice_ "${pin_[@]}" "${mpirun_[@]}" -np "$3" liggghts -in bench/liggghts/in.plate_drag -log "$2/log.liggghts" \
    -screen "$2/screen.txt" -var wd "$2" -var dt "${v[0]}" -var skin "${v[1]}" -var relax "${v[2]}" \
    -var relaxtime "${v[3]}" -var ramp "${v[4]}" -var speed "${v[5]}" -var ndrag "${v[6]}" \
    -var navg "${v[7]}"
  log "LIGGGHTS $2 np=$3: $(grep -h 'Loop time' "$2/log.liggghts" | tail -1)"
}

# ---------------------------------------------------------------- 3. full-length drags
# The two force runs go side by side (their speeds are not the timing: that is step 4); a
# finished pair is kept unless LIG_REDO=1.
if [ "${LIG_REDO:-0}" = 1 ] || [ ! -f "$out/ours_full/summary.json" ] || [ ! -f "$out/lig_full/drag_raw.txt" ]; then
  log "full drags, ours and LIGGGHTS side by side"
  pin_=()
  ours configs/liggghts_small.yaml "$out/ours_full" 1 &
  pid_ours=$!
  lig_drag "$out/lig_full" "$out/lig_full_run" 1
  wait "$pid_ours"
  # the report reads the LIGGGHTS series from lig_full (inputs and outputs together)
  cp "$out/lig_full_run"/{drag_raw.txt,log.liggghts} "$out/lig_full"/
else
  log "keeping the finished force runs in $out/ours_full and $out/lig_full (LIG_REDO=1 redoes them)"
fi

# ---------------------------------------------------------------- 4. interleaved timings
for r in $(seq 1 "$reps"); do
  for w in 1 2; do
    pin_for "$r" "$w"
    log "timing repeat $r, $w worker(s)${pin_[*]:+ (${pin_[*]})}"
    ours configs/liggghts_small_timing.yaml "$out/ours_timing_w${w}_r$r" "$w"
    lig_drag "$out/lig_timing_in" "$out/lig_timing_w${w}_r$r" "$w"
  done
done

# the bed at rest (the core benchmark's): dem_bench's settled tile, cached in build/bench-cache
mkdir -p build/bench-cache
# one thread: the tile settles in under a minute; two threads on a busy machine take many times longer
OMP_NUM_THREADS=1 $nice_ build/tools/dem_bench tile --cache build/bench-cache
tile="$(ls build/bench-cache/tile_v2_2500_*.txt | head -1)"
$py bench/liggghts/prepare.py rest "$tile" "$out/rest_in"
rskin="$($py -c "import json; print(repr(json.load(open('$out/rest_in/vars.json'))['skin']))")"
for r in $(seq 1 "$reps"); do
  for w in 1 2; do
    pin_for "$r" "$w"
    d="$out/rest_ours_w${w}_r$r"; rm -rf "$d"; mkdir -p "$d"
    $nice_ "${pin_[@]}" build/tools/dem_bench speed --bed rest --n 15000 --variants full --threads "$w" --reps 1 \
      --steps "$rest_steps" --warmup 20 --cache build/bench-cache --csv "$d/speed.csv" 2>&1 | tail -1 >&2
    d="$out/rest_lig_w${w}_r$r"; rm -rf "$d"; mkdir -p "$d"
    cp "$out/rest_in"/{bed.data,params.in,walls.in} "$d"/
    $nice_ "${pin_[@]}" "${mpirun_[@]}" -np "$w" liggghts -in bench/liggghts/in.rest_bed -log "$d/log.liggghts" \
      -screen "$d/screen.txt" -var wd "$d" -var dt 2.5e-6 -var skin "$rskin" -var nsteps "$rest_steps"
    log "LIGGGHTS rest np=$w: $(grep -h 'Loop time' "$d/log.liggghts" | tail -1)"
  done
done

# ---------------------------------------------------------------- 5. packing noise (ours)
for s in $seeds; do
  d="$out/seed$s"; mkdir -p "$d"
  sed -e "s/^    seed: 1$/    seed: $s/" -e "s#out/liggghts/bed#$d/bed#" configs/liggghts_small_bed.yaml > "$d/bed.yaml"
  grep -q "seed: $s\$" "$d/bed.yaml" || { log "could not set the seed in $d/bed.yaml"; exit 1; }
  prepare_bed "$d/bed" "$d/bed.yaml" "$d/bed.csv"
  sed -e "s#path: ../out/liggghts/bed.csv#path: bed.csv#" -e "s#mesh: ../meshes/#mesh: $root/meshes/#" \
    configs/liggghts_small.yaml > "$d/drag.yaml"
  log "packing noise: bed seed $s"
  ours "$d/drag.yaml" "$d/drag" 1
done

# ---------------------------------------------------------------- 6. the page
echo "wall time of the comparison: $(( $(date +%s) - t_start )) s" >> "$out/machine.txt"
echo "core to core at end: $(bench/diagnostics/core_to_core.sh)" >> "$out/machine.txt"
$py bench/liggghts/report.py "$out" "$doc"
# the README's "vs LIGGGHTS 1 core" column is read from this page (bench/update_readme.py)
[ "$doc" = docs/liggghts.md ] && $py bench/update_readme.py
log "done in $(( $(date +%s) - t_start )) s: $doc"
